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

use crate::error::BicycleError;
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

/// A number in its shortest form that reads back to the same double: plain decimals from 1e-5 to
/// 1e16 (`0.3`, `-12.5`, `0`), exponent form outside (`1e200`, `2.5e-8`).
pub fn number(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if (1e-5..1e16).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Draw `report` in `format`: the whole output, ending in a newline.
pub fn render<R: Report>(report: &R, format: Format) -> Result<String, BicycleError> {
    check(report)?;
    match format {
        Format::Json => {
            let mut s = serde_json::to_string_pretty(report).map_err(|e| BicycleError::NotFiniteResult {
                command: report.command(),
                quantity: format!("the report ({e})"),
            })?;
            s.push('\n');
            Ok(s)
        }
        Format::Csv => csv(report.command(), &report.table()),
        Format::Text => {
            let mut out = String::new();
            for block in report.text() {
                match block {
                    Block::Note(n) => {
                        let _ = writeln!(out, "# {n}");
                    }
                    Block::Line(l) => {
                        let _ = writeln!(out, "{l}");
                    }
                    Block::Table(t) => out.push_str(&text_table(report.command(), &t)?),
                }
            }
            Ok(out)
        }
    }
}

/// A cell as text; a number that is not finite is an error naming its column and row.
fn cell_text(
    command: &'static str,
    table: &Table,
    row: usize,
    column: usize,
) -> Result<String, BicycleError> {
    match &table.rows[row][column] {
        Cell::Text(s) => Ok(s.clone()),
        Cell::None => Ok("none".to_string()),
        Cell::Number(x) if x.is_finite() => Ok(number(*x)),
        Cell::Number(_) => {
            let first = match table.rows[row].first() {
                Some(Cell::Text(s)) => s.clone(),
                Some(Cell::Number(x)) if x.is_finite() => number(*x),
                _ => format!("{}", row + 1),
            };
            let name = table.header.get(column).map_or("a column", String::as_str);
            let first_name = table.header.first().map_or("row", String::as_str);
            Err(BicycleError::NotFiniteResult {
                command,
                quantity: format!("`{name}` at {first_name} {first}"),
            })
        }
    }
}

fn cells(command: &'static str, table: &Table) -> Result<Vec<Vec<String>>, BicycleError> {
    let mut rows = vec![table.header.clone()];
    for r in 0..table.rows.len() {
        rows.push(
            (0..table.rows[r].len()).map(|c| cell_text(command, table, r, c)).collect::<Result<_, _>>()?,
        );
    }
    Ok(rows)
}

/// A table as aligned text, under its title.
pub fn text_table(command: &'static str, table: &Table) -> Result<String, BicycleError> {
    let rows = cells(command, table)?;
    let n = table.header.len();
    let mut width = vec![0; n];
    for r in &rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let mut out = String::new();
    if let Some(title) = &table.title {
        let _ = writeln!(out, "{title}");
    }
    for r in &rows {
        let cells: Vec<String> = r.iter().zip(&width).map(|(c, w)| format!("{c:<w$}")).collect();
        let _ = writeln!(out, "{}", cells.join("  ").trim_end());
    }
    Ok(out)
}

/// A table as CSV (RFC 4180): one header line, one line per row, fields holding a comma, a quote
/// or a line break quoted with quotes doubled.
pub fn csv(command: &'static str, table: &Table) -> Result<String, BicycleError> {
    let mut out = String::new();
    for r in cells(command, table)? {
        let fields: Vec<String> = r.iter().map(|c| csv_field(c)).collect();
        let _ = writeln!(out, "{}", fields.join(","));
    }
    Ok(out)
}

fn csv_field(cell: &str) -> String {
    if cell.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", cell.replace('"', "\"\""))
    } else {
        cell.to_string()
    }
}

/// Refuse a report whose serialised form holds a number that is not finite.
pub fn check<R: Report>(report: &R) -> Result<(), BicycleError> {
    let mut checker = Checker { path: Vec::new() };
    match report.serialize(&mut checker) {
        Ok(()) => Ok(()),
        Err(Found(path)) => Err(BicycleError::NotFiniteResult {
            command: report.command(),
            quantity: report
                .describe(&path)
                .unwrap_or_else(|| format!("the number at `{}`", path_text(&path))),
        }),
    }
}

/// The path of the first number that is not finite (or of a value that would not serialise).
#[derive(Debug)]
struct Found(Vec<Key>);

impl std::fmt::Display for Found {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "not finite at {}", path_text(&self.0))
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<T: std::fmt::Display>(_: T) -> Self {
        Found(Vec::new())
    }
}

/// A serializer that writes nothing: it walks a value, keeping the path, and stops at the first
/// float that is not finite.
struct Checker {
    path: Vec<Key>,
}

impl Checker {
    fn float(&mut self, x: f64) -> Result<(), Found> {
        if x.is_finite() {
            Ok(())
        } else {
            Err(Found(self.path.clone()))
        }
    }

    fn at<T: Serialize + ?Sized>(&mut self, key: Key, value: &T) -> Result<(), Found> {
        self.path.push(key);
        value.serialize(&mut *self)?;
        self.path.pop();
        Ok(())
    }
}

/// A sequence, tuple, map or struct being walked.
struct Compound<'a> {
    checker: &'a mut Checker,
    index: usize,
    key: Option<String>,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let key = Key::Index(self.index);
        self.index += 1;
        self.checker.at(key, value)
    }
}

impl<'a> ser::Serializer for &'a mut Checker {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    fn serialize_bool(self, _: bool) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_f32(self, x: f32) -> Result<(), Found> {
        self.float(x.into())
    }
    fn serialize_f64(self, x: f64) -> Result<(), Found> {
        self.float(x)
    }
    fn serialize_char(self, _: char) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_none(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.at(Key::Field(variant), value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, Found> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Found> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Found> {
        Ok(Compound { checker: self, index: 0, key: None })
    }
}

impl ser::SerializeSeq for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeTuple for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeTupleStruct for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeTupleVariant for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Found> {
        self.key = Some(match serde_json::to_value(key) {
            Ok(serde_json::Value::String(s)) => s,
            Ok(other) => other.to_string(),
            Err(_) => "?".to_string(),
        });
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let key = self.key.take().unwrap_or_default();
        self.checker.at(Key::Name(key), value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeStruct for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), Found> {
        self.checker.at(Key::Field(key), value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), Found> {
        self.checker.at(Key::Field(key), value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

/// Named values serialised as a JSON object in their order (`{"q4": 0.1, "q7": 0.05}`).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Named<T>(pub Vec<(String, T)>);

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
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Example {
        speeds: Vec<f64>,
        weave: Option<f64>,
        udot: Named<f64>,
    }

    impl Report for Example {
        fn command(&self) -> &'static str {
            "example"
        }
        fn table(&self) -> Table {
            let mut t = Table::new(&["speed", "weave"]);
            for &v in &self.speeds {
                t.row(vec![v.into(), self.weave.into()]);
            }
            t
        }
        fn describe(&self, path: &[Key]) -> Option<String> {
            match path {
                [Key::Field("speeds"), Key::Index(k)] => Some(format!("speed {}", k + 1)),
                _ => None,
            }
        }
    }

    fn example(speeds: Vec<f64>, udot: f64) -> Example {
        Example { speeds, weave: None, udot: Named(vec![("u4".into(), udot)]) }
    }

    #[test]
    fn numbers_print_in_their_shortest_exact_form() {
        let cases = [
            (0.3, "0.3"),
            (0.1 + 0.2, "0.30000000000000004"),
            (1.0, "1"),
            (-0.0, "0"),
            (1e200, "1e200"),
            (2.5e-8, "2.5e-8"),
            (123456.75, "123456.75"),
            (1e16, "1e16"),
        ];
        for (x, text) in cases {
            assert_eq!(number(x), text);
            assert_eq!(number(x).parse::<f64>().unwrap(), x, "{text} reads back");
        }
    }

    #[test]
    fn a_report_with_a_non_finite_number_is_an_error_in_every_format() {
        for format in [Format::Text, Format::Csv, Format::Json] {
            let err = render(&example(vec![1.0, f64::NAN], 0.0), format).unwrap_err().to_string();
            assert_eq!(err, "example: speed 2 is not finite");
            let err = render(&example(vec![1.0], f64::INFINITY), format).unwrap_err().to_string();
            assert_eq!(err, "example: the number at `udot.u4` is not finite");
        }
    }

    #[test]
    fn none_is_not_a_number_and_prints_as_null_or_none() {
        let report = example(vec![0.3], 1.5);
        let json = render(&report, Format::Json).unwrap();
        assert!(json.contains("\"weave\": null") && json.contains("\"u4\": 1.5"), "{json}");
        assert_eq!(render(&report, Format::Csv).unwrap(), "speed,weave\n0.3,none\n");
        assert_eq!(render(&report, Format::Text).unwrap(), "speed  weave\n0.3    none\n");
    }

    #[test]
    fn csv_quotes_fields_that_need_it() {
        let mut t = Table::new(&["name", "doc"]);
        t.row(vec!["q4".into(), "roll, the \"lean\"".into()]);
        assert_eq!(csv("t", &t).unwrap(), "name,doc\nq4,\"roll, the \"\"lean\"\"\"\n");
    }

    #[test]
    fn a_non_finite_cell_names_its_column_and_row() {
        let mut t = Table::new(&["speed", "re1"]);
        t.row(vec![2.0.into(), f64::NAN.into()]);
        assert_eq!(csv("eig", &t).unwrap_err().to_string(), "eig: `re1` at speed 2 is not finite");
    }
}
