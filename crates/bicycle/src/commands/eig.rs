//! `eig`: eigenvalues against speed, modes named and tracked (a [`SweepReport`] of the speed).

use super::{SweepReport, VectorRequest};
use crate::error::BicycleError;
use crate::modes;
use crate::progress::Progress;
use crate::system::System;

/// `eig`: eigenvalues against speed, modes named and tracked.
pub fn eig(
    system: &System,
    speeds: &[f64],
    vectors: &VectorRequest,
    progress: &dyn Progress,
) -> Result<SweepReport, BicycleError> {
    let choice = vectors.choice(system, speeds.first().copied().unwrap_or(0.0))?;
    let sweep = modes::speed_sweep_with(system, speeds, choice, progress)?;
    let title = format!("{} eigenvalues ({})", system.info().name, system.set().name);
    Ok(SweepReport::new("eig", system, sweep, "m/s", title))
}
