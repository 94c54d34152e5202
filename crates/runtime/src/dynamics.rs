//! Dependent speeds, constrained accelerations and the state derivative of a model.
//!
//! Dependent speeds solve `B_d u_d = -B_i u_i` (the dependent columns of the velocity constraint
//! matrix). Accelerations `a = u'` and multipliers `lam` solve the saddle-point system
//!
//! ```text
//! [ M  -B^T ] [ a   ]   [  F ]
//! [ B    0  ] [ lam ] = [ -b ]
//! ```
//!
//! by LU with partial pivoting, so no symbolic elimination is needed and nothing divides by a pivot
//! that may vanish. All functions work in a [`Workspace`] and do not allocate.

use crate::configuration::solve_configuration;
use crate::error::{check_len, first_non_finite};
use crate::model::{Model, ModelInfo};
use crate::workspace::{names, Workspace};
use crate::RuntimeError;

/// Overwrites the dependent entries of `u` so that `B(q) u = 0`, keeping the independent ones.
pub fn dependent_speeds<M: Model + ?Sized>(
    model: &M,
    q: &[f64],
    u: &mut [f64],
    p: &[f64],
    ws: &mut Workspace,
) -> Result<(), RuntimeError> {
    let info = model.info();
    ws.check(info)?;
    check_len("q", q, info.nq())?;
    check_len("u", u, info.nu())?;
    check_len("p", p, info.np())?;
    let (nu, nc) = (info.nu(), info.nc());
    if nc == 0 {
        return Ok(());
    }
    let dep = info.dependent_speeds;
    model.constraint_matrix(q, p, &mut ws.bmat);
    check_rows(&ws.bmat, nu, info, "velocity constraint matrix row")?;
    for i in 0..nc {
        let row = &ws.bmat[i * nu..(i + 1) * nu];
        let mut rhs = 0.0;
        for (j, (b, uj)) in row.iter().zip(u.iter()).enumerate() {
            if !dep.contains(&j) {
                rhs -= b * uj;
            }
        }
        ws.rhs[i] = rhs;
        for (k, &d) in dep.iter().enumerate() {
            ws.lu_c.a[i * nc + k] = row[d];
        }
        ws.lu_c.scale[i] = row.iter().fold(0.0, |m, v| f64::max(m, v.abs()));
    }
    if ws.lu_c.factor().is_err() {
        return Err(RuntimeError::SingularConstraintMatrix { speeds: names(info.speeds, dep) });
    }
    ws.lu_c.solve(&mut ws.rhs[..nc]);
    for (k, &d) in dep.iter().enumerate() {
        u[d] = ws.rhs[k];
    }
    if let Some(k) = first_non_finite(&ws.rhs[..nc]) {
        return Err(RuntimeError::NonFinite {
            quantity: "dependent speed",
            name: info.speeds[dep[k]].name.into(),
        });
    }
    Ok(())
}

/// Accelerations `a` (length `nu`) and multipliers `lam` (length `nc`) of the constrained dynamics.
///
/// The returned slices borrow the workspace and stay valid until its next use.
pub fn accelerations<'w, M: Model + ?Sized>(
    model: &M,
    q: &[f64],
    u: &[f64],
    r: &[f64],
    p: &[f64],
    ws: &'w mut Workspace,
) -> Result<(&'w [f64], &'w [f64]), RuntimeError> {
    let info = model.info();
    ws.check(info)?;
    check_len("q", q, info.nq())?;
    check_len("u", u, info.nu())?;
    check_len("r", r, info.nr())?;
    check_len("p", p, info.np())?;
    let (nu, nc) = (info.nu(), info.nc());
    let n = nu + nc;
    // One call computes M, F, B and b, sharing their common subexpressions.
    model.state_terms(q, u, r, p, &mut ws.mass, &mut ws.forcing, &mut ws.bmat, &mut ws.bias);
    for (i, row) in ws.mass.chunks(nu.max(1)).enumerate() {
        if first_non_finite(row).is_some() {
            return Err(RuntimeError::NonFinite {
                quantity: "mass matrix row",
                name: info.speeds[i].name.into(),
            });
        }
    }
    if let Some(i) = first_non_finite(&ws.forcing) {
        return Err(RuntimeError::NonFinite { quantity: "forcing", name: info.speeds[i].name.into() });
    }
    check_rows(&ws.bmat, nu, info, "velocity constraint matrix row")?;
    if let Some(i) = first_non_finite(&ws.bias) {
        return Err(RuntimeError::NonFinite {
            quantity: "acceleration constraint bias",
            name: info.speeds[info.dependent_speeds[i]].name.into(),
        });
    }

    let s = &mut ws.lu_s.a;
    for i in 0..nu {
        s[i * n..i * n + nu].copy_from_slice(&ws.mass[i * nu..(i + 1) * nu]);
        for k in 0..nc {
            s[i * n + nu + k] = -ws.bmat[k * nu + i];
        }
        ws.rhs[i] = ws.forcing[i];
    }
    for k in 0..nc {
        let row = nu + k;
        s[row * n..row * n + nu].copy_from_slice(&ws.bmat[k * nu..(k + 1) * nu]);
        s[row * n + nu..(row + 1) * n].fill(0.0);
        ws.rhs[row] = -ws.bias[k];
    }
    ws.lu_s.scale_by_rows();
    if ws.lu_s.factor().is_err() {
        return Err(RuntimeError::SingularDynamics { speeds: names(info.speeds, info.dependent_speeds) });
    }
    ws.lu_s.solve(&mut ws.rhs);
    if let Some(i) = first_non_finite(&ws.rhs) {
        return Err(if i < nu {
            RuntimeError::NonFinite { quantity: "acceleration", name: info.speeds[i].name.into() }
        } else {
            RuntimeError::NonFinite {
                quantity: "constraint multiplier",
                name: info.speeds[info.dependent_speeds[i - nu]].name.into(),
            }
        });
    }
    let (a, lam) = ws.rhs.split_at(nu);
    Ok((a, lam))
}

/// Time derivative of the full state `x = [q..., u...]` into `dxdt`: `q' = k(q, u)`, `u' = a`.
///
/// `x` must satisfy the constraints (see [`projected_state_derivative`] when it may not).
pub fn state_derivative<M: Model + ?Sized>(
    model: &M,
    x: &[f64],
    r: &[f64],
    p: &[f64],
    ws: &mut Workspace,
    dxdt: &mut [f64],
) -> Result<(), RuntimeError> {
    let info = model.info();
    let nq = info.nq();
    check_len("x", x, nq + info.nu())?;
    check_len("dxdt", dxdt, nq + info.nu())?;
    let (q, u) = x.split_at(nq);
    let (qdot, udot) = dxdt.split_at_mut(nq);
    let (a, _) = accelerations(model, q, u, r, p, ws)?;
    udot.copy_from_slice(a);
    model.kinematics(q, u, p, qdot);
    if let Some(i) = first_non_finite(qdot) {
        return Err(RuntimeError::NonFinite {
            quantity: "coordinate rate",
            name: info.coordinates[i].name.into(),
        });
    }
    Ok(())
}

/// Like [`state_derivative`], but first re-solves the dependent coordinates and speeds of a copy of `x`
/// from its independent entries (the dependent entries are the starting guess).
///
/// This is the right-hand side for simulation: holonomic and velocity-constraint drift of the
/// integrated state cannot build up, because the derivative is always taken on the constraint manifold.
pub fn projected_state_derivative<M: Model + ?Sized>(
    model: &M,
    x: &[f64],
    r: &[f64],
    p: &[f64],
    ws: &mut Workspace,
    dxdt: &mut [f64],
) -> Result<(), RuntimeError> {
    let info = model.info();
    ws.check(info)?;
    check_len("x", x, info.nq() + info.nu())?;
    let mut y = std::mem::take(&mut ws.x);
    y.copy_from_slice(x);
    let result = project(model, &mut y, p, ws).and_then(|()| state_derivative(model, &y, r, p, ws, dxdt));
    ws.x = y;
    result
}

/// Re-solves the dependent coordinates and then the dependent speeds of the state `x = [q..., u...]`
/// in place, from its independent entries.
pub fn project<M: Model + ?Sized>(
    model: &M,
    x: &mut [f64],
    p: &[f64],
    ws: &mut Workspace,
) -> Result<(), RuntimeError> {
    let nq = model.info().nq();
    check_len("x", x, nq + model.info().nu())?;
    let (q, u) = x.split_at_mut(nq);
    solve_configuration(model, q, p, ws)?;
    dependent_speeds(model, q, u, p, ws)
}

/// Fails with [`RuntimeError::NonFinite`] naming the dependent speed of the first non-finite row.
fn check_rows(b: &[f64], nu: usize, info: &ModelInfo, quantity: &'static str) -> Result<(), RuntimeError> {
    match first_non_finite(b) {
        Some(k) => Err(RuntimeError::NonFinite {
            quantity,
            name: info.speeds[info.dependent_speeds[k / nu]].name.into(),
        }),
        None => Ok(()),
    }
}
