//! Running a study into a file, in chunks, so a run that stops loses at most the chunk in flight
//! and `resume` carries on after the last row written.

use super::table::{parse_csv_row, CsvWriter, ParquetWriter};
use super::{Study, Value};
use crate::error::BicycleError;
use crate::progress::Progress;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Rows computed between two writes to the file.
const CHUNK: usize = 4096;

/// What a run did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StudyRun {
    /// The table's file.
    pub out: String,
    /// The study's rows.
    pub rows: usize,
    /// Rows found already written (a resumed run).
    pub resumed: usize,
    /// Rows whose set failed (their `error` column says why).
    pub failed: usize,
    /// The table's columns.
    pub columns: Vec<String>,
}

/// Runs `study` into `out` (`.csv`, or `.parquet` with a CSV of the finished rows beside it,
/// `<out>.partial.csv`, to resume from, removed when done); with `resume`, after the rows already
/// there. The next chunk is computed while the last is written.
pub fn run(
    study: &Study,
    out: &Path,
    resume: bool,
    progress: &dyn Progress,
) -> Result<StudyRun, BicycleError> {
    let io = |path: &Path, e: &dyn std::fmt::Display| BicycleError::Io {
        path: crate::limits::clip(&path.display().to_string()),
        reason: e.to_string(),
    };
    let parquet = match out.extension().and_then(|e| e.to_str()) {
        Some("csv") => false,
        Some("parquet") => true,
        _ => return Err(io(out, &"a study's table is written as .csv or .parquet")),
    };
    let csv: PathBuf = if parquet { partial(out) } else { out.to_path_buf() };
    let (mut writer, resumed) = CsvWriter::open(&csv, study.columns(), resume).map_err(|e| io(&csv, &e))?;
    if resumed > study.len() {
        return Err(io(&csv, &format!("it holds {resumed} rows, more than the study's {}", study.len())));
    }
    let failed_in =
        |rows: &[Vec<Value>]| rows.iter().filter(|r| !matches!(r.last(), Some(Value::Missing))).count();
    let mut failed = 0;
    let mut table = if parquet {
        Some(ParquetWriter::create(out, study.columns()).map_err(|e| io(out, &e))?)
    } else {
        None
    };
    if resumed > 0 {
        // The rows an earlier run wrote: their failures, and for Parquet the rows themselves.
        let text = std::fs::read_to_string(&csv).map_err(|e| io(&csv, &e))?;
        let lines: Vec<&str> = text.lines().skip(1).collect();
        for chunk in lines.chunks(CHUNK) {
            let rows: Vec<Vec<Value>> = chunk.iter().map(|l| parse_csv_row(l)).collect();
            failed += failed_in(&rows);
            if let Some(t) = table.as_mut() {
                t.append(&rows).map_err(|e| io(out, &e))?;
            }
        }
    }
    let starts: Vec<usize> = (resumed..study.len()).step_by(CHUNK).collect();
    std::thread::scope(|scope| -> Result<(), BicycleError> {
        let (send, receive) = std::sync::mpsc::sync_channel::<Vec<Vec<Value>>>(1);
        scope.spawn(move || {
            for &start in &starts {
                let end = (start + CHUNK).min(study.len());
                let rows = study.rows(start..end, &Offset { inner: progress, start, total: study.len() });
                if send.send(rows).is_err() {
                    break;
                }
            }
        });
        for rows in receive {
            writer.append(&rows).map_err(|e| io(&csv, &e))?;
            failed += failed_in(&rows);
            if let Some(t) = table.as_mut() {
                t.append(&rows).map_err(|e| io(out, &e))?;
            }
        }
        Ok(())
    })?;
    drop(writer);
    if let Some(t) = table {
        t.finish().map_err(|e| io(out, &e))?;
        std::fs::remove_file(&csv).map_err(|e| io(&csv, &e))?;
    }
    Ok(StudyRun {
        out: out.display().to_string(),
        rows: study.len(),
        resumed,
        failed,
        columns: study.columns().to_vec(),
    })
}

/// The CSV of a Parquet run's finished rows.
fn partial(out: &Path) -> PathBuf {
    let mut name = out.as_os_str().to_owned();
    name.push(".partial.csv");
    PathBuf::from(name)
}

/// A chunk's progress as the whole run's.
struct Offset<'a> {
    inner: &'a dyn Progress,
    start: usize,
    total: usize,
}

impl Progress for Offset<'_> {
    fn update(&self, task: &str, done: u64, _: u64) {
        self.inner.update(task, self.start as u64 + done, self.total as u64);
    }
}

impl crate::report::Report for StudyRun {
    fn command(&self) -> &'static str {
        "study"
    }

    fn table(&self) -> crate::report::Table {
        let mut t = crate::report::Table::new(&["study", "value"]);
        t.row(vec!["file".into(), self.out.as_str().into()]);
        t.row(vec!["rows".into(), crate::report::Cell::Number(self.rows as f64)]);
        t.row(vec!["resumed after".into(), crate::report::Cell::Number(self.resumed as f64)]);
        t.row(vec!["failed".into(), crate::report::Cell::Number(self.failed as f64)]);
        t.row(vec!["columns".into(), self.columns.join(" ").into()]);
        t
    }
}
