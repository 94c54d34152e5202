//! Shared checks: the exact linearisation against central differences of the nonlinear model.

use approx::abs_diff_eq;
use kane_runtime::{dependent_speeds, linearize, solve_configuration, state_derivative, Model, Workspace};

/// Derivative of the independent states `[q_i..., u_i...]` after re-solving the dependent coordinates
/// (warm-started from `q0`) and speeds for the independent values `x` and inputs `r`.
fn reduced_derivative<M: Model>(
    model: &M,
    q0: &[f64],
    u0: &[f64],
    x: &[f64],
    r: &[f64],
    p: &[f64],
) -> Vec<f64> {
    let info = model.info();
    let (qi, ui) = (info.independent_coordinates(), info.independent_speeds());
    let (mut q, mut u) = (q0.to_vec(), u0.to_vec());
    for (k, &i) in qi.iter().enumerate() {
        q[i] = x[k];
    }
    for (k, &i) in ui.iter().enumerate() {
        u[i] = x[qi.len() + k];
    }
    let mut ws = Workspace::new(model);
    solve_configuration(model, &mut q, p, &mut ws).unwrap();
    dependent_speeds(model, &q, &mut u, p, &mut ws).unwrap();
    let state = [q, u].concat();
    let mut dx = vec![0.0; state.len()];
    state_derivative(model, &state, r, p, &mut ws, &mut dx).unwrap();
    let nq = info.nq();
    qi.iter().map(|&i| dx[i]).chain(ui.iter().map(|&i| dx[nq + i])).collect()
}

/// Central difference of `f` in each component of `x0`.
fn central_differences(x0: &[f64], f: impl Fn(&[f64]) -> Vec<f64>) -> Vec<Vec<f64>> {
    (0..x0.len())
        .map(|j| {
            let h = 1e-6 * x0[j].abs().max(1.0);
            let (mut xp, mut xm) = (x0.to_vec(), x0.to_vec());
            xp[j] += h;
            xm[j] -= h;
            f(&xp).iter().zip(f(&xm)).map(|(a, b)| (a - b) / (2.0 * h)).collect()
        })
        .collect()
}

/// The exact `A` and `B` about the consistent point `(q0, u0, r0)` agree with central differences of
/// the constrained nonlinear model to `tolerance` (relative to the largest entry).
pub fn check_linearization<M: Model>(
    model: &M,
    q0: &[f64],
    u0: &[f64],
    r0: &[f64],
    p: &[f64],
    tolerance: f64,
) {
    let info = model.info();
    let lin = linearize(model, q0, u0, r0, p).unwrap();
    let (qi, ui) = (info.independent_coordinates(), info.independent_speeds());
    let x0: Vec<f64> = qi.iter().map(|&i| q0[i]).chain(ui.iter().map(|&i| u0[i])).collect();
    let columns_a = central_differences(&x0, |x| reduced_derivative(model, q0, u0, x, r0, p));
    let columns_b = central_differences(r0, |r| reduced_derivative(model, q0, u0, &x0, r, p));
    let scale = lin.a.amax().max(lin.b.amax()).max(1.0);
    for (exact, columns, name) in [(&lin.a, &columns_a, "A"), (&lin.b, &columns_b, "B")] {
        for (j, column) in columns.iter().enumerate() {
            for (i, fd) in column.iter().enumerate() {
                assert!(
                    abs_diff_eq!(exact[(i, j)], *fd, epsilon = tolerance * scale),
                    "{name}[{i}, {j}] = {} but central differences give {fd} (error {:e})\n{exact}",
                    exact[(i, j)],
                    (exact[(i, j)] - fd).abs()
                );
            }
        }
    }
}
