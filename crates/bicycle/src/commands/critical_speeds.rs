//! `critical-speeds`: where the bicycle's stability changes (bifurcation, weave, capsize).

use crate::error::BicycleError;
use crate::modes;
use crate::progress::Progress;
use crate::report::{Key, Report, Table};
use crate::system::System;
use serde::Serialize;

/// `critical-speeds`: `null` (JSON) or `none` (tables) where a speed does not exist.
#[derive(Clone, Debug, Serialize)]
pub struct CriticalSpeedsReport {
    /// Where the weave becomes stable.
    pub weave: Option<f64>,
    /// Where the capsize becomes unstable.
    pub capsize: Option<f64>,
    /// Where the weave's real roots meet.
    pub bifurcation: Option<f64>,
}

/// `critical-speeds`: bifurcation, weave and capsize speeds up to `max_speed`.
pub fn critical_speeds(
    system: &System,
    max_speed: f64,
    progress: &dyn Progress,
) -> Result<CriticalSpeedsReport, BicycleError> {
    let c = modes::critical_speeds_with(system, max_speed, progress)?;
    Ok(CriticalSpeedsReport { weave: c.weave, capsize: c.capsize, bifurcation: c.bifurcation })
}

impl Report for CriticalSpeedsReport {
    fn command(&self) -> &'static str {
        "critical-speeds"
    }
    fn table(&self) -> Table {
        let mut t = Table::new(&["critical speed", "m/s"]);
        t.row(vec!["bifurcation".into(), self.bifurcation.into()]);
        t.row(vec!["weave".into(), self.weave.into()]);
        t.row(vec!["capsize".into(), self.capsize.into()]);
        t
    }
    fn describe(&self, path: &[Key]) -> Option<String> {
        match path {
            [Key::Field(f)] => Some(format!("the {f} speed")),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::{render, Format};

    #[test]
    fn a_missing_critical_speed_is_none_not_a_non_finite_number() {
        let report = CriticalSpeedsReport { weave: Some(4.3), capsize: None, bifurcation: None };
        assert!(render(&report, Format::Json).unwrap().contains("\"capsize\": null"));
        let report = CriticalSpeedsReport { weave: Some(f64::INFINITY), capsize: None, bifurcation: None };
        assert_eq!(
            render(&report, Format::Json).unwrap_err().to_string(),
            "critical-speeds: the weave speed is not finite"
        );
    }
}
