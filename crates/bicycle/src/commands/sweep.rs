//! `sweep` (and the report `eig` shares): eigenvalues at one speed against a parameter or a nominal
//! speed, modes named and tracked, eigenvectors when asked for; drawn as eigenvalues against the
//! varied quantity.

use crate::chart::{Axis, Chart};
use crate::error::BicycleError;
use crate::modes::{self, Sweep, Vectors};
use crate::plots::{self, Plot};
use crate::progress::Progress;
use crate::report::{number, Cell, Key, Report, Table};
use crate::system::System;
use kane_runtime::Complex;
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

/// Whether eigenvectors are reported, and whose component fixes their phase.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct VectorRequest {
    /// Report the eigenvectors.
    pub vectors: bool,
    /// Make this state's component real and positive (implies `vectors`); the largest when `None`.
    pub phase: Option<String>,
}

impl VectorRequest {
    /// What the sweep computes of the eigenvectors of `system` at speed `v`.
    pub(super) fn choice(&self, system: &System, v: f64) -> Result<Vectors, BicycleError> {
        if !self.vectors && self.phase.is_none() {
            return Ok(Vectors::None);
        }
        let k = self.phase.as_deref().map(|s| modes::state_index(system, v, s)).transpose()?;
        Ok(Vectors::Phase(k))
    }
}

/// `eig` and `sweep`: eigenvalues (and eigenvectors) against speed or a parameter, modes named.
#[derive(Clone, Debug)]
pub struct SweepReport {
    /// `eig` or `sweep`.
    pub command: &'static str,
    /// The model.
    pub model: String,
    /// The unit of the varied quantity.
    pub unit: String,
    /// What was varied and its values, the modes' names, the eigenvalues and (when asked for)
    /// the eigenvectors.
    pub sweep: Sweep,
    /// The run, as a chart's title names it (`whipple eigenvalues (benchmark)`).
    pub title: String,
    /// `std[step][mode]`: each eigenvalue's `[re, im]` standard deviations to first order, where
    /// the parameters carry uncertainties (`None` for a repeated eigenvalue, which has no derivative).
    pub std: Option<EigenvalueStd>,
    /// The eigenvalues over Monte Carlo samples of the parameters, on request.
    pub monte_carlo: Option<MonteCarloEigenvalues>,
    /// For a model with tyres that slip, the same sweep of the knife-edge model (the same
    /// components and parameters without the tyres), drawn beside it: (its model's name, sweep).
    pub knife_edge: Option<(String, Sweep)>,
}

/// The eigenvalues at each step over samples of the parameters.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MonteCarloEigenvalues {
    /// Samples drawn.
    pub samples: usize,
    /// Their seed.
    pub seed: u64,
    /// Samples the model refused or whose analysis failed.
    pub failed: usize,
    /// `mean[step][mode]`: `[re, im]`.
    pub mean: Vec<Vec<[f64; 2]>>,
    /// `std[step][mode]`: `[re, im]`, the sample standard deviations.
    pub std: Vec<Vec<[f64; 2]>>,
}

impl SweepReport {
    /// The report of `command` on `system`'s `sweep` of a quantity in `unit`.
    pub(super) fn new(
        command: &'static str,
        system: &System,
        sweep: Sweep,
        unit: &str,
        title: String,
    ) -> Self {
        SweepReport {
            command,
            model: system.info().name.to_string(),
            unit: unit.to_string(),
            sweep,
            title,
            std: None,
            monte_carlo: None,
            knife_edge: None,
        }
    }

    fn at(&self, step: usize) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        self.sweep
            .values
            .get(step)
            .map_or_else(String::new, |x| format!(" at {} {}{unit}", self.sweep.variable, number(*x)))
    }
}

/// `[step][mode]`: an eigenvalue's `[re, im]` standard deviations, `None` where it has none.
pub type EigenvalueStd = Vec<Vec<Option<[f64; 2]>>>;

/// A sequence serialised from the iterator a closure makes.
struct Seq<F>(F);

impl<F: Fn() -> I, I: IntoIterator<Item: Serialize>> Serialize for Seq<F> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq((self.0)())
    }
}

/// A complex number as `[re, im]`.
fn pair(z: &Complex<f64>) -> [f64; 2] {
    [z.re, z.im]
}

/// The contract's shapes: `eig` `{"model", "speeds", "modes", "eigenvalues"}`, `sweep` `{"model",
/// "variable", "values", "modes", "eigenvalues"}`, with `"states", "eigenvectors"` when asked for;
/// each complex number as `[re, im]`.
impl Serialize for SweepReport {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let sweep = &self.sweep;
        let mut map = s.serialize_map(None)?;
        map.serialize_entry("model", &self.model)?;
        if self.command == "eig" {
            map.serialize_entry("speeds", &sweep.values)?;
        } else {
            map.serialize_entry("variable", &sweep.variable)?;
            map.serialize_entry("values", &sweep.values)?;
        }
        map.serialize_entry("modes", &sweep.names)?;
        let eigenvalues = Seq(|| sweep.eigenvalues.iter().map(|step| Seq(move || step.iter().map(pair))));
        map.serialize_entry("eigenvalues", &eigenvalues)?;
        if !sweep.eigenvectors.is_empty() {
            map.serialize_entry("states", &sweep.states)?;
            let vectors = Seq(|| {
                sweep
                    .eigenvectors
                    .iter()
                    .map(|step| Seq(move || step.iter().map(|v| Seq(move || v.iter().map(pair)))))
            });
            map.serialize_entry("eigenvectors", &vectors)?;
        }
        if let Some(std) = &self.std {
            #[derive(Serialize)]
            struct Std<'a> {
                eigenvalues: &'a [Vec<Option<[f64; 2]>>],
            }
            map.serialize_entry("std", &Std { eigenvalues: std })?;
        }
        if let Some(mc) = &self.monte_carlo {
            map.serialize_entry("monte_carlo", mc)?;
        }
        map.end()
    }
}

impl Report for SweepReport {
    fn command(&self) -> &'static str {
        self.command
    }

    /// A row per step (`re1 weave`, `im1 weave`, ...), or with eigenvectors a row per step and
    /// mode, with the eigenvalue and each state's component.
    fn table(&self) -> Table {
        let sweep = &self.sweep;
        if sweep.eigenvectors.is_empty() {
            let mut t = sweep.table(&sweep.variable);
            for (row, std) in t.rows.iter_mut().zip(self.std.iter().flatten()) {
                for (k, s) in std.iter().enumerate() {
                    for (part, s) in s.iter().flatten().enumerate() {
                        if let Some(Cell::Number(x)) = row.get(1 + 2 * k + part).cloned() {
                            row[1 + 2 * k + part] = Cell::Uncertain(x, *s);
                        }
                    }
                }
            }
            if let Some(mc) = &self.monte_carlo {
                for (k, name) in sweep.names.iter().enumerate() {
                    t.header.push(format!("re{} {name} (Monte Carlo, {} samples)", k + 1, mc.samples));
                    t.header.push(format!("im{} {name} (Monte Carlo, {} samples)", k + 1, mc.samples));
                }
                for ((row, mean), std) in t.rows.iter_mut().zip(&mc.mean).zip(&mc.std) {
                    for (m, s) in mean.iter().zip(std) {
                        row.extend([Cell::Uncertain(m[0], s[0]), Cell::Uncertain(m[1], s[1])]);
                    }
                }
            }
            return t;
        }
        let mut header = vec![sweep.variable.clone(), "mode".into(), "name".into(), "re".into(), "im".into()];
        for s in &sweep.states {
            header.push(format!("{s} re"));
            header.push(format!("{s} im"));
        }
        let mut t = Table::new(&header);
        for (step, x) in sweep.values.iter().enumerate() {
            for (k, z) in sweep.eigenvalues[step].iter().enumerate() {
                let mut row = vec![
                    Cell::Number(*x),
                    Cell::Number((k + 1) as f64),
                    sweep.names[k].as_str().into(),
                    z.re.into(),
                    z.im.into(),
                ];
                row.extend(
                    sweep.eigenvectors[step][k].iter().flat_map(|c| [Cell::Number(c.re), Cell::Number(c.im)]),
                );
                t.row(row);
            }
        }
        t
    }

    fn describe(&self, path: &[Key]) -> Option<String> {
        let sweep = &self.sweep;
        let mode = |k: usize| {
            format!("mode {}{}", k + 1, sweep.names.get(k).map_or(String::new(), |n| format!(" ({n})")))
        };
        match path {
            [Key::Name(n), Key::Index(step)] if n == "speeds" || n == "values" => {
                Some(format!("{} number {}", sweep.variable, step + 1))
            }
            [Key::Name(n), Key::Index(step), Key::Index(k), ..] if n == "eigenvalues" => {
                Some(format!("the eigenvalue of {}{}", mode(*k), self.at(*step)))
            }
            [Key::Name(n), Key::Index(step), Key::Index(k), Key::Index(i), ..] if n == "eigenvectors" => {
                Some(format!(
                    "the {} component of the eigenvector of {}{}",
                    sweep.states.get(*i)?,
                    mode(*k),
                    self.at(*step)
                ))
            }
            _ => None,
        }
    }
}

/// The eigenvalues against the varied quantity, its axis labelled with its unit.
impl Plot for SweepReport {
    fn chart(&self) -> Chart {
        let variable = &self.sweep.variable;
        let label =
            if self.unit.is_empty() { variable.clone() } else { format!("{variable} [{}]", self.unit) };
        match &self.knife_edge {
            None => plots::sweep(&self.sweep, &self.title, Axis::new(label), None, &self.unit),
            Some((knife, knife_sweep)) => plots::beside_knife_edge(
                (knife, knife_sweep),
                (&self.model, &self.sweep),
                &self.title,
                Axis::new(label),
                &self.unit,
            ),
        }
    }
}

/// The unit of a parameter or speed of the model.
fn unit_of(system: &System, name: &str) -> String {
    let info = system.info();
    let var = info.parameters.iter().chain(info.speeds).find(|v| v.name == name);
    var.map_or(String::new(), |v| v.unit.to_string())
}

/// `sweep`: eigenvalues at speed `speed` against `name` (a parameter or a nominal speed) at
/// `values` (see [`modes::parse_vary`]).
pub fn sweep(
    system: &System,
    speed: f64,
    name: &str,
    values: &[f64],
    vectors: &VectorRequest,
    progress: &dyn Progress,
) -> Result<SweepReport, BicycleError> {
    let choice = vectors.choice(system, speed)?;
    let sweep = modes::parameter_sweep_with(system, speed, name, values, choice, progress)?;
    let title = format!("{} eigenvalues at {speed} m/s ({})", system.info().name, system.set().name);
    Ok(SweepReport::new("sweep", system, sweep, &unit_of(system, name), title))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::{render, Format};

    #[test]
    fn a_non_finite_eigenvalue_is_an_error_naming_the_mode_and_speed() {
        let z = Complex::new;
        let report = SweepReport {
            std: None,
            monte_carlo: None,
            knife_edge: None,
            command: "eig",
            model: "whipple".into(),
            unit: "m/s".into(),
            sweep: Sweep {
                variable: "speed".into(),
                values: vec![1e200],
                states: vec!["q4".into(), "q7".into(), "u4".into(), "u7".into()],
                eigenvalues: vec![vec![z(1.0, 2.0), z(1.0, -2.0), z(f64::NAN, 0.0), z(-3.0, 0.0)]],
                eigenvectors: Vec::new(),
                names: vec!["weave".into(), "weave".into(), "capsize".into(), "caster".into()],
            },
            title: String::new(),
        };
        for format in [Format::Text, Format::Csv, Format::Json] {
            assert_eq!(
                render(&report, format).unwrap_err().to_string(),
                "eig: the eigenvalue of mode 3 (capsize) at speed 1e200 m/s is not finite"
            );
        }
    }
}
