//! Riders: a Yeadon body (measurements and options) with the configuration file that gives its
//! hunch (somersault) on a bicycle. The built-in riders are those of BicycleParameters.

use std::path::Path;

use yeadon::{Configuration, Measurements, Options};

use super::error::RiderError;

/// The built-in riders.
pub use crate::data::BUILTIN_RIDERS;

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
    /// Density set, symmetry and emulation of the yeadon package.
    pub options: Options,
}

impl Rider {
    /// A built-in rider with its default configuration: `jason` (hunched for `rigid`), `charlie`
    /// (`rigidcl`), `child` (`gyro`).
    pub fn builtin(name: &str) -> Result<Rider, RiderError> {
        let (meas, meas_file, cfg, cfg_file) = match name {
            "jason" => (
                include_str!("../../data/riders/JasonYeadonMeas.txt"),
                "JasonYeadonMeas.txt",
                include_str!("../../data/riders/JasonRigidYeadonCFG.txt"),
                "JasonRigidYeadonCFG.txt",
            ),
            "charlie" => (
                include_str!("../../data/riders/CharlieYeadonMeas.txt"),
                "CharlieYeadonMeas.txt",
                include_str!("../../data/riders/CharlieRigidclYeadonCFG.txt"),
                "CharlieRigidclYeadonCFG.txt",
            ),
            "child" => (
                include_str!("../../data/riders/ChildYeadonMeas.txt"),
                "ChildYeadonMeas.txt",
                include_str!("../../data/riders/ChildGyroYeadonCFG.txt"),
                "ChildGyroYeadonCFG.txt",
            ),
            _ => {
                return Err(RiderError::UnknownRider {
                    name: crate::limits::clip(name),
                    known: BUILTIN_RIDERS.join(", "),
                })
            }
        };
        Rider::from_text(name, meas, meas_file, cfg, cfg_file)
    }

    /// Jason's configuration for the Browser bicycle (`JasonBrowserYeadonCFG.txt`, hunch 0.175 rad).
    pub fn jason_on_browser() -> Result<Rider, RiderError> {
        let cfg = include_str!("../../data/riders/JasonBrowserYeadonCFG.txt");
        Ok(Rider::builtin("jason")?
            .with_configuration(Configuration::parse(cfg, "JasonBrowserYeadonCFG.txt")?))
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
            options: Options::default(),
        })
    }

    /// A rider from a measurement file and a configuration file, named after the measurement file.
    pub fn from_files(
        measurements: impl AsRef<Path>,
        configuration: impl AsRef<Path>,
    ) -> Result<Rider, RiderError> {
        let path = measurements.as_ref();
        let name =
            path.file_stem().map_or_else(|| path.display().to_string(), |s| s.to_string_lossy().into_owned());
        Ok(Rider {
            name,
            measurements: Measurements::from_file(path)?,
            configuration: Configuration::from_file(configuration)?,
            options: Options::default(),
        })
    }

    /// A built-in rider by name or a measurement file, with its configuration: the file `cfg` if
    /// given; otherwise a built-in rider's own configuration for `bicycle` (Jason has one for `rigid`
    /// and one for `browser`) or its default one, and for a measurement file the zero configuration.
    pub fn load(name_or_file: &str, cfg: Option<&str>, bicycle: Option<&str>) -> Result<Rider, RiderError> {
        let rider = if BUILTIN_RIDERS.contains(&name_or_file) {
            match (name_or_file, bicycle) {
                ("jason", Some("browser")) => Rider::jason_on_browser()?,
                _ => Rider::builtin(name_or_file)?,
            }
        } else {
            let path = Path::new(name_or_file);
            if !path.exists() {
                return Err(RiderError::UnknownRider {
                    name: crate::limits::clip(name_or_file),
                    known: BUILTIN_RIDERS.join(", "),
                });
            }
            let name = path
                .file_stem()
                .map_or_else(|| name_or_file.to_string(), |s| s.to_string_lossy().into_owned());
            Rider {
                name,
                measurements: Measurements::parse(&read(name_or_file)?, name_or_file)?,
                configuration: Configuration::zero(),
                options: Options::default(),
            }
        };
        Ok(match cfg {
            Some(file) => rider.with_configuration(Configuration::parse(&read(file)?, file)?),
            None => rider,
        })
    }

    /// The same rider with other body options (density set, symmetry, emulation).
    pub fn with_options(self, options: Options) -> Rider {
        Rider { options, ..self }
    }

    /// The same rider with another configuration (another hunch).
    pub fn with_configuration(self, configuration: Configuration) -> Rider {
        Rider { configuration, ..self }
    }
}

/// A measurement or configuration file's text (at most `crate::limits::MAX_FILE_BYTES`).
fn read(file: &str) -> Result<String, RiderError> {
    crate::limits::read_file(Path::new(file))
        .map_err(|e| RiderError::Geometry { file: file.to_string(), problem: format!("cannot be read: {e}") })
}
