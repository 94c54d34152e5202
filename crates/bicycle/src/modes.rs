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
    let lin = linearize_reduced(system, v, &[])?;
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
pub fn eigenvalues_at(
    system: &System,
    v: f64,
    extra: &[(String, f64)],
) -> Result<Vec<Complex<f64>>, BicycleError> {
    Ok(eigenvalues(&linearize_reduced(system, v, extra)?.a)?)
}

/// Eigenvalues (and eigenvectors, if asked) over a sweep of speeds.
pub fn speed_sweep(system: &System, speeds: &[f64], vectors: Vectors) -> Result<Sweep, BicycleError> {
    sweep("speed", speeds, vectors, |v| linearize_reduced(system, v, &[]))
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
            linearize_reduced(&s, v, &[])
        }),
        None => sweep(name, values, vectors, |x| linearize_reduced(system, v, &[(name.to_string(), x)])),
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
