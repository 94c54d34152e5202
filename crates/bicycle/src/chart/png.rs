//! A chart as PNG: its SVG rasterised by resvg with the bundled DejaVu Sans alone (no system
//! fonts), so the image is the same bytes on any machine.

use super::{Chart, RenderError};
use std::sync::{Arc, OnceLock};

/// Raster scale of PNG output (pixels per SVG unit).
const PNG_SCALE: f32 = 2.0;

/// The family name of the bundled font.
const FONT_FAMILY: &str = "DejaVu Sans";

impl Chart {
    /// The chart as a PNG image, drawn with the bundled font (the same bytes on any machine).
    pub fn to_png(&self) -> Result<Vec<u8>, RenderError> {
        use resvg::{tiny_skia, usvg};
        let options = usvg::Options {
            fontdb: fonts(),
            font_family: FONT_FAMILY.to_string(),
            ..usvg::Options::default()
        };
        let tree = usvg::Tree::from_str(&self.to_svg(), &options).map_err(|e| RenderError(e.to_string()))?;
        let size = tree
            .size()
            .to_int_size()
            .scale_by(PNG_SCALE)
            .ok_or_else(|| RenderError("the image is too large".into()))?;
        let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
            .ok_or_else(|| RenderError("the image is empty or too large".into()))?;
        pixmap.fill(tiny_skia::Color::WHITE);
        resvg::render(&tree, tiny_skia::Transform::from_scale(PNG_SCALE, PNG_SCALE), &mut pixmap.as_mut());
        pixmap.encode_png().map_err(|e| RenderError(e.to_string()))
    }
}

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
