//! Exact linearisation of a constrained model about an operating point, from its analytic Jacobians.
//!
//! The operating point `(q0, u0, r0)` must satisfy `f_h(q0) = 0` and `B(q0) u0 = 0`; it need not be an
//! equilibrium (a bicycle in steady forward motion has moving contact points and spinning wheels).
//! With `a0, lam0` the constrained accelerations and multipliers there, perturbations `dq, du, da,
//! dlam` (caused by `dr`) obey, to first order (an implicit-function treatment of the saddle-point
//! form, equivalent to the projection of Peterson, Gede and Hubbard, Multibody Syst. Dyn. 2015):
//!
//! ```text
//! J_h dq                                = 0    holonomic constraints
//! G_q dq + B du                         = 0    velocity constraints, G_q = d(B u)/dq
//! dq'  = K_q dq + K_u du                       kinematics
//! R_q dq + R_u du + M da - B^T dlam + R_r dr = 0    dynamics, R = M a - F - B^T lam at (a0, lam0)
//! C_q dq + C_u du + B da                = 0    acceleration constraints, C = B a + b at a0
//! ```
//!
//! The first two rows give the dependent `dq` and `du` in terms of the independent ones
//! (`J_d dq_d = -J_i dq_i`, then `B_d du_d = -B_i du_i - G_q dq`); the saddle-point matrix
//! `[[M, -B^T], [B, 0]]` then gives `da` (and `dlam`) for every independent perturbation and input.
//! Keeping the rows of the independent coordinates and speeds gives `x' = A x + B r` over
//! `x = [independent q..., independent u...]`. No finite differences are involved anywhere.

use nalgebra::DMatrix;

use crate::configuration::{max_abs, residual_scale};
use crate::dynamics::accelerations;
use crate::error::{check_len, first_non_finite};
use crate::lu::Lu;
use crate::model::Model;
use crate::workspace::{names, Workspace};
use crate::RuntimeError;

/// Relative size (to the Frobenius norm of `A`) below which an entry of `A` counts as zero.
const NEGLIGIBLE: f64 = 1e-10;
/// Scaled constraint residual above which an operating point is rejected.
const CONSISTENCY: f64 = 1e-8;

/// A linear state-space model `x' = A x + B r` with named states and inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearSystem {
    /// State names, in the order of the rows and columns of `a`.
    pub states: Vec<String>,
    /// Input names, in the order of the columns of `b`.
    pub inputs: Vec<String>,
    /// State matrix.
    pub a: DMatrix<f64>,
    /// Input matrix.
    pub b: DMatrix<f64>,
}

/// A second-order model `M q'' + C q' + K q = f` with named coordinates and inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct SecondOrderSystem {
    /// Coordinate names.
    pub coordinates: Vec<String>,
    /// Input names (the generalised forces `f`).
    pub inputs: Vec<String>,
    /// Mass matrix.
    pub m: DMatrix<f64>,
    /// Damping matrix (for a bicycle: `v C1`).
    pub c: DMatrix<f64>,
    /// Stiffness matrix (for a bicycle: `g K0 + v^2 K2`).
    pub k: DMatrix<f64>,
}

/// Linearises `model` about `(q, u, r)`, which must satisfy the constraints.
pub fn linearize<M: Model + ?Sized>(
    model: &M,
    q: &[f64],
    u: &[f64],
    r: &[f64],
    p: &[f64],
) -> Result<LinearSystem, RuntimeError> {
    let info = model.info();
    let (nq, nu, nc, nh, nr) = (info.nq(), info.nu(), info.nc(), info.nh(), info.nr());
    check_len("q", q, nq)?;
    check_len("u", u, nu)?;
    check_len("r", r, nr)?;
    check_len("p", p, info.np())?;
    let qi = info.independent_coordinates();
    let ui = info.independent_speeds();
    let (qd, ud) = (info.dependent_coordinates, info.dependent_speeds);
    let (nqi, nui) = (qi.len(), ui.len());
    let nx = nqi + nui;

    // The operating point must lie on the constraint manifold.
    let mut fh = vec![0.0; nh];
    let mut jh = vec![0.0; nh * nq];
    model.holonomic(q, p, &mut fh);
    model.holonomic_jacobian(q, p, &mut jh);
    let residual = max_abs(&fh) / residual_scale(&jh, q);
    if residual.is_nan() || residual > CONSISTENCY {
        return Err(RuntimeError::InconsistentOperatingPoint { constraint: "holonomic", residual });
    }
    let mut bm = vec![0.0; nc * nu];
    model.constraint_matrix(q, p, &mut bm);
    let residual = velocity_residual(&bm, u);
    if residual.is_nan() || residual > CONSISTENCY {
        return Err(RuntimeError::InconsistentOperatingPoint { constraint: "velocity", residual });
    }

    let mut ws = Workspace::new(model);
    let (a0, lam0) = accelerations(model, q, u, r, p, &mut ws)?;
    let (a0, lam0) = (a0.to_vec(), lam0.to_vec());

    let mut kq = vec![0.0; nq * nq];
    let mut ku = vec![0.0; nq * nu];
    let mut mass = vec![0.0; nu * nu];
    let mut rq = vec![0.0; nu * nq];
    let mut ru = vec![0.0; nu * nu];
    let mut rr = vec![0.0; nu * nr];
    let mut gq = vec![0.0; nc * nq];
    let mut cq = vec![0.0; nc * nq];
    let mut cu = vec![0.0; nc * nu];
    model.kinematics_jacobian(q, u, p, &mut kq, &mut ku);
    model.mass_matrix(q, p, &mut mass);
    model.dynamics_jacobian(q, u, &a0, &lam0, r, p, &mut rq, &mut ru, &mut rr);
    model.velocity_constraint_jacobian(q, u, p, &mut gq);
    model.acceleration_constraint_jacobian(q, u, &a0, p, &mut cq, &mut cu);
    for (values, what) in [
        (&jh, "holonomic_jacobian"),
        (&kq, "kinematics_jacobian"),
        (&ku, "kinematics_jacobian"),
        (&rq, "dynamics_jacobian"),
        (&ru, "dynamics_jacobian"),
        (&rr, "dynamics_jacobian"),
        (&gq, "velocity_constraint_jacobian"),
        (&cq, "acceleration_constraint_jacobian"),
        (&cu, "acceleration_constraint_jacobian"),
    ] {
        if first_non_finite(values).is_some() {
            return Err(RuntimeError::NonFinite { quantity: "Jacobian from", name: what.into() });
        }
    }
    let jh = DMatrix::from_row_slice(nh, nq, &jh);
    let bm = DMatrix::from_row_slice(nc, nu, &bm);
    let kq = DMatrix::from_row_slice(nq, nq, &kq);
    let ku = DMatrix::from_row_slice(nq, nu, &ku);
    let mass = DMatrix::from_row_slice(nu, nu, &mass);
    let rq = DMatrix::from_row_slice(nu, nq, &rq);
    let ru = DMatrix::from_row_slice(nu, nu, &ru);
    let rr = DMatrix::from_row_slice(nu, nr, &rr);
    let gq = DMatrix::from_row_slice(nc, nq, &gq);
    let cq = DMatrix::from_row_slice(nc, nq, &cq);
    let cu = DMatrix::from_row_slice(nc, nu, &cu);

    // dq = Pq dq_i, from J_d dq_d = -J_i dq_i.
    let mut pq = DMatrix::zeros(nq, nqi);
    for (col, &i) in qi.iter().enumerate() {
        pq[(i, col)] = 1.0;
    }
    if nh > 0 {
        let lu = factor_block(&jh, qd).map_err(|()| RuntimeError::SingularHolonomicJacobian {
            coordinates: names(info.coordinates, qd),
        })?;
        let mut x = -jh.select_columns(&qi);
        lu.solve_columns(&mut x);
        for (k, &d) in qd.iter().enumerate() {
            pq.row_mut(d).copy_from(&x.row(k));
        }
    }

    // du = Pu du_i + Qu dq, from B_d du_d = -B_i du_i - G_q dq.
    let mut pu = DMatrix::zeros(nu, nui);
    for (col, &i) in ui.iter().enumerate() {
        pu[(i, col)] = 1.0;
    }
    let mut qu = DMatrix::zeros(nu, nq);
    if nc > 0 {
        let lu = factor_block(&bm, ud)
            .map_err(|()| RuntimeError::SingularConstraintMatrix { speeds: names(info.speeds, ud) })?;
        let mut x = -bm.select_columns(&ui);
        let mut y = -&gq;
        lu.solve_columns(&mut x);
        lu.solve_columns(&mut y);
        for (k, &d) in ud.iter().enumerate() {
            pu.row_mut(d).copy_from(&x.row(k));
            qu.row_mut(d).copy_from(&y.row(k));
        }
    }

    // Full dq and du in terms of the independent states x = [dq_i; du_i].
    let mut dq_x = DMatrix::zeros(nq, nx);
    dq_x.columns_mut(0, nqi).copy_from(&pq);
    let mut du_x = DMatrix::zeros(nu, nx);
    du_x.columns_mut(0, nqi).copy_from(&(&qu * &pq));
    du_x.columns_mut(nqi, nui).copy_from(&pu);

    // Saddle point: [M -B^T; B 0] [da; dlam] = -[R_q dq + R_u du + R_r dr; C_q dq + C_u du].
    let n = nu + nc;
    let mut saddle = Lu::new(n);
    for i in 0..nu {
        for j in 0..nu {
            saddle.a[i * n + j] = mass[(i, j)];
        }
        for k in 0..nc {
            saddle.a[i * n + nu + k] = -bm[(k, i)];
            saddle.a[(nu + k) * n + i] = bm[(k, i)];
        }
    }
    saddle.scale_by_rows();
    saddle.factor().map_err(|_| RuntimeError::SingularDynamics { speeds: names(info.speeds, ud) })?;
    let mut rhs_x = DMatrix::zeros(n, nx);
    rhs_x.rows_mut(0, nu).copy_from(&-(&rq * &dq_x + &ru * &du_x));
    rhs_x.rows_mut(nu, nc).copy_from(&-(&cq * &dq_x + &cu * &du_x));
    let mut rhs_r = DMatrix::zeros(n, nr);
    rhs_r.rows_mut(0, nu).copy_from(&-&rr);
    saddle.solve_columns(&mut rhs_x);
    saddle.solve_columns(&mut rhs_r);

    let qdot_x = &kq * &dq_x + &ku * &du_x;
    let mut a = DMatrix::zeros(nx, nx);
    let mut b = DMatrix::zeros(nx, nr);
    for (row, &i) in qi.iter().enumerate() {
        a.row_mut(row).copy_from(&qdot_x.row(i));
    }
    for (k, &i) in ui.iter().enumerate() {
        a.row_mut(nqi + k).copy_from(&rhs_x.row(i));
        b.row_mut(nqi + k).copy_from(&rhs_r.row(i));
    }
    let mut states = names(info.coordinates, &qi);
    states.extend(names(info.speeds, &ui));
    let inputs = info.inputs.iter().map(|v| v.name.to_string()).collect();
    Ok(LinearSystem { states, inputs, a, b })
}

impl LinearSystem {
    /// The subsystem of the named states and inputs, in the order given.
    ///
    /// Fails if a name is unknown or repeated, or if a dropped state feeds a kept one (an entry
    /// `A[kept, dropped]` above `1e-10 |A|`), so the reduction never silently changes the dynamics.
    pub fn select(&self, states: &[&str], inputs: &[&str]) -> Result<LinearSystem, RuntimeError> {
        let si = indices("state", states, &self.states)?;
        let ii = indices("input", inputs, &self.inputs)?;
        let norm = self.a.norm();
        for &k in &si {
            for d in (0..self.states.len()).filter(|d| !si.contains(d)) {
                let value = self.a[(k, d)];
                if value.abs() > NEGLIGIBLE * norm {
                    return Err(RuntimeError::CoupledState {
                        dropped: self.states[d].clone(),
                        kept: self.states[k].clone(),
                        value,
                        norm,
                    });
                }
            }
        }
        Ok(LinearSystem {
            states: states.iter().map(|s| s.to_string()).collect(),
            inputs: inputs.iter().map(|s| s.to_string()).collect(),
            a: self.a.select_rows(&si).select_columns(&si),
            b: self.b.select_rows(&si).select_columns(&ii),
        })
    }

    /// The subsystem without its decoupled states: states that influence no other remaining state
    /// (ignorable coordinates such as position, heading and wheel angles, then rates that only drive
    /// them, such as the forward speed) are removed one by one, and then the inputs that drive none of
    /// the remaining states. Entries below `1e-10 |A|` (or `|B|`) count as zero.
    pub fn coupled(&self) -> LinearSystem {
        let n = self.states.len();
        let tol_a = NEGLIGIBLE * self.a.norm();
        let mut keep: Vec<usize> = (0..n).collect();
        while let Some(pos) =
            keep.iter().position(|&j| keep.iter().all(|&i| i == j || self.a[(i, j)].abs() <= tol_a))
        {
            keep.remove(pos);
        }
        let tol_b = NEGLIGIBLE * self.b.norm();
        let inputs: Vec<usize> =
            (0..self.inputs.len()).filter(|&k| keep.iter().any(|&i| self.b[(i, k)].abs() > tol_b)).collect();
        LinearSystem {
            states: keep.iter().map(|&i| self.states[i].clone()).collect(),
            inputs: inputs.iter().map(|&k| self.inputs[k].clone()).collect(),
            a: self.a.select_rows(&keep).select_columns(&keep),
            b: self.b.select_rows(&keep).select_columns(&inputs),
        }
    }

    /// `M, C, K` of `M q'' + C q' + K q = f` for states `[q_1..q_n, u_1..u_n]` with `q' = u` and one
    /// input per coordinate acting as its generalised force.
    ///
    /// Then `A = [[0, I], [-M^-1 K, -M^-1 C]]` and `B = [[0], [M^-1]]`, so `M` is the inverse of the
    /// lower block of `B`, `C = -M A_22` and `K = -M A_21`. Fails, saying why, if the system is not of
    /// that form.
    pub fn canonical_second_order(&self) -> Result<SecondOrderSystem, RuntimeError> {
        let ns = self.states.len();
        if !ns.is_multiple_of(2) {
            return Err(RuntimeError::NotSecondOrder(format!("it has an odd number of states ({ns})")));
        }
        let n = ns / 2;
        if self.inputs.len() != n {
            return Err(RuntimeError::NotSecondOrder(format!(
                "it has {} inputs for {n} coordinates; select one input per coordinate",
                self.inputs.len()
            )));
        }
        let tol = NEGLIGIBLE * (1.0 + self.a.norm());
        for i in 0..n {
            for j in 0..ns {
                let expected = if j == n + i { 1.0 } else { 0.0 };
                if (self.a[(i, j)] - expected).abs() > tol {
                    return Err(RuntimeError::NotSecondOrder(format!(
                        "the rate of {} is not {} (A entry for {} is {})",
                        self.states[i],
                        self.states[n + i],
                        self.states[j],
                        self.a[(i, j)]
                    )));
                }
            }
            if let Some(j) = (0..n).find(|&j| self.b[(i, j)].abs() > tol) {
                return Err(RuntimeError::NotSecondOrder(format!(
                    "input {} drives the rate of coordinate {}",
                    self.inputs[j], self.states[i]
                )));
            }
        }
        let not_invertible =
            || RuntimeError::NotSecondOrder("the inputs do not act independently on the speeds".to_string());
        let mut lu = Lu::new(n);
        for i in 0..n {
            for j in 0..n {
                lu.a[i * n + j] = self.b[(n + i, j)];
            }
        }
        lu.scale_by_rows();
        lu.factor().map_err(|_| not_invertible())?;
        let mut m = DMatrix::identity(n, n);
        lu.solve_columns(&mut m);
        if first_non_finite(m.as_slice()).is_some() {
            return Err(not_invertible());
        }
        let c = -&m * self.a.view((n, n), (n, n));
        let k = -&m * self.a.view((n, 0), (n, n));
        Ok(SecondOrderSystem { coordinates: self.states[..n].to_vec(), inputs: self.inputs.clone(), m, c, k })
    }
}

/// LU of the columns `cols` of `mat`, each row judged against the whole row of `mat`.
fn factor_block(mat: &DMatrix<f64>, cols: &[usize]) -> Result<Lu, ()> {
    let n = cols.len();
    let mut lu = Lu::new(n);
    for i in 0..n {
        for (k, &c) in cols.iter().enumerate() {
            lu.a[i * n + k] = mat[(i, c)];
        }
        lu.scale[i] = mat.row(i).amax();
    }
    lu.factor().map_err(|_| ())?;
    Ok(lu)
}

/// Largest `|B u|_i / max(1, sum_j |B_ij u_j|)`.
fn velocity_residual(b: &[f64], u: &[f64]) -> f64 {
    if u.is_empty() {
        return 0.0;
    }
    b.chunks(u.len())
        .map(|row| {
            let value: f64 = row.iter().zip(u).map(|(b, u)| b * u).sum();
            let size: f64 = row.iter().zip(u).map(|(b, u)| (b * u).abs()).sum();
            value.abs() / size.max(1.0)
        })
        .fold(0.0, |m, v| if v.is_nan() { f64::NAN } else { m.max(v) })
}

/// Positions of `wanted` in `available`, failing on unknown or repeated names.
fn indices(kind: &'static str, wanted: &[&str], available: &[String]) -> Result<Vec<usize>, RuntimeError> {
    let mut out = Vec::with_capacity(wanted.len());
    for name in wanted {
        let i = available.iter().position(|s| s == name).ok_or_else(|| RuntimeError::UnknownName {
            kind,
            name: name.to_string(),
            available: available.to_vec(),
        })?;
        if out.contains(&i) {
            return Err(RuntimeError::InvalidArgument(format!("{kind} `{name}` is listed twice")));
        }
        out.push(i);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system() -> LinearSystem {
        // States [x, y, vx, vy]: y is driven by x but feeds nothing.
        LinearSystem {
            states: ["x", "y", "vx", "vy"].map(String::from).to_vec(),
            inputs: ["f", "g"].map(String::from).to_vec(),
            a: DMatrix::from_row_slice(
                4,
                4,
                &[0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 0.0, 1.0, -4.0, 0.0, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0],
            ),
            b: DMatrix::from_row_slice(4, 2, &[0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 1.0]),
        }
    }

    #[test]
    fn coupled_drops_states_that_feed_nothing_then_what_only_fed_them() {
        // y feeds nothing; vy then only feeds y; g only drives vy.
        let c = system().coupled();
        assert_eq!(c.states, ["x", "vx"]);
        assert_eq!(c.inputs, ["f"]);
        assert_eq!(c, system().select(&["x", "vx"], &["f"]).unwrap());
    }

    #[test]
    fn select_keeps_decoupled_states_in_the_order_given() {
        let s = system().select(&["vx", "x"], &["f"]).unwrap();
        assert_eq!(s.states, ["vx", "x"]);
        assert_eq!(s.a, DMatrix::from_row_slice(2, 2, &[-0.5, -4.0, 1.0, 0.0]));
        assert_eq!(s.b, DMatrix::from_row_slice(2, 1, &[0.5, 0.0]));
    }

    #[test]
    fn select_refuses_dishonest_reductions() {
        let err = system().select(&["y"], &[]).unwrap_err();
        assert!(
            matches!(&err, RuntimeError::CoupledState { dropped, kept, .. } if dropped == "x" && kept == "y")
        );
        assert!(err.to_string().contains("cannot drop state `x`"), "{err}");
        let err = system().select(&["z"], &[]).unwrap_err();
        assert_eq!(err.to_string(), "unknown state `z` (the states are: x, y, vx, vy)");
        let err = system().select(&["x", "vx"], &["h"]).unwrap_err();
        assert!(matches!(err, RuntimeError::UnknownName { kind: "input", .. }));
        let err = system().select(&["x", "x"], &[]).unwrap_err();
        assert!(matches!(err, RuntimeError::InvalidArgument(_)));
    }

    #[test]
    fn canonical_form_inverts_the_input_block() {
        // m x'' + c x' + k x = f with m = 2, c = 1, k = 8.
        let s = system().select(&["x", "vx"], &["f"]).unwrap();
        let so = s.canonical_second_order().unwrap();
        assert_eq!(so.coordinates, ["x"]);
        assert!((so.m[(0, 0)] - 2.0).abs() < 1e-15);
        assert!((so.c[(0, 0)] - 1.0).abs() < 1e-15);
        assert!((so.k[(0, 0)] - 8.0).abs() < 1e-15);
        let err = system().select(&["x", "vx"], &["g"]).unwrap().canonical_second_order().unwrap_err();
        assert!(matches!(err, RuntimeError::NotSecondOrder(_)), "{err}");
        let err = system().select(&["vx", "x"], &["f"]).unwrap().canonical_second_order().unwrap_err();
        assert!(err.to_string().contains("the rate of vx is not x"), "{err}");
    }
}
