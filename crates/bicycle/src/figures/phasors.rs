//! The phasor figures: each mode's eigenvector on the coordinates as a polar plot, the modes named
//! as in the sweeps, and the weave of the Whipple model beside the flexible rider's.

use super::Drawn;
use crate::chart::{Chart, Panel, PanelKind, Series};
use crate::error::BicycleError;
use crate::modes::{linspace, speed_sweep, state_index, Sweep, Vectors};
use crate::report::{Cell, Table};
use crate::system::System;
use kane_runtime::Complex;

/// The coordinates among a sweep's states (the eigenvector components a phasor plot shows).
fn coordinates(system: &System, sweep: &Sweep) -> Vec<usize> {
    (0..sweep.states.len()).filter(|&i| system.info().coordinate(&sweep.states[i]).is_some()).collect()
}

fn eigenvalue_text(z: Complex<f64>) -> String {
    if z.im == 0.0 {
        format!("{:.3}", z.re)
    } else {
        format!("{:.3}±{:.3}j", z.re, z.im.abs())
    }
}

/// A mode's phasors: its eigenvector's components on the coordinates, scaled so the largest has
/// length 1 (the phase is fixed by the sweep), as (coordinate, component).
fn phasors(system: &System, sweep: &Sweep, mode: usize) -> Vec<(String, Complex<f64>)> {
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
fn phasor_panel(title: String, phasors: &[(String, Complex<f64>)]) -> Panel {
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
fn phasor_title(name: &str, z: Complex<f64>) -> String {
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
fn phasor_row(first: Cell, name: &str, z: Complex<f64>, state: &str, c: Complex<f64>) -> Vec<Cell> {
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
pub(super) fn phasor_figure(system: &System, v: f64) -> Result<Drawn, BicycleError> {
    phasors_of(system, &sweep_at(system, v)?)
}

/// [`phasor_figure`] at any speed `v` (the explorer's slider): the modes named along a sweep from
/// 0 to 10 m/s (or to `v`, if faster) with `v` among its speeds.
pub fn mode_shapes(system: &System, v: f64) -> Result<Drawn, BicycleError> {
    crate::checks::check_speed(v)?;
    let mut values = linspace(0.0, v.abs().max(10.0), 101);
    if !values.iter().any(|&s| (s - v).abs() < 1e-12) {
        values.push(v);
        values.sort_by(f64::total_cmp);
    }
    let k = state_index(system, 1.0, system.info().coordinates[system.role("roll")?].name)?;
    let sweep = speed_sweep(system, &values, Vectors::Phase(Some(k)))?;
    phasors_of(system, &one_step(sweep, v)?)
}

/// The phasor panels and table of a one-step sweep with eigenvectors.
fn phasors_of(system: &System, sweep: &Sweep) -> Result<Drawn, BicycleError> {
    let sweep = sweep.clone();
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

/// The weave eigenvector at 5 m/s of the Whipple model (the benchmark bicycle, which the chapter
/// says the locked rider reproduces, left) beside the flexible rider's (right), each the mode its
/// 0 to 10 m/s sweep names the weave (for the flexible rider the mode that is the weave where the
/// classic modes are most recognisable, "dominated by frame roll and steer" at low speed, and in
/// the upper body's lean and twist by 5 m/s, as the chapter finds).
pub(super) fn weave_vectors_figure(flexible: &System) -> Result<Drawn, BicycleError> {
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
