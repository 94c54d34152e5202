//! "One room per component": outside a component's own file (`src/components/`), the library matches
//! no variable name of a catalogue model. What an analysis needs to know about a variable comes from
//! the model (`ModelInfo::roles`, `ModelInfo::physics`); what is a component's own knowledge lives in
//! its file. Exempt are the chapter's figures (written as the commands a user would type) and the
//! benchmark <-> Moore conversion of the base bicycle's parameter formats.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Files that may name variables, relative to `src/`, and why.
const EXEMPT: [(&str, &str); 5] = [
    ("components/", "each component's own knowledge"),
    ("figures", "the chapter's figures, as the commands that draw them"),
    ("params/benchmark.rs", "the base bicycle's benchmark <-> Moore conversion"),
    ("params/text.rs", "BicycleParameters' benchmark file format"),
    ("params/measured/", "BicycleParameters' raw measurement format (its `d1`..`d6` are table measurements)"),
];

/// Every name a catalogue model's variables go by: model names, component-local names, set keys.
fn variable_names() -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    for info in bicycle::models::catalogue().iter().map(|m| m.info()) {
        for v in info.coordinates.iter().chain(info.speeds).chain(info.inputs).chain(info.parameters) {
            names.insert(v.name.to_string());
            names.insert(v.local.to_string());
        }
        for i in 0..info.np() {
            names.insert(bicycle::params::key(info, i));
        }
    }
    names
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The string literals of a file's code: comments, doc comments and `#[cfg(test)]` modules (from
/// the first one to the end of the file, where this crate keeps them, or test files) left out.
fn literals(text: &str) -> Vec<(usize, String)> {
    let code = text.split("#[cfg(test)]").next().unwrap_or_default();
    let mut found = Vec::new();
    for (n, line) in code.lines().enumerate() {
        let line = line.split("//").next().unwrap_or_default();
        let inside = line.split('"').skip(1).step_by(2);
        found.extend(inside.map(|literal| (n + 1, literal.to_string())));
    }
    found
}

#[test]
fn the_library_matches_variable_names_only_in_component_files() {
    let names = variable_names();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&root, &mut files);
    files.sort();
    let mut offending = Vec::new();
    for file in files {
        let relative = file.strip_prefix(&root).unwrap().to_string_lossy().replace('\\', "/");
        let test_file = relative.contains("tests/") || relative.ends_with("tests.rs");
        if test_file || EXEMPT.iter().any(|(prefix, _)| relative.starts_with(prefix)) {
            continue;
        }
        for (line, literal) in literals(&std::fs::read_to_string(&file).unwrap()) {
            if names.contains(&literal) {
                offending.push(format!("src/{relative}:{line}: \"{literal}\""));
            }
        }
    }
    assert!(
        offending.is_empty(),
        "these name a model's variables outside its component's file (declare what the analysis \
         needs as a role or in ModelInfo::physics, or move the knowledge to src/components/):\n{}",
        offending.join("\n")
    );
}

#[test]
fn the_scan_finds_a_name_where_there_is_one() {
    let names = variable_names();
    let found = literals("let x = set.get(\"rr\"); // \"d4\" in a comment\n#[cfg(test)]\nmod t { \"q4\" }");
    let hits: Vec<&str> = found.iter().filter(|(_, l)| names.contains(l)).map(|(_, l)| l.as_str()).collect();
    assert_eq!(hits, ["rr"]);
}

#[test]
fn every_chapter_set_fits_its_model() {
    for info in bicycle::models::catalogue().iter().map(|m| m.info()) {
        let spec = bicycle::system::chapter_set(info.components);
        bicycle::System::new(info.name, &spec, &[]).unwrap_or_else(|e| panic!("{}: {spec}: {e}", info.name));
    }
}

#[test]
fn every_set_a_component_names_is_built_in() {
    use bicycle::params::{builtin, ParamSpec};
    for c in bicycle::components::ALL {
        for part in c.chapter_set().split('+').chain(c.own_set()) {
            let known = builtin(part).is_some() || !matches!(ParamSpec::parse(part), ParamSpec::File(_));
            assert!(known, "{}: `{part}` is not built in", c.name());
        }
    }
}
