//! How the operator's gains are chosen, loop by loop from the inside out.
//!
//! The outer loops (roll, heading, lateral) take the gain that puts their open loop's crossover at
//! a fixed frequency. The two inner loops have two rules, both HumanControl's, by name:
//! [`Rule::Published`], the 2012 paper's and every gains file's: the loop's closed-loop magnitude
//! has a 10 dB resonant peak over the valley below it, found as HumanControl's `delta_mag_closed`
//! finds them on its frequency grid; and [`Rule::PolePlacement`], HumanControl's code since 2016: the
//! closed loop's neuromuscular pole pair has a given damping ratio.

use kane_runtime::{eigenvalues, Complex};
use serde::Serialize;

use super::loops::Operator;
use super::plant::Plant;
use super::{Input, Loop};

/// A rule for the inner loops' gains.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Rule {
    /// The steer-angle and roll-rate loops' closed loops have a 10 dB resonant peak (Hess, Moore and
    /// Hubbard 2012, and every HumanControl gains file). The condition has two roots per gain: this
    /// takes the one of smaller magnitude, as the published gains are.
    Published,
    /// The closed loops' neuromuscular pole pairs have damping ratios 0.1289 (steer-angle loop) and
    /// 0.0855 (roll-rate loop): HumanControl's `compute_inner_gains` since 2016, which does not
    /// regenerate its own gains files.
    PolePlacement,
}

impl Rule {
    /// Every rule, the default first.
    pub const ALL: [Rule; 2] = [Rule::Published, Rule::PolePlacement];

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Rule::Published => "published",
            Rule::PolePlacement => "pole-placement",
        }
    }

    /// The rule named `name`.
    pub fn parse(name: &str) -> Option<Rule> {
        Rule::ALL.into_iter().find(|r| r.name() == name)
    }
}

/// The closed-loop peak the published rule asks for: 10 dB, a magnitude ratio of `sqrt(10)`.
pub const PEAK_RATIO: f64 = 3.162_277_660_168_379_5;

/// The damping ratios of the pole-placement rule: steer-angle loop, roll-rate loop.
pub const POLE_DAMPING: [f64; 2] = [0.1289, 0.0855];

/// HumanControl's frequency grid for the 10 dB condition: `logspace(-2, 2, 1000)` (rad/s).
pub fn peak_grid() -> Vec<f64> {
    logspace(-2.0, 2.0, 1000)
}

/// `n` frequencies from `10^a` to `10^b`, evenly spaced in their logarithm (MATLAB's `logspace`).
pub fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| 10f64.powf(a + (b - a) * i as f64 / (n - 1) as f64)).collect()
}

/// The ratio of a closed loop's resonant peak to the valley below it, as HumanControl's
/// `delta_mag_closed` detects them on the magnitudes `mag` at `freqs`: the peak is the largest
/// magnitude; the valley is where the second difference of the magnitude (below the peak) crosses
/// zero upwards, last before the second difference's largest value; failing that, for the steer loop
/// the steepest descent, for the roll-rate loop the magnitude nearest 3 rad/s. `None` where the
/// detection finds no valley (the peak at the grid's start).
pub fn peak_to_valley(mag: &[f64], freqs: &[f64], lp: Loop) -> Option<f64> {
    let top = (0..mag.len()).fold(0, |m, i| if mag[i] > mag[m] { i } else { m });
    // HumanControl's first and second differences of the magnitudes up to the peak, `dmag` and
    // `ddmag`, each starting with a zero.
    let d = |i: usize| if i == 0 { 0.0 } else { mag[i] - mag[i - 1] };
    let dd = |i: usize| if i == 0 { 0.0 } else { d(i) - d(i - 1) };
    let top_dd = (0..=top).fold(0, |m, i| if dd(i) > dd(m) { i } else { m });
    // MATLAB's `for i = indMaxDD:-1:2` (one-based) never runs when the maximum is the first entry.
    if top_dd < 1 {
        return None;
    }
    let crossing = (1..=top_dd).rev().find(|&i| dd(i - 1) < 0.0 && dd(i) > 0.0);
    let valley = match crossing {
        Some(i) => i,
        None if lp == Loop::Delta => (0..=top).fold(0, |m, i| if d(i) < d(m) { i } else { m }),
        None => (0..=top).fold(0, |m, i| if (3.0 - freqs[i]).abs() < (3.0 - freqs[m]).abs() { i } else { m }),
    };
    Some(mag[top] / mag[valley])
}

/// Why a rule found no gain.
#[derive(Clone, Debug, PartialEq)]
pub enum NoGain {
    /// No gain in the searched range meets the condition.
    NoRoot {
        /// The smallest and largest gain magnitudes searched.
        range: (f64, f64),
    },
}

/// The gain magnitudes the inner rules search: `1e-4` to `1e5`, 8 per decade.
fn search_grid() -> Vec<f64> {
    logspace(-4.0, 5.0, 73)
}

/// The signs a loop's gain may take: the steer-angle loop is a negative feedback loop (a positive
/// `kDelta`); the roll-rate loop's sign depends on the bicycle and the input (HumanControl's
/// steer-torque `kPhiDot` are negative, its roll-torque ones positive).
fn signs(lp: Loop) -> &'static [f64] {
    if lp == Loop::Delta {
        &[1.0]
    } else {
        &[1.0, -1.0]
    }
}

/// The eigenvalue of the closed loop (loop `lp` closed with gain `k`) nearest `j w`.
fn pole_near(op: &Operator, plant: &Plant, lp: Loop, k: f64, w: f64) -> Option<Complex<f64>> {
    let mut op = *op;
    op.gains[lp.index()] = k;
    let (a, _) = op.state_space(plant, lp);
    let at = Complex::new(0.0, w);
    eigenvalues(&a).ok()?.into_iter().min_by(|x, y| (x - at).norm().total_cmp(&(y - at).norm()))
}

/// The closed loop's resonance at gain `k`: its magnitudes at `freqs` (from the open loop with unit
/// gain `g`) and the pole the peak belongs to, the eigenvalue nearest the peak's frequency; `None`
/// where there is no resonance to measure: the peak at either end of the grid, or its pole not a
/// stable complex pair (an unstable pole's frequency response is no resonance; at low speed the
/// bicycle's own unstable weave makes the largest magnitude at small gains), or, for the steer
/// loop, an open loop whose magnitude never reaches one (a loop that closes nothing: its peak is
/// the bicycle's own lightly damped weave seen through it, at any small gain).
fn resonance(
    op: &Operator,
    plant: &Plant,
    lp: Loop,
    g: &OpenLoop,
    freqs: &[f64],
    k: f64,
) -> Option<(Vec<f64>, Complex<f64>)> {
    let (mag, top) = closed_magnitudes(lp, g, k)?;
    let pole = pole_near(op, plant, lp, k, freqs[top])?;
    (pole.re < 0.0 && pole.im > 0.0).then_some((mag, pole))
}

/// A loop's open loop with unit gain on the grid, kept in the parts the closed loop's magnitude
/// `|k g| / |1 + k g|` needs for any gain `k`.
struct OpenLoop {
    re: Vec<f64>,
    im: Vec<f64>,
    norm: Vec<f64>,
    largest: f64,
}

impl OpenLoop {
    fn new(g: &[Complex<f64>]) -> OpenLoop {
        let norm: Vec<f64> = g.iter().map(|z| z.norm()).collect();
        let largest = norm.iter().copied().fold(0.0, f64::max);
        OpenLoop { re: g.iter().map(|z| z.re).collect(), im: g.iter().map(|z| z.im).collect(), norm, largest }
    }
}

/// The closed loop's magnitudes with gain `k` and where the largest is: `None` where it is at
/// either end of the grid, or, for the steer loop, where the open loop's magnitude never reaches
/// one (see [`resonance`]).
fn closed_magnitudes(lp: Loop, g: &OpenLoop, k: f64) -> Option<(Vec<f64>, usize)> {
    if lp == Loop::Delta && (k * g.largest).abs() < 1.0 {
        return None;
    }
    let mag: Vec<f64> = (0..g.norm.len())
        .map(|i| (k * g.norm[i]).abs() / ((1.0 + k * g.re[i]).powi(2) + (k * g.im[i]).powi(2)).sqrt())
        .collect();
    let top = (0..mag.len()).fold(0, |m, i| if mag[i] > mag[m] { i } else { m });
    (top != 0 && top + 1 != mag.len()).then_some((mag, top))
}

/// The first gain, in magnitude (of the loop's [`signs`]), at which `measure` of the closed loop's
/// resonance rises through zero as the gain grows: [`search_grid`] is scanned on both sides at once,
/// smallest magnitudes first, and the first rise refined. The steer loop's gain makes the resonance
/// sharper as it grows, so the condition has a rising root and, at larger gains, a falling one: the
/// published gains are the rising roots. `cheap` is the condition without the check of the
/// resonance's pole, which `full` adds: only a bracket's ends need it, as a step whose pole fails
/// the check is no bracket's end.
fn first_rise(
    cheap: &impl Fn(f64) -> Option<f64>,
    full: &impl Fn(f64) -> Option<f64>,
    lp: Loop,
    guess: Option<f64>,
    g: &OpenLoop,
) -> Result<f64, NoGain> {
    if let Some(guess) = guess.filter(|g| *g != 0.0 && g.is_finite()) {
        let range = (guess.abs() / 1e4, guess.abs() * 1e4);
        return nearest_rise(full, guess).ok_or(NoGain::NoRoot { range });
    }
    let grid = search_grid();
    let signs = signs(lp);
    let mut previous: Vec<Option<(f64, f64)>> = vec![None; signs.len()];
    // Below a hundredth of the gain that makes the open loop's magnitude one, the closed loop is
    // the open loop scaled and the condition does not change: no root starts there.
    let negligible = 1e-2 / g.largest;
    for &m in grid.iter().filter(|&&m| m >= negligible) {
        let mut best: Option<f64> = None;
        for (side, &sign) in signs.iter().enumerate() {
            let k = sign * m;
            let mut value = cheap(k);
            if let (Some((k0, f0)), Some(f1)) = (previous[side], value) {
                if f0 < 0.0 && f1 >= 0.0 {
                    // The bracket's ends with the whole condition (the resonance's pole checked).
                    match (full(k0), full(k)) {
                        (Some(f0), Some(f1)) if f0 < 0.0 && f1 >= 0.0 => {
                            let root = refine(full, (k0, f0), (k, f1));
                            if best.is_none_or(|b| root.abs() < b.abs()) {
                                best = Some(root);
                            }
                        }
                        (_, end) => value = end,
                    }
                }
            }
            previous[side] = value.map(|v| (k, v));
        }
        if let Some(root) = best {
            return Ok(root);
        }
    }
    Err(NoGain::NoRoot { range: (grid[0], grid[grid.len() - 1]) })
}

/// The rising root nearest `guess` in ratio, searched outward from it both ways in steps of
/// `10^(1/16)` for four decades each (as HumanControl's `fzero` starts from its gains file's guess):
/// a design followed from a known one (an optimisation) stays on its branch of roots.
fn nearest_rise(f: &impl Fn(f64) -> Option<f64>, guess: f64) -> Option<f64> {
    let step = 10f64.powf(1.0 / 16.0);
    let start = (guess, f(guess));
    let (mut up, mut down) = (start, start);
    for _ in 0..64 {
        let k = up.0 * step;
        let fk = f(k);
        if let (Some(f0), Some(f1)) = (up.1, fk) {
            if f0 < 0.0 && f1 >= 0.0 {
                return Some(refine(f, (up.0, f0), (k, f1)));
            }
        }
        up = (k, fk);
        let k = down.0 / step;
        let fk = f(k);
        if let (Some(f0), Some(f1)) = (fk, down.1) {
            if f0 < 0.0 && f1 >= 0.0 {
                return Some(refine(f, (k, f0), (down.0, f1)));
            }
        }
        down = (k, fk);
    }
    None
}

/// The root of `f` in the bracket `a` (where `f < 0`) to `b` (where `f >= 0`), to 1e-13 of its
/// magnitude, by false position with the Illinois modification (superlinear on the smooth stretches,
/// and the bracket always held); a step where `f` is undefined closes the bracket from `b`'s side
/// and the rest is bisection.
fn refine(f: &impl Fn(f64) -> Option<f64>, a: (f64, f64), b: (f64, f64)) -> f64 {
    let ((mut a, mut fa), (mut b, mut fb)) = (a, b);
    let mut bisecting = false;
    let mut last_side = 0i8;
    for _ in 0..200 {
        if (b - a).abs() <= 1e-13 * a.abs().max(b.abs()) {
            break;
        }
        let secant = b - fb * (b - a) / (fb - fa);
        let inside = secant.is_finite() && (secant - a) * (secant - b) < 0.0;
        let m = if bisecting || !inside { 0.5 * (a + b) } else { secant };
        match f(m) {
            Some(fm) if fm < 0.0 => {
                (a, fa) = (m, fm);
                if last_side == -1 {
                    fb *= 0.5;
                }
                last_side = -1;
            }
            Some(fm) => {
                (b, fb) = (m, fm);
                if last_side == 1 {
                    fa *= 0.5;
                }
                last_side = 1;
            }
            None => {
                b = m;
                bisecting = true;
            }
        }
    }
    0.5 * (a + b)
}

/// The published rule's gain for inner loop `lp`: `operator` holds the gains of the loops inside
/// it, `g` is the loop's open loop with unit gain at `freqs` (the closed loop with gain `k` is
/// `k g / (1 + k g)`); with a `guess` the root nearest it, else the first rising root.
pub fn published_gain(
    operator: &Operator,
    plant: &Plant,
    lp: Loop,
    g: &[Complex<f64>],
    freqs: &[f64],
    guess: Option<f64>,
) -> Result<f64, NoGain> {
    let g = &OpenLoop::new(g);
    let ratio = |mag: &[f64]| peak_to_valley(mag, freqs, lp).map(|r| r - PEAK_RATIO);
    let cheap = |k: f64| closed_magnitudes(lp, g, k).and_then(|(mag, _)| ratio(&mag));
    let full = |k: f64| resonance(operator, plant, lp, g, freqs, k).and_then(|(mag, _)| ratio(&mag));
    first_rise(&cheap, &full, lp, guess, g)
}

/// The pole-placement rule's gain for inner loop `lp`: the pole of the closed loop's resonance has
/// damping ratio `damping`. Arguments as [`published_gain`]'s.
pub fn pole_placement_gain(
    operator: &Operator,
    plant: &Plant,
    lp: Loop,
    g: &[Complex<f64>],
    freqs: &[f64],
    damping: f64,
    guess: Option<f64>,
) -> Result<f64, NoGain> {
    let g = &OpenLoop::new(g);
    let full =
        |k: f64| resonance(operator, plant, lp, g, freqs, k).map(|(_, pole)| damping + pole.re / pole.norm());
    first_rise(&full, &full, lp, guess, g)
}

/// The outer-loop rule: the gain `1 / |L1(j w_c)|` that puts the crossover of a loop whose open
/// loop with unit gain is `l1` at the frequency it was evaluated at.
pub fn crossover_gain(l1: Complex<f64>) -> f64 {
    1.0 / l1.norm()
}

/// The inner loops a rule sets for `input`.
pub fn inner_loops(input: Input) -> &'static [Loop] {
    match input {
        Input::Steer => &[Loop::Delta, Loop::PhiDot],
        Input::Roll => &[Loop::PhiDot],
    }
}
