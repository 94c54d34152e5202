//! Beyond the chapter: the leaning rider with Hess, Moore and Hubbard's manual controller, the
//! chapter's "root difficult to stabilize when employing a manual control model".

use super::{lean_passive, Drawn};
use crate::chart::{Axis, Chart, Panel, Series};
use crate::control::design::{design, Options};
use crate::control::Failure;
use crate::error::BicycleError;
use crate::report::{Cell, Table};
use crate::system::System;

/// At a speed: the closed loop's largest real part and the metric's peak, each where it exists.
type Controlled = (Option<f64>, Option<f64>);

/// The speeds of the figure (m/s): 2 to 10 in steps of 0.25.
fn speeds() -> Vec<f64> {
    (0..=32).map(|k| 2.0 + 0.25 * k as f64).collect()
}

/// The closed loop's largest real part and the metric's peak at `v`: both where the rules give a
/// stable controller, the real part alone where they give an unstable one, neither where they
/// give no gains.
fn controlled(system: &System, v: f64) -> Result<Controlled, BicycleError> {
    Ok(match design(system, v, &Options::default())? {
        Ok(d) => (Some(d.eigenvalues.iter().map(|l| l.re).fold(f64::MIN, f64::max)), Some(d.hqm_peak.0)),
        Err(Failure::Unstable { eigenvalue, .. }) => (Some(eigenvalue.re), None),
        Err(_) => (None, None),
    })
}

/// The leaning rider with the manual controller, with and without the hip's passive stiffness and
/// damping: the closed loop's largest real part against speed above (without them the rider's
/// lean root stays unstable at every speed), the handling quality metric's peak below.
pub(super) fn leaning_rider_control() -> Result<Drawn, BicycleError> {
    let cases = [
        ("k9 = c9 = 0", System::new("lean", "browser-jason-lean", &[])?),
        ("k9 = 128, c9 = 50", lean_passive()?),
    ];
    let speeds = speeds();
    let mut results = Vec::new();
    for (_, system) in &cases {
        results.push(speeds.iter().map(|&v| controlled(system, v)).collect::<Result<Vec<_>, _>>()?);
    }
    let line = |k: usize, pick: fn(&Controlled) -> Option<f64>| Series {
        label: cases[k].0.to_string(),
        points: speeds.iter().zip(&results[k]).map(|(&v, r)| (v, pick(r).unwrap_or(f64::NAN))).collect(),
        color: k,
        ..Series::default()
    };
    let real = Panel {
        title: "the closed loop's largest real part (positive: unstable)".into(),
        x: Axis::new("speed [m/s]"),
        y: Axis::new("real part [1/s]"),
        series: vec![line(0, |r| r.0), line(1, |r| r.0)],
        ..Panel::default()
    };
    let hqm = Panel {
        title: "handling quality metric's peak (stable closed loops only)".into(),
        x: Axis::new("speed [m/s]"),
        y: Axis::new("HQM peak"),
        series: vec![line(1, |r| r.1)],
        ..Panel::default()
    };
    let mut data =
        Table::new(&["speed", "max re k9=c9=0", "HQM k9=c9=0", "max re k9=128 c9=50", "HQM k9=128 c9=50"]);
    for (k, &v) in speeds.iter().enumerate() {
        let [a, b] = [&results[0][k], &results[1][k]];
        data.row(vec![Cell::Number(v), a.0.into(), a.1.into(), b.0.into(), b.1.into()]);
    }
    Ok(Drawn { chart: Chart { panels: vec![real, hqm], ..Chart::default() }, data })
}
