//! Riders: a Yeadon body (measurements and options) with the configuration that gives its hunch
//! (somersault) on a bicycle. The built-in riders are those of BicycleParameters, each with the
//! configuration files it has for particular bicycles; on any other bicycle the hunch is chosen when
//! the rider is seated ([`Hunch::Default`]).

use std::path::Path;

use yeadon::{Configuration, Measurements, Options};

use super::error::RiderError;

/// The built-in riders.
pub use crate::data::BUILTIN_RIDERS;

/// Where a rider's hunch (the configuration's somersault) comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum Hunch {
    /// The configuration as given, from the named file.
    Configured(String),
    /// Chosen when seated: the hunch that bends the elbows by
    /// [`DEFAULT_ELBOW_FLEXION`](super::DEFAULT_ELBOW_FLEXION) with the hands on the grips (the
    /// configuration's other angles kept), for a rider with no configuration file for the bicycle.
    Default,
}

/// A rider: body measurements, the configuration whose torso angles (somersault = hunch) are kept
/// when seated, and how to build the body.
#[derive(Clone, Debug, PartialEq)]
pub struct Rider {
    /// Name used in messages, e.g. `jason`.
    pub name: String,
    /// The 95 Yeadon measurements and the total mass.
    pub measurements: Measurements,
    /// The configuration file's angles; seating keeps its somersault, tilt, twist and spine angles
    /// and solves the arm and leg angles.
    pub configuration: Configuration,
    /// Whether seating keeps the configuration's hunch or chooses one.
    pub hunch: Hunch,
    /// Density set, symmetry and emulation of the yeadon package.
    pub options: Options,
}

/// A built-in rider's files: the measurements and the configurations for bicycles, each
/// `(bicycle, text, file name)`, the first the rider's own (used when it is not on a bicycle).
struct BuiltinRider {
    name: &'static str,
    measurements: (&'static str, &'static str),
    configurations: &'static [(&'static str, &'static str, &'static str)],
}

macro_rules! rider_file {
    ($file:literal) => {
        (include_str!(concat!("../../data/riders/", $file)), $file)
    };
}

macro_rules! configuration {
    ($bicycle:literal, $file:literal) => {
        ($bicycle, include_str!(concat!("../../data/riders/", $file)), $file)
    };
}

/// moorepants/BicycleParameters@e061bc9:data/riders/<Rider>/RawData (see `data/riders/README.md`).
const BUILTINS: [BuiltinRider; 7] = [
    BuiltinRider { name: "aurelia", measurements: rider_file!("AureliaYeadonMeas.txt"), configurations: &[] },
    BuiltinRider {
        name: "charlie",
        measurements: rider_file!("CharlieYeadonMeas.txt"),
        configurations: &[configuration!("rigidcl", "CharlieRigidclYeadonCFG.txt")],
    },
    BuiltinRider {
        name: "child",
        measurements: rider_file!("ChildYeadonMeas.txt"),
        configurations: &[configuration!("gyro", "ChildGyroYeadonCFG.txt")],
    },
    BuiltinRider { name: "chris", measurements: rider_file!("ChrisYeadonMeas.txt"), configurations: &[] },
    BuiltinRider {
        name: "jason",
        measurements: rider_file!("JasonYeadonMeas.txt"),
        configurations: &[
            configuration!("rigid", "JasonRigidYeadonCFG.txt"),
            configuration!("balanceassistv1", "JasonBalanceassistv1YeadonCFG.txt"),
            configuration!("browser", "JasonBrowserYeadonCFG.txt"),
            configuration!("browserins", "JasonBrowserinsYeadonCFG.txt"),
            configuration!("stratos", "JasonStratosYeadonCFG.txt"),
        ],
    },
    BuiltinRider {
        name: "luke",
        measurements: rider_file!("LukeYeadonMeas.txt"),
        configurations: &[configuration!("rigidcl", "LukeRigidclYeadonCFG.txt")],
    },
    BuiltinRider { name: "mont", measurements: rider_file!("MontYeadonMeas.txt"), configurations: &[] },
];

impl Rider {
    /// A built-in rider with its own configuration (Jason's for the Rigid, Charlie's and Luke's for
    /// the Rigidcl, the child's for the Gyro); Aurelia, Chris and Mont have none, so they stand in
    /// the zero configuration and are seated with the default hunch.
    pub fn builtin(name: &str) -> Result<Rider, RiderError> {
        Rider::builtin_for(name, None)
    }

    /// A built-in rider for the bicycle named `bicycle` (a built-in's name, or a bicycle file's, in
    /// any case: `Rigid`): with its configuration file for that bicycle where it has one, else its
    /// own configuration with the hunch chosen when seated ([`Hunch::Default`]).
    pub fn builtin_for(name: &str, bicycle: Option<&str>) -> Result<Rider, RiderError> {
        let Some(b) = BUILTINS.iter().find(|b| b.name == name) else {
            return Err(RiderError::UnknownRider {
                name: crate::limits::clip(name),
                known: BUILTIN_RIDERS.join(", "),
            });
        };
        let (text, file) = b.measurements;
        let measurements = Measurements::parse(text, file)?;
        let own = bicycle
            .map_or(b.configurations.first(), |bicycle| b.configurations.iter().find(|c| c.0 == bicycle));
        let (configuration, hunch) = match own {
            Some((_, text, file)) => (Configuration::parse(text, file)?, Hunch::Configured(file.to_string())),
            None => {
                let home = b.configurations.first().map(|(_, text, file)| Configuration::parse(text, file));
                (home.transpose()?.unwrap_or_else(Configuration::zero), Hunch::Default)
            }
        };
        Ok(Rider { name: name.to_string(), measurements, configuration, hunch, options: Options::default() })
    }

    /// The bicycles a built-in rider has a configuration file for (BicycleParameters can seat it on
    /// those only).
    pub fn configured_bicycles(name: &str) -> Vec<&'static str> {
        BUILTINS
            .iter()
            .filter(|b| b.name == name)
            .flat_map(|b| b.configurations.iter().map(|c| c.0))
            .collect()
    }

    /// A rider from the text of a measurement file and a configuration file; the names are used in
    /// errors.
    pub fn from_text(
        name: &str,
        measurements: &str,
        measurements_file: &str,
        configuration: &str,
        configuration_file: &str,
    ) -> Result<Rider, RiderError> {
        Ok(Rider {
            name: name.to_string(),
            measurements: Measurements::parse(measurements, measurements_file)?,
            configuration: Configuration::parse(configuration, configuration_file)?,
            hunch: Hunch::Configured(configuration_file.to_string()),
            options: Options::default(),
        })
    }

    /// A rider from the text of a measurement file alone (`file` names it, and its stem the rider),
    /// seated with the default hunch. Nothing is read from the file system.
    pub fn from_measurement_text(text: &str, file: &str) -> Result<Rider, RiderError> {
        Ok(Rider {
            name: stem(Path::new(file)),
            measurements: Measurements::parse(text, file)?,
            configuration: Configuration::zero(),
            hunch: Hunch::Default,
            options: Options::default(),
        })
    }

    /// A rider from a measurement file and a configuration file, named after the measurement file.
    pub fn from_files(
        measurements: impl AsRef<Path>,
        configuration: impl AsRef<Path>,
    ) -> Result<Rider, RiderError> {
        let (path, cfg) = (measurements.as_ref(), configuration.as_ref());
        Ok(Rider {
            name: stem(path),
            measurements: Measurements::from_file(path)?,
            configuration: Configuration::from_file(cfg)?,
            hunch: Hunch::Configured(cfg.display().to_string()),
            options: Options::default(),
        })
    }

    /// A built-in rider by name or a measurement file, for the bicycle named `bicycle`:
    /// with the configuration file `cfg` if given; otherwise a built-in rider's configuration for
    /// that bicycle where it has one ([`Rider::builtin_for`]), and else the default hunch (a
    /// measurement file stands in the zero configuration).
    pub fn load(name_or_file: &str, cfg: Option<&str>, bicycle: Option<&str>) -> Result<Rider, RiderError> {
        let rider = if BUILTIN_RIDERS.contains(&name_or_file) {
            Rider::builtin_for(name_or_file, bicycle)?
        } else {
            let path = Path::new(name_or_file);
            if !path.exists() {
                return Err(RiderError::UnknownRider {
                    name: crate::limits::clip(name_or_file),
                    known: BUILTIN_RIDERS.join(", "),
                });
            }
            Rider {
                name: stem(path),
                measurements: Measurements::parse(&read(name_or_file)?, name_or_file)?,
                configuration: Configuration::zero(),
                hunch: Hunch::Default,
                options: Options::default(),
            }
        };
        Ok(match cfg {
            Some(file) => Rider {
                hunch: Hunch::Configured(file.to_string()),
                ..rider.with_configuration(Configuration::parse(&read(file)?, file)?)
            },
            None => rider,
        })
    }

    /// The same rider with other body options (density set, symmetry, emulation).
    pub fn with_options(self, options: Options) -> Rider {
        Rider { options, ..self }
    }

    /// The same rider with another configuration, whose hunch is kept when seated.
    pub fn with_configuration(self, configuration: Configuration) -> Rider {
        let hunch = match self.hunch {
            Hunch::Default => Hunch::Configured("a configuration given in code".to_string()),
            given => given,
        };
        Rider { configuration, hunch, ..self }
    }
}

/// A file's name without its extension, for a rider's name.
fn stem(path: &Path) -> String {
    path.file_stem().map_or_else(|| path.display().to_string(), |s| s.to_string_lossy().into_owned())
}

/// A measurement or configuration file's text (at most `crate::limits::MAX_FILE_BYTES`).
fn read(file: &str) -> Result<String, RiderError> {
    crate::limits::read_file(Path::new(file))
        .map_err(|e| RiderError::Geometry { file: file.to_string(), problem: format!("cannot be read: {e}") })
}
