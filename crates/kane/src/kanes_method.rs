//! Kane's method: from bodies, loads and constraints to the equation set.
//!
//! The result is left unreduced, as the runtime wants it (see `../shared/DESIGN.md` section 3):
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
        let n = self.frame;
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

        // Kinematic differential equations, in coordinate order.
        let mut kinematics = Vec::with_capacity(self.coordinates.len());
        for &q in &self.coordinates {
            match self.kinematics.iter().find(|k| k.0 == q) {
                Some(k) => kinematics.push(k.1),
                None => return Err(MechanicsError::MissingKinematics(name_of(q))),
            }
        }
        let pairs: Vec<(Expr, Expr)> =
            self.coordinates.iter().map(|q| q.dt()).zip(kinematics.iter().copied()).collect();
        let mut kde = Substitution::new(&pairs);
        let udots: Vec<Expr> = self.speeds.iter().map(|u| u.dt()).collect();
        let no_udot: Vec<(Expr, Expr)> = udots.iter().map(|&a| (a, Expr::zero())).collect();
        let mut drop_udot = Substitution::new(&no_udot);
        let nu = self.speeds.len();

        // Velocity constraints.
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

        // Generalised inertia and active forces over all speeds.
        let mut mass_matrix = vec![vec![Expr::zero(); nu]; nu];
        let mut forcing = vec![Expr::zero(); nu];
        let mut mass_terms: Vec<Vec<Vec<Expr>>> = vec![vec![Vec::new(); nu]; nu];
        let mut force_terms: Vec<Vec<Expr>> = vec![Vec::new(); nu];
        let partials = |v: &Vector| -> Vec<Vector> { self.speeds.iter().map(|&u| v.diff(u)).collect() };

        // Each body's velocity, acceleration and partial velocities are expressed in the one frame
        // where they cost the fewest operations, so every dot product is three multiplications.
        let frames = ReferenceFrame::all();
        let mut translational = |m: Expr, v: Vector, kde: &mut Substitution, drop: &mut Substitution| {
            let acc0 = v.dt(n)?.subs(kde).subs(drop);
            let vr = partials(&v);
            let mut best: Option<(usize, Vector, Vec<Vector>)> = None;
            for &x in &frames {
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
                        mass_terms[r][s].push(m * vr[r].dot(&vr[s])?);
                    }
                }
                force_terms[r].push(-(m * acc0.dot(&vr[r])?));
            }
            Ok::<(), MechanicsError>(())
        };
        for b in &self.bodies {
            let v = b.mass_center.vel(n)?.subs(&mut kde);
            translational(b.mass, v, &mut kde, &mut drop_udot)?;
        }
        for p in &self.particles {
            let v = p.point.vel(n)?.subs(&mut kde);
            translational(p.mass, v, &mut kde, &mut drop_udot)?;
        }
        for b in &self.bodies {
            // Everything rotational in the inertia's frame: I w, w x I w and the dots stay there.
            let w = b.frame.ang_vel_in(n)?.subs(&mut kde).express(b.inertia.frame)?;
            let alpha0 = w.dt(n)?.subs(&mut kde).subs(&mut drop_udot);
            let wr = partials(&w);
            let iw = b.inertia.dot(&w)?;
            let torque = b.inertia.dot(&alpha0)? + w.cross(&iw)?;
            for r in 0..nu {
                if wr[r].is_zero() {
                    continue;
                }
                let iwr = b.inertia.dot(&wr[r])?;
                for s in r..nu {
                    if !wr[s].is_zero() {
                        mass_terms[r][s].push(wr[s].dot(&iwr)?);
                    }
                }
                force_terms[r].push(-torque.dot(&wr[r])?);
            }
        }
        for load in &self.loads {
            let (v, f) = match load {
                Load::Force(p, f) => (p.vel(n)?.subs(&mut kde), f.subs(&mut kde)),
                Load::Torque(frame, t) => (frame.ang_vel_in(n)?.subs(&mut kde), t.subs(&mut kde)),
            };
            let vr = partials(&v);
            for r in 0..nu {
                if !vr[r].is_zero() {
                    force_terms[r].push(f.dot(&vr[r])?);
                }
            }
        }
        for r in 0..nu {
            for s in r..nu {
                let m = Expr::sum(std::mem::take(&mut mass_terms[r][s]));
                mass_matrix[r][s] = m;
                mass_matrix[s][r] = m;
            }
            forcing[r] = Expr::sum(std::mem::take(&mut force_terms[r]));
        }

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
