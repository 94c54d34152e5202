//! The cross-crate validation tests, one test binary (`validation`) with each file here a module:
//! `cargo test -p validation --test validation meijaard::` runs one file's. One binary is one link of
//! the workspace's crates, where a binary per file linked them once each.

mod arms;
mod basu_mandal;
mod combinations;
mod energy;
mod figures;
mod flexible_rider;
mod generated;
mod gyrobike;
mod humancontrol;
mod leaning_rider;
mod meijaard;
mod nominal;
mod reductions;
mod responses;
mod riders;
mod sensitivity;
mod simulate;
mod tyres;

use std::path::{Path, PathBuf};

fn entries(dir: &Path) -> Vec<PathBuf> {
    let mut entries: Vec<PathBuf> =
        std::fs::read_dir(dir).unwrap().map(|entry| entry.unwrap().path()).collect();
    entries.sort();
    entries
}

/// Every test file is compiled: each crate's integration tests are one binary, `tests/main.rs` (here
/// `main.rs`; `crates/runtime/tests/models/main.rs`), and cargo builds no other file beside it
/// (`autotests = false`), so a file there that the `main.rs` does not declare as a module never runs.
#[test]
fn every_test_file_is_compiled() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ lives in the workspace");
    let mut mains = vec![root.join("tests/main.rs")];
    for krate in entries(&root.join("crates")).into_iter().chain([root.join("models"), root.join("xtask")]) {
        let tests = krate.join("tests");
        if tests.is_dir() {
            let dirs = entries(&tests).into_iter().filter(|entry| entry.is_dir());
            mains.extend(
                [tests.clone()]
                    .into_iter()
                    .chain(dirs)
                    .map(|dir| dir.join("main.rs"))
                    .filter(|main| main.is_file()),
            );
        }
    }
    assert!(mains.len() >= 6, "the test binaries: {mains:?}");
    for main in mains {
        let text = std::fs::read_to_string(&main).unwrap();
        for entry in entries(main.parent().unwrap()) {
            let name = entry.file_stem().unwrap().to_str().unwrap();
            let file = entry.extension().is_some_and(|ext| ext == "rs") && name != "main" && name != "lib";
            if file || entry.join("mod.rs").is_file() {
                assert!(
                    text.lines().any(|line| line.trim() == format!("mod {name};")),
                    "{} declares no `mod {name};`, so {} never runs",
                    main.display(),
                    entry.display()
                );
            }
        }
    }
}
