//! The model descriptions, written against `kane`'s mechanics API, and their catalogue.
//!
//! Each model is a function returning a [`ModelDescription`]; `cargo xtask generate` turns every entry
//! of [`catalogue`] into a file in `generated/`.
#![warn(missing_docs)]

pub mod gyro;
pub mod lateral;
pub mod lean;
pub mod whipple;

pub use kane::ModelDescription;

/// A function that derives one model.
pub type Derive = fn() -> ModelDescription;

/// Every model, by catalogue name, with the function that derives it.
pub fn catalogue() -> Vec<(&'static str, Derive)> {
    vec![
        ("whipple", whipple::model),
        ("lateral", lateral::model),
        ("gyro", gyro::model),
        ("lean", lean::model),
    ]
}

/// The generated Rust source of one catalogue model, derived in a fresh arena so the bytes depend
/// only on the model description and the engine.
pub fn generate(derive: Derive) -> String {
    kane::with_new_arena(|| kane::emit_model(&derive()))
}

/// Every generated file of the catalogue: (file name under `generated/`, contents).
pub fn generate_all() -> Vec<(String, String)> {
    let models = catalogue();
    let mut files: Vec<(String, String)> =
        models.iter().map(|&(name, derive)| (format!("{name}.rs"), generate(derive))).collect();
    let names: Vec<&str> = models.iter().map(|m| m.0).collect();
    files.push(("mod.rs".to_string(), kane::emit_catalogue(&names)));
    files
}
