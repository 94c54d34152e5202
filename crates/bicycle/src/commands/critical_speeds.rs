//! `critical-speeds`: where the bicycle's stability changes (bifurcation, weave, capsize), with
//! the uncertainties the parameter set carries (first order, and by Monte Carlo on request).

use crate::error::BicycleError;
use crate::modes;
use crate::progress::Progress;
use crate::report::{Cell, Key, Report, Table};
use crate::sensitivity::{self, Samples};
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
    /// Each speed's standard deviation to first order, where the parameters carry uncertainties.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub std: Option<Speeds>,
    /// The speeds' mean and standard deviation over samples of the parameters, on request.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<MonteCarloSpeeds>,
}

/// One number per critical speed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Speeds {
    /// The weave speed's.
    pub weave: Option<f64>,
    /// The capsize speed's.
    pub capsize: Option<f64>,
    /// The bifurcation speed's.
    pub bifurcation: Option<f64>,
}

/// The critical speeds over Monte Carlo samples of the parameters.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MonteCarloSpeeds {
    /// Samples drawn.
    pub samples: usize,
    /// Their seed.
    pub seed: u64,
    /// Samples whose parameters the model refused or whose analysis failed.
    pub failed: usize,
    /// Each speed's mean over the samples that have it.
    pub mean: Speeds,
    /// Each speed's sample standard deviation.
    pub std: Speeds,
    /// How many samples have each speed.
    pub count: Speeds,
}

/// `critical-speeds`: bifurcation, weave and capsize speeds up to `max_speed`, with their first-order
/// standard deviations where the parameters carry uncertainties, and over `samples` of them.
pub fn critical_speeds(
    system: &System,
    max_speed: f64,
    samples: Option<Samples>,
    progress: &dyn Progress,
) -> Result<CriticalSpeedsReport, BicycleError> {
    let c = modes::critical_speeds_with(system, max_speed, progress)?;
    let uncertain = sensitivity::uncertainties(system);
    let std = if uncertain.iter().any(Option::is_some) {
        let d = sensitivity::critical_speed_derivatives(system, &c)?;
        let std = |v: Option<f64>, g: &Option<Vec<f64>>| {
            Some(sensitivity::propagate(&uncertain, v?, g.as_ref()?).std_dev())
        };
        Some(Speeds {
            weave: std(c.weave, &d.weave),
            capsize: std(c.capsize, &d.capsize),
            bifurcation: std(c.bifurcation, &d.bifurcation),
        })
    } else {
        None
    };
    let monte_carlo = match samples {
        Some(samples) => Some(monte_carlo(system, max_speed, samples)?),
        None => None,
    };
    Ok(CriticalSpeedsReport {
        weave: c.weave,
        capsize: c.capsize,
        bifurcation: c.bifurcation,
        std,
        monte_carlo,
    })
}

/// The critical speeds over `samples` of `system`'s uncertain parameters.
fn monte_carlo(system: &System, max_speed: f64, samples: Samples) -> Result<MonteCarloSpeeds, BicycleError> {
    sensitivity::require_uncertainties(system)?;
    let run = sensitivity::monte_carlo(system, samples, |s| {
        let c = modes::critical_speeds(s, max_speed)?;
        Ok(vec![c.weave, c.capsize, c.bifurcation])
    })?;
    let pick = |f: &dyn Fn(&sensitivity::Statistic) -> Option<f64>| {
        let at = |i: usize| run.statistics.get(i).and_then(f);
        Speeds { weave: at(0), capsize: at(1), bifurcation: at(2) }
    };
    Ok(MonteCarloSpeeds {
        samples: samples.count,
        seed: samples.seed,
        failed: run.failed,
        mean: pick(&|s| (s.count > 0).then_some(s.mean)),
        std: pick(&|s| (s.count > 1).then_some(s.std)),
        count: pick(&|s| Some(s.count as f64)),
    })
}

impl Report for CriticalSpeedsReport {
    fn command(&self) -> &'static str {
        "critical-speeds"
    }
    fn table(&self) -> Table {
        let with_std = |v: Option<f64>, s: Option<f64>| match (v, s) {
            (Some(v), Some(s)) => Cell::Uncertain(v, s),
            (v, _) => v.into(),
        };
        let mut header = vec!["critical speed".to_string(), "m/s".to_string()];
        if let Some(mc) = &self.monte_carlo {
            header.push(format!("Monte Carlo m/s ({} samples, seed {})", mc.samples, mc.seed));
        }
        let mut t = Table::new(&header.iter().map(String::as_str).collect::<Vec<_>>());
        let std = self.std.unwrap_or_default();
        let rows = [
            (
                "bifurcation",
                self.bifurcation,
                std.bifurcation,
                (|s| s.bifurcation) as fn(&Speeds) -> Option<f64>,
            ),
            ("weave", self.weave, std.weave, |s| s.weave),
            ("capsize", self.capsize, std.capsize, |s| s.capsize),
        ];
        for (name, v, s, of) in rows {
            let mut row = vec![name.into(), with_std(v, s)];
            if let Some(mc) = &self.monte_carlo {
                row.push(with_std(of(&mc.mean), of(&mc.std)));
            }
            t.row(row);
        }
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
        let report = CriticalSpeedsReport {
            weave: Some(4.3),
            capsize: None,
            bifurcation: None,
            std: None,
            monte_carlo: None,
        };
        assert!(render(&report, Format::Json).unwrap().contains("\"capsize\": null"));
        let report = CriticalSpeedsReport {
            weave: Some(f64::INFINITY),
            capsize: None,
            bifurcation: None,
            std: None,
            monte_carlo: None,
        };
        assert_eq!(
            render(&report, Format::Json).unwrap_err().to_string(),
            "critical-speeds: the weave speed is not finite"
        );
    }
}
