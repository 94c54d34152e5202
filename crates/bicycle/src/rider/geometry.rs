//! A bicycle's geometry for seating a rider: the seat, bottom bracket and grip measurements of
//! BicycleParameters' `<Bike>Measured.txt`, with the bicycle's benchmark parameters, read from TOML.
//!
//! ```toml
//! name = "rigid"
//! [measured]
//! source = "moorepants/BicycleParameters@e061bc9...:data/bicycles/Rigid/RawData/RigidMeasured.txt"
//! lst = 0.5476875
//! # ... lsp, lamst, hbb, lcs, whb, LhbR, LhbF
//! [benchmark]
//! source = "..."
//! w = 1.06378677685
//! # ... the 26 benchmark parameters, optionally xcl and zcl
//! [benchmark.sources]   # optional: where single numbers come from, when not from `source`
//! xB = "..."
//! ```

use toml::{Table, Value};

use super::error::RiderError;
use crate::params::{Benchmark, BENCHMARK_NAMES};

/// Names of the seating measurements, in [`SeatGeometry`] field order.
pub const MEASURED_NAMES: [&str; 8] = ["lst", "lsp", "lamst", "hbb", "lcs", "whb", "LhbR", "LhbF"];

/// The built-in bicycle geometries.
pub use crate::data::BUILTIN_BICYCLES;

/// The measurements BicycleParameters seats a rider with \[m, rad\].
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeatGeometry {
    /// Seat tube length, bottom bracket to the top of the seat tube.
    pub lst: f64,
    /// Seat post length, from the top of the seat tube to the seat (the rider's hip joint level).
    pub lsp: f64,
    /// Seat tube angle from the horizontal \[rad\].
    pub lamst: f64,
    /// Bottom bracket height above the ground.
    pub hbb: f64,
    /// Chain stay: bottom bracket to rear hub distance.
    pub lcs: f64,
    /// Handlebar grip width (between the two grip points).
    pub whb: f64,
    /// Rear hub to a grip distance.
    pub LhbR: f64,
    /// Front hub to a grip distance.
    pub LhbF: f64,
}

/// A bicycle as a rider is seated on it: its seating measurements and benchmark parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct BicycleGeometry {
    /// Short name, e.g. `rigid`.
    pub name: String,
    /// The seating measurements.
    pub measured: SeatGeometry,
    /// The bicycle without a rider, benchmark form.
    pub benchmark: Benchmark,
    /// Where the numbers come from: the tables' sources and any per-number notes.
    pub sources: Vec<(String, String)>,
}

impl BicycleGeometry {
    /// A built-in geometry: `rigid`, `rigidcl`, `gyro` or `browser`.
    pub fn builtin(name: &str) -> Result<BicycleGeometry, RiderError> {
        let text = match name {
            "rigid" => include_str!("../../data/bicycles/rigid.toml"),
            "rigidcl" => include_str!("../../data/bicycles/rigidcl.toml"),
            "gyro" => include_str!("../../data/bicycles/gyro.toml"),
            "browser" => include_str!("../../data/bicycles/browser.toml"),
            _ => {
                return Err(RiderError::UnknownBicycle {
                    name: name.to_string(),
                    known: BUILTIN_BICYCLES.join(", "),
                })
            }
        };
        BicycleGeometry::from_toml(text, &format!("{name}.toml"))
    }

    /// Reads a geometry file (see the module doc); `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<BicycleGeometry, RiderError> {
        let error = |problem: String| RiderError::Geometry { file: file.to_string(), problem };
        let root: Table =
            text.parse().map_err(|e: toml::de::Error| error(format!("not valid TOML ({})", e.message())))?;
        let name = match root.get("name") {
            Some(Value::String(s)) => s.clone(),
            Some(_) => return Err(error("`name` must be a string".into())),
            None => file.trim_end_matches(".toml").to_string(),
        };
        let mut sources = Vec::new();
        let measured = table(&root, "measured", &MEASURED_NAMES, &[], &mut sources).map_err(error)?;
        let optional = ["xcl", "zcl"];
        let values = table(&root, "benchmark", &BENCHMARK_NAMES, &optional, &mut sources).map_err(error)?;
        for key in root.keys() {
            if !["name", "measured", "benchmark"].contains(&key.as_str()) {
                return Err(error(format!(
                    "unknown key `{key}` (expected `name`, `[measured]`, `[benchmark]`)"
                )));
            }
        }
        let get = |name: &str| values.iter().find(|(n, _)| n == name).map(|&(_, v)| v);
        let mut benchmark =
            Benchmark::from_values(BENCHMARK_NAMES.map(|n| get(n).expect("required names checked")));
        crate::params::check_benchmark(&benchmark).map_err(|(name, value, rule)| {
            error(format!("`[benchmark] {name} = {}` is not physical: {rule}", crate::number::number(value)))
        })?;
        benchmark.xcl = get("xcl");
        benchmark.zcl = get("zcl");
        let m =
            |n: &str| measured.iter().find(|(k, _)| k == n).map(|&(_, v)| v).expect("required names checked");
        let measured = SeatGeometry {
            lst: m("lst"),
            lsp: m("lsp"),
            lamst: m("lamst"),
            hbb: m("hbb"),
            lcs: m("lcs"),
            whb: m("whb"),
            LhbR: m("LhbR"),
            LhbF: m("LhbF"),
        };
        Ok(BicycleGeometry { name, measured, benchmark, sources })
    }

    /// Where `name` (a measurement or benchmark parameter) comes from.
    pub fn source_of(&self, name: &str) -> Option<&str> {
        let table = if MEASURED_NAMES.contains(&name) { "measured" } else { "benchmark" };
        self.sources
            .iter()
            .find(|(key, _)| key == name)
            .or_else(|| self.sources.iter().find(|(key, _)| key == table))
            .map(|(_, s)| s.as_str())
    }
}

/// The numbers of `[name]`: every one of `required`, any of `optional`, nothing else but `source`
/// and a `sources` table of strings; sources are appended to `sources`.
fn table(
    root: &Table,
    name: &str,
    required: &[&str],
    optional: &[&str],
    sources: &mut Vec<(String, String)>,
) -> Result<Vec<(String, f64)>, String> {
    let Some(Value::Table(t)) = root.get(name) else {
        return Err(format!("table `[{name}]` is missing"));
    };
    let mut out = Vec::new();
    for (key, value) in t {
        match (key.as_str(), value) {
            ("source", Value::String(s)) => sources.push((name.to_string(), s.clone())),
            ("sources", Value::Table(notes)) => {
                for (k, v) in notes {
                    let Value::String(s) = v else {
                        return Err(format!("`[{name}.sources] {k}` must be a string"));
                    };
                    if !required.contains(&k.as_str()) && !optional.contains(&k.as_str()) {
                        return Err(format!("`[{name}.sources]` names `{k}`, which is not in `[{name}]`"));
                    }
                    sources.push((k.clone(), s.clone()));
                }
            }
            (k, v) if required.contains(&k) || optional.contains(&k) => {
                let x = match v {
                    Value::Float(x) => *x,
                    Value::Integer(i) => *i as f64,
                    _ => return Err(format!("`[{name}] {k}` must be a number")),
                };
                if !x.is_finite() {
                    return Err(format!("`[{name}] {k}` must be finite"));
                }
                out.push((k.to_string(), x));
            }
            (k, _) => return Err(format!("`[{name}] {k}` is not a {name} value")),
        }
    }
    if let Some(missing) = required.iter().find(|r| !out.iter().any(|(k, _)| k == *r)) {
        return Err(format!("`[{name}] {missing}` is missing"));
    }
    Ok(out)
}
