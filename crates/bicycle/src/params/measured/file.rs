//! BicycleParameters' raw measurement files (`RawData/<Bike>Measured.txt`), read as its
//! `io.load_parameter_text_file` reads them: one `Name = value` per line, `#` starting a comment; a
//! value is one number or several separated by commas, which are averaged. On a line with `+/-`
//! every item is `value+/-standard deviation` (spaces allowed), each a new independent variable,
//! and their mean stays correlated with them; a line without is exact.
//!
//! Stricter than Python, each with a sentence naming file and line: a name given twice (Python keeps
//! the last), a line mixing items with and without `+/-` (Python reads `4` there as `4+/-1`),
//! anything not a finite number, a negative uncertainty. Blank lines, which crash Python's parser,
//! are skipped.

use super::uncertain::Uncertain;
use crate::limits::clip;
use crate::params::error::{ParamError, Problem};
use crate::params::text::assignments;

/// One measured quantity: its name, value (averaged) and the line it is on.
#[derive(Clone, Debug)]
pub struct Measurement {
    /// The name, as written.
    pub name: String,
    /// The value, the mean of the line's items.
    pub value: Uncertain,
    /// One-based line.
    pub line: usize,
}

/// The contents of a raw measurement file, in file order.
#[derive(Clone, Debug)]
pub struct Measurements {
    /// The file as the user named it, for error messages.
    pub file: String,
    /// Every quantity in the file.
    pub entries: Vec<Measurement>,
}

impl Measurements {
    /// Parses a raw measurement file; `file` names it in error messages.
    pub fn parse(text: &str, file: &str) -> Result<Measurements, ParamError> {
        let at = |line, problem| ParamError::AtLine { file: clip(file), line, problem };
        let mut entries: Vec<Measurement> = Vec::new();
        for assignment in assignments(text) {
            let (line, name, value) = assignment.map_err(|(line, problem)| at(line, problem))?;
            if let Some(first) = entries.iter().find(|e| e.name == name) {
                return Err(at(line, Problem::Duplicate { name: name.to_string(), first: first.line }));
            }
            let uncertain = value.contains("+/-");
            let items = value
                .split(',')
                .map(|item| parse_item(name, item.trim(), uncertain))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|problem| at(line, problem))?;
            entries.push(Measurement { name: name.to_string(), value: Uncertain::mean(&items), line });
        }
        Ok(Measurements { file: file.to_string(), entries })
    }

    /// The quantity `name`, if the file has it.
    pub fn find(&self, name: &str) -> Option<&Measurement> {
        self.entries.iter().find(|e| e.name == name)
    }

    /// Whether the file has `name`.
    pub fn has(&self, name: &str) -> bool {
        self.find(name).is_some()
    }

    /// The value of `name`, or the error that the file lacks it.
    pub fn get(&self, name: &str) -> Result<&Uncertain, ParamError> {
        self.find(name).map(|e| &e.value).ok_or_else(|| ParamError::InFile {
            file: clip(&self.file),
            problem: Problem::MissingRequired { name: name.to_string() },
        })
    }

    /// The error `problem` at the line of `name` (or in the file, if it has no such line).
    pub fn error(&self, name: &str, problem: Problem) -> ParamError {
        match self.find(name) {
            Some(entry) => ParamError::AtLine { file: clip(&self.file), line: entry.line, problem },
            None => ParamError::InFile { file: clip(&self.file), problem },
        }
    }
}

/// The quantities of BicycleParameters' raw measurement form that are not numbered per orientation:
/// wheels, geometry (two routes), masses, the calibration rod, pendulum arms, gravity, the seating
/// measurements, the lateral-force point and the accelerometer location (`ds1`, `ds3`, unused).
pub const NAMES: [&str; 44] = [
    "dF", "dR", "nF", "nR", "w", "gamma", "f", "h1", "h2", "h3", "h4", "h5", "h6", "h7", "d", "d1", "d2",
    "d3", "d4", "d5", "d6", "l", "g", "mB", "mF", "mR", "mH", "mG", "mS", "mD", "mP", "lP", "dP", "lF", "lR",
    "lcs", "hbb", "lsp", "lst", "lamst", "whb", "LhbF", "LhbR", "xcl",
];

/// Whether `name` is a quantity of the raw measurement form: one of [`NAMES`], `zcl`, `ds1`, `ds3`,
/// or a numbered one: a hanging angle and pendulum arm `alpha<X><n>`, `a<X><n>` (frames `B`, `H`,
/// fork `S`, handlebar `G`), a period `Tc<X><n>`, `Tt<X><n>` (also the wheels `F`, `R`, flywheel
/// `D` and rod `P`).
pub fn is_known(name: &str) -> bool {
    let numbered = |prefix: &str, parts: &str| {
        name.strip_prefix(prefix).is_some_and(|rest| {
            let mut chars = rest.chars();
            chars.next().is_some_and(|c| parts.contains(c))
                && !chars.as_str().is_empty()
                && chars.as_str().chars().all(|c| c.is_ascii_digit())
        })
    };
    NAMES.contains(&name)
        || ["zcl", "ds1", "ds3"].contains(&name)
        || numbered("alpha", "BHSG")
        || numbered("a", "BHSG")
        || numbered("Tc", "BHSGFRDP")
        || numbered("Tt", "BHSGFRDP")
}

/// One comma-separated item of `name`'s value: `value+/-std` if `uncertain`, else a plain number.
fn parse_item(name: &str, item: &str, uncertain: bool) -> Result<Uncertain, Problem> {
    let number = |text: &str| -> Result<f64, Problem> {
        let text = text.trim();
        let value: f64 =
            text.parse().map_err(|_| Problem::NotANumber { name: name.to_string(), text: clip(item) })?;
        if !value.is_finite() {
            return Err(Problem::NotFinite { name: name.to_string(), text: clip(item) });
        }
        Ok(value)
    };
    if !uncertain {
        return number(item).map(Uncertain::exact);
    }
    let Some((value, std_dev)) = item.split_once("+/-") else {
        return Err(Problem::BadUncertainty {
            name: name.to_string(),
            text: String::new(),
            reason: "on a line with `+/-` every value needs its own uncertainty",
        });
    };
    let value = number(value)?;
    let bad = |reason| Problem::BadUncertainty { name: name.to_string(), text: clip(std_dev.trim()), reason };
    let std_dev: f64 = std_dev.trim().parse().map_err(|_| bad("it is not a number"))?;
    if !std_dev.is_finite() || std_dev < 0.0 {
        return Err(bad("a standard deviation must be a finite number, not negative"));
    }
    Ok(Uncertain::variable(value, std_dev))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_values_averages_and_comments() {
        let text = "# a comment\nnF = 10, 10, 10\ndR = 20.0+/-0.001, 21.0 +/- 0.002 # trailing\n\ng = 9.81 +/- 0.01\n";
        let m = Measurements::parse(text, "Bike.txt").unwrap();
        assert_eq!(m.get("nF").unwrap(), &Uncertain::exact(10.0));
        let d = m.get("dR").unwrap();
        assert_eq!(d.value(), 20.5);
        assert!((d.std_dev() - (1e-6f64 + 4e-6).sqrt() / 2.0).abs() < 1e-18);
        assert_eq!(m.find("g").unwrap().line, 5);
        assert_eq!(m.get("g").unwrap().std_dev(), 0.01);
    }

    #[test]
    fn bad_lines_are_named() {
        let err = |text: &str| Measurements::parse(text, "Bike.txt").unwrap_err().to_string();
        assert_eq!(err("mB = 1+/-0.1\nmF 2\n"), "Bike.txt line 2: `mF 2` is not of the form `Name = value`");
        assert_eq!(err("mB = 1+/-0.1\nmF = 2x+/-0.1\n"), "Bike.txt line 2: `mF = 2x+/-0.1` is not a number");
        assert_eq!(
            err("mF = 2+/-abc\n"),
            "Bike.txt line 1: the uncertainty of `mF` (`+/-abc`) is not valid: it is not a number"
        );
        assert_eq!(
            err("mF = 2, 3+/-0.1\n"),
            "Bike.txt line 1: the uncertainty of `mF` (`+/-`) is not valid: on a line with `+/-` every \
             value needs its own uncertainty"
        );
        assert_eq!(err("mF = 2\nmF = 3\n"), "Bike.txt line 2: `mF` is given a second time (first on line 1)");
        assert_eq!(err("mF = inf\n"), "Bike.txt line 1: `mF = inf` is not a finite number");
        let m = Measurements::parse("mF = 2\n", "Bike.txt").unwrap();
        assert_eq!(m.get("mR").unwrap_err().to_string(), "Bike.txt: required parameter `mR` is missing");
    }
}
