//! The files the library writes, and the one place it writes them: a chart in the image format its
//! name asks for, a drawn set of figures with their data and index, and a parameter set as TOML; each file atomically (a
//! temporary file beside it, renamed over it), so a reader never sees half a file.

use crate::chart::{Chart, ImageFormat, RenderError};
use crate::commands::FiguresReport;
use crate::error::BicycleError;
use crate::figures::{self, INDEX};
use crate::params::ParameterSet;
use crate::report::csv;
use std::path::Path;

/// The image format a file name asks for by its extension (`.svg` or `.png`).
pub fn image_format(path: &Path) -> Result<ImageFormat, BicycleError> {
    path.extension()
        .and_then(|e| e.to_str())
        .and_then(ImageFormat::from_extension)
        .ok_or_else(|| BicycleError::PlotFormat { path: path.display().to_string() })
}

/// `chart` in `format`, a rasteriser's failure as the library's error.
fn image(chart: &Chart, format: ImageFormat) -> Result<Vec<u8>, BicycleError> {
    chart.image(format).map_err(|RenderError(reason)| BicycleError::Render { reason })
}

/// Write `chart` to `path` in the format of its extension.
pub fn write_chart(chart: &Chart, path: &Path) -> Result<(), BicycleError> {
    write_atomic(path, &image(chart, image_format(path)?)?)
}

/// Write the figures `bicycle figures` drew into its directory (created if needed): each figure's
/// image and data, then the index, at the files the report lists.
pub fn write_figures(report: &FiguresReport) -> Result<(), BicycleError> {
    let dir = &report.out;
    let io = |e: std::io::Error| BicycleError::Io { path: dir.display().to_string(), reason: e.to_string() };
    std::fs::create_dir_all(dir).map_err(io)?;
    for figure in &report.figures {
        let [image_file, data_file] = figure.spec.files(report.format);
        let bytes = image(&figure.chart, report.format)?;
        let data = csv("figures", &figure.data)?;
        write_atomic(&dir.join(image_file), &bytes)?;
        write_atomic(&dir.join(data_file), data.as_bytes())?;
    }
    write_atomic(&dir.join(INDEX), figures::index(report.format).as_bytes())
}

/// Write `set` to `path` as a Moore-form TOML parameter set (`bicycle optimise --out`), which
/// `--params` reads back.
pub fn write_parameter_set(set: &ParameterSet, path: &Path) -> Result<(), BicycleError> {
    check_parameter_set_path(path)?;
    write_atomic(path, set.to_toml().as_bytes())
}

/// A parameter set is written only to a `.toml` file (checked before a long search that ends in
/// writing one).
pub fn check_parameter_set_path(path: &Path) -> Result<(), BicycleError> {
    if path.extension().and_then(|e| e.to_str()) != Some("toml") {
        return Err(BicycleError::Io {
            path: path.display().to_string(),
            reason: "a parameter set is written as TOML: give a file name ending in .toml".into(),
        });
    }
    Ok(())
}

/// Write `bytes` to `path` atomically: into a temporary file in the same directory, then renamed
/// over `path`, so a reader never sees a half-written file and a failure leaves the old one.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), BicycleError> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_svg_and_png_are_written() {
        assert_eq!(image_format(Path::new("a.PNG")).unwrap(), ImageFormat::Png);
        assert!(image_format(Path::new("a.pdf")).is_err());
    }
}
