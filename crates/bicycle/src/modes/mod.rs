//! Eigenvalues against speed or any parameter, the modes by name, and critical speeds.
//!
//! `sweep` analyses each step (on the cores, by `scheduler`), tracks the modes from step to step
//! and names them by `names`; `critical` finds where stability changes; `grid` makes a sweep's
//! values.

mod critical;
mod grid;
mod hurwitz;
mod names;
mod scheduler;
mod sweep;

pub use critical::{critical_speeds, critical_speeds_scanned, critical_speeds_with, CriticalSpeeds};
pub use grid::{linspace, parse_range, parse_vary};
pub(crate) use names::short_doc;
pub use names::{mode_names, whipple_modes, WhippleModes};
pub use sweep::{
    eigenvalues_at, parameter_sweep, parameter_sweep_with, speed_sweep, speed_sweep_with, state_index, Sweep,
    Vectors,
};
