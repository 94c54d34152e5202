//! Dependent speeds, constrained accelerations and the state derivative of a model.
//!
//! Dependent speeds solve `B_d u_d = -B_i u_i` (the dependent columns of the velocity constraint
//! matrix). Accelerations `a = u'` and multipliers `lam` solve
//!
//! ```text
//! M a - B^T lam = F,   B a = -b,
//! ```
//!
//! numerically, by eliminating the dependent accelerations with an LU of `B_d` (partial pivoting) and
//! solving the small system of the independent ones, so no symbolic elimination is needed and nothing
//! divides by a pivot that may vanish. All functions work in a [`Workspace`] and do not allocate.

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
    // One call computes M, F, B and b, sharing their common subexpressions.
    model.state_terms(q, u, r, p, &mut ws.mass, &mut ws.forcing, &mut ws.bmat, &mut ws.bias);
    check_terms(info, ws)?;
    ws.eliminated = eliminate(info, ws).is_ok();
    if ws.eliminated {
        multipliers(ws);
    } else {
        saddle_point(info, ws)?;
    }
    if let Some(i) = first_non_finite(&ws.acc) {
        return Err(RuntimeError::NonFinite { quantity: "acceleration", name: info.speeds[i].name.into() });
    }
    if let Some(k) = first_non_finite(&ws.lam) {
        return Err(RuntimeError::NonFinite {
            quantity: "constraint multiplier",
            name: info.speeds[info.dependent_speeds[k]].name.into(),
        });
    }
    Ok((&ws.acc, &ws.lam))
}

/// Fails on the first non-finite entry of `M`, `F`, `B` or `b`, naming its speed.
fn check_terms(info: &ModelInfo, ws: &Workspace) -> Result<(), RuntimeError> {
    let nu = info.nu();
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
    Ok(())
}

/// The constrained accelerations from `M, F, B, b` in the workspace, by eliminating the dependent
/// speeds: with `B = [B_i B_d]`, the accelerations are `a = T a_i + t` with `T = [I; C]`,
/// `C = -B_d^-1 B_i`, `t = [0; -B_d^-1 b]`, and the independent ones solve the reduced system
/// `T^T M T a_i = T^T (F - M t)`. For the Whipple bicycle that is a 5 x 5 and a 3 x 3 solve where the
/// saddle-point form `[[M, -B^T], [B, 0]]` needs a 13 x 13 one.
#[allow(clippy::needless_range_loop)] // numeric kernels read best with indices
fn eliminate(info: &ModelInfo, ws: &mut Workspace) -> Result<(), RuntimeError> {
    let (nu, nc) = (info.nu(), info.nc());
    let ni = nu - nc;
    let (ind, dep) = (&ws.independent, info.dependent_speeds);
    // B_d and its LU, each row judged against the whole row of B.
    for i in 0..nc {
        let row = &ws.bmat[i * nu..(i + 1) * nu];
        for (k, &d) in dep.iter().enumerate() {
            ws.lu_c.a[i * nc + k] = row[d];
        }
        ws.lu_c.scale[i] = row.iter().fold(0.0, |m, v| f64::max(m, v.abs()));
    }
    if nc > 0 && ws.lu_c.factor().is_err() {
        return Err(RuntimeError::SingularConstraintMatrix { speeds: names(info.speeds, dep) });
    }
    // C (nc x ni, column by column) and c0 = -B_d^-1 b; a C beyond ILL_CONDITIONED means B_d is
    // nearly singular (the independent speeds barely determine the dependent ones).
    for (j, &i_col) in ind.iter().enumerate() {
        let col = &mut ws.column[..nc];
        for (i, c) in col.iter_mut().enumerate() {
            *c = -ws.bmat[i * nu + i_col];
        }
        ws.lu_c.solve(col);
        for i in 0..nc {
            ws.cmat[i * ni + j] = col[i];
        }
    }
    if ws.cmat.iter().any(|c| c.is_nan() || c.abs() > ILL_CONDITIONED) {
        return Err(RuntimeError::SingularConstraintMatrix { speeds: names(info.speeds, dep) });
    }
    for i in 0..nc {
        ws.c0[i] = -ws.bias[i];
    }
    if nc > 0 {
        ws.lu_c.solve(&mut ws.c0);
    }
    // MT = M T (nu x ni) and M t (nu).
    let m = &ws.mass;
    for row in 0..nu {
        let mrow = &m[row * nu..(row + 1) * nu];
        for (j, &i_col) in ind.iter().enumerate() {
            let mut sum = mrow[i_col];
            for (k, &d) in dep.iter().enumerate() {
                sum += mrow[d] * ws.cmat[k * ni + j];
            }
            ws.mt[row * ni + j] = sum;
        }
        let mut mt0 = 0.0;
        for (k, &d) in dep.iter().enumerate() {
            mt0 += mrow[d] * ws.c0[k];
        }
        ws.column[row] = ws.forcing[row] - mt0;
    }
    // T^T M T and T^T (F - M t), then the independent accelerations.
    for a in 0..ni {
        for b in 0..ni {
            let mut sum = ws.mt[ind[a] * ni + b];
            for (k, &d) in dep.iter().enumerate() {
                sum += ws.cmat[k * ni + a] * ws.mt[d * ni + b];
            }
            ws.lu_r.a[a * ni + b] = sum;
        }
        let mut f = ws.column[ind[a]];
        for (k, &d) in dep.iter().enumerate() {
            f += ws.cmat[k * ni + a] * ws.column[d];
        }
        ws.fr[a] = f;
    }
    ws.lu_r.scale_by_rows();
    if ni > 0 && ws.lu_r.factor().is_err() {
        return Err(RuntimeError::SingularDynamics { speeds: names(info.speeds, dep) });
    }
    ws.lu_r.solve(&mut ws.fr);
    for (a, &i) in ind.iter().enumerate() {
        ws.acc[i] = ws.fr[a];
    }
    for (k, &d) in dep.iter().enumerate() {
        let mut sum = ws.c0[k];
        for a in 0..ni {
            sum += ws.cmat[k * ni + a] * ws.fr[a];
        }
        ws.acc[d] = sum;
    }
    Ok(())
}

/// Largest entry of `C = -B_d^-1 B_i` that [`eliminate`] trusts: beyond it the elimination loses
/// more than six digits, and the saddle-point solve takes over.
const ILL_CONDITIONED: f64 = 1e6;

/// The constrained accelerations and multipliers from the saddle-point system
/// `[[M, -B^T], [B, 0]] [a; lam] = [F; -b]`, by LU with partial pivoting. It is regular wherever `B`
/// has full rank, whichever speeds are dependent, so it covers the configurations where `B_d` is
/// singular: the Whipple bicycle with its front wheel across the frame (steer near pi/2) may pivot
/// about its rear contact with roll, rear wheel and steer still.
fn saddle_point(info: &ModelInfo, ws: &mut Workspace) -> Result<(), RuntimeError> {
    let nu = info.nu();
    factor_saddle_point(info, ws)?;
    ws.rhs[..nu].copy_from_slice(&ws.forcing);
    for (r, b) in ws.rhs[nu..].iter_mut().zip(&ws.bias) {
        *r = -b;
    }
    ws.lu_s.solve(&mut ws.rhs);
    ws.acc.copy_from_slice(&ws.rhs[..nu]);
    ws.lam.copy_from_slice(&ws.rhs[nu..]);
    Ok(())
}

/// Factors the saddle-point matrix `[[M, -B^T], [B, 0]]` of the workspace's `M` and `B` into
/// `ws.lu_s` (rows scaled, partial pivoting); linearisation solves with it too.
pub(crate) fn factor_saddle_point(info: &ModelInfo, ws: &mut Workspace) -> Result<(), RuntimeError> {
    let (nu, nc) = (info.nu(), info.nc());
    let n = nu + nc;
    let s = &mut ws.lu_s.a;
    for i in 0..nu {
        s[i * n..i * n + nu].copy_from_slice(&ws.mass[i * nu..(i + 1) * nu]);
        for k in 0..nc {
            s[i * n + nu + k] = -ws.bmat[k * nu + i];
        }
    }
    for k in 0..nc {
        let row = nu + k;
        s[row * n..row * n + nu].copy_from_slice(&ws.bmat[k * nu..(k + 1) * nu]);
        s[row * n + nu..(row + 1) * n].fill(0.0);
    }
    ws.lu_s.scale_by_rows();
    ws.lu_s
        .factor()
        .map_err(|_| RuntimeError::SingularDynamics { speeds: names(info.speeds, info.dependent_speeds) })
}

/// The constraint multipliers from `M a - F = B^T lam`, whose dependent rows give
/// `B_d^T lam = (M a - F)_d` (with the LU of `B_d` that [`eliminate`] left in the workspace).
fn multipliers(ws: &mut Workspace) {
    let info = ws.info;
    let (nu, nc) = (info.nu(), info.nc());
    for (k, &d) in info.dependent_speeds.iter().enumerate() {
        let row = &ws.mass[d * nu..(d + 1) * nu];
        let ma: f64 = row.iter().zip(&ws.acc).map(|(m, a)| m * a).sum();
        ws.lam[k] = ma - ws.forcing[d];
    }
    if nc > 0 {
        ws.lu_c.solve_transposed(&mut ws.lam);
    }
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
    // The model's own elimination when its pivots are safe; else partial pivoting, which also names
    // the culprit of a failure.
    let fast = model.fixed_accelerations(q, u, r, p, udot) == Some(true) && first_non_finite(udot).is_none();
    if !fast {
        let (a, _) = accelerations(model, q, u, r, p, ws)?;
        udot.copy_from_slice(a);
    }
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
