//! Benchmarks of the numeric pipeline on the Whipple model, with a baseline measured in the same run
//! (one 13 x 13 LU solve, the size of the Whipple saddle-point system) so figures can be reported as
//! ratios on a noisy machine. Run with `cargo xtask bench` or `cargo bench -p bicycle`.

use bicycle::linear::{linearize_reduced, upright};
use bicycle::modes::{eigenvalues_at, linspace, speed_sweep, Vectors};
use bicycle::System;
use kane_runtime::{accelerations, DMatrix, DVector, Workspace};

fn main() {
    divan::main();
}

fn benchmark() -> System {
    System::new("whipple", "benchmark", &[]).expect("the benchmark set fits the Whipple model")
}

/// Baseline: a dense 13 x 13 LU solve with nalgebra.
#[divan::bench]
fn baseline_lu_13(bencher: divan::Bencher) {
    let n = 13;
    let a = DMatrix::from_fn(n, n, |i, j| if i == j { 4.0 } else { 1.0 / (1.0 + (i + 2 * j) as f64) });
    let b = DVector::from_fn(n, |i, _| i as f64);
    bencher.bench(|| divan::black_box(a.clone()).lu().solve(&b));
}

/// The generated `M, F, B, b` at one state.
#[divan::bench]
fn state_terms(bencher: divan::Bencher) {
    let s = benchmark();
    let (q, u) = upright(&s, 4.0).unwrap();
    let (mut m, mut f, mut b, mut bias) = ([0.0; 64], [0.0; 8], [0.0; 40], [0.0; 5]);
    bencher.bench_local(|| {
        s.model.state_terms(divan::black_box(&q), &u, &[0.0; 3], &s.p, &mut m, &mut f, &mut b, &mut bias);
        m[0] + f[0] + b[0] + bias[0]
    });
}

/// One constrained state derivative (generated terms plus the saddle-point solve).
#[divan::bench]
fn accelerations_one_state(bencher: divan::Bencher) {
    let s = benchmark();
    let (q, u) = upright(&s, 4.0).unwrap();
    let mut ws = Workspace::new(s.model);
    bencher.bench_local(|| {
        accelerations(s.model, divan::black_box(&q), &u, &[0.0; 3], &s.p, &mut ws).unwrap().0[3]
    });
}

/// Exact linearisation at one speed.
#[divan::bench]
fn linearize_one_speed(bencher: divan::Bencher) {
    let s = benchmark();
    bencher.bench_local(|| linearize_reduced(&s, divan::black_box(5.0)).unwrap());
}

/// Exact linearisation and eigenvalues at one speed.
#[divan::bench]
fn linearize_and_eigenvalues_one_speed(bencher: divan::Bencher) {
    let s = benchmark();
    bencher.bench_local(|| eigenvalues_at(&s, divan::black_box(5.0)).unwrap());
}

/// Eigenvalues over 1,000 speeds from 0 to 10 m/s, modes tracked.
#[divan::bench(sample_count = 10)]
fn sweep_1000_speeds(bencher: divan::Bencher) {
    let s = benchmark();
    let speeds = linspace(0.0, 10.0, 1000);
    bencher.bench_local(|| speed_sweep(&s, divan::black_box(&speeds), Vectors::None).unwrap());
}
