//! The controlled bicycle at one speed: the gains by the rules, each loop's transfer functions and
//! crossover, the stability of the whole closed loop and the handling quality metric.

use std::fmt;

use kane_runtime::{eigenvalues, Complex};
use serde::Serialize;

use super::loops::{Hqm, Operator, NEUROMUSCULAR};
use super::plant::{Plant, Responses};
use super::rules::{self, NoGain, Rule, POLE_DAMPING};
use super::{Gains, Input, Loop};
use crate::error::BicycleError;
use crate::system::System;

/// What the operator is and how its gains are found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The torque the rider applies.
    pub input: Input,
    /// The inner loops' rule.
    pub rule: Rule,
    /// The neuromuscular filter's natural frequency (rad/s) and damping ratio.
    pub neuromuscular: (f64, f64),
    /// The roll, heading and lateral loops' open-loop crossover frequencies (rad/s); `None` for the
    /// input's own ([`Input::crossovers`]).
    pub crossovers: Option<[f64; 3]>,
    /// Gains given rather than found, by loop (the rules set the others, outward from these).
    pub fixed: [Option<f64>; 5],
    /// Start the inner rules at these gains and take the roots nearest them (as HumanControl's
    /// `fzero` starts from its gains file); `None`: the first rising root of smallest magnitude.
    pub guess: Option<Gains>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            input: Input::Steer,
            rule: Rule::Published,
            neuromuscular: NEUROMUSCULAR,
            crossovers: None,
            fixed: [None; 5],
            guess: None,
        }
    }
}

/// One loop of a design.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LoopDesign {
    /// The loop.
    #[serde(rename = "loop")]
    pub lp: Loop,
    /// Its gain.
    pub gain: f64,
    /// How the gain was set: `published`, `pole-placement`, `crossover` or `given`.
    pub how: &'static str,
    /// The frequency (rad/s) where its open loop's magnitude falls through 1, the highest such on
    /// 0.01-100 rad/s; `None` where it never does there.
    pub crossover: Option<f64>,
}

/// The controlled bicycle at one speed.
#[derive(Clone, Debug)]
pub struct Design {
    /// Forward speed (m/s).
    pub speed: f64,
    /// The rule the inner gains follow.
    pub rule: Rule,
    /// The operator with its gains.
    pub operator: Operator,
    /// The bicycle the operator controls.
    pub plant: Plant,
    /// The loops the operator closes, inner to outer.
    pub loops: Vec<LoopDesign>,
    /// The eigenvalues of the whole closed loop (plant and neuromuscular filter, every loop closed),
    /// all with negative real parts.
    pub eigenvalues: Vec<Complex<f64>>,
    /// The handling quality metric.
    pub hqm: Hqm,
    /// The metric's peak magnitude over frequency, and where it is (rad/s).
    pub hqm_peak: (f64, f64),
}

/// Why the rules give no controlled bicycle at a speed.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// An inner loop's rule has no root.
    NoGain {
        /// The loop.
        lp: Loop,
        /// The rule.
        rule: Rule,
        /// The gain magnitudes searched.
        range: (f64, f64),
    },
    /// An outer loop's open loop is zero at its crossover frequency: no gain puts the crossover there.
    NoCrossoverGain {
        /// The loop.
        lp: Loop,
        /// The frequency asked for (rad/s).
        frequency: f64,
    },
    /// The whole closed loop's eigenvalues could not be computed (the QR iteration did not converge).
    NoEigenvalues {
        /// The gains.
        gains: Gains,
    },
    /// The whole closed loop has an eigenvalue with a real part that is not negative.
    Unstable {
        /// The eigenvalue of largest real part.
        eigenvalue: Complex<f64>,
        /// The gains that give it.
        gains: Gains,
    },
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::NoGain { lp, rule: Rule::Published, range } => write!(
                f,
                "no {} gain of magnitude {:e} to {:e} gives the {} loop's closed loop a 10 dB resonant peak",
                lp.gain(),
                range.0,
                range.1,
                lp.signal()
            ),
            Failure::NoGain { lp, rule: Rule::PolePlacement, range } => write!(
                f,
                "no {} gain of magnitude {:e} to {:e} gives the {} loop's neuromuscular poles the damping ratio {}",
                lp.gain(),
                range.0,
                range.1,
                lp.signal(),
                POLE_DAMPING[lp.index().min(1)]
            ),
            Failure::NoCrossoverGain { lp, frequency } => {
                write!(f, "the {} loop's open loop vanishes at its crossover frequency {frequency} rad/s", lp.signal())
            }
            Failure::NoEigenvalues { gains } => write!(
                f,
                "the closed loop's eigenvalues did not converge with the rules' gains {}",
                gains.map(crate::number::number).join(", ")
            ),
            Failure::Unstable { eigenvalue, gains } => write!(
                f,
                "the closed loop is unstable with the rules' gains (kDelta {}, kPhiDot {}, kPhi {}, kPsi {}, kY {}): \
                 its eigenvalue {:.6} {:+.6}i has a real part that is not negative",
                crate::number::number(gains[0]),
                crate::number::number(gains[1]),
                crate::number::number(gains[2]),
                crate::number::number(gains[3]),
                crate::number::number(gains[4]),
                eigenvalue.re,
                eigenvalue.im
            ),
        }
    }
}

/// The controlled bicycle of `system` at speed `v`: `Ok(Err(..))` where the rules give no gains or
/// an unstable closed loop (never numbers then); `Err` for input the analysis cannot take.
pub fn design(system: &System, v: f64, options: &Options) -> Result<Result<Design, Failure>, BicycleError> {
    let plant = Plant::new(system, v, options.input)?;
    Ok(design_plant(plant, v, options))
}

/// [`design`] on a plant already built.
pub fn design_plant(plant: Plant, v: f64, options: &Options) -> Result<Design, Failure> {
    let input = options.input;
    let freqs = rules::peak_grid();
    let mut responses = Responses::new(&plant);
    let p: Vec<[Complex<f64>; 5]> = freqs.iter().map(|&w| responses.at(w)).collect();
    // A roll torque leaves the steer loop open; its gain only scales the command (1, as
    // HumanControl's roll gains files have it).
    let mut operator =
        Operator { input, gains: [1.0, 0.0, 0.0, 0.0, 0.0], neuromuscular: options.neuromuscular };
    let crossovers = options.crossovers.unwrap_or(input.crossovers());
    let mut loops = Vec::new();
    for &lp in input.loops() {
        let i = lp.index();
        let (gain, how) = if let Some(k) = options.fixed[i] {
            (k, "given")
        } else if i < 2 {
            let no_gain = |NoGain::NoRoot { range }| Failure::NoGain { lp, rule: options.rule, range };
            let mut unit = operator;
            unit.gains[i] = 1.0;
            let g: Vec<Complex<f64>> =
                freqs.iter().zip(&p).map(|(&w, &pw)| unit.open_loop(pw, w, lp)).collect();
            let guess = options.guess.map(|g| g[i]);
            let gain = match options.rule {
                Rule::Published => rules::published_gain(&operator, &plant, lp, &g, &freqs, guess),
                Rule::PolePlacement => {
                    rules::pole_placement_gain(&operator, &plant, lp, &g, &freqs, POLE_DAMPING[i], guess)
                }
            };
            (gain.map_err(no_gain)?, options.rule.name())
        } else {
            let frequency = crossovers[i - 2];
            let mut unit = operator;
            unit.gains[i] = 1.0;
            let l1 = unit.open_loop(responses.at(frequency), frequency, lp);
            if l1.norm() == 0.0 || !l1.norm().is_finite() {
                return Err(Failure::NoCrossoverGain { lp, frequency });
            }
            (rules::crossover_gain(l1), "crossover")
        };
        operator.gains[i] = gain;
        loops.push(LoopDesign { lp, gain, how, crossover: None });
    }
    let (a, _) = operator.state_space(&plant, Loop::Y);
    let values = eigenvalues(&a).map_err(|_| Failure::NoEigenvalues { gains: operator.gains })?;
    let scale = values.iter().map(|l| l.norm()).fold(0.0, f64::max);
    if let Some(&worst) = values.iter().max_by(|x, y| x.re.total_cmp(&y.re)) {
        let stable = worst.re < -1e-9 * scale;
        if !stable {
            return Err(Failure::Unstable { eigenvalue: worst, gains: operator.gains });
        }
    }
    let open: Vec<[Complex<f64>; 5]> =
        freqs.iter().zip(&p).map(|(&w, &pw)| operator.open_loops(pw, w)).collect();
    for design in &mut loops {
        design.crossover = crossover(&operator, &mut responses, &freqs, &open, design.lp);
    }
    let hqm = Hqm { operator: hqm_operator(&operator, &mut responses) };
    let hqm_peak = peak(&hqm, &mut responses, &freqs, &p);
    Ok(Design { speed: v, rule: options.rule, operator, plant, loops, eigenvalues: values, hqm, hqm_peak })
}

/// The loops' transfer functions and the metric at some frequencies.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopResponses {
    /// Each loop's open loop (its gain included), inner to outer.
    pub open: Vec<(Loop, Vec<Complex<f64>>)>,
    /// Each loop's closed loop, from its command to its signal.
    pub closed: Vec<(Loop, Vec<Complex<f64>>)>,
    /// The handling quality metric.
    pub hqm: Vec<Complex<f64>>,
}

impl Design {
    /// The loops' transfer functions and the metric at `frequencies` (rad/s).
    pub fn responses(&self, frequencies: &[f64]) -> LoopResponses {
        let mut responses = Responses::new(&self.plant);
        let p: Vec<[Complex<f64>; 5]> = frequencies.iter().map(|&w| responses.at(w)).collect();
        let of = |f: &dyn Fn([Complex<f64>; 5], f64) -> Complex<f64>| -> Vec<Complex<f64>> {
            frequencies.iter().zip(&p).map(|(&w, &pw)| f(pw, w)).collect()
        };
        let op = &self.operator;
        let loops = op.input.loops();
        LoopResponses {
            open: loops.iter().map(|&l| (l, of(&|p, w| op.open_loop(p, w, l)))).collect(),
            closed: loops.iter().map(|&l| (l, of(&|p, w| op.closed_loop(p, w, l)))).collect(),
            hqm: of(&|p, w| self.hqm.at(p, w)),
        }
    }
}

/// The operator the metric is taken with: for a roll torque HumanControl first moves the roll loop's
/// crossover to 2 rad/s (`generate_data.m`), for a steer torque the operator itself.
fn hqm_operator(operator: &Operator, responses: &mut Responses) -> Operator {
    let mut op = *operator;
    if op.input == Input::Roll {
        let w = 2.0;
        op.gains[Loop::Phi.index()] /= operator.open_loop(responses.at(w), w, Loop::Phi).norm();
    }
    op
}

/// The highest frequency on `grid` (where the loops' open loops are `open`) at which loop `lp`'s
/// open-loop magnitude falls through 1, refined by bisection.
fn crossover(
    op: &Operator,
    responses: &mut Responses,
    grid: &[f64],
    open: &[[Complex<f64>; 5]],
    lp: Loop,
) -> Option<f64> {
    let values: Vec<f64> = open.iter().map(|l| l[lp.index()].norm() - 1.0).collect();
    let mut excess = |w: f64| op.open_loop(responses.at(w), w, lp).norm() - 1.0;
    let i = (1..grid.len()).rev().find(|&i| values[i - 1] >= 0.0 && values[i] < 0.0)?;
    let (mut lo, mut hi) = (grid[i - 1], grid[i]);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if excess(mid) >= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The metric's largest magnitude and its frequency: the largest on `grid` (where the plant's
/// responses are `p`), refined by golden-section search between its neighbours.
fn peak(hqm: &Hqm, responses: &mut Responses, grid: &[f64], p: &[[Complex<f64>; 5]]) -> (f64, f64) {
    let mags: Vec<f64> = grid.iter().zip(p).map(|(&w, &pw)| hqm.at(pw, w).norm()).collect();
    let top = (0..mags.len()).fold(0, |m, i| if mags[i] > mags[m] { i } else { m });
    let (mut a, mut b) = (grid[top.saturating_sub(1)], grid[(top + 1).min(grid.len() - 1)]);
    let mut f = |w: f64| hqm.at(responses.at(w), w).norm();
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..80 {
        if fc > fd {
            (b, d, fd) = (d, c, fc);
            c = b - ratio * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + ratio * (b - a);
            fd = f(d);
        }
    }
    let (w, m) = if fc > fd { (c, fc) } else { (d, fd) };
    if m >= mags[top] {
        (m, w)
    } else {
        (mags[top], grid[top])
    }
}
