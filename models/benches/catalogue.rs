//! Derivation and generation time of every catalogue model, for `cargo xtask bench`, which runs this
//! (`cargo bench -p models --bench catalogue -- [MODEL...]`) beside `crates/bicycle/benches/catalogue.rs`
//! and tabulates both. Each sample is one call in a fresh arena, timed with `Instant`; the output is
//! one line per measurement, `time <TAB> model <TAB> what <TAB> calls per sample <TAB> seconds per call
//! of each sample`. Each model's samples are taken round-robin with a baseline's (deriving a planar
//! pendulum), so figures can be compared as ratios on a noisy machine.

#[path = "common/pendulum.rs"]
mod pendulum;
#[path = "common/sampling.rs"]
mod sampling;

use pendulum::pendulum;
use sampling::Run;
use std::hint::black_box;
use std::time::Duration;

/// Rounds of samples of each model's figures.
const ROUNDS: usize = 7;

fn main() {
    // Arguments that are not options choose models (`cargo bench` itself passes `--bench`).
    let wanted: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    for name in models::CATALOGUE {
        if !wanted.is_empty() && !wanted.iter().any(|w| w == name) {
            continue;
        }
        let derive = || {
            let model = kane::with_new_arena(|| models::derive(name).map(|m| m.equations.forcing.len()));
            black_box(model.expect("a catalogue model derives"));
        };
        let generate = || {
            black_box(models::generate(name).expect("a catalogue model generates"));
        };
        let mut runs = [
            Run::new(
                "baseline_pendulum",
                Duration::from_millis(5),
                Box::new(|| {
                    black_box(pendulum());
                }),
            ),
            Run::new("derive", Duration::ZERO, Box::new(derive)),
            Run::new("generate", Duration::ZERO, Box::new(generate)),
        ];
        // Round-robin samples, so a change in the machine's speed affects every figure alike.
        for _ in 0..ROUNDS {
            for run in &mut runs {
                run.sample();
            }
        }
        for run in &runs {
            let times: Vec<String> = run.times.iter().map(|t| format!("{t:e}")).collect();
            println!("time\t{name}\t{}\t{}\t{}", run.what, run.calls, times.join(" "));
        }
    }
}
