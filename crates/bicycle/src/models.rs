//! The generated models (from `generated/`, written by `cargo xtask generate`) and their catalogue.

#[rustfmt::skip]
#[path = "../../../generated/mod.rs"]
mod generated;

pub use generated::*;
use kane_runtime::Model;

/// The model called `name`, if there is one.
pub fn find(name: &str) -> Option<&'static dyn Model> {
    catalogue().into_iter().find(|m| m.info().name == name)
}
