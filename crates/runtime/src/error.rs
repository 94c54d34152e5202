//! The one error type of the runtime: every failure is bad input or a state where the model cannot be
//! solved, reported as one sentence that names the culprit (a coordinate, speed, state or argument).

/// Everything that can go wrong in the runtime's numerics.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RuntimeError {
    /// Newton's method could not satisfy the holonomic constraints (usually an impossible geometry).
    #[error(
        "configuration did not converge: dependent coordinates {} left holonomic residual {residual:e} \
         after {iterations} Newton iterations (is this geometry possible?)",
        .coordinates.join(", ")
    )]
    ConfigurationNotConverged {
        /// Names of the dependent coordinates being solved for.
        coordinates: Vec<String>,
        /// Largest holonomic residual when the iteration stopped.
        residual: f64,
        /// Newton iterations performed.
        iterations: usize,
    },
    /// The holonomic Jacobian has no inverse in the dependent coordinates.
    #[error(
        "holonomic constraint Jacobian is singular in the dependent coordinates {}: they cannot be \
         solved for at this configuration",
        .coordinates.join(", ")
    )]
    SingularHolonomicJacobian {
        /// Names of the dependent coordinates.
        coordinates: Vec<String>,
    },
    /// The velocity constraint matrix has no inverse in the dependent speeds.
    #[error(
        "velocity constraint matrix is singular in the dependent speeds {}: they cannot be solved for \
         at this configuration",
        .speeds.join(", ")
    )]
    SingularConstraintMatrix {
        /// Names of the dependent speeds.
        speeds: Vec<String>,
    },
    /// The mass matrix reduced to the independent speeds (`T^T M T`) is singular.
    #[error(
        "constrained dynamics are singular at this state: the mass matrix is degenerate on the allowed \
         motions or the constraints on the dependent speeds {} are not independent",
        .speeds.join(", ")
    )]
    SingularDynamics {
        /// Names of the dependent speeds.
        speeds: Vec<String>,
    },
    /// A model function or a solve produced NaN or infinity.
    #[error("non-finite {quantity} for `{name}`: check the state, inputs and parameters")]
    NonFinite {
        /// What was being computed (`acceleration`, `mass matrix row`, ...).
        quantity: &'static str,
        /// The variable it belongs to.
        name: String,
    },
    /// A linearisation was asked for about a point that does not satisfy the constraints.
    #[error(
        "operating point violates the {constraint} constraints (residual {residual:e}): solve the \
         configuration and dependent speeds first"
    )]
    InconsistentOperatingPoint {
        /// `holonomic` or `velocity`.
        constraint: &'static str,
        /// Largest scaled residual.
        residual: f64,
    },
    /// A name (state, input) that the system does not have.
    #[error("unknown {kind} `{name}` (the {kind}s are: {})", names_or_none(.available))]
    UnknownName {
        /// `state` or `input`.
        kind: &'static str,
        /// The name asked for.
        name: String,
        /// The names that exist.
        available: Vec<String>,
    },
    /// Dropping a state would change the dynamics of a kept one.
    #[error(
        "cannot drop state `{dropped}`: it feeds kept state `{kept}` (A entry {value:e}, |A| = {norm:e})"
    )]
    CoupledState {
        /// The state that would be dropped.
        dropped: String,
        /// The kept state whose derivative depends on it.
        kept: String,
        /// The entry `A[kept, dropped]`.
        value: f64,
        /// Frobenius norm of `A`.
        norm: f64,
    },
    /// A linear system is not of the form `q' = u`, `M u' = -C u - K q + f`.
    #[error("not a canonical second-order system: {0}")]
    NotSecondOrder(String),
    /// The Schur or singular value decomposition did not converge.
    #[error("eigen-decomposition of a {0}x{0} matrix did not converge")]
    EigenNotConverged(usize),
    /// The adaptive step size collapsed.
    #[error(
        "integration step size fell to {h:e} at t = {t}: the derivative is not finite there, or the \
         problem is singular or very stiff"
    )]
    StepSizeTooSmall {
        /// Time reached.
        t: f64,
        /// Last step size tried.
        h: f64,
    },
    /// The integrator hit its step budget.
    #[error("integration took {steps} steps and reached only t = {t} of {t_end}; raise max_steps")]
    TooManySteps {
        /// Steps taken.
        steps: usize,
        /// Time reached.
        t: f64,
        /// Time requested.
        t_end: f64,
    },
    /// An argument has the wrong length or an invalid value.
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
}

/// Index of the first non-finite value, if any.
#[inline]
pub(crate) fn first_non_finite(values: &[f64]) -> Option<usize> {
    values.iter().position(|v| !v.is_finite())
}

/// Checks that `values` has `expected` entries.
#[inline]
pub(crate) fn check_len(what: &str, values: &[f64], expected: usize) -> Result<(), RuntimeError> {
    if values.len() == expected {
        Ok(())
    } else {
        Err(RuntimeError::InvalidArgument(format!(
            "{what} has {} values but the model has {expected}",
            values.len()
        )))
    }
}

/// The names, comma separated, or `none`.
fn names_or_none(names: &[String]) -> String {
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(", ")
    }
}
