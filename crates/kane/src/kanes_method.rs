//! Kane's method: from bodies, loads and constraints to the equation set.
//!
//! The result is left unreduced, as the runtime wants it (ARCHITECTURE.md, the `EquationSet` invariant):
//! `M(q) u' = F(q, u, r)` over all speeds, `B(q) u = 0` (differentiated holonomic constraints first,
//! then the nonholonomic ones), `B u' + b(q, u) = 0`, and `f_h(q) = 0`. No symbolic inversion or
//! elimination is done, so generated code never divides by a pivot that can vanish.

use crate::arena::Expr;
use crate::body::{Load, Particle, RigidBody};
use crate::error::MechanicsError;
use crate::frame::ReferenceFrame;
use crate::subs::Substitution;
use crate::symbols::name_of;
use crate::vector::Vector;
use std::collections::HashSet;

/// A matrix of expressions, as rows.
pub type ExprMatrix = Vec<Vec<Expr>>;

/// The description of a system for Kane's method.
pub struct KanesMethod {
    frame: ReferenceFrame,
    coordinates: Vec<Expr>,
    dependent_coordinates: Vec<Expr>,
    speeds: Vec<Expr>,
    dependent_speeds: Vec<Expr>,
    kinematics: Vec<(Expr, Expr)>,
    holonomic: Vec<Expr>,
    nonholonomic: Vec<Expr>,
    bodies: Vec<RigidBody>,
    particles: Vec<Particle>,
    loads: Vec<Load>,
    inputs: Vec<Expr>,
    parameters: Vec<Expr>,
}

/// Kane's equations of a system, unreduced (see the module documentation). Matrices are row vectors.
#[derive(Clone, Debug)]
pub struct EquationSet {
    /// All generalised coordinates, in order.
    pub coordinates: Vec<Expr>,
    /// Indices of the dependent coordinates.
    pub dependent_coordinates: Vec<usize>,
    /// All generalised speeds, in order.
    pub speeds: Vec<Expr>,
    /// Indices of the dependent speeds.
    pub dependent_speeds: Vec<usize>,
    /// Specified inputs.
    pub inputs: Vec<Expr>,
    /// Constant parameters.
    pub parameters: Vec<Expr>,
    /// `q'` for each coordinate.
    pub kinematics: Vec<Expr>,
    /// `M(q)`, `nu x nu`.
    pub mass_matrix: Vec<Vec<Expr>>,
    /// `F(q, u, r)`.
    pub forcing: Vec<Expr>,
    /// `B(q)`, `nc x nu`.
    pub constraint_matrix: Vec<Vec<Expr>>,
    /// `b(q, u)` with `B u' + b = 0`.
    pub constraint_bias: Vec<Expr>,
    /// `f_h(q)`.
    pub holonomic: Vec<Expr>,
}

fn jacobian(f: &[Expr], x: &[Expr]) -> Vec<Vec<Expr>> {
    f.iter().map(|fi| x.iter().map(|&xj| fi.diff(xj)).collect()).collect()
}

impl KanesMethod {
    /// Start a description in the inertial frame `frame`.
    pub fn new(frame: ReferenceFrame) -> KanesMethod {
        KanesMethod {
            frame,
            coordinates: Vec::new(),
            dependent_coordinates: Vec::new(),
            speeds: Vec::new(),
            dependent_speeds: Vec::new(),
            kinematics: Vec::new(),
            holonomic: Vec::new(),
            nonholonomic: Vec::new(),
            bodies: Vec::new(),
            particles: Vec::new(),
            loads: Vec::new(),
            inputs: Vec::new(),
            parameters: Vec::new(),
        }
    }

    /// All generalised coordinates in order, and which of them are dependent.
    pub fn coordinates(&mut self, all: &[Expr], dependent: &[Expr]) -> &mut Self {
        self.coordinates = all.to_vec();
        self.dependent_coordinates = dependent.to_vec();
        self
    }

    /// All generalised speeds in order, and which of them are dependent.
    pub fn speeds(&mut self, all: &[Expr], dependent: &[Expr]) -> &mut Self {
        self.speeds = all.to_vec();
        self.dependent_speeds = dependent.to_vec();
        self
    }

    /// Kinematic differential equation `q' = rhs(q, u)`.
    pub fn kinematic(&mut self, q: Expr, rhs: Expr) -> &mut Self {
        self.kinematics.push((q, rhs));
        self
    }

    /// Holonomic constraint `f(q) = 0`.
    pub fn holonomic(&mut self, f: Expr) -> &mut Self {
        self.holonomic.push(f);
        self
    }

    /// Velocity (nonholonomic) constraint, linear in the speeds (coordinate rates are replaced by the
    /// kinematic equations).
    pub fn nonholonomic(&mut self, c: Expr) -> &mut Self {
        self.nonholonomic.push(c);
        self
    }

    /// Add a rigid body.
    pub fn body(&mut self, b: RigidBody) -> &mut Self {
        self.bodies.push(b);
        self
    }

    /// Add a particle.
    pub fn particle(&mut self, p: Particle) -> &mut Self {
        self.particles.push(p);
        self
    }

    /// Add a load.
    pub fn load(&mut self, l: Load) -> &mut Self {
        self.loads.push(l);
        self
    }

    /// Specified inputs (dynamic symbols such as applied torques).
    pub fn inputs(&mut self, r: &[Expr]) -> &mut Self {
        self.inputs = r.to_vec();
        self
    }

    /// Constant parameters, in the order the generated code will take them.
    pub fn parameters(&mut self, p: &[Expr]) -> &mut Self {
        self.parameters = p.to_vec();
        self
    }

    /// The inertial frame.
    pub fn frame(&self) -> ReferenceFrame {
        self.frame
    }

    /// Derive the equation set.
    pub fn equations(&self) -> Result<EquationSet, MechanicsError> {
        let (dependent_coordinates, dependent_speeds) = self.dependent_indices()?;
        let kinematics = self.kinematics_in_coordinate_order()?;
        let (mut kde, mut drop_udot) = self.substitutions(&kinematics);
        let (constraint_matrix, constraint_bias) = self.velocity_constraints(&mut kde, &mut drop_udot)?;
        let (mass_matrix, forcing) = self.mass_matrix_and_forcing(&mut kde, &mut drop_udot)?;
        let eqs = EquationSet {
            coordinates: self.coordinates.clone(),
            dependent_coordinates,
            speeds: self.speeds.clone(),
            dependent_speeds,
            inputs: self.inputs.clone(),
            parameters: self.parameters.clone(),
            kinematics,
            mass_matrix,
            forcing,
            constraint_matrix,
            constraint_bias,
            holonomic: self.holonomic.clone(),
        };
        eqs.check_symbols()?;
        Ok(eqs)
    }

    /// The indices of the dependent coordinates and speeds, checked against the numbers of
    /// holonomic and of all velocity constraints.
    fn dependent_indices(&self) -> Result<(Vec<usize>, Vec<usize>), MechanicsError> {
        let index_of = |list: &[Expr], x: Expr| list.iter().position(|&y| y == x);
        let dependent_coordinates: Vec<usize> =
            self.dependent_coordinates.iter().filter_map(|&q| index_of(&self.coordinates, q)).collect();
        let dependent_speeds: Vec<usize> =
            self.dependent_speeds.iter().filter_map(|&u| index_of(&self.speeds, u)).collect();
        if dependent_coordinates.len() != self.holonomic.len() {
            return Err(MechanicsError::CountMismatch {
                what: "holonomic constraints",
                count: dependent_coordinates.len(),
                kind: "coordinates",
                constraints: self.holonomic.len(),
            });
        }
        let nc = self.holonomic.len() + self.nonholonomic.len();
        if dependent_speeds.len() != nc {
            return Err(MechanicsError::CountMismatch {
                what: "velocity constraints",
                count: dependent_speeds.len(),
                kind: "speeds",
                constraints: nc,
            });
        }
        Ok((dependent_coordinates, dependent_speeds))
    }

    /// The kinematic differential equations' right-hand sides, one per coordinate in its order. A
    /// right-hand side may use other coordinates' rates (a tyre's relaxed slip, the velocity of its
    /// contact point): they are replaced by theirs, once.
    fn kinematics_in_coordinate_order(&self) -> Result<Vec<Expr>, MechanicsError> {
        let mut kinematics = Vec::with_capacity(self.coordinates.len());
        for &q in &self.coordinates {
            match self.kinematics.iter().find(|k| k.0 == q) {
                Some(k) => kinematics.push(k.1),
                None => return Err(MechanicsError::MissingKinematics(name_of(q))),
            }
        }
        let rates: Vec<(Expr, Expr)> =
            self.coordinates.iter().map(|q| q.dt()).zip(kinematics.iter().copied()).collect();
        Ok(kinematics.iter().map(|k| k.subs(&rates)).collect())
    }

    /// The substitutions of `q'` by the kinematic differential equations and of every `u'` by zero
    /// (what is left of an acceleration is its velocity-dependent part).
    fn substitutions(&self, kinematics: &[Expr]) -> (Substitution, Substitution) {
        let pairs: Vec<(Expr, Expr)> =
            self.coordinates.iter().map(|q| q.dt()).zip(kinematics.iter().copied()).collect();
        let kde = Substitution::new(&pairs);
        let udots: Vec<Expr> = self.speeds.iter().map(|u| u.dt()).collect();
        let no_udot: Vec<(Expr, Expr)> = udots.iter().map(|&a| (a, Expr::zero())).collect();
        (kde, Substitution::new(&no_udot))
    }

    /// `B` and `b` of the velocity constraints (the differentiated holonomic ones, then the
    /// nonholonomic ones), each checked linear in the speeds with no remainder.
    fn velocity_constraints(
        &self,
        kde: &mut Substitution,
        drop_udot: &mut Substitution,
    ) -> Result<(ExprMatrix, Vec<Expr>), MechanicsError> {
        let nc = self.holonomic.len() + self.nonholonomic.len();
        let mut rows: Vec<Expr> = self.holonomic.iter().map(|f| kde.apply(f.dt())).collect();
        rows.extend(self.nonholonomic.iter().map(|&c| kde.apply(c)));
        let zero_speeds: Vec<(Expr, Expr)> = self.speeds.iter().map(|&u| (u, Expr::zero())).collect();
        let mut constraint_matrix = Vec::with_capacity(nc);
        let mut constraint_bias = Vec::with_capacity(nc);
        let nh = self.holonomic.len();
        let describe = |index: usize| {
            if index < nh {
                format!("the time derivative of holonomic constraint {}", index + 1)
            } else {
                format!("nonholonomic constraint {}", index - nh + 1)
            }
        };
        for (index, &c) in rows.iter().enumerate() {
            let row: Vec<Expr> = self.speeds.iter().map(|&u| c.diff(u)).collect();
            for (j, coef) in row.iter().enumerate() {
                if let Some(&other) = self.speeds.iter().find(|&&u| coef.depends_on(u)) {
                    return Err(MechanicsError::NonlinearConstraint {
                        constraint: describe(index),
                        speed: name_of(self.speeds[j]),
                        other: name_of(other),
                    });
                }
            }
            let remainder = c.subs(&zero_speeds);
            if !remainder.is_zero() {
                return Err(MechanicsError::AffineConstraint {
                    constraint: describe(index),
                    remainder: remainder.to_string(),
                });
            }
            constraint_bias.push(drop_udot.apply(kde.apply(c.dt())));
            constraint_matrix.push(row);
        }
        Ok((constraint_matrix, constraint_bias))
    }

    /// The generalised inertia matrix `M` and forces `F` over all speeds: the bodies' and particles'
    /// translational terms, the bodies' rotational terms, then the loads.
    fn mass_matrix_and_forcing(
        &self,
        kde: &mut Substitution,
        drop_udot: &mut Substitution,
    ) -> Result<(ExprMatrix, Vec<Expr>), MechanicsError> {
        let n = self.frame;
        let mut terms = Terms::new(self.speeds.len());
        let frames = ReferenceFrame::all();
        for b in &self.bodies {
            let v = b.mass_center.vel(n)?.subs(kde);
            self.translational(b.mass, v, &frames, kde, drop_udot, &mut terms)?;
        }
        for p in &self.particles {
            let v = p.point.vel(n)?.subs(kde);
            self.translational(p.mass, v, &frames, kde, drop_udot, &mut terms)?;
        }
        for b in &self.bodies {
            self.rotational(b, kde, drop_udot, &mut terms)?;
        }
        for load in &self.loads {
            self.active(load, kde, &mut terms)?;
        }
        Ok(terms.sum())
    }

    /// The partial velocities (or angular velocities) `dv/du_r` of `v`, one per speed.
    fn partials(&self, v: &Vector) -> Vec<Vector> {
        self.speeds.iter().map(|&u| v.diff(u)).collect()
    }

    /// The terms of a mass `m` moving at `v`: `m v_r . v_s` in `M` and `-m a0 . v_r` in `F` (`a0` the
    /// acceleration without its `u'` terms, which `M` carries), in the one frame of `frames` where
    /// they cost the fewest operations, so every dot product is three multiplications.
    fn translational(
        &self,
        m: Expr,
        v: Vector,
        frames: &[ReferenceFrame],
        kde: &mut Substitution,
        drop_udot: &mut Substitution,
        terms: &mut Terms,
    ) -> Result<(), MechanicsError> {
        let nu = self.speeds.len();
        let acc0 = v.dt(self.frame)?.subs(kde).subs(drop_udot);
        let vr = self.partials(&v);
        let mut best: Option<(usize, Vector, Vec<Vector>)> = None;
        for &x in frames {
            let (Ok(a), Ok(p)) =
                (acc0.express(x), vr.iter().map(|w| w.express(x)).collect::<Result<Vec<_>, _>>())
            else {
                continue;
            };
            let mut all: Vec<Expr> = a.components(x).to_vec();
            all.extend(p.iter().flat_map(|w| w.components(x)));
            let cost = crate::count_ops(&all);
            if best.as_ref().is_none_or(|b| cost < b.0) {
                best = Some((cost, a, p));
            }
        }
        let (_, acc0, vr) = best.expect("the inertial frame is always a candidate");
        for r in 0..nu {
            if vr[r].is_zero() {
                continue;
            }
            for s in r..nu {
                if !vr[s].is_zero() {
                    terms.mass[r][s].push(m * vr[r].dot(&vr[s])?);
                }
            }
            terms.force[r].push(-(m * acc0.dot(&vr[r])?));
        }
        Ok(())
    }

    /// The rotational terms of body `b`: `w_s . I w_r` in `M` and `-(I alpha0 + w x I w) . w_r` in
    /// `F` (`alpha0` without its `u'` terms), everything in the inertia's frame.
    fn rotational(
        &self,
        b: &RigidBody,
        kde: &mut Substitution,
        drop_udot: &mut Substitution,
        terms: &mut Terms,
    ) -> Result<(), MechanicsError> {
        let (n, nu) = (self.frame, self.speeds.len());
        let w = b.frame.ang_vel_in(n)?.subs(kde).express(b.inertia.frame)?;
        let alpha0 = w.dt(n)?.subs(kde).subs(drop_udot);
        let wr = self.partials(&w);
        let iw = b.inertia.dot(&w)?;
        let torque = b.inertia.dot(&alpha0)? + w.cross(&iw)?;
        for r in 0..nu {
            if wr[r].is_zero() {
                continue;
            }
            let iwr = b.inertia.dot(&wr[r])?;
            for (s, ws) in wr.iter().enumerate().skip(r) {
                if !ws.is_zero() {
                    terms.mass[r][s].push(ws.dot(&iwr)?);
                }
            }
            terms.force[r].push(-torque.dot(&wr[r])?);
        }
        Ok(())
    }

    /// The generalised active force of `load`: the force or torque dotted with the partial
    /// velocities of its point or angular velocities of its frame.
    fn active(&self, load: &Load, kde: &mut Substitution, terms: &mut Terms) -> Result<(), MechanicsError> {
        let n = self.frame;
        let (v, f) = match load {
            Load::Force(p, f) => (p.vel(n)?.subs(kde), f.subs(kde)),
            Load::Torque(frame, t) => (frame.ang_vel_in(n)?.subs(kde), t.subs(kde)),
        };
        let vr = self.partials(&v);
        for (r, vr) in vr.iter().enumerate() {
            if !vr.is_zero() {
                terms.force[r].push(f.dot(vr)?);
            }
        }
        Ok(())
    }
}

/// The terms of `M` (its upper triangle) and `F`, collected body by body and summed once at the end.
struct Terms {
    mass: Vec<Vec<Vec<Expr>>>,
    force: Vec<Vec<Expr>>,
}

impl Terms {
    /// No terms yet, for `nu` speeds.
    fn new(nu: usize) -> Terms {
        Terms { mass: vec![vec![Vec::new(); nu]; nu], force: vec![Vec::new(); nu] }
    }

    /// `M` (symmetric) and `F`, each entry the sum of its terms.
    #[allow(clippy::needless_range_loop)] // the symmetric fill reads best with indices
    fn sum(mut self) -> (ExprMatrix, Vec<Expr>) {
        let nu = self.force.len();
        let mut mass_matrix = vec![vec![Expr::zero(); nu]; nu];
        let mut forcing = vec![Expr::zero(); nu];
        for r in 0..nu {
            for s in r..nu {
                let m = Expr::sum(std::mem::take(&mut self.mass[r][s]));
                mass_matrix[r][s] = m;
                mass_matrix[s][r] = m;
            }
            forcing[r] = Expr::sum(std::mem::take(&mut self.force[r]));
        }
        (mass_matrix, forcing)
    }
}

impl EquationSet {
    /// Every output expression, for symbol checks and operation counts.
    fn all_outputs(&self) -> Vec<Expr> {
        let mut out = self.kinematics.clone();
        out.extend(self.mass_matrix.iter().flatten());
        out.extend(&self.forcing);
        out.extend(self.constraint_matrix.iter().flatten());
        out.extend(&self.constraint_bias);
        out.extend(&self.holonomic);
        out
    }

    fn check_symbols(&self) -> Result<(), MechanicsError> {
        let declared: HashSet<Expr> = self
            .coordinates
            .iter()
            .chain(&self.speeds)
            .chain(&self.inputs)
            .chain(&self.parameters)
            .copied()
            .collect();
        let outputs = self.all_outputs();
        let mut used: Vec<crate::Symbol> = outputs.iter().flat_map(|e| e.free_symbols()).collect();
        used.sort();
        used.dedup();
        match used.into_iter().find(|s| !declared.contains(&s.expr())) {
            Some(s) => Err(MechanicsError::UndeclaredSymbol(s.name())),
            None => Ok(()),
        }
    }

    /// Kinetic energy `u^T M(q) u / 2` (exact: velocities are linear in the speeds).
    pub fn kinetic_energy(&self) -> Expr {
        let n = self.speeds.len();
        let terms = (0..n).flat_map(|r| (0..n).map(move |s| (r, s)));
        let twice: Expr =
            Expr::sum(terms.map(|(r, s)| self.speeds[r] * self.mass_matrix[r][s] * self.speeds[s]));
        Expr::rational(1, 2) * twice
    }

    /// The symbols standing for the accelerations `u'` in the Jacobians.
    pub fn accelerations(&self) -> Vec<Expr> {
        self.speeds.iter().map(|u| u.dt()).collect()
    }

    /// The symbols standing for the constraint multipliers in the Jacobians (`lam_1`, ...).
    pub fn multipliers(&self) -> Vec<Expr> {
        (1..=self.constraint_matrix.len()).map(|i| Expr::constant(&format!("lam_{i}"))).collect()
    }

    /// `df_h/dq`.
    pub fn holonomic_jacobian(&self) -> Vec<Vec<Expr>> {
        jacobian(&self.holonomic, &self.coordinates)
    }

    /// `dk/dq` and `dk/du`.
    pub fn kinematics_jacobian(&self) -> (Vec<Vec<Expr>>, Vec<Vec<Expr>>) {
        (jacobian(&self.kinematics, &self.coordinates), jacobian(&self.kinematics, &self.speeds))
    }

    /// The dynamic residual `R = M(q) a - F(q, u, r) - B(q)^T lam`, with `a` = [`Self::accelerations`]
    /// and `lam` = [`Self::multipliers`].
    pub fn dynamic_residual(&self) -> Vec<Expr> {
        let a = self.accelerations();
        let lam = self.multipliers();
        (0..self.speeds.len())
            .map(|r| {
                let mut terms: Vec<Expr> = (0..a.len()).map(|s| self.mass_matrix[r][s] * a[s]).collect();
                terms.push(-self.forcing[r]);
                terms.extend((0..lam.len()).map(|j| -(self.constraint_matrix[j][r] * lam[j])));
                Expr::sum(terms)
            })
            .collect()
    }

    /// `dR/dq`, `dR/du`, `dR/dr` of [`Self::dynamic_residual`].
    pub fn dynamics_jacobian(&self) -> (ExprMatrix, ExprMatrix, ExprMatrix) {
        let r = self.dynamic_residual();
        (jacobian(&r, &self.coordinates), jacobian(&r, &self.speeds), jacobian(&r, &self.inputs))
    }

    /// `B(q) u`.
    pub fn velocity_constraints(&self) -> Vec<Expr> {
        self.constraint_matrix
            .iter()
            .map(|row| Expr::sum(row.iter().zip(&self.speeds).map(|(&b, &u)| b * u)))
            .collect()
    }

    /// `d(B u)/dq`.
    pub fn velocity_constraint_jacobian(&self) -> Vec<Vec<Expr>> {
        jacobian(&self.velocity_constraints(), &self.coordinates)
    }

    /// `d/dq` and `d/du` of the acceleration constraint `B(q) a + b(q, u)`.
    pub fn acceleration_constraint_jacobian(&self) -> (Vec<Vec<Expr>>, Vec<Vec<Expr>>) {
        let a = self.accelerations();
        let c: Vec<Expr> = self
            .constraint_matrix
            .iter()
            .zip(&self.constraint_bias)
            .map(|(row, &b)| Expr::sum(row.iter().zip(&a).map(|(&x, &y)| x * y).chain([b])))
            .collect();
        (jacobian(&c, &self.coordinates), jacobian(&c, &self.speeds))
    }

    /// Operation count of one state derivative's worth of functions (mass matrix, forcing, constraint
    /// matrix and bias), shared subexpressions counted once.
    pub fn state_derivative_ops(&self) -> usize {
        let mut out: Vec<Expr> = self.mass_matrix.iter().flatten().copied().collect();
        out.extend(&self.forcing);
        out.extend(self.constraint_matrix.iter().flatten());
        out.extend(&self.constraint_bias);
        crate::count_ops(&crate::optimize::factor_sums(&out))
    }
}
