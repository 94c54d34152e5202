//! Reports and their renderers: every command returns a typed, serialisable [`Report`], and one
//! renderer per [`Format`] draws any of them (JSON from its serialised form, text and CSV from its
//! tables).
//!
//! The renderers never print a number that is not finite: [`render`] first walks the report's
//! serialised form and refuses one holding a NaN or an infinity with an error naming the number
//! (the report says in words what a place holds), and a table cell that is not finite is refused
//! too. `None` (a critical speed that does not exist) is not a number and prints as `null` in JSON
//! and `none` in tables. Numbers print in their shortest form that reads back to the same double
//! (`0.3`, `1e200`), with every digit that matters.

mod finite;
mod render;

pub use finite::check;
pub use render::{csv, render, text_table};

use serde::ser::{self, Serialize};
use std::fmt::Write;

/// An output format of the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Format {
    /// Aligned text tables with `#` comment lines.
    #[default]
    Text,
    /// One comma-separated table (RFC 4180).
    Csv,
    /// One JSON object.
    Json,
}

/// One cell of a table.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// Text, shown as it is.
    Text(String),
    /// A number, shown in its shortest exact form.
    Number(f64),
    /// A number with its standard deviation: `x +- s` in text, and in CSV the column's value with
    /// the deviation in a column of its own beside it (`value`, `value_std`).
    Uncertain(f64, f64),
    /// No value (`none`).
    None,
}

impl From<&str> for Cell {
    fn from(s: &str) -> Cell {
        Cell::Text(s.to_string())
    }
}

impl From<String> for Cell {
    fn from(s: String) -> Cell {
        Cell::Text(s)
    }
}

impl From<f64> for Cell {
    fn from(x: f64) -> Cell {
        Cell::Number(x)
    }
}

impl From<Option<f64>> for Cell {
    fn from(x: Option<f64>) -> Cell {
        x.map_or(Cell::None, Cell::Number)
    }
}

/// A table: column titles and rows of cells.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Table {
    /// A line above the table in text (`A:`), not in CSV.
    pub title: Option<String>,
    /// Column titles.
    pub header: Vec<String>,
    /// The rows, each as long as the header.
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    /// An empty table with these column titles.
    pub fn new<S: AsRef<str>>(header: &[S]) -> Table {
        Table {
            title: None,
            header: header.iter().map(|s| s.as_ref().to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Append a row.
    pub fn row(&mut self, row: Vec<Cell>) {
        self.rows.push(row);
    }
}

/// A piece of a text report.
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    /// A comment line (`# ...`).
    Note(String),
    /// A line of text as it is.
    Line(String),
    /// A table.
    Table(Table),
}

/// One step of the path to a value in a report's serialised form.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Key {
    /// A field of a struct.
    Field(&'static str),
    /// A key of a map (a variable's name).
    Name(String),
    /// An index into a list.
    Index(usize),
}

/// A path as text: `eigenvalues[5][2][0]`, `udot.u4`.
pub fn path_text(path: &[Key]) -> String {
    let mut s = String::new();
    for k in path {
        match k {
            Key::Field(f) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(f);
            }
            Key::Name(n) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(n);
            }
            Key::Index(i) => {
                let _ = write!(s, "[{i}]");
            }
        }
    }
    s
}

/// What a command returns: serialisable (its JSON form), with tables for text and CSV.
pub trait Report: Serialize {
    /// The command that made it (`eig`), for messages.
    fn command(&self) -> &'static str;

    /// The report as one table: the CSV output, and the text output after the notes.
    fn table(&self) -> Table;

    /// Comment lines shown above the table in text.
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }

    /// The text output: the notes, then the table (a report with several tables overrides this).
    fn text(&self) -> Vec<Block> {
        let mut blocks: Vec<Block> = self.notes().into_iter().map(Block::Note).collect();
        blocks.push(Block::Table(self.table()));
        blocks
    }

    /// What the number at `path` in the serialised report is, in words (`the eigenvalue of mode 3
    /// at speed 1e200 m/s`); `None` names it by its path.
    fn describe(&self, path: &[Key]) -> Option<String> {
        let _ = path;
        None
    }

    /// Warnings for standard error (a rider outside the measured range), not part of the output.
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
}

pub use crate::number::number;

/// Named values serialised as a JSON object in their order (`{"q4": 0.1, "q7": 0.05}`).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Named<T>(pub Vec<(String, T)>);

impl<T> Named<T> {
    /// Whether it has no values (a field left out of JSON then: `skip_serializing_if`).
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl<T: Serialize> Serialize for Named<T> {
    fn serialize<S: ser::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use ser::SerializeMap;
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

#[cfg(test)]
mod tests;
