//! Charts as SVG and PNG: a small SVG writer whose output is the same bytes on every run, and a
//! rasteriser (resvg) with a bundled font (DejaVu Sans), so a PNG is the same bytes on any machine.
//!
//! Enough for the chapter's figures: stacked panels (or a grid of them) of lines, markers or arrows
//! over linear or logarithmic axes with "nice" ticks labelled in the axis's own units, an optional
//! fixed range (lines leaving it are clipped), an optional second vertical axis on the right,
//! shaded bands (the stable range of a sweep), axis labels, a title and a legend; and polar panels
//! (phasors: radius 0 to 1 with rings, the angle in degrees with spokes).

use crate::error::BicycleError;
use crate::modes::Sweep;
use std::fmt::Write;
use std::path::Path;
use std::sync::{Arc, OnceLock};

/// One line (or set of markers, or arrow) of a panel.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Series {
    /// Legend entry (none when empty).
    pub label: String,
    /// The points, in drawing order; a non-finite point breaks the line.
    pub points: Vec<(f64, f64)>,
    /// Dashed instead of solid.
    pub dashed: bool,
    /// Index into the colour palette.
    pub color: usize,
    /// A dot at each point instead of a line through them (a root locus).
    pub markers: bool,
    /// An arrowhead at the last point.
    pub arrow: bool,
    /// A dot at the last point (a phasor's tip).
    pub tip: bool,
    /// Drawn against the panel's right-hand axis.
    pub right: bool,
}

/// An axis: its label, scale and range.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Axis {
    /// Label with the unit (`speed [m/s]`).
    pub label: String,
    /// Logarithmic (ticks at 1, 2, 5 times powers of ten, labelled in the axis's units).
    pub log: bool,
    /// A fixed range; the data's range (padded) when `None`.
    pub range: Option<(f64, f64)>,
}

impl Axis {
    /// A linear axis fitted to the data.
    pub fn new(label: impl Into<String>) -> Axis {
        Axis { label: label.into(), ..Axis::default() }
    }
}

/// A shaded interval of the horizontal axis.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Band {
    /// Where it starts.
    pub from: f64,
    /// Where it ends.
    pub to: f64,
}

/// How a panel places its points.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PanelKind {
    /// `(x, y)` against the panel's axes.
    #[default]
    Cartesian,
    /// `(angle [deg], radius)` in a disc of radius 1, with rings every 0.2 and spokes every 45
    /// degrees, the angle counter-clockwise from the right (a phasor plot); the axes and bands are
    /// not drawn, and the legend stands right of the disc.
    Polar,
}

/// One panel: axes, bands and series.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Panel {
    /// How the points are placed.
    pub kind: PanelKind,
    /// A line above the panel (none when empty).
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis (left).
    pub y: Axis,
    /// Vertical axis on the right, for the series marked `right`.
    pub y2: Option<Axis>,
    /// Shaded intervals of the horizontal axis, drawn under everything else.
    pub bands: Vec<Band>,
    /// Legend entry of the bands (none when empty).
    pub band_label: String,
    /// The same scale on both axes (phasors).
    pub square: bool,
    /// The lines.
    pub series: Vec<Series>,
}

/// A chart: a title over panels stacked vertically, or in rows of `columns`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Chart {
    /// Title above the panels.
    pub title: String,
    /// The panels, top to bottom (left to right within a row).
    pub panels: Vec<Panel>,
    /// Panels per row; 0 or 1 stacks them.
    pub columns: usize,
}

/// A colour-blind-safe palette (Okabe and Ito), then darker shades for more modes.
const PALETTE: [&str; 12] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#8C564B", "#7F7F7F",
    "#BCBD22", "#17BECF", "#9467BD",
];
const BAND_FILL: &str = "#dff3e4";

const PLOT_WIDTH: f64 = 470.0;
const LEFT: f64 = 75.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 50.0;
const GAP: f64 = 18.0;
const RIGHT_AXIS: f64 = 62.0;
/// Width of a legend character at font size 12 (DejaVu Sans averages about 7 px).
const CHAR: f64 = 7.0;
/// Raster scale of PNG output (pixels per SVG unit).
const PNG_SCALE: f32 = 2.0;
/// Radius of a polar panel's disc.
const POLAR_RADIUS: f64 = 100.0;
/// Room left of a polar disc and above and below it, for the angle labels.
const POLAR_MARGIN: f64 = 44.0;
/// Rings of a polar panel (its radius axis, 0 to 1).
const POLAR_RINGS: [f64; 5] = [0.2, 0.4, 0.6, 0.8, 1.0];
/// Angle of a polar panel's spokes and labels, in degrees.
const POLAR_SPOKES: [u32; 8] = [0, 45, 90, 135, 180, 225, 270, 315];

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

fn tick_label(x: f64) -> String {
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

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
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
struct Scale {
    lo: f64,
    hi: f64,
    log: bool,
    from: f64,
    to: f64,
}

impl Scale {
    fn new(axis: &Axis, values: impl Iterator<Item = f64>, from: f64, to: f64, pad: bool) -> Scale {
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
    fn map(&self, x: f64) -> f64 {
        let (a, b) = (self.t(self.lo), self.t(self.hi));
        let p = self.from + (self.t(x) - a) / (b - a) * (self.to - self.from);
        p.clamp(-1e5, 1e5)
    }

    fn ticks(&self) -> Vec<f64> {
        if self.log {
            log_ticks(self.lo, self.hi)
        } else {
            ticks(self.lo, self.hi)
        }
    }

    fn contains(&self, x: f64) -> bool {
        x.is_finite() && (!self.log || x > 0.0)
    }
}

fn legend_width(panel: &Panel) -> f64 {
    let longest =
        panel.series.iter().map(|s| s.label.chars().count()).chain([panel.band_label.chars().count()]).max();
    match longest {
        Some(0) | None => 10.0,
        Some(n) => 46.0 + CHAR * n as f64,
    }
}

impl Chart {
    /// A chart of one panel.
    pub fn single(title: impl Into<String>, panel: Panel) -> Chart {
        Chart { title: title.into(), panels: vec![panel], columns: 0 }
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self) -> String {
        let columns = self.columns.clamp(1, self.panels.len().max(1));
        let rows = self.panels.len().div_ceil(columns);
        let panel_height = if self.panels.len() > 1 { 250.0 } else { 385.0 };
        let right_axis = |p: &Panel| if p.y2.is_some() { RIGHT_AXIS } else { 0.0 };
        let cartesian = || self.panels.iter().filter(|p| p.kind == PanelKind::Cartesian);
        let polar = || self.panels.iter().filter(|p| p.kind == PanelKind::Polar);
        let right = cartesian().map(|p| right_axis(p) + legend_width(p)).fold(0.0, f64::max);
        // Each cell of the grid as wide and as high as its widest and highest panel.
        let (mut cell_width, mut cell_height) = (0.0f64, 0.0f64);
        if cartesian().next().is_some() {
            cell_width = LEFT + PLOT_WIDTH + right + 12.0;
            cell_height = panel_height + BOTTOM + GAP;
        }
        for p in polar() {
            let title = CHAR * p.title.chars().count() as f64 + 12.0;
            cell_width = cell_width.max(polar_width(p).max(title));
            cell_height = cell_height.max(2.0 * (POLAR_RADIUS + POLAR_MARGIN) + GAP);
        }
        let title_width = LEFT + CHAR * 1.25 * self.title.chars().count() as f64;
        let width = (columns as f64 * cell_width).max(title_width).ceil();
        // Room for a title above the first panel.
        let top = TOP + if self.panels.iter().any(|p| !p.title.is_empty()) { 14.0 } else { 0.0 };
        let height = top + rows as f64 * cell_height - GAP;
        let mut svg = String::new();
        let w = &mut svg;
        let _ = writeln!(
            w,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="DejaVu Sans, sans-serif" font-size="12">"#
        );
        let _ = writeln!(w, r#"<rect width="{width}" height="{height}" fill="white"/>"#);
        let middle = if columns == 1 { LEFT + PLOT_WIDTH / 2.0 } else { width / 2.0 };
        let _ = writeln!(
            w,
            r#"<text x="{:.1}" y="24" text-anchor="middle" font-size="15">{}</text>"#,
            middle.max(title_width / 2.0 + 4.0),
            escape(&self.title)
        );
        for (k, panel) in self.panels.iter().enumerate() {
            let (row, column) = (k / columns, k % columns);
            let (x0, top) = (column as f64 * cell_width, top + row as f64 * cell_height);
            match panel.kind {
                PanelKind::Cartesian => draw_panel(w, panel, k, x0, top, panel_height),
                PanelKind::Polar => draw_polar_panel(w, panel, k, x0, top),
            }
        }
        let _ = writeln!(w, "</svg>");
        svg
    }

    /// The chart as a PNG image, drawn with the bundled font (the same bytes on any machine).
    pub fn to_png(&self) -> Result<Vec<u8>, BicycleError> {
        use resvg::{tiny_skia, usvg};
        let bad = |reason: String| BicycleError::Render { reason };
        let options = usvg::Options {
            fontdb: fonts(),
            font_family: FONT_FAMILY.to_string(),
            ..usvg::Options::default()
        };
        let tree = usvg::Tree::from_str(&self.to_svg(), &options).map_err(|e| bad(e.to_string()))?;
        let size = tree
            .size()
            .to_int_size()
            .scale_by(PNG_SCALE)
            .ok_or_else(|| bad("the image is too large".into()))?;
        let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
            .ok_or_else(|| bad("the image is empty or too large".into()))?;
        pixmap.fill(tiny_skia::Color::WHITE);
        resvg::render(&tree, tiny_skia::Transform::from_scale(PNG_SCALE, PNG_SCALE), &mut pixmap.as_mut());
        pixmap.encode_png().map_err(|e| bad(e.to_string()))
    }

    /// The chart in the format of `path`'s extension (`.svg` or `.png`), written atomically.
    pub fn write(&self, path: &Path) -> Result<(), BicycleError> {
        let bytes = match ImageFormat::of(path)? {
            ImageFormat::Svg => self.to_svg().into_bytes(),
            ImageFormat::Png => self.to_png()?,
        };
        write_atomic(path, &bytes)
    }
}

/// The family name of the bundled font.
const FONT_FAMILY: &str = "DejaVu Sans";

/// The bundled font alone (no system fonts, so the output does not depend on the machine), loaded
/// once.
fn fonts() -> Arc<resvg::usvg::fontdb::Database> {
    static FONTS: OnceLock<Arc<resvg::usvg::fontdb::Database>> = OnceLock::new();
    FONTS
        .get_or_init(|| {
            let mut db = resvg::usvg::fontdb::Database::new();
            db.load_font_data(dejavu::sans::regular().to_vec());
            db.set_sans_serif_family(FONT_FAMILY);
            Arc::new(db)
        })
        .clone()
}

/// The image formats a chart is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ImageFormat {
    /// Scalable vector graphics.
    #[default]
    Svg,
    /// Portable network graphics, rasterised with the bundled font.
    Png,
}

impl ImageFormat {
    /// The format a file name asks for by its extension.
    pub fn of(path: &Path) -> Result<ImageFormat, BicycleError> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("svg") => Ok(ImageFormat::Svg),
            Some("png") => Ok(ImageFormat::Png),
            _ => Err(BicycleError::PlotFormat { path: path.display().to_string() }),
        }
    }

    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            ImageFormat::Svg => "svg",
            ImageFormat::Png => "png",
        }
    }
}

/// Write `bytes` to `path` atomically: into a temporary file in the same directory, then renamed
/// over `path`, so a reader never sees a half-written file and a failure leaves the old one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), BicycleError> {
    let io = |e: std::io::Error| BicycleError::Io { path: path.display().to_string(), reason: e.to_string() };
    let name = path.file_name().ok_or_else(|| BicycleError::Io {
        path: path.display().to_string(),
        reason: "it names no file".into(),
    })?;
    let mut temporary = name.to_os_string();
    temporary.push(format!(".{}.tmp", std::process::id()));
    let temporary = path.with_file_name(temporary);
    let result = std::fs::write(&temporary, bytes).and_then(|()| std::fs::rename(&temporary, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result.map_err(io)
}

/// Break a series' points into runs of drawable points.
fn runs<'a>(s: &'a Series, x: &'a Scale, y: &'a Scale) -> impl Iterator<Item = Vec<(f64, f64)>> + 'a {
    let mut runs = vec![Vec::new()];
    for &(px, py) in &s.points {
        if x.contains(px) && y.contains(py) {
            runs.last_mut().expect("never empty").push((x.map(px), y.map(py)));
        } else if !runs.last().expect("never empty").is_empty() {
            runs.push(Vec::new());
        }
    }
    runs.into_iter().filter(|r| !r.is_empty())
}

/// Draw a cartesian panel whose cell starts at `x0` and whose plot starts at `top`.
fn draw_panel(w: &mut String, panel: &Panel, index: usize, x0: f64, top: f64, height: f64) {
    let (left, pw) = (x0 + LEFT, PLOT_WIDTH);
    let points = |right: bool| {
        panel.series.iter().filter(move |s| s.right == right).flat_map(|s| s.points.iter().copied())
    };
    // Lines against a swept quantity or time end on their data; dots and arrows get a margin.
    let pad_x = panel.square || panel.series.iter().any(|s| s.markers || s.arrow);
    let x = Scale::new(&panel.x, points(false).chain(points(true)).map(|p| p.0), left, left + pw, pad_x);
    let mut y = Scale::new(&panel.y, points(false).map(|p| p.1), top + height, top, true);
    let mut x = x;
    if panel.square {
        // Widen the narrower axis so a unit is as long on both.
        let (xs, ys) = ((x.hi - x.lo) / pw, (y.hi - y.lo) / height);
        if xs > ys {
            let c = 0.5 * (y.lo + y.hi);
            (y.lo, y.hi) = (c - 0.5 * xs * height, c + 0.5 * xs * height);
        } else {
            let c = 0.5 * (x.lo + x.hi);
            (x.lo, x.hi) = (c - 0.5 * ys * pw, c + 0.5 * ys * pw);
        }
    }
    let y2 = panel.y2.as_ref().map(|a| Scale::new(a, points(true).map(|p| p.1), top + height, top, true));
    let bottom = top + height;
    if !panel.title.is_empty() {
        let _ = writeln!(w, r#"<text x="{left}" y="{:.2}">{}</text>"#, top - 6.0, escape(&panel.title));
    }
    let clip = format!("clip{index}");
    let _ = writeln!(
        w,
        r#"<clipPath id="{clip}"><rect x="{left}" y="{top}" width="{pw}" height="{height}"/></clipPath>"#
    );
    for band in &panel.bands {
        let (a, b) = (x.map(band.from).max(left), x.map(band.to).min(left + pw));
        if b > a {
            let _ = writeln!(
                w,
                r#"<rect x="{a:.2}" y="{top}" width="{:.2}" height="{height}" fill="{BAND_FILL}"/>"#,
                b - a
            );
        }
    }
    for t in x.ticks() {
        let px = x.map(t);
        let stroke = if t == 0.0 && !x.log { "#808080" } else { "#e0e0e0" };
        let _ =
            writeln!(w, r#"<line x1="{px:.2}" y1="{top}" x2="{px:.2}" y2="{bottom}" stroke="{stroke}"/>"#);
        let _ = writeln!(
            w,
            r#"<text x="{px:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
            bottom + 17.0,
            tick_label(t)
        );
    }
    for t in y.ticks() {
        let py = y.map(t);
        let stroke = if t == 0.0 && !y.log { "#808080" } else { "#e0e0e0" };
        let _ = writeln!(
            w,
            r#"<line x1="{left}" y1="{py:.2}" x2="{:.2}" y2="{py:.2}" stroke="{stroke}"/>"#,
            left + pw
        );
        let _ = writeln!(
            w,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"#,
            left - 6.0,
            py + 4.0,
            tick_label(t)
        );
    }
    if let (Some(y2), Some(axis)) = (&y2, &panel.y2) {
        for t in y2.ticks() {
            let py = y2.map(t);
            let _ = writeln!(
                w,
                r##"<line x1="{:.2}" y1="{py:.2}" x2="{:.2}" y2="{py:.2}" stroke="#000000"/>"##,
                left + pw,
                left + pw + 4.0
            );
            let _ = writeln!(
                w,
                r#"<text x="{:.2}" y="{:.2}">{}</text>"#,
                left + pw + 6.0,
                py + 4.0,
                tick_label(t)
            );
        }
        let (lx, ly) = (left + pw + RIGHT_AXIS - 8.0, top + height / 2.0);
        let _ = writeln!(
            w,
            r#"<text x="{lx:.2}" y="{ly:.2}" text-anchor="middle" transform="rotate(90 {lx:.2} {ly:.2})">{}</text>"#,
            escape(&axis.label)
        );
    }
    let _ = writeln!(
        w,
        r#"<rect x="{left}" y="{top}" width="{pw}" height="{height}" fill="none" stroke="black"/>"#
    );
    let _ = writeln!(
        w,
        r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
        left + pw / 2.0,
        bottom + 36.0,
        escape(&panel.x.label)
    );
    let (lx, ly) = (18.0, top + height / 2.0);
    let _ = writeln!(
        w,
        r#"<text x="{lx}" y="{ly:.2}" text-anchor="middle" transform="rotate(-90 {lx} {ly:.2})">{}</text>"#,
        escape(&panel.y.label)
    );
    let _ = writeln!(w, r#"<g clip-path="url(#{clip})">"#);
    for s in &panel.series {
        let color = PALETTE[s.color % PALETTE.len()];
        let ys = if s.right { y2.as_ref().unwrap_or(&y) } else { &y };
        for run in runs(s, &x, ys) {
            if s.markers {
                for (px, py) in &run {
                    let _ = writeln!(w, r#"<circle cx="{px:.2}" cy="{py:.2}" r="2.2" fill="{color}"/>"#);
                }
                continue;
            }
            let dash = if s.dashed { r#" stroke-dasharray="6 4""# } else { "" };
            let text: Vec<String> = run.iter().map(|(px, py)| format!("{px:.2},{py:.2}")).collect();
            let _ = writeln!(
                w,
                r#"<polyline fill="none" stroke="{color}" stroke-width="1.8"{dash} points="{}"/>"#,
                text.join(" ")
            );
            if let (true, [.., (ax, ay), (bx, by)]) = (s.arrow, run.as_slice()) {
                arrowhead(w, (*ax, *ay), (*bx, *by), color);
            }
        }
    }
    let _ = writeln!(w, "</g>");
    // The legend, right of the plot (and of a right-hand axis).
    let lx = left + pw + if panel.y2.is_some() { RIGHT_AXIS } else { 0.0 } + 14.0;
    legend(w, panel, lx, top);
}

/// The legend of `panel` at `(lx, top)`, an entry a line: the bands' entry first, then each
/// labelled series.
fn legend(w: &mut String, panel: &Panel, lx: f64, top: f64) {
    let mut row = 0;
    let mut entry = |w: &mut String, symbol: String, label: &str| {
        let ly = top + 10.0 + 18.0 * row as f64;
        row += 1;
        let _ = writeln!(w, "{}", symbol.replace("{ly}", &format!("{ly:.2}")));
        let _ = writeln!(w, r#"<text x="{:.2}" y="{:.2}">{}</text>"#, lx + 32.0, ly + 4.0, escape(label));
    };
    if !panel.band_label.is_empty() && !panel.bands.is_empty() {
        let symbol = format!(
            r##"<rect x="{lx:.2}" y="{{ly}}" width="26" height="10" fill="{BAND_FILL}" stroke="#9fd4ad" transform="translate(0 -5)"/>"##
        );
        entry(w, symbol, &panel.band_label);
    }
    for s in panel.series.iter().filter(|s| !s.label.is_empty()) {
        let color = PALETTE[s.color % PALETTE.len()];
        let symbol = if s.markers {
            format!(r#"<circle cx="{:.2}" cy="{{ly}}" r="3" fill="{color}"/>"#, lx + 13.0)
        } else {
            let dash = if s.dashed { r#" stroke-dasharray="6 4""# } else { "" };
            let tip = if s.tip {
                format!(r#"<circle cx="{:.2}" cy="{{ly}}" r="3" fill="{color}"/>"#, lx + 26.0)
            } else {
                String::new()
            };
            format!(
                r#"<line x1="{lx:.2}" y1="{{ly}}" x2="{:.2}" y2="{{ly}}" stroke="{color}" stroke-width="1.8"{dash}/>{tip}"#,
                lx + 26.0
            )
        };
        entry(w, symbol, &s.label);
    }
}

/// Width of a polar panel's cell: the disc with its angle labels and the legend.
fn polar_width(panel: &Panel) -> f64 {
    2.0 * (POLAR_RADIUS + POLAR_MARGIN) + legend_width(panel)
}

/// Draw a polar panel whose cell starts at `x0` and whose disc's room starts at `top` (its title
/// above): rings at [`POLAR_RINGS`] labelled along the spoke at 22.5 degrees, spokes at
/// [`POLAR_SPOKES`] labelled outside the disc, then each series through its `(angle [deg],
/// radius)` points, wider the earlier it is (so a phasor drawn over another leaves it visible),
/// with a dot at its last point if `tip`; points outside the disc are clipped.
fn draw_polar_panel(w: &mut String, panel: &Panel, index: usize, x0: f64, top: f64) {
    let r = POLAR_RADIUS;
    let (cx, cy) = (x0 + POLAR_MARGIN + r, top + POLAR_MARGIN + r);
    let at = |angle: f64, radius: f64| {
        let a = angle.to_radians();
        (cx + r * radius * a.cos(), cy - r * radius * a.sin())
    };
    if !panel.title.is_empty() {
        let _ =
            writeln!(w, r#"<text x="{:.2}" y="{:.2}">{}</text>"#, x0 + 10.0, top - 6.0, escape(&panel.title));
    }
    let clip = format!("clip{index}");
    let _ = writeln!(
        w,
        r#"<clipPath id="{clip}"><circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}"/></clipPath>"#,
        r * 1.04
    );
    for ring in POLAR_RINGS {
        let stroke = if ring == 1.0 { "#000000" } else { "#d0d0d0" };
        let _ = writeln!(
            w,
            r#"<circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="none" stroke="{stroke}"/>"#,
            r * ring
        );
    }
    for spoke in POLAR_SPOKES {
        let (ex, ey) = at(spoke.into(), 1.0);
        let _ =
            writeln!(w, r##"<line x1="{cx:.2}" y1="{cy:.2}" x2="{ex:.2}" y2="{ey:.2}" stroke="#d0d0d0"/>"##);
        // Outside the disc, anchored on the side facing it.
        let (lx, ly) = at(spoke.into(), 1.0 + 8.0 / r);
        let (anchor, dy) = match f64::from(spoke).to_radians().cos() {
            c if c > 0.3 => ("start", 4.0),
            c if c < -0.3 => ("end", 4.0),
            _ if spoke == 90 => ("middle", -2.0),
            _ => ("middle", 12.0),
        };
        let _ = writeln!(w, r#"<text x="{lx:.2}" y="{:.2}" text-anchor="{anchor}">{spoke}°</text>"#, ly + dy);
    }
    for ring in POLAR_RINGS {
        let (lx, ly) = at(22.5, ring);
        let _ = writeln!(
            w,
            r##"<text x="{:.2}" y="{:.2}" font-size="10" fill="#606060">{}</text>"##,
            lx + 2.0,
            ly - 2.0,
            tick_label(ring)
        );
    }
    let _ = writeln!(w, r#"<g clip-path="url(#{clip})">"#);
    let n = panel.series.len();
    for (k, s) in panel.series.iter().enumerate() {
        let color = PALETTE[s.color % PALETTE.len()];
        let points: Vec<(f64, f64)> =
            s.points.iter().filter(|p| p.0.is_finite() && p.1.is_finite()).map(|&(a, d)| at(a, d)).collect();
        let width = 1.8 + 1.2 * (n - 1 - k).min(3) as f64;
        if s.markers {
            for (px, py) in &points {
                let _ = writeln!(w, r#"<circle cx="{px:.2}" cy="{py:.2}" r="2.2" fill="{color}"/>"#);
            }
        } else if points.len() > 1 {
            let dash = if s.dashed { r#" stroke-dasharray="6 4""# } else { "" };
            let text: Vec<String> = points.iter().map(|(px, py)| format!("{px:.2},{py:.2}")).collect();
            let _ = writeln!(
                w,
                r#"<polyline fill="none" stroke="{color}" stroke-width="{width:.1}" stroke-linecap="round"{dash} points="{}"/>"#,
                text.join(" ")
            );
        }
        if let (true, Some((px, py))) = (s.tip, points.last()) {
            let _ = writeln!(w, r#"<circle cx="{px:.2}" cy="{py:.2}" r="3.5" fill="{color}"/>"#);
        }
    }
    let _ = writeln!(w, "</g>");
    legend(w, panel, cx + r + POLAR_MARGIN, top);
}

/// A filled arrowhead at `tip`, pointing along the segment from `from`.
fn arrowhead(w: &mut String, from: (f64, f64), tip: (f64, f64), color: &str) {
    let (dx, dy) = (tip.0 - from.0, tip.1 - from.1);
    let length = (dx * dx + dy * dy).sqrt();
    if length < 1e-9 {
        return;
    }
    let (ux, uy) = (dx / length, dy / length);
    let size = 9.0f64.min(0.6 * length);
    let base = (tip.0 - size * ux, tip.1 - size * uy);
    let (nx, ny) = (-uy * size * 0.45, ux * size * 0.45);
    let _ = writeln!(
        w,
        r#"<polygon points="{:.2},{:.2} {:.2},{:.2} {:.2},{:.2}" fill="{color}"/>"#,
        tip.0,
        tip.1,
        base.0 + nx,
        base.1 + ny,
        base.0 - nx,
        base.1 - ny
    );
}

/// The intervals of `values` where every eigenvalue has a negative real part (the ends found by
/// linear interpolation of the largest real part between neighbouring values).
pub fn stable_bands(values: &[f64], eigenvalues: &[Vec<kane_runtime::Complex<f64>>]) -> Vec<Band> {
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

/// The eigenvalues of a sweep against the swept quantity: real parts solid, positive imaginary
/// parts dashed, one colour per mode name (the two roots of a pair share one), the stable band
/// shaded, the vertical axis limited to `y_range` when given; a line that lies wholly outside
/// that range is neither drawn nor in the legend.
pub fn sweep_chart(
    sweep: &Sweep,
    names: &[String],
    title: &str,
    x: Axis,
    y_range: Option<(f64, f64)>,
    unit: &str,
) -> Chart {
    // Every line first: a real part per mode, and of a complex pair the positive imaginary part;
    // each as (mode name, points, dashed).
    type Line<'a> = (&'a str, Vec<(f64, f64)>, bool);
    let mut lines: Vec<Line> = Vec::new();
    for (mode, name) in names.iter().enumerate() {
        let line = |part: fn(&kane_runtime::Complex<f64>) -> f64| -> Vec<(f64, f64)> {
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
    let mut colors: Vec<&str> = Vec::new();
    let mut series: Vec<Series> = Vec::new();
    for (label, points, dashed) in lines {
        let color = match colors.iter().position(|c| *c == label) {
            Some(c) => c,
            None => {
                colors.push(label);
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
    let panel = Panel {
        x,
        y: Axis { label: "eigenvalue [1/s]".into(), log: false, range: y_range },
        band_label: band_label(&bands, unit),
        bands,
        series,
        ..Panel::default()
    };
    Chart::single(title, panel)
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
            ..Series::default()
        })
        .collect();
    Chart::single(
        title,
        Panel { x: Axis::new("time [s]"), y: Axis::new("response"), series, ..Panel::default() },
    )
}

/// Bode plot of every state: magnitude over phase, against the frequency on a log axis.
pub fn bode_chart(f: &crate::response::FrequencyResponse, title: &str) -> Chart {
    let panel = |values: &[Vec<f64>], label: &str| Panel {
        x: Axis { label: "frequency [rad/s]".into(), log: true, range: None },
        y: Axis::new(label),
        series: f
            .states
            .iter()
            .enumerate()
            .map(|(i, name)| Series {
                label: name.clone(),
                points: f.frequencies.iter().zip(values).map(|(&w, m)| (w, m[i])).collect(),
                dashed: name.starts_with('u'),
                color: i,
                ..Series::default()
            })
            .collect(),
        ..Panel::default()
    };
    Chart {
        title: title.to_string(),
        panels: vec![panel(&f.magnitude_db, "magnitude [dB]"), panel(&f.phase_deg, "phase [deg]")],
        columns: 0,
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
    Chart::single(
        title,
        Panel { x: Axis::new("time [s]"), y: Axis::new("angle [rad]"), series, ..Panel::default() },
    )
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
    fn log_ticks_are_labelled_in_the_axis_units() {
        let labels = |lo, hi| log_ticks(lo, hi).into_iter().map(tick_label).collect::<Vec<_>>();
        assert_eq!(labels(1.0, 20.0), ["1", "2", "5", "10", "20"]);
        assert_eq!(labels(0.1, 100.0), ["0.1", "0.2", "0.5", "1", "2", "5", "10", "20", "50", "100"]);
        assert_eq!(labels(0.01, 1000.0), ["0.01", "0.1", "1", "10", "100", "1000"]);
    }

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

    #[test]
    fn stable_bands_end_where_the_largest_real_part_crosses_zero() {
        use kane_runtime::Complex;
        let values = [0.0, 1.0, 2.0, 3.0];
        let eigs: Vec<Vec<Complex<f64>>> = [1.0, -1.0, -1.0, 3.0]
            .iter()
            .map(|&r| vec![Complex::new(r, 0.0), Complex::new(-5.0, 0.0)])
            .collect();
        assert_eq!(stable_bands(&values, &eigs), [Band { from: 0.5, to: 2.25 }]);
        assert_eq!(band_label(&stable_bands(&values, &eigs), "m/s"), "stable 0.5-2.25 m/s");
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
        let cell = polar_width(&chart.panels[0]);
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
        assert!(two_rows.contains(&format!(
            r#"<circle cx="{:.2}" cy="{cy:.2}" r="100.00""#,
            POLAR_MARGIN + POLAR_RADIUS
        )));
    }

    #[test]
    fn sweep_legends_list_only_the_modes_within_the_range() {
        use kane_runtime::Complex;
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
            let chart = sweep_chart(&sweep, &sweep.names, "", Axis::new("speed [m/s]"), range, "m/s");
            chart.panels[0].series.iter().map(|s| s.label.clone()).filter(|l| !l.is_empty()).collect()
        };
        assert_eq!(legend(Some((-10.0, 10.0))), ["weave real", "weave imaginary", "jumper real"]);
        assert_eq!(legend(None), ["weave real", "weave imaginary", "rider real", "jumper real"]);
        // The colours go to the modes shown, in order.
        let chart = sweep_chart(&sweep, &sweep.names, "", Axis::new("x"), Some((-10.0, 10.0)), "m/s");
        let colors: Vec<usize> = chart.panels[0].series.iter().map(|s| s.color).collect();
        assert_eq!(colors, [0, 0, 0, 1]);
    }

    #[test]
    fn only_svg_and_png_are_written() {
        assert_eq!(ImageFormat::of(Path::new("a.PNG")).unwrap(), ImageFormat::Png);
        assert!(ImageFormat::of(Path::new("a.pdf")).is_err());
    }
}
