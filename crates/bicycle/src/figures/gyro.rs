//! The GyroBike's nonlinear run: the child rider with the flywheel spinning, after a roll-rate kick.

use super::{flywheel, flywheel_rate, numbers_table, Drawn};
use crate::chart::{Axis, Chart, Panel, Series};
use crate::error::BicycleError;
use crate::simulate::{simulate, SimulationConfig};
use crate::system::System;

/// The chapter's nonlinear GyroBike run: the child rider, 0.5 m/s, the flywheel at -5000 rpm and a
/// roll-rate kick of 0.5 rad/s, for 5 s; roll and steer rates above, forward speed and flywheel
/// rate below.
pub(super) fn gyro_simulation() -> Result<Drawn, BicycleError> {
    let system = System::new("gyro", "gyrobike-child", &[])?;
    let spin = flywheel(&system)?;
    let system = system.with_nominal(&[(spin.to_string(), flywheel_rate(5000.0))]);
    let info = system.info();
    let (roll, steer) = (system.role("roll")?, system.role("steer")?);
    let flywheel_index = info.speed(spin).ok_or(BicycleError::NoRole { role: "flywheel rate" })?;
    // Speeds follow their coordinates (`u_i = q_i'`), so the roll rate has the roll's index.
    let config = SimulationConfig {
        speed: 0.5,
        t_end: 5.0,
        outputs: 501,
        initial: vec![(info.speeds[roll].name.to_string(), 0.5)],
        ..Default::default()
    };
    let sim = simulate(&system, &config)?;
    let (forward, per_speed) = system.forward_rate(1.0)?;
    let v: Vec<f64> = sim.u.iter().map(|u| u[forward] / per_speed).collect();
    let rpm: Vec<f64> =
        sim.u.iter().map(|u| u[flywheel_index] * 60.0 / (2.0 * std::f64::consts::PI)).collect();
    let line = |label: String, values: Vec<f64>, color: usize, right: bool| Series {
        label,
        points: sim.t.iter().copied().zip(values).collect(),
        color,
        right,
        ..Series::default()
    };
    let rate = |k: usize| sim.u.iter().map(|u| u[k]).collect::<Vec<_>>();
    let rates = Panel {
        x: Axis::new("time [s]"),
        y: Axis::new("rate [rad/s]"),
        series: vec![
            line(format!("roll rate {}", info.speeds[roll].name), rate(roll), 0, false),
            line(format!("steer rate {}", info.speeds[steer].name), rate(steer), 1, false),
        ],
        ..Panel::default()
    };
    let motion = Panel {
        x: Axis::new("time [s]"),
        y: Axis::new("forward speed [m/s]"),
        y2: Some(Axis::new("flywheel rate [rpm]")),
        series: vec![
            line("forward speed v (left)".into(), v.clone(), 2, false),
            line(format!("flywheel rate {spin} (right)"), rpm.clone(), 3, true),
        ],
        ..Panel::default()
    };
    let data = numbers_table(
        &["t", "q4", "q7", "u4", "u7", "v", "u9_rpm", "energy"],
        (0..sim.t.len()).map(|k| {
            vec![
                sim.t[k],
                sim.q[k][roll],
                sim.q[k][steer],
                sim.u[k][roll],
                sim.u[k][steer],
                v[k],
                rpm[k],
                sim.energy[k],
            ]
        }),
    );
    Ok(Drawn { chart: Chart { panels: vec![rates, motion], ..Chart::default() }, data })
}
