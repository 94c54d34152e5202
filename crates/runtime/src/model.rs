//! The interface every generated model implements, and its metadata.
//!
//! A model is described by its equation set (all matrices row-major, all slices ordered as in
//! [`ModelInfo`]):
//! - kinematics `q' = k(q, u)`;
//! - unconstrained dynamics `M(q) u' = F(q, u, r)` over all speeds;
//! - velocity constraints `B(q) u = 0` (nonholonomic and differentiated holonomic) and their time
//!   derivative `B(q) u' + b(q, u) = 0`;
//! - holonomic constraints `f_h(q) = 0`.
//!
//! The constrained accelerations solve the saddle-point system `M a - B^T lambda = F`, `B a = -b`, so no
//! symbolic elimination (and no division by a possibly vanishing pivot) happens in generated code.
//! The Jacobians are those needed for exact linearisation.

/// Name and meaning of one coordinate, speed, input or parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Var {
    /// Name as used on the command line (`q4`, `u6`, `T7`, `rr`).
    pub name: &'static str,
    /// One line saying what it is, with units.
    pub doc: &'static str,
}

/// Everything about a model that is not a number: names, sizes, which variables are dependent.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    /// Catalogue name (`whipple`).
    pub name: &'static str,
    /// One paragraph describing the model.
    pub doc: &'static str,
    /// Generalised coordinates.
    pub coordinates: &'static [Var],
    /// Generalised speeds.
    pub speeds: &'static [Var],
    /// Specified inputs (forces and torques).
    pub inputs: &'static [Var],
    /// Constant parameters.
    pub parameters: &'static [Var],
    /// Indices (into `coordinates`) of the dependent coordinates, one per holonomic constraint.
    pub dependent_coordinates: &'static [usize],
    /// Indices (into `speeds`) of the dependent speeds, one per velocity constraint.
    pub dependent_speeds: &'static [usize],
    /// Named scalar outputs of the state (energies, positions), as computed by [`Model::outputs`].
    pub outputs: &'static [Var],
    /// Operation counts of the generated functions, by function name.
    pub operation_counts: &'static [(&'static str, usize)],
}

impl ModelInfo {
    /// Number of coordinates.
    pub fn nq(&self) -> usize {
        self.coordinates.len()
    }
    /// Number of speeds.
    pub fn nu(&self) -> usize {
        self.speeds.len()
    }
    /// Number of inputs.
    pub fn nr(&self) -> usize {
        self.inputs.len()
    }
    /// Number of parameters.
    pub fn np(&self) -> usize {
        self.parameters.len()
    }
    /// Number of holonomic constraints.
    pub fn nh(&self) -> usize {
        self.dependent_coordinates.len()
    }
    /// Number of velocity constraints.
    pub fn nc(&self) -> usize {
        self.dependent_speeds.len()
    }
    /// Index of an output by name.
    pub fn output(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|v| v.name == name)
    }
    /// Index of a coordinate by name.
    pub fn coordinate(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|v| v.name == name)
    }
    /// Index of a speed by name.
    pub fn speed(&self, name: &str) -> Option<usize> {
        self.speeds.iter().position(|v| v.name == name)
    }
    /// Index of an input by name.
    pub fn input(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|v| v.name == name)
    }
    /// Index of a parameter by name.
    pub fn parameter(&self, name: &str) -> Option<usize> {
        self.parameters.iter().position(|v| v.name == name)
    }
    /// Indices of the independent coordinates, in order.
    pub fn independent_coordinates(&self) -> Vec<usize> {
        (0..self.nq()).filter(|i| !self.dependent_coordinates.contains(i)).collect()
    }
    /// Indices of the independent speeds, in order.
    pub fn independent_speeds(&self) -> Vec<usize> {
        (0..self.nu()).filter(|i| !self.dependent_speeds.contains(i)).collect()
    }
}

/// A generated model. Arguments: `q` coordinates, `u` speeds, `a` accelerations (values for `u'`),
/// `lam` constraint multipliers (one per velocity constraint), `r` inputs, `p` parameters; outputs
/// are overwritten, matrices row-major. Implementations never allocate.
pub trait Model {
    /// Names, sizes and dependent variables.
    fn info(&self) -> &'static ModelInfo;

    /// `q' = k(q, u)`, length `nq`.
    fn kinematics(&self, q: &[f64], u: &[f64], p: &[f64], qdot: &mut [f64]);
    /// `dk/dq` (`nq x nq`) and `dk/du` (`nq x nu`).
    fn kinematics_jacobian(&self, q: &[f64], u: &[f64], p: &[f64], dq: &mut [f64], du: &mut [f64]);

    /// Mass matrix `M(q)`, `nu x nu`.
    fn mass_matrix(&self, q: &[f64], p: &[f64], m: &mut [f64]);
    /// Forcing `F(q, u, r)`, length `nu`.
    fn forcing(&self, q: &[f64], u: &[f64], r: &[f64], p: &[f64], f: &mut [f64]);

    /// Velocity constraint matrix `B(q)`, `nc x nu`.
    fn constraint_matrix(&self, q: &[f64], p: &[f64], b: &mut [f64]);
    /// Acceleration constraint bias `b(q, u)` with `B u' + b = 0`, length `nc`.
    fn constraint_bias(&self, q: &[f64], u: &[f64], p: &[f64], bias: &mut [f64]);

    /// `M`, `F`, `B` and `b` in one call (sharing their common subexpressions): all one state
    /// derivative needs.
    #[allow(clippy::too_many_arguments)]
    fn state_terms(
        &self,
        q: &[f64],
        u: &[f64],
        r: &[f64],
        p: &[f64],
        m: &mut [f64],
        f: &mut [f64],
        b: &mut [f64],
        bias: &mut [f64],
    ) {
        self.mass_matrix(q, p, m);
        self.forcing(q, u, r, p, f);
        self.constraint_matrix(q, p, b);
        self.constraint_bias(q, u, p, bias);
    }

    /// The named outputs of `ModelInfo::outputs` at a state (nothing for a model without outputs).
    fn outputs(&self, q: &[f64], u: &[f64], p: &[f64], out: &mut [f64]) {
        let _ = (q, u, p, out);
    }

    /// Holonomic constraint residuals `f_h(q)`, length `nh`.
    fn holonomic(&self, q: &[f64], p: &[f64], fh: &mut [f64]);
    /// `df_h/dq`, `nh x nq`.
    fn holonomic_jacobian(&self, q: &[f64], p: &[f64], jac: &mut [f64]);

    /// Jacobians of the dynamic residual `R = M(q) a - F(q, u, r) - B(q)^T lam`:
    /// `dR/dq` (`nu x nq`), `dR/du` (`nu x nu`), `dR/dr` (`nu x nr`).
    #[allow(clippy::too_many_arguments)]
    fn dynamics_jacobian(
        &self,
        q: &[f64],
        u: &[f64],
        a: &[f64],
        lam: &[f64],
        r: &[f64],
        p: &[f64],
        dq: &mut [f64],
        du: &mut [f64],
        dr: &mut [f64],
    );
    /// `d(B u)/dq`, `nc x nq`.
    fn velocity_constraint_jacobian(&self, q: &[f64], u: &[f64], p: &[f64], dq: &mut [f64]);
    /// Jacobians of the acceleration constraint `B(q) a + b(q, u)`: `d/dq` (`nc x nq`), `d/du` (`nc x nu`).
    fn acceleration_constraint_jacobian(
        &self,
        q: &[f64],
        u: &[f64],
        a: &[f64],
        p: &[f64],
        dq: &mut [f64],
        du: &mut [f64],
    );
}
