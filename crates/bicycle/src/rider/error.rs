//! Errors of seating a rider: one sentence naming the file, the rider, the bicycle or the angle.

use yeadon::YeadonError;

use crate::params::ParamError;

/// Anything that can go wrong loading a rider or a bicycle's geometry, or seating one on the other.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RiderError {
    /// A measurement or configuration file problem.
    #[error(transparent)]
    Yeadon(#[from] YeadonError),
    /// A problem in a bicycle geometry file.
    #[error("{file}: {problem}")]
    Geometry {
        /// The file as the caller named it.
        file: String,
        /// What is wrong, e.g. "`[measured] lst` is missing".
        problem: String,
    },
    /// A model component that a seated rider cannot parameterise.
    #[error(
        "a seated rider does not give the `{component}` component's parameters: {why} (give a parameter \
         set for it instead)"
    )]
    NotForModel {
        /// The component.
        component: &'static str,
        /// Why, in a clause.
        why: &'static str,
    },
    /// No built-in rider of that name.
    #[error("there is no built-in rider or measurement file `{name}` (the built-in riders are: {known})")]
    UnknownRider {
        /// The name asked for.
        name: String,
        /// The built-in names, comma separated.
        known: String,
    },
    /// A bicycle that cannot be loaded (an unknown name, a bad file).
    #[error(transparent)]
    Params(#[from] ParamError),
    /// A limb is too short for the bicycle (or the grips do not exist).
    #[error("rider `{rider}` cannot reach {target} of bicycle `{bicycle}`: {detail}")]
    Unreachable {
        /// The rider.
        rider: String,
        /// The bicycle.
        bicycle: String,
        /// "the grips", "the bottom bracket".
        target: &'static str,
        /// Distances, in one clause.
        detail: String,
    },
    /// The pose that seats the rider needs a joint angle outside its range.
    #[error("seating rider `{rider}` on bicycle `{bicycle}` needs `{angle}` = {value:.4} rad, outside its range [{low:.4}, {high:.4}] rad")]
    AngleOutOfRange {
        /// The rider.
        rider: String,
        /// The bicycle.
        bicycle: String,
        /// The joint angle (current Yeadon name).
        angle: &'static str,
        /// The value the solution needs.
        value: f64,
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// No default hunch bends the elbows as far as the default.
    #[error(
        "seating rider `{rider}` on bicycle `{bicycle}`: no hunch up to 75 degrees bends the elbows by \
         the default 20 degrees with the hands on the grips (at most {:.1} degrees): give a \
         configuration file with the hunch", .flexion.to_degrees()
    )]
    NoDefaultHunch {
        /// The rider.
        rider: String,
        /// The bicycle.
        bicycle: String,
        /// The elbow flexion at the largest hunch \[rad\].
        flexion: f64,
    },
    /// Newton's method did not place a limb.
    #[error("seating rider `{rider}` on bicycle `{bicycle}`: the {limb} did not converge (residual {residual:e} m after {iterations} iterations)")]
    NoConvergence {
        /// The rider.
        rider: String,
        /// The bicycle.
        bicycle: String,
        /// "left arm", "right leg", ...
        limb: &'static str,
        /// Size of the remaining residual.
        residual: f64,
        /// Iterations done.
        iterations: usize,
    },
}
