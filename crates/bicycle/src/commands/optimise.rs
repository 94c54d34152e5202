//! `optimise`: the bicycle with the lowest handling quality metric at a speed, over chosen
//! parameters within bounds.

use serde::Serialize;

use crate::control::design::Options;
use crate::control::optimise::{optimise as search, Budget, Variable};
use crate::control::{Input, Rule};
use crate::error::BicycleError;
use crate::params::ParameterSet;
use crate::report::{Cell, Report, Table};
use crate::system::System;

/// One variable of the search: its bounds, start and optimum.
#[derive(Clone, Debug, Serialize)]
pub struct OptimisedVariable {
    /// A model parameter or a benchmark quantity.
    pub name: String,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// The starting bicycle's value.
    pub start: f64,
    /// The optimal bicycle's value.
    pub optimal: f64,
}

/// `optimise`.
#[derive(Clone, Debug, Serialize)]
pub struct OptimiseReport {
    /// The model.
    pub model: String,
    /// Forward speed (m/s).
    pub speed: f64,
    /// The rider's torque.
    pub input: Input,
    /// The inner loops' rule.
    pub rule: Rule,
    /// The variables.
    pub variables: Vec<OptimisedVariable>,
    /// The metric's peak of the starting bicycle.
    pub start_hqm: f64,
    /// The metric's peak of the optimal bicycle.
    pub optimal_hqm: f64,
    /// Objective evaluations made.
    pub evaluations: usize,
    /// The search's random seed.
    pub seed: u64,
    /// The optimal bicycle's parameter set.
    #[serde(skip)]
    pub set: ParameterSet,
}

/// Parse `NAME=LOWER:UPPER` (`c=0.02:0.2`).
pub fn parse_bounds(text: &str) -> Result<Variable, BicycleError> {
    let bad =
        |reason: &str| BicycleError::BadRange { input: crate::limits::clip(text), reason: reason.into() };
    let (name, range) =
        text.split_once('=').ok_or_else(|| bad("it takes NAME=LOWER:UPPER, for example c=0.02:0.2"))?;
    let (lower, upper) = range.split_once(':').ok_or_else(|| bad("the bounds are LOWER:UPPER"))?;
    let number = |s: &str| s.trim().parse::<f64>().ok().filter(|x| x.is_finite());
    let (Some(lower), Some(upper)) = (number(lower), number(upper)) else {
        return Err(bad("the bounds must be finite numbers"));
    };
    Ok(Variable { name: name.trim().to_string(), lower, upper })
}

/// `optimise`: the bicycle of `system` with the lowest metric peak at `speed` over `variables`.
pub fn optimise(
    system: &System,
    speed: f64,
    options: &Options,
    variables: &[Variable],
    budget: Budget,
) -> Result<OptimiseReport, BicycleError> {
    if variables.is_empty() {
        return Err(BicycleError::BadRange {
            input: String::new(),
            reason: "optimise needs at least one --vary NAME=LOWER:UPPER".into(),
        });
    }
    let optimum = search(system, speed, options, variables, budget)?;
    let mut set = optimum.system.set().clone();
    set.name = format!("{}-optimal-{speed}", system.set().name);
    set.source = format!(
        "bicycle optimise: {} with the handling quality metric's peak at {speed} m/s minimised over {} by CMA-ES \
         (seed {}), from {} to {}",
        system.set().name,
        variables.iter().map(|v| v.name.as_str()).collect::<Vec<_>>().join(", "),
        budget.seed,
        crate::number::number(optimum.start),
        crate::number::number(optimum.best)
    );
    Ok(OptimiseReport {
        model: system.info().name.to_string(),
        speed,
        input: options.input,
        rule: options.rule,
        variables: optimum
            .variables
            .iter()
            .map(|(v, start, optimal)| OptimisedVariable {
                name: v.name.clone(),
                lower: v.lower,
                upper: v.upper,
                start: *start,
                optimal: *optimal,
            })
            .collect(),
        start_hqm: optimum.start,
        optimal_hqm: optimum.best,
        evaluations: optimum.evaluations,
        seed: budget.seed,
        set,
    })
}

impl Report for OptimiseReport {
    fn command(&self) -> &'static str {
        "optimise"
    }

    fn table(&self) -> Table {
        let mut t = Table::new(&["variable", "lower", "upper", "start", "optimal"]);
        for v in &self.variables {
            t.row(vec![
                v.name.as_str().into(),
                v.lower.into(),
                v.upper.into(),
                v.start.into(),
                v.optimal.into(),
            ]);
        }
        t.row(vec![
            "HQM peak".into(),
            Cell::None,
            Cell::None,
            self.start_hqm.into(),
            self.optimal_hqm.into(),
        ]);
        t
    }

    fn notes(&self) -> Vec<String> {
        vec![format!(
            "{} at {} m/s: the handling quality metric's peak minimised by CMA-ES in {} evaluations (seed {})",
            self.model,
            crate::number::number(self.speed),
            self.evaluations,
            self.seed
        )]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::design::design;

    #[test]
    fn the_optimum_handles_better_is_the_same_every_run_and_loads_back() {
        let system = System::new("whipple", "benchmark", &[]).unwrap();
        let variables = [parse_bounds("c=0:0.3").unwrap(), parse_bounds("lam=0.1:0.6").unwrap()];
        let budget = Budget { evaluations: 40, seed: 7 };
        let run = || optimise(&system, 5.0, &Options::default(), &variables, budget).unwrap();
        let (a, b) = (run(), run());
        assert!(a.optimal_hqm < a.start_hqm, "{} is not below {}", a.optimal_hqm, a.start_hqm);
        assert_eq!(
            a.variables.iter().map(|v| v.optimal).collect::<Vec<_>>(),
            b.variables.iter().map(|v| v.optimal).collect::<Vec<_>>()
        );
        for v in &a.variables {
            assert!((v.lower..=v.upper).contains(&v.optimal), "{v:?}");
        }
        // The saved set is the optimal bicycle: its benchmark trail and tilt, and its metric.
        let again = System::from_set("whipple", a.set.clone(), &[]).unwrap();
        let b = crate::params::moore_to_benchmark(again.set()).unwrap();
        assert!(
            (b.c - a.variables[0].optimal).abs() < 1e-12 && (b.lam - a.variables[1].optimal).abs() < 1e-12
        );
        let start = design(&system, 5.0, &Options::default()).unwrap().unwrap().operator.gains;
        let d = design(&again, 5.0, &Options { guess: Some(start), ..Options::default() }).unwrap().unwrap();
        assert!(
            (d.hqm_peak.0 - a.optimal_hqm).abs() <= 1e-12 * a.optimal_hqm,
            "{} {}",
            d.hqm_peak.0,
            a.optimal_hqm
        );
        assert!(parse_bounds("c=1").is_err() && parse_bounds("c=a:b").is_err());
    }
}
