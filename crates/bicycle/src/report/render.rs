//! The renderers: a report as text (its notes, lines and aligned tables), as CSV (its table, RFC
//! 4180) or as JSON (its serialised form), once `finite` has found no number that is not finite.

use super::{check, number, Block, Cell, Format, Report, Table};
use crate::error::BicycleError;
use std::fmt::Write;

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
        Cell::Uncertain(x, s) if x.is_finite() && s.is_finite() => {
            Ok(format!("{} +- {}", number(*x), number(*s)))
        }
        Cell::Number(_) | Cell::Uncertain(..) => {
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
    for r in cells(command, &split_uncertain(table))? {
        let fields: Vec<String> = r.iter().map(|c| csv_field(c)).collect();
        let _ = writeln!(out, "{}", fields.join(","));
    }
    Ok(out)
}

/// `table` with each column that holds a number with its deviation split in two: the value, and
/// the deviation in a column `<title>_std` beside it (empty where a row has no deviation).
fn split_uncertain(table: &Table) -> Table {
    let uncertain = |c: usize| table.rows.iter().any(|r| matches!(r.get(c), Some(Cell::Uncertain(..))));
    let mut split =
        Table { title: table.title.clone(), header: Vec::new(), rows: vec![Vec::new(); table.rows.len()] };
    for (c, title) in table.header.iter().enumerate() {
        split.header.push(title.clone());
        let two = uncertain(c);
        if two {
            split.header.push(format!("{title}_std"));
        }
        for (row, out) in table.rows.iter().zip(&mut split.rows) {
            match (&row[c], two) {
                (Cell::Uncertain(x, s), _) => out.extend([Cell::Number(*x), Cell::Number(*s)]),
                (cell, true) => out.extend([cell.clone(), Cell::Text(String::new())]),
                (cell, false) => out.push(cell.clone()),
            }
        }
    }
    split
}

fn csv_field(cell: &str) -> String {
    if cell.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", cell.replace('"', "\"\""))
    } else {
        cell.to_string()
    }
}
