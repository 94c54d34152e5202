//! A bicycle as measured: its benchmark parameters (with their uncertainties where they are computed
//! from raw measurements) and the seat, bottom bracket and grip measurements a rider is seated by.
//!
//! A bicycle comes from one of:
//! - a built-in name ([`BUILTIN_BICYCLES`]): BicycleParameters' measured bicycles, each computed from
//!   its raw measurement file (`data/bicycles/<Bike>Measured.txt`) as BicycleParameters 1.5.2
//!   computes it, and Silver, whose file holds only its seating measurements, with its shipped
//!   benchmark file;
//! - a raw measurement file (BicycleParameters' `RawData/<Bike>Measured.txt` form, see
//!   [`crate::params::measured`]);
//! - a TOML bicycle: a `[measured]` table of raw measurements (numbers, `"0.52 +/- 0.01"`, or
//!   arrays of either, averaged) and the seating measurements, or the seating measurements with a
//!   `[benchmark]` table of the 26 benchmark parameters:
//!
//! ```toml
//! name = "my-bike"
//! [measured]
//! source = "measured 2026-12-01 in the lab"
//! lst = 0.53
//! # ... lsp, lamst, hbb, lcs, whb, LhbR, LhbF, and the raw measurements (dF, nF, mB, TcB1, ...)
//! [benchmark]           # only without raw measurements
//! w = 1.06378677685
//! # ... the 26 benchmark parameters, optionally xcl and zcl
//! [benchmark.sources]   # optional: where single numbers come from, when not from `source`
//! xB = "..."
//! ```
//!
//! - a BicycleParameters benchmark text file (`Parameters/<Bike>Benchmark.txt`), which has no
//!   seating measurements (a rider sits on the default ones, [`default_seat`]).

use std::path::Path;
use std::sync::LazyLock;

use toml::{Table, Value};

use super::benchmark::{benchmark_to_moore, check_benchmark, Benchmark, BENCHMARK_NAMES, CONVERSION};
use super::error::{ParamError, Problem};
use super::measured::{from_measurements, MeasuredBenchmark, Measurements};
use super::moore_toml::measured_table;
use super::set::ParameterSet;
use super::text::{is_raw_measurement_text, parse_benchmark_text};
use crate::limits::clip;

use crate::data::BUILTIN_BICYCLES;

/// Names of the seating measurements, in [`SeatGeometry`] field order.
pub const MEASURED_NAMES: [&str; 8] = ["lst", "lsp", "lamst", "hbb", "lcs", "whb", "LhbR", "LhbF"];

/// The commit of moorepants/BicycleParameters the built-in bicycles' files are copied from.
const COMMIT: &str = "moorepants/BicycleParameters@e061bc9c827787b32602144e2a3d7b841eeae734";

/// Each built-in bicycle's raw measurement file, by BicycleParameters' name for it.
const RAW_FILES: [(&str, &str); 12] = [
    ("Balanceassistv1", include_str!("../../data/bicycles/Balanceassistv1Measured.txt")),
    ("Browser", include_str!("../../data/bicycles/BrowserMeasured.txt")),
    ("Browserins", include_str!("../../data/bicycles/BrowserinsMeasured.txt")),
    ("Crescendo", include_str!("../../data/bicycles/CrescendoMeasured.txt")),
    ("Fisher", include_str!("../../data/bicycles/FisherMeasured.txt")),
    ("Gyro", include_str!("../../data/bicycles/GyroMeasured.txt")),
    ("Pista", include_str!("../../data/bicycles/PistaMeasured.txt")),
    ("Rigid", include_str!("../../data/bicycles/RigidMeasured.txt")),
    ("Rigidcl", include_str!("../../data/bicycles/RigidclMeasured.txt")),
    ("Stratos", include_str!("../../data/bicycles/StratosMeasured.txt")),
    ("Yellow", include_str!("../../data/bicycles/YellowMeasured.txt")),
    ("Yellowrev", include_str!("../../data/bicycles/YellowrevMeasured.txt")),
];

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

/// A bicycle: its benchmark parameters and, where measured, its seating measurements.
#[derive(Clone, Debug, PartialEq)]
pub struct BicycleGeometry {
    /// Short name, e.g. `rigid`.
    pub name: String,
    /// The seating measurements, if the bicycle has them (else a rider sits on the default ones).
    pub seat: Option<SeatGeometry>,
    /// The bicycle without a rider, benchmark form (nominal values).
    pub benchmark: Benchmark,
    /// The benchmark parameters with their uncertainties, where computed from raw measurements.
    pub measured: Option<MeasuredBenchmark>,
    /// Where the numbers come from: `(table or parameter, source)`.
    pub sources: Vec<(String, String)>,
}

impl BicycleGeometry {
    /// A built-in bicycle ([`BUILTIN_BICYCLES`]), computed once per process.
    pub fn builtin(name: &str) -> Result<BicycleGeometry, ParamError> {
        static BUILT: LazyLock<Vec<BicycleGeometry>> =
            LazyLock::new(|| BUILTIN_BICYCLES.iter().map(|name| build_builtin(name)).collect());
        let at = BUILTIN_BICYCLES.iter().position(|b| *b == name).ok_or_else(|| {
            ParamError::UnknownBicycle { name: clip(name), known: BUILTIN_BICYCLES.join(", ") }
        })?;
        Ok(BUILT[at].clone())
    }

    /// A built-in bicycle by name, or else a file: TOML (`.toml`), a raw measurement file, or a
    /// BicycleParameters benchmark file (see the module documentation).
    pub fn load(name_or_file: &str) -> Result<BicycleGeometry, ParamError> {
        if BUILTIN_BICYCLES.contains(&name_or_file) || !Path::new(name_or_file).exists() {
            return BicycleGeometry::builtin(name_or_file);
        }
        let text = crate::limits::read_file(Path::new(name_or_file))
            .map_err(|e| ParamError::Read { file: clip(name_or_file), reason: e.to_string() })?;
        BicycleGeometry::from_text(&text, name_or_file)
    }

    /// A bicycle from a file's text, `file` its name (in errors, and its stem the bicycle's name):
    /// TOML by a `.toml` name, else a raw measurement file or a benchmark file by what it holds.
    /// Nothing is read from the file system (the explorer's uploads come this way).
    pub fn from_text(text: &str, file: &str) -> Result<BicycleGeometry, ParamError> {
        let path = Path::new(file);
        let stem = path.file_stem().map_or_else(|| file.to_string(), |s| s.to_string_lossy().into_owned());
        if path.extension().is_some_and(|ext| ext.eq_ignore_ascii_case("toml")) {
            BicycleGeometry::from_toml(text, file)
        } else if is_raw_measurement_text(text) {
            let name = stem.strip_suffix("Measured").unwrap_or(&stem).to_string();
            BicycleGeometry::from_measured_text(text, file, &name, file)
        } else {
            let benchmark = parse_benchmark_text(text, file)?;
            let sources = vec![("benchmark".to_string(), format!("BicycleParameters benchmark file {file}"))];
            Ok(BicycleGeometry { name: stem, seat: None, benchmark, measured: None, sources })
        }
    }

    /// A bicycle from the text of a raw measurement file (`file` names it in errors, `source` says
    /// where it comes from): the benchmark parameters computed from it, the seating measurements
    /// where it has them.
    pub fn from_measured_text(
        text: &str,
        file: &str,
        name: &str,
        source: &str,
    ) -> Result<BicycleGeometry, ParamError> {
        BicycleGeometry::from_measurements(&Measurements::parse(text, file)?, name, source)
    }

    /// A bicycle from parsed raw measurements (see [`from_measured_text`](Self::from_measured_text)).
    pub fn from_measurements(
        m: &Measurements,
        name: &str,
        source: &str,
    ) -> Result<BicycleGeometry, ParamError> {
        let seat = seat_geometry(m)?;
        if seat.is_some() && !has_raw(m) {
            return Err(ParamError::InFile { file: clip(&m.file), problem: Problem::OnlySeating });
        }
        let measured = from_measurements(m)?;
        let source = format!("{source}, computed as BicycleParameters 1.5.2 computes it");
        Ok(BicycleGeometry {
            name: name.to_string(),
            seat,
            benchmark: measured.benchmark(),
            measured: Some(measured),
            sources: vec![("measured".to_string(), source.clone()), ("benchmark".to_string(), source)],
        })
    }

    /// Reads a TOML bicycle (see the module documentation); `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<BicycleGeometry, ParamError> {
        let error =
            |problem: String| ParamError::InFile { file: clip(file), problem: Problem::Bicycle(problem) };
        let root: Table = text.parse().map_err(|e: toml::de::Error| ParamError::InFile {
            file: clip(file),
            problem: Problem::Toml { message: e.message().trim().replace('\n', "; ") },
        })?;
        let name = match root.get("name") {
            Some(Value::String(s)) => s.clone(),
            Some(_) => return Err(error("`name` must be a string".into())),
            None => Path::new(file)
                .file_stem()
                .map_or_else(|| file.to_string(), |s| s.to_string_lossy().into_owned()),
        };
        for key in root.keys() {
            if !["name", "source", "measured", "benchmark"].contains(&key.as_str()) {
                return Err(error(format!(
                    "`{key}` is not part of a bicycle to seat a rider on (that is `name`, `source`, \
                     `[measured]` and `[benchmark]`)"
                )));
            }
        }
        let top = root.get("source").and_then(Value::as_str);
        let measured_source =
            root.get("measured").and_then(|t| t.get("source")).and_then(Value::as_str).or(top);
        let Some(m) = measured_table(text, file)? else {
            return Err(error(
                "table `[measured]` (the seating measurements, and the raw ones) is missing".into(),
            ));
        };
        if has_raw(&m) {
            // `measured_table` refused a `[benchmark]` beside raw measurements.
            let source = measured_source.map_or_else(|| format!("file {file}"), String::from);
            return BicycleGeometry::from_measurements(&m, &name, &source);
        }
        let mut sources: Vec<(String, String)> =
            measured_source.map(|s| ("measured".to_string(), s.to_string())).into_iter().collect();
        let seat = seat_geometry(&m)?;
        let optional = ["xcl", "zcl"];
        let values = table(&root, "benchmark", &BENCHMARK_NAMES, &optional, &mut sources).map_err(error)?;
        if let (Some(s), false) = (top, sources.iter().any(|(k, _)| k == "benchmark")) {
            sources.push(("benchmark".to_string(), s.to_string()));
        }
        let get = |name: &str| values.iter().find(|(n, _)| n == name).map(|&(_, v)| v);
        let mut benchmark =
            Benchmark::from_values(BENCHMARK_NAMES.map(|n| get(n).expect("required names checked")));
        check_benchmark(&benchmark).map_err(|(name, value, rule)| {
            error(format!("`[benchmark] {name} = {}` is not physical: {rule}", crate::number::number(value)))
        })?;
        benchmark.xcl = get("xcl");
        benchmark.zcl = get("zcl");
        Ok(BicycleGeometry { name, seat, benchmark, measured: None, sources })
    }

    /// The bicycle's Whipple parameters in Moore form, each with its uncertainty where the bicycle
    /// was computed from raw measurements; named after the bicycle, its source said.
    pub fn moore_set(&self) -> ParameterSet {
        let mut set = match &self.measured {
            Some(measured) => {
                let mut set = measured.moore();
                measured.warnings.iter().for_each(|w| set.warn(w.clone()));
                set
            }
            None => benchmark_to_moore(&self.benchmark),
        };
        set.name = self.name.clone();
        let source = self.source_of("benchmark").unwrap_or("");
        set.source = format!("bicycle {} without a rider: {source}; {CONVERSION}", self.name);
        set
    }

    /// The seating measurements, or for a bicycle without them the default ones
    /// ([`default_seat`]) with a warning saying so.
    pub fn seat_or_default(&self) -> (SeatGeometry, Option<String>) {
        match self.seat {
            Some(seat) => (seat, None),
            None => {
                let warning = format!(
                    "bicycle `{}` has no seating measurements (lst, lsp, lamst, hbb, lcs, whb, LhbR, LhbF), \
                     so the rider sits on the default ones for its wheelbase (the median of the built-in \
                     bicycles' in proportion to theirs)",
                    self.name
                );
                (default_seat(self.benchmark.w), Some(warning))
            }
        }
    }

    /// Where `name` (a measurement or benchmark parameter, or the table `measured` or `benchmark`)
    /// comes from.
    pub fn source_of(&self, name: &str) -> Option<&str> {
        let table =
            if MEASURED_NAMES.contains(&name) || name == "measured" { "measured" } else { "benchmark" };
        self.sources
            .iter()
            .find(|(key, _)| key == name)
            .or_else(|| self.sources.iter().find(|(key, _)| key == table))
            .map(|(_, s)| s.as_str())
    }
}

/// The seating measurements of a bicycle of wheelbase `w` that has none: over the built-in
/// bicycles that have them, the median of each length in proportion to the bicycle's wheelbase,
/// times `w`, and the median seat tube angle.
pub fn default_seat(w: f64) -> SeatGeometry {
    static RATIOS: LazyLock<SeatGeometry> = LazyLock::new(|| {
        let seats: Vec<(SeatGeometry, f64)> = BUILTIN_BICYCLES
            .iter()
            .map(|name| BicycleGeometry::builtin(name).expect("a built-in bicycle"))
            .filter_map(|b| Some((b.seat?, b.benchmark.w)))
            .collect();
        let median = |f: &dyn Fn(&SeatGeometry, f64) -> f64| {
            let mut values: Vec<f64> = seats.iter().map(|(s, w)| f(s, *w)).collect();
            values.sort_by(f64::total_cmp);
            let n = values.len();
            if n % 2 == 1 {
                values[n / 2]
            } else {
                0.5 * (values[n / 2 - 1] + values[n / 2])
            }
        };
        SeatGeometry {
            lst: median(&|s, w| s.lst / w),
            lsp: median(&|s, w| s.lsp / w),
            lamst: median(&|s, _| s.lamst),
            hbb: median(&|s, w| s.hbb / w),
            lcs: median(&|s, w| s.lcs / w),
            whb: median(&|s, w| s.whb / w),
            LhbR: median(&|s, w| s.LhbR / w),
            LhbF: median(&|s, w| s.LhbF / w),
        }
    });
    let r = *RATIOS;
    SeatGeometry {
        lst: r.lst * w,
        lsp: r.lsp * w,
        lamst: r.lamst,
        hbb: r.hbb * w,
        lcs: r.lcs * w,
        whb: r.whb * w,
        LhbR: r.LhbR * w,
        LhbF: r.LhbF * w,
    }
}

/// Builds the built-in bicycle `name` from its files (a broken built-in file is a bug: it panics).
fn build_builtin(name: &str) -> BicycleGeometry {
    if name == "silver" {
        // Silver's raw file holds only its seating measurements (its pendulum recordings were never
        // published); its benchmark parameters are the shipped, hand-entered benchmark file's.
        let file = "SilverMeasured.txt";
        let m = Measurements::parse(include_str!("../../data/bicycles/SilverMeasured.txt"), file)
            .unwrap_or_else(|e| panic!("built-in bicycle silver: {e}"));
        let benchmark = parse_benchmark_text(
            include_str!("../../data/bicycles/SilverBenchmark.txt"),
            "SilverBenchmark.txt",
        )
        .unwrap_or_else(|e| panic!("built-in bicycle silver: {e}"));
        let seat = seat_geometry(&m).unwrap_or_else(|e| panic!("built-in bicycle silver: {e}"));
        let sources = vec![
            ("measured".to_string(), format!("{COMMIT}:data/bicycles/Silver/RawData/SilverMeasured.txt")),
            (
                "benchmark".to_string(),
                format!("{COMMIT}:data/bicycles/Silver/Parameters/SilverBenchmark.txt"),
            ),
        ];
        return BicycleGeometry { name: name.to_string(), seat, benchmark, measured: None, sources };
    }
    let (bike, text) =
        RAW_FILES.iter().find(|(bike, _)| bike.to_lowercase() == name).expect("every built-in has a file");
    let file = format!("{bike}Measured.txt");
    let source = format!("{COMMIT}:data/bicycles/{bike}/RawData/{file}");
    let mut bicycle = BicycleGeometry::from_measured_text(text, &file, name, &source)
        .unwrap_or_else(|e| panic!("built-in bicycle {name}: {e}"));
    // What the built-in files give and nothing uses is known (the Gyro's `aB4`, whose orientation
    // was deleted in 2011; see data/bicycles/README.md): no warning on every use.
    if let Some(measured) = bicycle.measured.as_mut() {
        measured.warnings.clear();
    }
    bicycle
}

/// Whether `m` holds raw measurements besides the seating ones.
fn has_raw(m: &Measurements) -> bool {
    m.entries.iter().any(|e| !MEASURED_NAMES.contains(&e.name.as_str()))
}

/// The Whipple parameters in Moore form computed from raw measurements (with their uncertainties),
/// if `m` holds any besides the seating measurements, which must be all there or none.
pub(crate) fn measured_set(m: &Measurements) -> Result<Option<ParameterSet>, ParamError> {
    seat_geometry(m)?;
    if !has_raw(m) {
        return Ok(None);
    }
    Ok(Some(from_measurements(m)?.moore()))
}

/// The seating measurements of `m`: all of them, or none (then `None`).
fn seat_geometry(m: &Measurements) -> Result<Option<SeatGeometry>, ParamError> {
    let Some(given) = MEASURED_NAMES.iter().find(|n| m.has(n)) else { return Ok(None) };
    if let Some(missing) = MEASURED_NAMES.iter().find(|n| !m.has(n)) {
        let problem = Problem::SeatIncomplete { given: given.to_string(), missing: missing.to_string() };
        return Err(m.error(given, problem));
    }
    let v = |n: &str| m.find(n).map_or(f64::NAN, |e| e.value.value());
    Ok(Some(SeatGeometry {
        lst: v("lst"),
        lsp: v("lsp"),
        lamst: v("lamst"),
        hbb: v("hbb"),
        lcs: v("lcs"),
        whb: v("whb"),
        LhbR: v("LhbR"),
        LhbF: v("LhbF"),
    }))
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
        return Err(format!("table `[{name}]` is missing (or the raw measurements in `[measured]`)"));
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
