//! Output formats: aligned text tables, CSV and JSON, all deterministic.

use serde_json::Value;
use std::io::Write;

/// Print one line to standard output. A closed pipe (`bicycle eig ... | head`) ends the program
/// quietly instead of panicking.
pub fn line(text: &str) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = writeln!(out, "{text}") {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write the output: {e}");
        std::process::exit(1);
    }
}

/// A table of strings printed aligned (text) or comma-separated (CSV).
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these column titles.
    pub fn new(header: &[&str]) -> Table {
        Table::owned(header.iter().map(|s| s.to_string()).collect())
    }

    /// A table with owned column titles.
    pub fn owned(header: Vec<String>) -> Table {
        Table { header, rows: Vec::new() }
    }

    /// Append a row.
    pub fn row(&mut self, row: Vec<String>) {
        self.rows.push(row);
    }

    /// Print to standard output.
    pub fn print(&self, csv: bool) {
        if csv {
            for r in std::iter::once(&self.header).chain(&self.rows) {
                line(&r.iter().map(|c| csv_field(c)).collect::<Vec<_>>().join(","));
            }
            return;
        }
        let n = self.header.len();
        let mut width = vec![0; n];
        for r in std::iter::once(&self.header).chain(&self.rows) {
            for (w, c) in width.iter_mut().zip(r) {
                *w = (*w).max(c.chars().count());
            }
        }
        for r in std::iter::once(&self.header).chain(&self.rows) {
            let cells: Vec<String> = r.iter().zip(&width).map(|(c, w)| format!("{c:<w$}")).collect();
            line(cells.join("  ").trim_end());
        }
    }
}

/// Print one JSON value, pretty, with a trailing newline.
pub fn print_json(v: &Value) {
    line(&serde_json::to_string_pretty(v).expect("JSON values always serialise"));
}

/// A CSV field (RFC 4180): quoted, with quotes doubled, when it holds a comma, a quote or a line break.
fn csv_field(cell: &str) -> std::borrow::Cow<'_, str> {
    if cell.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", cell.replace('"', "\"\"")).into()
    } else {
        cell.into()
    }
}
