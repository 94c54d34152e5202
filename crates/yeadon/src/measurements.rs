//! The 95 body measurements of Yeadon (1990) (lengths, perimeters, widths, depths), the unit
//! conversion factor and the optional total mass, read from a measurement file.
//!
//! Torso levels `Ls0`..`Ls8`, left arm `La`, right arm `Lb`, left leg `Lj`, right leg `Lk`; `L` is a
//! length, `p` a perimeter, `w` a width, `d` a depth. Values are stored in metres.

use std::path::Path;

use crate::error::{did_you_mean, Problem, YeadonError};
use crate::text::assignments;

/// The 95 measurement names, in the yeadon package's order: torso (21), left arm (18), right arm
/// (18), left leg (19), right leg (19).
pub const MEASUREMENT_NAMES: [&str; 95] = [
    "Ls1L", "Ls2L", "Ls3L", "Ls4L", "Ls5L", "Ls6L", "Ls7L", "Ls8L", "Ls0p", "Ls1p", "Ls2p", "Ls3p", "Ls5p",
    "Ls6p", "Ls7p", "Ls0w", "Ls1w", "Ls2w", "Ls3w", "Ls4w", "Ls4d", //
    "La2L", "La3L", "La4L", "La5L", "La6L", "La7L", "La0p", "La1p", "La2p", "La3p", "La4p", "La5p", "La6p",
    "La7p", "La4w", "La5w", "La6w", "La7w", //
    "Lb2L", "Lb3L", "Lb4L", "Lb5L", "Lb6L", "Lb7L", "Lb0p", "Lb1p", "Lb2p", "Lb3p", "Lb4p", "Lb5p", "Lb6p",
    "Lb7p", "Lb4w", "Lb5w", "Lb6w", "Lb7w", //
    "Lj1L", "Lj3L", "Lj4L", "Lj5L", "Lj6L", "Lj8L", "Lj9L", "Lj1p", "Lj2p", "Lj3p", "Lj4p", "Lj5p", "Lj6p",
    "Lj7p", "Lj8p", "Lj9p", "Lj8w", "Lj9w", "Lj6d", //
    "Lk1L", "Lk3L", "Lk4L", "Lk5L", "Lk6L", "Lk8L", "Lk9L", "Lk1p", "Lk2p", "Lk3p", "Lk4p", "Lk5p", "Lk6p",
    "Lk7p", "Lk8p", "Lk9p", "Lk8w", "Lk9w", "Lk6d",
];

/// Name of the unit conversion factor (file units to metres).
pub const CONVERSION_FACTOR: &str = "measurementconversionfactor";
/// Name of the optional measured total mass \[kg\].
pub const TOTAL_MASS: &str = "totalmass";
/// The total mass the yeadon package writes when none was measured (its `Human.meas_mass`
/// default, saved as is by `write_measurements`): read as no total mass, as the package reads it.
pub const NO_TOTAL_MASS: f64 = -1.0;

/// Index of a measurement name in [`MEASUREMENT_NAMES`].
pub(crate) fn index_of(name: &str) -> Option<usize> {
    MEASUREMENT_NAMES.iter().position(|&n| n == name)
}

/// A complete set of the 95 measurements in metres, with where each came from (for error messages)
/// and the measured total mass, if any.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurements {
    values: [f64; 95],
    lines: [Option<usize>; 95],
    file: String,
    /// The measured total mass \[kg\]: when given, every density is scaled so the body has this mass.
    pub total_mass: Option<f64>,
}

impl Measurements {
    /// Reads a measurement file; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Measurements, YeadonError> {
        let mut values = [f64::NAN; 95];
        let mut lines = [None; 95];
        let mut factor: Option<(f64, usize)> = None;
        let mut total_mass: Option<(f64, usize)> = None;
        for a in assignments(text, file)? {
            let at = |problem| YeadonError::at(file, Some(a.line), problem);
            let duplicate = |first: usize| at(Problem::Duplicate { name: a.name.to_string(), first });
            if a.name == TOTAL_MASS && a.value == NO_TOTAL_MASS {
                continue;
            }
            if a.value <= 0.0 {
                return Err(at(Problem::NotPositive { name: a.name.to_string(), value: a.value }));
            }
            match a.name {
                CONVERSION_FACTOR => match factor {
                    Some((_, first)) => return Err(duplicate(first)),
                    None => factor = Some((a.value, a.line)),
                },
                TOTAL_MASS => match total_mass {
                    Some((_, first)) => return Err(duplicate(first)),
                    None => total_mass = Some((a.value, a.line)),
                },
                name => {
                    let Some(i) = index_of(name) else {
                        let candidates =
                            MEASUREMENT_NAMES.iter().copied().chain([CONVERSION_FACTOR, TOTAL_MASS]);
                        let hint = did_you_mean(name, candidates);
                        return Err(at(Problem::UnknownMeasurement { name: name.to_string(), hint }));
                    };
                    if let Some(first) = lines[i] {
                        return Err(duplicate(first));
                    }
                    values[i] = a.value;
                    lines[i] = Some(a.line);
                }
            }
        }
        let missing: Vec<usize> = (0..95).filter(|&i| lines[i].is_none()).collect();
        if let Some(&first) = missing.first() {
            let problem =
                Problem::Missing { name: MEASUREMENT_NAMES[first].to_string(), count: missing.len() };
            return Err(YeadonError::at(file, None, problem));
        }
        let Some((factor, _)) = factor else {
            return Err(YeadonError::at(file, None, Problem::MissingConversionFactor));
        };
        for v in &mut values {
            *v *= factor;
        }
        Ok(Measurements { values, lines, file: file.to_string(), total_mass: total_mass.map(|(m, _)| m) })
    }

    /// Reads a measurement file from disk; errors name it as `path` is written.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Measurements, YeadonError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| YeadonError::Read { file: file.clone(), reason: e.to_string() })?;
        Measurements::parse(&text, &file)
    }

    /// Builds a set from `(name, metres)` pairs naming each of the 95 measurements once; `source`
    /// names the set in errors.
    pub fn from_values(
        pairs: &[(&str, f64)],
        total_mass: Option<f64>,
        source: &str,
    ) -> Result<Measurements, YeadonError> {
        let error = |problem| YeadonError::at(source, None, problem);
        let mut values = [f64::NAN; 95];
        for &(name, value) in pairs {
            let Some(i) = index_of(name) else {
                let hint = did_you_mean(name, MEASUREMENT_NAMES);
                return Err(error(Problem::UnknownMeasurement { name: name.into(), hint }));
            };
            if !values[i].is_nan() {
                return Err(error(Problem::GivenTwice { name: name.into() }));
            }
            if !(value > 0.0 && value.is_finite()) {
                return Err(error(Problem::NotPositive { name: name.into(), value }));
            }
            values[i] = value;
        }
        if let Some(first) = values.iter().position(|v| v.is_nan()) {
            let count = values.iter().filter(|v| v.is_nan()).count();
            return Err(error(Problem::Missing { name: MEASUREMENT_NAMES[first].into(), count }));
        }
        if let Some(mass) = total_mass.filter(|m| !(*m > 0.0 && m.is_finite())) {
            return Err(error(Problem::NotPositive { name: TOTAL_MASS.into(), value: mass }));
        }
        Ok(Measurements { values, lines: [None; 95], file: source.to_string(), total_mass })
    }

    /// The measurement `name` in metres, or `None` for an unknown name.
    pub fn get(&self, name: &str) -> Option<f64> {
        index_of(name).map(|i| self.values[i])
    }

    /// Replaces measurement `name` (metres); it must be positive and finite.
    pub fn set(&mut self, name: &str, metres: f64) -> Result<(), YeadonError> {
        let Some(i) = index_of(name) else {
            let hint = did_you_mean(name, MEASUREMENT_NAMES);
            return Err(YeadonError::at(
                &self.file,
                None,
                Problem::UnknownMeasurement { name: name.into(), hint },
            ));
        };
        if !(metres > 0.0 && metres.is_finite()) {
            return Err(YeadonError::at(
                &self.file,
                None,
                Problem::NotPositive { name: name.into(), value: metres },
            ));
        }
        self.values[i] = metres;
        self.lines[i] = None;
        Ok(())
    }

    /// The measurements in [`MEASUREMENT_NAMES`] order, in metres.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        MEASUREMENT_NAMES.iter().copied().zip(self.values.iter().copied())
    }

    /// The file the measurements came from, as it names them in errors.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The line measurement `name` was read from, if it came from a file.
    pub fn line(&self, name: &str) -> Option<usize> {
        index_of(name).and_then(|i| self.lines[i])
    }

    /// The same body with every left and right limb measurement replaced by the mean of the two (the
    /// yeadon package's default `symmetric=True`). Torso measurements are unchanged.
    pub fn averaged(&self) -> Measurements {
        let mut out = self.clone();
        for (i, name) in MEASUREMENT_NAMES.iter().enumerate() {
            if let Some(partner) = mirror_name(name) {
                let j = index_of(&partner).expect("every limb measurement has a partner");
                out.values[i] = 0.5 * (self.values[i] + self.values[j]);
            }
        }
        out
    }
}

/// The other side's name of a limb measurement (`La4p` <-> `Lb4p`, `Lj6d` <-> `Lk6d`), `None` for
/// the torso.
pub fn mirror_name(name: &str) -> Option<String> {
    let mut chars: Vec<char> = name.chars().collect();
    let other = match chars.get(1)? {
        'a' => 'b',
        'b' => 'a',
        'j' => 'k',
        'k' => 'j',
        _ => return None,
    };
    chars[1] = other;
    Some(chars.into_iter().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every measurement set to `value` in file units, with factor 0.01, in the current form.
    fn all(value: f64) -> String {
        let mut text = String::from("measurementconversionfactor: 0.01\n");
        for name in MEASUREMENT_NAMES {
            text.push_str(&format!("{name}: {value}\n"));
        }
        text
    }

    #[test]
    fn names_are_95_and_distinct() {
        let mut names = MEASUREMENT_NAMES.to_vec();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), 95);
    }

    #[test]
    fn converts_units_and_keeps_total_mass() {
        let m = Measurements::parse(&format!("totalmass: 70\n{}", all(10.0)), "m.txt").unwrap();
        assert!((m.get("Ls3p").unwrap() - 0.1).abs() < 1e-15);
        assert_eq!(m.total_mass, Some(70.0));
        assert_eq!(m.line("Ls1L"), Some(3));
    }

    #[test]
    fn averaging_pairs_left_and_right() {
        let text = all(10.0).replace("La4p: 10", "La4p: 12");
        let m = Measurements::parse(&text, "m.txt").unwrap().averaged();
        assert_eq!(m.get("La4p"), m.get("Lb4p"));
        assert!((m.get("La4p").unwrap() - 0.11).abs() < 1e-15);
        assert_eq!(mirror_name("Lk6d").as_deref(), Some("Lj6d"));
        assert_eq!(mirror_name("Ls4d"), None);
    }
}
