//! The generated models (from `generated/`, written by `cargo xtask generate`) and their catalogue.

#[rustfmt::skip]
#[path = "../../../generated/mod.rs"]
mod generated;

pub use generated::*;
use kane_runtime::Model;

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

/// The model called `name` (or by an alias), if there is one.
pub fn find(name: &str) -> Option<&'static dyn Model> {
    let name = ALIASES.iter().find(|a| a.0 == name).map_or(name, |a| a.1);
    catalogue().into_iter().find(|m| m.info().name == name)
}
