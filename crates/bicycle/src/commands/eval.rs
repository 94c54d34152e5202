//! `eval`: the state derivative at one state, dependent coordinates and speeds solved.

use super::named;
use crate::error::BicycleError;
use crate::report::{Key, Named, Report, Table};
use crate::system::System;
use serde::Serialize;

/// `eval`: a solved state and its accelerations.
#[derive(Clone, Debug, Serialize)]
pub struct EvalReport {
    /// Every coordinate (dependent ones solved).
    pub q: Named<f64>,
    /// Every speed (dependent ones solved).
    pub u: Named<f64>,
    /// Every acceleration.
    pub udot: Named<f64>,
    /// Largest holonomic residual after the solve.
    pub residual: f64,
}

/// `eval`: the state derivative at a state. Every speed is given in `u` (a flywheel's rate too),
/// so the nominal speeds of an operating point do not apply and are refused.
pub fn eval(
    system: &System,
    q: &[(String, f64)],
    u: &[(String, f64)],
    r: &[(String, f64)],
) -> Result<EvalReport, BicycleError> {
    if !system.nominal().is_empty() {
        return Err(BicycleError::Unsupported {
            command: "eval",
            option: "--nominal",
            why:
                "it evaluates the state it is given, so give every speed with --u (for example --u u9=-104.7)",
        });
    }
    let e = crate::evaluate(system, q, u, r)?;
    Ok(EvalReport { q: named(&e.q), u: named(&e.u), udot: named(&e.udot), residual: e.residual })
}

impl Report for EvalReport {
    fn command(&self) -> &'static str {
        "eval"
    }
    fn table(&self) -> Table {
        let mut t = Table::new(&["name", "value"]);
        for (n, x) in self.q.0.iter().chain(&self.u.0) {
            t.row(vec![n.as_str().into(), (*x).into()]);
        }
        for (n, x) in &self.udot.0 {
            t.row(vec![format!("{n}'").into(), (*x).into()]);
        }
        t
    }
    fn describe(&self, path: &[Key]) -> Option<String> {
        match path {
            [Key::Field("udot"), Key::Name(n)] => Some(format!("the acceleration {n}'")),
            [Key::Field(f), Key::Name(n)] => Some(format!("{f} `{n}`")),
            _ => None,
        }
    }
}
