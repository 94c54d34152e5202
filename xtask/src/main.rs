//! Maintainer tasks: `cargo xtask generate [--check]`, `cargo xtask bench [MODEL...]` (every
//! catalogue model's figures in one table, see `bench`) and `cargo xtask bench --peers` (the Whipple
//! model beside SymPy and PyDy, see `peers`).

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::time::Instant;

mod bench;
mod peers;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask lives in the workspace").to_path_buf()
}

/// Print how long each catalogue model takes to derive and to emit, its operation counts, and the
/// whole catalogue's time.
fn report() -> Result<()> {
    let all = Instant::now();
    for name in models::CATALOGUE {
        kane::with_new_arena(|| -> Result<()> {
            let start = Instant::now();
            let model = models::derive(name)?;
            let derived = start.elapsed();
            let _ = kane::emit_model(&model);
            eprintln!(
                "{name}: derived in {:.3} s, emitted in {:.3} s, one state derivative {} operations",
                derived.as_secs_f64(),
                (start.elapsed() - derived).as_secs_f64(),
                model.equations.state_derivative_ops()
            );
            Ok(())
        })?;
    }
    eprintln!("catalogue: derived and emitted in {:.3} s", all.elapsed().as_secs_f64());
    Ok(())
}

/// Write (or with `check`, compare) every generated file under `generated/`: the sources in
/// `generated/src/`, where a `.rs` file no catalogue model generates is stale. The crate's
/// `Cargo.toml` is kept by hand and left alone.
fn generate(check: bool) -> Result<()> {
    let root = workspace_root().join("generated");
    let src = root.join("src");
    let mut stale = Vec::new();
    report()?;
    let files = models::generate_all()?;
    for entry in std::fs::read_dir(&src).with_context(|| format!("reading {}", src.display()))? {
        let path = entry?.path();
        let name = path.file_name().map(|n| format!("src/{}", n.to_string_lossy())).unwrap_or_default();
        if name.ends_with(".rs") && !files.iter().any(|(f, _)| *f == name) {
            if check {
                stale.push(name);
            } else {
                std::fs::remove_file(&path).with_context(|| format!("removing {}", path.display()))?;
                eprintln!("removed generated/{name}");
            }
        }
    }
    for (file, text) in files {
        let path = root.join(&file);
        let old = std::fs::read_to_string(&path).unwrap_or_default();
        if old != text {
            if check {
                stale.push(file);
            } else {
                std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
                eprintln!("wrote generated/{file}");
            }
        }
    }
    if !stale.is_empty() {
        bail!("generated/{} is out of date: run `cargo xtask generate`", stale.join(", generated/"));
    }
    Ok(())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("generate") => generate(args.iter().any(|a| a == "--check")),
        Some("bench") if args.iter().any(|a| a == "--peers") => {
            let rest: Vec<String> =
                args[1..].iter().filter(|a| *a != "--peers" && *a != "--").cloned().collect();
            peers::bench(&workspace_root(), &rest)
        }
        Some("bench") => {
            let models: Vec<String> = args[1..].iter().filter(|a| *a != "--").cloned().collect();
            bench::bench(&workspace_root(), &models)
        }
        _ => bail!("usage: cargo xtask generate [--check] | cargo xtask bench [MODEL...] | cargo xtask bench --peers [-- <filter>]"),
    }
}
