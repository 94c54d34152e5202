//! Hess, Moore and Hubbard's manual control model against HumanControl's gains files
//! (`data/humancontrol`, moorepants/HumanControl@37107d2): every row of every file is reproduced by
//! the rules to 1% in every gain, each bicycle from its own parameter file, or the row's provenance
//! says why not and the test shows it (the files were appended to by `generate_data.m`, typed by
//! hand and copied between bicycles from 2011 to 2019; commits and values quoted from the
//! repository's history).

use bicycle::control::design::{design, Options};
use bicycle::control::plant::Responses;
use bicycle::control::rules::{peak_grid, peak_to_valley, PEAK_RATIO};
use bicycle::control::{Design, Input, Loop};
use bicycle::System;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/humancontrol");

/// Every gains file with its bicycle and input.
const FILES: [(&str, &str, Input); 9] = [
    ("BenchmarkSteerGains.txt", "Benchmark", Input::Steer),
    ("BenchmarkRollGains.txt", "Benchmark", Input::Roll),
    ("BrowserSteerGains.txt", "Browser", Input::Steer),
    ("BrowserinsSteerGains.txt", "Browserins", Input::Steer),
    ("FisherSteerGains.txt", "Fisher", Input::Steer),
    ("PistaSteerGains.txt", "Pista", Input::Steer),
    ("RigidSteerGains.txt", "Rigid", Input::Steer),
    ("YellowSteerGains.txt", "Yellow", Input::Steer),
    ("YellowrevSteerGains.txt", "Yellowrev", Input::Steer),
];

/// Where a row the rules do not reproduce came from.
enum Provenance {
    /// Written by the rules (or typed from a run of them): reproduced.
    Rules,
    /// Copied from another file's row.
    Copied { file: &'static str, speed: f64 },
    /// Typed by hand at `commit` as `typed`: each gain is the rules' rounded to the figures typed
    /// (or within 1% of it).
    Typed { commit: &'static str, typed: [&'static str; 5] },
    /// Typed by hand over a row the rules wrote at `commit`, which they reproduce.
    OverMachineRow { commit: &'static str, machine: [f64; 5] },
    /// Hess's hand-chosen gains (HumanControl's gains/README of 2011-06-01: "the values that were
    /// chosen manually by Ron"), typed in May 2011, before the rules were automated (67635cc,
    /// 2011-07-13), and replaced on 2011-09-02 (fe31322) by the rounded values of his paper's
    /// `load_bikes.m`: the inner gains do not meet the 10 dB condition (their ratios are shown), and
    /// each outer gain is the crossover rule's given the row's gains inside it, to 1%, except those
    /// of the loops `off`.
    Hess { off: &'static [Loop] },
    /// Written with an earlier parameter file, `par`, and never again: reproduced with that file.
    Stale { par: &'static str },
}

/// The provenance of each row the rules do not reproduce, from the history of each row in
/// HumanControl's repository (commits named by their short hashes).
fn provenance(file: &str, speed: f64) -> Provenance {
    use Provenance::*;
    match (file, speed) {
        // Hess's Browserins "slow" gains, a placeholder in load_bikes.m, written here at fe31322.
        ("BenchmarkSteerGains.txt", 2.5) => Copied { file: "BrowserinsSteerGains.txt", speed: 2.5 },
        ("BenchmarkRollGains.txt", 5.0) => {
            OverMachineRow { commit: "f32239c", machine: [1.0, 38.1528, 4.8073, 0.4405, 0.0759] }
        }
        ("BenchmarkRollGains.txt", 6.0) => {
            Typed { commit: "19716ad", typed: ["1.0", "157", "2.6", "0.5", "0.06"] }
        }
        ("BenchmarkRollGains.txt", 8.0) => {
            Typed { commit: "19716ad", typed: ["1.0", "169", "3.1", "0.6", "0.05"] }
        }
        ("BenchmarkRollGains.txt", 10.0) => {
            Typed { commit: "11a4674", typed: ["1.0", "171", "3.5", "0.8", "0.04"] }
        }
        ("BrowserSteerGains.txt", 2.5) => Hess { off: &[Loop::Psi, Loop::Y] },
        ("BrowserSteerGains.txt", 5.0) => Hess { off: &[Loop::Psi] },
        ("BrowserSteerGains.txt", 7.5) => Hess { off: &[Loop::Psi] },
        ("BrowserinsSteerGains.txt", 2.5) => Hess { off: &[Loop::Y] },
        ("BrowserinsSteerGains.txt", 5.0) => Hess { off: &[Loop::Y] },
        ("BrowserinsSteerGains.txt", 7.5) => Hess { off: &[Loop::Psi] },
        ("FisherSteerGains.txt", 2.5) => Hess { off: &[Loop::Psi] },
        ("FisherSteerGains.txt", 5.0) => Hess { off: &[Loop::Y] },
        ("FisherSteerGains.txt", 7.5) => Hess { off: &[] },
        ("PistaSteerGains.txt", 2.5) => Hess { off: &[Loop::Phi] },
        ("PistaSteerGains.txt", 5.0) => Hess { off: &[] },
        ("PistaSteerGains.txt", 7.5) => Hess { off: &[] },
        ("YellowSteerGains.txt", 2.5) => Hess { off: &[] },
        ("YellowSteerGains.txt", 5.0) => Hess { off: &[Loop::Psi] },
        ("YellowSteerGains.txt", 7.5) => Hess { off: &[] },
        ("YellowrevSteerGains.txt", 2.5) => Hess { off: &[] },
        ("YellowrevSteerGains.txt", 5.0) => Hess { off: &[] },
        ("YellowrevSteerGains.txt", 7.5) => Hess { off: &[Loop::Psi] },
        // Written 2011-08-18 and 2011-10-07 with RigidPar.txt as of 09e8434 (2011-08-04), which
        // 8486f14 corrected on 2011-11-02; the rows around them were recomputed, these not.
        ("RigidSteerGains.txt", 3.2) | ("RigidSteerGains.txt", 7.0) => Stale { par: "RigidPar-09e8434.txt" },
        _ => Rules,
    }
}

/// The rows of a gains file: speed, then kDelta, kPhiDot, kPhi, kPsi, kY.
fn rows(file: &str) -> Vec<(f64, [f64; 5])> {
    let text = std::fs::read_to_string(format!("{DIR}/{file}")).unwrap();
    text.lines()
        .skip(1)
        .map(|line| {
            let x: Vec<f64> = line.split(',').map(|v| v.trim().parse().unwrap()).collect();
            (x[0], [x[1], x[2], x[3], x[4], x[5]])
        })
        .collect()
}

fn bicycle(par: &str) -> System {
    System::new("whipple", &format!("{DIR}/{par}"), &[]).unwrap()
}

/// The rules' controller, with the gains `fixed` given.
fn rules(system: &System, v: f64, input: Input, fixed: [Option<f64>; 5]) -> Design {
    let options = Options { input, fixed, ..Options::default() };
    design(system, v, &options).unwrap().unwrap_or_else(|f| panic!("{v} m/s: {f}"))
}

/// The gains more than 1% from `expected`, by loop.
fn beyond_one_percent(got: &[f64; 5], expected: &[f64; 5], loops: &[Loop]) -> Vec<Loop> {
    loops
        .iter()
        .copied()
        .filter(|l| (got[l.index()] - expected[l.index()]).abs() > 0.01 * expected[l.index()].abs())
        .collect()
}

/// Each outer loop's gain by its crossover rule given the gains of `row` of the loops inside it.
fn outer_loop_by_loop(system: &System, v: f64, input: Input, row: &[f64; 5]) -> [f64; 5] {
    std::array::from_fn(|i| {
        if i < 2 {
            return row[i];
        }
        let fixed = std::array::from_fn(|j| (j < i).then_some(row[j]));
        rules(system, v, input, fixed).operator.gains[i]
    })
}

/// The 10 dB condition's peak-to-valley ratio of the inner loops with the gains of `row`.
fn inner_ratios(system: &System, v: f64, row: &[f64; 5]) -> [f64; 2] {
    let d = rules(system, v, Input::Steer, row.map(Some));
    let freqs = peak_grid();
    let mut responses = Responses::new(&d.plant);
    let p: Vec<_> = freqs.iter().map(|&w| responses.at(w)).collect();
    [Loop::Delta, Loop::PhiDot].map(|lp| {
        let mag: Vec<f64> =
            freqs.iter().zip(&p).map(|(&w, &pw)| d.operator.closed_loop(pw, w, lp).norm()).collect();
        peak_to_valley(&mag, &freqs, lp).unwrap()
    })
}

/// `x` rounded to the significant figures of `typed`.
fn rounded_as(x: f64, typed: &str) -> f64 {
    let digits =
        typed.trim_start_matches(['-', '0', '.']).chars().filter(char::is_ascii_digit).count() as i32;
    let scale = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

#[test]
fn every_row_of_every_gains_file_is_the_rules_or_its_provenance_says_why() {
    let mut failures = Vec::new();
    let mut counts = [0usize; 6];
    for (file, bike, input) in FILES {
        let system = bicycle(&format!("{bike}Par.txt"));
        let loops = input.loops();
        for (v, row) in rows(file) {
            let ours = || rules(&system, v, input, [None; 5]).operator.gains;
            let mut fail = |what: String| failures.push(format!("{file} {v} m/s: {what}"));
            match provenance(file, v) {
                Provenance::Rules => {
                    counts[0] += 1;
                    let off = beyond_one_percent(&ours(), &row, loops);
                    if !off.is_empty() {
                        fail(format!("rules {:?} differ from {row:?} in {off:?}", ours()));
                    }
                }
                Provenance::Copied { file: from, speed } => {
                    counts[1] += 1;
                    if rows(from).iter().find(|r| r.0 == speed).map(|r| r.1) != Some(row) {
                        fail(format!("not the row of {from} at {speed} m/s"));
                    }
                }
                Provenance::Typed { commit, typed } => {
                    counts[2] += 1;
                    let got = ours();
                    for &l in loops {
                        let (k, t) = (got[l.index()], typed[l.index()]);
                        let near = (k - row[l.index()]).abs() <= 0.01 * row[l.index()].abs();
                        if !near && rounded_as(k, t) != row[l.index()] {
                            fail(format!("{} typed {t} at {commit}: the rules' {k} is neither within 1% nor rounds to it", l.gain()));
                        }
                    }
                }
                Provenance::OverMachineRow { commit, machine } => {
                    counts[3] += 1;
                    let off = beyond_one_percent(&ours(), &machine, loops);
                    if !off.is_empty() {
                        fail(format!(
                            "the rules {:?} differ from the row of {commit} {machine:?} in {off:?}",
                            ours()
                        ));
                    }
                }
                Provenance::Hess { off } => {
                    counts[4] += 1;
                    let ratios = inner_ratios(&system, v, &row);
                    if ratios.iter().all(|r| (r - PEAK_RATIO).abs() <= 0.01 * PEAK_RATIO) {
                        fail(format!("the inner gains meet the 10 dB condition (peak-to-valley {ratios:?})"));
                    }
                    let outer = outer_loop_by_loop(&system, v, input, &row);
                    let now_off = beyond_one_percent(&outer, &row, &Loop::ALL[2..]);
                    if now_off != off {
                        fail(format!(
                            "crossover rules {outer:?}: {now_off:?} beyond 1% of the row, not {off:?}"
                        ));
                    }
                    eprintln!(
                        "{file} {v} m/s: Hess's inner gains give peak-to-valley ratios {ratios:.3?} (10 dB: \
                         {PEAK_RATIO:.3}); the crossover rules give {:.4?} for {:?}",
                        &outer[2..],
                        &row[2..]
                    );
                }
                Provenance::Stale { par } => {
                    counts[5] += 1;
                    let old = rules(&bicycle(par), v, input, [None; 5]).operator.gains;
                    let off = beyond_one_percent(&old, &row, loops);
                    if !off.is_empty() {
                        fail(format!("the rules with {par} give {old:?}, beyond 1% in {off:?}"));
                    }
                    let off_now = beyond_one_percent(&ours(), &row, loops);
                    if off_now.is_empty() {
                        fail("the current parameter file reproduces it: not stale".into());
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // 127 rows reproduced by the rules, one copied, three typed, one over a machine row, 18 of
    // Hess's, two stale: 152 rows in all.
    assert_eq!(counts, [127, 1, 3, 1, 18, 2], "rows by provenance");
}
