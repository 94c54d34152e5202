//! Errors: one sentence naming the file, the line and the measurement or angle at fault.

use thiserror::Error;

/// Anything that can go wrong reading measurements or a configuration, or building a body from them.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum YeadonError {
    /// A problem on one line of a file.
    #[error("{file} line {line}: {problem}")]
    AtLine {
        /// The file as the caller named it.
        file: String,
        /// One-based line number.
        line: usize,
        /// What is wrong there.
        problem: Problem,
    },
    /// A problem with a file (or an in-memory set of values) as a whole, e.g. something missing.
    #[error("{file}: {problem}")]
    InFile {
        /// The file as the caller named it.
        file: String,
        /// What is wrong with it.
        problem: Problem,
    },
    /// The file could not be read.
    #[error("cannot read {file}: {reason}")]
    Read {
        /// The file as the caller named it.
        file: String,
        /// The operating system's reason.
        reason: String,
    },
}

impl YeadonError {
    /// The error at `line` of `file`, or for the whole file when `line` is `None`.
    pub(crate) fn at(file: &str, line: Option<usize>, problem: Problem) -> YeadonError {
        match line {
            Some(line) => YeadonError::AtLine { file: file.to_string(), line, problem },
            None => YeadonError::InFile { file: file.to_string(), problem },
        }
    }
}

/// What is wrong, without saying where (see [`YeadonError`]).
#[derive(Clone, Debug, PartialEq, Error)]
pub enum Problem {
    /// A line that is neither `name: value` nor `name = value`.
    #[error("`{text}` is not of the form `name: value` or `name = value`")]
    NotAnAssignment {
        /// The line, trimmed.
        text: String,
    },
    /// A value that does not parse as a number.
    #[error("`{name}` is not a number, got `{text}`")]
    NotANumber {
        /// The name on the line.
        name: String,
        /// The value as written.
        text: String,
    },
    /// NaN or infinity.
    #[error("`{name}` must be a finite number, got `{text}`")]
    NotFinite {
        /// The name on the line.
        name: String,
        /// The value as written.
        text: String,
    },
    /// A name that is not one of the 95 measurements (nor `measurementconversionfactor`, `totalmass`).
    #[error("`{name}` is not a Yeadon measurement{hint}")]
    UnknownMeasurement {
        /// The unknown name.
        name: String,
        /// Empty, or ` (did you mean `x`?)`.
        hint: String,
    },
    /// A name that is not one of the 21 joint angles, current or pre-2014.
    #[error("`{name}` is not a Yeadon joint angle{hint}")]
    UnknownAngle {
        /// The unknown name.
        name: String,
        /// Empty, or ` (did you mean `x`?)`.
        hint: String,
    },
    /// The same quantity twice (possibly once under its old name).
    #[error("`{name}` is given a second time (first on line {first})")]
    Duplicate {
        /// The name on this line.
        name: String,
        /// Line of the first occurrence.
        first: usize,
    },
    /// The same quantity twice in an in-memory set (no lines to name).
    #[error("`{name}` is given twice")]
    GivenTwice {
        /// The name.
        name: String,
    },
    /// A length, perimeter, width, depth, conversion factor or mass that is zero or negative.
    #[error("`{name}` must be positive, got {value}")]
    NotPositive {
        /// The name.
        name: String,
        /// The value as given (before unit conversion).
        value: f64,
    },
    /// A measurement the model needs is absent.
    #[error("measurement `{name}` is missing ({count} of the 95 are missing)")]
    Missing {
        /// The first missing measurement, in the canonical order.
        name: String,
        /// How many are missing.
        count: usize,
    },
    /// A length not beyond the one before it, though both are measured from the same origin.
    #[error("`{name}` must be greater than `{previous}`, which it is measured beyond")]
    NotBeyond {
        /// The length.
        name: String,
        /// The shorter length it must exceed (or "its origin").
        previous: String,
    },
    /// The unit conversion factor is absent.
    #[error("`measurementconversionfactor` is missing (write 1 if the measurements are in metres, 0.01 for centimetres)")]
    MissingConversionFactor,
    /// A perimeter too short for its width: no stadium (nor any convex cross-section) has it.
    #[error("perimeter `{perimeter}` ({p} m) is not more than twice the width `{width}` ({w} m), so no stadium fits it")]
    ImpossibleStadium {
        /// The perimeter measurement.
        perimeter: String,
        /// The width (or depth) measurement.
        width: String,
        /// Perimeter in metres (after averaging, when symmetric).
        p: f64,
        /// Width in metres.
        w: f64,
    },
    /// A joint angle outside the range the model allows for it.
    #[error("`{name}` = {value} rad is outside its range [{low:.4}, {high:.4}] rad")]
    AngleOutOfRange {
        /// The current name of the angle.
        name: String,
        /// The value, in the current sense.
        value: f64,
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// A yeadon 0.8-0.95 (`name=value` file) angle that the current model cannot express.
    #[error("`{name}` = {value} has no equivalent in the current model: {reason}")]
    NoEquivalent {
        /// The old name.
        name: String,
        /// The value given.
        value: f64,
        /// Why not.
        reason: &'static str,
    },
    /// Two yeadon 0.8-0.95 angles of one joint that were composed in the other order then.
    #[error("`{name}` and `{other}` (line {other_line}) are both nonzero; yeadon 0.8-0.95 composed them in the opposite order, so the current model cannot express the pair exactly")]
    OldCompositionOrder {
        /// The old name on this line.
        name: String,
        /// The other old name.
        other: String,
        /// The other name's line.
        other_line: usize,
    },
}

/// ` (did you mean `x`?)` for the candidate closest to `name`, or an empty string if none is close:
/// equal ignoring ASCII case, or within one edit (two for names of six characters or more).
pub(crate) fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    let limit = if name.chars().count() >= 6 { 2 } else { 1 };
    let distance = |c: &str| if c.eq_ignore_ascii_case(name) { 0 } else { strsim::levenshtein(name, c) };
    candidates
        .into_iter()
        .map(|c| (distance(c), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_are_close_names_only() {
        assert_eq!(did_you_mean("ls3p", ["Ls3p", "Ls2p"]), " (did you mean `Ls3p`?)");
        assert_eq!(did_you_mean("somersalt", ["somersault", "tilt"]), " (did you mean `somersault`?)");
        assert_eq!(did_you_mean("xyz", ["Ls3p"]), "");
    }
}
