//! Parameter sets as TOML in Moore form: top-level numbers are parameters (in file order), the optional
//! strings `name` and `source` say what the set is and where its numbers come from.
//!
//! ```toml
//! name = "benchmark"
//! source = "Meijaard et al. 2007"
//! rf = 0.35
//! k9 = 128
//! ```

use std::fmt::{self, Write as _};

use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use toml::{Spanned, Value};

use super::error::{ParamError, Problem};
use super::set::ParameterSet;

/// The physical rule a Whipple parameter in Moore form must satisfy, if any: `Some((must_be_positive,
/// rule))`, where a `false` flag means non-negative.
fn moore_rule(name: &str) -> Option<(bool, &'static str)> {
    match name {
        "mc" | "md" | "me" | "mf" => Some((true, "a mass must be positive")),
        "rf" | "rr" => Some((true, "a wheel radius must be positive")),
        "ic11" | "ic22" | "ic33" | "id11" | "id22" | "ie11" | "ie22" | "ie33" | "if11" | "if22" => {
            Some((false, "a moment of inertia must not be negative"))
        }
        _ => None,
    }
}

/// The top-level entries of a TOML document in file order, each with its span.
struct Entries(Vec<(Spanned<String>, Spanned<Value>)>);

impl<'de> Deserialize<'de> for Entries {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct EntriesVisitor;
        impl<'de> Visitor<'de> for EntriesVisitor {
            type Value = Entries;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table of parameters")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Entries, A::Error> {
                let mut entries = Vec::new();
                while let Some(entry) = map.next_entry()? {
                    entries.push(entry);
                }
                Ok(Entries(entries))
            }
        }
        deserializer.deserialize_map(EntriesVisitor)
    }
}

/// One-based line of byte offset `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Parses a Moore-form TOML parameter set. `file` names the file in error messages and, when the file
/// gives no `name` or `source`, supplies them (its stem, and "file `file`").
pub fn parse_moore_toml(text: &str, file: &str) -> Result<ParameterSet, ParamError> {
    let entries = toml::from_str::<Entries>(text).map_err(|e| {
        let message = e.message().trim().replace('\n', "; ");
        let problem = Problem::Toml { message };
        match e.span() {
            Some(span) => {
                ParamError::AtLine { file: file.to_string(), line: line_of(text, span.start), problem }
            }
            None => ParamError::InFile { file: file.to_string(), problem },
        }
    })?;

    let stem = std::path::Path::new(file).file_stem().map(|s| s.to_string_lossy().into_owned());
    let mut set = ParameterSet::new(stem.unwrap_or_else(|| file.to_string()), format!("file {file}"));
    for (key, value) in entries.0 {
        let line = line_of(text, key.span().start);
        let at = |problem| ParamError::AtLine { file: file.to_string(), line, problem };
        let key = key.into_inner();
        let value = value.into_inner();
        let wrong_type =
            |expected| Problem::WrongType { key: key.clone(), found: value.type_str(), expected };
        match key.as_str() {
            "name" | "source" => {
                let Value::String(text) = &value else {
                    return Err(at(wrong_type("`name` and `source` must be strings")));
                };
                if key == "name" {
                    set.name = text.clone();
                } else {
                    set.source = text.clone();
                }
            }
            _ => {
                let number = match value {
                    Value::Float(x) => x,
                    Value::Integer(i) => i as f64,
                    _ => return Err(at(wrong_type("a parameter must be a number"))),
                };
                if !number.is_finite() {
                    return Err(at(Problem::NotFinite { name: key, text: toml_float(number) }));
                }
                if let Some((positive, rule)) = moore_rule(&key) {
                    if number < 0.0 || (positive && number == 0.0) {
                        return Err(at(Problem::Unphysical { name: key, value: number, rule }));
                    }
                }
                set.set(&key, number);
            }
        }
    }
    Ok(set)
}

/// Writes a set as Moore-form TOML that [`parse_moore_toml`] reads back to an equal set: every value is
/// printed with the shortest digits that round-trip.
pub fn write_moore_toml(set: &ParameterSet) -> String {
    let mut out = String::from("# Parameter set in Moore (2012) form, SI units.\n");
    let _ = writeln!(out, "name = {}", Value::String(set.name.clone()));
    let _ = writeln!(out, "source = {}", Value::String(set.source.clone()));
    out.push('\n');
    for (name, value) in set.iter() {
        let bare =
            !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        let key = if bare { name.to_string() } else { Value::String(name.to_string()).to_string() };
        let _ = writeln!(out, "{key} = {}", toml_float(value));
    }
    out
}

/// A float as TOML writes it: shortest round-trip digits (`{:?}` always has a `.` or an exponent, as
/// TOML requires of a float), or `nan`, `inf`, `-inf`.
fn toml_float(value: f64) -> String {
    if value.is_nan() {
        "nan".to_string()
    } else if value.is_infinite() {
        if value > 0.0 { "inf" } else { "-inf" }.to_string()
    } else {
        format!("{value:?}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(text: &str, expected: &str) {
        let err = parse_moore_toml(text, "bike.toml").unwrap_err();
        assert_eq!(err.to_string(), expected);
    }

    #[test]
    fn reads_numbers_in_file_order() {
        let text =
            "# lean model\nname = \"browser-jason\"\nsource = \"dissertation\"\nrr = 0.34\nrf = 0.343\n\
                    k9 = 128\nc9 = 50.0\nd4 = -0.67\n";
        let set = parse_moore_toml(text, "dir/lean.toml").unwrap();
        assert_eq!((set.name.as_str(), set.source.as_str()), ("browser-jason", "dissertation"));
        let pairs: Vec<(&str, f64)> = set.iter().collect();
        assert_eq!(pairs, [("rr", 0.34), ("rf", 0.343), ("k9", 128.0), ("c9", 50.0), ("d4", -0.67)]);
    }

    #[test]
    fn name_and_source_default_to_the_file() {
        let set = parse_moore_toml("rf = 0.35", "dir/my-bike.toml").unwrap();
        assert_eq!((set.name.as_str(), set.source.as_str()), ("my-bike", "file dir/my-bike.toml"));
    }

    #[test]
    fn round_trip() {
        let mut set = ParameterSet::new("odd \"name\"", "line one\nline two, with \\ and \u{e9}");
        for (name, value) in [
            ("rf", 0.35),
            ("tiny", 1e-300),
            ("huge", -1.5e300),
            ("negative_zero", -0.0),
            ("integral", 128.0),
            ("third", 1.0 / 3.0),
            ("pi", std::f64::consts::PI),
            ("subnormal", 5e-324),
            ("odd key", 2.0),
        ] {
            set.set(name, value);
        }
        let text = write_moore_toml(&set);
        let back = parse_moore_toml(&text, "x.toml").unwrap();
        assert_eq!(back, set, "{text}");
        assert!(back.get("negative_zero").unwrap().is_sign_negative());
    }

    #[test]
    fn syntax_errors_name_the_line() {
        check("rf = 0.35\nrr = \n", "bike.toml line 2: not valid TOML (invalid string; expected `\"`, `'`)");
        check(
            "rf = 0.35\nrf = 0.36\n",
            "bike.toml line 2: not valid TOML (duplicate key `rf` in document root)",
        );
    }

    #[test]
    fn wrong_types_name_the_key_and_line() {
        check(
            "rf = 0.35\n\nrr = \"0.3\"\n",
            "bike.toml line 3: `rr` is a string, but a parameter must be a number",
        );
        check(
            "name = 3\n",
            "bike.toml line 1: `name` is an integer, but `name` and `source` must be strings",
        );
        check(
            "rf = 0.35\n[frame]\nmc = 3\n",
            "bike.toml line 2: `frame` is a table, but a parameter must be a number",
        );
        check("rf = [0.35]\n", "bike.toml line 1: `rf` is an array, but a parameter must be a number");
    }

    #[test]
    fn values_must_be_finite_and_physical() {
        check("rf = 0.35\nrr = nan\n", "bike.toml line 2: `rr = nan` is not a finite number");
        check("g = -inf\n", "bike.toml line 1: `g = -inf` is not a finite number");
        check("mc = 0\n", "bike.toml line 1: `mc = 0` is not physical: a mass must be positive");
        check(
            "rr = -0.3\n",
            "bike.toml line 1: `rr = -0.3` is not physical: a wheel radius must be positive",
        );
        check(
            "ie33 = -1e-3\n",
            "bike.toml line 1: `ie33 = -0.001` is not physical: a moment of inertia must not be negative",
        );
        // Products of inertia, offsets and extension parameters may be negative.
        parse_moore_toml("ic31 = -1.0\nd4 = -0.6\nl6 = -0.3\n", "bike.toml").unwrap();
    }
}
