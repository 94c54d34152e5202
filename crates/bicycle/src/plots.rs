//! What the analyses look like as charts: eigenvalues against a swept quantity with the stable
//! bands shaded, time and frequency responses, a simulation's lateral motion. The chart model
//! itself (`chart`) knows nothing of bicycles; this is where a mode, a state or a stable band
//! becomes a series or a band.

use crate::chart::{tick_label, Axis, Band, Chart, Panel, Series};
use crate::modes::Sweep;
use kane_runtime::Complex;

/// A report that draws as a chart (the command line's `--plot FILE`).
pub trait Plot {
    /// The report as a chart.
    fn chart(&self) -> Chart;
}

/// Named columns of values (a state or coordinate and its values at each step).
type Columns = [(String, Vec<f64>)];

/// The eigenvalues of a sweep against the swept quantity: real parts solid, positive imaginary
/// parts dashed, one colour per mode name (the two roots of a pair share one), the stable band
/// shaded, the vertical axis limited to `y_range` when given; a line that lies wholly outside
/// that range is neither drawn nor in the legend.
pub fn sweep(sweep: &Sweep, title: &str, x: Axis, y_range: Option<(f64, f64)>, unit: &str) -> Chart {
    Chart::single(title, sweep_panel(sweep, x, y_range, unit, &mut Vec::new()))
}

/// The panel of [`sweep`], a mode's colour its name's place in `colors` (names added as met), so
/// panels drawn with one list colour a mode alike.
fn sweep_panel(
    sweep: &Sweep,
    x: Axis,
    y_range: Option<(f64, f64)>,
    unit: &str,
    colors: &mut Vec<String>,
) -> Panel {
    // Every line first: a real part per mode, and of a complex pair the positive imaginary part;
    // each as (mode name, points, dashed).
    type Line<'a> = (&'a str, Vec<(f64, f64)>, bool);
    let mut lines: Vec<Line> = Vec::new();
    for (mode, name) in sweep.names.iter().enumerate() {
        let line = |part: fn(&Complex<f64>) -> f64| -> Vec<(f64, f64)> {
            sweep.values.iter().zip(&sweep.eigenvalues).map(|(&x, e)| (x, part(&e[mode]))).collect()
        };
        lines.push((name.as_str(), line(|z| z.re), false));
        let im = line(|z| z.im);
        // Of a complex pair only the root with the positive imaginary part draws it.
        if im.iter().any(|p| p.1 > 0.0) {
            lines.push((name.as_str(), im.into_iter().map(|(x, y)| (x, y.max(0.0))).collect(), true));
        }
    }
    // Only the lines that show within the vertical range are drawn, and only they are in the legend
    // and take colours.
    lines.retain(|(_, points, _)| shows_within(points, y_range, x.range));
    let mut series: Vec<Series> = Vec::new();
    for (label, points, dashed) in lines {
        let color = match colors.iter().position(|c| c == label) {
            Some(c) => c,
            None => {
                colors.push(label.to_string());
                colors.len() - 1
            }
        };
        // One legend entry per colour and line style.
        let seen = series.iter().any(|s| s.color == color && s.dashed == dashed);
        let what = if dashed { "imaginary" } else { "real" };
        let label = if seen { String::new() } else { format!("{label} {what}") };
        series.push(Series { label, points, dashed, color, ..Series::default() });
    }
    let bands = stable_bands(&sweep.values, &sweep.eigenvalues);
    Panel {
        x,
        y: Axis { label: "eigenvalue [1/s]".into(), log: false, range: y_range },
        band_label: band_label(&bands, unit),
        bands,
        series,
        ..Panel::default()
    }
}

/// Sweeps side by side, each titled, on one vertical range (the eigenvalues of all of them), and
/// below them the same within `zoom` (the modes near zero, which the tyres' fast modes would
/// squeeze): the knife-edge bicycle beside the same bicycle on tyres that slip.
pub fn sweeps_beside(
    sweeps: &[(&Sweep, String)],
    title: &str,
    x: Axis,
    unit: &str,
    zoom: (f64, f64),
) -> Chart {
    let parts =
        sweeps.iter().flat_map(|(s, _)| s.eigenvalues.iter().flatten()).flat_map(|z| [z.re, z.im.max(0.0)]);
    let (lo, hi) = parts.fold((0.0f64, 0.0f64), |(lo, hi), y| (lo.min(y), hi.max(y)));
    let margin = 0.05 * (hi - lo).max(1.0);
    let mut colors = Vec::new();
    let mut panels = Vec::new();
    for (range, what) in
        [((lo - margin, hi + margin), String::new()), (zoom, format!(", within {} to {}", zoom.0, zoom.1))]
    {
        for (s, name) in sweeps {
            let panel = sweep_panel(s, x.clone(), Some(range), unit, &mut colors);
            panels.push(Panel { title: format!("{name}{what}"), ..panel });
        }
    }
    Chart { title: title.to_string(), columns: sweeps.len(), panels }
}

/// `eig`'s chart of a model on tyres (`model`, its `sweep`) beside its knife-edge model's
/// (`knife_edge`): [`sweeps_beside`], zoomed to -10..10 1/s below.
pub fn beside_knife_edge(
    knife_edge: (&str, &Sweep),
    model: (&str, &Sweep),
    title: &str,
    x: Axis,
    unit: &str,
) -> Chart {
    let panels = [
        (knife_edge.1, format!("knife edge ({})", knife_edge.0)),
        (model.1, format!("tyres that slip ({})", model.0)),
    ];
    sweeps_beside(&panels, title, x, unit, (-10.0, 10.0))
}

/// The intervals of `values` where every eigenvalue has a negative real part (the ends found by
/// linear interpolation of the largest real part between neighbouring values).
pub fn stable_bands(values: &[f64], eigenvalues: &[Vec<Complex<f64>>]) -> Vec<Band> {
    let largest: Vec<f64> =
        eigenvalues.iter().map(|e| e.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)).collect();
    let mut bands = Vec::new();
    let mut start: Option<f64> = None;
    for k in 0..values.len() {
        let stable = largest[k] < 0.0;
        let crossing = |k: usize| {
            let (a, b) = (largest[k - 1], largest[k]);
            let s = a / (a - b);
            if s.is_finite() {
                values[k - 1] + s.clamp(0.0, 1.0) * (values[k] - values[k - 1])
            } else {
                values[k]
            }
        };
        match (stable, start) {
            (true, None) => start = Some(if k == 0 { values[0] } else { crossing(k) }),
            (false, Some(from)) => {
                bands.push(Band { from, to: crossing(k) });
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(from), Some(&to)) = (start, values.last()) {
        bands.push(Band { from, to });
    }
    bands
}

/// The legend entry of stable bands: where they are.
pub fn band_label(bands: &[Band], unit: &str) -> String {
    let ranges: Vec<String> =
        bands.iter().map(|b| format!("{}-{}", round_for_legend(b.from), round_for_legend(b.to))).collect();
    if ranges.is_empty() {
        String::new()
    } else {
        format!("stable {} {unit}", ranges.join(", "))
    }
}

fn round_for_legend(x: f64) -> String {
    let digits = if x.abs() >= 100.0 { 0 } else { 2 };
    tick_label(format!("{x:.digits$}").parse().unwrap_or(x))
}

/// Whether a line through `points` shows within the ranges (`None`: the data's): a point inside,
/// or a segment crossing the vertical range, at horizontal values inside.
fn shows_within(points: &[(f64, f64)], y: Option<(f64, f64)>, x: Option<(f64, f64)>) -> bool {
    let (lo, hi) = y.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    let inside_x = |p: &(f64, f64)| x.is_none_or(|(a, b)| p.0 >= a.min(b) && p.0 <= a.max(b));
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let points: Vec<(f64, f64)> = points.iter().filter(finite).copied().collect();
    points.iter().any(|p| inside_x(p) && p.1 >= lo && p.1 <= hi)
        || points.windows(2).any(|w| {
            (inside_x(&w[0]) || inside_x(&w[1])) && w[0].1.min(w[1].1) <= hi && w[0].1.max(w[1].1) >= lo
        })
}

/// A line per column against `x`, speeds (`u...`) dashed, a colour each.
fn columns_series(x: &[f64], columns: &Columns) -> Vec<Series> {
    columns
        .iter()
        .enumerate()
        .map(|(i, (name, values))| Series {
            label: name.clone(),
            points: x.iter().copied().zip(values.iter().copied()).collect(),
            dashed: name.starts_with('u'),
            color: i,
            ..Series::default()
        })
        .collect()
}

/// Every state of a time response against time `t`.
pub fn time_response(t: &[f64], states: &Columns, title: &str) -> Chart {
    let series = columns_series(t, states);
    Chart::single(
        title,
        Panel { x: Axis::new("time [s]"), y: Axis::new("response"), series, ..Panel::default() },
    )
}

/// Bode plot of every state: magnitude over phase, against the frequency on a log axis.
pub fn bode(frequencies: &[f64], magnitude_db: &Columns, phase_deg: &Columns, title: &str) -> Chart {
    let panel = |columns: &Columns, label: &str| Panel {
        x: Axis { label: "frequency [rad/s]".into(), log: true, range: None },
        y: Axis::new(label),
        series: columns_series(frequencies, columns),
        ..Panel::default()
    };
    Chart {
        title: title.to_string(),
        panels: vec![panel(magnitude_db, "magnitude [dB]"), panel(phase_deg, "phase [deg]")],
        columns: 0,
    }
}

/// The `lateral` coordinates of a simulation (among `coordinates`) against time `t`.
pub fn lateral_motion(t: &[f64], coordinates: &Columns, lateral: &[String], title: &str) -> Chart {
    let series = lateral
        .iter()
        .enumerate()
        .filter_map(|(k, name)| {
            let (_, values) = coordinates.iter().find(|(n, _)| n == name)?;
            let points = t.iter().copied().zip(values.iter().copied()).collect();
            Some(Series { label: name.clone(), points, color: k, ..Series::default() })
        })
        .collect();
    Chart::single(
        title,
        Panel { x: Axis::new("time [s]"), y: Axis::new("angle [rad]"), series, ..Panel::default() },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stable_bands_end_where_the_largest_real_part_crosses_zero() {
        let values = [0.0, 1.0, 2.0, 3.0];
        let eigs: Vec<Vec<Complex<f64>>> = [1.0, -1.0, -1.0, 3.0]
            .iter()
            .map(|&r| vec![Complex::new(r, 0.0), Complex::new(-5.0, 0.0)])
            .collect();
        assert_eq!(stable_bands(&values, &eigs), [Band { from: 0.5, to: 2.25 }]);
        assert_eq!(band_label(&stable_bands(&values, &eigs), "m/s"), "stable 0.5-2.25 m/s");
    }

    #[test]
    fn sweep_legends_list_only_the_modes_within_the_range() {
        // A weave pair within the range, a fast real root far below it, and a root that jumps
        // across the range between two samples (so its line crosses the plot).
        let values = vec![0.0, 1.0, 2.0];
        let step = |x: f64| {
            vec![
                Complex::new(-1.0, 2.0 + x),
                Complex::new(-1.0, -2.0 - x),
                Complex::new(-900.0 - x, 0.0),
                Complex::new(if x < 1.5 { -50.0 } else { 50.0 }, 0.0),
            ]
        };
        let sweep = Sweep {
            variable: "speed".into(),
            values: values.clone(),
            states: Vec::new(),
            eigenvalues: values.iter().map(|&x| step(x)).collect(),
            eigenvectors: Vec::new(),
            names: ["weave", "weave", "rider", "jumper"].map(String::from).to_vec(),
        };
        let legend = |range| -> Vec<String> {
            let chart = super::sweep(&sweep, "", Axis::new("speed [m/s]"), range, "m/s");
            chart.panels[0].series.iter().map(|s| s.label.clone()).filter(|l| !l.is_empty()).collect()
        };
        assert_eq!(legend(Some((-10.0, 10.0))), ["weave real", "weave imaginary", "jumper real"]);
        assert_eq!(legend(None), ["weave real", "weave imaginary", "rider real", "jumper real"]);
        // The colours go to the modes shown, in order.
        let chart = super::sweep(&sweep, "", Axis::new("x"), Some((-10.0, 10.0)), "m/s");
        let colors: Vec<usize> = chart.panels[0].series.iter().map(|s| s.color).collect();
        assert_eq!(colors, [0, 0, 0, 1]);
    }
}
