//! Where reports go: standard output (a closed pipe ends the program quietly), their charts and
//! figures to the files named (written by the library's `files`), warnings to standard error, and
//! a progress bar on standard error for commands that run longer than a second.

use anyhow::Result;
use bicycle::commands::FiguresReport;
use bicycle::files;
use bicycle::plots::Plot;
use bicycle::progress::Progress;
use bicycle::report::{render, Format, Report};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Write `text` to standard output. A closed pipe (`bicycle eig ... | head`) ends the program
/// quietly instead of panicking.
pub fn write(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => anyhow::bail!("cannot write the output: {e}"),
    }
}

/// Print a report in `format`, its warnings to standard error.
pub fn emit<R: Report>(report: &R, format: Format) -> Result<()> {
    let text = render(report, format)?;
    for w in report.warnings() {
        eprintln!("warning: {w}");
    }
    write(&text)
}

/// Draw `report` into `file` when one is given (`--plot`), then print it as [`emit`] does.
pub fn emit_plotted<R: Report + Plot>(report: &R, file: Option<&Path>, format: Format) -> Result<()> {
    if let Some(file) = file {
        files::write_chart(&report.chart(), file)?;
    }
    emit(report, format)
}

/// Write the figures `report` drew, then list their files.
pub fn emit_figures(report: &FiguresReport) -> Result<()> {
    files::write_figures(report)?;
    emit(report, Format::Text)
}

/// How long a command runs before it shows a progress bar.
const QUIET: Duration = Duration::from_secs(1);

/// A progress bar on standard error, shown only when standard error is a terminal and the command
/// has run for a second.
pub struct Bar {
    start: Instant,
    terminal: bool,
    bar: Mutex<Option<(String, ProgressBar)>>,
}

impl Bar {
    /// A bar that has not been shown.
    pub fn new() -> Bar {
        Bar { start: Instant::now(), terminal: std::io::stderr().is_terminal(), bar: Mutex::new(None) }
    }

    /// Clear the bar, if it was shown.
    pub fn finish(&self) {
        if let Some((_, bar)) = self.bar.lock().unwrap_or_else(|e| e.into_inner()).take() {
            bar.finish_and_clear();
        }
    }
}

impl Progress for Bar {
    fn update(&self, task: &str, done: u64, total: u64) {
        if !self.terminal || self.start.elapsed() < QUIET {
            return;
        }
        let mut slot = self.bar.lock().unwrap_or_else(|e| e.into_inner());
        if slot.as_ref().is_some_and(|(t, _)| t != task) {
            if let Some((_, bar)) = slot.take() {
                bar.finish_and_clear();
            }
        }
        let (_, bar) = slot.get_or_insert_with(|| {
            let bar = ProgressBar::new(total);
            let style = ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} ({eta} left)")
                .expect("a valid template")
                .progress_chars("=> ");
            bar.set_style(style);
            bar.set_message(task.to_string());
            (task.to_string(), bar)
        });
        bar.set_length(total);
        bar.set_position(done);
    }
}
