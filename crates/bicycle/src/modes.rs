//! Eigenvalues against speed or any parameter, the Whipple modes by name, and critical speeds.

use crate::error::BicycleError;
use crate::linear::linearize_reduced;
use crate::system::System;
use kane_runtime::{eigenvalues, track_modes, Complex};

/// Eigenvalues of the reduced linear model over a sweep, each step ordered to continue the previous
/// step's modes.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// What was varied (`speed` or a parameter name).
    pub variable: String,
    /// The values of the sweep.
    pub values: Vec<f64>,
    /// `eigenvalues[step][mode]`, tracked continuously.
    pub eigenvalues: Vec<Vec<Complex<f64>>>,
}

/// `count` evenly spaced values from `start` to `stop` inclusive (`START:STOP:COUNT`).
pub fn parse_range(input: &str) -> Result<Vec<f64>, BicycleError> {
    let bad = |reason: &str| BicycleError::BadRange { input: input.to_string(), reason: reason.to_string() };
    let parts: Vec<&str> = input.split(':').collect();
    let [start, stop, count] = parts[..] else { return Err(bad("it needs three parts separated by `:`")) };
    let number = |s: &str| -> Result<f64, BicycleError> {
        let x: f64 = s.trim().parse().map_err(|_| bad(&format!("`{s}` is not a number")))?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(bad(&format!("`{s}` is not finite")))
        }
    };
    let (start, stop) = (number(start)?, number(stop)?);
    let count: usize = count.trim().parse().map_err(|_| bad(&format!("`{count}` is not a whole number")))?;
    Ok(linspace(start, stop, count))
}

/// `count` evenly spaced values from `start` to `stop` inclusive.
pub fn linspace(start: f64, stop: f64, count: usize) -> Vec<f64> {
    match count {
        0 => Vec::new(),
        1 => vec![start],
        n => (0..n).map(|i| start + (stop - start) * i as f64 / (n - 1) as f64).collect(),
    }
}

/// Eigenvalues of the reduced linear model at speed `v`, sorted by real part.
pub fn eigenvalues_at(
    system: &System,
    v: f64,
    extra: &[(String, f64)],
) -> Result<Vec<Complex<f64>>, BicycleError> {
    Ok(eigenvalues(&linearize_reduced(system, v, extra)?.a)?)
}

/// Eigenvalues over a sweep of speeds.
pub fn speed_sweep(system: &System, speeds: &[f64]) -> Result<Sweep, BicycleError> {
    let raw = speeds.iter().map(|&v| eigenvalues_at(system, v, &[])).collect::<Result<Vec<_>, _>>()?;
    Ok(Sweep { variable: "speed".into(), values: speeds.to_vec(), eigenvalues: track_modes(&raw)? })
}

/// Eigenvalues at speed `v` over a sweep of one parameter or nominal speed (for example the flywheel
/// rate `u9`): `name` is looked up first among the model's parameters, then its speeds.
pub fn parameter_sweep(system: &System, v: f64, name: &str, values: &[f64]) -> Result<Sweep, BicycleError> {
    let is_parameter = system.info().parameter(name).is_some();
    let mut raw = Vec::with_capacity(values.len());
    for &x in values {
        let eigs = if is_parameter {
            let mut s = system.clone();
            s.p[system.info().parameter(name).expect("checked")] = x;
            s.set.set(name, x);
            eigenvalues_at(&s, v, &[])?
        } else {
            eigenvalues_at(system, v, &[(name.to_string(), x)])?
        };
        raw.push(eigs);
    }
    Ok(Sweep { variable: name.to_string(), values: values.to_vec(), eigenvalues: track_modes(&raw)? })
}

/// The three eigenmodes of the Whipple bicycle at one speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WhippleModes {
    /// The weave pair: oscillatory above the bifurcation speed, two real roots below it.
    pub weave: [Complex<f64>; 2],
    /// The capsize root (real).
    pub capsize: Complex<f64>,
    /// The castor root (real, most negative).
    pub castor: Complex<f64>,
}

/// Name the four eigenvalues of a two-degree-of-freedom bicycle: castor is the most negative real
/// root; capsize the other real root when there is a complex pair (the weave), else the second most
/// negative; the remaining two are the weave. `None` for any other number of eigenvalues.
pub fn whipple_modes(values: &[Complex<f64>]) -> Option<WhippleModes> {
    if values.len() != 4 {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    let complex: Vec<Complex<f64>> = v.iter().copied().filter(|z| z.im != 0.0).collect();
    let real: Vec<Complex<f64>> = v.iter().copied().filter(|z| z.im == 0.0).collect();
    match (complex.len(), real.len()) {
        (2, 2) => Some(WhippleModes { weave: [complex[0], complex[1]], capsize: real[1], castor: real[0] }),
        (0, 4) => Some(WhippleModes { weave: [real[2], real[3]], capsize: real[1], castor: real[0] }),
        _ => None,
    }
}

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

fn modes_at(system: &System, v: f64) -> Result<WhippleModes, BicycleError> {
    let eigs = eigenvalues_at(system, v, &[])?;
    whipple_modes(&eigs)
        .ok_or(BicycleError::NotABicycle { missing: "two lateral degrees of freedom (roll and steer)" })
}

/// Bisection of a sign change of `f` on `[lo, hi]` to the resolution of `f64`.
fn bisect(
    mut lo: f64,
    mut hi: f64,
    f: &dyn Fn(f64) -> Result<f64, BicycleError>,
) -> Result<f64, BicycleError> {
    let f_lo = f(lo)?;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if (f(mid)? > 0.0) == (f_lo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Find the first sign change of `f` on the grid `speeds` and refine it by bisection.
fn first_root(
    speeds: &[f64],
    f: &dyn Fn(f64) -> Result<f64, BicycleError>,
) -> Result<Option<f64>, BicycleError> {
    let mut previous: Option<(f64, f64)> = None;
    for &v in speeds {
        let y = f(v)?;
        if let Some((v0, y0)) = previous {
            if (y0 > 0.0) != (y > 0.0) {
                return Ok(Some(bisect(v0, v, f)?));
            }
        }
        previous = Some((v, y));
    }
    Ok(None)
}

/// Bifurcation, weave and capsize speeds of a two-degree-of-freedom bicycle, searched on `[0, max]`
/// (bracketed on a 0.05 m/s grid, then bisected to machine precision).
pub fn critical_speeds(system: &System, max: f64) -> Result<CriticalSpeeds, BicycleError> {
    let grid = linspace(0.0, max, ((max / 0.05).ceil() as usize).max(1) + 1);
    // Negative while the weave roots are real and apart, positive (the frequency) once they are a pair.
    let split = |v: f64| -> Result<f64, BicycleError> {
        let m = modes_at(system, v)?;
        Ok(if m.weave[0].im != 0.0 { m.weave[0].im.abs() } else { -(m.weave[1].re - m.weave[0].re).abs() })
    };
    let bifurcation = first_root(&grid, &split)?;
    let after = |start: Option<f64>| -> Vec<f64> {
        let s = start.unwrap_or(0.0);
        grid.iter().copied().filter(|&v| v > s).collect()
    };
    let weave = first_root(&after(bifurcation), &|v| Ok(modes_at(system, v)?.weave[0].re))?;
    let capsize = first_root(&after(weave), &|v| Ok(modes_at(system, v)?.capsize.re))?;
    Ok(CriticalSpeeds { bifurcation, weave, capsize })
}
