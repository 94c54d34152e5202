//! What `--params` names, parsed once by the one parser of its grammar: a built-in set, a file, a
//! built-in bicycle, a built-in bicycle with a built-in rider seated on it (`rigid+jason`, or
//! `rigid+jason@2011` with the 2011 seating rules), or parts of these joined by `+`, a later part
//! winning where two overlap (`rigid+jason+lateral-1m`). A file path is taken whole, `+` and all,
//! where such a file exists. Python builds the same [`ParamSpec`] with sets made from dicts.

use std::path::Path;

use super::builtin::builtin;
use super::set::ParameterSet;
use crate::data::{BUILTIN_BICYCLES, BUILTIN_RIDERS};

/// A parameter set as named. Loading a set from it is `params` (built-in sets and files) and
/// `crate::system::load_parameters` (bicycles and seated riders).
#[derive(Clone, Debug, PartialEq)]
pub enum ParamSpec {
    /// A built-in set (`benchmark`).
    Builtin(String),
    /// A file as named: Moore-form TOML (`.toml`) or a BicycleParameters benchmark text file; a
    /// name that is neither built in nor a file is taken for a file that is not there.
    File(String),
    /// A built-in bicycle's geometry without a rider (`rigid`).
    Bicycle(String),
    /// A built-in rider seated on a built-in bicycle; `rules` names the seating rules (`2011`)
    /// where they are not today's.
    Seated {
        /// The bicycle.
        bicycle: String,
        /// The rider.
        rider: String,
        /// `Some("2011")` for BicycleParameters' 2011 seating rules.
        rules: Option<String>,
    },
    /// A built-in rider with no bicycle before it to sit on (an error when loaded).
    Rider(String),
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
            return ParamSpec::part(text, None);
        }
        let pieces: Vec<&str> = text.split('+').collect();
        let mut parts = Vec::new();
        let mut i = 0;
        while i < pieces.len() {
            let next = pieces.get(i + 1).copied().and_then(rider_with_rules);
            if BUILTIN_BICYCLES.contains(&pieces[i]) && next.is_some() {
                parts.push(ParamSpec::part(pieces[i], next));
                i += 2;
            } else {
                parts.push(ParamSpec::part(pieces[i], None));
                i += 1;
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
            | ParamSpec::Rider(name) => name.clone(),
            ParamSpec::Seated { bicycle, rider, rules } => {
                format!("{bicycle}+{rider}{}", rules.as_deref().map_or(String::new(), |r| format!("@{r}")))
            }
            ParamSpec::Set(set) => set.name.clone(),
            ParamSpec::Combination { name, .. } => name.clone(),
        }
    }

    /// One part: what `name` is, or a bicycle with the rider `seated` on it.
    fn part(name: &str, seated: Option<(String, Option<String>)>) -> ParamSpec {
        if let Some((rider, rules)) = seated {
            return ParamSpec::Seated { bicycle: name.to_string(), rider, rules };
        }
        if builtin(name).is_some() {
            ParamSpec::Builtin(name.to_string())
        } else if Path::new(name).exists() {
            ParamSpec::File(name.to_string())
        } else if BUILTIN_BICYCLES.contains(&name) {
            ParamSpec::Bicycle(name.to_string())
        } else if rider_with_rules(name).is_some() {
            ParamSpec::Rider(name.to_string())
        } else {
            ParamSpec::File(name.to_string())
        }
    }
}

/// A built-in rider's name with its seating rules (`jason`, `jason@2011`), if `text` is one.
fn rider_with_rules(text: &str) -> Option<(String, Option<String>)> {
    let (name, rules) = match text.split_once('@') {
        Some((name, "2011")) => (name, Some("2011".to_string())),
        _ => (text, None),
    };
    BUILTIN_RIDERS.contains(&name).then(|| (name.to_string(), rules))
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
            rules: rules.map(String::from),
        };
        assert_eq!(ParamSpec::parse("rigid+jason"), seated(None));
        assert_eq!(ParamSpec::parse("rigid+jason@2011"), seated(Some("2011")));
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
