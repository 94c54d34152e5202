//! Eigenvalues against speed or any parameter, the Whipple modes by name, and critical speeds.

use crate::error::BicycleError;
use crate::linear::linearize_reduced;
use crate::system::System;
use kane_runtime::{eigensystem, eigenvalues, mode_order, Complex, DVector, LinearSystem, Phase};

/// Eigenvalues (and optionally eigenvectors) of the reduced linear model over a sweep, each step
/// ordered to continue the previous step's modes.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// What was varied (`speed` or a parameter name).
    pub variable: String,
    /// The values of the sweep.
    pub values: Vec<f64>,
    /// The states of the reduced linear model (the eigenvector components).
    pub states: Vec<String>,
    /// `eigenvalues[step][mode]`, tracked continuously.
    pub eigenvalues: Vec<Vec<Complex<f64>>>,
    /// `eigenvectors[step][mode]` in the same order, unit length with the phase of [`Vectors`];
    /// empty unless asked for.
    pub eigenvectors: Vec<Vec<DVector<Complex<f64>>>>,
}

/// Whether a sweep computes eigenvectors, and how their phase is fixed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Vectors {
    /// Eigenvalues only.
    #[default]
    None,
    /// Eigenvectors with the phase of this state's component made real and positive (the largest
    /// component when `None`).
    Phase(Option<usize>),
}

/// Index of a state of the reduced linear model, for fixing eigenvector phases.
pub fn state_index(system: &System, v: f64, state: &str) -> Result<usize, BicycleError> {
    let lin = linearize_reduced(system, v)?;
    lin.states.iter().position(|s| s == state).ok_or_else(|| BicycleError::UnknownVariable {
        model: system.info().name.to_string(),
        kind: "state",
        name: state.to_string(),
        known: lin.states.join(", "),
    })
}

/// Linearise at every step with `at`, analyse, and track the modes.
fn sweep(
    variable: &str,
    values: &[f64],
    vectors: Vectors,
    at: impl Fn(f64) -> Result<LinearSystem, BicycleError>,
) -> Result<Sweep, BicycleError> {
    let mut states = Vec::new();
    let (mut raw_values, mut raw_vectors) = (Vec::with_capacity(values.len()), Vec::new());
    for &x in values {
        let lin = at(x).map_err(|e| BicycleError::AtSweepValue {
            variable: variable.to_string(),
            value: x,
            source: Box::new(e),
        })?;
        match vectors {
            Vectors::None => raw_values.push(eigenvalues(&lin.a)?),
            Vectors::Phase(k) => {
                let e = eigensystem(&lin.a, k.map_or(Phase::Largest, Phase::Component))?;
                raw_values.push(e.values);
                raw_vectors.push(e.vectors);
            }
        }
        states = lin.states;
    }
    let order = mode_order(&raw_values)?;
    let pick =
        |step: usize, o: &[usize]| -> Vec<Complex<f64>> { o.iter().map(|&j| raw_values[step][j]).collect() };
    let eigenvalues = order.iter().enumerate().map(|(s, o)| pick(s, o)).collect();
    let eigenvectors = if raw_vectors.is_empty() {
        Vec::new()
    } else {
        order
            .iter()
            .enumerate()
            .map(|(s, o)| o.iter().map(|&j| raw_vectors[s][j].clone()).collect())
            .collect()
    };
    Ok(Sweep { variable: variable.to_string(), values: values.to_vec(), states, eigenvalues, eigenvectors })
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
    if count == 0 {
        return Err(bad("COUNT must be at least 1"));
    }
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
pub fn eigenvalues_at(system: &System, v: f64) -> Result<Vec<Complex<f64>>, BicycleError> {
    Ok(eigenvalues(&linearize_reduced(system, v)?.a)?)
}

/// Eigenvalues (and eigenvectors, if asked) over a sweep of speeds.
pub fn speed_sweep(system: &System, speeds: &[f64], vectors: Vectors) -> Result<Sweep, BicycleError> {
    sweep("speed", speeds, vectors, |v| linearize_reduced(system, v))
}

/// Eigenvalues at speed `v` over a sweep of one parameter or nominal speed (for example the flywheel
/// rate `u9`): `name` is looked up first among the model's parameters, then its speeds.
pub fn parameter_sweep(
    system: &System,
    v: f64,
    name: &str,
    values: &[f64],
    vectors: Vectors,
) -> Result<Sweep, BicycleError> {
    match system.info().parameter(name) {
        Some(i) => sweep(name, values, vectors, |x| {
            let mut s = system.clone();
            s.p[i] = x;
            s.set.set(name, x);
            linearize_reduced(&s, v)
        }),
        None => sweep(name, values, vectors, |x| {
            let mut nominal: Vec<(String, f64)> =
                system.nominal.iter().filter(|(n, _)| n != name).cloned().collect();
            nominal.push((name.to_string(), x));
            linearize_reduced(&system.clone().with_nominal(&nominal), v)
        }),
    }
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
fn largest_real_part(eigs: &[Complex<f64>], complex: bool) -> Option<f64> {
    eigs.iter().filter(|z| (z.im != 0.0) == complex).map(|z| z.re).reduce(f64::max)
}

/// Positive once the unstable roots include an oscillatory pair (its frequency), negative (minus half
/// the smallest gap) while the unstable roots are two or more real ones that have not met.
fn unstable_pair_split(eigs: &[Complex<f64>]) -> Option<f64> {
    let frequency = eigs.iter().filter(|z| z.re > 0.0 && z.im != 0.0).map(|z| z.im.abs()).reduce(f64::max);
    if frequency.is_some() {
        return frequency;
    }
    let mut real: Vec<f64> = eigs.iter().filter(|z| z.re > 0.0 && z.im == 0.0).map(|z| z.re).collect();
    real.sort_by(f64::total_cmp);
    real.windows(2).map(|w| w[1] - w[0]).reduce(f64::min).map(|gap| -gap / 2.0)
}

/// Bifurcation, weave and capsize speeds, searched on `[0, max]` (bracketed on a 0.05 m/s grid, then
/// bisected to machine precision), defined for any number of modes:
/// - weave: the first speed where an oscillatory mode becomes stable (the largest real part of the
///   complex eigenvalues falls through zero);
/// - bifurcation: below it, where the unstable real roots meet and become an oscillatory pair;
/// - capsize: above the weave speed, where a real root becomes unstable (the largest real
///   eigenvalue rises through zero).
pub fn critical_speeds(system: &System, max: f64) -> Result<CriticalSpeeds, BicycleError> {
    if !max.is_finite() || max <= 0.0 {
        return Err(BicycleError::NotFinite { name: "the highest speed searched (a positive number)" });
    }
    let grid = linspace(0.0, max, ((max / 0.05).ceil() as usize).max(1) + 1);
    let eigs = |v: f64| eigenvalues_at(system, v);
    let weave = first_crossing(&grid, false, &|v| Ok(largest_real_part(&eigs(v)?, true)))?;
    let below: Vec<f64> = grid.iter().copied().filter(|&v| weave.is_none_or(|w| v < w)).collect();
    let bifurcation = first_crossing(&below, true, &|v| Ok(unstable_pair_split(&eigs(v)?)))?;
    let above: Vec<f64> = grid.iter().copied().filter(|&v| weave.is_some_and(|w| v > w)).collect();
    let capsize = first_crossing(&above, true, &|v| Ok(largest_real_part(&eigs(v)?, false)))?;
    Ok(CriticalSpeeds { bifurcation, weave, capsize })
}
