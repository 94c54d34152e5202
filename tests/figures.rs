//! `bicycle figures`: every drawable figure of the chapter, with its data, the same bytes every run,
//! drawn as the chapter shows it.

use approx::{abs_diff_eq, assert_abs_diff_eq};
use bicycle::chart::{ImageFormat, PanelKind, Series};
use bicycle::commands::{self, FiguresRequest};
use bicycle::figures::{figures, Figure, FIGURES, NOT_DRAWN};
use bicycle::files;
use bicycle::modes::{linspace, speed_sweep, Sweep, Vectors};
use bicycle::progress::Silent;
use bicycle::report::Cell;
use bicycle::System;

/// `bicycle figures` as `request` asks: drawn, then written; the files written.
fn write_figures(request: &FiguresRequest) -> Vec<String> {
    let report = commands::figures(request, &Silent).unwrap();
    files::write_figures(&report).unwrap();
    report.files
}

fn figure(number: &str) -> Figure {
    FIGURES.iter().find(|f| f.number == number).expect("a drawable figure").draw().unwrap()
}

#[test]
fn figures_are_written_with_their_data_and_an_index() {
    let dir = std::env::temp_dir().join(format!("bicycle-figures-{}", std::process::id()));
    let svg = FiguresRequest { out: dir.clone(), ..Default::default() };
    let written = write_figures(&svg);
    let all = figures().unwrap();
    let names: Vec<&str> = all.iter().map(|f| f.name()).collect();
    // 4.1, 4.2, 4.4-4.16 and 4.18-4.21: every figure but the diagrams (4.3, 4.17) and 4.22's data;
    // then R.1, beyond the chapter.
    let numbers: Vec<&str> = names.iter().map(|n| &n[4..8]).collect();
    let expected = [
        "4-01", "4-02", "4-04", "4-05", "4-06", "4-07", "4-08", "4-09", "4-10", "4-11", "4-12", "4-13",
        "4-14", "4-15", "4-16", "4-18", "4-19", "4-20", "4-21", "r-1-", "t-1-", "t-2-",
    ];
    assert_eq!(numbers, expected);
    for name in &names {
        for ext in ["svg", "csv"] {
            let path = dir.join(format!("{name}.{ext}"));
            assert!(written.contains(&path.display().to_string()), "{} written", path.display());
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(text.len() > 200, "{} has content", path.display());
            let lower = text.to_lowercase();
            assert!(
                !lower.contains("nan") && !lower.contains("inf"),
                "{} has only finite numbers",
                path.display()
            );
        }
    }
    let index = std::fs::read_to_string(dir.join("README.md")).unwrap();
    for (figure, _) in NOT_DRAWN {
        assert!(index.contains(figure), "the index says figure {figure} is not drawn");
    }
    // Each entry: caption, model, parameters and the command that draws it alone.
    for f in &FIGURES {
        let line = index.lines().find(|l| l.contains(f.name)).expect("an entry per figure");
        for part in [f.caption.split_once(": ").unwrap().1, f.model, f.params] {
            assert!(line.contains(part), "entry of {} has `{part}`: {line}", f.number);
        }
        assert!(line.contains(&format!("--only {}`", f.number)), "{line}");
    }
    // Deterministic: a second run writes the same bytes.
    let first: Vec<String> = written.iter().map(|p| std::fs::read_to_string(p).unwrap()).collect();
    write_figures(&svg);
    let second: Vec<String> = written.iter().map(|p| std::fs::read_to_string(p).unwrap()).collect();
    assert!(first == second, "figures differ between runs");
    // PNG: the same bytes every run, and beside the SVG.
    let png = FiguresRequest {
        out: dir.clone(),
        format: ImageFormat::Png,
        only: vec!["4.14".into()],
        ..Default::default()
    };
    let files = write_figures(&png);
    let image = std::fs::read(&files[0]).unwrap();
    assert!(files[0].ends_with("fig-4-14-gyrobike-simulation.png") && image.starts_with(b"\x89PNG"));
    write_figures(&png);
    assert!(std::fs::read(&files[0]).unwrap() == image, "PNG differs between runs");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_gyrobike_eigenvalue_axis_is_the_chapters_and_the_stable_band_is_shaded() {
    for number in ["4.10", "4.11", "4.12", "4.13"] {
        let f = figure(number);
        assert_eq!(f.chart.panels[0].y.range, Some((-10.0, 10.0)), "figure {number}");
    }
    // The bands of flywheel rates where the bicycle is stable (Moore 2012: about 1000 to 3500 rpm
    // without a rider, 3500 to 7000 rpm with the child).
    for (number, lo, hi) in [("4.11", 500.0, 4500.0), ("4.13", 2500.0, 8000.0)] {
        let f = figure(number);
        let bands = &f.chart.panels[0].bands;
        assert_eq!(bands.len(), 1, "figure {number}: {bands:?}");
        assert!(bands[0].from > lo && bands[0].to < hi, "figure {number}: {bands:?}");
        assert!(f.chart.panels[0].band_label.starts_with("stable "), "{}", f.chart.panels[0].band_label);
    }
}

#[test]
fn figure_4_2_is_a_bode_plot_from_1_to_20_rad_per_s() {
    let f = figure("4.2");
    assert_eq!(f.chart.panels.len(), 2, "magnitude and phase");
    assert!(f.chart.panels.iter().all(|p| p.x.log && p.x.label == "frequency [rad/s]"));
    let w: Vec<f64> = f.chart.panels[0].series[0].points.iter().map(|p| p.0).collect();
    assert_eq!((w[0], *w.last().unwrap()), (1.0, 20.0));
    let svg = f.chart.to_svg();
    for tick in [">1<", ">2<", ">5<", ">10<", ">20<"] {
        assert!(svg.contains(tick), "the log axis is labelled in rad/s: {tick}");
    }
    // Phases matched at 1 rad/s: roll torque in (-180, 180], lateral force within 180 of it.
    let phase = &f.chart.panels[1].series;
    for (torque, force) in [(&phase[0], &phase[2]), (&phase[1], &phase[3])] {
        let (a, b) = (torque.points[0].1, force.points[0].1);
        assert!(a > -180.0 && a <= 180.0 && (a - b).abs() <= 180.0, "{} {a} {b}", torque.label);
    }
}

#[test]
fn figure_4_14_is_the_childs_gyrobike_run() {
    let f = figure("4.14");
    assert_eq!(f.chart.panels.len(), 2);
    let labels = |p: usize| f.chart.panels[p].series.iter().map(|s| s.label.clone()).collect::<Vec<_>>();
    assert_eq!(labels(0), ["roll rate u4", "steer rate u7"]);
    assert_eq!(labels(1), ["forward speed v (left)", "flywheel rate u9 (right)"]);
    let speed = &f.chart.panels[1].series[0].points;
    let rpm = &f.chart.panels[1].series[1].points;
    assert_eq!(speed.last().unwrap().0, 5.0, "5 s");
    assert_abs_diff_eq!(speed[0].1, 0.5, epsilon = 1e-12);
    assert_abs_diff_eq!(rpm[0].1, -5000.0, epsilon = 1e-9);
    // The chapter: the steer decays into the fall, the forward speed rises slightly and the
    // flywheel's rate relative to the front wheel falls (it is measured against the front wheel).
    assert!(speed.last().unwrap().1 > speed[0].1);
    assert!(rpm.last().unwrap().1.abs() < rpm[0].1.abs());
    let roll_rate = &f.chart.panels[0].series[0].points;
    assert!(roll_rate.last().unwrap().1.abs() < 0.1 * roll_rate[0].1, "the kick decays");
}

#[test]
fn plots_and_tables_name_the_modes_the_same_way() {
    let f = figure("4.5");
    let legend: Vec<&str> =
        f.chart.panels[0].series.iter().map(|s| s.label.as_str()).filter(|l| !l.is_empty()).collect();
    let header = &f.data.header;
    for name in ["weave", "capsize", "caster"] {
        assert!(legend.iter().any(|l| l.starts_with(name)), "legend {legend:?} names {name}");
        assert!(header.iter().any(|h| h.ends_with(name)), "table {header:?} names {name}");
    }
    // The leaning rider's extra mode is named by its coordinate.
    let f = figure("4.15");
    assert!(f.data.header.iter().any(|h| h.contains("(q9)")), "{:?}", f.data.header);
}

/// The legend entries of a figure's first panel, in order.
fn legend(f: &Figure) -> Vec<&str> {
    f.chart.panels[0].series.iter().map(|s| s.label.as_str()).filter(|l| !l.is_empty()).collect()
}

#[test]
fn the_phasor_figures_are_polar_as_published_a_panel_per_mode_with_its_eigenvalue() {
    // The chapter's Figures 4.6 to 4.9: polar plots, radius 0 to 1, the angle in degrees, one plot
    // per mode titled with its eigenvalue; the arms model has three modes at every speed, two real
    // and one oscillatory, and the roll and steer angles are its coordinates.
    for number in ["4.6", "4.7", "4.8", "4.9", "4.20"] {
        let f = figure(number);
        let panels = &f.chart.panels;
        let expected = if number == "4.20" { 2 } else { 3 };
        assert_eq!((panels.len(), f.chart.columns), (expected, expected), "figure {number}: a row of panels");
        for p in panels {
            assert_eq!(p.kind, PanelKind::Polar, "figure {number}: {}", p.title);
            let labels: Vec<&str> = p.series.iter().map(|s| s.label.as_str()).collect();
            assert_eq!(
                labels[..2],
                ["q4 roll", "q7 steer"],
                "figure {number}: a legend entry per coordinate"
            );
            // Each phasor a line from the origin at its angle [deg], the largest of length 1.
            let tip = |s: &Series| -> (f64, f64) {
                let [(a0, r0), (a1, r1)] = s.points[..] else { panic!("figure {number}: {:?}", s.points) };
                assert!(r0 == 0.0 && a0 == a1 && s.tip, "figure {number}: {:?}", s.points);
                assert!((-180.0..=180.0).contains(&a1) && (0.0..=1.0 + 1e-12).contains(&r1));
                (a1, r1)
            };
            let largest = p.series.iter().map(|s| tip(s).1).fold(0.0, f64::max);
            assert!(abs_diff_eq!(largest, 1.0, epsilon = 1e-12), "figure {number}: {largest}");
        }
        // Titled with the mode's name and eigenvalue, as the data names them (one of each pair).
        for row in &f.data.rows {
            let (Cell::Text(name), Cell::Number(re), Cell::Number(im)) = (&row[1], &row[2], &row[3]) else {
                panic!("figure {number}: {row:?}")
            };
            let value = if *im == 0.0 { format!("{re:.3}") } else { format!("{re:.3}±{:.3}j", im.abs()) };
            let title = format!("{name}: λ = {value} 1/s");
            assert!(panels.iter().any(|p| p.title.ends_with(&title)), "figure {number}: no panel `{title}`");
        }
        let svg = f.chart.to_svg();
        for label in [">0°<", ">90°<", ">180°<", ">270°<", ">0.2<", ">1<"] {
            assert!(svg.contains(label), "figure {number} has the polar axes' {label}");
        }
    }
    let names = |number: &str| -> Vec<String> {
        let f = figure(number);
        f.chart.panels.iter().map(|p| p.title.split(": λ").next().unwrap().to_string()).collect()
    };
    assert_eq!(names("4.6"), ["caster", "weave", "capsize"]);
    assert_eq!(names("4.20"), ["Whipple: weave", "flexible rider: weave"]);
}

/// The share of roll and steer in mode `m`'s eigenvector at `step`, over the coordinates.
fn roll_steer_share(system: &System, sweep: &Sweep, step: usize, m: usize) -> f64 {
    let info = system.info();
    let v = &sweep.eigenvectors[step][m];
    let coordinates: Vec<usize> =
        (0..sweep.states.len()).filter(|&i| info.coordinate(&sweep.states[i]).is_some()).collect();
    let lateral = |i: &&usize| ["q4", "q7"].contains(&sweep.states[**i].as_str());
    let total: f64 = coordinates.iter().map(|&i| v[i].norm()).sum();
    coordinates.iter().filter(lateral).map(|&i| v[i].norm()).sum::<f64>() / total
}

#[test]
fn the_flexible_riders_weave_is_the_chapters_in_its_sweep_and_its_figures() {
    // The chapter's weave of the flexible rider: "at low speeds the weave mode is dominated by frame
    // roll and steer" and it "has become unstable for all velocities"; the oscillatory mode most in
    // roll and steer at 1 m/s, as tests/flexible_rider.rs finds it, is what the sweep names weave.
    let system = System::new("flexible_rider", "delorenzo-2007", &[]).unwrap();
    let sweep = speed_sweep(&system, &linspace(0.0, 10.0, 101), Vectors::Phase(None)).unwrap();
    let at_1 = 10;
    let oscillatory = (0..sweep.names.len()).filter(|&m| sweep.eigenvalues[at_1][m].im > 0.0);
    let share = |m: &usize| roll_steer_share(&system, &sweep, at_1, *m);
    let weave = oscillatory.max_by(|a, b| share(a).total_cmp(&share(b))).unwrap();
    assert_eq!(sweep.names[weave], "weave", "{:?}", sweep.names);
    // The weave's two tracks alone are named weave, unstable at every speed, in roll and steer at
    // low speed and in the upper body at high speed.
    let named: Vec<usize> = (0..sweep.names.len()).filter(|&m| sweep.names[m] == "weave").collect();
    assert_eq!(named.len(), 2, "{:?}", sweep.names);
    for step in 0..sweep.values.len() {
        assert!(named.iter().all(|&m| sweep.eigenvalues[step][m].re > 0.0), "step {step}");
    }
    assert!(share(&weave) > 0.75 && roll_steer_share(&system, &sweep, 80, weave) < 0.35);
    // The rider modes are named by the rider's coordinates; none of the rider's oscillations is
    // called a Whipple mode (the track near -7 1/s, in the lower body's lean, was called weave).
    let near_7 = (0..sweep.names.len()).find(|&m| (sweep.eigenvalues[50][m].re + 6.6).abs() < 0.2).unwrap();
    assert_eq!(sweep.names[near_7], "lower body lean (q9)");
    // Figure 4.18 draws the weave with that name: the line its legend calls the weave is above zero
    // at every speed, 1.27 1/s at 5 m/s (the chapter reads 1.11).
    let f = figure("4.18");
    let line = f.chart.panels[0].series.iter().find(|s| s.label == "weave").expect("a weave line");
    assert!(line.points.iter().all(|p| p.1 > 0.0), "{:?}", line.points);
    let at_5 = line.points.iter().find(|p| (p.0 - 5.0).abs() < 1e-9).unwrap().1;
    assert_abs_diff_eq!(at_5, 1.267, epsilon = 0.01);
    // Figure 4.20 shows that mode at 5 m/s: 1.267 +- 3.392j (the chapter reads 1.11 +- 3.43j).
    let f20 = figure("4.20");
    assert!(
        f20.chart.panels[1].title.ends_with("weave: λ = 1.267±3.392j 1/s"),
        "{}",
        f20.chart.panels[1].title
    );
    // The table names the modes as the plot does.
    for name in legend(&f) {
        assert!(
            f.data.header.iter().any(|h| h.ends_with(&format!(" {name}"))),
            "{name}: {:?}",
            f.data.header
        );
    }
}

#[test]
fn each_figures_weave_is_the_mode_that_becomes_stable_at_the_weave_speed() {
    // Where a figure's stable band starts (the weave speed), the line its legend calls the weave
    // crosses zero falling: the Whipple-like GyroBike, the leaning rider with its passive joint and
    // the stiff flexible rider, each "the stable speed range observed in the Whipple model".
    for number in ["4.10", "4.12", "4.16", "4.21"] {
        let f = figure(number);
        let panel = &f.chart.panels[0];
        let from = panel.bands.first().unwrap_or_else(|| panic!("figure {number} has a stable band")).from;
        let weave = panel.series.iter().find(|s| s.label == "weave real" || s.label == "weave").unwrap();
        let p = &weave.points;
        let k = p.windows(2).position(|w| w[0].0 <= from && from <= w[1].0).unwrap();
        assert!(
            p[k].1 > 0.0 && p[k + 1].1 <= 0.0,
            "figure {number}: the weave at {from} m/s: {:?}",
            &p[k..k + 2]
        );
    }
}

#[test]
fn legends_list_only_the_modes_on_the_plot() {
    // Figure 4.21's axis shows the bicycle's modes; the stiff rider's own modes (to -900 1/s) lie
    // off it, and its legend does not list them.
    let f = figure("4.21");
    let panel = &f.chart.panels[0];
    let (lo, hi) = panel.y.range.unwrap();
    for s in panel.series.iter().filter(|s| !s.label.is_empty()) {
        assert!(s.points.iter().any(|p| p.1 >= lo && p.1 <= hi), "{} is off the plot", s.label);
    }
    assert_eq!(legend(&f), ["caster", "capsize", "weave"]);
    // The table keeps every mode.
    assert!(f.data.header.iter().any(|h| h.contains("upper body twist (q11)")), "{:?}", f.data.header);
}

#[test]
fn the_eigenvalue_figures_legends_read_as_the_chapters() {
    // Weave, capsize, caster and the rider's modes by their coordinates, as the chapter names them;
    // `A or B` where two modes are one complex pair somewhere (see modes::mode_names). Figures 4.18
    // and 4.21 show real parts alone, as the chapter's captions say.
    let expected: [(&str, &[&str]); 10] = [
        ("4.5", &["caster real", "weave real", "weave imaginary", "capsize real"]),
        ("4.10", &["caster or capsize real", "caster or capsize imaginary", "weave real", "weave imaginary"]),
        ("4.11", &["weave real", "weave imaginary", "caster or capsize real", "caster or capsize imaginary"]),
        ("4.12", &["caster real", "capsize real", "weave real", "weave imaginary"]),
        ("4.13", &["weave real", "weave imaginary", "caster or capsize real", "caster or capsize imaginary"]),
        (
            "4.15",
            &[
                "caster or upper body lean (q9) real",
                "caster or upper body lean (q9) imaginary",
                "capsize real",
                "weave real",
                "weave imaginary",
                "upper body lean (q9) real",
            ],
        ),
        (
            "4.16",
            &[
                "caster or upper body lean (q9) real",
                "caster or upper body lean (q9) imaginary",
                "capsize or upper body lean (q9) real",
                "capsize or upper body lean (q9) imaginary",
                "weave real",
                "weave imaginary",
            ],
        ),
        (
            "4.18",
            &[
                "lower body lean (q9)",
                "caster",
                "capsize or upper body lean (q10)",
                "upper body twist (q11)",
                "weave",
            ],
        ),
        ("4.21", &["caster", "capsize", "weave"]),
        ("4.4", &["0-2 m/s", "2-4 m/s", "4-6 m/s", "6-8 m/s", "8-10 m/s"]),
    ];
    for (number, legend_expected) in expected {
        let f = figure(number);
        assert_eq!(legend(&f), legend_expected, "figure {number}");
    }
}
