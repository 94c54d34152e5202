//! The eigenvalue figures: eigenvalues against speed or the flywheel's rate with the stable band
//! shaded, their real parts alone, and root loci coloured by speed.

use super::{flywheel, flywheel_rate, Drawn, GYRO_RANGE};
use crate::chart::{Axis, Band, Chart, Panel, Series};
use crate::error::BicycleError;
use crate::modes::{linspace, parameter_sweep, speed_sweep, Vectors};
use crate::plots;
use crate::system::System;

/// The eigenvalues against speed from 0 to 10 m/s, the stable band shaded.
pub(super) fn speed_figure(system: &System, y_range: Option<(f64, f64)>) -> Result<Drawn, BicycleError> {
    let speeds = linspace(0.0, 10.0, 101);
    let sweep = speed_sweep(system, &speeds, Vectors::None)?;
    let chart = plots::sweep(&sweep, "", Axis::new("speed [m/s]"), y_range, "m/s");
    Ok(Drawn { chart, data: sweep.table("speed") })
}

/// The eigenvalues at 0.5 m/s against the flywheel's speed, 0 to 10000 rpm, the stable band of
/// rates shaded.
pub(super) fn flywheel_figure(system: &System) -> Result<Drawn, BicycleError> {
    let rpm = linspace(0.0, 10000.0, 201);
    let rates: Vec<f64> = rpm.iter().map(|&r| flywheel_rate(r)).collect();
    let mut sweep = parameter_sweep(system, 0.5, flywheel(system)?, &rates, Vectors::None)?;
    sweep.values.clone_from(&rpm);
    let chart = plots::sweep(&sweep, "", Axis::new("flywheel speed [rpm]"), GYRO_RANGE, "rpm");
    Ok(Drawn { chart, data: sweep.table("rpm") })
}

/// Speed bands a root locus is coloured by.
const SPEED_BANDS: [(f64, f64); 5] = [(0.0, 2.0), (2.0, 4.0), (4.0, 6.0), (6.0, 8.0), (8.0, 10.0)];

/// Every eigenvalue of a 0 to 10 m/s sweep in the complex plane, coloured by speed, the stable
/// half-plane shaded.
pub(super) fn root_locus(system: &System) -> Result<Drawn, BicycleError> {
    let speeds = linspace(0.0, 10.0, 101);
    let sweep = speed_sweep(system, &speeds, Vectors::None)?;
    let series = SPEED_BANDS
        .iter()
        .enumerate()
        .map(|(k, &(lo, hi))| {
            let in_band = |v: f64| v >= lo && (v < hi || (hi == 10.0 && v <= hi));
            let points = speeds
                .iter()
                .zip(&sweep.eigenvalues)
                .filter(|(&v, _)| in_band(v))
                .flat_map(|(_, e)| e.iter().map(|z| (z.re, z.im)))
                .collect();
            Series { label: format!("{lo}-{hi} m/s"), points, color: k, markers: true, ..Series::default() }
        })
        .collect();
    let panel = Panel {
        x: Axis::new("real [1/s]"),
        y: Axis::new("imaginary [1/s]"),
        bands: vec![Band { from: f64::MIN, to: 0.0 }],
        band_label: "stable (real part < 0)".into(),
        series,
        ..Panel::default()
    };
    Ok(Drawn { chart: Chart::single("", panel), data: sweep.table("speed") })
}

/// The real parts of the eigenvalues against speed, the stable band shaded, the vertical axis
/// limited to `y_range` when given; the legend names the modes alone, as every line is a real part.
pub(super) fn real_parts_figure(system: &System, y_range: Option<(f64, f64)>) -> Result<Drawn, BicycleError> {
    let mut drawn = speed_figure(system, y_range)?;
    for panel in &mut drawn.chart.panels {
        panel.series.retain(|s| !s.dashed);
        for s in &mut panel.series {
            if let Some(name) = s.label.strip_suffix(" real") {
                s.label = name.to_string();
            }
        }
        panel.y.label = "real part of the eigenvalues [1/s]".into();
    }
    Ok(drawn)
}
