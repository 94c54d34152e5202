//! A loop of constrained state derivatives of the benchmark Whipple bicycle, for profilers
//! (`perf record`, `valgrind --tool=callgrind`). Run:
//! `cargo run --release -p bicycle --example profile_state_derivative -- 1000000`.

use bicycle::linear::upright;
use bicycle::System;
use kane_runtime::{state_derivative, Workspace};

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1_000_000);
    let s = System::new("whipple", "benchmark", &[]).expect("the benchmark set fits the Whipple model");
    let (q, u) = upright(&s, 4.0).expect("the upright motion");
    let x: Vec<f64> = q.iter().chain(&u).copied().collect();
    let mut ws = Workspace::new(s.model());
    let mut dx = vec![0.0; x.len()];
    let mut sum = 0.0;
    for _ in 0..n {
        state_derivative(s.model(), std::hint::black_box(&x), &[0.0; 3], s.p(), &mut ws, &mut dx)
            .expect("a state");
        sum += dx[11];
    }
    println!("{sum}");
}
