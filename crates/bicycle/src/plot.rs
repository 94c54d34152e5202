//! Line charts as SVG: a small, dependency-free writer whose output is the same bytes on every run.
//!
//! Enough for the eigenvalue plots of the chapter: lines (solid or dashed) over linear axes with
//! "nice" ticks, axis labels, a title and a legend.

use crate::modes::{whipple_modes, Sweep};
use std::fmt::Write;

/// One line (or set of markers) of a chart.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Series {
    /// Legend entry.
    pub label: String,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Dashed instead of solid.
    pub dashed: bool,
    /// Index into the colour palette.
    pub color: usize,
    /// A dot at each point instead of a line through them (a root locus).
    pub markers: bool,
}

/// A line chart.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: String,
    /// Label of the vertical axis.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

/// A colour-blind-safe palette (Okabe and Ito).
const PALETTE: [&str; 8] =
    ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000"];

const WIDTH: f64 = 720.0;
const HEIGHT: f64 = 480.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 170.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 55.0;

/// Tick positions covering `[lo, hi]` at a step of 1, 2 or 5 times a power of ten.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let raw = span / 6.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step =
        [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * magnitude).find(|s| *s >= raw).unwrap_or(10.0 * magnitude);
    // A tick on an end of the range counts despite round-off in the division.
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn tick_label(x: f64) -> String {
    let s = format!("{:.6}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The data range of all series, widened when flat and padded by 5 %.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        (lo, hi) = (lo - 1.0, hi + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

impl Chart {
    /// The chart as an SVG document.
    pub fn to_svg(&self) -> String {
        let (x0, x1) = range(self.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
        let (y0, y1) = range(self.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
        let (pw, ph) = (WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM);
        let sx = |x: f64| LEFT + (x - x0) / (x1 - x0) * pw;
        let sy = |y: f64| TOP + (y1 - y) / (y1 - y0) * ph;
        let mut svg = String::new();
        let w = &mut svg;
        let _ = writeln!(
            w,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(w, r#"<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>"#);
        let _ = writeln!(
            w,
            r#"<text x="{:.1}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
            LEFT + pw / 2.0,
            escape(&self.title)
        );
        for t in ticks(x0, x1) {
            let x = sx(t);
            let _ = writeln!(
                w,
                r##"<line x1="{x:.2}" y1="{TOP}" x2="{x:.2}" y2="{:.2}" stroke="#e0e0e0"/>"##,
                TOP + ph
            );
            let _ = writeln!(
                w,
                r#"<text x="{x:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
                TOP + ph + 18.0,
                tick_label(t)
            );
        }
        for t in ticks(y0, y1) {
            let y = sy(t);
            let stroke = if t == 0.0 { "#808080" } else { "#e0e0e0" };
            let _ = writeln!(
                w,
                r#"<line x1="{LEFT}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{stroke}"/>"#,
                LEFT + pw
            );
            let _ = writeln!(
                w,
                r#"<text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"#,
                LEFT - 6.0,
                y + 4.0,
                tick_label(t)
            );
        }
        let _ = writeln!(
            w,
            r#"<rect x="{LEFT}" y="{TOP}" width="{pw:.2}" height="{ph:.2}" fill="none" stroke="black"/>"#
        );
        let _ = writeln!(
            w,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
            LEFT + pw / 2.0,
            HEIGHT - 12.0,
            escape(&self.x_label)
        );
        let _ = writeln!(
            w,
            r#"<text x="16" y="{:.2}" text-anchor="middle" transform="rotate(-90 16 {:.2})">{}</text>"#,
            TOP + ph / 2.0,
            TOP + ph / 2.0,
            escape(&self.y_label)
        );
        let mut legend_row = 0;
        for s in &self.series {
            let color = PALETTE[s.color % PALETTE.len()];
            let dash = if s.dashed { r#" stroke-dasharray="6 4""# } else { "" };
            let points: Vec<String> = s
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|&(x, y)| format!("{:.2},{:.2}", sx(x), sy(y)))
                .collect();
            if s.markers {
                for p in s.points.iter().filter(|p| p.0.is_finite() && p.1.is_finite()) {
                    let _ = writeln!(
                        w,
                        r#"<circle cx="{:.2}" cy="{:.2}" r="2.2" fill="{color}"/>"#,
                        sx(p.0),
                        sy(p.1)
                    );
                }
            } else {
                let _ = writeln!(
                    w,
                    r#"<polyline fill="none" stroke="{color}" stroke-width="1.8"{dash} points="{}"/>"#,
                    points.join(" ")
                );
            }
            if s.label.is_empty() {
                continue;
            }
            let ly = TOP + 10.0 + 18.0 * legend_row as f64;
            legend_row += 1;
            let lx = LEFT + pw + 14.0;
            if s.markers {
                let _ = writeln!(w, r#"<circle cx="{:.2}" cy="{ly:.2}" r="3" fill="{color}"/>"#, lx + 13.0);
            } else {
                let _ = writeln!(
                    w,
                    r#"<line x1="{lx:.2}" y1="{ly:.2}" x2="{:.2}" y2="{ly:.2}" stroke="{color}" stroke-width="1.8"{dash}/>"#,
                    lx + 26.0
                );
            }
            let _ =
                writeln!(w, r#"<text x="{:.2}" y="{:.2}">{}</text>"#, lx + 32.0, ly + 4.0, escape(&s.label));
        }
        let _ = writeln!(w, "</svg>");
        svg
    }
}

/// Names of the tracked modes of a sweep: for a two-degree-of-freedom bicycle, named by the
/// Whipple modes at the last step (`weave`, `capsize`, `castor`); otherwise `mode 1`, `mode 2`, ...
pub fn mode_names(sweep: &Sweep) -> Vec<String> {
    let n = sweep.eigenvalues.first().map_or(0, Vec::len);
    let mut names: Vec<String> = (1..=n).map(|k| format!("mode {k}")).collect();
    if let Some(modes) = sweep.eigenvalues.last().and_then(|last| whipple_modes(last)) {
        let last = sweep.eigenvalues.last().expect("checked");
        let named = [
            ("castor", modes.castor),
            ("capsize", modes.capsize),
            ("weave", modes.weave[0]),
            ("weave", modes.weave[1]),
        ];
        for (k, z) in last.iter().enumerate() {
            if let Some((name, _)) = named.iter().find(|(_, m)| m == z) {
                names[k] = name.to_string();
            }
        }
    }
    names
}

/// The eigenvalues of a sweep: real parts solid, positive imaginary parts dashed, one colour per mode
/// name (the two roots of a pair share one).
pub fn sweep_chart(sweep: &Sweep, title: &str, x_label: &str) -> Chart {
    let names = mode_names(sweep);
    let mut colors: Vec<&str> = Vec::new();
    let mut series = Vec::new();
    for (mode, name) in names.iter().enumerate() {
        let color = match colors.iter().position(|c| c == name) {
            Some(c) => c,
            None => {
                colors.push(name);
                colors.len() - 1
            }
        };
        let line = |part: fn(&kane_runtime::Complex<f64>) -> f64| -> Vec<(f64, f64)> {
            sweep.values.iter().zip(&sweep.eigenvalues).map(|(&x, e)| (x, part(&e[mode]))).collect()
        };
        // One legend entry per colour and line style.
        let mut push = |points: Vec<(f64, f64)>, dashed: bool| {
            let seen = series.iter().any(|s: &Series| s.color == color && s.dashed == dashed);
            let what = if dashed { "imaginary" } else { "real" };
            let label = if seen { String::new() } else { format!("{name} {what}") };
            series.push(Series { label, points, dashed, color, markers: false });
        };
        push(line(|z| z.re), false);
        let im = line(|z| z.im);
        // Of a complex pair only the root with the positive imaginary part draws it.
        if im.iter().any(|p| p.1 > 0.0) {
            push(im.into_iter().map(|(x, y)| (x, y.max(0.0))).collect(), true);
        }
    }
    Chart {
        title: title.to_string(),
        x_label: x_label.to_string(),
        y_label: "eigenvalue [1/s]".to_string(),
        series,
    }
}

/// Every state of a time response against time.
pub fn time_response_chart(r: &crate::response::TimeResponse, title: &str) -> Chart {
    let series = r
        .states
        .iter()
        .enumerate()
        .map(|(i, name)| Series {
            label: name.clone(),
            points: r.t.iter().zip(&r.x).map(|(&t, x)| (t, x[i])).collect(),
            dashed: name.starts_with('u'),
            color: i,
            markers: false,
        })
        .collect();
    Chart { title: title.to_string(), x_label: "time [s]".into(), y_label: "response".into(), series }
}

/// Bode magnitude of every state against log10 of the frequency.
pub fn bode_chart(f: &crate::response::FrequencyResponse, title: &str) -> Chart {
    let series = f
        .states
        .iter()
        .enumerate()
        .map(|(i, name)| Series {
            label: name.clone(),
            points: f.frequencies.iter().zip(&f.magnitude_db).map(|(&w, m)| (w.log10(), m[i])).collect(),
            dashed: name.starts_with('u'),
            color: i,
            markers: false,
        })
        .collect();
    Chart {
        title: title.to_string(),
        x_label: "log10 frequency [rad/s]".into(),
        y_label: "magnitude [dB]".into(),
        series,
    }
}

/// The lateral coordinates of a simulation against time.
pub fn simulation_chart(
    sim: &crate::simulate::Simulation,
    info: &kane_runtime::ModelInfo,
    title: &str,
) -> Chart {
    let series = sim
        .lateral
        .iter()
        .enumerate()
        .filter_map(|(k, name)| {
            let i = info.coordinate(name)?;
            let points = sim.t.iter().zip(&sim.q).map(|(&t, q)| (t, q[i])).collect();
            Some(Series { label: name.clone(), points, color: k, ..Series::default() })
        })
        .collect();
    Chart {
        title: title.to_string(),
        x_label: "time [s]".to_string(),
        y_label: "angle [rad]".to_string(),
        series,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_numbers_inside_the_range() {
        let labels = |lo, hi| ticks(lo, hi).into_iter().map(tick_label).collect::<Vec<_>>();
        assert_eq!(labels(0.0, 10.0), ["0", "2", "4", "6", "8", "10"]);
        assert_eq!(labels(-0.3, 0.25), ["-0.3", "-0.2", "-0.1", "0", "0.1", "0.2"]);
        assert_eq!(labels(-24.6, 11.0), ["-20", "-10", "0", "10"]);
        assert_eq!(tick_label(-0.0), "0");
        assert_eq!(tick_label(2.5), "2.5");
    }

    #[test]
    fn charts_are_deterministic_and_escape_text() {
        let chart = Chart {
            title: "a < b".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series {
                label: "s".into(),
                points: vec![(0.0, 1.0), (1.0, 2.0)],
                dashed: true,
                color: 0,
                markers: false,
            }],
        };
        let svg = chart.to_svg();
        assert_eq!(svg, chart.to_svg());
        assert!(svg.contains("a &lt; b") && svg.contains("stroke-dasharray"));
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    }
}
