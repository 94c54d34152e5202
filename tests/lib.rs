//! Shared helpers for the validation tests.

use approx::abs_diff_eq;
use bicycle::linear::{linearize_full, upright};
use bicycle::System;
use kane_runtime::{projected_state_derivative, DMatrix, LinearSystem, Model, Workspace};

/// The Jacobian of `f` at `x0` by central differences: column `j` is
/// `(f(x0 + h e_j) - f(x0 - h e_j)) / 2h`, with the step `h = 1e-6 max(|x0_j|, 1)`.
pub fn central_differences(x0: &[f64], mut f: impl FnMut(&[f64]) -> Vec<f64>) -> DMatrix<f64> {
    let columns: Vec<Vec<f64>> = (0..x0.len())
        .map(|j| {
            let h = 1e-6 * x0[j].abs().max(1.0);
            let (mut xp, mut xm) = (x0.to_vec(), x0.to_vec());
            xp[j] += h;
            xm[j] -= h;
            f(&xp).iter().zip(f(&xm)).map(|(a, b)| (a - b) / (2.0 * h)).collect()
        })
        .collect();
    let rows = columns.first().map_or(0, Vec::len);
    DMatrix::from_fn(rows, columns.len(), |i, j| columns[j][i])
}

/// The linear model `lin` of `model` about the consistent state `(q0, u0)` and inputs `r0` agrees
/// with central differences of the nonlinear state derivative that re-solves the constraints after
/// each perturbation (`projected_state_derivative`): every entry of `A` (over `lin.states`) and of
/// `B` (over `lin.inputs`) within `tolerance (1 + |entry|)`.
pub fn assert_linearisation_agrees_with_central_differences<M: Model + ?Sized>(
    model: &M,
    lin: &LinearSystem,
    (q0, u0, r0): (&[f64], &[f64], &[f64]),
    p: &[f64],
    tolerance: f64,
) {
    let info = model.info();
    let nq = info.nq();
    let state = |name: &str| {
        info.coordinate(name).or_else(|| info.speed(name).map(|i| nq + i)).expect("a state of the model")
    };
    let states: Vec<usize> = lin.states.iter().map(|s| state(s)).collect();
    let inputs: Vec<usize> =
        lin.inputs.iter().map(|r| info.input(r).expect("an input of the model")).collect();
    let x0: Vec<f64> = q0.iter().chain(u0).copied().collect();
    let mut ws = Workspace::new(model);
    let mut derivative = |x: &[f64], r: &[f64]| {
        let mut dx = vec![0.0; x.len()];
        projected_state_derivative(model, x, r, p, &mut ws, &mut dx).unwrap();
        states.iter().map(|&k| dx[k]).collect::<Vec<f64>>()
    };
    let a = central_differences(&states.iter().map(|&k| x0[k]).collect::<Vec<_>>(), |reduced| {
        let mut x = x0.clone();
        for (&k, &value) in states.iter().zip(reduced) {
            x[k] = value;
        }
        derivative(&x, r0)
    });
    let b = central_differences(&inputs.iter().map(|&k| r0[k]).collect::<Vec<_>>(), |chosen| {
        let mut r = r0.to_vec();
        for (&k, &value) in inputs.iter().zip(chosen) {
            r[k] = value;
        }
        derivative(&x0, &r)
    });
    for (name, exact, fd, columns) in [("A", &lin.a, &a, &lin.states), ("B", &lin.b, &b, &lin.inputs)] {
        assert_eq!(exact.shape(), fd.shape(), "{name}");
        for (j, column) in columns.iter().enumerate() {
            for (i, row) in lin.states.iter().enumerate() {
                let (exact, fd) = (exact[(i, j)], fd[(i, j)]);
                assert!(
                    abs_diff_eq!(fd, exact, epsilon = tolerance * (1.0 + exact.abs())),
                    "{name}: d({row}')/d({column}): exact {exact} vs central {fd}"
                );
            }
        }
    }
}

/// [`assert_linearisation_agrees_with_central_differences`] for the full linear model of `system`
/// about its upright motion at `v` (`bicycle::linear::linearize_full`), to `1e-6 (1 + |entry|)`.
pub fn assert_full_linearisation_agrees_with_central_differences(system: &System, v: f64) {
    let lin = linearize_full(system, v).unwrap();
    let (q0, u0) = upright(system, v).unwrap();
    let r0 = vec![0.0; system.info().nr()];
    assert_linearisation_agrees_with_central_differences(
        system.model(),
        &lin,
        (&q0, &u0, &r0),
        system.p(),
        1e-6,
    );
}
