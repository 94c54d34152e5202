//! The generated models (from `generated/`, written by `cargo xtask generate`) and their catalogue.

#[rustfmt::skip]
#[path = "../../../generated/whipple.rs"]
pub mod whipple;

#[rustfmt::skip]
#[path = "../../../generated/lateral.rs"]
pub mod lateral;

#[rustfmt::skip]
#[path = "../../../generated/gyro.rs"]
pub mod gyro;

#[rustfmt::skip]
#[path = "../../../generated/lean.rs"]
pub mod lean;

use kane_runtime::Model;

/// Every model by catalogue name.
pub fn catalogue() -> Vec<&'static dyn Model> {
    vec![&whipple::Whipple, &lateral::Lateral, &gyro::Gyro, &lean::Lean]
}

/// The model called `name`, if there is one.
pub fn find(name: &str) -> Option<&'static dyn Model> {
    catalogue().into_iter().find(|m| m.info().name == name)
}
