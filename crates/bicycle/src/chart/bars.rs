//! Bar panels in SVG: one horizontal bar per series from zero to its first point's `x`, labelled
//! with the series' label on the left, top to bottom in the series' order (a tornado plot when
//! the callers rank them), over a horizontal axis with ticks.

use super::scale::{tick_label, Scale};
use super::svg::{color, escape, CHAR};
use super::Panel;
use std::fmt::Write;

/// Height of one bar's row.
const ROW: f64 = 18.0;
/// Width of the bars' area.
const BARS_WIDTH: f64 = 300.0;
/// Room below the bars for the axis' ticks and label.
const AXIS: f64 = 42.0;

/// Room left of the bars for the longest label.
fn labels_width(panel: &Panel) -> f64 {
    16.0 + CHAR * panel.series.iter().map(|s| s.label.chars().count()).max().unwrap_or(0) as f64
}

/// Width of a bar panel's cell.
pub(super) fn width(panel: &Panel) -> f64 {
    labels_width(panel) + BARS_WIDTH + 24.0
}

/// Height of a bar panel.
pub(super) fn height(panel: &Panel) -> f64 {
    ROW * panel.series.len().max(1) as f64 + AXIS
}

/// Draw a bar panel whose cell starts at `x0` and whose bars start at `top` (its title above).
pub(super) fn draw(w: &mut String, panel: &Panel, x0: f64, top: f64) {
    let left = x0 + labels_width(panel);
    let value = |s: &super::Series| s.points.first().map_or(0.0, |p| p.0);
    let values = panel.series.iter().map(value).filter(|x| x.is_finite()).chain([0.0]);
    let scale = Scale::new(&panel.x, values, left, left + BARS_WIDTH, true);
    let bottom = top + ROW * panel.series.len().max(1) as f64;
    if !panel.title.is_empty() {
        let _ =
            writeln!(w, r#"<text x="{:.2}" y="{:.2}">{}</text>"#, x0 + 10.0, top - 6.0, escape(&panel.title));
    }
    for tick in scale.ticks() {
        let x = scale.map(tick);
        let _ = writeln!(
            w,
            r##"<line x1="{x:.2}" y1="{top:.2}" x2="{x:.2}" y2="{bottom:.2}" stroke="#e0e0e0"/>"##
        );
        let _ = writeln!(
            w,
            r#"<text x="{x:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
            bottom + 15.0,
            tick_label(tick)
        );
    }
    for (k, s) in panel.series.iter().enumerate() {
        let y = top + ROW * k as f64;
        let (zero, end) = (scale.map(0.0), scale.map(value(s)));
        let _ = writeln!(
            w,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"#,
            left - 6.0,
            y + ROW * 0.7,
            escape(&s.label)
        );
        if value(s).is_finite() {
            let _ = writeln!(
                w,
                r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{}"/>"#,
                zero.min(end),
                y + 3.0,
                (end - zero).abs(),
                ROW - 6.0,
                color(s)
            );
        }
    }
    let zero = scale.map(0.0);
    let _ = writeln!(
        w,
        r##"<line x1="{zero:.2}" y1="{top:.2}" x2="{zero:.2}" y2="{bottom:.2}" stroke="#000000"/>"##
    );
    let _ = writeln!(
        w,
        r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
        left + BARS_WIDTH / 2.0,
        bottom + 34.0,
        escape(&panel.x.label)
    );
}
