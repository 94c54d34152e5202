//! Beyond the chapter: the benchmark bicycle on knife edges beside the same bicycle on tyres that
//! slip (the Schwalbe tyre at 400 kPa), and the kick plate's push on the rear tyre.

use super::Drawn;
use crate::chart::{Axis, Chart, Panel, Series};
use crate::error::BicycleError;
use crate::modes::{linspace, speed_sweep, Vectors};
use crate::plots;
use crate::report::{Cell, Table};
use crate::simulate::{simulate, Pulse, SimulationConfig};
use crate::system::System;

/// The bicycle on the measured tyre (slopes at its static loads).
fn on_tyres() -> Result<System, BicycleError> {
    System::new("whipple+tyres", "benchmark+schwalbe-400kpa", &[])
}

/// Eigenvalues against speed, 0 to 10 m/s, knife edge and tyres side by side on one scale.
pub(super) fn knife_edge_beside_tyres() -> Result<Drawn, BicycleError> {
    let speeds = linspace(0.0, 10.0, 101);
    let system = on_tyres()?;
    let knife_edge = system.on_knife_edges()?.ok_or(BicycleError::NoRole { role: "knife-edge model" })?;
    let knife = speed_sweep(&knife_edge, &speeds, Vectors::None)?;
    let tyres = speed_sweep(&system, &speeds, Vectors::None)?;
    let (names, x) = ((knife_edge.info().name, system.info().name), Axis::new("speed [m/s]"));
    let chart = plots::beside_knife_edge((names.0, &knife), (names.1, &tyres), "", x, "m/s");
    let (mut data, more) = (knife.table("speed"), tyres.table("speed"));
    for name in data.header.iter_mut().skip(1) {
        *name = format!("knife edge {name}");
    }
    data.header.extend(more.header.iter().skip(1).map(|name| format!("tyres {name}")));
    for (row, extra) in data.rows.iter_mut().zip(more.rows) {
        row.extend(extra.into_iter().skip(1));
    }
    Ok(Drawn { chart, data })
}

/// The kick plate's push, 100 N on the rear tyre for 0.1 s at 4.3 m/s (inside the self-stable
/// speeds on this tyre), with the tyre's Magic Formula and with its linear law: roll, steer and the
/// rear tyre's relaxed slip against time.
pub(super) fn kick_plate() -> Result<Drawn, BicycleError> {
    let system = on_tyres()?;
    let info = system.info();
    let config = |linear_tyres| SimulationConfig {
        speed: 4.3,
        t_end: 6.0,
        outputs: 601,
        pulses: vec![Pulse { input: "Fyr".into(), value: 100.0, start: 0.5, end: 0.6 }],
        linear_tyres,
        ..SimulationConfig::default()
    };
    let runs = [
        ("Magic Formula", simulate(&system, &config(false))?),
        ("linear law", simulate(&system, &config(true))?),
    ];
    let shown = [
        ("q4", "roll angle [rad]"),
        ("q7", "steer angle [rad]"),
        ("alpha_r", "rear tyre relaxed slip [rad]"),
    ];
    let mut data = Table::new(&["t"]);
    let mut panels = Vec::new();
    for &(name, label) in &shown {
        let k = info.coordinate(name).ok_or(BicycleError::NoRole { role: "a tyre's relaxed slip" })?;
        let series = runs
            .iter()
            .enumerate()
            .map(|(color, (law, sim))| Series {
                label: law.to_string(),
                points: sim.t.iter().zip(&sim.q).map(|(&t, q)| (t, q[k])).collect(),
                color,
                dashed: color == 1,
                ..Series::default()
            })
            .collect();
        panels.push(Panel { x: Axis::new("time [s]"), y: Axis::new(label), series, ..Panel::default() });
        data.header.extend(runs.iter().map(|(law, _)| format!("{name} {law}")));
    }
    for (step, &t) in runs[0].1.t.iter().enumerate() {
        let mut row = vec![Cell::Number(t)];
        for &(name, _) in &shown {
            let k = info.coordinate(name).expect("found above");
            row.extend(runs.iter().map(|(_, sim)| Cell::Number(sim.q[step][k])));
        }
        data.rows.push(row);
    }
    Ok(Drawn { chart: Chart { title: String::new(), panels, columns: 0 }, data })
}
