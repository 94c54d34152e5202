//! `figures`: the chapter's figures drawn for a directory, each with its data, and the index; the
//! report lists the files they go to, and `files::write_figures` writes them.

use crate::chart::ImageFormat;
use crate::error::BicycleError;
use crate::figures::{self, Figure, FigureSpec, FIGURES, INDEX};
use crate::progress::Progress;
use crate::report::{Block, Report, Table};
use serde::Serialize;
use std::path::PathBuf;

/// What `figures` draws and where.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct FiguresRequest {
    /// The directory (created if needed; never empty).
    pub out: PathBuf,
    /// SVG or PNG.
    pub format: ImageFormat,
    /// Replace files this command did not write.
    pub force: bool,
    /// Only these figures (`4.14`); every figure when empty.
    pub only: Vec<String>,
}

/// `figures`: the figures drawn and the files they are written to.
#[derive(Clone, Debug, Serialize)]
pub struct FiguresReport {
    /// The directory written into.
    pub directory: String,
    /// Every file written, the index last.
    pub files: Vec<String>,
    /// The directory, as a path.
    #[serde(skip)]
    pub out: PathBuf,
    /// Their image format.
    #[serde(skip)]
    pub format: ImageFormat,
    /// The figures, in the order of their files.
    #[serde(skip)]
    pub figures: Vec<Figure>,
}

/// `figures`: draw the requested figures of the chapter for `request.out` (`NAME.svg` or
/// `NAME.png`, and `NAME.csv`, and the index `README.md`). Refuses an empty directory name, an
/// unknown figure, and a file in the directory that `bicycle figures` did not write unless
/// `force`, before drawing anything.
pub fn figures(request: &FiguresRequest, progress: &dyn Progress) -> Result<FiguresReport, BicycleError> {
    let dir = &request.out;
    if dir.as_os_str().is_empty() {
        return Err(BicycleError::Refused {
            path: String::new(),
            reason: "the directory name is empty; name one, for example --out figures".into(),
        });
    }
    let chosen: Vec<&FigureSpec> = if request.only.is_empty() {
        FIGURES.iter().collect()
    } else {
        request
            .only
            .iter()
            .map(|n| {
                figures::find(n).ok_or_else(|| BicycleError::Refused {
                    path: dir.display().to_string(),
                    reason: format!(
                        "there is no drawable figure `{n}` (they are: {})",
                        FIGURES.iter().map(|f| f.number).collect::<Vec<_>>().join(", ")
                    ),
                })
            })
            .collect::<Result<_, _>>()?
    };
    let mut names: Vec<String> = chosen.iter().flat_map(|f| f.files(request.format)).collect();
    names.push(INDEX.to_string());
    if let Some(file) = names.iter().find(|f| !figures::may_replace(dir, f, request.force)) {
        return Err(BicycleError::Refused {
            path: dir.join(file).display().to_string(),
            reason: "it exists and `bicycle figures` did not write it; choose another --out directory or add --force"
                .into(),
        });
    }
    let mut drawn = Vec::with_capacity(chosen.len());
    for (k, spec) in chosen.iter().enumerate() {
        progress.update("figures", k as u64, chosen.len() as u64);
        drawn.push(spec.draw()?);
    }
    progress.update("figures", chosen.len() as u64, chosen.len() as u64);
    Ok(FiguresReport {
        directory: dir.display().to_string(),
        files: names.iter().map(|f| dir.join(f).display().to_string()).collect(),
        out: dir.clone(),
        format: request.format,
        figures: drawn,
    })
}

impl Report for FiguresReport {
    fn command(&self) -> &'static str {
        "figures"
    }
    fn table(&self) -> Table {
        let mut t = Table::new(&["file"]);
        for f in &self.files {
            t.row(vec![f.as_str().into()]);
        }
        t
    }
    fn text(&self) -> Vec<Block> {
        self.files.iter().cloned().map(Block::Line).collect()
    }
}
