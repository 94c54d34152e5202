//! Maintainer tasks: `cargo xtask generate [--check]` and `cargo xtask bench [--peers]`.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::time::Instant;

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

fn generate(check: bool) -> Result<()> {
    let dir = workspace_root().join("generated");
    let mut stale = Vec::new();
    report()?;
    let files = models::generate_all()?;
    // A file no catalogue model generates any more is stale too.
    for entry in std::fs::read_dir(&dir).with_context(|| format!("reading {}", dir.display()))? {
        let path = entry?.path();
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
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
        let path = dir.join(&file);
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
            let status = std::process::Command::new(env!("CARGO"))
                .args(["bench", "--workspace"])
                .args(&args[1..])
                .current_dir(workspace_root())
                .status()?;
            if !status.success() {
                bail!("cargo bench failed");
            }
            // The SymPy baseline of the same Whipple derivation, when Python with SymPy is installed.
            let script = workspace_root().join("xtask/scripts/sympy_whipple.py");
            match std::process::Command::new("python3").arg(&script).status() {
                Ok(s) if s.success() => {}
                _ => {
                    eprintln!("(SymPy baseline skipped: needs python3 with sympy, see {})", script.display())
                }
            }
            Ok(())
        }
        _ => bail!("usage: cargo xtask generate [--check] | cargo xtask bench [--peers] [-- <filter>]"),
    }
}
