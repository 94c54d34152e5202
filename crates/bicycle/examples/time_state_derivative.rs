//! Timing loops of the benchmark Whipple bicycle's state terms and constrained state derivative
//! at the upright motion at 4 m/s, printed as JSON like PyDy's C timing loop
//! (`xtask/scripts/peers/time_mf.c`), so `cargo xtask bench --peers` can alternate the two and take
//! ratios round by round. Run: `cargo run --release -p bicycle --example time_state_derivative -- 3`.

use bicycle::linear::upright;
use bicycle::System;
use kane_runtime::{state_derivative, Workspace};
use std::hint::black_box;
use std::time::Instant;

/// About 20 ms per repetition, as the C loop.
const TARGET_S: f64 = 0.02;

/// `calls` of `f` per repetition (calibrated to [`TARGET_S`]), as JSON: `"name": [ns per call...]`.
fn time_it(name: &str, repetitions: usize, mut f: impl FnMut()) -> String {
    let start = Instant::now();
    for _ in 0..1000 {
        f();
    }
    let once = start.elapsed().as_secs_f64() / 1000.0;
    let calls = ((TARGET_S / once.max(1e-9)) as usize).max(1000);
    let times: Vec<String> = (0..repetitions)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..calls {
                f();
            }
            format!("{:.3}", start.elapsed().as_secs_f64() / calls as f64 * 1e9)
        })
        .collect();
    format!("\"{name}\": [{}]", times.join(", "))
}

fn main() {
    let repetitions: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(21);
    let s = System::new("whipple", "benchmark", &[]).expect("the benchmark set fits the Whipple model");
    let (q, u) = upright(&s, 4.0).expect("the upright motion");
    let x: Vec<f64> = q.iter().chain(&u).copied().collect();
    let r = [0.0; 3];
    let (mut m, mut f, mut b, mut bias) = ([0.0; 64], [0.0; 8], [0.0; 40], [0.0; 5]);
    let terms = time_it("state_terms", repetitions, || {
        s.model().state_terms(black_box(&q), &u, &r, s.p(), &mut m, &mut f, &mut b, &mut bias);
        black_box((&m, &f, &b, &bias));
    });
    let mut ws = Workspace::new(s.model());
    let mut dx = vec![0.0; x.len()];
    let derivative = time_it("state_derivative", repetitions, || {
        state_derivative(s.model(), black_box(&x), &r, s.p(), &mut ws, &mut dx).expect("a state derivative");
        black_box(&dx);
    });
    println!("{{{terms}, {derivative}}}");
}
