//! The bicycle that handles best: the handling quality metric's peak at a speed minimised over
//! chosen parameters within bounds by CMA-ES (the `cmaes` crate), as HumanControl's
//! `optimal_bicycle.m` does (Moore, Hubbard and Hess, "An Optimal Handling Bicycle", BMD 2016).
//!
//! A variable is a parameter of the model (`if22`, the front wheel's spin inertia) or a benchmark
//! quantity of the bicycle (`w` wheelbase, `c` trail, `lam` steer axis tilt, `rF` front wheel
//! radius, any of the benchmark names; see [`System::with_values`]). Each candidate goes through
//! the checked door of [`System::from_set`]; one that it refuses, or where the rules give no stable controller, scores
//! as HumanControl's `objective.m` scores an unstable one, worse than any stable bicycle. The inner
//! gains continue the starting bicycle's (the rules' roots nearest them) and must stay within
//! [`GAIN_BAND`] of them.

use cmaes::{CMAESOptions, DVector};
use serde::Serialize;

use super::design::{design, Options};
use super::Failure;
use crate::error::BicycleError;
use crate::system::System;

/// A variable of the search and its bounds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Variable {
    /// A model parameter or a benchmark name.
    pub name: String,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

/// How long the search runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    /// The most objective evaluations.
    pub evaluations: usize,
    /// The random seed: the same seed, the same search.
    pub seed: u64,
}

impl Default for Budget {
    fn default() -> Budget {
        Budget { evaluations: 600, seed: 1 }
    }
}

/// The search's result.
#[derive(Clone, Debug)]
pub struct Optimum {
    /// The variables with their starting and optimal values.
    pub variables: Vec<(Variable, f64, f64)>,
    /// The metric's peak of the starting bicycle.
    pub start: f64,
    /// The metric's peak of the optimal bicycle.
    pub best: f64,
    /// Objective evaluations made.
    pub evaluations: usize,
    /// The optimal bicycle.
    pub system: System,
}

/// The score of a candidate that has no stable controller: worse than any stable bicycle's peak.
fn unstable_score(failure: &Failure) -> f64 {
    match failure {
        Failure::Unstable { eigenvalue, .. } => 1e3 + 1e3 * eigenvalue.re.max(0.0),
        _ => 1e4,
    }
}

/// How far (a factor either way) a candidate's inner gains may be from the starting bicycle's. The
/// rules have other roots: a roll-rate gain near zero with a huge roll gain meets them for some
/// bicycles, and the metric, divided by the roll gain, is then small without the bicycle handling
/// any better (HumanControl's own `Optimal05SteerGains.txt` has such rows, with a negative
/// kDelta). Within this band the operator is the starting bicycle's kind of rider.
pub const GAIN_BAND: f64 = 3.0;

/// The metric's peak of `system` at `v`, or the score of a bicycle without a stable controller of
/// the starting bicycle's kind (inner gains within [`GAIN_BAND`] of `start`).
fn score(system: &System, v: f64, options: &Options, start: &[f64; 5]) -> f64 {
    match design(system, v, options) {
        Ok(Ok(d)) => {
            let outside = (0..2)
                .map(|i| d.operator.gains[i] / start[i])
                .filter(|r| !(1.0 / GAIN_BAND..=GAIN_BAND).contains(r))
                .map(|r| if r > 0.0 { r.ln().abs() } else { 10.0 })
                .sum::<f64>();
            if outside > 0.0 {
                1e3 + outside
            } else {
                d.hqm_peak.0
            }
        }
        Ok(Err(f)) => unstable_score(&f),
        Err(_) => 1e5,
    }
}

/// The variables' names with `values`.
fn named(variables: &[Variable], values: &[f64]) -> Vec<(String, f64)> {
    variables.iter().zip(values).map(|(v, &x)| (v.name.clone(), x)).collect()
}

/// Minimise the handling quality metric's peak at speed `v` over `variables`, from `system`'s
/// values (each within its bounds), for the rider of `options`.
pub fn optimise(
    system: &System,
    v: f64,
    options: &Options,
    variables: &[Variable],
    budget: Budget,
) -> Result<Optimum, BicycleError> {
    let mut start = Vec::new();
    for var in variables {
        let x = system.value(&var.name)?;
        let ordered = var.lower < var.upper;
        if !ordered || !(var.lower..=var.upper).contains(&x) {
            return Err(BicycleError::BadRange {
                input: format!("{}={}:{}", var.name, var.lower, var.upper),
                reason: format!(
                    "the bounds must hold the bicycle's own value {x} with the lower below the upper"
                ),
            });
        }
        start.push(x);
    }
    let start_design = match design(system, v, options)? {
        Ok(d) => d,
        Err(f) => return Err(BicycleError::NoController { speed: v, why: f.to_string() }),
    };
    let start_score = start_design.hqm_peak.0;
    // Every candidate's inner gains continue the starting bicycle's (the roots nearest them), so
    // the search follows one branch of the rules' roots and does not jump to a degenerate one.
    let start_gains = start_design.operator.gains;
    let options = &Options { guess: Some(start_gains), ..*options };
    // Each variable scaled to [0, 1] on its bounds; a point outside them scores its distance
    // beyond, added to the bounded point's score.
    let scale = |y: &DVector<f64>| -> (Vec<f64>, f64) {
        let mut outside = 0.0;
        let x = variables
            .iter()
            .zip(y.iter())
            .map(|(var, &yi)| {
                let clamped = yi.clamp(0.0, 1.0);
                outside += (yi - clamped).powi(2);
                var.lower + clamped * (var.upper - var.lower)
            })
            .collect();
        (x, outside)
    };
    let objective = |y: &DVector<f64>| -> f64 {
        let (x, outside) = scale(y);
        let candidate = system.with_values(&named(variables, &x));
        candidate.map_or(1e5, |s| score(&s, v, options, &start_gains)) + 1e4 * outside
    };
    let y0: Vec<f64> =
        variables.iter().zip(&start).map(|(var, &x)| (x - var.lower) / (var.upper - var.lower)).collect();
    let mut cmaes = CMAESOptions::new(y0.clone(), 0.2)
        .seed(budget.seed)
        .max_function_evals(budget.evaluations)
        .tol_fun(1e-9)
        .build(objective)
        .map_err(|e| BicycleError::BadRange {
            input: "--max-evaluations".into(),
            reason: format!("{e:?}"),
        })?;
    let result = cmaes.run_parallel();
    let (best_y, best_score) = match result.overall_best {
        Some(best) if best.value < start_score => {
            (best.point.iter().copied().collect::<Vec<_>>(), best.value)
        }
        _ => (y0, start_score),
    };
    let (best_x, _) = scale(&DVector::from_vec(best_y));
    let best_system = system.with_values(&named(variables, &best_x))?;
    Ok(Optimum {
        variables: variables.iter().cloned().zip(start).zip(best_x).map(|((v, a), b)| (v, a, b)).collect(),
        start: start_score,
        best: best_score,
        evaluations: cmaes.function_evals(),
        system: best_system,
    })
}
