//! A chart as an SVG document, the same bytes on every run: the page laid out as a grid of cells,
//! each cartesian panel drawn in named phases (scales, title, clip, bands, grid, right axis, axes,
//! series, legend), polar panels by `polar`.

use super::scale::{tick_label, Scale};
use super::{Chart, Panel, PanelKind, Series};
use std::fmt::Write;

/// A colour-blind-safe palette (Okabe and Ito), then darker shades for more modes.
pub(super) const PALETTE: [&str; 12] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#8C564B", "#7F7F7F",
    "#BCBD22", "#17BECF", "#9467BD",
];
pub(super) const BAND_FILL: &str = "#dff3e4";

const PLOT_WIDTH: f64 = 470.0;
const LEFT: f64 = 75.0;
pub(super) const TOP: f64 = 40.0;
const BOTTOM: f64 = 50.0;
pub(super) const GAP: f64 = 18.0;
const RIGHT_AXIS: f64 = 62.0;
/// Width of a legend character at font size 12 (DejaVu Sans averages about 7 px).
pub(super) const CHAR: f64 = 7.0;

/// The colour of a series.
pub(super) fn color(s: &Series) -> &'static str {
    PALETTE[s.color % PALETTE.len()]
}

pub(super) fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Width of a panel's legend: room for the symbol and its longest entry.
pub(super) fn legend_width(panel: &Panel) -> f64 {
    let longest =
        panel.series.iter().map(|s| s.label.chars().count()).chain([panel.band_label.chars().count()]).max();
    match longest {
        Some(0) | None => 10.0,
        Some(n) => 46.0 + CHAR * n as f64,
    }
}

impl Chart {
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
            cell_width = cell_width.max(super::polar::width(p).max(title));
            cell_height = cell_height.max(super::polar::height() + GAP);
        }
        for p in self.panels.iter().filter(|p| p.kind == PanelKind::Bars) {
            let title = CHAR * p.title.chars().count() as f64 + 12.0;
            cell_width = cell_width.max(super::bars::width(p).max(title));
            cell_height = cell_height.max(super::bars::height(p) + GAP);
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
                PanelKind::Polar => super::polar::draw(w, panel, k, x0, top),
                PanelKind::Bars => super::bars::draw(w, panel, x0, top),
            }
        }
        let _ = writeln!(w, "</svg>");
        svg
    }
}

/// The plotting area of a cartesian panel, in pixels.
struct Area {
    left: f64,
    top: f64,
    width: f64,
    height: f64,
}

impl Area {
    fn right(&self) -> f64 {
        self.left + self.width
    }

    fn bottom(&self) -> f64 {
        self.top + self.height
    }
}

/// A cartesian panel's scales: horizontal, left and (if the panel has one) right vertical.
struct Scales {
    x: Scale,
    y: Scale,
    y2: Option<Scale>,
}

/// Draw a cartesian panel whose cell starts at `x0` and whose plot starts at `top`, `height` high.
fn draw_panel(w: &mut String, panel: &Panel, index: usize, x0: f64, top: f64, height: f64) {
    let area = Area { left: x0 + LEFT, top, width: PLOT_WIDTH, height };
    let scales = scales(panel, &area);
    title(w, panel, &area);
    let clip = clip(w, index, &area);
    bands(w, panel, &scales.x, &area);
    grid(w, &scales, &area);
    right_axis(w, panel, &scales, &area);
    axes(w, panel, &area);
    series(w, panel, &scales, &clip);
    // The legend, right of the plot (and of a right-hand axis).
    let lx = area.right() + if panel.y2.is_some() { RIGHT_AXIS } else { 0.0 } + 14.0;
    legend(w, panel, lx, top);
}

/// Scales fitted to the panel's points (each vertical axis to its own series), or its fixed ranges;
/// a square panel's narrower axis widened so a unit is as long on both.
fn scales(panel: &Panel, area: &Area) -> Scales {
    let (left, pw, top, height) = (area.left, area.width, area.top, area.height);
    let points = |right: bool| {
        panel.series.iter().filter(move |s| s.right == right).flat_map(|s| s.points.iter().copied())
    };
    // Lines against a swept quantity or time end on their data; dots and arrows get a margin.
    let pad_x = panel.square || panel.series.iter().any(|s| s.markers || s.arrow);
    let mut x = Scale::new(&panel.x, points(false).chain(points(true)).map(|p| p.0), left, left + pw, pad_x);
    let mut y = Scale::new(&panel.y, points(false).map(|p| p.1), top + height, top, true);
    if panel.square {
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
    Scales { x, y, y2 }
}

/// The panel's title above its plot.
fn title(w: &mut String, panel: &Panel, area: &Area) {
    if !panel.title.is_empty() {
        let _ = writeln!(
            w,
            r#"<text x="{}" y="{:.2}">{}</text>"#,
            area.left,
            area.top - 6.0,
            escape(&panel.title)
        );
    }
}

/// The clip path of the plot, by which series leaving a fixed range are cut; returns its id.
fn clip(w: &mut String, index: usize, area: &Area) -> String {
    let (left, top, pw, height) = (area.left, area.top, area.width, area.height);
    let clip = format!("clip{index}");
    let _ = writeln!(
        w,
        r#"<clipPath id="{clip}"><rect x="{left}" y="{top}" width="{pw}" height="{height}"/></clipPath>"#
    );
    clip
}

/// The shaded bands, under everything else, cut to the plot.
fn bands(w: &mut String, panel: &Panel, x: &Scale, area: &Area) {
    let (top, height) = (area.top, area.height);
    for band in &panel.bands {
        let (a, b) = (x.map(band.from).max(area.left), x.map(band.to).min(area.right()));
        if b > a {
            let _ = writeln!(
                w,
                r#"<rect x="{a:.2}" y="{top}" width="{:.2}" height="{height}" fill="{BAND_FILL}"/>"#,
                b - a
            );
        }
    }
}

/// Grid lines at the ticks of both axes (zero of a linear axis darker), each with its label.
fn grid(w: &mut String, scales: &Scales, area: &Area) {
    let (x, y) = (&scales.x, &scales.y);
    let (left, top, bottom) = (area.left, area.top, area.bottom());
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
            area.right()
        );
        let _ = writeln!(
            w,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"#,
            left - 6.0,
            py + 4.0,
            tick_label(t)
        );
    }
}

/// The right-hand axis, if the panel has one: its ticks, their labels and its label.
fn right_axis(w: &mut String, panel: &Panel, scales: &Scales, area: &Area) {
    let (Some(y2), Some(axis)) = (&scales.y2, &panel.y2) else { return };
    let right = area.right();
    for t in y2.ticks() {
        let py = y2.map(t);
        let _ = writeln!(
            w,
            r##"<line x1="{:.2}" y1="{py:.2}" x2="{:.2}" y2="{py:.2}" stroke="#000000"/>"##,
            right,
            right + 4.0
        );
        let _ = writeln!(w, r#"<text x="{:.2}" y="{:.2}">{}</text>"#, right + 6.0, py + 4.0, tick_label(t));
    }
    let (lx, ly) = (right + RIGHT_AXIS - 8.0, area.top + area.height / 2.0);
    let _ = writeln!(
        w,
        r#"<text x="{lx:.2}" y="{ly:.2}" text-anchor="middle" transform="rotate(90 {lx:.2} {ly:.2})">{}</text>"#,
        escape(&axis.label)
    );
}

/// The plot's frame and the labels of its horizontal and left axes.
fn axes(w: &mut String, panel: &Panel, area: &Area) {
    let (left, top, pw, height) = (area.left, area.top, area.width, area.height);
    let _ = writeln!(
        w,
        r#"<rect x="{left}" y="{top}" width="{pw}" height="{height}" fill="none" stroke="black"/>"#
    );
    let _ = writeln!(
        w,
        r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
        left + pw / 2.0,
        area.bottom() + 36.0,
        escape(&panel.x.label)
    );
    let (lx, ly) = (left - (LEFT - 18.0), top + height / 2.0);
    let _ = writeln!(
        w,
        r#"<text x="{lx}" y="{ly:.2}" text-anchor="middle" transform="rotate(-90 {lx} {ly:.2})">{}</text>"#,
        escape(&panel.y.label)
    );
}

/// Each series within the clip path `clip`: dots, or lines broken where a point cannot be placed,
/// with an arrowhead at the end if asked for.
fn series(w: &mut String, panel: &Panel, scales: &Scales, clip: &str) {
    let _ = writeln!(w, r#"<g clip-path="url(#{clip})">"#);
    for s in &panel.series {
        let color = color(s);
        let ys = if s.right { scales.y2.as_ref().unwrap_or(&scales.y) } else { &scales.y };
        for run in runs(s, &scales.x, ys) {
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
}

/// Break a series' points into runs of drawable points, in pixels.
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

/// The legend of `panel` at `(lx, top)`, an entry a line: the bands' entry first, then each
/// labelled series.
pub(super) fn legend(w: &mut String, panel: &Panel, lx: f64, top: f64) {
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
        let color = color(s);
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
