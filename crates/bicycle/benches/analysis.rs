//! Benchmarks of the numeric pipeline on the Whipple model, with a baseline measured in the same run
//! (one 13 x 13 LU solve, the size of the Whipple saddle-point system) so figures can be reported as
//! ratios on a noisy machine. Run with `cargo xtask bench` or `cargo bench -p bicycle`.

use bicycle::linear::{linearize_reduced, upright};
use bicycle::modes::{eigenvalues_at, linspace, speed_sweep, Vectors};
use bicycle::System;
use kane_runtime::{
    accelerations, integrate, project, projected_state_derivative, DMatrix, DVector, OdeOptions, Workspace,
};

fn main() {
    print_simulate_10_s_work();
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
        s.model().state_terms(divan::black_box(&q), &u, &[0.0; 3], s.p(), &mut m, &mut f, &mut b, &mut bias);
        m[0] + f[0] + b[0] + bias[0]
    });
}

/// One constrained state derivative (generated terms plus the saddle-point solve).
#[divan::bench]
fn accelerations_one_state(bencher: divan::Bencher) {
    let s = benchmark();
    let (q, u) = upright(&s, 4.0).unwrap();
    let mut ws = Workspace::new(s.model());
    bencher.bench_local(|| {
        accelerations(s.model(), divan::black_box(&q), &u, &[0.0; 3], s.p(), &mut ws).unwrap().0[3]
    });
}

/// The derivative our integrator calls: dependent coordinates and speeds re-solved, then the
/// constrained state derivative (the peer of PyDy's right-hand side in `cargo xtask bench --peers`).
#[divan::bench]
fn projected_state_derivative_one_state(bencher: divan::Bencher) {
    let s = benchmark();
    let (q, u) = upright(&s, 4.0).unwrap();
    let x: Vec<f64> = q.iter().chain(&u).copied().collect();
    let mut dx = vec![0.0; x.len()];
    let mut ws = Workspace::new(s.model());
    bencher.bench_local(|| {
        projected_state_derivative(s.model(), divan::black_box(&x), &[0.0; 3], s.p(), &mut ws, &mut dx)
            .unwrap();
        dx[11]
    });
}

/// The integration `bicycle simulate` runs (Dormand-Prince 5(4) on the projected state derivative),
/// 10 s at 5 m/s from a roll rate u4 = 0.5 rad/s, rtol = atol = 1e-8: the peer of scipy's
/// `solve_ivp(method='RK45')` in `cargo xtask bench --peers`.
fn simulate_10_s_run(s: &System, x0: &[f64], ws: &mut Workspace) -> kane_runtime::OdeSolution {
    let options = OdeOptions { rtol: 1e-8, atol: 1e-8, ..OdeOptions::default() };
    let rhs = |_t: f64, x: &[f64], dx: &mut [f64]| {
        projected_state_derivative(s.model(), x, &[0.0; 3], s.p(), ws, dx)
    };
    integrate(rhs, x0, &[0.0, 10.0], &options, None).unwrap()
}

/// The initial state of `simulate_10_s`: upright at 5 m/s, u4 = 0.5 rad/s, dependent speeds re-solved.
fn simulate_10_s_start(s: &System, ws: &mut Workspace) -> Vec<f64> {
    let (q, mut u) = upright(s, 5.0).unwrap();
    u[s.info().speed("u4").unwrap()] = 0.5;
    let mut x0: Vec<f64> = q.iter().chain(&u).copied().collect();
    project(s.model(), &mut x0, s.p(), ws).unwrap();
    x0
}

/// What `simulate_10_s` does besides its time, on stderr before the table (`cargo xtask bench
/// --peers` reads this line).
fn print_simulate_10_s_work() {
    let s = benchmark();
    let mut ws = Workspace::new(s.model());
    let x0 = simulate_10_s_start(&s, &mut ws);
    let solution = simulate_10_s_run(&s, &x0, &mut ws);
    let q4 = s.info().coordinate("q4").unwrap();
    eprintln!(
        "simulate_10_s: {} derivative evaluations, {} steps, q4(10 s) = {:e}",
        solution.stats.evaluations,
        solution.stats.accepted + solution.stats.rejected,
        solution.x[1][q4]
    );
}

/// [`simulate_10_s_run`] from its initial state.
#[divan::bench(sample_count = 10)]
fn simulate_10_s(bencher: divan::Bencher) {
    let s = benchmark();
    let mut ws = Workspace::new(s.model());
    let x0 = simulate_10_s_start(&s, &mut ws);
    bencher.bench_local(|| simulate_10_s_run(&s, divan::black_box(&x0), &mut ws));
}

/// One constrained state derivative (`q'` and `u'`) as simulation and PyDy's right-hand side compute it.
#[divan::bench]
fn state_derivative_one_state(bencher: divan::Bencher) {
    let s = benchmark();
    let (q, u) = upright(&s, 4.0).unwrap();
    let x: Vec<f64> = q.iter().chain(&u).copied().collect();
    let mut ws = Workspace::new(s.model());
    let mut dx = vec![0.0; x.len()];
    bencher.bench_local(|| {
        kane_runtime::state_derivative(s.model(), divan::black_box(&x), &[0.0; 3], s.p(), &mut ws, &mut dx)
            .unwrap();
        dx[11]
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
