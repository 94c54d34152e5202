//! Parameter sets: the numbers a model needs, in Moore (2012) form, and where they come from.
//!
//! A [`ParameterSet`] is an ordered list of named values. The base model's parameters (the Whipple
//! bicycle's) are keyed by name (`rr`), an extension's by component and its own name (`lean.mg`), so
//! a set's parts combine into any model: the model `gyro+lean` calls the flywheel's mass `mg_gyro`
//! and finds it under `gyro.mg` (see [`key`]). Sets come from the built-ins ([`BUILTIN_NAMES`], data
//! files in `crates/bicycle/data/params/`), from TOML files in Moore form, or from BicycleParameters
//! benchmark text files, converted by [`benchmark_to_moore`]; [`ParameterSet::load`] takes any of
//! them, and parts joined by `+`, as `--params` does. `--set NAME=VALUE` arguments go through
//! [`parse_override`] and [`ParameterSet::apply_overrides`], and [`ParameterSet::model_vector`] fills
//! a model's parameter vector in the order of its `ModelInfo`.
//!
//! ```
//! use bicycle::params::{parse_override, ParameterSet};
//!
//! let mut set = ParameterSet::load("browser-jason-lean+gyrobike-flywheel").unwrap();
//! assert_eq!(set.get("rr"), Some(0.340958858855));
//! assert_eq!(set.get("gyro.mg"), Some(3.0390688));
//! let overrides = [parse_override("rr=0.35").unwrap()];
//! set.apply_overrides(&overrides, None).unwrap();
//! assert_eq!(set.to_vector(&["lean.k9", "rr"]).unwrap(), [0.0, 0.35]);
//! ```

mod benchmark;
mod bicycle;
mod builtin;
mod error;
pub mod measured;
mod moore_toml;
mod physical;
mod set;
mod spec;
mod text;

use std::path::Path;

pub use benchmark::{
    benchmark_doc, benchmark_to_moore, benchmark_unit, moore_to_benchmark, moore_to_benchmark_uncertain,
    rear_frame_point, Benchmark, BENCHMARK_NAMES, CONVERSION, MOORE_NAMES,
};
pub(crate) use benchmark::{conversion_jacobian, convert};
pub use bicycle::{BicycleGeometry, SeatGeometry, MEASURED_NAMES};
pub use builtin::{benchmark_point_keys, builtin, known_keys, point_keys, BUILTIN_NAMES};
pub use error::{ParamError, Problem};
pub use measured::{benchmark_from_measured, MeasuredBenchmark, Uncertain};
pub use moore_toml::{parse_moore_toml, write_moore_toml, TomlContext};
pub use physical::{check as check_physical, warnings as physical_warnings, TRIANGLE_TOLERANCE};
pub use set::{key, parse_override, ParameterSet};
pub use spec::ParamSpec;
pub use text::parse_benchmark_text;

impl ParameterSet {
    /// A built-in set by name (`benchmark`), or else a file: `.toml` is read as Moore-form TOML,
    /// anything else as a BicycleParameters benchmark text file (converted to Moore form). Parts
    /// joined by `+` are combined in order, a later part's values winning where both have one
    /// (`browser-jason-lean+gyrobike-flywheel`).
    pub fn load(spec: &str) -> Result<ParameterSet, ParamError> {
        Self::load_within(spec, &[])
    }

    /// [`load`](Self::load) inside the chain of files whose `base` led here (outermost first), so a
    /// file that is its own base, directly or through others, is refused rather than read for ever.
    fn load_within(spec: &str, chain: &[BaseLink]) -> Result<ParameterSet, ParamError> {
        Self::from_spec_within(&ParamSpec::parse(spec), chain)
    }

    /// The set `spec` names where it names built-in sets, files and sets in memory (bicycles and
    /// riders are `crate::system`'s to load: here they are sets not found).
    pub fn from_spec(spec: &ParamSpec) -> Result<ParameterSet, ParamError> {
        Self::from_spec_within(spec, &[])
    }

    fn from_spec_within(spec: &ParamSpec, chain: &[BaseLink]) -> Result<ParameterSet, ParamError> {
        match spec {
            ParamSpec::Builtin(name) => builtin(name).ok_or_else(|| builtin::not_found(name)),
            ParamSpec::File(name) => Self::load_file(name, chain),
            ParamSpec::Set(set) => Ok(set.clone()),
            ParamSpec::Combination { name, parts } => {
                let parts: Vec<ParameterSet> =
                    parts.iter().map(|p| Self::from_spec_within(p, chain)).collect::<Result<_, _>>()?;
                Ok(ParameterSet::combine(name, &parts))
            }
            ParamSpec::Bicycle(name)
            | ParamSpec::Rider(name)
            | ParamSpec::Configuration(name)
            | ParamSpec::Seated { bicycle: name, .. } => Err(builtin::not_found(name)),
        }
    }

    /// `parts` combined in order into a set named `name`, a later part's values winning where two
    /// have one; its source names every part's.
    pub fn combine(name: &str, parts: &[ParameterSet]) -> ParameterSet {
        if let [one] = parts {
            return one.clone();
        }
        let source = parts.iter().map(|p| p.source.as_str()).collect::<Vec<_>>().join(" + ");
        let mut set = ParameterSet::new(name, source);
        for part in parts {
            set.merge(part);
        }
        set
    }

    fn load_file(name_or_path: &str, chain: &[BaseLink]) -> Result<ParameterSet, ParamError> {
        // A tyre file for one wheel: `rear:my-tyre.toml`.
        if let Some((wheel, file)) = crate::tyre::wheel_part(name_or_path) {
            let text = crate::limits::read_file(Path::new(file))
                .map_err(|e| ParamError::Read { file: crate::limits::clip(file), reason: e.to_string() })?;
            let tyre = crate::tyre::Tyre::from_toml(&text, file)
                .map_err(|reason| ParamError::Tyre { reason: crate::limits::clip(&reason) })?;
            return Ok(ParameterSet::of_tyre_on(Some(wheel), tyre));
        }
        let path = Path::new(name_or_path);
        let text = crate::limits::read_file(path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                builtin::not_found(name_or_path)
            } else {
                ParamError::Read { file: crate::limits::clip(name_or_path), reason: e.to_string() }
            }
        })?;
        let is_toml = path.extension().is_some_and(|ext| ext.eq_ignore_ascii_case("toml"));
        if is_toml && crate::tyre::is_tyre_file(&text) {
            let tyre = crate::tyre::Tyre::from_toml(&text, name_or_path)
                .map_err(|reason| ParamError::Tyre { reason: crate::limits::clip(&reason) })?;
            Ok(ParameterSet::of_tyre(tyre))
        } else if is_toml {
            let chain = BaseLink::extend(chain, name_or_path)?;
            Self::from_toml_within(&text, name_or_path, &chain)
        } else if text::is_raw_measurement_text(&text) {
            Ok(BicycleGeometry::load(name_or_path)?.moore_set())
        } else {
            Self::from_benchmark_text(&text, name_or_path)
        }
    }

    /// Reads Moore-form TOML (see [`parse_moore_toml`]); `file` names it in errors, and a `base` it
    /// names is loaded as `--params` would load it.
    pub fn from_toml(text: &str, file: &str) -> Result<ParameterSet, ParamError> {
        let chain = if Path::new(file).exists() { BaseLink::extend(&[], file)? } else { Vec::new() };
        Self::from_toml_within(text, file, &chain)
    }

    fn from_toml_within(text: &str, file: &str, chain: &[BaseLink]) -> Result<ParameterSet, ParamError> {
        let base = |base: &str| ParameterSet::load_within(base, chain);
        let context = TomlContext { base: &base, keys: known_keys() };
        parse_moore_toml(text, file, &context)
    }

    /// Writes the set as Moore-form TOML that [`from_toml`](Self::from_toml) reads back unchanged.
    pub fn to_toml(&self) -> String {
        write_moore_toml(self)
    }

    /// Reads a BicycleParameters benchmark text file and converts it to Moore form; the set is named
    /// after the file's stem and its source names the file.
    pub fn from_benchmark_text(text: &str, file: &str) -> Result<ParameterSet, ParamError> {
        let bicycle = parse_benchmark_text(text, file)?;
        let mut set = benchmark_to_moore(&bicycle);
        // Each `+/-` an independent variable, carried to the Moore parameters in `Uncertain`
        // arithmetic (the same formulas, so the nominal values are the same bits).
        let std_devs = text::benchmark_text_std_devs(text);
        if !std_devs.is_empty() {
            let values = bicycle.values();
            let nominal = |name: &str| match name {
                "xcl" => bicycle.xcl,
                "zcl" => bicycle.zcl,
                _ => BENCHMARK_NAMES.iter().position(|n| *n == name).map(|i| values[i]),
            };
            let variables: Vec<(&str, Uncertain)> = std_devs
                .iter()
                .filter_map(|&(name, std)| Some((name, Uncertain::variable(nominal(name)?, std))))
                .collect();
            let get = |name: &str| {
                let known = variables.iter().find(|(n, _)| *n == name).map(|(_, u)| u.clone());
                known.or_else(|| nominal(name).map(Uncertain::exact))
            };
            benchmark::convert(get, |name, value| {
                if !value.is_exact() {
                    set.set_uncertain(name, value);
                }
            });
        }
        let stem = Path::new(file).file_stem().map(|s| s.to_string_lossy().into_owned());
        set.name = stem.unwrap_or_else(|| file.to_string());
        set.source = format!("BicycleParameters benchmark file {file}; {CONVERSION}");
        Ok(set)
    }
}

/// One file of a chain of `base` references: as the user or the file named it, and where it is.
#[derive(Clone)]
struct BaseLink {
    named: String,
    path: std::path::PathBuf,
}

impl BaseLink {
    /// `chain` with the file `named` appended, or the error if `named` is already in it (a cycle)
    /// or the chain is already [`MAX_BASE_DEPTH`](crate::limits::MAX_BASE_DEPTH) files long.
    fn extend(chain: &[BaseLink], named: &str) -> Result<Vec<BaseLink>, ParamError> {
        let path = std::fs::canonicalize(named).unwrap_or_else(|_| Path::new(named).to_path_buf());
        let shown = |last: &str| {
            let names = chain.iter().map(|l| crate::limits::clip(&l.named));
            names.chain([crate::limits::clip(last)]).collect::<Vec<_>>().join(" -> ")
        };
        if chain.iter().any(|l| l.path == path) {
            return Err(ParamError::BaseCycle { chain: shown(named) });
        }
        if chain.len() >= crate::limits::MAX_BASE_DEPTH {
            return Err(ParamError::BaseTooDeep {
                chain: shown(named),
                limit: crate::limits::MAX_BASE_DEPTH,
            });
        }
        let mut chain = chain.to_vec();
        chain.push(BaseLink { named: named.to_string(), path });
        Ok(chain)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file in the system's temporary directory, removed when dropped.
    struct TempFile(std::path::PathBuf);

    impl TempFile {
        fn new(name: &str, contents: &str) -> TempFile {
            let dir = std::env::temp_dir().join(format!("bicycle-params-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let path = dir.join(name);
            std::fs::write(&path, contents).unwrap();
            TempFile(path)
        }
        fn path(&self) -> &str {
            self.0.to_str().unwrap()
        }
    }

    impl Drop for TempFile {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }

    #[test]
    fn loads_builtin_sets() {
        let set = ParameterSet::load("benchmark").unwrap();
        assert_eq!(set, builtin("benchmark").unwrap());
        let names: Vec<&str> = set.names().collect();
        assert_eq!(names, MOORE_NAMES);
    }

    #[test]
    fn unknown_names_are_neither_builtin_nor_files() {
        let err = ParameterSet::load("no-such-bike.toml").unwrap_err();
        assert_eq!(
            err.to_string(),
            "no built-in parameter set, tyre or file named `no-such-bike.toml` (the built-in sets are: benchmark, rigid-jason, gyrobike, gyrobike-child, browser-jason-lean, gyrobike-frame, gyrobike-flywheel, lateral-1m, delorenzo, delorenzo-2007, kickplate-balanceassistv1-gabriele; the built-in tyres: schwalbe-300kpa, schwalbe-400kpa, schwalbe-500kpa, kickplate-linear, kickplate-as-published)"
        );
    }

    #[test]
    fn loads_toml_files_and_round_trips() {
        let benchmark = builtin("benchmark").unwrap();
        let file = TempFile::new("benchmark-copy.toml", &benchmark.to_toml());
        assert_eq!(ParameterSet::load(file.path()).unwrap(), benchmark);

        let file = TempFile::new("bad.TOML", "rf = 0.35\nrr = abc\n");
        let err = ParameterSet::load(file.path()).unwrap_err();
        assert!(err.to_string().starts_with(&format!("{} line 2: ", file.path())), "{err}");
    }

    #[test]
    fn loads_benchmark_text_files() {
        let text: String = Benchmark::meijaard2007()
            .values()
            .iter()
            .zip(BENCHMARK_NAMES)
            .map(|(value, name)| format!("{name} = {value:?}+/-0.0\n"))
            .collect();
        let file = TempFile::new("Benchmark.txt", &text);
        let set = ParameterSet::load(file.path()).unwrap();
        assert_eq!(set.name, "Benchmark");
        assert!(set.source.contains(file.path()));
        assert_eq!(set.iter().collect::<Vec<_>>(), builtin("benchmark").unwrap().iter().collect::<Vec<_>>());

        let file = TempFile::new("broken.txt", &text.replace("mB = 85.0", "mB = abc"));
        let err = ParameterSet::load(file.path()).unwrap_err();
        assert_eq!(err.to_string(), format!("{} line 11: `mB = abc` is not a number", file.path()));
    }

    #[test]
    fn a_file_that_is_its_own_base_is_refused() {
        let dir = std::env::temp_dir().join(format!("bicycle-params-{}", std::process::id()));
        let own = dir.join("own.toml");
        let own = TempFile::new("own.toml", &format!("base = {:?}\nrr = 0.3\n", own.to_str().unwrap()));
        let err = ParameterSet::load(own.path()).unwrap_err().to_string();
        let chain = format!("{0} -> {0}", own.path());
        assert_eq!(
            err,
            format!("parameter files that start from each other in a circle cannot be read: {chain}")
        );

        // Two files naming each other, entered from either; and as a part of a `+` combination.
        let b = dir.join("cycle-b.toml");
        let a = TempFile::new("cycle-a.toml", &format!("base = {:?}\n", b.to_str().unwrap()));
        let b = TempFile::new("cycle-b.toml", &format!("base = \"benchmark+{}\"\n", a.path()));
        let err = ParameterSet::load(&format!("benchmark+{}", b.path())).unwrap_err().to_string();
        let chain = format!("{0} -> {1} -> {0}", b.path(), a.path());
        assert!(err.ends_with(&chain), "{err}");
    }

    #[test]
    fn a_chain_of_bases_is_bounded() {
        let limit = crate::limits::MAX_BASE_DEPTH;
        let files: Vec<TempFile> = (0..=limit)
            .map(|i| {
                let base = if i == limit {
                    "benchmark".to_string()
                } else {
                    let dir = std::env::temp_dir().join(format!("bicycle-params-{}", std::process::id()));
                    dir.join(format!("chain-{}.toml", i + 1)).to_str().unwrap().to_string()
                };
                TempFile::new(&format!("chain-{i}.toml"), &format!("base = {base:?}\n"))
            })
            .collect();
        // The last `limit` files are a chain that may be read; one more is refused.
        assert_eq!(ParameterSet::load(files[1].path()).unwrap().get("rr"), Some(0.3));
        let err = ParameterSet::load(files[0].path()).unwrap_err().to_string();
        let expected = format!("a parameter file's chain of `base` sets may be at most {limit} files long: ");
        assert!(err.starts_with(&expected) && err.ends_with(files[limit].path()), "{err}");
    }

    #[test]
    fn directories_are_not_parameter_files() {
        let dir = std::env::temp_dir();
        let err = ParameterSet::load(dir.to_str().unwrap()).unwrap_err();
        assert!(matches!(err, ParamError::Read { .. }), "{err}");
    }
}
