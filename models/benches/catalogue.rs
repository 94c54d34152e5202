//! Derivation and generation time of every catalogue model, for `cargo xtask bench`, which runs this
//! (`cargo bench -p models --bench catalogue -- [MODEL...]`) beside `crates/bicycle/benches/catalogue.rs`
//! and tabulates both. Each sample is one call in a fresh arena, timed with `Instant`; the output is
//! one line per measurement, `time <TAB> model <TAB> what <TAB> calls per sample <TAB> seconds per call
//! of each sample`. Each model's samples are taken round-robin with a baseline's (deriving a planar
//! pendulum), so figures can be compared as ratios on a noisy machine.

use kane::{Expr, Inertia, KanesMethod, Load, Point, ReferenceFrame, RigidBody, Vector};
use std::hint::black_box;
use std::time::{Duration, Instant};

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

/// A planar rigid pendulum derived by Kane's method: the baseline.
fn pendulum() -> usize {
    kane::with_new_arena(|| {
        let (q, u) = (Expr::dynamic("q"), Expr::dynamic("u"));
        let (m, l, g) = (Expr::constant("m"), Expr::constant("l"), Expr::constant("g"));
        let n = ReferenceFrame::new("N");
        let b = ReferenceFrame::new("B").orient_axis(n, &n.z(), q);
        let o = Point::new("O");
        o.set_vel(n, Vector::zero());
        let c = o.locate_new("C", l * b.x());
        let mut km = KanesMethod::new(n);
        km.coordinates(&[q], &[]).speeds(&[u], &[]).kinematic(q, u);
        km.body(RigidBody::new("rod", c, b, m, Inertia::diagonal(b, Expr::zero(), Expr::zero(), m * l * l)));
        km.load(Load::Force(c, m * g * n.x())).parameters(&[m, l, g]);
        km.equations().expect("well formed").forcing.len()
    })
}

/// One measured function and its samples.
struct Run<'a> {
    what: &'static str,
    /// Calls per sample: as many as fill the sample's duration, at least one.
    calls: usize,
    f: Box<dyn FnMut() + 'a>,
    /// Seconds per call, one per sample.
    times: Vec<f64>,
}

impl<'a> Run<'a> {
    /// Calibrated by one warm-up call.
    fn new(what: &'static str, fill: Duration, mut f: Box<dyn FnMut() + 'a>) -> Run<'a> {
        let start = Instant::now();
        f();
        let once = start.elapsed().as_secs_f64().max(1e-9);
        let calls = ((fill.as_secs_f64() / once).ceil() as usize).max(1);
        Run { what, calls, f, times: Vec::new() }
    }

    fn sample(&mut self) {
        let start = Instant::now();
        for _ in 0..self.calls {
            (self.f)();
        }
        self.times.push(start.elapsed().as_secs_f64() / self.calls as f64);
    }
}
