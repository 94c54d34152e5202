//! The chart model drawn: the same bytes every run, text escaped, lines broken and clipped, polar
//! panels with their rings and spokes, grids filled row by row.

use super::polar::{self, POLAR_MARGIN, POLAR_RADIUS, POLAR_SPOKES};
use super::svg::{BAND_FILL, GAP, TOP};
use super::*;

fn chart() -> Chart {
    let series = Series {
        label: "s".into(),
        points: vec![(0.0, 1.0), (1.0, 2.0), (2.0, f64::NAN), (3.0, 50.0)],
        dashed: true,
        ..Series::default()
    };
    let panel = Panel {
        x: Axis::new("x"),
        y: Axis { label: "y".into(), log: false, range: Some((-1.0, 3.0)) },
        bands: vec![Band { from: 0.5, to: 1.5 }],
        band_label: "stable".into(),
        series: vec![series],
        ..Panel::default()
    };
    Chart::single("a < b", panel)
}

#[test]
fn charts_are_deterministic_and_escape_text() {
    let chart = chart();
    let svg = chart.to_svg();
    assert_eq!(svg, chart.to_svg());
    assert!(svg.contains("a &lt; b") && svg.contains("stroke-dasharray"));
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    // The NaN breaks the line in two; the range clips the second.
    assert_eq!(svg.matches("<polyline").count(), 2);
    assert!(svg.contains("clip-path") && svg.contains(BAND_FILL));
}

#[test]
fn png_is_the_same_bytes_every_time() {
    let chart = chart();
    let (a, b) = (chart.to_png().unwrap(), chart.to_png().unwrap());
    assert_eq!(a, b);
    assert_eq!(&a[1..4], b"PNG");
}

/// Three polar panels of two phasors each: roll at 0 degrees and length 1, steer at 90 and 0.5.
fn polar_chart(columns: usize) -> Chart {
    let phasor = |label: &str, angle: f64, radius: f64, color: usize| Series {
        label: label.into(),
        points: vec![(angle, 0.0), (angle, radius)],
        color,
        tip: true,
        ..Series::default()
    };
    let panel = |title: &str| Panel {
        kind: PanelKind::Polar,
        title: title.into(),
        series: vec![phasor("q4 roll", 0.0, 1.0, 0), phasor("q7 steer", 90.0, 0.5, 1)],
        ..Panel::default()
    };
    let panels = vec![panel("weave: λ = -1.000±2.000j 1/s"), panel("capsize"), panel("caster")];
    Chart { title: "phasors".into(), panels, columns }
}

#[test]
fn polar_panels_have_rings_spokes_in_degrees_and_phasors_from_the_centre() {
    let chart = polar_chart(3);
    let svg = chart.to_svg();
    assert_eq!(svg, chart.to_svg(), "the same bytes every run");
    // The radius axis 0 to 1: a ring every 0.2 (the disc's radius is 100), labelled, per panel.
    for (ring, label) in [(20, ">0.2<"), (40, ">0.4<"), (60, ">0.6<"), (80, ">0.8<"), (100, ">1<")] {
        assert_eq!(svg.matches(&format!(r#"r="{ring}.00" fill="none""#)).count(), 3, "ring {ring}");
        assert_eq!(svg.matches(label).count(), 3, "{label}");
    }
    for spoke in POLAR_SPOKES {
        assert_eq!(svg.matches(&format!(">{spoke}°<")).count(), 3, "spoke {spoke}");
    }
    // Each phasor a line from the disc's centre, angle counter-clockwise from the right, with a
    // dot at its tip; the three discs side by side, a cell apart.
    let cell = polar::width(&chart.panels[0]);
    let cy = TOP + 14.0 + POLAR_MARGIN + POLAR_RADIUS;
    for k in 0..3 {
        let cx = k as f64 * cell + POLAR_MARGIN + POLAR_RADIUS;
        let roll = format!(r#"points="{cx:.2},{cy:.2} {:.2},{cy:.2}""#, cx + 100.0);
        let steer = format!(r#"points="{cx:.2},{cy:.2} {cx:.2},{:.2}""#, cy - 50.0);
        assert!(svg.contains(&roll) && svg.contains(&steer), "panel {k}: {svg}");
        assert!(svg.contains(&format!(r#"<circle cx="{:.2}" cy="{cy:.2}" r="3.5""#, cx + 100.0)));
    }
    assert!(svg.contains(&format!(r#"viewBox="0 0 {} "#, (3.0 * cell).ceil())), "one row");
    // A legend per panel, a line per coordinate; each panel's title; no cartesian frame.
    assert_eq!((svg.matches(">q4 roll<").count(), svg.matches(">q7 steer<").count()), (3, 3));
    assert!(svg.contains(">weave: λ = -1.000±2.000j 1/s<") && svg.contains(">caster<"));
    assert!(!svg.contains(r#"fill="none" stroke="black""#));
    let (a, b) = (chart.to_png().unwrap(), chart.to_png().unwrap());
    assert!(a == b && a.starts_with(b"\x89PNG"), "the PNG is the same bytes every run");
}

#[test]
fn a_grid_of_panels_fills_rows_of_its_columns() {
    let (one_row, two_rows) = (polar_chart(3).to_svg(), polar_chart(2).to_svg());
    let height = |svg: &str| -> f64 {
        let at = svg.find(" height=\"").expect("a height") + 9;
        svg[at..].split('"').next().unwrap().parse().unwrap()
    };
    let row = 2.0 * (POLAR_RADIUS + POLAR_MARGIN) + GAP;
    assert_eq!(height(&two_rows) - height(&one_row), row);
    // The third panel starts the second row, under the first.
    let cy = TOP + 14.0 + POLAR_MARGIN + POLAR_RADIUS + row;
    assert!(two_rows
        .contains(&format!(r#"<circle cx="{:.2}" cy="{cy:.2}" r="100.00""#, POLAR_MARGIN + POLAR_RADIUS)));
}
