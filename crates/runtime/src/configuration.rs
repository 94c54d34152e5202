//! Configuration solve: the dependent coordinates from the holonomic constraints `f_h(q) = 0`.
//!
//! Newton's method on the dependent columns `J_d` of the holonomic Jacobian, warm-started from the
//! given `q` (so a previous solution, or a nearby guess, selects the branch). Each step is capped in
//! size and then halved until the residual decreases (a backtracking line search), so a poor guess does
//! not jump to another branch or diverge. Convergence means `max |f_h| <= tolerance * scale`, where
//! `scale = max(1, max_i sum_j |J_ij q_j|)` is the size of the terms each constraint balances; an
//! impossible geometry ends in [`RuntimeError::ConfigurationNotConverged`], never a panic.

use crate::error::{check_len, first_non_finite};
use crate::model::Model;
use crate::workspace::{names, Workspace};
use crate::RuntimeError;

/// A residual within this many tolerances is accepted once Newton can no longer improve it.
const ROUNDOFF_SLACK: f64 = 1e4;
/// Halvings tried by the line search before giving up.
const MAX_HALVINGS: usize = 30;

/// Settings of the Newton iteration for the dependent coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonOptions {
    /// Relative residual tolerance (see the module documentation for the scale).
    pub tolerance: f64,
    /// Newton iterations before giving up.
    pub max_iterations: usize,
    /// Largest change of any dependent coordinate in one step (radians or metres).
    pub max_step: f64,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions { tolerance: 1e-14, max_iterations: 50, max_step: 1.0 }
    }
}

/// How the configuration solve went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConfigurationReport {
    /// Newton iterations performed (0 if `q` already satisfied the constraints).
    pub iterations: usize,
    /// Largest holonomic residual `max |f_h(q)|` at the solution.
    pub residual: f64,
}

/// Solves the dependent coordinates of `q` in place so that `f_h(q) = 0`, keeping the independent ones.
///
/// The dependent entries of `q` are the starting guess. Uses `ws.newton` for its settings.
pub fn solve_configuration<M: Model + ?Sized>(
    model: &M,
    q: &mut [f64],
    p: &[f64],
    ws: &mut Workspace,
) -> Result<ConfigurationReport, RuntimeError> {
    let info = model.info();
    ws.check(info)?;
    check_len("q", q, info.nq())?;
    check_len("p", p, info.np())?;
    let nh = info.nh();
    if nh == 0 {
        return Ok(ConfigurationReport { iterations: 0, residual: 0.0 });
    }
    let nq = info.nq();
    let dep = info.dependent_coordinates;
    let opts = ws.newton;
    let not_converged = |residual: f64, iterations: usize| RuntimeError::ConfigurationNotConverged {
        coordinates: names(info.coordinates, dep),
        residual,
        iterations,
    };

    // With every independent coordinate zero (an upright configuration, which the solve keeps) the
    // model's specialised function gives the residual and the Jacobian at once, zeros substituted.
    let upright = info.is_upright_configuration(q) && model.upright_holonomic(q, p, &mut ws.fh, &mut ws.jh);
    if !upright {
        model.holonomic(q, p, &mut ws.fh);
    }
    if let Some(i) = first_non_finite(&ws.fh) {
        return Err(RuntimeError::NonFinite {
            quantity: "holonomic residual",
            name: info.coordinates[dep[i]].name.to_string(),
        });
    }
    let mut res = max_abs(&ws.fh);
    let mut iteration = 0;
    loop {
        // (Upright, the last accepted evaluation gave the Jacobian at `q` too.)
        if !upright {
            model.holonomic_jacobian(q, p, &mut ws.jh);
        }
        if let Some(k) = first_non_finite(&ws.jh) {
            return Err(RuntimeError::NonFinite {
                quantity: "holonomic Jacobian entry",
                name: format!("d f{} / d {}", k / nq, info.coordinates[k % nq].name),
            });
        }
        let scale = residual_scale(&ws.jh, q);
        if res <= opts.tolerance * scale {
            return Ok(ConfigurationReport { iterations: iteration, residual: res });
        }
        if iteration == opts.max_iterations {
            return Err(not_converged(res, iteration));
        }
        let at_floor = res <= ROUNDOFF_SLACK * opts.tolerance * scale;

        // Newton step on the dependent block, each row judged against the whole Jacobian row.
        for i in 0..nh {
            let row = &ws.jh[i * nq..(i + 1) * nq];
            for (k, &d) in dep.iter().enumerate() {
                ws.lu_h.a[i * nh + k] = row[d];
            }
            ws.lu_h.scale[i] = max_abs(row);
        }
        if ws.lu_h.factor().is_err() {
            return Err(RuntimeError::SingularHolonomicJacobian {
                coordinates: names(info.coordinates, dep),
            });
        }
        for (s, f) in ws.step.iter_mut().zip(&ws.fh) {
            *s = -f;
        }
        ws.lu_h.solve(&mut ws.step);
        let longest = max_abs(&ws.step);
        if longest > opts.max_step {
            let shrink = opts.max_step / longest;
            ws.step.iter_mut().for_each(|s| *s *= shrink);
        }
        let negligible =
            dep.iter().zip(&ws.step).all(|(&d, s)| s.abs() <= 4.0 * f64::EPSILON * q[d].abs().max(1.0));
        if negligible && at_floor {
            return Ok(ConfigurationReport { iterations: iteration, residual: res });
        }

        // Backtracking: halve the step until the residual decreases.
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..MAX_HALVINGS {
            ws.q_trial.copy_from_slice(q);
            for (&d, s) in dep.iter().zip(&ws.step) {
                ws.q_trial[d] += alpha * s;
            }
            if upright {
                model.upright_holonomic(&ws.q_trial, p, &mut ws.fh, &mut ws.jh);
            } else {
                model.holonomic(&ws.q_trial, p, &mut ws.fh);
            }
            let trial = max_abs(&ws.fh);
            if trial.is_finite() && trial < (1.0 - 1e-4 * alpha) * res {
                accepted = Some(trial);
                break;
            }
            alpha *= 0.5;
        }
        match accepted {
            Some(trial) => {
                q.copy_from_slice(&ws.q_trial);
                res = trial;
            }
            None if at_floor => return Ok(ConfigurationReport { iterations: iteration, residual: res }),
            None => return Err(not_converged(res, iteration + 1)),
        }
        iteration += 1;
    }
}

/// Size of the terms the constraints balance: `max(1, max_i sum_j |J_ij q_j|)`.
pub(crate) fn residual_scale(jac: &[f64], q: &[f64]) -> f64 {
    let nq = q.len();
    if nq == 0 {
        return 1.0;
    }
    jac.chunks(nq).map(|row| row.iter().zip(q).map(|(j, x)| (j * x).abs()).sum::<f64>()).fold(1.0, f64::max)
}

/// Largest magnitude in a slice (0 for an empty one, NaN if any entry is NaN).
pub(crate) fn max_abs(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |m: f64, v| if v.is_nan() || m.is_nan() { f64::NAN } else { m.max(v.abs()) })
}
