//! The 21 joint angles that pose the body, read from a configuration file.
//!
//! Each joint is a body-fixed x-y-z (1-2-3) rotation of the child segment relative to its parent
//! (pelvis relative to the Yeadon frame: `somersault`, `tilt`, `twist`). Angles missing from a file
//! are zero.
//!
//! **Old names.** Files may use the names of yeadon before 1.1 (2014). What an old name means depends
//! on the yeadon version the file was written for, which the file's form tells:
//! - `name: value` (YAML, read by yeadon 1.0 and later): the names were corrected in yeadon 1.1
//!   (commit d54a60e, 2014-01-05) without changing any computation, so an old name is a pure rename
//!   (`A1A2flexion: -0.5` is `A1A2extension: -0.5`), exactly as yeadon 1.1-1.5 read them (yeadon
//!   2.0 dropped the old names and rejects them).
//! - `name = value` (read by yeadon 0.8-0.95, 2011-2012, the dissertation's files): yeadon 1.0
//!   (April 2013, "the rotations now match Yeadon's definitions") had already changed the sense of
//!   several angles under their old names. Such a file is read with the 0.8 sense, derived from the 0.8
//!   segment rotations: `CA1elevation`, `CA1abduction`, `CB1elevation`, `CB1rotation`, `A1A2flexion`,
//!   `B1B2flexion`, `PJ1flexion`, `PJ1abduction` and `PK1flexion` change sign; the others keep it.
//!   Yeadon 0.8's `TClateralSpinalFlexion` bent the chest sideways (about y), which the current
//!   model has no angle for, and it composed pelvis-thorax and hip rotations in the other order; such
//!   values are rejected rather than silently mis-posed.

use std::f64::consts::PI;
use std::path::Path;

use crate::error::{did_you_mean, Problem, YeadonError};
use crate::text::{assignments, Separator};

/// The 21 joint angles, current names, in the yeadon package's order.
pub const ANGLE_NAMES: [&str; 21] = [
    "somersault",
    "tilt",
    "twist",
    "PTsagittalFlexion",
    "PTbending",
    "TCspinalTorsion",
    "TCsagittalSpinalFlexion",
    "CA1extension",
    "CA1adduction",
    "CA1rotation",
    "CB1extension",
    "CB1abduction",
    "CB1rotation",
    "A1A2extension",
    "B1B2extension",
    "PJ1extension",
    "PJ1adduction",
    "PK1extension",
    "PK1abduction",
    "J1J2flexion",
    "K1K2flexion",
];

/// The range each angle must lie in \[rad\] (the yeadon package's `CFGbounds`).
const RANGES: [(f64, f64); 21] = [
    (-PI, PI),
    (-PI, PI),
    (-PI, PI),
    (-PI / 2.0, PI),
    (-PI / 2.0, PI / 2.0),
    (-PI / 2.0, PI / 2.0),
    (-PI / 2.0, PI / 2.0),
    (-PI, PI / 2.0),
    (-3.0 * PI / 2.0, PI / 2.0),
    (-PI, PI),
    (-PI, PI / 2.0),
    (-PI / 2.0, 3.0 * PI / 2.0),
    (-PI, PI),
    (-PI, 0.0),
    (-PI, 0.0),
    (-PI, PI / 2.0),
    (-PI / 2.0, PI / 2.0),
    (-PI, PI / 2.0),
    (-PI / 2.0, PI / 2.0),
    (0.0, PI),
    (0.0, PI),
];

/// Old names: (old, current, sign in a yeadon 0.8-0.95 `name = value` file). In `name: value` files
/// every sign is +1 (yeadon 1.0 meaning). `TClateralSpinalFlexion` is special-cased: see the module doc.
const OLD_NAMES: [(&str, &str, f64); 11] = [
    ("somersalt", "somersault", 1.0),
    ("PTfrontalFlexion", "PTbending", 1.0),
    ("TClateralSpinalFlexion", "TCsagittalSpinalFlexion", 1.0),
    ("CA1elevation", "CA1extension", -1.0),
    ("CA1abduction", "CA1adduction", -1.0),
    ("CB1elevation", "CB1extension", -1.0),
    ("A1A2flexion", "A1A2extension", -1.0),
    ("B1B2flexion", "B1B2extension", -1.0),
    ("PJ1flexion", "PJ1extension", -1.0),
    ("PJ1abduction", "PJ1adduction", -1.0),
    ("PK1flexion", "PK1extension", -1.0),
];

/// Current names whose sense differs in a yeadon 0.8-0.95 file (same name then and now).
const SIGN_CHANGED_SAME_NAME: [&str; 1] = ["CB1rotation"];

/// Pairs a yeadon 0.8-0.95 file may not set both of: 0.8 composed them in the opposite order.
const OLD_ORDER_PAIRS: [(&str, &str); 3] = [
    ("PTsagittalFlexion", "PTfrontalFlexion"),
    ("PJ1flexion", "PJ1abduction"),
    ("PK1flexion", "PK1abduction"),
];

/// Index of a current angle name.
pub(crate) fn index_of(name: &str) -> Option<usize> {
    ANGLE_NAMES.iter().position(|&n| n == name)
}

/// The current name an old (pre-2014) name stands for, if `name` is one.
pub fn current_name(name: &str) -> Option<&'static str> {
    OLD_NAMES.iter().find(|(old, _, _)| *old == name).map(|(_, new, _)| *new)
}

/// The range `[low, high]` \[rad\] of angle `name` (current name), if it is one.
pub fn range(name: &str) -> Option<(f64, f64)> {
    index_of(name).map(|i| RANGES[i])
}

/// The 21 joint angles \[rad\] in the current sense.
#[derive(Clone, Debug, PartialEq)]
pub struct Configuration {
    angles: [f64; 21],
}

impl Default for Configuration {
    fn default() -> Self {
        Configuration::zero()
    }
}

impl Configuration {
    /// All angles zero: standing upright, arms and legs hanging, facing -y.
    pub fn zero() -> Configuration {
        Configuration { angles: [0.0; 21] }
    }

    /// Reads a configuration file (see the module doc for old names); `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Configuration, YeadonError> {
        let mut cfg = Configuration::zero();
        let mut seen: [Option<usize>; 21] = [None; 21];
        // Values written with old names in the 0.8 form, for the composition-order check.
        let mut old_form: Vec<(&str, f64, usize)> = Vec::new();
        for a in assignments(text, file)? {
            let at = |problem| YeadonError::at(file, Some(a.line), problem);
            let old_era = a.separator == Separator::Equals;
            let (current, sign) = if let Some(i) = index_of(a.name) {
                let flip = old_era && SIGN_CHANGED_SAME_NAME.contains(&a.name);
                (ANGLE_NAMES[i], if flip { -1.0 } else { 1.0 })
            } else if let Some(&(_, new, old_sign)) = OLD_NAMES.iter().find(|(old, _, _)| *old == a.name) {
                (new, if old_era { old_sign } else { 1.0 })
            } else {
                let candidates = ANGLE_NAMES.iter().chain(OLD_NAMES.iter().map(|(old, _, _)| old)).copied();
                let hint = did_you_mean(a.name, candidates);
                return Err(at(Problem::UnknownAngle { name: a.name.to_string(), hint }));
            };
            if old_era {
                if a.name == "TClateralSpinalFlexion" {
                    if a.value != 0.0 {
                        let reason =
                            "yeadon 0.8 bent the chest sideways (about y) at the thorax-chest joint, \
                                      and the current model has no such rotation";
                        return Err(at(Problem::NoEquivalent {
                            name: a.name.into(),
                            value: a.value,
                            reason,
                        }));
                    }
                    continue;
                }
                if let Some((first, second)) =
                    OLD_ORDER_PAIRS.iter().find(|(p, q)| *p == a.name || *q == a.name)
                {
                    let other = if *first == a.name { second } else { first };
                    if a.value != 0.0 {
                        if let Some(&(_, _, line)) = old_form.iter().find(|(n, v, _)| n == other && *v != 0.0)
                        {
                            return Err(at(Problem::OldCompositionOrder {
                                name: a.name.into(),
                                other: (*other).into(),
                                other_line: line,
                            }));
                        }
                    }
                    old_form.push((a.name, a.value, a.line));
                }
            }
            let i = index_of(current).expect("old names map to current names");
            if let Some(first) = seen[i] {
                return Err(at(Problem::Duplicate { name: a.name.to_string(), first }));
            }
            seen[i] = Some(a.line);
            let value = sign * a.value;
            let shown = if a.name == current {
                current.to_string()
            } else {
                format!("{} (read as {current})", a.name)
            };
            check_range(i, value, &shown).map_err(at)?;
            cfg.angles[i] = value;
        }
        Ok(cfg)
    }

    /// Reads a configuration file from disk; errors name it as `path` is written.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Configuration, YeadonError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| YeadonError::Read { file: file.clone(), reason: e.to_string() })?;
        Configuration::parse(&text, &file)
    }

    /// Angle `name` \[rad\] (current name), or `None` for an unknown name.
    pub fn get(&self, name: &str) -> Option<f64> {
        index_of(name).map(|i| self.angles[i])
    }

    /// Sets angle `name` (current name) to `value` \[rad\], which must lie in its range.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), YeadonError> {
        let Some(i) = index_of(name) else {
            let hint = did_you_mean(name, ANGLE_NAMES);
            return Err(YeadonError::at(
                "configuration",
                None,
                Problem::UnknownAngle { name: name.into(), hint },
            ));
        };
        check_range(i, value, name).map_err(|p| YeadonError::at("configuration", None, p))?;
        self.angles[i] = value;
        Ok(())
    }

    /// Sets angle `name` without checking its range (for a solver's intermediate iterates); unknown
    /// names are ignored.
    pub fn set_unchecked(&mut self, name: &str, value: f64) {
        if let Some(i) = index_of(name) {
            self.angles[i] = value;
        }
    }

    /// The angles in [`ANGLE_NAMES`] order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        ANGLE_NAMES.iter().copied().zip(self.angles.iter().copied())
    }

    /// The angle at index `i` of [`ANGLE_NAMES`].
    pub(crate) fn at_index(&self, i: usize) -> f64 {
        self.angles[i]
    }
}

/// `Ok` if angle `i` may take `value`; `shown` is how the message names it.
fn check_range(i: usize, value: f64, shown: &str) -> Result<(), Problem> {
    let (low, high) = RANGES[i];
    if value.is_finite() && (low..=high).contains(&value) {
        Ok(())
    } else {
        Err(Problem::AngleOutOfRange { name: shown.to_string(), value, low, high })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(text: &str, expected: &[(&str, f64)]) {
        let cfg = Configuration::parse(text, "cfg.txt").unwrap();
        for (name, value) in cfg.iter() {
            let want = expected.iter().find(|(n, _)| *n == name).map_or(0.0, |(_, v)| *v);
            assert_eq!(value, want, "{name}");
        }
    }

    fn check_error(text: &str, message: &str) {
        assert_eq!(Configuration::parse(text, "cfg.txt").unwrap_err().to_string(), message);
    }

    #[test]
    fn current_names_and_defaults() {
        check("somersault: 0.28\nJ1J2flexion: 1.2\n", &[("somersault", 0.28), ("J1J2flexion", 1.2)]);
        check("", &[]);
    }

    #[test]
    fn old_names_in_yaml_files_are_renames() {
        check(
            "somersalt: 0.1\nA1A2flexion: -0.5\nCA1elevation: 0.2\n",
            &[("somersault", 0.1), ("A1A2extension", -0.5), ("CA1extension", 0.2)],
        );
    }

    #[test]
    fn old_names_in_equals_files_have_the_yeadon_0_8_sense() {
        check(
            "somersalt=0.1\nA1A2flexion=0.5\nCA1elevation=0.2\nCB1rotation=0.3\nPK1abduction=0.1\n",
            &[
                ("somersault", 0.1),
                ("A1A2extension", -0.5),
                ("CA1extension", -0.2),
                ("CB1rotation", -0.3),
                ("PK1abduction", 0.1),
            ],
        );
    }

    #[test]
    fn yeadon_0_8_angles_without_an_equivalent() {
        check("TClateralSpinalFlexion=0.0\n", &[]);
        check_error(
            "TClateralSpinalFlexion=0.1\n",
            "cfg.txt line 1: `TClateralSpinalFlexion` = 0.1 has no equivalent in the current model: yeadon 0.8 bent \
             the chest sideways (about y) at the thorax-chest joint, and the current model has no such rotation",
        );
        check_error(
            "PJ1flexion=0.5\nPJ1abduction=0.1\n",
            "cfg.txt line 2: `PJ1abduction` and `PJ1flexion` (line 1) are both nonzero; yeadon 0.8-0.95 composed them \
             in the opposite order, so the current model cannot express the pair exactly",
        );
    }

    #[test]
    fn bad_names_duplicates_and_ranges() {
        check_error(
            "somersaultt: 0\n",
            "cfg.txt line 1: `somersaultt` is not a Yeadon joint angle (did you mean `somersault`?)",
        );
        check_error(
            "somersault: 0\nsomersalt: 1\n",
            "cfg.txt line 2: `somersalt` is given a second time (first on line 1)",
        );
        check_error(
            "A1A2extension: 0.5\n",
            "cfg.txt line 1: `A1A2extension` = 0.5 rad is outside its range [-3.1416, 0.0000] rad",
        );
        check_error(
            "A1A2flexion=-0.5\n",
            "cfg.txt line 1: `A1A2flexion (read as A1A2extension)` = 0.5 rad is outside its range [-3.1416, 0.0000] rad",
        );
    }

    #[test]
    fn set_checks_names_and_ranges() {
        let mut cfg = Configuration::zero();
        cfg.set("K1K2flexion", 1.0).unwrap();
        assert_eq!(cfg.get("K1K2flexion"), Some(1.0));
        assert!(cfg.set("K1K2flexion", -0.1).is_err());
        assert!(cfg.set("kneeflexion", 0.1).is_err());
        assert_eq!(current_name("PTfrontalFlexion"), Some("PTbending"));
        assert_eq!(range("J1J2flexion"), Some((0.0, PI)));
    }
}
