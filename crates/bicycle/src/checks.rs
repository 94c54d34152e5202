//! The analyses' inputs checked against the [`limits`](crate::limits), each refusal one sentence.

use crate::error::BicycleError;
use crate::limits::{MAX_DURATION, MAX_OUTPUTS, MAX_SAMPLES, MAX_SPEED};
use crate::number::number;

/// A forward speed the analyses accept: finite, at most [`MAX_SPEED`] in magnitude.
pub fn check_speed(v: f64) -> Result<(), BicycleError> {
    if !v.is_finite() {
        return Err(BicycleError::NotFinite { name: "the speed" });
    }
    if v.abs() > MAX_SPEED {
        return Err(BicycleError::Limit {
            what: format!("the speed {} m/s", number(v)),
            limit: format!("must be at most {MAX_SPEED} m/s in magnitude (far beyond it the knife-edge model means nothing)"),
        });
    }
    Ok(())
}

/// A duration the simulations and responses accept: positive, at most [`MAX_DURATION`].
pub fn check_duration(t: f64) -> Result<(), BicycleError> {
    if !t.is_finite() || t <= 0.0 {
        return Err(BicycleError::Limit {
            what: format!("the duration {} s", number(t)),
            limit: "must be positive".into(),
        });
    }
    if t > MAX_DURATION {
        return Err(BicycleError::Limit {
            what: format!("the duration {} s", number(t)),
            limit: format!("must be at most {MAX_DURATION} s"),
        });
    }
    Ok(())
}

/// A number of output times: at least two, at most [`MAX_OUTPUTS`].
pub fn check_outputs(n: usize) -> Result<(), BicycleError> {
    if n < 2 {
        return Err(BicycleError::Limit {
            what: format!("{n} output times"),
            limit: "must be at least 2".into(),
        });
    }
    if n > MAX_OUTPUTS {
        return Err(BicycleError::Limit {
            what: format!("{n} output times"),
            limit: format!("must be at most {MAX_OUTPUTS}"),
        });
    }
    Ok(())
}

/// A number of samples: at least two (a standard deviation needs them), at most [`MAX_SAMPLES`].
pub fn check_samples(n: usize) -> Result<(), BicycleError> {
    if !(2..=MAX_SAMPLES).contains(&n) {
        return Err(BicycleError::Limit {
            what: format!("{n} samples"),
            limit: format!("must be from 2 to {MAX_SAMPLES}"),
        });
    }
    Ok(())
}
