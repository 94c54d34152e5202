//! The lateral-force figures: roll and steer after an impulse of roll torque and of lateral force
//! at the seat, and their Bode plots.

use super::{numbers_table, Drawn};
use crate::chart::{Axis, Chart, Panel, Series};
use crate::error::BicycleError;
use crate::response::{bode, parse_log_range, time_response, FrequencyResponse};
use crate::system::System;

/// The Rigid bicycle with rider Jason, with the lateral force at his seat.
fn lateral_system() -> Result<(System, usize, usize), BicycleError> {
    let system = System::new("lateral", "rigid-jason", &[])?;
    let info = system.info();
    let (roll, steer) =
        (info.coordinates[system.role("roll")?].name, info.coordinates[system.role("steer")?].name);
    let states = crate::linear::reduced_variables(&system).0;
    let find =
        |name: &str| states.iter().position(|s| s == name).ok_or(BicycleError::NoRole { role: "roll" });
    let (roll, steer) = (find(roll)?, find(steer)?);
    Ok((system, roll, steer))
}

const LATERAL_INPUTS: [(&str, &str); 2] = [("T4", "roll torque"), ("Fcl", "lateral force")];

pub(super) fn lateral_impulse() -> Result<Drawn, BicycleError> {
    let (system, roll, steer) = lateral_system()?;
    let torque = time_response(&system, 7.0, "T4", false, 5.0, 501)?;
    let force = time_response(&system, 7.0, "Fcl", false, 5.0, 501)?;
    let mut series = Vec::new();
    for (k, ((_, label), r)) in LATERAL_INPUTS.iter().zip([&torque, &force]).enumerate() {
        for (s, what) in [(roll, "roll"), (steer, "steer")] {
            let points = r.t.iter().zip(&r.x).map(|(&t, x)| (t, x[s])).collect();
            let label = format!("{what}, {label}");
            series.push(Series { label, points, dashed: s == steer, color: k, ..Series::default() });
        }
    }
    let panel = Panel {
        x: Axis::new("time [s]"),
        y: Axis::new("angle [rad] per unit impulse"),
        series,
        ..Panel::default()
    };
    let data = numbers_table(
        &["t", "roll_T4", "steer_T4", "roll_Fcl", "steer_Fcl"],
        (0..torque.t.len()).map(|i| {
            vec![torque.t[i], torque.x[i][roll], torque.x[i][steer], force.x[i][roll], force.x[i][steer]]
        }),
    );
    Ok(Drawn { chart: Chart::single("", panel), data })
}

/// The phases of one state for both inputs, on the branch where the roll torque's phase at the
/// lowest frequency lies in (-180, 180] degrees and the lateral force's is within 180 degrees of it.
fn matched_phases(torque: &FrequencyResponse, force: &FrequencyResponse, s: usize) -> [Vec<f64>; 2] {
    let turns = |x: f64| (x / 360.0).round() * 360.0;
    let t0 = torque.phase_deg[0][s];
    let shift_t = turns(t0);
    let shift_f = turns(force.phase_deg[0][s] - (t0 - shift_t));
    [
        torque.phase_deg.iter().map(|p| p[s] - shift_t).collect(),
        force.phase_deg.iter().map(|p| p[s] - shift_f).collect(),
    ]
}

pub(super) fn lateral_bode() -> Result<Drawn, BicycleError> {
    let (system, roll, steer) = lateral_system()?;
    let w = parse_log_range("1:20:200")?;
    let (torque, force) = (bode(&system, 7.0, "T4", &w)?, bode(&system, 7.0, "Fcl", &w)?);
    let phases = [matched_phases(&torque, &force, roll), matched_phases(&torque, &force, steer)];
    let (mut magnitude, mut phase) = (Vec::new(), Vec::new());
    for (k, ((_, label), b)) in LATERAL_INPUTS.iter().zip([&torque, &force]).enumerate() {
        for (n, (s, what)) in [(roll, "roll"), (steer, "steer")].into_iter().enumerate() {
            let label = format!("{what}, {label}");
            let m = w.iter().zip(&b.magnitude_db).map(|(&x, m)| (x, m[s])).collect();
            let p = w.iter().zip(&phases[n][k]).map(|(&x, &p)| (x, p)).collect();
            magnitude.push(Series {
                label: label.clone(),
                points: m,
                dashed: s == steer,
                color: k,
                ..Series::default()
            });
            phase.push(Series { label, points: p, dashed: s == steer, color: k, ..Series::default() });
        }
    }
    let x = Axis { label: "frequency [rad/s]".into(), log: true, range: None };
    let chart = Chart {
        panels: vec![
            Panel { x: x.clone(), y: Axis::new("magnitude [dB]"), series: magnitude, ..Panel::default() },
            Panel { x, y: Axis::new("phase [deg]"), series: phase, ..Panel::default() },
        ],
        ..Chart::default()
    };
    let data = numbers_table(
        &[
            "rad_per_s",
            "roll_T4_dB",
            "steer_T4_dB",
            "roll_Fcl_dB",
            "steer_Fcl_dB",
            "roll_T4_deg",
            "steer_T4_deg",
            "roll_Fcl_deg",
            "steer_Fcl_deg",
        ],
        (0..w.len()).map(|i| {
            vec![
                w[i],
                torque.magnitude_db[i][roll],
                torque.magnitude_db[i][steer],
                force.magnitude_db[i][roll],
                force.magnitude_db[i][steer],
                phases[0][0][i],
                phases[1][0][i],
                phases[0][1][i],
                phases[1][1][i],
            ]
        }),
    );
    Ok(Drawn { chart, data })
}
