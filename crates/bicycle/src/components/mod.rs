//! What the library knows about each model component beyond its equations, one file per component
//! behind [`Component`]: the built-in parameter sets it brings, the set the chapter analyses it
//! with, and how a seated Yeadon rider becomes its parameters. What is structural (which parameters
//! are masses, inertias, switches, derived values) the model declares itself, in
//! `ModelInfo::physics`; adding a component is its file in `models/`, its file here and a line in
//! [`ALL`].

mod arms;
mod flexible_rider;
mod gyro;
mod lateral;
mod lean;
mod whipple;

use crate::params::{ParamError, ParameterSet};
use crate::rider::{BicycleGeometry, Seated};

pub use arms::arms_parameters;
pub use whipple::{check_geometry, rear_frame_point, set_rear_frame_point};

/// A model component as the analyses see it (the equations' side is `models/src/<name>.rs`).
pub trait Component: Sync {
    /// Its name in model names (`lean`).
    fn name(&self) -> &'static str;

    /// The built-in parameter sets it brings: name (as `--params` takes it) and TOML text, from
    /// `crates/bicycle/data/params/`.
    fn sets(&self) -> &'static [(&'static str, &'static str)];

    /// The whole parameter set (built-in names joined by `+`) the chapter analyses the bicycle with
    /// this component alone with.
    fn chapter_set(&self) -> &'static str;

    /// A built-in set holding only this component's own values, to join to a set of another model
    /// (the flywheel's to a leaning rider's); `None` where its values come with the bicycle it is
    /// on (a rider's).
    fn own_set(&self) -> Option<&'static str> {
        None
    }

    /// How a Yeadon rider seated on a bicycle becomes this component's parameters.
    fn rider(&self) -> RiderPart {
        RiderPart::None
    }

    /// Checks what this component's geometry must be at the nominal pitch `pitch` (the base: a
    /// positive wheelbase, mass centres above the ground); `value` gives one of its parameters by
    /// its component-local name.
    fn check(&self, value: &dyn Fn(&str) -> f64, pitch: f64) -> Result<(), ParamError> {
        let _ = (value, pitch);
        Ok(())
    }

    /// Whether [`Component::check`] checks anything (then the nominal pitch is solved for it).
    fn checks_geometry(&self) -> bool {
        false
    }

    /// Short model names that stand for a combination (`arms` for `lateral+arms`).
    fn aliases(&self) -> &'static [(&'static str, &'static str)] {
        &[]
    }
}

/// What a component makes of a seated rider.
#[derive(Clone, Copy)]
pub enum RiderPart {
    /// Nothing: the rider goes where the other components put it (the base lumps it into the rear
    /// frame).
    None,
    /// The whole parameter set of the bicycle with the rider seated, the rider's segments split
    /// between this component's bodies and the rear frame, and how (for the set's source).
    Seats {
        /// The set, from the seated rider and the bicycle's geometry.
        set: fn(&Seated, &BicycleGeometry) -> ParameterSet,
        /// What becomes of the rider's segments, as a phrase.
        how: &'static str,
    },
    /// Its rider cannot be made from Yeadon measurements.
    Unsupported,
}

/// Every component: the base first.
pub static ALL: [&dyn Component; 6] = [
    &whipple::Whipple,
    &lateral::Lateral,
    &gyro::Gyro,
    &lean::Lean,
    &flexible_rider::FlexibleRider,
    &arms::Arms,
];

/// The component called `name`.
pub fn find(name: &str) -> Option<&'static dyn Component> {
    ALL.iter().copied().find(|c| c.name() == name)
}

/// The components of a model, in its order (every name of a generated model has an entry: see the
/// test below).
pub fn of(components: &[&str]) -> Vec<&'static dyn Component> {
    components.iter().filter_map(|c| find(c)).collect()
}

/// The parameter set the chapter analyses a model of `components` with: the last component's
/// chapter set, joined with the own set of each other component whose values that set lacks
/// (`gyro+lean`: the leaning rider's set and the flywheel's).
pub fn chapter_set(components: &[&str]) -> String {
    let parts = of(components);
    let Some(last) = parts.last() else { return String::new() };
    let mut spec = last.chapter_set().to_string();
    for part in &parts[..parts.len() - 1] {
        if let Some(own) = part.own_set() {
            let lacks = crate::system::load_parameters(&spec, None)
                .is_ok_and(|set| !set.iter().any(|(k, _)| k.starts_with(&format!("{}.", part.name()))));
            if lacks {
                spec = format!("{spec}+{own}");
            }
        }
    }
    spec
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::catalogue;

    #[test]
    fn every_component_of_the_catalogue_has_an_entry() {
        for info in catalogue().iter().map(|m| m.info()) {
            for c in info.components {
                assert!(
                    find(c).is_some(),
                    "component `{c}` of model `{}` has no file in components/",
                    info.name
                );
            }
        }
    }

    #[test]
    fn every_chapter_set_fits_its_model() {
        for info in catalogue().iter().map(|m| m.info()) {
            let spec = chapter_set(info.components);
            crate::System::new(info.name, &spec, &[])
                .unwrap_or_else(|e| panic!("{}: {spec}: {e}", info.name));
        }
    }

    #[test]
    fn every_component_set_is_a_builtin_of_one_component() {
        let mut names: Vec<&str> = ALL.iter().flat_map(|c| c.sets().iter().map(|s| s.0)).collect();
        let n = names.len();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), n, "two components bring a set of the same name");
        for c in ALL {
            for part in c.chapter_set().split('+').chain(c.own_set()) {
                let known = crate::params::builtin(part).is_some()
                    || crate::rider::BUILTIN_BICYCLES.contains(&part)
                    || crate::rider::BUILTIN_RIDERS.contains(&part);
                assert!(known, "{}: `{part}` is not built in", c.name());
            }
        }
    }
}
