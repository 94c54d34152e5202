//! Eigenvalues against speed or any parameter, the Whipple modes by name, and critical speeds.

use crate::error::BicycleError;
use crate::linear::{linearize_reduced, reduced_a, reduced_variables, SpeedPolynomial};
use crate::progress::{Progress, Silent};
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

/// Fewest steps per thread worth a thread of its own.
const STEPS_PER_THREAD: usize = 32;

/// Steps one state from `init` serves (a warm-started solver): every block of this many steps
/// starts afresh, so each step's result is the same whatever the number of cores.
const STATE_RUN: usize = 32;

/// `f` of every value, in order, spread over the available cores: the values go in blocks of
/// [`STATE_RUN`] steps, each with a fresh state from `init`, to whichever thread is free next (a
/// pool thread wakes tens of microseconds late and may run slower, so a fixed split left one core
/// idle for a fifth of a sweep). The first error in the order of the values is returned.
/// `progress` hears from this thread how many steps all threads have finished.
fn parallel_map<T: Send + Sync, S>(
    values: &[f64],
    progress: &dyn Progress,
    init: impl Fn() -> S + Sync,
    f: impl Fn(&mut S, f64) -> Result<T, BicycleError> + Sync,
) -> Result<Vec<T>, BicycleError> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::OnceLock;
    let total = values.len();
    // Asked once: the standard library reads the cgroup limits from files on every call.
    static CORES: OnceLock<usize> = OnceLock::new();
    let cores = *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, usize::from));
    let threads = cores.min(total / STEPS_PER_THREAD).max(1);
    let blocks: Vec<&[f64]> = values.chunks(STATE_RUN).collect();
    let slots: Vec<OnceLock<Result<Vec<T>, BicycleError>>> = blocks.iter().map(|_| OnceLock::new()).collect();
    let (next, finished) = (AtomicUsize::new(0), AtomicUsize::new(0));
    /// Counts a block's steps as finished when dropped, so a panicking block still ends the wait.
    struct Finished<'a>(&'a AtomicUsize, usize);
    impl Drop for Finished<'_> {
        fn drop(&mut self) {
            self.0.fetch_add(self.1, Ordering::AcqRel);
        }
    }
    let work = |progress: Option<&dyn Progress>| loop {
        let b = next.fetch_add(1, Ordering::Relaxed);
        let Some(block) = blocks.get(b) else { break };
        let counted = Finished(&finished, block.len());
        let mut state = init();
        let _ = slots[b].set(block.iter().map(|&x| f(&mut state, x)).collect());
        drop(counted);
        if let Some(progress) = progress {
            progress.update("eigenvalues", finished.load(Ordering::Acquire) as u64, total as u64);
        }
    };
    rayon::in_place_scope(|scope| {
        for _ in 1..threads {
            scope.spawn(|_| work(None));
        }
        work(Some(progress));
        // The other threads' last blocks: waited for spinning (a block takes microseconds, while a
        // thread put to sleep takes about a hundred to wake).
        while finished.load(Ordering::Acquire) < total {
            std::hint::spin_loop();
        }
    });
    progress.update("eigenvalues", total as u64, total as u64);
    let mut out = Vec::with_capacity(total);
    for slot in slots {
        out.extend(slot.into_inner().expect("every block ran")?);
    }
    Ok(out)
}

/// `count` evenly spaced values from `start` to `stop` inclusive (`START:STOP:COUNT`).
pub fn parse_range(input: &str) -> Result<Vec<f64>, BicycleError> {
    let bad = |reason: &str| BicycleError::BadRange {
        input: crate::limits::clip(input),
        reason: reason.to_string(),
    };
    let parts: Vec<&str> = input.split(':').collect();
    let [start, stop, count] = parts[..] else { return Err(bad("it needs three parts separated by `:`")) };
    let number = |s: &str| -> Result<f64, BicycleError> {
        let x: f64 =
            s.trim().parse().map_err(|_| bad(&format!("`{}` is not a number", crate::limits::clip(s))))?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(bad(&format!("`{}` is not finite", crate::limits::clip(s))))
        }
    };
    let (start, stop) = (number(start)?, number(stop)?);
    let count: usize = count
        .trim()
        .parse()
        .map_err(|_| bad(&format!("`{}` is not a whole number", crate::limits::clip(count))))?;
    if count == 0 {
        return Err(bad("COUNT must be at least 1"));
    }
    if count > crate::limits::MAX_POINTS {
        return Err(bad(&format!("COUNT must be at most {}", crate::limits::MAX_POINTS)));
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
    let fitted = if speeds.len() > 8 && speeds.iter().all(|&v| crate::limits::check_speed(v).is_ok()) {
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
                system.nominal.iter().filter(|(n, _)| n != name).cloned().collect();
            nominal.push((name.to_string(), x));
            *a = reduced_a(&system.clone().with_nominal(&nominal), v)?;
            Ok(())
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
    /// The caster root (real, most negative).
    pub caster: Complex<f64>,
}

/// Name the four eigenvalues of a two-degree-of-freedom bicycle: caster is the most negative real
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
        (2, 2) => Some(WhippleModes { weave: [complex[0], complex[1]], capsize: real[1], caster: real[0] }),
        (0, 4) => Some(WhippleModes { weave: [real[2], real[3]], capsize: real[1], caster: real[0] }),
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
    critical_speeds_with(system, max, &Silent)
}

/// [`critical_speeds`], telling `progress` of each of its three searches.
pub fn critical_speeds_with(
    system: &System,
    max: f64,
    progress: &dyn Progress,
) -> Result<CriticalSpeeds, BicycleError> {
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

/// Tolerance of "the same eigenvalue" when pairing conjugates, relative to its size.
const PAIR_TOLERANCE: f64 = 1e-8;

/// The group of coordinates a mode belongs to: the bicycle (roll and steer) or one other coordinate
/// of the reduced model (a rider's lean), with the number of eigenvalues it owns (two per coordinate).
struct Group {
    name: String,
    coordinates: Vec<usize>,
    capacity: usize,
}

/// The modes at one step as units: a complex pair (its two indices) or a real root (one).
fn units(values: &[Complex<f64>]) -> Vec<Vec<usize>> {
    let mut units = Vec::new();
    for_each_unit(values, &mut Vec::new(), |unit| units.push(unit.to_vec()));
    units
}

/// [`units`] one by one to `visit`, with `used` as scratch (a sweep's every step, not allocating).
fn for_each_unit(values: &[Complex<f64>], used: &mut Vec<bool>, mut visit: impl FnMut(&[usize])) {
    used.clear();
    used.resize(values.len(), false);
    for k in 0..values.len() {
        if used[k] {
            continue;
        }
        used[k] = true;
        let z = values[k];
        let partner = (z.im != 0.0)
            .then(|| {
                let tolerance = (PAIR_TOLERANCE * (1.0 + z.norm())).powi(2);
                (0..values.len()).find(|&j| !used[j] && (values[j] - z.conj()).norm_sqr() <= tolerance)
            })
            .flatten();
        match partner {
            Some(j) => {
                used[j] = true;
                visit(&[k, j]);
            }
            None => visit(&[k]),
        }
    }
}

/// The first words of a coordinate's doc, before `angle`, `relative` or `about`.
pub(crate) fn short_doc(doc: &str) -> &str {
    let cut = [" angle", " relative", " about", ","].iter().filter_map(|w| doc.find(w)).min();
    cut.map_or(doc, |c| &doc[..c]).trim()
}

/// A rider coordinate's mode name from its doc: the words before `angle`, `relative` or `about`
/// (`upper body lean angle relative to the rear frame` is `upper body lean`), and the coordinate.
fn coordinate_mode_name(name: &str, doc: &str) -> String {
    let words = short_doc(doc);
    if words.is_empty() {
        format!("{name} mode")
    } else {
        format!("{words} ({name})")
    }
}

/// Names of the modes at one step, if the bicycle's own four form the Whipple pattern there, and
/// how recognisable the bicycle's modes are there: the smallest share of roll and steer among them.
/// Each mode belongs to the group of coordinates its eigenvector is most in (the bicycle owns four
/// eigenvalues, every other coordinate two); the bicycle's four are named by [`whipple_modes`] and
/// every other group's by its coordinate.
fn names_at(
    groups: &[Group],
    values: &[Complex<f64>],
    vectors: &[DVector<Complex<f64>>],
) -> Option<(Vec<String>, f64)> {
    let units = units(values);
    let share = |unit: &[usize], g: &Group| -> f64 {
        let v = &vectors[unit[0]];
        let all: f64 = groups.iter().flat_map(|g| &g.coordinates).map(|&i| v[i].norm()).sum();
        g.coordinates.iter().map(|&i| v[i].norm()).sum::<f64>() / all.max(f64::MIN_POSITIVE)
    };
    let mut candidates: Vec<(f64, usize, usize)> = Vec::new();
    for (u, unit) in units.iter().enumerate() {
        for (g, group) in groups.iter().enumerate() {
            candidates.push((share(unit, group), u, g));
        }
    }
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut left: Vec<usize> = groups.iter().map(|g| g.capacity).collect();
    let mut owner: Vec<Option<usize>> = vec![None; units.len()];
    // Greedy by share, keeping room for the complex pairs still to place (a pair needs two free
    // places in one group).
    for (_, u, g) in candidates {
        if owner[u].is_some() || left[g] < units[u].len() {
            continue;
        }
        left[g] -= units[u].len();
        let pairs = (0..units.len()).filter(|&k| k != u && owner[k].is_none() && units[k].len() == 2).count();
        if pairs > left.iter().map(|l| l / 2).sum::<usize>() {
            left[g] += units[u].len();
            continue;
        }
        owner[u] = Some(g);
    }
    let mut names = vec![String::new(); values.len()];
    let bicycle: Vec<usize> =
        units.iter().zip(&owner).filter(|(_, o)| **o == Some(0)).flat_map(|(u, _)| u.clone()).collect();
    let recognisable = units
        .iter()
        .zip(&owner)
        .filter(|(_, o)| **o == Some(0))
        .map(|(u, _)| share(u, &groups[0]))
        .fold(f64::INFINITY, f64::min);
    let own: Vec<Complex<f64>> = bicycle.iter().map(|&k| values[k]).collect();
    let modes = whipple_modes(&own)?;
    // The Whipple pattern: one complex pair and two real roots, or four real roots.
    for &k in &bicycle {
        let z = values[k];
        names[k] = if z == modes.caster {
            "caster"
        } else if z == modes.capsize {
            "capsize"
        } else {
            "weave"
        }
        .to_string();
    }
    for (unit, o) in units.iter().zip(&owner) {
        if let Some(g) = o.filter(|&g| g > 0) {
            for &k in unit {
                names[k] = groups[g].name.clone();
            }
        }
    }
    names.iter().all(|n| !n.is_empty()).then_some((names, recognisable))
}

/// Most steps of a sweep whose eigenvectors [`mode_names`] reads when a model has coordinates
/// besides roll and steer: every step of a sweep of up to this many, else this many evenly spread.
const NAMING_STEPS: usize = 101;

/// The steps [`mode_names`] compares, in increasing order: every step, or [`NAMING_STEPS`] of them
/// evenly spread from the first to the last.
fn naming_steps(len: usize) -> Vec<usize> {
    if len <= NAMING_STEPS {
        (0..len).collect()
    } else {
        (0..NAMING_STEPS).map(|i| i * (len - 1) / (NAMING_STEPS - 1)).collect()
    }
}

/// The name of each tracked mode of a sweep, the same in every plot and table. The names are read
/// at one step and carried along each track (the tracks continue each other step to step), so a
/// mode keeps its name wherever its motion drifts to:
/// - at each step where the bicycle's own four eigenvalues (the modes most in roll and steer, four
///   of them, as a coordinate of a rider owns two) have the Whipple pattern (a complex pair and two
///   real roots, or else four real roots), the bicycle's modes are `weave`, `capsize` and `caster`
///   as [`whipple_modes`] names them, and each other mode is named by the coordinate it is most in
///   (`upper body lean (q9)`);
/// - the names are those of the step where the classic modes are most recognisable: with a complex
///   weave if any step has one, the step where the bicycle's four are most in roll and steer (the
///   least share among them largest; compared over [`NAMING_STEPS`] steps at most), the last such
///   of equal ones. Where roll and steer are the model's only coordinates every step is equal,
///   so the last: at high speed the bicycle's modes are most distinct, caster fast and in steer,
///   capsize slow and in roll. Where a rider's modes mix with the bicycle's at some speeds (the
///   flexible rider's weave is in the upper body's lean and twist at high speed), the weave is the
///   mode that is the weave where it is most in roll and steer, as the chapter follows it;
/// - two tracks with different names that are one complex pair somewhere in the sweep cannot be
///   told apart there, so both are named `A or B` (the GyroBike's caster and capsize at high
///   flywheel rates) rather than guessed, and so is every track joined to them through such pairs
///   (the flexible rider's capsize meets a pair of the rider's, and its other root leaves it as
///   the capsize of the higher speeds);
/// - without such a step, the modes are `mode 1`, `mode 2`, ...
pub fn mode_names(
    system: &System,
    states: &[String],
    eigenvalues: &[Vec<Complex<f64>>],
    eigenvectors: &[Vec<DVector<Complex<f64>>>],
) -> Vec<String> {
    if eigenvectors.len() != eigenvalues.len() {
        let n = eigenvalues.first().map_or(0, Vec::len);
        return (1..=n).map(|k| format!("mode {k}")).collect();
    }
    names_by(system, states, eigenvalues, &|step| Some(eigenvectors[step].clone()))
}

/// [`mode_names`] with the eigenvectors of a step from `vectors_at` (in the tracked order), asked
/// for only at the steps the names are read at.
fn names_by(
    system: &System,
    states: &[String],
    eigenvalues: &[Vec<Complex<f64>>],
    vectors_at: &dyn Fn(usize) -> Option<Vec<DVector<Complex<f64>>>>,
) -> Vec<String> {
    let n = eigenvalues.first().map_or(0, Vec::len);
    let fallback: Vec<String> = (1..=n).map(|k| format!("mode {k}")).collect();
    let info = system.info();
    let roles: Vec<&str> = ["roll", "steer"]
        .iter()
        .filter_map(|r| system.role(r).ok())
        .map(|i| info.coordinates[i].name)
        .collect();
    let coordinates: Vec<(usize, &String)> =
        states.iter().enumerate().filter(|(_, s)| info.coordinate(s).is_some()).collect();
    let mut groups = vec![Group {
        name: "bicycle".into(),
        coordinates: coordinates.iter().filter(|(_, s)| roles.contains(&s.as_str())).map(|c| c.0).collect(),
        capacity: 2 * roles.len(),
    }];
    for &(i, s) in coordinates.iter().filter(|(_, s)| !roles.contains(&s.as_str())) {
        let doc = info.coordinate(s).map_or("", |k| info.coordinates[k].doc);
        groups.push(Group { name: coordinate_mode_name(s, doc), coordinates: vec![i], capacity: 2 });
    }
    if groups[0].coordinates.len() != 2 {
        return fallback;
    }
    let at = |step: usize| names_at(&groups, &eigenvalues[step], &vectors_at(step)?);
    let pattern = |step: usize, complex: usize| {
        let (names, recognisable) = at(step)?;
        let count = (0..n).filter(|&k| names[k] == "weave" && eigenvalues[step][k].im != 0.0).count();
        (count == complex).then_some((names, recognisable))
    };
    let named = |complex: usize| -> Option<Vec<String>> {
        if groups.len() == 1 {
            // Every step is as recognisable: the last with the pattern, found from the end.
            return (0..eigenvalues.len()).rev().find_map(|s| Some(pattern(s, complex)?.0));
        }
        let mut best: Option<(f64, Vec<String>)> = None;
        for step in naming_steps(eigenvalues.len()) {
            if let Some((names, recognisable)) = pattern(step, complex) {
                if best.as_ref().is_none_or(|b| recognisable >= b.0) {
                    best = Some((recognisable, names));
                }
            }
        }
        best.map(|b| b.1)
    };
    let Some(mut names) = named(2).or_else(|| named(0)) else {
        return fallback;
    };
    // Tracks that are one complex pair somewhere are one mode there: joined through such pairs,
    // tracks of different names cannot be told apart, and each is named by all their names.
    let mut joined: Vec<usize> = (0..n).collect();
    fn root(joined: &mut [usize], mut k: usize) -> usize {
        while joined[k] != k {
            joined[k] = joined[joined[k]];
            k = joined[k];
        }
        k
    }
    let mut used = Vec::new();
    for step in eigenvalues {
        for_each_unit(step, &mut used, |unit| {
            if let [a, b] = unit[..] {
                let (a, b) = (root(&mut joined, a), root(&mut joined, b));
                joined[a.max(b)] = a.min(b);
            }
        });
    }
    let original = names.clone();
    for (k, name) in names.iter_mut().enumerate() {
        let group = root(&mut joined, k);
        let mut all: Vec<&str> = Vec::new();
        for (j, other) in original.iter().enumerate() {
            if root(&mut joined, j) == group && !all.contains(&other.as_str()) {
                all.push(other);
            }
        }
        // The Whipple modes first, in the order weave, caster, capsize; the others by track.
        all.sort_by_key(|n| match *n {
            "weave" => 0,
            "caster" => 1,
            "capsize" => 2,
            _ => 3,
        });
        *name = all.join(" or ");
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_step_state_starts_at_the_same_steps_whatever_the_chunks() {
        // A state that counts the steps it has served: with chunks at multiples of STATE_RUN and a
        // fresh state every STATE_RUN steps, step i is served as number i % STATE_RUN + 1.
        for n in [0, 1, 31, 32, 33, 100, 1000, 1001] {
            let values = linspace(0.0, 1.0, n);
            let counts = parallel_map(
                &values,
                &Silent,
                || 0usize,
                |count: &mut usize, _| {
                    *count += 1;
                    Ok(*count)
                },
            )
            .unwrap();
            let expected: Vec<usize> = (0..n).map(|i| i % STATE_RUN + 1).collect();
            assert_eq!(counts, expected, "{n} steps");
        }
    }
}
