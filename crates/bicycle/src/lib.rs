//! `bicycle`: bicycle-rider dynamics in Moore's (2012) formulation: the generated models, parameter
//! sets and conversions, and the named analyses of the chapter.
#![warn(missing_docs)]

pub mod commands;
pub mod components;
pub mod data;
pub mod error;
pub mod evaluate;
pub mod figures;
pub mod limits;
pub mod linear;
pub mod models;
pub mod modes;
pub mod params;
pub mod plot;
pub mod progress;
pub mod report;
pub mod response;
pub mod rider;
pub mod simulate;
pub mod system;

pub use error::BicycleError;
pub use evaluate::{evaluate, parse_assignments, Evaluation};
pub use system::System;
