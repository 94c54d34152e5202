//! First-order propagation: a result's uncertainty from its gradient and the parameters'.

use crate::error::BicycleError;
use crate::params::{key, Uncertain};
use crate::system::System;

/// Each model parameter's uncertainty (model order), `None` where the set gives it exactly.
pub fn uncertainties(system: &System) -> Vec<Option<Uncertain>> {
    let info = system.info();
    (0..info.np()).map(|k| system.set().uncertainty(&key(info, k)).cloned()).collect()
}

/// `value` with the first-order uncertainty of a result whose derivatives with respect to the model
/// parameters are `gradient`: `sum_k gradient_k (p_k - nominal)`, so the correlations the parameters
/// share (a measured bicycle's, through the quantities they were computed from) are kept.
pub fn propagate(parameters: &[Option<Uncertain>], value: f64, gradient: &[f64]) -> Uncertain {
    let mut out = Uncertain::exact(value);
    for (p, &g) in parameters.iter().zip(gradient) {
        if let Some(p) = p.as_ref().filter(|_| g != 0.0) {
            out = &out + &((p - p.value()) * g);
        }
    }
    out
}

/// An error unless some parameter of `system` carries an uncertainty (a Monte Carlo run of an
/// exact set would sample nothing).
pub fn require_uncertainties(system: &System) -> Result<(), BicycleError> {
    if uncertainties(system).iter().any(Option::is_some) {
        return Ok(());
    }
    Err(BicycleError::NothingToSample { set: crate::limits::clip(&system.set().name) })
}
