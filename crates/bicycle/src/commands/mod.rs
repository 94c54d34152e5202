//! The command line's commands as library functions, a file each: each takes typed arguments and
//! returns a typed, serialisable [`Report`](crate::report::Report) that
//! [`render`](crate::report::render) draws as text, CSV or JSON. No command prints or writes a
//! file: a report that draws as a chart implements [`Plot`](crate::plots::Plot), and `files`
//! writes charts and figures. A new command is one file here and one report type.

mod control;
mod critical_speeds;
mod eig;
mod eval;
mod figures;
mod linearize;
mod models;
mod optimise;
mod params;
mod response;
mod rider;
mod sensitivity;
mod simulate;
mod sweep;

pub use control::{
    control, lane_change_run, At, ControlPoint, ControlReport, Curve, LaneChangeReport, LoopCurves,
};
pub use critical_speeds::{critical_speeds, CriticalSpeedsReport, MonteCarloSpeeds, Speeds};
pub use eig::eig;
pub use eval::{eval, EvalReport};
pub use figures::{figures, FiguresReport, FiguresRequest};
pub use linearize::{canonical, linearize, CanonicalReport, LinearizeReport};
pub use models::{models, ModelEntry, ModelsReport, VarEntry};
pub use optimise::{optimise, parse_bounds, OptimiseReport, OptimisedVariable};
pub use params::{params, Form, ParamsReport};
pub use response::{
    response, FrequencyResponseReport, ResponseKind, ResponseReport, ResponseRequest, TimeResponseReport,
};
pub use rider::{rider, MassReport, RiderReport};
pub use sensitivity::{sensitivity, ParameterSensitivity, Quantity, SensitivityReport};
pub use simulate::{simulate, SimulationReport};
pub use sweep::{sweep, SweepReport, VectorRequest};

use crate::report::Named;
use kane_runtime::DMatrix;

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
