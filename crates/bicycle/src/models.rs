//! The generated models (the `generated` crate, written by `cargo xtask generate`) and their catalogue,
//! found by name (below every module of the crate: it imports none).

pub use generated::*;
use kane_runtime::Model;

/// Every generated model, in catalogue order.
pub fn catalogue() -> &'static [&'static dyn Model] {
    CATALOGUE
}

/// Short names of the catalogue's combinations: the chapter's arms model has the lateral force.
pub const ALIASES: [(&str, &str); 1] = [("arms", "lateral+arms")];

/// The base model every other extends (the Whipple bicycle): the catalogue's model of one component.
pub fn base() -> &'static dyn Model {
    catalogue()
        .iter()
        .copied()
        .find(|m| m.info().components.len() == 1)
        .expect("the catalogue has its base model")
}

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

/// A model's extension components, sorted: the base left out unless it is alone.
fn extensions<'a>(parts: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut parts: Vec<&str> = parts.collect();
    let base = base().info().components[0];
    if parts.len() > 1 {
        parts.retain(|p| *p != base);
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
}
