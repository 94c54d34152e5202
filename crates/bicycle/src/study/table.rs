//! A study's table on disk: CSV written row by row (so a run that stops leaves every finished row,
//! and a new run resumes after them), and Parquet written whole from the finished rows.

use super::Value;
use crate::report::number;
use std::io::{BufRead, Write};
use std::path::Path;
use std::sync::Arc;

/// The text of one CSV cell: numbers in their shortest exact form, text quoted where it must be.
fn csv_cell(v: &Value) -> String {
    match v {
        Value::Number(x) => number(*x),
        Value::Missing => String::new(),
        Value::Text(t) if t.contains([',', '"', '\n', '\r']) => format!("\"{}\"", t.replace('"', "\"\"")),
        Value::Text(t) => t.clone(),
    }
}

/// Appends rows to a CSV file.
pub struct CsvWriter {
    out: std::io::BufWriter<std::fs::File>,
}

impl CsvWriter {
    /// A new file with the header `columns`, or, with `resume`, the existing one (whose header
    /// must be `columns`) opened for appending: returns the writer and the rows it already holds.
    pub fn open(path: &Path, columns: &[String], resume: bool) -> std::io::Result<(CsvWriter, usize)> {
        let header = columns.iter().map(|c| csv_cell(&Value::Text(c.clone()))).collect::<Vec<_>>().join(",");
        if resume && path.exists() {
            let done = read_csv_rows(path, &header)?;
            let file = std::fs::OpenOptions::new().append(true).open(path)?;
            return Ok((CsvWriter { out: std::io::BufWriter::new(file) }, done));
        }
        let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
        writeln!(out, "{header}")?;
        Ok((CsvWriter { out }, 0))
    }

    /// Appends `rows` and flushes them to the file.
    pub fn append(&mut self, rows: &[Vec<Value>]) -> std::io::Result<()> {
        for row in rows {
            let cells: Vec<String> = row.iter().map(csv_cell).collect();
            writeln!(self.out, "{}", cells.join(","))?;
        }
        self.out.flush()
    }
}

/// How many complete rows the CSV file at `path` holds after its `header` (a study's earlier
/// run); a last line without its newline (a run stopped mid-write) is cut off.
pub fn read_csv_rows(path: &Path, header: &str) -> std::io::Result<usize> {
    let bytes = std::fs::read(path)?;
    let complete = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    if complete < bytes.len() {
        std::fs::OpenOptions::new().write(true).open(path)?.set_len(complete as u64)?;
    }
    let mut lines = bytes[..complete].lines();
    let first = lines.next().transpose()?.unwrap_or_default();
    if first != header {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "it holds another study's table (its header differs), so it cannot be resumed",
        ));
    }
    // A text cell never holds a newline here: errors are one sentence.
    Ok(lines.count())
}

/// A Parquet file written a row group at a time: `row` an int64, `set` and `error` strings, every
/// other column an optional double (a missing value a null).
pub struct ParquetWriter {
    writer: parquet::file::writer::SerializedFileWriter<std::fs::File>,
    columns: Vec<String>,
}

impl ParquetWriter {
    /// A new file at `path` with these columns.
    pub fn create(path: &Path, columns: &[String]) -> Result<ParquetWriter, String> {
        use parquet::basic::{LogicalType, Repetition, Type as Physical};
        use parquet::file::properties::WriterProperties;
        use parquet::schema::types::Type;
        let fields = columns
            .iter()
            .map(|name| {
                let builder = match name.as_str() {
                    "row" => Type::primitive_type_builder(name, Physical::INT64)
                        .with_repetition(Repetition::REQUIRED),
                    n if is_text(n) => Type::primitive_type_builder(name, Physical::BYTE_ARRAY)
                        .with_repetition(Repetition::OPTIONAL)
                        .with_logical_type(Some(LogicalType::String)),
                    _ => Type::primitive_type_builder(name, Physical::DOUBLE)
                        .with_repetition(Repetition::OPTIONAL),
                };
                builder.build().map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| e.to_string())?;
        let schema =
            Type::group_type_builder("study").with_fields(fields).build().map_err(|e| e.to_string())?;
        let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
        let props = Arc::new(WriterProperties::builder().build());
        let writer = parquet::file::writer::SerializedFileWriter::new(file, Arc::new(schema), props)
            .map_err(|e| e.to_string())?;
        Ok(ParquetWriter { writer, columns: columns.to_vec() })
    }

    /// Writes `rows` as one row group.
    pub fn append(&mut self, rows: &[Vec<Value>]) -> Result<(), String> {
        use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
        if rows.is_empty() {
            return Ok(());
        }
        let mut group = self.writer.next_row_group().map_err(|e| e.to_string())?;
        let mut index = 0;
        while let Some(mut column) = group.next_column().map_err(|e| e.to_string())? {
            let name = &self.columns[index];
            let cells = rows.iter().map(|r| &r[index]);
            let levels: Vec<i16> = cells.clone().map(|v| i16::from(!matches!(v, Value::Missing))).collect();
            let result = if name == "row" {
                let values: Vec<i64> =
                    cells.map(|v| if let Value::Number(x) = v { *x as i64 } else { 0 }).collect();
                column.typed::<Int64Type>().write_batch(&values, None, None)
            } else if is_text(name) {
                let values: Vec<ByteArray> = cells
                    .filter_map(|v| if let Value::Text(t) = v { Some(t.as_str().into()) } else { None })
                    .collect();
                column.typed::<ByteArrayType>().write_batch(&values, Some(&levels), None)
            } else {
                let values: Vec<f64> =
                    cells.filter_map(|v| if let Value::Number(x) = v { Some(*x) } else { None }).collect();
                column.typed::<DoubleType>().write_batch(&values, Some(&levels), None)
            };
            result.map_err(|e| e.to_string())?;
            column.close().map_err(|e| e.to_string())?;
            index += 1;
        }
        group.close().map_err(|e| e.to_string())?;
        Ok(())
    }

    /// Writes the footer.
    pub fn finish(self) -> Result<(), String> {
        self.writer.close().map(|_| ()).map_err(|e| e.to_string())
    }
}

/// The columns written as strings.
fn is_text(name: &str) -> bool {
    name == "set" || name == "error"
}

/// One line of a study's CSV back as cells (the inverse of the writer: a quoted cell is text, an
/// empty one missing, one that reads as a number a number, any other text).
pub fn parse_csv_row(line: &str) -> Vec<Value> {
    let value = |cell: String, quoted: bool| match cell.parse::<f64>() {
        _ if quoted => Value::Text(cell),
        _ if cell.is_empty() => Value::Missing,
        Ok(x) => Value::Number(x),
        Err(_) => Value::Text(cell),
    };
    let (mut cells, mut cell, mut quoted, mut inside) = (Vec::new(), String::new(), false, false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if inside && chars.peek() == Some(&'"') => {
                chars.next();
                cell.push('"');
            }
            '"' if inside => inside = false,
            '"' if cell.is_empty() && !quoted => (inside, quoted) = (true, true),
            ',' if !inside => {
                cells.push(value(std::mem::take(&mut cell), quoted));
                quoted = false;
            }
            c => cell.push(c),
        }
    }
    cells.push(value(cell, quoted));
    cells
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_cells_read_back_as_written() {
        let row = vec![
            Value::Number(3.0),
            Value::Text("rigid+jason".into()),
            Value::Missing,
            Value::Number(-0.1234567890123),
            Value::Text("a sentence, with \"quotes\"".into()),
            Value::Missing,
        ];
        let line = row.iter().map(csv_cell).collect::<Vec<_>>().join(",");
        assert_eq!(parse_csv_row(&line), row);
    }
}
