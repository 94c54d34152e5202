//! `kane-runtime`: numerics for any generated multibody model.
//!
//! Generated models implement [`Model`]; this crate solves their constraints, evaluates state
//! derivatives, linearises them exactly and analyses the result. It knows nothing of symbolic algebra.
//!
//! The pipeline for one model: [`solve_configuration`] (dependent coordinates), [`dependent_speeds`],
//! [`accelerations`] / [`state_derivative`] (constrained dynamics: the dependent accelerations
//! eliminated numerically through the LU of the dependent constraint block),
//! [`linearize`] (exact `A`, `B` over the independent states), [`eigensystem`] and [`track_modes`]
//! (modes across a sweep), and [`integrate`] (adaptive Dormand-Prince with a stop event). Hot-path
//! functions take a [`Workspace`] so they never allocate.
//!
//! The analysis half works on plain matrices and closures too:
//!
//! ```
//! use kane_runtime::{eigenvalues, integrate, DMatrix, OdeOptions};
//!
//! // x'' = -4 x: eigenvalues -2i, +2i (sorted by real, then imaginary part).
//! let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, 0.0]);
//! let values = eigenvalues(&a)?;
//! assert!((values[1].im - 2.0).abs() < 1e-12);
//!
//! // Integrate it from x = 1 and stop where x first crosses zero, a quarter period later.
//! let f = |_t: f64, x: &[f64], dx: &mut [f64]| {
//!     dx[0] = x[1];
//!     dx[1] = -4.0 * x[0];
//!     Ok(())
//! };
//! let mut crossing = |_t: f64, x: &[f64]| x[0];
//! let solution = integrate(f, &[1.0, 0.0], &[0.0, 0.5, 1.0], &OdeOptions::default(), Some(&mut crossing))?;
//! let event = solution.event.expect("x crosses zero");
//! assert!((event.t - std::f64::consts::FRAC_PI_4).abs() < 1e-9);
//! assert_eq!(solution.t, [0.0, 0.5]);
//! # Ok::<(), kane_runtime::RuntimeError>(())
//! ```
#![warn(missing_docs)]

mod configuration;
mod dual;
mod dynamics;
mod eigen;
mod error;
pub mod fixed;
mod hqr;
mod linearize;
mod lu;
mod model;
mod ode;
mod response;
mod tracking;
mod workspace;

pub use configuration::{solve_configuration, ConfigurationReport, NewtonOptions};
pub use dual::Dual;
pub use dynamics::{accelerations, dependent_speeds, project, projected_state_derivative, state_derivative};
pub use eigen::{eigensystem, eigenvalues, eigenvectors, Eigensystem, EigenvalueSolver, Phase};
pub use error::RuntimeError;
pub use linearize::{linearize, LinearSystem, Linearizer, SecondOrderSystem};
pub use model::{
    Body, Derivation, DerivedParameter, ForwardSpeed, Jacobians, Model, ModelInfo, ParameterRule, Physics,
    Roles, Rule, Var,
};
pub use nalgebra::{Complex, DMatrix, DVector};
pub use ode::{integrate, EventFn, OdeEvent, OdeOptions, OdeSolution, OdeStats};
pub use response::{frequency_response, impulse_response, step_response, Trajectory};
pub use tracking::{mode_order, track_modes};
pub use workspace::Workspace;
