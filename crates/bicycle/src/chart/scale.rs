//! Axes in numbers: the range an axis spans, its ticks at round numbers (linear or logarithmic)
//! and their labels, and the map from data to pixels.

use super::Axis;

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

/// Ticks of a logarithmic axis over `[lo, hi]` (both positive): 1, 2, 5 times each power of ten
/// for up to three decades, powers of ten alone beyond.
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let mantissas: &[f64] = if b - a <= 3 { &[1.0, 2.0, 5.0] } else { &[1.0] };
    let mut ticks = Vec::new();
    for e in a..=b {
        for m in mantissas {
            // Parse the decimal so the tick is the nearest double to it (0.1, not 0.1000...02).
            let t: f64 = format!("{m}e{e}").parse().expect("a decimal number");
            if t >= lo * (1.0 - 1e-9) && t <= hi * (1.0 + 1e-9) {
                ticks.push(t);
            }
        }
    }
    ticks
}

/// A number as a chart labels it: up to six decimals without trailing zeros (`2.5`, `0`), the
/// shortest exact form when smaller than that shows or a million or more (`4e12`).
pub fn tick_label(x: f64) -> String {
    if x.abs() >= 1e6 {
        // Wider than a panel's margin in full: the shortest exact form (`-4e12`).
        return format!("{x:e}");
    }
    let s = format!("{:.6}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else if s == "0" && x != 0.0 {
        // Smaller than the fixed format shows: the shortest exact form.
        format!("{x:e}")
    } else {
        s.to_string()
    }
}

/// The data range, widened when flat and (when `pad`) padded by 5 %; a log axis ends on its data.
fn data_range(values: impl Iterator<Item = f64>, log: bool, pad: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        let v = if log { v.log10() } else { v };
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        (lo, hi) = (0.0, 1.0);
    } else if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        (lo, hi) = (lo - 1.0, hi + 1.0);
    }
    if log {
        // A log axis ends on its data: the ticks are what the reader needs.
        return (10f64.powf(lo), 10f64.powf(hi));
    }
    if !pad {
        return (lo, hi);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// An axis mapped onto a pixel interval.
pub(super) struct Scale {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) log: bool,
    from: f64,
    to: f64,
}

impl Scale {
    /// `axis` onto the pixels `from` to `to`: its fixed range, or the range of `values`.
    pub(super) fn new(
        axis: &Axis,
        values: impl Iterator<Item = f64>,
        from: f64,
        to: f64,
        pad: bool,
    ) -> Scale {
        let (lo, hi) = axis.range.unwrap_or_else(|| data_range(values, axis.log, pad));
        Scale { lo, hi, log: axis.log, from, to }
    }

    fn t(&self, x: f64) -> f64 {
        if self.log {
            x.log10()
        } else {
            x
        }
    }

    /// Pixel position of `x`, kept within a wide margin of the plot so clipped lines stay lines.
    pub(super) fn map(&self, x: f64) -> f64 {
        let (a, b) = (self.t(self.lo), self.t(self.hi));
        let p = self.from + (self.t(x) - a) / (b - a) * (self.to - self.from);
        p.clamp(-1e5, 1e5)
    }

    /// The ticks of the axis's range.
    pub(super) fn ticks(&self) -> Vec<f64> {
        if self.log {
            log_ticks(self.lo, self.hi)
        } else {
            ticks(self.lo, self.hi)
        }
    }

    /// Whether `x` can be placed on the axis.
    pub(super) fn contains(&self, x: f64) -> bool {
        x.is_finite() && (!self.log || x > 0.0)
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
        assert_eq!(
            (tick_label(-4e12), tick_label(999_999.0), tick_label(1e6)),
            ("-4e12".into(), "999999".into(), "1e6".into())
        );
    }

    #[test]
    fn log_ticks_are_labelled_in_the_axis_units() {
        let labels = |lo, hi| log_ticks(lo, hi).into_iter().map(tick_label).collect::<Vec<_>>();
        assert_eq!(labels(1.0, 20.0), ["1", "2", "5", "10", "20"]);
        assert_eq!(labels(0.1, 100.0), ["0.1", "0.2", "0.5", "1", "2", "5", "10", "20", "50", "100"]);
        assert_eq!(labels(0.01, 1000.0), ["0.01", "0.1", "1", "10", "100", "1000"]);
    }
}
