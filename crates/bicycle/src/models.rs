//! The generated models (from `generated/`, written by `cargo xtask generate`) and their catalogue.

#[rustfmt::skip]
#[path = "../../../generated/mod.rs"]
mod generated;

pub use generated::*;
use kane_runtime::Model;

/// Short names of the chapter's models that are combinations: its arms model has the lateral force.
pub const ALIASES: [(&str, &str); 1] = [("arms", "lateral+arms")];

/// The model called `name` (or by an alias), if there is one.
pub fn find(name: &str) -> Option<&'static dyn Model> {
    let name = ALIASES.iter().find(|a| a.0 == name).map_or(name, |a| a.1);
    catalogue().into_iter().find(|m| m.info().name == name)
}
