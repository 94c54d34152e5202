//! Charts, knowing nothing of bicycles: the model (stacked or gridded panels of series over linear
//! or logarithmic axes, shaded bands, polar phasor panels), drawn as SVG whose bytes are the same on
//! every run, and as PNG through resvg with a bundled font, the same bytes on any machine.
//!
//! What a chart shows comes from its callers (`plots`, `figures`); the files it goes to, from
//! `files`.

mod bars;
mod png;
mod polar;
mod scale;
mod svg;

pub use scale::tick_label;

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
    /// A horizontal bar per series, from zero to its first point's `x`, labelled on the left with
    /// the series' label, top to bottom in order (a tornado plot); only the horizontal axis is read.
    Bars,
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

impl Chart {
    /// A chart of one panel.
    pub fn single(title: impl Into<String>, panel: Panel) -> Chart {
        Chart { title: title.into(), panels: vec![panel], columns: 0 }
    }

    /// The chart as an image file's bytes.
    pub fn image(&self, format: ImageFormat) -> Result<Vec<u8>, RenderError> {
        match format {
            ImageFormat::Svg => Ok(self.to_svg().into_bytes()),
            ImageFormat::Png => self.to_png(),
        }
    }
}

/// The image formats a chart is drawn in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ImageFormat {
    /// Scalable vector graphics.
    #[default]
    Svg,
    /// Portable network graphics, rasterised with the bundled font.
    Png,
}

impl ImageFormat {
    /// The format of a file extension (`svg`, `PNG`), if it is one.
    pub fn from_extension(extension: &str) -> Option<ImageFormat> {
        match extension.to_ascii_lowercase().as_str() {
            "svg" => Some(ImageFormat::Svg),
            "png" => Some(ImageFormat::Png),
            _ => None,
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

/// Why a chart could not be rasterised (too large, or a rasteriser failure), in words.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RenderError(pub String);

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for RenderError {}

#[cfg(test)]
mod tests;
