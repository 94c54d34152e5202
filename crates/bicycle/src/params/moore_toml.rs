//! Parameter sets as TOML in Moore form. Top-level numbers are the base model's parameters (the
//! Whipple bicycle's), in file order; a table named after a component holds that component's
//! parameters by its own names; a `[benchmark]` table holds a bicycle in the benchmark form (converted
//! by [`benchmark_to_moore`]). The optional strings `name` and `source` say what the set is and where
//! its numbers come from, and `base` names a set this one starts from and changes.
//!
//! ```toml
//! name = "browser-jason-lean-stiff"
//! source = "the leaning rider with de Lorenzo's passive lean estimates"
//! base = "browser-jason-lean"
//! [lean]
//! k9 = 128
//! c9 = 50.0
//! ```

use std::fmt::{self, Write as _};

use kane_runtime::Rule;
use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use toml::{Spanned, Value};

use super::benchmark::benchmark_to_moore;
use super::error::{did_you_mean, ParamError, Problem};
use super::measured::{Measurement, Measurements};
use super::set::ParameterSet;
use super::text::{benchmark_from_entries, Entry};

/// The physical rule a base parameter in Moore form must satisfy, as the base model declares it
/// (`ModelInfo::physics`), checked at its line: `Some((must_be_positive, rule))`, where a `false`
/// flag means non-negative (a body's moment of inertia).
fn moore_rule(name: &str) -> Option<(bool, &'static str)> {
    let base = crate::models::base().info();
    let i = base.parameter(name)?;
    if let Some(r) = base.physics.rules_of(i).find(|r| r.rule == Rule::Positive) {
        return Some((true, r.why));
    }
    let moment = base.physics.bodies.iter().any(|b| b.inertia[..3].contains(&Some(i)));
    moment.then_some((false, "a moment of inertia must not be negative"))
}

/// A TOML table's entries in file order, each key and value with its span.
type Rows = Vec<(Spanned<String>, Spanned<Item>)>;

/// The top-level entries of a TOML document, or its syntax error at its line.
fn parse_root(text: &str, file: &str) -> Result<Rows, ParamError> {
    let root = toml::from_str::<Item>(text).map_err(|e| {
        let message = e.message().trim().replace('\n', "; ");
        let problem = Problem::Toml { message };
        match e.span() {
            Some(span) => {
                ParamError::AtLine { file: file.to_string(), line: line_of(text, span.start), problem }
            }
            None => ParamError::InFile { file: file.to_string(), problem },
        }
    })?;
    let Item::Table(entries) = root else { unreachable!("a TOML document is a table") };
    Ok(entries)
}

/// The `[measured]` table of a TOML file as raw measurements (see [`measurements`]), if it has
/// one; raw measurements beside a `[benchmark]` table are refused (they would give the bicycle twice).
pub(crate) fn measured_table(text: &str, file: &str) -> Result<Option<Measurements>, ParamError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let entries = parse_root(text, file)?;
    let has_benchmark = entries.iter().any(|(k, _)| k.get_ref() == "benchmark");
    for (key, item) in entries {
        let line = line_of(text, key.span().start);
        if let ("measured", Item::Table(rows)) = (key.get_ref().as_str(), item.into_inner()) {
            let m = measurements(rows, text, file)?;
            if has_benchmark && super::bicycle::measured_set(&m)?.is_some() {
                return Err(ParamError::AtLine {
                    file: file.to_string(),
                    line,
                    problem: Problem::BenchmarkTwice,
                });
            }
            return Ok(Some(m));
        }
    }
    Ok(None)
}

/// A `[measured]` table's rows as raw measurements, each read as a line of BicycleParameters'
/// `Measured.txt` form: a number is exact, a string is that form's value (`"0.52 +/- 0.01"`), an
/// array is its items averaged (`[0.52, 0.53]`, `["0.52 +/- 0.01", "0.53 +/- 0.01"]`). `source`
/// (a string) is skipped.
fn measurements(rows: Rows, text: &str, file: &str) -> Result<Measurements, ParamError> {
    let mut entries = Vec::new();
    for (key, item) in rows {
        let line = line_of(text, key.span().start);
        let at = |problem| ParamError::AtLine { file: file.to_string(), line, problem };
        let (name, item) = (key.into_inner(), item.into_inner());
        let found = item.type_str();
        if name == "source" {
            if let Item::Value(Value::String(_)) = item {
                continue;
            }
            return Err(at(Problem::WrongType { key: name, found, expected: "`source` is a string" }));
        }
        if !super::measured::is_known(&name) {
            let hint = did_you_mean(&name, super::measured::NAMES.iter().copied());
            return Err(at(Problem::UnknownName { name, hint }));
        }
        let written = |v: &Value| match v {
            Value::Float(x) => Some(toml_float(*x)),
            Value::Integer(i) => Some(i.to_string()),
            Value::String(s) => Some(s.clone()),
            _ => None,
        };
        let items = match &item {
            Item::Value(Value::Array(values)) if !values.is_empty() => values.iter().map(written).collect(),
            Item::Value(Value::Array(_)) | Item::Table(_) => None,
            Item::Value(value) => written(value).map(|one| vec![one]),
        };
        let Some(items) = items else {
            let expected = "a measurement is a number, a string `\"value +/- std\"`, or an array of them";
            return Err(at(Problem::WrongType { key: name, found, expected }));
        };
        let parsed =
            Measurements::parse(&format!("{name} = {}", items.join(", ")), file).map_err(|e| match e {
                ParamError::AtLine { problem, .. } => at(problem),
                other => other,
            })?;
        let value = parsed.entries.into_iter().next().expect("one line parsed").value;
        entries.push(Measurement { name, value, line });
    }
    Ok(Measurements { file: file.to_string(), entries })
}

/// A TOML value, with tables kept as their entries in file order (so every key has its span).
enum Item {
    Value(Value),
    Table(Vec<(Spanned<String>, Spanned<Item>)>),
}

impl<'de> Deserialize<'de> for Item {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ItemVisitor;
        impl<'de> Visitor<'de> for ItemVisitor {
            type Value = Item;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a TOML value")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Item, A::Error> {
                let mut entries = Vec::new();
                while let Some(entry) = map.next_entry()? {
                    entries.push(entry);
                }
                Ok(Item::Table(entries))
            }
            fn visit_bool<E>(self, v: bool) -> Result<Item, E> {
                Ok(Item::Value(Value::Boolean(v)))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Item, E> {
                Ok(Item::Value(Value::Integer(v)))
            }
            fn visit_f64<E>(self, v: f64) -> Result<Item, E> {
                Ok(Item::Value(Value::Float(v)))
            }
            fn visit_str<E>(self, v: &str) -> Result<Item, E> {
                Ok(Item::Value(Value::String(v.to_string())))
            }
            fn visit_string<E>(self, v: String) -> Result<Item, E> {
                Ok(Item::Value(Value::String(v)))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Item, A::Error> {
                while seq.next_element::<serde::de::IgnoredAny>()?.is_some() {}
                Ok(Item::Value(Value::Array(Vec::new())))
            }
        }
        deserializer.deserialize_any(ItemVisitor)
    }
}

impl Item {
    fn type_str(&self) -> &'static str {
        match self {
            Item::Value(v) => v.type_str(),
            Item::Table(_) => "table",
        }
    }
}

/// One-based line of byte offset `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// What a Moore-form TOML file needs from its surroundings: the sets a `base` may name, and the
/// component names a table may have.
pub struct TomlContext<'a> {
    /// The set called `name` (a built-in, or a file), for `base = "name"`.
    pub base: &'a dyn Fn(&str) -> Result<ParameterSet, ParamError>,
    /// Every key a set may hold (`rr`, `lean.k9`): a top-level key must be one without a dot, a
    /// table is a component and holds that component's keys.
    pub keys: &'a [String],
}

impl TomlContext<'_> {
    /// The components, in the order of their first key.
    fn components(&self) -> Vec<&str> {
        let mut names: Vec<&str> = Vec::new();
        for table in self.keys.iter().filter_map(|k| k.split_once('.')).map(|(t, _)| t) {
            if !names.contains(&table) {
                names.push(table);
            }
        }
        names
    }

    /// An error unless `key` is one a set may hold; the hint names the closest that is.
    fn known(&self, key: &str) -> Result<(), Problem> {
        if self.keys.iter().any(|k| k == key) {
            return Ok(());
        }
        let (table, local) = key.split_once('.').unwrap_or(("", key));
        let siblings = self.keys.iter().filter_map(|k| match k.split_once('.') {
            Some((t, l)) if t == table => Some(l),
            None if table.is_empty() => Some(k.as_str()),
            _ => None,
        });
        let hint = did_you_mean(local, siblings);
        let name = if table.is_empty() { local.to_string() } else { format!("{local}` in `[{table}]") };
        Err(Problem::UnknownName { name, hint })
    }
}

/// Parses a Moore-form TOML parameter set. `file` names the file in error messages and, when the file
/// gives no `name` or `source`, supplies them (its stem, and "file `file`").
pub fn parse_moore_toml(text: &str, file: &str, context: &TomlContext) -> Result<ParameterSet, ParamError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let entries = parse_root(text, file)?;
    let has_benchmark = entries.iter().any(|(k, _)| k.get_ref() == "benchmark");

    let stem = std::path::Path::new(file).file_stem().map(|s| s.to_string_lossy().into_owned());
    let mut set = ParameterSet::new(stem.unwrap_or_else(|| file.to_string()), format!("file {file}"));
    let mut values = ParameterSet::new("", "");
    let number = |key: &str, item: Item, line: usize| -> Result<f64, ParamError> {
        let at = |problem| ParamError::AtLine { file: file.to_string(), line, problem };
        let found = item.type_str();
        let x = match item {
            Item::Value(Value::Float(x)) => x,
            Item::Value(Value::Integer(i)) => i as f64,
            _ => {
                let problem = Problem::WrongType {
                    key: key.to_string(),
                    found,
                    expected: "a parameter must be a number",
                };
                return Err(at(problem));
            }
        };
        if !x.is_finite() {
            return Err(at(Problem::NotFinite { name: key.to_string(), text: toml_float(x) }));
        }
        Ok(x)
    };
    for (key, item) in entries {
        let line = line_of(text, key.span().start);
        let at = |problem| ParamError::AtLine { file: file.to_string(), line, problem };
        let key = key.into_inner();
        let item = item.into_inner();
        match (key.as_str(), item) {
            ("name" | "source" | "base", Item::Value(Value::String(value))) => match key.as_str() {
                "name" => set.name = value,
                "source" => set.source = value,
                _ => {
                    let base = (context.base)(&value).map_err(|e| match e {
                        // A chain's error names every file of it already.
                        e @ (ParamError::BaseCycle { .. } | ParamError::BaseTooDeep { .. }) => e,
                        e => at(Problem::BadBase { base: value.clone(), reason: e.to_string() }),
                    })?;
                    values.merge(&base);
                }
            },
            ("name" | "source" | "base", item) => {
                let found = item.type_str();
                let problem =
                    Problem::WrongType { key, found, expected: "`name`, `source` and `base` are strings" };
                return Err(at(problem));
            }
            ("measured", Item::Table(rows)) => {
                if let Some(bicycle) = super::bicycle::measured_set(&measurements(rows, text, file)?)? {
                    if has_benchmark {
                        return Err(at(Problem::BenchmarkTwice));
                    }
                    values.merge(&bicycle);
                }
            }
            ("benchmark", Item::Table(rows)) => {
                let mut numbers = Vec::new();
                for (k, v) in rows {
                    let line = line_of(text, k.span().start);
                    let k = k.into_inner();
                    numbers.push((number(&k, v.into_inner(), line)?, k, line));
                }
                let entries: Vec<Entry> = numbers
                    .iter()
                    .map(|(value, name, line)| Entry { name, value: *value, line: *line })
                    .collect();
                values.merge(&benchmark_to_moore(&benchmark_from_entries(&entries, file)?));
            }
            (table, Item::Table(rows)) => {
                let components = context.components();
                if !components.contains(&table) {
                    let hint =
                        did_you_mean(table, components.iter().copied().chain(["benchmark", "measured"]));
                    let known = components.join(", ");
                    return Err(at(Problem::UnknownTable { name: table.to_string(), known, hint }));
                }
                for (k, v) in rows {
                    let line = line_of(text, k.span().start);
                    let k = k.into_inner();
                    let full = format!("{table}.{k}");
                    context.known(&full).map_err(|problem| ParamError::AtLine {
                        file: file.to_string(),
                        line,
                        problem,
                    })?;
                    let x = number(&k, v.into_inner(), line)?;
                    values.set(&full, x);
                }
            }
            (_, item) => {
                context.known(&key).map_err(at)?;
                let x = number(&key, item, line)?;
                if let Some((positive, rule)) = moore_rule(&key) {
                    if x < 0.0 || (positive && x == 0.0) {
                        return Err(at(Problem::Unphysical { name: key, value: x, rule: rule.into() }));
                    }
                }
                values.set(&key, x);
            }
        }
    }
    set.merge(&values);
    Ok(set)
}

/// Writes a set as Moore-form TOML that [`parse_moore_toml`] reads back to an equal set: the base
/// parameters at the top level, each component's in its table, every value with the shortest digits
/// that round-trip.
pub fn write_moore_toml(set: &ParameterSet) -> String {
    let mut out = String::from("# Parameter set in Moore (2012) form, SI units.\n");
    let _ = writeln!(out, "name = {}", Value::String(set.name.clone()));
    let _ = writeln!(out, "source = {}", Value::String(set.source.clone()));
    let key = |name: &str| {
        let bare =
            !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if bare {
            name.to_string()
        } else {
            Value::String(name.to_string()).to_string()
        }
    };
    out.push('\n');
    for (name, value) in set.iter().filter(|(n, _)| !n.contains('.')) {
        let _ = writeln!(out, "{} = {}", key(name), toml_float(value));
    }
    let mut tables: Vec<&str> = Vec::new();
    for (name, _) in set.iter() {
        if let Some((table, _)) = name.split_once('.') {
            if !tables.contains(&table) {
                tables.push(table);
            }
        }
    }
    for table in tables {
        let _ = writeln!(out, "\n[{}]", key(table));
        for (name, value) in set.iter() {
            if let Some(local) = name.strip_prefix(table).and_then(|r| r.strip_prefix('.')) {
                let _ = writeln!(out, "{} = {}", key(local), toml_float(value));
            }
        }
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

    /// Parses with the built-in sets as bases and the keys of the components `lateral`, `gyro`,
    /// `lean`.
    fn parse(text: &str, file: &str) -> Result<ParameterSet, ParamError> {
        let keys: Vec<String> = super::super::known_keys()
            .iter()
            .filter(|k| k.split_once('.').is_none_or(|(t, _)| ["lateral", "gyro", "lean"].contains(&t)))
            .cloned()
            .collect();
        parse_with(text, file, &keys)
    }

    fn parse_with(text: &str, file: &str, keys: &[String]) -> Result<ParameterSet, ParamError> {
        let base = |name: &str| {
            super::super::builtin(name)
                .ok_or(ParamError::NotFound { name: name.into(), builtins: "benchmark".into() })
        };
        parse_moore_toml(text, file, &TomlContext { base: &base, keys })
    }

    fn check(text: &str, expected: &str) {
        let err = parse(text, "bike.toml").unwrap_err();
        assert_eq!(err.to_string(), expected);
    }

    #[test]
    fn tables_hold_components_and_benchmark_bicycles() {
        let text = "rr = 0.3\n[lean]\nk9 = 128\nmg = 40.0\n[gyro]\nmg = 2.0\n";
        let set = parse(text, "lean.toml").unwrap();
        let pairs: Vec<(&str, f64)> = set.iter().collect();
        assert_eq!(pairs, [("rr", 0.3), ("lean.k9", 128.0), ("lean.mg", 40.0), ("gyro.mg", 2.0)]);
        assert_eq!(parse(&set.to_toml(), "x.toml").unwrap().iter().collect::<Vec<_>>(), pairs);

        let benchmark = super::super::builtin("benchmark").unwrap();
        let text = include_str!("../../data/params/benchmark.toml").replace("name = \"benchmark\"", "");
        let set = parse(&text, "b.toml").unwrap();
        assert_eq!(set.iter().collect::<Vec<_>>(), benchmark.iter().collect::<Vec<_>>());
        check("[benchmark]\nw = 1.0\n", "bike.toml: required parameter `c` is missing");
        check(
            "[benchmark]\nw = 1.0\nmB = -2\n",
            "bike.toml line 3: `mB = -2` is not physical: a mass must be positive",
        );
    }

    #[test]
    fn a_base_is_changed_by_the_file() {
        let set = parse("base = \"gyrobike\"\nmc = 21.9\n[gyro]\nmg = 2.4\n", "child.toml").unwrap();
        let gyro = super::super::builtin("gyrobike").unwrap();
        assert_eq!(set.len(), gyro.len());
        assert_eq!(
            (set.get("mc"), set.get("gyro.mg"), set.get("rr")),
            (Some(21.9), Some(2.4), gyro.get("rr"))
        );
        check(
            "base = \"nothing\"\n",
            "bike.toml line 1: base set `nothing` cannot be used: no built-in parameter set, tyre or file named `nothing` (the built-in sets are: benchmark)",
        );
    }

    #[test]
    fn unknown_tables_and_keys_are_refused() {
        check(
            "rf = 0.35\n[leen]\nmc = 3\n",
            "bike.toml line 2: `[leen]` is not a component (the components are: lateral, gyro, lean; and `[benchmark]`, `[measured]`) (did you mean `lean`?)",
        );
        check("rf = 0.35\nrrr = 0.3\n", "bike.toml line 2: unknown parameter `rrr` (did you mean `rr`?)");
        check("k9 = 128\n", "bike.toml line 1: unknown parameter `k9`");
        check(
            "[lean]\nk9 = 128\nkk9 = 1\n",
            "bike.toml line 3: unknown parameter `kk9` in `[lean]` (did you mean `k9`?)",
        );
    }

    #[test]
    fn reads_numbers_in_file_order() {
        let text =
            "# lean model\nname = \"browser-jason\"\nsource = \"dissertation\"\nrr = 0.34\nrf = 0.343\n\
                    [lean]\nk9 = 128\nc9 = 50.0\nd4 = -0.67\n";
        let set = parse(text, "dir/lean.toml").unwrap();
        assert_eq!((set.name.as_str(), set.source.as_str()), ("browser-jason", "dissertation"));
        let pairs: Vec<(&str, f64)> = set.iter().collect();
        assert_eq!(
            pairs,
            [("rr", 0.34), ("rf", 0.343), ("lean.k9", 128.0), ("lean.c9", 50.0), ("lean.d4", -0.67)]
        );
    }

    #[test]
    fn name_and_source_default_to_the_file() {
        let set = parse("rf = 0.35", "dir/my-bike.toml").unwrap();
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
        let keys: Vec<String> = set.iter().map(|(k, _)| k.to_string()).collect();
        let back = parse_with(&text, "x.toml", &keys).unwrap();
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
            "bike.toml line 1: `name` is an integer, but `name`, `source` and `base` are strings",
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
        parse("ic31 = -1.0\n[lean]\nd4 = -0.6\nl6 = -0.3\n", "bike.toml").unwrap();
    }
}
