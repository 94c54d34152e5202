//! Eigenvalues of the reduced linear model over a sweep of speeds or of a parameter: each step
//! linearised (three times in all where `A(v)` is quadratic in the speed), analysed on the cores,
//! its modes tracked from step to step and named.

use super::names::names_by;
use super::scheduler::parallel_map;
use crate::error::BicycleError;
use crate::linear::{linearize_reduced, reduced_a, reduced_variables, SpeedPolynomial};
use crate::progress::{Progress, Silent};
use crate::report::{Cell, Table};
use crate::system::System;
use kane_runtime::{eigensystem, mode_order, Complex, DMatrix, DVector, EigenvalueSolver, Phase};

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
    /// The name of each tracked mode (see [`mode_names`]), the same in plots and tables.
    pub names: Vec<String>,
}

impl Sweep {
    /// The eigenvalue table: the varied quantity (its column titled `x`), then each mode's real and
    /// imaginary part (`re1 weave`, `im1 weave`, ...), a row per step.
    pub fn table(&self, x: &str) -> Table {
        let mut header = vec![x.to_string()];
        for (k, name) in self.names.iter().enumerate() {
            header.push(format!("re{} {name}", k + 1));
            header.push(format!("im{} {name}", k + 1));
        }
        let mut t = Table::new(&header);
        for (x, step) in self.values.iter().zip(&self.eigenvalues) {
            let mut row = vec![Cell::Number(*x)];
            row.extend(step.iter().flat_map(|z| [Cell::Number(z.re), Cell::Number(z.im)]));
            t.row(row);
        }
        t
    }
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
        name: crate::limits::clip(state),
        known: lin.states.join(", "),
    })
}

/// Linearise at every step with `at` (the reduced `A`), analyse, track and name the modes;
/// `progress` hears of each step. The steps are independent, so they are spread over the cores; the
/// results do not depend on how.
fn sweep(
    system: &System,
    variable: &str,
    values: &[f64],
    vectors: Vectors,
    progress: &dyn Progress,
    at: impl Fn(f64, &mut DMatrix<f64>) -> Result<(), BicycleError> + Sync,
) -> Result<Sweep, BicycleError> {
    let phase = match vectors {
        Vectors::Phase(Some(k)) => Phase::Component(k),
        _ => Phase::Largest,
    };
    let here = |x: f64, e: BicycleError| BicycleError::AtSweepValue {
        variable: variable.to_string(),
        value: x,
        source: Box::new(e),
    };
    // Each thread's solver starts from its previous step: the steps of a sweep are close. Its
    // matrix is reused from step to step.
    type State = (EigenvalueSolver, DMatrix<f64>);
    let analyse = |(solver, a): &mut State, x: f64| -> Result<StepModes, BicycleError> {
        at(x, a).map_err(|e| here(x, e))?;
        if vectors == Vectors::None {
            let mut values = Vec::new();
            solver.eigenvalues(a, &mut values).map_err(|e| here(x, e.into()))?;
            Ok((values, Vec::new()))
        } else {
            let e = eigensystem(a, phase).map_err(|e| here(x, e.into()))?;
            Ok((e.values, e.vectors))
        }
    };
    let (mut eigenvalues, raw_vectors): (Vec<_>, Vec<_>) =
        parallel_map(values, progress, || (EigenvalueSolver::new(), DMatrix::zeros(0, 0)), analyse)?
            .into_iter()
            .unzip();
    let order = mode_order(&eigenvalues)?;
    // Each step's eigenvalues put in tracked order where they are (no copy of the sweep).
    let mut scratch = Vec::new();
    for (step, o) in eigenvalues.iter_mut().zip(&order) {
        scratch.clear();
        scratch.extend(o.iter().map(|&j| step[j]));
        step.copy_from_slice(&scratch);
    }
    let eigenvectors: Vec<Vec<DVector<Complex<f64>>>> = if vectors == Vectors::None {
        Vec::new()
    } else {
        let tracked = |(raw, o): (&StepVectors, &Vec<usize>)| o.iter().map(|&j| raw[j].clone()).collect();
        raw_vectors.iter().zip(&order).map(tracked).collect()
    };
    let (states, _) = reduced_variables(system);
    // The eigenvectors name the modes; without them asked for, only the steps the names are read
    // at compute theirs, once each, for the eigenvalues the sweep found there (so in tracked order).
    let computed: Vec<std::cell::OnceCell<Option<StepVectors>>> =
        values.iter().map(|_| std::cell::OnceCell::new()).collect();
    let vectors_at = |step: usize| -> Option<StepVectors> {
        if vectors != Vectors::None {
            return Some(eigenvectors[step].clone());
        }
        let compute = || {
            let mut a = DMatrix::zeros(0, 0);
            at(values[step], &mut a).ok()?;
            kane_runtime::eigenvectors(&a, &eigenvalues[step], phase).ok()
        };
        computed[step].get_or_init(compute).clone()
    };
    let names = names_by(system, &states, &eigenvalues, &vectors_at);
    Ok(Sweep {
        variable: variable.to_string(),
        values: values.to_vec(),
        states,
        eigenvalues,
        eigenvectors,
        names,
    })
}

/// One step's eigenvectors.
type StepVectors = Vec<DVector<Complex<f64>>>;

/// One step's eigenvalues and (if asked for) eigenvectors, in the eigenvalues' sorted order.
type StepModes = (Vec<Complex<f64>>, StepVectors);

/// Eigenvalues of the reduced linear model at speed `v`, sorted by real part.
pub fn eigenvalues_at(system: &System, v: f64) -> Result<Vec<Complex<f64>>, BicycleError> {
    crate::linear::reduced_eigenvalues(system, v)
}

/// Eigenvalues (and eigenvectors, if asked) over a sweep of speeds.
pub fn speed_sweep(system: &System, speeds: &[f64], vectors: Vectors) -> Result<Sweep, BicycleError> {
    speed_sweep_with(system, speeds, vectors, &Silent)
}

/// [`speed_sweep`], telling `progress` of each step.
pub fn speed_sweep_with(
    system: &System,
    speeds: &[f64],
    vectors: Vectors,
    progress: &dyn Progress,
) -> Result<Sweep, BicycleError> {
    let lo = speeds.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // Three linearisations instead of one per speed, where the model's A is quadratic in v.
    let fitted = if speeds.len() > 8 && speeds.iter().all(|&v| crate::checks::check_speed(v).is_ok()) {
        SpeedPolynomial::fit(system, lo, hi).ok().flatten()
    } else {
        None
    };
    sweep(system, "speed", speeds, vectors, progress, |v, a| {
        if let Some(fit) = &fitted {
            fit.at_into(v, a);
            if a.iter().all(|x| x.is_finite()) {
                return Ok(());
            }
        }
        *a = reduced_a(system, v)?;
        Ok(())
    })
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
    parameter_sweep_with(system, v, name, values, vectors, &Silent)
}

/// [`parameter_sweep`], telling `progress` of each step.
pub fn parameter_sweep_with(
    system: &System,
    v: f64,
    name: &str,
    values: &[f64],
    vectors: Vectors,
    progress: &dyn Progress,
) -> Result<Sweep, BicycleError> {
    match system.info().parameter(name) {
        Some(_) => sweep(system, name, values, vectors, progress, |x, a| {
            *a = reduced_a(&system.with_parameter(name, x)?, v)?;
            Ok(())
        }),
        None => sweep(system, name, values, vectors, progress, |x, a| {
            let mut nominal: Vec<(String, f64)> =
                system.nominal().iter().filter(|(n, _)| n != name).cloned().collect();
            nominal.push((name.to_string(), x));
            *a = reduced_a(&system.clone().with_nominal(&nominal), v)?;
            Ok(())
        }),
    }
}
