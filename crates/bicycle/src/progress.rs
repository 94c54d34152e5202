//! How far a long analysis has got: the library reports steps, and never prints; the command
//! line draws a bar.

/// Hears how far a long analysis has got, from whichever of the pool's threads finished the steps.
pub trait Progress: Sync {
    /// `done` of `total` steps of `task` (`eigenvalues`, `simulation`, `figures`) are finished.
    fn update(&self, task: &str, done: u64, total: u64);
}

/// Hears nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct Silent;

impl Progress for Silent {
    fn update(&self, _: &str, _: u64, _: u64) {}
}
