//! `kane-runtime`: numerics for any generated multibody model.
//!
//! Generated models implement [`Model`]; this crate solves their constraints, evaluates state
//! derivatives, linearises them exactly and analyses the result. It knows nothing of symbolic algebra.
//!
//! The pipeline for one model: [`solve_configuration`] (dependent coordinates), [`dependent_speeds`],
//! [`accelerations`] / [`state_derivative`] (constrained dynamics through a saddle-point solve),
//! [`linearize`] (exact `A`, `B` over the independent states), [`eigensystem`] and [`track_modes`]
//! (modes across a sweep), and [`integrate`] (adaptive Dormand-Prince with a stop event). Hot-path
//! functions take a [`Workspace`] so they never allocate.
#![warn(missing_docs)]

mod configuration;
mod dynamics;
mod eigen;
mod error;
mod linearize;
mod lu;
mod model;
mod ode;
mod workspace;

pub use configuration::{solve_configuration, ConfigurationReport, NewtonOptions};
pub use dynamics::{accelerations, dependent_speeds, project, projected_state_derivative, state_derivative};
pub use eigen::{eigensystem, eigenvalues, mode_order, track_modes, Eigensystem, Phase};
pub use error::RuntimeError;
pub use linearize::{linearize, LinearSystem, SecondOrderSystem};
pub use model::{Model, ModelInfo, Var};
pub use nalgebra::{Complex, DMatrix, DVector};
pub use ode::{integrate, EventFn, OdeEvent, OdeOptions, OdeSolution, OdeStats};
pub use workspace::Workspace;
