//! The model descriptions, written against `kane`'s mechanics API, and their catalogue.
//!
//! Each model is a function returning a [`ModelDescription`]; `cargo xtask generate` turns every entry
//! of [`catalogue`] into a file in `generated/`.
#![warn(missing_docs)]

pub mod whipple;

pub use kane::ModelDescription;

/// A function that derives one model.
pub type Derive = fn() -> ModelDescription;

/// Every model, by catalogue name, with the function that derives it.
pub fn catalogue() -> Vec<(&'static str, Derive)> {
    vec![("whipple", whipple::model)]
}
