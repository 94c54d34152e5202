//! Critical speeds: where the bicycle's stability changes (bifurcation, weave and capsize), found
//! on a grid and bisected to machine precision.

use super::eigenvalues_at;
use super::grid::linspace;
use crate::error::BicycleError;
use crate::progress::{Progress, Silent};
use crate::system::System;
use kane_runtime::Complex;

/// The speeds where the Whipple bicycle's stability changes.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct CriticalSpeeds {
    /// Where the two real weave roots meet and become the weave pair.
    pub bifurcation: Option<f64>,
    /// Where the weave pair's real part crosses zero (weave becomes stable above it).
    pub weave: Option<f64>,
    /// Where the capsize root crosses zero (capsize becomes unstable above it).
    pub capsize: Option<f64>,
}

/// Bisection of a sign change of `f` on `[lo, hi]` to the resolution of `f64`; `f` is defined on
/// the whole bracket (checked on its ends by the caller).
fn bisect(
    mut lo: f64,
    mut hi: f64,
    f: &dyn Fn(f64) -> Result<Option<f64>, BicycleError>,
) -> Result<f64, BicycleError> {
    let positive = |x: Option<f64>| x.is_some_and(|y| y > 0.0);
    let lo_positive = positive(f(lo)?);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if positive(f(mid)?) == lo_positive {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// The first speed of `grid` where `f` changes sign in the direction `rising` (negative to positive)
/// or falling, refined by bisection; grid points where `f` is undefined break brackets.
fn first_crossing(
    grid: &[f64],
    rising: bool,
    f: &dyn Fn(f64) -> Result<Option<f64>, BicycleError>,
) -> Result<Option<f64>, BicycleError> {
    let mut previous: Option<(f64, f64)> = None;
    for &v in grid {
        let y = f(v)?;
        if let (Some((v0, y0)), Some(y)) = (previous, y) {
            if (y0 <= 0.0 && y > 0.0 && rising) || (y0 > 0.0 && y <= 0.0 && !rising) {
                return Ok(Some(bisect(v0, v, f)?));
            }
        }
        previous = y.map(|y| (v, y));
    }
    Ok(None)
}

/// Largest real part among oscillatory (`complex`) or real eigenvalues; `None` if there are none.
/// A real part within round-off of zero (relative to the largest eigenvalue) is zero: a mode that
/// is exactly marginal (a tyre's lateral spring at standstill, undamped) neither gains nor loses
/// stability by the sign of its round-off.
pub(super) fn largest_real_part(eigs: &[Complex<f64>], complex: bool) -> Option<f64> {
    let scale = eigs.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let settled = |re: f64| if re.abs() <= 64.0 * f64::EPSILON * scale { 0.0 } else { re };
    eigs.iter().filter(|z| (z.im != 0.0) == complex).map(|z| settled(z.re)).reduce(f64::max)
}

/// Positive once the unstable roots include an oscillatory pair (its frequency), negative (minus half
/// the smallest gap) while the unstable roots are two or more real ones that have not met.
pub(super) fn unstable_pair_split(eigs: &[Complex<f64>]) -> Option<f64> {
    let frequency = eigs.iter().filter(|z| z.re > 0.0 && z.im != 0.0).map(|z| z.im.abs()).reduce(f64::max);
    if frequency.is_some() {
        return frequency;
    }
    let mut real: Vec<f64> = eigs.iter().filter(|z| z.re > 0.0 && z.im == 0.0).map(|z| z.re).collect();
    real.sort_by(f64::total_cmp);
    real.windows(2).map(|w| w[1] - w[0]).reduce(f64::min).map(|gap| -gap / 2.0)
}

/// Bifurcation, weave and capsize speeds on `[0, max]`, defined for any number of modes:
/// - weave: the first speed where an oscillatory mode becomes stable (the largest real part of the
///   complex eigenvalues falls through zero);
/// - bifurcation: below it, where the unstable real roots meet and become an oscillatory pair;
/// - capsize: above the weave speed, where a real root becomes unstable (the largest real
///   eigenvalue rises through zero).
///
/// A four-state model whose `A` is quadratic in the speed (the Whipple bicycle) has them solved on
/// its characteristic polynomial ([`super::hurwitz`]); any other is scanned
/// ([`critical_speeds_scanned`]).
pub fn critical_speeds(system: &System, max: f64) -> Result<CriticalSpeeds, BicycleError> {
    critical_speeds_with(system, max, &Silent)
}

/// [`critical_speeds`], telling `progress` of each of its three searches.
pub fn critical_speeds_with(
    system: &System,
    max: f64,
    progress: &dyn Progress,
) -> Result<CriticalSpeeds, BicycleError> {
    check_max(max)?;
    if let Some(speeds) = super::hurwitz::critical_speeds(system, max)? {
        progress.update("critical speeds", 3, 3);
        return Ok(speeds);
    }
    scanned(system, max, progress)
}

/// The critical speeds by scanning the eigenvalues (bracketed on a 0.05 m/s grid, then bisected to
/// machine precision), for any model: what [`critical_speeds`] does where the polynomial does not
/// apply, and its check where it does.
pub fn critical_speeds_scanned(system: &System, max: f64) -> Result<CriticalSpeeds, BicycleError> {
    check_max(max)?;
    scanned(system, max, &Silent)
}

/// The highest speed searched must be positive and within the speed limit.
fn check_max(max: f64) -> Result<(), BicycleError> {
    if !max.is_finite() || max <= 0.0 {
        return Err(BicycleError::Limit {
            what: format!("the highest speed searched, {} m/s,", crate::report::number(max)),
            limit: "must be positive".into(),
        });
    }
    if max > crate::limits::MAX_SPEED {
        return Err(BicycleError::Limit {
            what: format!("the highest speed searched, {} m/s,", crate::report::number(max)),
            limit: format!("must be at most {} m/s", crate::limits::MAX_SPEED),
        });
    }
    Ok(())
}

/// The scan of [`critical_speeds_scanned`], telling `progress`.
fn scanned(system: &System, max: f64, progress: &dyn Progress) -> Result<CriticalSpeeds, BicycleError> {
    let grid = linspace(0.0, max, ((max / 0.05).ceil() as usize).max(1) + 1);
    let eigs = |v: f64| eigenvalues_at(system, v);
    progress.update("critical speeds", 0, 3);
    let weave = first_crossing(&grid, false, &|v| Ok(largest_real_part(&eigs(v)?, true)))?;
    progress.update("critical speeds", 1, 3);
    let below: Vec<f64> = grid.iter().copied().filter(|&v| weave.is_none_or(|w| v < w)).collect();
    let bifurcation = first_crossing(&below, true, &|v| Ok(unstable_pair_split(&eigs(v)?)))?;
    progress.update("critical speeds", 2, 3);
    let above: Vec<f64> = grid.iter().copied().filter(|&v| weave.is_some_and(|w| v > w)).collect();
    let capsize = first_crossing(&above, true, &|v| Ok(largest_real_part(&eigs(v)?, false)))?;
    progress.update("critical speeds", 3, 3);
    Ok(CriticalSpeeds { bifurcation, weave, capsize })
}
