//! The generated models (the `generated` crate, written by `cargo xtask generate`) and their catalogue.

use crate::error::BicycleError;
pub use generated::*;
use kane_runtime::Model;

/// Every generated model, in catalogue order.
pub fn catalogue() -> &'static [&'static dyn Model] {
    CATALOGUE
}

/// Short names of the chapter's models that are combinations: its arms model has the lateral force.
pub const ALIASES: [(&str, &str); 1] = [("arms", "lateral+arms")];

/// The parameter set the chapter analyses each catalogue model with (combinations join their
/// parts' sets), for benchmarks and tests that go through the whole catalogue.
pub const CHAPTER_SETS: [(&str, &str); 10] = [
    ("whipple", "benchmark"),
    ("lateral", "benchmark+lateral-1m"),
    ("gyro", "gyrobike"),
    ("lean", "browser-jason-lean"),
    ("flexible_rider", "delorenzo"),
    ("gyro+lean", "browser-jason-lean+gyrobike-flywheel"),
    ("lateral+lean", "browser-jason-lean+lateral-1m"),
    ("lateral+gyro", "gyrobike+lateral-1m"),
    ("lateral+flexible_rider", "delorenzo+lateral-1m"),
    ("lateral+arms", "rigid+jason"),
];

/// The model called `name`, if there is one: a catalogue name or an alias, or the same components
/// in any order (a model is a set of components: `lean+gyro` is `gyro+lean`, and the base
/// `whipple` may be named among them).
pub fn find(name: &str) -> Option<&'static dyn Model> {
    let name = ALIASES.iter().find(|a| a.0 == name).map_or(name, |a| a.1);
    let wanted = extensions(name.split('+').map(str::trim));
    catalogue().iter().copied().find(|m| {
        let info = m.info();
        info.name == name || extensions(info.components.iter().copied()) == wanted
    })
}

/// The model called `name` (see [`find`]), or one sentence saying why there is none: a name that
/// is not a model, or components that the catalogue does not combine, with how to add them.
pub fn lookup(name: &str) -> Result<&'static dyn Model, BicycleError> {
    find(name).ok_or_else(|| {
        let known = catalogue().iter().map(|m| m.info().name).collect::<Vec<_>>().join(", ");
        let components: Vec<&str> =
            catalogue().iter().flat_map(|m| m.info().components.iter().copied()).collect();
        let parts: Vec<&str> = name.split('+').map(str::trim).collect();
        let distinct = parts.iter().enumerate().all(|(i, p)| !parts[..i].contains(p));
        if parts.len() > 1 && distinct && parts.iter().all(|p| components.contains(p)) {
            BicycleError::UncataloguedModel { name: crate::limits::clip(name), known }
        } else {
            BicycleError::UnknownModel { name: crate::limits::clip(name), known }
        }
    })
}

/// A model's extension components, sorted: `whipple` (the base) left out unless it is alone.
fn extensions<'a>(parts: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut parts: Vec<&str> = parts.collect();
    if parts.len() > 1 {
        parts.retain(|p| *p != "whipple");
    }
    parts.sort_unstable();
    parts
}

#[cfg(test)]
mod tests {
    use super::*;

    fn name(model: &str) -> Option<&'static str> {
        find(model).map(|m| m.info().name)
    }

    #[test]
    fn any_order_of_components_names_the_same_model() {
        assert_eq!(name("gyro+lean"), Some("gyro+lean"));
        assert_eq!(name("lean+gyro"), Some("gyro+lean"));
        assert_eq!(name("whipple+lean+gyro"), Some("gyro+lean"));
        assert_eq!(name("lean + gyro"), Some("gyro+lean"));
        assert_eq!(name("arms"), Some("lateral+arms"));
        assert_eq!(name("arms+lateral"), Some("lateral+arms"));
        assert_eq!(name("whipple"), Some("whipple"));
        assert_eq!(name("gyro+gyro"), None);
        assert_eq!(name("gyro+wings"), None);
    }

    #[test]
    fn a_combination_the_catalogue_lacks_says_how_to_add_it() {
        let err = lookup("gyro+arms").map(|_| ()).unwrap_err().to_string();
        assert!(err
            .starts_with("model `gyro+arms` combines known components, but the catalogue has no such model"));
        assert!(
            err.ends_with("put its name in `CATALOGUE` in models/src/lib.rs and run `cargo xtask generate`")
        );
        let err = lookup("tricycle").map(|_| ()).unwrap_err().to_string();
        assert!(err.starts_with("there is no model `tricycle` (the models are: whipple, lateral,"), "{err}");
    }
}
