//! The chapter's figures that the catalogue's models can draw, each as an SVG plot with its data as
//! CSV. The diagrams, the motion-capture data and the videos are listed as not drawn.

use crate::error::BicycleError;
use crate::modes::{linspace, parameter_sweep, speed_sweep, Sweep, Vectors};
use crate::plot::{simulation_chart, sweep_chart, Chart, Series};
use crate::response::{bode, parse_log_range, time_response};
use crate::simulate::{simulate, SimulationConfig};
use crate::system::System;
use std::fmt::Write;
use std::path::Path;

/// One figure: its file stem, what it shows, and its chart and data.
pub struct Figure {
    /// File stem (`fig-4-10-gyrobike-speed`): `.svg` and `.csv` are written.
    pub name: &'static str,
    /// Caption, with the chapter's figure number.
    pub caption: &'static str,
    /// The plot.
    pub chart: Chart,
    /// The data, as CSV text.
    pub csv: String,
}

/// The chapter's figures that are not drawn, and why.
pub const NOT_DRAWN: [(&str, &str); 4] = [
    ("4.3", "diagram of the rider's arms"),
    ("4.17", "diagram of the de Lorenzo flexible rider"),
    ("4.22", "motion-capture data of no-hands riding"),
    ("videos", "the chapter's videos"),
];

fn sweep_csv(sweep: &Sweep, x_name: &str, x: &[f64]) -> String {
    let n = sweep.eigenvalues.first().map_or(0, Vec::len);
    let mut csv = String::from(x_name);
    for k in 1..=n {
        let _ = write!(csv, ",re{k},im{k}");
    }
    csv.push('\n');
    for (xi, step) in x.iter().zip(&sweep.eigenvalues) {
        let _ = write!(csv, "{xi:?}");
        for z in step {
            let _ = write!(csv, ",{:?},{:?}", z.re, z.im);
        }
        csv.push('\n');
    }
    csv
}

fn columns_csv(header: &[String], rows: impl Iterator<Item = Vec<f64>>) -> String {
    let mut csv = header.join(",");
    csv.push('\n');
    for row in rows {
        csv.push_str(&row.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(","));
        csv.push('\n');
    }
    csv
}

/// rad/s of the flywheel relative to the front wheel for `rpm` (spinning like the front wheel).
fn flywheel_rate(rpm: f64) -> f64 {
    -rpm * 2.0 * std::f64::consts::PI / 60.0
}

fn speed_figure(name: &'static str, caption: &'static str, system: &System) -> Result<Figure, BicycleError> {
    let speeds = linspace(0.0, 10.0, 101);
    let sweep = speed_sweep(system, &speeds, Vectors::None)?;
    Ok(Figure {
        name,
        caption,
        chart: sweep_chart(&sweep, caption, "speed [m/s]"),
        csv: sweep_csv(&sweep, "speed", &speeds),
    })
}

/// The flywheel's spin rate: the model's nominal rate.
fn flywheel(system: &System) -> Result<&'static str, BicycleError> {
    let info = system.info();
    let k = *info.roles.nominal_rates.first().ok_or(BicycleError::NoRole { role: "flywheel rate" })?;
    Ok(info.speeds[k].name)
}

fn flywheel_figure(
    name: &'static str,
    caption: &'static str,
    system: &System,
    max_rpm: f64,
) -> Result<Figure, BicycleError> {
    let rpm = linspace(0.0, max_rpm, 101);
    let rates: Vec<f64> = rpm.iter().map(|&r| flywheel_rate(r)).collect();
    let mut sweep = parameter_sweep(system, 0.5, flywheel(system)?, &rates, Vectors::None)?;
    sweep.values.clone_from(&rpm);
    Ok(Figure {
        name,
        caption,
        chart: sweep_chart(&sweep, caption, "flywheel speed [rpm]"),
        csv: sweep_csv(&sweep, "rpm", &rpm),
    })
}

/// Roll and steer responses of the Rigid bicycle with rider Jason at 7 m/s to a roll torque and to a
/// lateral force at his seat (impulse in time, magnitude in frequency).
fn lateral_figures() -> Result<[Figure; 2], BicycleError> {
    let system = System::new("lateral", "rigid-jason", &[])?;
    let (torque, force) = (
        time_response(&system, 7.0, "T4", false, 5.0, 501)?,
        time_response(&system, 7.0, "Fcl", false, 5.0, 501)?,
    );
    let state = |role| -> Result<usize, BicycleError> {
        let name = system.info().coordinates[system.role(role)?].name;
        torque.states.iter().position(|s| s == name).ok_or(BicycleError::NoRole { role })
    };
    let (roll, steer) = (state("roll")?, state("steer")?);
    let mut series = Vec::new();
    for (k, (label, r)) in [("roll torque", &torque), ("lateral force", &force)].into_iter().enumerate() {
        for (s, what) in [(roll, "roll"), (steer, "steer")] {
            let points = r.t.iter().zip(&r.x).map(|(&t, x)| (t, x[s])).collect();
            let label = format!("{what}, {label}");
            series.push(Series { label, points, dashed: s == steer, color: k, markers: false });
        }
    }
    let caption = "Figure 4.1: impulse responses to a roll torque and a lateral force at the seat";
    let impulse = Figure {
        name: "fig-4-01-lateral-impulse",
        caption,
        chart: Chart {
            title: caption.into(),
            x_label: "time [s]".into(),
            y_label: "angle [rad]".into(),
            series,
        },
        csv: columns_csv(
            &["t", "roll_T4", "steer_T4", "roll_Fcl", "steer_Fcl"].map(String::from),
            (0..torque.t.len()).map(|i| {
                vec![torque.t[i], torque.x[i][roll], torque.x[i][steer], force.x[i][roll], force.x[i][steer]]
            }),
        ),
    };
    let w = parse_log_range("0.1:100:200")?;
    let (bt, bf) = (bode(&system, 7.0, "T4", &w)?, bode(&system, 7.0, "Fcl", &w)?);
    let mut series = Vec::new();
    for (k, (label, b)) in [("roll torque", &bt), ("lateral force", &bf)].into_iter().enumerate() {
        for (s, what) in [(roll, "roll"), (steer, "steer")] {
            let points = w.iter().zip(&b.magnitude_db).map(|(&x, m)| (x.log10(), m[s])).collect();
            let label = format!("{what}, {label}");
            series.push(Series { label, points, dashed: s == steer, color: k, markers: false });
        }
    }
    let caption = "Figure 4.2: frequency responses to a roll torque and a lateral force at the seat";
    let frequency = Figure {
        name: "fig-4-02-lateral-frequency",
        caption,
        chart: Chart {
            title: caption.into(),
            x_label: "log10 frequency [rad/s]".into(),
            y_label: "magnitude [dB]".into(),
            series,
        },
        csv: columns_csv(
            &["rad_per_s", "roll_T4_dB", "steer_T4_dB", "roll_Fcl_dB", "steer_Fcl_dB"].map(String::from),
            (0..w.len()).map(|i| {
                vec![
                    w[i],
                    bt.magnitude_db[i][roll],
                    bt.magnitude_db[i][steer],
                    bf.magnitude_db[i][roll],
                    bf.magnitude_db[i][steer],
                ]
            }),
        ),
    };
    Ok([impulse, frequency])
}

/// The GyroBike at 0.5 m/s with the flywheel at 5000 rpm and a 0.5 rad/s roll-rate kick.
fn gyro_simulation() -> Result<Figure, BicycleError> {
    let system = System::new("gyro", "gyrobike", &[])?;
    let spin = flywheel(&system)?.to_string();
    let system = system.with_nominal(&[(spin, flywheel_rate(5000.0))]);
    // Speeds follow their coordinates (`u_i = q_i'`), so the roll rate has the roll's index.
    let roll_rate = system.info().speeds[system.role("roll")?].name.to_string();
    let config = SimulationConfig {
        speed: 0.5,
        t_end: 5.0,
        outputs: 501,
        initial: vec![(roll_rate, 0.5)],
        ..Default::default()
    };
    let sim = simulate(&system, &config)?;
    let caption = "Figure 4.14: the GyroBike at 0.5 m/s, flywheel at 5000 rpm, after a roll-rate kick";
    let info = system.info();
    let mut header = vec!["t".to_string()];
    header.extend(info.coordinates.iter().chain(info.speeds).map(|v| v.name.to_string()));
    header.push("energy".into());
    let rows = (0..sim.t.len()).map(|k| {
        let mut row = vec![sim.t[k]];
        row.extend(sim.q[k].iter().chain(&sim.u[k]));
        row.push(sim.energy[k]);
        row
    });
    Ok(Figure {
        name: "fig-4-14-gyrobike-simulation",
        caption,
        chart: simulation_chart(&sim, info, caption),
        csv: columns_csv(&header, rows),
    })
}

/// Speed bands a root locus is coloured by.
const SPEED_BANDS: [(f64, f64); 5] = [(0.0, 2.0), (2.0, 4.0), (4.0, 6.0), (6.0, 8.0), (8.0, 10.0)];

/// Every eigenvalue of a 0 to 10 m/s sweep in the complex plane, coloured by speed.
fn root_locus(name: &'static str, caption: &'static str, system: &System) -> Result<Figure, BicycleError> {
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
    let chart = Chart {
        title: caption.into(),
        x_label: "real [1/s]".into(),
        y_label: "imaginary [1/s]".into(),
        series,
    };
    Ok(Figure { name, caption, chart, csv: sweep_csv(&sweep, "speed", &speeds) })
}

/// Phasors of each mode's eigenvector at speed `v`: its component on each coordinate of the reduced
/// model (phase fixed on the roll angle), one colour per mode, with the eigenvalue in the legend.
fn phasor_figure(
    name: &'static str,
    caption: &'static str,
    system: &System,
    v: f64,
) -> Result<Figure, BicycleError> {
    let info = system.info();
    let roll = info.coordinates[system.role("roll")?].name;
    let k = crate::modes::state_index(system, v, roll)?;
    let sweep = speed_sweep(system, &[v], Vectors::Phase(Some(k)))?;
    let (values, vectors) = (&sweep.eigenvalues[0], &sweep.eigenvectors[0]);
    let coordinates: Vec<usize> =
        (0..sweep.states.len()).filter(|&i| info.coordinate(&sweep.states[i]).is_some()).collect();
    let mut series = Vec::new();
    let mut csv = String::from("mode,eigenvalue_re,eigenvalue_im,state,component_re,component_im\n");
    let mut color = 0;
    for (mode, (z, vector)) in values.iter().zip(vectors).enumerate() {
        // One of each complex pair: the other's vector is the conjugate.
        if z.im < 0.0 {
            continue;
        }
        for (n, &i) in coordinates.iter().enumerate() {
            let c = vector[i];
            let label = if z.im == 0.0 {
                format!("{:.3}: {}", z.re, sweep.states[i])
            } else {
                format!("{:.3}±{:.3}j: {}", z.re, z.im, sweep.states[i])
            };
            series.push(Series {
                label,
                points: vec![(0.0, 0.0), (c.re, c.im)],
                dashed: n > 0,
                color,
                markers: false,
            });
            let _ =
                writeln!(csv, "{},{:?},{:?},{},{:?},{:?}", mode + 1, z.re, z.im, sweep.states[i], c.re, c.im);
        }
        color += 1;
    }
    let chart = Chart { title: caption.into(), x_label: "real".into(), y_label: "imaginary".into(), series };
    Ok(Figure { name, caption, chart, csv })
}

/// The real parts of the eigenvalues against speed.
fn real_parts_figure(
    name: &'static str,
    caption: &'static str,
    system: &System,
) -> Result<Figure, BicycleError> {
    let speeds = linspace(0.0, 10.0, 101);
    let sweep = speed_sweep(system, &speeds, Vectors::None)?;
    let mut chart = sweep_chart(&sweep, caption, "speed [m/s]");
    chart.series.retain(|s| !s.dashed);
    chart.y_label = "real part of the eigenvalues [1/s]".into();
    Ok(Figure { name, caption, chart, csv: sweep_csv(&sweep, "speed", &speeds) })
}

/// Eigenvalues against speed with the stable speed range (if any) marked by two vertical lines.
fn stable_range_figure(
    name: &'static str,
    caption: &'static str,
    system: &System,
) -> Result<Figure, BicycleError> {
    let mut figure = speed_figure(name, caption, system)?;
    let c = crate::modes::critical_speeds(system, 10.0)?;
    if let (Some(lo), Some(hi)) = (c.weave, c.capsize) {
        let (ylo, yhi) = figure
            .chart
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .fold((0.0f64, 0.0f64), |(a, b), y| (a.min(y), b.max(y)));
        for (k, v) in [lo, hi].into_iter().enumerate() {
            let label = if k == 0 { format!("stable {lo:.2}-{hi:.2} m/s") } else { String::new() };
            figure.chart.series.push(Series {
                label,
                points: vec![(v, ylo), (v, yhi)],
                dashed: true,
                color: 7,
                markers: false,
            });
        }
    }
    Ok(figure)
}

/// The weave eigenvector at 5 m/s of the Whipple model (the benchmark bicycle, which the chapter
/// says the locked rider reproduces) beside the flexible rider's. Which flexible-rider mode is the
/// weave is a choice: the oscillatory mode whose eigenvector has the largest share on roll and steer.
fn weave_vectors_figure(flexible: &System) -> Result<Figure, BicycleError> {
    let caption = "Figure 4.20: weave eigenvectors at 5 m/s, Whipple (benchmark) and flexible rider (the oscillatory mode most in roll and steer)";
    let whipple = System::new("whipple", "benchmark", &[])?;
    let mut series = Vec::new();
    let mut csv = String::from("model,eigenvalue_re,eigenvalue_im,state,component_re,component_im\n");
    for (color, (label, system)) in
        [("Whipple", &whipple), ("flexible rider", flexible)].into_iter().enumerate()
    {
        let info = system.info();
        let (roll, steer) =
            (info.coordinates[system.role("roll")?].name, info.coordinates[system.role("steer")?].name);
        let k = crate::modes::state_index(system, 5.0, roll)?;
        let sweep = speed_sweep(system, &[5.0], Vectors::Phase(Some(k)))?;
        let coordinates: Vec<usize> =
            (0..sweep.states.len()).filter(|&i| info.coordinate(&sweep.states[i]).is_some()).collect();
        let share = |mode: usize| -> f64 {
            let v = &sweep.eigenvectors[0][mode];
            let total: f64 = coordinates.iter().map(|&i| v[i].norm()).sum();
            let lateral: f64 = coordinates
                .iter()
                .filter(|&&i| [roll, steer].contains(&sweep.states[i].as_str()))
                .map(|&i| v[i].norm())
                .sum();
            lateral / total
        };
        let (mode, z) = sweep.eigenvalues[0]
            .iter()
            .enumerate()
            .filter(|(_, z)| z.im > 0.0)
            .max_by(|a, b| share(a.0).total_cmp(&share(b.0)))
            .ok_or(BicycleError::NoRole { role: "weave mode" })?;
        for (n, &i) in coordinates.iter().enumerate() {
            let c = sweep.eigenvectors[0][mode][i];
            let entry = format!("{label} {:.2}±{:.2}j: {}", z.re, z.im, sweep.states[i]);
            series.push(Series {
                label: entry,
                points: vec![(0.0, 0.0), (c.re, c.im)],
                dashed: n > 0,
                color,
                markers: false,
            });
            let _ = writeln!(csv, "{label},{:?},{:?},{},{:?},{:?}", z.re, z.im, sweep.states[i], c.re, c.im);
        }
    }
    let chart = Chart { title: caption.into(), x_label: "real".into(), y_label: "imaginary".into(), series };
    Ok(Figure { name: "fig-4-20-flexible-rider-weave-vectors", caption, chart, csv })
}

/// Every figure the catalogue can draw, in the chapter's order.
pub fn figures() -> Result<Vec<Figure>, BicycleError> {
    let gyro = System::new("gyro", "gyrobike", &[])?;
    let child = System::new("gyro", "gyrobike-child", &[])?;
    let lean = System::new("lean", "browser-jason-lean", &[])?;
    let stiff = [("k9".to_string(), 128.0), ("c9".to_string(), 50.0)];
    let lean_passive = System::new("lean", "browser-jason-lean", &stiff)?;
    let [impulse, frequency] = lateral_figures()?;
    // The dissertation's arm parameters came from the 2011 seating rules.
    let arms = System::new("arms", "rigid+jason@2011", &[])?;
    let flexible = System::new("flexible_rider", "delorenzo", &[])?;
    let factors = [("stiffness_factor".to_string(), 1000.0), ("damping_factor".to_string(), 30.0)];
    let stiff_rider = System::new("flexible_rider", "delorenzo", &factors)?;
    Ok(vec![
        impulse,
        frequency,
        root_locus(
            "fig-4-04-arms-root-locus",
            "Figure 4.4: rider arms, eigenvalues from 0 to 10 m/s",
            &arms,
        )?,
        speed_figure("fig-4-05-arms-speed", "Figure 4.5: rider arms, eigenvalues against speed", &arms)?,
        phasor_figure(
            "fig-4-06-arms-phasors-0.5",
            "Figure 4.6: rider arms, eigenvectors at 0.5 m/s",
            &arms,
            0.5,
        )?,
        phasor_figure(
            "fig-4-07-arms-phasors-3",
            "Figure 4.7: rider arms, eigenvectors at 3 m/s",
            &arms,
            3.0,
        )?,
        phasor_figure(
            "fig-4-08-arms-phasors-5",
            "Figure 4.8: rider arms, eigenvectors at 5 m/s",
            &arms,
            5.0,
        )?,
        phasor_figure(
            "fig-4-09-arms-phasors-8",
            "Figure 4.9: rider arms, eigenvectors at 8 m/s",
            &arms,
            8.0,
        )?,
        speed_figure("fig-4-10-gyrobike-speed", "Figure 4.10: GyroBike eigenvalues, flywheel locked", &gyro)?,
        flywheel_figure(
            "fig-4-11-gyrobike-flywheel",
            "Figure 4.11: GyroBike eigenvalues at 0.5 m/s",
            &gyro,
            10000.0,
        )?,
        speed_figure(
            "fig-4-12-gyrobike-child-speed",
            "Figure 4.12: GyroBike with child, flywheel locked",
            &child,
        )?,
        flywheel_figure(
            "fig-4-13-gyrobike-child-flywheel",
            "Figure 4.13: GyroBike with child at 0.5 m/s",
            &child,
            10000.0,
        )?,
        gyro_simulation()?,
        speed_figure("fig-4-15-leaning-rider", "Figure 4.15: leaning rider, no passive stiffness", &lean)?,
        speed_figure(
            "fig-4-16-leaning-rider-passive",
            "Figure 4.16: leaning rider, k9 = 128, c9 = 50",
            &lean_passive,
        )?,
        real_parts_figure(
            "fig-4-18-flexible-rider-real-parts",
            "Figure 4.18: flexible rider, real parts of the eigenvalues",
            &flexible,
        )?,
        root_locus(
            "fig-4-19-flexible-rider-root-locus",
            "Figure 4.19: flexible rider, eigenvalues from 0 to 10 m/s",
            &flexible,
        )?,
        weave_vectors_figure(&flexible)?,
        stable_range_figure(
            "fig-4-21-flexible-rider-stiff",
            "Figure 4.21: flexible rider, stiffness x1000 and damping x30",
            &stiff_rider,
        )?,
    ])
}

/// Write every figure into `dir` (`NAME.svg`, `NAME.csv`) and an index `README.md` listing them and
/// the figures not drawn; returns the files written.
pub fn write_figures(dir: &Path) -> Result<Vec<String>, BicycleError> {
    let io = |e: std::io::Error, what: &Path| BicycleError::Io {
        path: what.display().to_string(),
        reason: e.to_string(),
    };
    std::fs::create_dir_all(dir).map_err(|e| io(e, dir))?;
    let mut written = Vec::new();
    let mut index = String::from("# Figures of Moore (2012), \"Extensions of the Whipple Model\"\n\n");
    for f in figures()? {
        for (ext, text) in [("svg", f.chart.to_svg()), ("csv", f.csv.clone())] {
            let path = dir.join(format!("{}.{ext}", f.name));
            std::fs::write(&path, text).map_err(|e| io(e, &path))?;
            written.push(path.display().to_string());
        }
        let _ = writeln!(index, "- `{}.svg` (data `{}.csv`): {}", f.name, f.name, f.caption);
    }
    index.push_str("\nNot drawn:\n");
    for (figure, why) in NOT_DRAWN {
        let _ = writeln!(index, "- {figure}: {why}");
    }
    let path = dir.join("README.md");
    std::fs::write(&path, index).map_err(|e| io(e, &path))?;
    written.push(path.display().to_string());
    Ok(written)
}
