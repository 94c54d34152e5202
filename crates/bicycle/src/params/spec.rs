//! What `--params` names, parsed once by the one parser of its grammar: a built-in set, a file, a
//! bicycle (built-in, or a bicycle file: raw measurements or a TOML bicycle), a rider seated on a
//! bicycle (`rigid+jason`; the rider built in or a Yeadon measurement file, optionally followed by
//! its Yeadon configuration file, `rigid+me.txt+me-cfg.txt`; `@2011` or `@bicycleparameters` after
//! the rider names other seating rules), or parts of these joined by `+`, a later part winning where
//! two overlap (`rigid+jason+lateral-1m`). A file path is taken whole, `+` and all, where such a file
//! exists. Python builds the same [`ParamSpec`] with sets made from dicts.

use std::path::Path;

use super::builtin::builtin;
use super::set::ParameterSet;
use crate::data::{BUILTIN_BICYCLES, BUILTIN_RIDERS};

/// The seating rules a rider part may name after `@`: BicycleParameters' 2011 rules, and today's
/// BicycleParameters (1.5.2 with yeadon 2.0.1, whose arithmetic differs from the exact model).
pub const SEATING_RULES: [&str; 2] = ["2011", "bicycleparameters"];

/// A parameter set as named. Loading a set from it is `params` (built-in sets and files) and
/// `crate::system::load_parameters` (bicycles and seated riders).
#[derive(Clone, Debug, PartialEq)]
pub enum ParamSpec {
    /// A built-in set (`benchmark`).
    Builtin(String),
    /// A file as named: Moore-form TOML (`.toml`), a BicycleParameters benchmark text file or raw
    /// measurement file; a name that is neither built in nor a file is taken for a file that is not
    /// there.
    File(String),
    /// A built-in bicycle's geometry without a rider (`rigid`).
    Bicycle(String),
    /// A rider seated on a bicycle (a built-in name or a bicycle file).
    Seated {
        /// The bicycle: a built-in name or a file.
        bicycle: String,
        /// The rider: a built-in name or a Yeadon measurement file.
        rider: String,
        /// A Yeadon configuration file for the rider, where one is given.
        cfg: Option<String>,
        /// One of [`SEATING_RULES`] where the rules are not today's exact ones.
        rules: Option<String>,
    },
    /// A rider with no bicycle before it to sit on (an error when loaded).
    Rider(String),
    /// A Yeadon configuration file with no rider before it (an error when loaded).
    Configuration(String),
    /// A set already in memory (one built by a program, as Python builds one from a dict).
    Set(ParameterSet),
    /// Parts combined in order, a later part winning where two overlap; `name` names the result.
    Combination {
        /// The name of the combined set (the text it was parsed from).
        name: String,
        /// The parts.
        parts: Vec<ParamSpec>,
    },
}

impl ParamSpec {
    /// Parses `text` (see the module documentation).
    pub fn parse(text: &str) -> ParamSpec {
        if builtin(text).is_some() || Path::new(text).exists() || !text.contains('+') {
            return ParamSpec::alone(text);
        }
        let pieces: Vec<&str> = text.split('+').collect();
        let mut parts = Vec::new();
        let mut i = 0;
        while i < pieces.len() {
            let rider = pieces.get(i + 1).copied().and_then(rider_with_rules);
            match rider {
                Some((rider, rules)) if is_bicycle(pieces[i]) => {
                    let cfg = pieces.get(i + 2).filter(|p| file_kind(p) == Some(Kind::Configuration));
                    parts.push(ParamSpec::Seated {
                        bicycle: pieces[i].to_string(),
                        rider,
                        cfg: cfg.map(|c| c.to_string()),
                        rules,
                    });
                    i += 2 + usize::from(cfg.is_some());
                }
                _ => {
                    parts.push(ParamSpec::alone(pieces[i]));
                    i += 1;
                }
            }
        }
        match <[ParamSpec; 1]>::try_from(parts) {
            Ok([one]) => one,
            Err(parts) => ParamSpec::Combination { name: text.to_string(), parts },
        }
    }

    /// The name of what it names, for messages and as the loaded set's name (`rigid+jason@2011`).
    pub fn name(&self) -> String {
        match self {
            ParamSpec::Builtin(name)
            | ParamSpec::File(name)
            | ParamSpec::Bicycle(name)
            | ParamSpec::Rider(name)
            | ParamSpec::Configuration(name) => name.clone(),
            ParamSpec::Seated { bicycle, rider, cfg, rules } => {
                let cfg = cfg.as_deref().map_or(String::new(), |c| format!("+{c}"));
                let rules = rules.as_deref().map_or(String::new(), |r| format!("@{r}"));
                format!("{bicycle}+{rider}{rules}{cfg}")
            }
            ParamSpec::Set(set) => set.name.clone(),
            ParamSpec::Combination { name, .. } => name.clone(),
        }
    }

    /// One part standing alone: what `name` is.
    fn alone(name: &str) -> ParamSpec {
        if builtin(name).is_some() {
            return ParamSpec::Builtin(name.to_string());
        }
        match file_kind(name) {
            Some(Kind::Measurements) => return ParamSpec::Rider(name.to_string()),
            Some(Kind::Configuration) => return ParamSpec::Configuration(name.to_string()),
            Some(Kind::Other) => return ParamSpec::File(name.to_string()),
            None => {}
        }
        if BUILTIN_BICYCLES.contains(&name) {
            ParamSpec::Bicycle(name.to_string())
        } else if rider_with_rules(name).is_some() {
            ParamSpec::Rider(name.to_string())
        } else {
            ParamSpec::File(name.to_string())
        }
    }
}

/// What a file holds, as far as the grammar tells parts apart.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// Yeadon measurements (`Ls1L: 27.0`): a rider.
    Measurements,
    /// A Yeadon configuration (`somersault: 0.28`): a rider's pose.
    Configuration,
    /// Anything else: a parameter set or a bicycle.
    Other,
}

/// What the file `name` holds, if there is such a file: Yeadon files are told by their `key: value`
/// lines naming a measurement or a joint angle.
fn file_kind(name: &str) -> Option<Kind> {
    let path = Path::new(name);
    if !path.is_file() {
        return None;
    }
    let Ok(text) = crate::limits::read_file(path) else { return Some(Kind::Other) };
    let keys = text.lines().filter_map(|line| {
        let line = line.split('#').next().unwrap_or("");
        let (key, _) = line.split_once(':')?;
        (!key.contains('=')).then(|| key.trim())
    });
    for key in keys {
        if yeadon::measurements::MEASUREMENT_NAMES.contains(&key) {
            return Some(Kind::Measurements);
        }
        if yeadon::ANGLE_NAMES.contains(&key) || yeadon::configuration::current_name(key).is_some() {
            return Some(Kind::Configuration);
        }
    }
    Some(Kind::Other)
}

/// Whether `name` can be a bicycle a rider sits on: a built-in bicycle or a file that is not a
/// Yeadon file.
fn is_bicycle(name: &str) -> bool {
    BUILTIN_BICYCLES.contains(&name) || file_kind(name) == Some(Kind::Other)
}

/// A rider (a built-in name or a Yeadon measurement file) with its seating rules (`jason`,
/// `jason@2011`, `me.txt@bicycleparameters`), if `text` is one.
fn rider_with_rules(text: &str) -> Option<(String, Option<String>)> {
    let is_rider = |name: &str| BUILTIN_RIDERS.contains(&name) || file_kind(name) == Some(Kind::Measurements);
    if is_rider(text) {
        return Some((text.to_string(), None));
    }
    let (name, rules) = text.rsplit_once('@')?;
    (SEATING_RULES.contains(&rules) && is_rider(name)).then(|| (name.to_string(), Some(rules.to_string())))
}

#[cfg(test)]
mod tests {
    use super::ParamSpec::{self, *};

    fn combination(name: &str, parts: Vec<ParamSpec>) -> ParamSpec {
        Combination { name: name.into(), parts }
    }

    #[test]
    fn each_kind_of_part_is_told_apart() {
        assert_eq!(ParamSpec::parse("benchmark"), Builtin("benchmark".into()));
        assert_eq!(ParamSpec::parse("rigid"), Bicycle("rigid".into()));
        assert_eq!(ParamSpec::parse("jason"), Rider("jason".into()));
        assert_eq!(ParamSpec::parse("bike.toml"), File("bike.toml".into()));
        let seated = |rules: Option<&str>| Seated {
            bicycle: "rigid".into(),
            rider: "jason".into(),
            cfg: None,
            rules: rules.map(String::from),
        };
        assert_eq!(ParamSpec::parse("rigid+jason"), seated(None));
        assert_eq!(ParamSpec::parse("rigid+jason@2011"), seated(Some("2011")));
        assert_eq!(ParamSpec::parse("rigid+jason@bicycleparameters"), seated(Some("bicycleparameters")));
        assert_eq!(
            ParamSpec::parse("rigid+jason+lateral-1m"),
            combination("rigid+jason+lateral-1m", vec![seated(None), Builtin("lateral-1m".into())])
        );
        assert_eq!(
            ParamSpec::parse("gyrobike-frame+gyrobike-flywheel"),
            combination(
                "gyrobike-frame+gyrobike-flywheel",
                vec![Builtin("gyrobike-frame".into()), Builtin("gyrobike-flywheel".into())]
            )
        );
        assert_eq!(
            ParamSpec::parse("jason+rigid"),
            combination("jason+rigid", vec![Rider("jason".into()), Bicycle("rigid".into())])
        );
        assert_eq!(ParamSpec::parse("jason@2012"), File("jason@2012".into()));
    }

    #[test]
    fn yeadon_files_are_told_apart_by_what_they_hold() {
        let dir = std::env::temp_dir().join(format!("bicycle-spec-yeadon-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (meas, cfg) = (dir.join("me.txt"), dir.join("me-cfg.txt"));
        std::fs::write(&meas, "measurementconversionfactor: 0.01\nLs1L: 12.0\n").unwrap();
        std::fs::write(&cfg, "# old name\nsomersalt: 0.2\n").unwrap();
        let (meas, cfg) = (meas.to_str().unwrap(), cfg.to_str().unwrap());
        let seated = |cfg: Option<&str>, rules: Option<&str>| Seated {
            bicycle: "rigid".into(),
            rider: meas.into(),
            cfg: cfg.map(String::from),
            rules: rules.map(String::from),
        };
        assert_eq!(ParamSpec::parse(&format!("rigid+{meas}")), seated(None, None));
        assert_eq!(ParamSpec::parse(&format!("rigid+{meas}+{cfg}")), seated(Some(cfg), None));
        assert_eq!(ParamSpec::parse(&format!("rigid+{meas}@2011+{cfg}")), seated(Some(cfg), Some("2011")));
        assert_eq!(ParamSpec::parse(meas), Rider(meas.into()));
        assert_eq!(ParamSpec::parse(cfg), Configuration(cfg.into()));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_file_whose_name_has_a_plus_is_one_part() {
        let dir = std::env::temp_dir().join(format!("bicycle-spec-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a+b.toml");
        std::fs::write(&path, "").unwrap();
        let name = path.to_str().unwrap();
        assert_eq!(ParamSpec::parse(name), File(name.into()));
        std::fs::remove_file(&path).unwrap();
    }
}
