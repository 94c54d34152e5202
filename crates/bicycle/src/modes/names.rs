//! Mode names: the Whipple modes (weave, capsize, caster) and the rider's modes by their
//! coordinates, read where the classic modes are most recognisable and carried along each track.

use crate::system::System;
use kane_runtime::{Complex, DVector};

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
pub(super) fn names_by(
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
