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
use crate::model::{Jacobians, Model, ModelInfo};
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
    let mut lin = Linearizer::new(model);
    lin.linearize(model, q, u, r, p)?;
    Ok(lin.system())
}

/// Buffers for the linearisation of one model, so repeated linearisations (a sweep) do not
/// allocate: [`Linearizer::linearize`] fills `A` and `B`, read with [`Linearizer::a`] and
/// [`Linearizer::b`] or as a [`LinearSystem`].
///
/// The perturbations of the dependent speeds and accelerations are eliminated with the factors the
/// constrained accelerations already computed (`B_d`, `C = -B_d^-1 B_i` and `T^T M T`, see
/// [`accelerations`]), column by column of `A`, touching only the nonzero entries of each column's
/// `dq` and `du`; where that elimination is ill-conditioned the saddle-point matrix
/// `[[M, -B^T], [B, 0]]` is factored instead.
#[derive(Clone, Debug)]
pub struct Linearizer {
    info: &'static ModelInfo,
    ws: Workspace,
    qi: Vec<usize>,
    ui: Vec<usize>,
    fh: Vec<f64>,
    jh: Vec<f64>,
    bm: Vec<f64>,
    a0: Vec<f64>,
    lam0: Vec<f64>,
    kq: Vec<f64>,
    ku: Vec<f64>,
    rq: Vec<f64>,
    ru: Vec<f64>,
    rr: Vec<f64>,
    gq: Vec<f64>,
    cq: Vec<f64>,
    cu: Vec<f64>,
    lu_h: Lu,
    /// The dependent rows of `dq / dq_i` (nh x nqi).
    pq: Vec<f64>,
    /// Over the independent states (nx columns, row-major): the dependent rows of `du` (nc), the
    /// dependent accelerations' constraint part (nc), the dynamic residual (nu) and the reduced
    /// right-hand side (ni; also `ni x nr` for the inputs).
    d: Vec<f64>,
    dt: Vec<f64>,
    rhs: Vec<f64>,
    f: Vec<f64>,
    /// `A` (nx x nx) and `B` (nx x nr), row-major.
    a: Vec<f64>,
    b: Vec<f64>,
    /// Always take the saddle-point path (for tests comparing the two).
    saddle_point_only: bool,
    /// Never take the upright Jacobians (for tests comparing them with the general ones).
    general_jacobians_only: bool,
}

impl Linearizer {
    /// Buffers sized for `model`.
    pub fn new<M: Model + ?Sized>(model: &M) -> Linearizer {
        let info = model.info();
        let (nq, nu, nc, nh, nr) = (info.nq(), info.nu(), info.nc(), info.nh(), info.nr());
        let (qi, ui) = (info.independent_coordinates(), info.independent_speeds());
        let nx = qi.len() + ui.len();
        Linearizer {
            info,
            ws: Workspace::new(model),
            fh: vec![0.0; nh],
            jh: vec![0.0; nh * nq],
            bm: vec![0.0; nc * nu],
            a0: vec![0.0; nu],
            lam0: vec![0.0; nc],
            kq: vec![0.0; nq * nq],
            ku: vec![0.0; nq * nu],
            rq: vec![0.0; nu * nq],
            ru: vec![0.0; nu * nu],
            rr: vec![0.0; nu * nr],
            gq: vec![0.0; nc * nq],
            cq: vec![0.0; nc * nq],
            cu: vec![0.0; nc * nu],
            lu_h: Lu::new(nh),
            pq: vec![0.0; nh * qi.len()],
            d: vec![0.0; nc * nx],
            dt: vec![0.0; nc * nx],
            rhs: vec![0.0; nu * nx],
            f: vec![0.0; ui.len() * nx.max(nr)],
            a: vec![0.0; nx * nx],
            b: vec![0.0; nx * nr],
            saddle_point_only: false,
            general_jacobians_only: false,
            qi,
            ui,
        }
    }

    /// The model's metadata.
    pub fn info(&self) -> &'static ModelInfo {
        self.info
    }

    /// The workspace of the constrained dynamics inside, for solving an operating point with the
    /// same buffers ([`solve_configuration`](crate::solve_configuration),
    /// [`dependent_speeds`](crate::dependent_speeds)).
    pub fn workspace(&mut self) -> &mut Workspace {
        &mut self.ws
    }

    /// Take the saddle-point path even where the elimination through `B_d` is well-conditioned: the
    /// oracle tests compare the fast path with.
    #[doc(hidden)]
    pub fn set_saddle_point_only(&mut self, on: bool) {
        self.saddle_point_only = on;
    }

    /// Take the general Jacobians even at an upright motion: the oracle tests compare the upright
    /// ones with.
    #[doc(hidden)]
    pub fn set_general_jacobians_only(&mut self, on: bool) {
        self.general_jacobians_only = on;
    }

    /// The number of states, `nx` (independent coordinates, then independent speeds).
    pub fn states(&self) -> usize {
        self.qi.len() + self.ui.len()
    }

    /// `A` of the latest linearisation, `nx x nx` row-major, over the independent coordinates and
    /// then the independent speeds.
    pub fn a(&self) -> &[f64] {
        &self.a
    }

    /// `B` of the latest linearisation, `nx x nr` row-major.
    pub fn b(&self) -> &[f64] {
        &self.b
    }

    /// The latest linearisation with its state and input names.
    pub fn system(&self) -> LinearSystem {
        let info = self.info;
        let (nx, nr) = (self.states(), info.nr());
        let mut states = names(info.coordinates, &self.qi);
        states.extend(names(info.speeds, &self.ui));
        LinearSystem {
            states,
            inputs: info.inputs.iter().map(|v| v.name.to_string()).collect(),
            a: DMatrix::from_row_slice(nx, nx, &self.a),
            b: DMatrix::from_row_slice(nx, nr, &self.b),
        }
    }

    /// `C` of the latest linearisation: the model's linear outputs (`ModelInfo::linear_outputs`)
    /// over the independent states, `nl x nx`, from `output_jacobian` at `(q, u, p)`, which must be
    /// the operating point of that linearisation.
    pub fn output_matrix<M: Model + ?Sized>(
        &self,
        model: &M,
        q: &[f64],
        u: &[f64],
        p: &[f64],
    ) -> DMatrix<f64> {
        let info = self.info;
        let (nq, nu, nl, nx) = (info.nq(), info.nu(), info.linear_outputs.len(), self.states());
        let (mut yq, mut yu) = (vec![0.0; nl * nq], vec![0.0; nl * nu]);
        model.output_jacobian(q, u, p, &mut yq, &mut yu);
        let (qd, ud) = (info.dependent_coordinates, info.dependent_speeds);
        let basis = Basis { qi: &self.qi, ui: &self.ui, qd, ud, pq: &self.pq, d: &self.d };
        let mut c = vec![0.0; nl * nx];
        for i in 0..nl {
            basis.apply(&yq[i * nq..(i + 1) * nq], &yu[i * nu..(i + 1) * nu], &mut c[i * nx..(i + 1) * nx]);
        }
        DMatrix::from_row_slice(nl, nx, &c)
    }

    /// The rows and columns `states` of `A` and the rows `states` and columns `inputs` of `B`
    /// (indices into the states and inputs), written into `a` and `b`, after checking as
    /// [`LinearSystem::select`] does that no dropped state feeds a kept one.
    pub fn select_into(
        &self,
        states: &[usize],
        inputs: &[usize],
        a: &mut DMatrix<f64>,
        b: &mut DMatrix<f64>,
    ) -> Result<(), RuntimeError> {
        let nqi = self.qi.len();
        let info = self.info;
        let name = |i: usize| {
            if i < nqi {
                info.coordinates[self.qi[i]].name.to_string()
            } else {
                info.speeds[self.ui[i - nqi]].name.to_string()
            }
        };
        select_matrices(&self.a, &self.b, info.nr(), states, inputs, name, a, b)
    }

    /// Linearises `model` (the model these buffers were made for) about `(q, u, r)`, which must
    /// satisfy the constraints.
    pub fn linearize<M: Model + ?Sized>(
        &mut self,
        model: &M,
        q: &[f64],
        u: &[f64],
        r: &[f64],
        p: &[f64],
    ) -> Result<(), RuntimeError> {
        let info = model.info();
        self.ws.check(info)?;
        check_len("q", q, info.nq())?;
        check_len("u", u, info.nu())?;
        check_len("r", r, info.nr())?;
        check_len("p", p, info.np())?;
        self.check_operating_point(model, q, u, p)?;
        self.operating_accelerations(model, q, u, r, p)?;
        self.jacobians(model, q, u, r, p)?;
        self.dependent_coordinate_rows(info)?;
        if !self.ws.eliminated || self.saddle_point_only {
            return self.saddle_point(info);
        }
        self.dependent_speed_rows(info);
        self.kinematic_rows(info);
        self.dynamic_rows(info);
        self.input_matrix(info);
        Ok(())
    }

    /// Fails unless the operating point lies on the constraint manifold (`f_h(q) = 0`, `B(q) u = 0`);
    /// leaves `f_h`, `J_h` and `B` in the buffers.
    fn check_operating_point<M: Model + ?Sized>(
        &mut self,
        model: &M,
        q: &[f64],
        u: &[f64],
        p: &[f64],
    ) -> Result<(), RuntimeError> {
        model.holonomic(q, p, &mut self.fh);
        model.holonomic_jacobian(q, p, &mut self.jh);
        let residual = max_abs(&self.fh) / residual_scale(&self.jh, q);
        if residual.is_nan() || residual > CONSISTENCY {
            return Err(RuntimeError::InconsistentOperatingPoint { constraint: "holonomic", residual });
        }
        model.constraint_matrix(q, p, &mut self.bm);
        let residual = velocity_residual(&self.bm, u);
        if residual.is_nan() || residual > CONSISTENCY {
            return Err(RuntimeError::InconsistentOperatingPoint { constraint: "velocity", residual });
        }
        Ok(())
    }

    /// The constrained accelerations `a0` and multipliers `lam0` at the operating point.
    fn operating_accelerations<M: Model + ?Sized>(
        &mut self,
        model: &M,
        q: &[f64],
        u: &[f64],
        r: &[f64],
        p: &[f64],
    ) -> Result<(), RuntimeError> {
        let (a0, lam0) = accelerations(model, q, u, r, p, &mut self.ws)?;
        self.a0.copy_from_slice(a0);
        self.lam0.copy_from_slice(lam0);
        Ok(())
    }

    /// The Jacobians at the operating point (the upright ones about an upright motion, where most
    /// terms vanish), checked finite.
    fn jacobians<M: Model + ?Sized>(
        &mut self,
        model: &M,
        q: &[f64],
        u: &[f64],
        r: &[f64],
        p: &[f64],
    ) -> Result<(), RuntimeError> {
        let info = model.info();
        let jacobians = Jacobians {
            kq: &mut self.kq,
            ku: &mut self.ku,
            rq: &mut self.rq,
            ru: &mut self.ru,
            rr: &mut self.rr,
            gq: &mut self.gq,
            cq: &mut self.cq,
            cu: &mut self.cu,
        };
        let upright = !self.general_jacobians_only
            && info.is_upright(q, u)
            && model.upright_jacobians(q, u, &self.a0, &self.lam0, r, p, jacobians);
        if !upright {
            model.kinematics_jacobian(q, u, p, &mut self.kq, &mut self.ku);
            model.dynamics_jacobian(
                q,
                u,
                &self.a0,
                &self.lam0,
                r,
                p,
                &mut self.rq,
                &mut self.ru,
                &mut self.rr,
            );
            model.velocity_constraint_jacobian(q, u, p, &mut self.gq);
            model.acceleration_constraint_jacobian(q, u, &self.a0, p, &mut self.cq, &mut self.cu);
        }
        for (values, what) in [
            (&self.jh, "holonomic_jacobian"),
            (&self.kq, "kinematics_jacobian"),
            (&self.ku, "kinematics_jacobian"),
            (&self.rq, "dynamics_jacobian"),
            (&self.ru, "dynamics_jacobian"),
            (&self.rr, "dynamics_jacobian"),
            (&self.gq, "velocity_constraint_jacobian"),
            (&self.cq, "acceleration_constraint_jacobian"),
            (&self.cu, "acceleration_constraint_jacobian"),
        ] {
            if first_non_finite(values).is_some() {
                return Err(RuntimeError::NonFinite { quantity: "Jacobian from", name: what.into() });
            }
        }
        Ok(())
    }

    /// The dependent rows of `dq = Pq dq_i` into `pq`, from the holonomic constraints'
    /// `J_d dq_d = -J_i dq_i`.
    fn dependent_coordinate_rows(&mut self, info: &ModelInfo) -> Result<(), RuntimeError> {
        let (nq, nh) = (info.nq(), info.nh());
        let qd = info.dependent_coordinates;
        let nqi = self.qi.len();
        if nh > 0 {
            for i in 0..nh {
                let row = &self.jh[i * nq..(i + 1) * nq];
                for (k, &d) in qd.iter().enumerate() {
                    self.lu_h.a[i * nh + k] = row[d];
                }
                self.lu_h.scale[i] = row.iter().fold(0.0, |m, v| f64::max(m, v.abs()));
                for (j, &c) in self.qi.iter().enumerate() {
                    self.pq[i * nqi + j] = -row[c];
                }
            }
            self.lu_h.factor().map_err(|_| RuntimeError::SingularHolonomicJacobian {
                coordinates: names(info.coordinates, qd),
            })?;
            self.lu_h.solve_rows(&mut self.pq, nqi);
        }
        Ok(())
    }

    /// The dependent rows `[W, C]` of `du` over the independent states into `d`, through the
    /// elimination's factors of `B_d` and `C`.
    fn dependent_speed_rows(&mut self, info: &ModelInfo) {
        // With the independent states x = [dq_i; du_i]: dq = [I, 0; pq, 0] x on the rows [qi; qd],
        // and du = [0, I; W, C] x on the rows [ui; ud], where W = -B_d^-1 G_q Pq (the dependent speeds
        // a change of configuration takes, from B_d du_d = -G_q dq) and C = -B_d^-1 B_i. `d` holds the
        // dependent rows of du, [W, C] (nc x nx).
        let (nq, nc) = (info.nq(), info.nc());
        let qd = info.dependent_coordinates;
        let (nqi, nui) = (self.qi.len(), self.ui.len());
        let nx = nqi + nui;
        let d = &mut self.d;
        for k in 0..nc {
            let row = &mut d[k * nx..(k + 1) * nx];
            for (j, &c) in self.qi.iter().enumerate() {
                row[j] = self.gq[k * nq + c];
            }
            row[nqi..].fill(0.0);
            for (h, &dep) in qd.iter().enumerate() {
                axpy(self.gq[k * nq + dep], &self.pq[h * nqi..(h + 1) * nqi], &mut row[..nqi]);
            }
        }
        if nc > 0 {
            self.ws.lu_c.solve_rows(d, nx);
        }
        let cmat = &self.ws.cmat;
        for k in 0..nc {
            let row = &mut d[k * nx..(k + 1) * nx];
            for v in &mut row[..nqi] {
                *v = -*v;
            }
            row[nqi..].copy_from_slice(&cmat[k * nui..(k + 1) * nui]);
        }
    }

    /// The rows of `A` for the independent coordinates: their rates `K_q dq + K_u du`.
    fn kinematic_rows(&mut self, info: &ModelInfo) {
        let (nq, nu) = (info.nq(), info.nu());
        let (qd, ud) = (info.dependent_coordinates, info.dependent_speeds);
        let nx = self.states();
        let basis = Basis { qi: &self.qi, ui: &self.ui, qd, ud, pq: &self.pq, d: &self.d };
        for (row, &i) in self.qi.iter().enumerate() {
            let out = &mut self.a[row * nx..(row + 1) * nx];
            basis.apply(&self.kq[i * nq..(i + 1) * nq], &self.ku[i * nu..(i + 1) * nu], out);
        }
    }

    /// The rows of `A` for the independent speeds: their accelerations, with `da = T da_i + dt`,
    /// `dt_d = -B_d^-1 (C_q dq + C_u du)` and `T^T M T da_i = -T^T (R_q dq + R_u du + M dt)`.
    fn dynamic_rows(&mut self, info: &ModelInfo) {
        let (nq, nu, nc) = (info.nq(), info.nu(), info.nc());
        let (qd, ud) = (info.dependent_coordinates, info.dependent_speeds);
        let (nqi, nui) = (self.qi.len(), self.ui.len());
        let nx = nqi + nui;
        let basis = Basis { qi: &self.qi, ui: &self.ui, qd, ud, pq: &self.pq, d: &self.d };
        let dt = &mut self.dt;
        for k in 0..nc {
            let out = &mut dt[k * nx..(k + 1) * nx];
            basis.apply(&self.cq[k * nq..(k + 1) * nq], &self.cu[k * nu..(k + 1) * nu], out);
        }
        if nc > 0 {
            self.ws.lu_c.solve_rows(dt, nx);
        }
        let mass = &self.ws.mass;
        let rhs = &mut self.rhs;
        for i in 0..nu {
            let out = &mut rhs[i * nx..(i + 1) * nx];
            basis.apply(&self.rq[i * nq..(i + 1) * nq], &self.ru[i * nu..(i + 1) * nu], out);
            for (k, &dep) in ud.iter().enumerate() {
                // dt carries the opposite sign until here.
                axpy(-mass[i * nu + dep], &dt[k * nx..(k + 1) * nx], out);
            }
        }
        reduce(rhs, nx, &self.ui, ud, &self.ws.cmat, &mut self.f);
        if nui > 0 {
            self.ws.lu_r.solve_rows(&mut self.f, nx);
        }
        for k in 0..nui {
            for (a, f) in self.a[(nqi + k) * nx..(nqi + k + 1) * nx].iter_mut().zip(&self.f[k * nx..]) {
                *a = -f;
            }
        }
    }

    /// `B`: the inputs drive the independent accelerations only, through `T^T M T da_i = -T^T R_r dr`.
    fn input_matrix(&mut self, info: &ModelInfo) {
        let nr = info.nr();
        let ud = info.dependent_speeds;
        let (nqi, nui) = (self.qi.len(), self.ui.len());
        self.b.fill(0.0);
        if nr > 0 {
            reduce(&self.rr, nr, &self.ui, ud, &self.ws.cmat, &mut self.f);
            if nui > 0 {
                self.ws.lu_r.solve_rows(&mut self.f[..nui * nr], nr);
            }
            for k in 0..nui {
                for (b, f) in self.b[(nqi + k) * nr..(nqi + k + 1) * nr].iter_mut().zip(&self.f[k * nr..]) {
                    *b = -f;
                }
            }
        }
    }

    /// `A` and `B` through the saddle-point matrix `[[M, -B^T], [B, 0]]`, where the elimination
    /// through `B_d` was ill-conditioned at the operating point (the accelerations took that path
    /// too); `pq` and the Jacobians are already in the buffers.
    fn saddle_point(&mut self, info: &ModelInfo) -> Result<(), RuntimeError> {
        let (nq, nu, nc, nr) = (info.nq(), info.nu(), info.nc(), info.nr());
        let (qd, ud) = (info.dependent_coordinates, info.dependent_speeds);
        let (qi, ui) = (&self.qi, &self.ui);
        let (nqi, nui) = (qi.len(), ui.len());
        let nx = nqi + nui;
        let bm = DMatrix::from_row_slice(nc, nu, &self.bm);
        let kq = DMatrix::from_row_slice(nq, nq, &self.kq);
        let ku = DMatrix::from_row_slice(nq, nu, &self.ku);
        let rq = DMatrix::from_row_slice(nu, nq, &self.rq);
        let ru = DMatrix::from_row_slice(nu, nu, &self.ru);
        let rr = DMatrix::from_row_slice(nu, nr, &self.rr);
        let gq = DMatrix::from_row_slice(nc, nq, &self.gq);
        let cq = DMatrix::from_row_slice(nc, nq, &self.cq);
        let cu = DMatrix::from_row_slice(nc, nu, &self.cu);

        let mut pq = DMatrix::zeros(nq, nqi);
        for (col, &i) in qi.iter().enumerate() {
            pq[(i, col)] = 1.0;
        }
        for (k, &d) in qd.iter().enumerate() {
            for col in 0..nqi {
                pq[(d, col)] = self.pq[k * nqi + col];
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
            let mut x = -bm.select_columns(ui);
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

        // [M -B^T; B 0] [da; dlam] = -[R_q dq + R_u du + R_r dr; C_q dq + C_u du].
        let n = nu + nc;
        // The accelerations factored this matrix where they took the saddle point; the oracle path
        // of the tests factors it here.
        if self.ws.eliminated {
            crate::dynamics::factor_saddle_point(info, &mut self.ws)?;
        }
        let saddle = &self.ws.lu_s;
        let mut rhs_x = DMatrix::zeros(n, nx);
        rhs_x.rows_mut(0, nu).copy_from(&-(&rq * &dq_x + &ru * &du_x));
        rhs_x.rows_mut(nu, nc).copy_from(&-(&cq * &dq_x + &cu * &du_x));
        let mut rhs_r = DMatrix::zeros(n, nr);
        rhs_r.rows_mut(0, nu).copy_from(&-&rr);
        saddle.solve_columns(&mut rhs_x);
        saddle.solve_columns(&mut rhs_r);

        // The dependent rows of du, as the elimination's path leaves them, for `output_matrix`.
        for (k, &dep) in ud.iter().enumerate() {
            for col in 0..nx {
                self.d[k * nx + col] = du_x[(dep, col)];
            }
        }
        let qdot_x = &kq * &dq_x + &ku * &du_x;
        self.b.fill(0.0);
        for (row, &i) in qi.iter().enumerate() {
            for col in 0..nx {
                self.a[row * nx + col] = qdot_x[(i, col)];
            }
        }
        for (k, &i) in ui.iter().enumerate() {
            for col in 0..nx {
                self.a[(nqi + k) * nx + col] = rhs_x[(i, col)];
            }
            for col in 0..nr {
                self.b[(nqi + k) * nr + col] = rhs_r[(i, col)];
            }
        }
        Ok(())
    }
}

/// The perturbations of every coordinate and speed in terms of the independent states (see
/// [`Linearizer::linearize`]).
struct Basis<'a> {
    qi: &'a [usize],
    ui: &'a [usize],
    qd: &'a [usize],
    ud: &'a [usize],
    /// Dependent rows of `dq` (nh x nqi) and of `du` (nc x nx), row-major.
    pq: &'a [f64],
    d: &'a [f64],
}

impl Basis<'_> {
    /// `out = x dq + y du` as a row over the independent states, for one row `x` of a Jacobian with
    /// respect to `q` and the same row `y` with respect to `u`.
    fn apply(&self, x: &[f64], y: &[f64], out: &mut [f64]) {
        let (nqi, nx) = (self.qi.len(), out.len());
        for (o, &c) in out.iter_mut().zip(self.qi) {
            *o = x[c];
        }
        for (o, &c) in out[nqi..].iter_mut().zip(self.ui) {
            *o = y[c];
        }
        for (h, &dep) in self.qd.iter().enumerate() {
            axpy(x[dep], &self.pq[h * nqi..(h + 1) * nqi], &mut out[..nqi]);
        }
        for (k, &dep) in self.ud.iter().enumerate() {
            axpy(y[dep], &self.d[k * nx..(k + 1) * nx], out);
        }
    }
}

/// `y += alpha x`.
fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    if alpha != 0.0 {
        for (y, x) in y.iter_mut().zip(x) {
            *y += alpha * x;
        }
    }
}

/// `f = T^T rhs` for `T = [I; C]` over the independent speeds `ui` and the dependent ones `ud`:
/// `rhs` is `nu x m` and `f` `ni x m`, row-major; `C` is `nc x ni`.
fn reduce(rhs: &[f64], m: usize, ui: &[usize], ud: &[usize], cmat: &[f64], f: &mut [f64]) {
    let ni = ui.len();
    for (a, &i) in ui.iter().enumerate() {
        let out = &mut f[a * m..(a + 1) * m];
        out.copy_from_slice(&rhs[i * m..(i + 1) * m]);
        for (k, &dep) in ud.iter().enumerate() {
            axpy(cmat[k * ni + a], &rhs[dep * m..(dep + 1) * m], out);
        }
    }
}

/// The rows and columns `states` of the `nx x nx` row-major `a_full` and the rows `states` and
/// columns `inputs` of the `nx x nr` row-major `b_full`, written into `a` and `b`, after checking as
/// [`LinearSystem::select`] does that no dropped state feeds a kept one (`name` names a state by
/// its index, for the error).
#[allow(clippy::too_many_arguments)]
fn select_matrices(
    a_full: &[f64],
    b_full: &[f64],
    nr: usize,
    states: &[usize],
    inputs: &[usize],
    name: impl Fn(usize) -> String,
    a: &mut DMatrix<f64>,
    b: &mut DMatrix<f64>,
) -> Result<(), RuntimeError> {
    let nx = (a_full.len() as f64).sqrt() as usize;
    if nx * nx != a_full.len() || b_full.len() != nx * nr {
        return Err(RuntimeError::InvalidArgument(format!(
            "A has {} entries and B {}: not nx x nx and nx x {nr}",
            a_full.len(),
            b_full.len()
        )));
    }
    if let Some(&bad) = states.iter().find(|&&i| i >= nx).or_else(|| inputs.iter().find(|&&k| k >= nr)) {
        return Err(RuntimeError::InvalidArgument(format!("index {bad} is out of range")));
    }
    check_coupling(nx, |i, j| a_full[i * nx + j], states, name)?;
    let (ns, ni) = (states.len(), inputs.len());
    if a.shape() != (ns, ns) {
        *a = DMatrix::zeros(ns, ns);
    }
    if b.shape() != (ns, ni) {
        *b = DMatrix::zeros(ns, ni);
    }
    for (r, &i) in states.iter().enumerate() {
        for (c, &j) in states.iter().enumerate() {
            a[(r, c)] = a_full[i * nx + j];
        }
        for (c, &k) in inputs.iter().enumerate() {
            b[(r, c)] = b_full[i * nr + k];
        }
    }
    Ok(())
}

/// Fails with [`RuntimeError::CoupledState`] if a state outside `kept` feeds one in it (an entry
/// `A[kept, dropped]` above `1e-10 |A|`, `|A|` the Frobenius norm of the `n x n` matrix `a`).
fn check_coupling(
    n: usize,
    a: impl Fn(usize, usize) -> f64,
    kept: &[usize],
    name: impl Fn(usize) -> String,
) -> Result<(), RuntimeError> {
    // Column by column, as nalgebra's `norm` sums.
    let norm =
        (0..n).flat_map(|j| (0..n).map(move |i| (i, j))).map(|(i, j)| a(i, j).powi(2)).sum::<f64>().sqrt();
    for &k in kept {
        for d in (0..n).filter(|d| !kept.contains(d)) {
            let value = a(k, d);
            if value.abs() > NEGLIGIBLE * norm {
                return Err(RuntimeError::CoupledState { dropped: name(d), kept: name(k), value, norm });
            }
        }
    }
    Ok(())
}

impl LinearSystem {
    /// The subsystem of the named states and inputs, in the order given.
    ///
    /// Fails if a name is unknown or repeated, or if a dropped state feeds a kept one (an entry
    /// `A[kept, dropped]` above `1e-10 |A|`), so the reduction never silently changes the dynamics.
    pub fn select(&self, states: &[&str], inputs: &[&str]) -> Result<LinearSystem, RuntimeError> {
        let si = indices("state", states, &self.states)?;
        let ii = indices("input", inputs, &self.inputs)?;
        check_coupling(self.states.len(), |i, j| self.a[(i, j)], &si, |i| self.states[i].clone())?;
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
