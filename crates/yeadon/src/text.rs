//! The line format shared by measurement and configuration files: `name: value` (yeadon since 2013,
//! BicycleParameters since 2014) or `name = value` (yeadon 0.8-0.95, 2011-2012), `#` comments, blank
//! lines, and an optional UTF-8 byte-order mark.

use crate::error::{Problem, YeadonError};

/// How a line separates its name from its value; for configurations it tells which yeadon version
/// the file was written for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Separator {
    /// `name: value`, the YAML form read by yeadon 1.0 and later.
    Colon,
    /// `name = value`, the form read by yeadon 0.8-0.95.
    Equals,
}

/// One `name: value` line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Assignment<'a> {
    /// The name, trimmed.
    pub name: &'a str,
    /// The value.
    pub value: f64,
    /// One-based line number.
    pub line: usize,
    /// The separator used.
    pub separator: Separator,
}

/// The assignments of `text` in file order; `file` names it in errors. The first error stops reading.
pub(crate) fn assignments<'a>(text: &'a str, file: &str) -> Result<Vec<Assignment<'a>>, YeadonError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut out = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let at = |problem| YeadonError::at(file, Some(line), problem);
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let not_assignment = || at(Problem::NotAnAssignment { text: content.to_string() });
        let split = content.find([':', '=']).ok_or_else(not_assignment)?;
        let separator = if content.as_bytes()[split] == b':' { Separator::Colon } else { Separator::Equals };
        let name = content[..split].trim();
        let value_text = content[split + 1..].trim();
        if name.is_empty() || name.contains(char::is_whitespace) {
            return Err(not_assignment());
        }
        let value: f64 = value_text
            .parse()
            .map_err(|_| at(Problem::NotANumber { name: name.to_string(), text: value_text.to_string() }))?;
        if !value.is_finite() {
            return Err(at(Problem::NotFinite { name: name.to_string(), text: value_text.to_string() }));
        }
        out.push(Assignment { name, value, line, separator });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(text: &str, expected: &[(&str, f64, usize, Separator)]) {
        let got = assignments(text, "f.txt").unwrap();
        let got: Vec<_> = got.iter().map(|a| (a.name, a.value, a.line, a.separator)).collect();
        assert_eq!(got, expected);
    }

    fn check_error(text: &str, message: &str) {
        assert_eq!(assignments(text, "f.txt").unwrap_err().to_string(), message);
    }

    #[test]
    fn both_forms_comments_blank_lines_and_bom() {
        check(
            "\u{feff}# header\n\nLs1L: 17.6\nmeasurementconversionfactor :  .01\nLs2L=27.7 # old form\n",
            &[
                ("Ls1L", 17.6, 3, Separator::Colon),
                ("measurementconversionfactor", 0.01, 4, Separator::Colon),
                ("Ls2L", 27.7, 5, Separator::Equals),
            ],
        );
    }

    #[test]
    fn lines_that_are_not_assignments() {
        check_error(
            "Ls1L 17.6\n",
            "f.txt line 1: `Ls1L 17.6` is not of the form `name: value` or `name = value`",
        );
        check_error("\n: 3\n", "f.txt line 2: `: 3` is not of the form `name: value` or `name = value`");
        check_error("Ls1L: abc\n", "f.txt line 1: `Ls1L` is not a number, got `abc`");
        check_error("Ls1L: inf\n", "f.txt line 1: `Ls1L` must be a finite number, got `inf`");
    }
}
