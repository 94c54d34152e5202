//! No top-level module of the crate imports one that imports it back, directly or through others:
//! the graph of `use crate::x`, `crate::x::...` paths and `super::` paths that leave their top
//! module (read from `src/`, comments and literals skipped) has no cycle. A cycle fails the test,
//! named module by module with where each import is.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Where an import is: a file and a line.
type Site = String;

/// `importer -> imported -> where`, between top-level modules.
type Graph = BTreeMap<String, BTreeMap<String, Vec<Site>>>;

#[test]
fn no_module_imports_one_that_imports_it_back() {
    let graph = crate_graph(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    assert!(graph.len() > 10, "the crate's modules were read: {:?}", graph.keys().collect::<Vec<_>>());
    let found: Vec<String> = cycles(&graph).iter().map(|c| describe(&graph, c)).collect();
    assert!(found.is_empty(), "modules import each other back:\n{}", found.join("\n"));
}

#[test]
fn imports_are_read_from_paths_not_from_comments_or_strings() {
    let source = r##"
        //! See `crate::comment::x`.
        use crate::{alpha::A, beta};
        use super::inside;
        pub(super) fn f() -> crate::Root { let _ = "crate::string::x"; let _ = r#"crate::raw::x"#; }
        /* crate::block::x /* nested */ crate::block::y */
        fn g<'a>(c: char) { let _ = '"'; crate::gamma::run(); }
        fn h() { super::super::epsilon::run(); }
        mod tests { use super::super::other; use super::super::super::delta; }
    "##;
    let tops: BTreeSet<String> = [
        "alpha", "beta", "gamma", "delta", "epsilon", "other", "comment", "string", "raw", "block", "root",
        "m",
    ]
    .map(String::from)
    .into();
    let roots = BTreeMap::from([("Root".to_string(), "root".to_string())]);
    let mut found: Vec<String> = imports(source, &["m".to_string(), "sub".to_string()], &tops, &roots)
        .into_iter()
        .map(|i| i.0)
        .collect();
    found.sort();
    assert_eq!(found, ["alpha", "beta", "delta", "epsilon", "gamma", "root"]);
}

/// The graph of the crate rooted at `src` (`lib.rs`): every file's imports, by top-level module.
fn crate_graph(src: &Path) -> Graph {
    let lib = std::fs::read_to_string(src.join("lib.rs")).expect("src/lib.rs");
    let tokens = tokens(&lib);
    // The top-level modules, and the names the crate root re-exports (`crate::System`).
    let mut tops = BTreeSet::new();
    let mut roots = BTreeMap::new();
    for (k, t) in tokens.iter().enumerate() {
        match (t.text.as_str(), tokens.get(k + 1), tokens.get(k + 2)) {
            ("mod", Some(name), _) => {
                tops.insert(name.text.clone());
            }
            ("use", Some(module), Some(sep)) if sep.text == "::" => {
                let end = tokens[k..].iter().position(|t| t.text == ";").map_or(tokens.len(), |e| k + e);
                for name in &tokens[k + 3..end] {
                    if name.text.chars().next().is_some_and(|c| c.is_alphabetic()) {
                        roots.insert(name.text.clone(), module.text.clone());
                    }
                }
            }
            _ => {}
        }
    }
    let mut graph = Graph::new();
    for file in rust_files(src) {
        let relative = file.strip_prefix(src).expect("a file under src");
        let mut path: Vec<String> =
            relative.with_extension("").iter().map(|p| p.to_string_lossy().into_owned()).collect();
        if path.last().is_some_and(|p| p == "mod") {
            path.pop();
        }
        if path == ["lib"] {
            continue;
        }
        let text = std::fs::read_to_string(&file).expect("a readable source file");
        let node = graph.entry(path[0].clone()).or_default();
        for (to, line) in imports(&text, &path, &tops, &roots) {
            if to != path[0] {
                node.entry(to).or_default().push(format!("{}:{line}", relative.display()));
            }
        }
    }
    graph
}

/// Every `.rs` file under `dir`, in a fixed order.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut entries: Vec<PathBuf> =
        std::fs::read_dir(dir).expect("a readable directory").map(|e| e.expect("an entry").path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            files.extend(rust_files(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
    files
}

/// A token of Rust source: an identifier, `::`, or one other character, with its line.
struct Token {
    text: String,
    line: usize,
}

/// The tokens of `source` without its comments, string and character literals and whitespace.
fn tokens(source: &str) -> Vec<Token> {
    let chars: Vec<char> = source.chars().collect();
    let mut tokens = Vec::new();
    let (mut i, mut line) = (0, 1);
    let at = |i: usize| chars.get(i).copied().unwrap_or('\0');
    while i < chars.len() {
        let c = chars[i];
        if c == '\n' {
            line += 1;
        }
        if c == '/' && at(i + 1) == '/' {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            loop {
                if at(i) == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if at(i) == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else if i >= chars.len() {
                    break;
                } else {
                    line += usize::from(chars[i] == '\n');
                    i += 1;
                }
            }
        } else if c == 'r' && (at(i + 1) == '"' || (at(i + 1) == '#' && matches!(at(i + 2), '"' | '#'))) {
            // A raw string: r"...", r#"..."#, as many hashes closing it as opening.
            let mut hashes = 0;
            i += 1;
            while at(i) == '#' {
                hashes += 1;
                i += 1;
            }
            i += 1;
            while i < chars.len() && !(chars[i] == '"' && (1..=hashes).all(|h| at(i + h) == '#')) {
                line += usize::from(chars[i] == '\n');
                i += 1;
            }
            i += 1 + hashes;
        } else if c == '"' {
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                line += usize::from(chars[i] == '\n');
                i += if chars[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
        } else if c == '\'' && (at(i + 1) == '\\' || at(i + 2) == '\'') {
            // A character literal ('a', '\n', '\''); a lifetime ('a) is skipped as punctuation.
            i += if at(i + 1) == '\\' { 2 } else { 1 };
            while i < chars.len() && chars[i] != '\'' {
                i += 1;
            }
            i += 1;
        } else if c.is_alphanumeric() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            tokens.push(Token { text: chars[start..i].iter().collect(), line });
        } else if c == ':' && at(i + 1) == ':' {
            tokens.push(Token { text: "::".into(), line });
            i += 2;
        } else {
            if !c.is_whitespace() {
                tokens.push(Token { text: c.to_string(), line });
            }
            i += 1;
        }
    }
    tokens
}

/// The top-level modules `source` (the file of module `path`) imports, each with its line:
/// `crate::x` (also in `use crate::{x, y}`), a name the crate root re-exports, and `super::`
/// paths that reach the crate root (counting inline `mod name { ... }` blocks).
fn imports(
    source: &str,
    path: &[String],
    tops: &BTreeSet<String>,
    roots: &BTreeMap<String, String>,
) -> Vec<(String, usize)> {
    let tokens = tokens(source);
    let text = |k: usize| tokens.get(k).map_or("", |t: &Token| t.text.as_str());
    let mut found = Vec::new();
    let mut depth = 0usize;
    // Inline modules open here, each with the brace depth inside it.
    let mut inline: Vec<usize> = Vec::new();
    let top_of = |k: usize, found: &mut Vec<(String, usize)>| {
        let name = text(k);
        let module = if tops.contains(name) { Some(name.to_string()) } else { roots.get(name).cloned() };
        if let Some(module) = module {
            found.push((module, tokens[k].line));
        }
    };
    let mut k = 0;
    while k < tokens.len() {
        match text(k) {
            "{" => depth += 1,
            "}" => {
                if inline.last() == Some(&depth) {
                    inline.pop();
                }
                depth = depth.saturating_sub(1);
            }
            "mod" if text(k + 2) == "{" => {
                inline.push(depth + 1);
            }
            "crate" if text(k + 1) == "::" && text(k.wrapping_sub(1)) != "$" => {
                if text(k + 2) == "{" {
                    // A group: the first name of each of its items.
                    let mut nested = 0;
                    let mut item_start = true;
                    let mut j = k + 3;
                    while j < tokens.len() {
                        match text(j) {
                            "{" => nested += 1,
                            "}" if nested == 0 => break,
                            "}" => nested -= 1,
                            "," if nested == 0 => item_start = true,
                            _ if item_start && nested == 0 => {
                                top_of(j, &mut found);
                                item_start = false;
                            }
                            _ => {}
                        }
                        j += 1;
                    }
                } else {
                    top_of(k + 2, &mut found);
                }
            }
            "super" if text(k + 1) == "::" && text(k.wrapping_sub(1)) != "::" => {
                let mut ups = 0;
                let mut j = k;
                while text(j) == "super" && text(j + 1) == "::" {
                    ups += 1;
                    j += 2;
                }
                if ups == path.len() + inline.len() {
                    top_of(j, &mut found);
                }
            }
            _ => {}
        }
        k += 1;
    }
    found
}

/// The cycles of `graph`: for each set of modules that reach each other, one cycle through them
/// all in a fixed order.
fn cycles(graph: &Graph) -> Vec<Vec<String>> {
    let reach = |from: &str| -> BTreeSet<String> {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.to_string()];
        while let Some(m) = stack.pop() {
            for next in graph.get(&m).into_iter().flat_map(|t| t.keys()) {
                if seen.insert(next.clone()) {
                    stack.push(next.clone());
                }
            }
        }
        seen
    };
    let reached: BTreeMap<&String, BTreeSet<String>> = graph.keys().map(|m| (m, reach(m))).collect();
    let mut done = BTreeSet::new();
    let mut found = Vec::new();
    for m in graph.keys() {
        if done.contains(m) || !reached[m].contains(m) {
            continue;
        }
        let component: BTreeSet<String> =
            reached[m].iter().filter(|o| reached.get(o).is_some_and(|r| r.contains(m))).cloned().collect();
        done.extend(component.iter().cloned());
        found.push(tour(graph, m, &component));
    }
    found
}

/// A closed walk from `start` through every module of `component` (which all reach each other),
/// by shortest paths within it.
fn tour(graph: &Graph, start: &str, component: &BTreeSet<String>) -> Vec<String> {
    let path = |from: &str, to: &str| -> Vec<String> {
        // Breadth first within the component; the path after `from`, ending at `to`.
        let mut previous: BTreeMap<String, String> = BTreeMap::new();
        let mut queue = std::collections::VecDeque::from([from.to_string()]);
        while let Some(m) = queue.pop_front() {
            for next in graph[&m].keys().filter(|n| component.contains(*n)) {
                if !previous.contains_key(next) {
                    previous.insert(next.clone(), m.clone());
                    queue.push_back(next.clone());
                }
            }
        }
        let mut walk = vec![to.to_string()];
        while walk.last().map(String::as_str) != Some(from) || walk.len() == 1 {
            let back = previous[walk.last().expect("a walk")].clone();
            walk.push(back);
            if walk.len() > component.len() + 1 {
                break;
            }
        }
        walk.pop();
        walk.reverse();
        walk
    };
    let mut walk = vec![start.to_string()];
    for m in component.iter().filter(|m| m.as_str() != start) {
        if !walk.contains(m) {
            let here = walk.last().expect("a walk").clone();
            walk.extend(path(&here, m));
        }
    }
    let here = walk.last().expect("a walk").clone();
    walk.extend(path(&here, start));
    walk
}

/// A cycle as `a -> b (a.rs:3) -> a (b.rs:7)`.
fn describe(graph: &Graph, cycle: &[String]) -> String {
    let mut text = cycle[0].clone();
    for w in cycle.windows(2) {
        let site = graph[&w[0]].get(&w[1]).and_then(|s| s.first()).map_or("?", String::as_str);
        text.push_str(&format!(" -> {} ({site})", w[1]));
    }
    text
}
