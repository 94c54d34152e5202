//! The chapter's figures that the catalogue's models can draw, each as an SVG or PNG chart with its
//! data as CSV, and an index saying for each its caption, model, parameter set and the command
//! that draws it alone. The diagrams, the motion-capture data and the videos are listed as not
//! drawn.
//!
//! `figures` writes only into a named directory and replaces only files it wrote before (its
//! figure files, recognised by name, beside an index it wrote) unless forced; each file is written
//! atomically.

use crate::commands::FiguresRequest;
use crate::error::BicycleError;
use crate::modes::{linspace, parameter_sweep, speed_sweep, state_index, Sweep, Vectors};
use crate::plot::{
    band_label, sweep_chart, write_atomic, Axis, Band, Chart, ImageFormat, Panel, PanelKind, Series,
};
use crate::progress::{Progress, Silent};
use crate::report::{csv, Cell, Table};
use crate::response::{bode, parse_log_range, time_response, FrequencyResponse};
use crate::simulate::{simulate, SimulationConfig};
use crate::system::System;
use std::fmt::Write;
use std::path::Path;

/// What a figure shows and where it comes from.
#[derive(Clone, Copy, Debug)]
pub struct FigureSpec {
    /// The chapter's figure number (`4.14`).
    pub number: &'static str,
    /// File stem (`fig-4-14-gyrobike-simulation`).
    pub name: &'static str,
    /// Caption.
    pub caption: &'static str,
    /// The model(s).
    pub model: &'static str,
    /// The parameter set(s) and operating point.
    pub params: &'static str,
    draw: fn() -> Result<Drawn, BicycleError>,
}

/// A figure's chart and data.
struct Drawn {
    chart: Chart,
    data: Table,
}

/// One drawn figure.
pub struct Figure {
    /// What it shows.
    pub spec: FigureSpec,
    /// The chart.
    pub chart: Chart,
    /// The data, as a table (written as CSV).
    pub data: Table,
}

impl Figure {
    /// File stem.
    pub fn name(&self) -> &'static str {
        self.spec.name
    }
}

/// The chapter's figures that are not drawn, and why.
pub const NOT_DRAWN: [(&str, &str); 4] = [
    ("4.3", "diagram of the rider's arms"),
    ("4.17", "diagram of the de Lorenzo flexible rider"),
    ("4.22", "motion-capture data of no-hands riding"),
    ("videos", "the chapter's videos"),
];

/// The first line of the index, by which `figures` knows a directory it wrote.
const INDEX_TITLE: &str = "# Figures of Moore (2012), \"Extensions of the Whipple Model\"";
/// The index's file name.
pub const INDEX: &str = "README.md";

/// Eigenvalue axis of the GyroBike figures, as the chapter's.
const GYRO_RANGE: Option<(f64, f64)> = Some((-10.0, 10.0));

/// Every drawable figure, in the chapter's order.
pub const FIGURES: [FigureSpec; 19] = [
    FigureSpec {
        number: "4.1",
        name: "fig-4-01-lateral-impulse",
        caption: "Figure 4.1: roll and steer after an impulse of roll torque and of lateral force at the seat, 7 m/s",
        model: "lateral",
        params: "rigid-jason (Rigid bicycle, rider Jason), 7 m/s",
        draw: lateral_impulse,
    },
    FigureSpec {
        number: "4.2",
        name: "fig-4-02-lateral-frequency",
        caption: "Figure 4.2: Bode plot of roll and steer for a roll torque and a lateral force at the seat, 7 m/s",
        model: "lateral",
        params: "rigid-jason (Rigid bicycle, rider Jason), 7 m/s",
        draw: lateral_bode,
    },
    FigureSpec {
        number: "4.4",
        name: "fig-4-04-arms-root-locus",
        caption: "Figure 4.4: rider arms, eigenvalues from 0 to 10 m/s",
        model: "arms (lateral+arms)",
        params: "rigid+jason@2011 (Jason on the Rigid bicycle, 2011 seating)",
        draw: || root_locus(&arms()?),
    },
    FigureSpec {
        number: "4.5",
        name: "fig-4-05-arms-speed",
        caption: "Figure 4.5: rider arms, eigenvalues against speed",
        model: "arms (lateral+arms)",
        params: "rigid+jason@2011 (Jason on the Rigid bicycle, 2011 seating)",
        draw: || speed_figure(&arms()?, None),
    },
    FigureSpec {
        number: "4.6",
        name: "fig-4-06-arms-phasors-0.5",
        caption: "Figure 4.6: rider arms, eigenvectors at 0.5 m/s",
        model: "arms (lateral+arms)",
        params: "rigid+jason@2011, 0.5 m/s",
        draw: || phasor_figure(&arms()?, 0.5),
    },
    FigureSpec {
        number: "4.7",
        name: "fig-4-07-arms-phasors-3",
        caption: "Figure 4.7: rider arms, eigenvectors at 3 m/s",
        model: "arms (lateral+arms)",
        params: "rigid+jason@2011, 3 m/s",
        draw: || phasor_figure(&arms()?, 3.0),
    },
    FigureSpec {
        number: "4.8",
        name: "fig-4-08-arms-phasors-5",
        caption: "Figure 4.8: rider arms, eigenvectors at 5 m/s",
        model: "arms (lateral+arms)",
        params: "rigid+jason@2011, 5 m/s",
        draw: || phasor_figure(&arms()?, 5.0),
    },
    FigureSpec {
        number: "4.9",
        name: "fig-4-09-arms-phasors-8",
        caption: "Figure 4.9: rider arms, eigenvectors at 8 m/s",
        model: "arms (lateral+arms)",
        params: "rigid+jason@2011, 8 m/s",
        draw: || phasor_figure(&arms()?, 8.0),
    },
    FigureSpec {
        number: "4.10",
        name: "fig-4-10-gyrobike-speed",
        caption: "Figure 4.10: GyroBike without rider, eigenvalues against speed, flywheel still",
        model: "gyro",
        params: "gyrobike, flywheel not spinning",
        draw: || speed_figure(&System::new("gyro", "gyrobike", &[])?, GYRO_RANGE),
    },
    FigureSpec {
        number: "4.11",
        name: "fig-4-11-gyrobike-flywheel",
        caption: "Figure 4.11: GyroBike without rider at 0.5 m/s, eigenvalues against flywheel speed",
        model: "gyro",
        params: "gyrobike, 0.5 m/s, flywheel 0 to 10000 rpm",
        draw: || flywheel_figure(&System::new("gyro", "gyrobike", &[])?),
    },
    FigureSpec {
        number: "4.12",
        name: "fig-4-12-gyrobike-child-speed",
        caption: "Figure 4.12: GyroBike with the child rider, eigenvalues against speed, flywheel still",
        model: "gyro",
        params: "gyrobike-child, flywheel not spinning",
        draw: || speed_figure(&System::new("gyro", "gyrobike-child", &[])?, GYRO_RANGE),
    },
    FigureSpec {
        number: "4.13",
        name: "fig-4-13-gyrobike-child-flywheel",
        caption: "Figure 4.13: GyroBike with the child rider at 0.5 m/s, eigenvalues against flywheel speed",
        model: "gyro",
        params: "gyrobike-child, 0.5 m/s, flywheel 0 to 10000 rpm",
        draw: || flywheel_figure(&System::new("gyro", "gyrobike-child", &[])?),
    },
    FigureSpec {
        number: "4.14",
        name: "fig-4-14-gyrobike-simulation",
        caption: "Figure 4.14: GyroBike with the child rider at 0.5 m/s, flywheel at -5000 rpm, after u4(0) = 0.5 rad/s",
        model: "gyro (nonlinear)",
        params: "gyrobike-child, v = 0.5 m/s, u9 = -5000 rpm, u4(0) = 0.5 rad/s, 5 s",
        draw: gyro_simulation,
    },
    FigureSpec {
        number: "4.15",
        name: "fig-4-15-leaning-rider",
        caption: "Figure 4.15: leaning rider, eigenvalues against speed, no passive stiffness or damping",
        model: "lean",
        params: "browser-jason-lean (Browser bicycle, rider Jason), k9 = c9 = 0",
        draw: || speed_figure(&System::new("lean", "browser-jason-lean", &[])?, None),
    },
    FigureSpec {
        number: "4.16",
        name: "fig-4-16-leaning-rider-passive",
        caption: "Figure 4.16: leaning rider, eigenvalues against speed, k9 = 128 N m/rad, c9 = 50 N m s/rad",
        model: "lean",
        params: "browser-jason-lean with --set k9=128 --set c9=50",
        draw: || speed_figure(&lean_passive()?, None),
    },
    FigureSpec {
        number: "4.18",
        name: "fig-4-18-flexible-rider-real-parts",
        caption: "Figure 4.18: flexible rider (2007 model), real parts of the eigenvalues against speed; the weave is unstable at every speed",
        model: "flexible_rider",
        params: "delorenzo-2007",
        draw: || real_parts_figure(&flexible_2007()?, None),
    },
    FigureSpec {
        number: "4.19",
        name: "fig-4-19-flexible-rider-root-locus",
        caption: "Figure 4.19: flexible rider (2007 model), eigenvalues from 0 to 10 m/s",
        model: "flexible_rider",
        params: "delorenzo-2007",
        draw: || root_locus(&flexible_2007()?),
    },
    FigureSpec {
        number: "4.20",
        name: "fig-4-20-flexible-rider-weave-vectors",
        caption: "Figure 4.20: weave eigenvectors at 5 m/s, Whipple (benchmark) beside the flexible rider",
        model: "whipple and flexible_rider",
        params: "benchmark and delorenzo-2007, 5 m/s",
        draw: || weave_vectors_figure(&flexible_2007()?),
    },
    FigureSpec {
        number: "4.21",
        name: "fig-4-21-flexible-rider-stiff",
        caption: "Figure 4.21: flexible rider, stiffness x1000 and damping x30, real parts of the eigenvalues against speed (the rider modes lie off the axis)",
        model: "flexible_rider",
        params: "delorenzo with --set stiffness_factor=1000 --set damping_factor=30",
        // The bicycle's modes, which the stiff rider brings back, within the Whipple range; the
        // stiff rider's own modes (to -900 1/s) lie off the axis.
        draw: || real_parts_figure(&stiff_rider()?, Some((-10.0, 10.0))),
    },
];

fn arms() -> Result<System, BicycleError> {
    // The dissertation's arm parameters came from the 2011 seating rules.
    System::new("arms", "rigid+jason@2011", &[])
}

fn lean_passive() -> Result<System, BicycleError> {
    System::new("lean", "browser-jason-lean", &[("k9".into(), 128.0), ("c9".into(), 50.0)])
}

/// The flexible rider with the 2007 model's kinematics and dampers, whose numbers the chapter shows
/// (see the `delorenzo-2007` set).
fn flexible_2007() -> Result<System, BicycleError> {
    System::new("flexible_rider", "delorenzo-2007", &[])
}

fn stiff_rider() -> Result<System, BicycleError> {
    let factors = [("stiffness_factor".to_string(), 1000.0), ("damping_factor".to_string(), 30.0)];
    System::new("flexible_rider", "delorenzo", &factors)
}

/// The eigenvalue table of a sweep: the varied quantity, then each mode's real and imaginary part.
fn sweep_table(sweep: &Sweep, x_name: &str) -> Table {
    let mut header = vec![x_name.to_string()];
    for (k, name) in sweep.names.iter().enumerate() {
        header.push(format!("re{} {name}", k + 1));
        header.push(format!("im{} {name}", k + 1));
    }
    let mut t = Table::new(&header);
    for (x, step) in sweep.values.iter().zip(&sweep.eigenvalues) {
        let mut row = vec![Cell::Number(*x)];
        row.extend(step.iter().flat_map(|z| [Cell::Number(z.re), Cell::Number(z.im)]));
        t.row(row);
    }
    t
}

fn numbers_table(header: &[&str], rows: impl Iterator<Item = Vec<f64>>) -> Table {
    let mut t = Table::new(header);
    t.rows = rows.map(|r| r.into_iter().map(Cell::Number).collect()).collect();
    t
}

/// rad/s of the flywheel relative to the front wheel for `rpm` (spinning like the front wheel).
fn flywheel_rate(rpm: f64) -> f64 {
    -rpm * 2.0 * std::f64::consts::PI / 60.0
}

/// The eigenvalues against speed from 0 to 10 m/s, the stable band shaded.
fn speed_figure(system: &System, y_range: Option<(f64, f64)>) -> Result<Drawn, BicycleError> {
    let speeds = linspace(0.0, 10.0, 101);
    let sweep = speed_sweep(system, &speeds, Vectors::None)?;
    let chart = sweep_chart(&sweep, &sweep.names, "", Axis::new("speed [m/s]"), y_range, "m/s");
    Ok(Drawn { chart, data: sweep_table(&sweep, "speed") })
}

/// The flywheel's spin rate: the model's nominal rate.
fn flywheel(system: &System) -> Result<&'static str, BicycleError> {
    let info = system.info();
    let k = *info.roles.nominal_rates.first().ok_or(BicycleError::NoRole { role: "flywheel rate" })?;
    Ok(info.speeds[k].name)
}

/// The eigenvalues at 0.5 m/s against the flywheel's speed, 0 to 10000 rpm, the stable band of
/// rates shaded.
fn flywheel_figure(system: &System) -> Result<Drawn, BicycleError> {
    let rpm = linspace(0.0, 10000.0, 201);
    let rates: Vec<f64> = rpm.iter().map(|&r| flywheel_rate(r)).collect();
    let mut sweep = parameter_sweep(system, 0.5, flywheel(system)?, &rates, Vectors::None)?;
    sweep.values.clone_from(&rpm);
    let chart = sweep_chart(&sweep, &sweep.names, "", Axis::new("flywheel speed [rpm]"), GYRO_RANGE, "rpm");
    Ok(Drawn { chart, data: sweep_table(&sweep, "rpm") })
}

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

fn lateral_impulse() -> Result<Drawn, BicycleError> {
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

fn lateral_bode() -> Result<Drawn, BicycleError> {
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

/// The chapter's nonlinear GyroBike run: the child rider, 0.5 m/s, the flywheel at -5000 rpm and a
/// roll-rate kick of 0.5 rad/s, for 5 s; roll and steer rates above, forward speed and flywheel
/// rate below.
fn gyro_simulation() -> Result<Drawn, BicycleError> {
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

/// Speed bands a root locus is coloured by.
const SPEED_BANDS: [(f64, f64); 5] = [(0.0, 2.0), (2.0, 4.0), (4.0, 6.0), (6.0, 8.0), (8.0, 10.0)];

/// Every eigenvalue of a 0 to 10 m/s sweep in the complex plane, coloured by speed, the stable
/// half-plane shaded.
fn root_locus(system: &System) -> Result<Drawn, BicycleError> {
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
    Ok(Drawn { chart: Chart::single("", panel), data: sweep_table(&sweep, "speed") })
}

/// The coordinates among a sweep's states (the eigenvector components a phasor plot shows).
fn coordinates(system: &System, sweep: &Sweep) -> Vec<usize> {
    (0..sweep.states.len()).filter(|&i| system.info().coordinate(&sweep.states[i]).is_some()).collect()
}

fn eigenvalue_text(z: kane_runtime::Complex<f64>) -> String {
    if z.im == 0.0 {
        format!("{:.3}", z.re)
    } else {
        format!("{:.3}±{:.3}j", z.re, z.im.abs())
    }
}

/// A mode's phasors: its eigenvector's components on the coordinates, scaled so the largest has
/// length 1 (the phase is fixed by the sweep), as (coordinate, component).
fn phasors(system: &System, sweep: &Sweep, mode: usize) -> Vec<(String, kane_runtime::Complex<f64>)> {
    let info = system.info();
    let v = &sweep.eigenvectors[0][mode];
    let coordinates = coordinates(system, sweep);
    let largest = coordinates.iter().map(|&i| v[i].norm()).fold(0.0, f64::max);
    let scale = if largest > 0.0 { 1.0 / largest } else { 1.0 };
    coordinates
        .iter()
        .map(|&i| {
            let name = &sweep.states[i];
            let role = info.roles.coordinates.iter().find(|c| info.coordinates[c.1].name == name.as_str());
            let doc = info.coordinate(name).map_or("", |k| crate::modes::short_doc(info.coordinates[k].doc));
            let label = role.map_or(format!("{name} {doc}"), |(role, _)| format!("{name} {role}"));
            (label, v[i] * scale)
        })
        .collect()
}

/// The 0 to 10 m/s sweep of the other figures (0.1 m/s apart) with eigenvectors, their phase fixed
/// on the roll angle.
fn tracked_sweep(system: &System) -> Result<Sweep, BicycleError> {
    let info = system.info();
    let k = state_index(system, 1.0, info.coordinates[system.role("roll")?].name)?;
    speed_sweep(system, &linspace(0.0, 10.0, 101), Vectors::Phase(Some(k)))
}

/// The step of `sweep` at speed `v`, which must be on its grid.
fn step_at(sweep: &Sweep, v: f64) -> Result<usize, BicycleError> {
    sweep
        .values
        .iter()
        .position(|&s| (s - v).abs() < 1e-12)
        .ok_or(BicycleError::NotFinite { name: "a phasor speed on the 0.1 m/s grid" })
}

/// `sweep` cut to its step at speed `v`, the modes keeping their names.
fn one_step(mut sweep: Sweep, v: f64) -> Result<Sweep, BicycleError> {
    let step = step_at(&sweep, v)?;
    sweep.values = vec![sweep.values[step]];
    sweep.eigenvalues = vec![sweep.eigenvalues.swap_remove(step)];
    sweep.eigenvectors = vec![sweep.eigenvectors.swap_remove(step)];
    Ok(sweep)
}

/// The eigenvalues and eigenvectors at speed `v` (phase fixed on the roll angle), with the modes
/// named as in the 0 to 10 m/s sweep of the other figures, which has `v` on its grid.
fn sweep_at(system: &System, v: f64) -> Result<Sweep, BicycleError> {
    one_step(tracked_sweep(system)?, v)
}

/// One polar panel of phasors, as the chapter draws them: each component a line from the origin
/// at its phase angle [deg] with its length (radius 0 to 1) and a dot at its tip, a colour and a
/// legend entry per coordinate.
fn phasor_panel(title: String, phasors: &[(String, kane_runtime::Complex<f64>)]) -> Panel {
    let series = phasors
        .iter()
        .enumerate()
        .map(|(k, (label, c))| {
            let angle = c.arg().to_degrees();
            Series {
                label: label.clone(),
                points: vec![(angle, 0.0), (angle, c.norm())],
                color: k,
                tip: true,
                ..Series::default()
            }
        })
        .collect();
    Panel { kind: PanelKind::Polar, title, series, ..Panel::default() }
}

/// A phasor panel's title: the mode's name and its eigenvalue.
fn phasor_title(name: &str, z: kane_runtime::Complex<f64>) -> String {
    format!("{name}: λ = {} 1/s", eigenvalue_text(z))
}

/// Panels per row of a grid of `n` phasor panels: one row up to three, then rows of two or three.
fn phasor_columns(n: usize) -> usize {
    match n {
        0..=3 => n,
        4 => 2,
        _ => 3,
    }
}

/// A row of the phasor table: the mode (or model), its name and eigenvalue, and the state's
/// component as drawn (real and imaginary parts, length and angle in degrees).
fn phasor_row(
    first: Cell,
    name: &str,
    z: kane_runtime::Complex<f64>,
    state: &str,
    c: kane_runtime::Complex<f64>,
) -> Vec<Cell> {
    vec![
        first,
        name.into(),
        z.re.into(),
        z.im.into(),
        state.into(),
        c.re.into(),
        c.im.into(),
        c.norm().into(),
        c.arg().to_degrees().into(),
    ]
}

const PHASOR_HEADER: [&str; 9] = [
    "mode",
    "name",
    "eigenvalue_re",
    "eigenvalue_im",
    "state",
    "component_re",
    "component_im",
    "magnitude",
    "angle_deg",
];

/// Phasors of each mode's eigenvector at speed `v`, a panel per mode (one of each complex pair):
/// its components on the coordinates of the reduced model, phase fixed on the roll angle and
/// scaled so the largest has length 1, the mode named as in every other plot.
fn phasor_figure(system: &System, v: f64) -> Result<Drawn, BicycleError> {
    let sweep = sweep_at(system, v)?;
    let mut panels = Vec::new();
    let mut data = Table::new(&PHASOR_HEADER);
    for (mode, z) in sweep.eigenvalues[0].iter().enumerate() {
        // One of each complex pair: the other's vector is the conjugate.
        if z.im < 0.0 {
            continue;
        }
        let phasors = phasors(system, &sweep, mode);
        for (state, c) in &phasors {
            data.row(phasor_row(Cell::Number((mode + 1) as f64), &sweep.names[mode], *z, state, *c));
        }
        panels.push(phasor_panel(phasor_title(&sweep.names[mode], *z), &phasors));
    }
    let columns = phasor_columns(panels.len());
    Ok(Drawn { chart: Chart { panels, columns, ..Chart::default() }, data })
}

/// The real parts of the eigenvalues against speed, the stable band shaded, the vertical axis
/// limited to `y_range` when given; the legend names the modes alone, as every line is a real part.
fn real_parts_figure(system: &System, y_range: Option<(f64, f64)>) -> Result<Drawn, BicycleError> {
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

/// The weave eigenvector at 5 m/s of the Whipple model (the benchmark bicycle, which the chapter
/// says the locked rider reproduces, left) beside the flexible rider's (right), each the mode its
/// 0 to 10 m/s sweep names the weave (for the flexible rider the mode that is the weave where the
/// classic modes are most recognisable, "dominated by frame roll and steer" at low speed, and in
/// the upper body's lean and twist by 5 m/s, as the chapter finds).
fn weave_vectors_figure(flexible: &System) -> Result<Drawn, BicycleError> {
    let whipple = System::new("whipple", "benchmark", &[])?;
    let mut panels = Vec::new();
    let mut data = Table::new(&PHASOR_HEADER);
    data.header[0] = "model".into();
    for (label, system) in [("Whipple", &whipple), ("flexible rider", flexible)] {
        let sweep = sweep_at(system, 5.0)?;
        // The pair's member with the positive imaginary part (its vector's conjugate is the other's).
        let weave = |m: &usize| sweep.names[*m] == "weave";
        let modes = 0..sweep.names.len();
        let mode = modes
            .clone()
            .filter(weave)
            .find(|&m| sweep.eigenvalues[0][m].im >= 0.0)
            .or_else(|| modes.clone().find(weave))
            .ok_or(BicycleError::NoRole { role: "weave mode" })?;
        let z = sweep.eigenvalues[0][mode];
        let phasors = phasors(system, &sweep, mode);
        for (state, c) in &phasors {
            data.row(phasor_row(label.into(), &sweep.names[mode], z, state, *c));
        }
        panels.push(phasor_panel(phasor_title(&format!("{label}: {}", sweep.names[mode]), z), &phasors));
    }
    // The Whipple model left, the flexible rider right, as the chapter's.
    Ok(Drawn { chart: Chart { panels, columns: 2, ..Chart::default() }, data })
}

impl FigureSpec {
    /// Draw the figure.
    pub fn draw(&self) -> Result<Figure, BicycleError> {
        let mut drawn =
            (self.draw)().map_err(|e| BicycleError::Figure { number: self.number, source: Box::new(e) })?;
        drawn.chart.title = self.caption.to_string();
        Ok(Figure { spec: *self, chart: drawn.chart, data: drawn.data })
    }

    /// The command that draws this figure alone.
    pub fn command(&self, format: ImageFormat) -> String {
        format!("bicycle figures --out DIR --format {} --only {}", format.extension(), self.number)
    }
}

/// Every figure the catalogue can draw, in the chapter's order.
pub fn figures() -> Result<Vec<Figure>, BicycleError> {
    FIGURES.iter().map(FigureSpec::draw).collect()
}

/// The index: each figure's files, caption, model, parameters and the command that draws it alone,
/// and the figures not drawn.
fn index(format: ImageFormat) -> String {
    let mut index = format!(
        "{INDEX_TITLE}\n\nWritten by `bicycle figures`; each figure's data is the CSV file beside it.\n\n"
    );
    for f in &FIGURES {
        let _ = writeln!(
            index,
            "- {} `{}.{}` (data `{}.csv`): {}. Model `{}`, parameters {}. Alone: `{}`",
            f.number,
            f.name,
            format.extension(),
            f.name,
            f.caption.split_once(": ").map_or(f.caption, |c| c.1),
            f.model,
            f.params,
            f.command(format)
        );
    }
    index.push_str("\nNot drawn:\n");
    for (figure, why) in NOT_DRAWN {
        let _ = writeln!(index, "- {figure}: {why}");
    }
    index
}

/// Whether `dir` holds an index this command wrote.
fn has_our_index(dir: &Path) -> bool {
    std::fs::read_to_string(dir.join(INDEX)).is_ok_and(|text| text.lines().next() == Some(INDEX_TITLE))
}

/// Whether `file` (a name in `dir`) may be replaced: it does not exist, or it is this command's
/// own (the index it wrote, or a figure file named as ours beside that index), or `force`.
fn may_replace(dir: &Path, file: &str, force: bool) -> bool {
    if force || !dir.join(file).exists() {
        return true;
    }
    let ours = file == INDEX
        || FIGURES.iter().any(|f| ["svg", "png", "csv"].iter().any(|e| file == format!("{}.{e}", f.name)));
    ours && has_our_index(dir)
}

/// Write every figure into `dir` as SVG (see [`write_figures_with`]); returns the files written.
pub fn write_figures(dir: &Path) -> Result<Vec<String>, BicycleError> {
    let request = FiguresRequest { out: dir.to_path_buf(), ..FiguresRequest::default() };
    write_figures_with(&request, &Silent)
}

/// Write the requested figures into `request.out` (`NAME.svg` or `NAME.png`, and `NAME.csv`) and
/// the index `README.md`; returns the files written. Refuses an empty directory name, and a file it
/// did not write before unless `force`; writes each file atomically.
pub fn write_figures_with(
    request: &FiguresRequest,
    progress: &dyn Progress,
) -> Result<Vec<String>, BicycleError> {
    let dir = &request.out;
    if dir.as_os_str().is_empty() {
        return Err(BicycleError::Refused {
            path: String::new(),
            reason: "the directory name is empty; name one, for example --out figures".into(),
        });
    }
    let chosen: Vec<&FigureSpec> = if request.only.is_empty() {
        FIGURES.iter().collect()
    } else {
        request
            .only
            .iter()
            .map(|n| {
                FIGURES.iter().find(|f| f.number == n.trim_start_matches("Figure ").trim()).ok_or_else(|| {
                    BicycleError::Refused {
                        path: dir.display().to_string(),
                        reason: format!(
                            "there is no drawable figure `{n}` (they are: {})",
                            FIGURES.iter().map(|f| f.number).collect::<Vec<_>>().join(", ")
                        ),
                    }
                })
            })
            .collect::<Result<_, _>>()?
    };
    let extension = request.format.extension();
    let mut names: Vec<String> =
        chosen.iter().flat_map(|f| [format!("{}.{extension}", f.name), format!("{}.csv", f.name)]).collect();
    names.push(INDEX.to_string());
    if let Some(file) = names.iter().find(|f| !may_replace(dir, f, request.force)) {
        return Err(BicycleError::Refused {
            path: dir.join(file).display().to_string(),
            reason: "it exists and `bicycle figures` did not write it; choose another --out directory or add --force"
                .into(),
        });
    }
    let io = |e: std::io::Error| BicycleError::Io { path: dir.display().to_string(), reason: e.to_string() };
    std::fs::create_dir_all(dir).map_err(io)?;
    let mut written = Vec::new();
    for (k, spec) in chosen.iter().enumerate() {
        progress.update("figures", k as u64, chosen.len() as u64);
        let figure = spec.draw()?;
        let image = match request.format {
            ImageFormat::Svg => figure.chart.to_svg().into_bytes(),
            ImageFormat::Png => figure.chart.to_png()?,
        };
        let data = csv("figures", &figure.data)?;
        for (file, bytes) in
            [(format!("{}.{extension}", spec.name), image), (format!("{}.csv", spec.name), data.into_bytes())]
        {
            let path = dir.join(file);
            write_atomic(&path, &bytes)?;
            written.push(path.display().to_string());
        }
    }
    progress.update("figures", chosen.len() as u64, chosen.len() as u64);
    let path = dir.join(INDEX);
    write_atomic(&path, index(request.format).as_bytes())?;
    written.push(path.display().to_string());
    Ok(written)
}

/// The legend entry of the stable bands of a figure (for tests and captions).
pub fn stable_band_label(figure: &Figure) -> Option<String> {
    figure.chart.panels.iter().find(|p| !p.bands.is_empty()).map(|p| {
        if p.band_label.is_empty() {
            band_label(&p.bands, "")
        } else {
            p.band_label.clone()
        }
    })
}
