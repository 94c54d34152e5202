//! The command line's commands as library functions, a file each: each takes typed arguments and
//! returns a typed, serialisable [`Report`](crate::report::Report) that
//! [`render`](crate::report::render) draws as text, CSV or JSON. No command prints or writes a
//! file: a report that draws as a chart implements [`Plot`](crate::plots::Plot), and `files`
//! writes charts and figures. A new command is one file here and one report type.

mod critical_speeds;
mod eig;
mod eval;
mod figures;
mod linearize;
mod models;
mod params;
mod response;
mod rider;
mod simulate;
mod sweep;

pub use critical_speeds::{critical_speeds, CriticalSpeedsReport};
pub use eig::eig;
pub use eval::{eval, EvalReport};
pub use figures::{figures, FiguresReport, FiguresRequest};
pub use linearize::{canonical, linearize, CanonicalReport, LinearizeReport};
pub use models::{models, ModelEntry, ModelsReport, VarEntry};
pub use params::{params, ParamsReport};
pub use response::{
    response, FrequencyResponseReport, ResponseKind, ResponseReport, ResponseRequest, TimeResponseReport,
};
pub use rider::{rider, MassReport, RiderReport};
pub use simulate::{simulate, SimulationReport};
pub use sweep::{sweep, SweepReport, VectorRequest};

use crate::error::BicycleError;
use crate::report::Named;
use crate::system::System;
use kane_runtime::DMatrix;

/// Which model with which parameters, as the command line names them. Only its methods read its
/// fields: a command builds the [`System`] it names with [`SystemSpec::system`].
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SystemSpec {
    /// A catalogue model (`whipple`, `gyro+lean`).
    pub model: String,
    /// A parameter set or file (`benchmark`, `rigid+jason`).
    pub params: String,
    /// Overrides `name = value`.
    pub set: Vec<(String, f64)>,
    /// Nominal speeds of the operating point besides the forward speed (`u9 = -104.7`).
    pub nominal: Vec<(String, f64)>,
}

impl SystemSpec {
    /// The system it names.
    pub fn system(&self) -> Result<System, BicycleError> {
        Ok(System::new(&self.model, &self.params, &self.set)?.with_nominal(&self.nominal))
    }

    /// What the user should know but that does not stop the analysis (see [`System::warnings`]).
    /// Empty if the system cannot be built (the command itself then says why).
    pub fn warnings(&self) -> Vec<String> {
        self.system().map(|system| system.warnings()).unwrap_or_default()
    }

    /// Whether it names nominal speeds of an operating point.
    fn has_nominal(&self) -> bool {
        !self.nominal.is_empty()
    }
}

/// A matrix as its rows.
fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

/// Named values as a report's map.
fn named(values: &[(String, f64)]) -> Named<f64> {
    Named(values.to_vec())
}

/// The columns of `rows[step][i]`, each named by `names[i]`.
fn columns(names: &[String], rows: &[Vec<f64>]) -> Named<Vec<f64>> {
    Named(names.iter().enumerate().map(|(i, s)| (s.clone(), rows.iter().map(|r| r[i]).collect())).collect())
}
