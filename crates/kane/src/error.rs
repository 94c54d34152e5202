//! Errors of the mechanics layer and of Kane's method, one sentence each naming the culprit.

use crate::frame::UnrelatedFrames;

/// What can be wrong with a model description.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MechanicsError {
    /// Two frames have no chain of orientations between them.
    #[error(transparent)]
    UnrelatedFrames(#[from] UnrelatedFrames),
    /// Two points have no chain of positions between them.
    #[error("points `{0}` and `{1}` are not related by any chain of positions")]
    UnrelatedPoints(String, String),
    /// A point's velocity was neither set nor derivable.
    #[error("point `{0}` has no velocity in frame `{1}`: set it or locate the point from one that has")]
    NoVelocity(String, String),
    /// A velocity constraint is not linear in the speeds.
    #[error("{constraint} is not linear in the speeds: its coefficient of `{speed}` depends on `{other}`")]
    NonlinearConstraint {
        /// Which constraint: `nonholonomic constraint 2` (counted from 1 in the order given) or
        /// `the time derivative of holonomic constraint 1`.
        constraint: String,
        /// The speed whose coefficient is not a function of the coordinates only.
        speed: String,
        /// The speed it depends on.
        other: String,
    },
    /// A velocity constraint has a part that does not vanish with the speeds.
    #[error("{constraint} is not of the form B(q) u = 0: `{remainder}` does not vanish with the speeds")]
    AffineConstraint {
        /// Which constraint (as for `NonlinearConstraint`).
        constraint: String,
        /// The offending remainder.
        remainder: String,
    },
    /// Counts of dependent variables and constraints disagree.
    #[error("{what}: {count} dependent {kind} but {constraints} constraints")]
    CountMismatch {
        /// What was being checked.
        what: &'static str,
        /// Number of dependent variables.
        count: usize,
        /// Coordinates or speeds.
        kind: &'static str,
        /// Number of constraints.
        constraints: usize,
    },
    /// Something in the equations is not a declared coordinate, speed, input or parameter.
    #[error("the equations depend on `{0}`, which is not a declared coordinate, speed, input or parameter")]
    UndeclaredSymbol(String),
    /// A coordinate without a kinematic differential equation.
    #[error("coordinate `{0}` has no kinematic differential equation")]
    MissingKinematics(String),
}
