//! Impulse, step and frequency responses of the reduced linear model at a speed, by state name.

use crate::error::BicycleError;
use crate::linear::linearize_reduced;
use crate::modes::{linspace, parse_range};
use crate::system::System;
use kane_runtime::{frequency_response, impulse_response, step_response};

/// A response in time: `x[step][state]`.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeResponse {
    /// Output times \[s\].
    pub t: Vec<f64>,
    /// The states of the reduced linear model.
    pub states: Vec<String>,
    /// State values at each time.
    pub x: Vec<Vec<f64>>,
}

/// A frequency response: Bode magnitude and phase of every state, `[frequency][state]`.
#[derive(Clone, Debug, PartialEq)]
pub struct FrequencyResponse {
    /// Angular frequencies \[rad/s\].
    pub frequencies: Vec<f64>,
    /// The states of the reduced linear model.
    pub states: Vec<String>,
    /// `20 log10 |H|` \[dB\].
    pub magnitude_db: Vec<Vec<f64>>,
    /// Phase of `H` \[deg\], unwrapped along the frequencies.
    pub phase_deg: Vec<Vec<f64>>,
}

/// Impulse (`step == false`) or step response to a unit `input` at speed `v`, from 0 to `t_end` at
/// `outputs` evenly spaced times.
pub fn time_response(
    system: &System,
    v: f64,
    input: &str,
    step: bool,
    t_end: f64,
    outputs: usize,
) -> Result<TimeResponse, BicycleError> {
    crate::checks::check_duration(t_end)?;
    crate::checks::check_outputs(outputs)?;
    let lin = linearize_reduced(system, v)?;
    let t = linspace(0.0, t_end, outputs.max(2));
    let x = if step { step_response(&lin, input, &t)? } else { impulse_response(&lin, input, &t)? };
    let x: Vec<Vec<f64>> = x.iter().map(|s| s.iter().copied().collect()).collect();
    if let Some(k) = x.iter().position(|row| row.iter().any(|v| !v.is_finite())) {
        let fastest =
            kane_runtime::eigenvalues(&lin.a)?.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        let n = crate::report::number;
        return Err(BicycleError::Limit {
            what: format!("the response overflows f64 at t = {} s, so a duration of {} s", n(t[k]), n(t_end)),
            limit: format!(
                "is too long for this unstable motion (its fastest mode grows as exp({} t)): shorten --t-end",
                n(fastest)
            ),
        });
    }
    Ok(TimeResponse { t, states: lin.states, x })
}

/// `COUNT` logarithmically spaced frequencies from `START` to `STOP` inclusive (`0.1:100:200`).
pub fn parse_log_range(input: &str) -> Result<Vec<f64>, BicycleError> {
    let ends = parse_range(input)?;
    let (lo, hi) = (ends[0], *ends.last().expect("a range has a value"));
    if !(lo > 0.0 && hi > 0.0) {
        return Err(BicycleError::BadRange {
            input: crate::limits::clip(input),
            reason: "frequencies must be positive".into(),
        });
    }
    if (hi.log10() - lo.log10()).abs() > crate::limits::MAX_DECADES {
        return Err(BicycleError::BadRange {
            input: crate::limits::clip(input),
            reason: format!("it spans more than {} decades", crate::limits::MAX_DECADES),
        });
    }
    // Each value is snapped to its 15-digit decimal, so the ends are the numbers given (`0.1`, not
    // `0.10000000000000002`) and the values print plainly.
    let snap = |x: f64| format!("{x:.14e}").parse().unwrap_or(x);
    Ok(linspace(lo.log10(), hi.log10(), ends.len()).into_iter().map(|e| snap(10f64.powf(e))).collect())
}

/// Frequency response of every state to a unit `input` at speed `v`.
pub fn bode(
    system: &System,
    v: f64,
    input: &str,
    frequencies: &[f64],
) -> Result<FrequencyResponse, BicycleError> {
    let lin = linearize_reduced(system, v)?;
    let h = frequency_response(&lin, input, frequencies)?;
    let n = lin.states.len();
    let magnitude_db = h.iter().map(|hk| hk.iter().map(|z| 20.0 * z.norm().log10()).collect()).collect();
    let mut phase_deg: Vec<Vec<f64>> =
        h.iter().map(|hk| hk.iter().map(|z| z.arg().to_degrees()).collect()).collect();
    for s in 0..n {
        let mut column: Vec<f64> = phase_deg.iter().map(|p| p[s]).collect();
        unwrap_degrees(&mut column);
        for (p, x) in phase_deg.iter_mut().zip(column) {
            p[s] = x;
        }
    }
    Ok(FrequencyResponse { frequencies: frequencies.to_vec(), states: lin.states, magnitude_db, phase_deg })
}

/// Phases (degrees) at increasing frequencies unwrapped: no jump larger than 180 degrees between
/// neighbours.
pub fn unwrap_degrees(phases: &mut [f64]) {
    for k in 1..phases.len() {
        let previous = phases[k - 1];
        let mut p = phases[k];
        while p - previous > 180.0 {
            p -= 360.0;
        }
        while p - previous < -180.0 {
            p += 360.0;
        }
        phases[k] = p;
    }
}
