//! The chapter's rider-arms model (Moore 2012, "Rider Arms") with Jason seated on the Rigid bicycle,
//! computed from his body measurements (`--params rigid+jason`).

use approx::abs_diff_eq;
use bicycle::linear::upright;
use bicycle::modes::{eigenvalues_at, linspace};
use bicycle::System;
use kane_runtime::Complex;

fn arms(overrides: &[(&str, f64)]) -> System {
    let set: Vec<(String, f64)> = overrides.iter().map(|&(n, x)| (n.to_string(), x)).collect();
    System::new("arms", "rigid+jason", &set).unwrap()
}

/// Real eigenvalues and complex pairs (one of each pair) at `v`.
fn modes(system: &System, v: f64) -> (Vec<f64>, Vec<Complex<f64>>) {
    let e = eigenvalues_at(system, v).unwrap();
    let real = e.iter().filter(|z| z.im == 0.0).map(|z| z.re).collect();
    let pairs = e.iter().filter(|z| z.im > 0.0).copied().collect();
    (real, pairs)
}

#[test]
fn three_modes_two_real_one_oscillatory_and_no_stable_speed() {
    // "There are three distinct modes for all speeds shown, two of which are real and one that is
    // complex. The oscillatory mode is always stable ... one real mode is always unstable and the
    // other is always stable."
    let system = arms(&[]);
    for v in linspace(0.0, 10.0, 41) {
        let (real, pairs) = modes(&system, v);
        assert_eq!((real.len(), pairs.len()), (2, 1), "at {v} m/s: {real:?} {pairs:?}");
        if v == 0.0 {
            // At standstill nothing dissipates (no dampers, no speed): the eigenvalues are exactly
            // symmetric about the imaginary axis, so the pair's real part is zero to rounding.
            assert!(pairs[0].re.abs() < 1e-12 * pairs[0].im, "at rest the pair is {}", pairs[0]);
        } else {
            assert!(pairs[0].re < 0.0, "the oscillatory mode is stable at {v} m/s: {}", pairs[0]);
        }
        let (low, high) = (real[0].min(real[1]), real[0].max(real[1]));
        assert!(low < 0.0 && high > 0.0, "one real mode stable, one unstable at {v} m/s: {real:?}");
    }
}

#[test]
fn massless_arms_are_the_whipple_bicycle_with_the_rest_of_the_rider() {
    let massless: Vec<(&str, f64)> =
        ["mg", "mh", "mi", "mj", "ig11", "ig33", "ih11", "ih33", "ii11", "ii33", "ij11", "ij33"]
            .iter()
            .map(|&n| (n, 0.0))
            .collect();
    let system = arms(&massless);
    // The rear frame of the arms model is the bicycle with the armless rider: the same numbers make a
    // Whipple bicycle.
    let whipple_names = [
        "rf", "rr", "d1", "d2", "d3", "l1", "l2", "l3", "l4", "mc", "md", "me", "mf", "ic11", "ic22", "ic33",
        "ic31", "id11", "id22", "ie11", "ie22", "ie33", "ie31", "if11", "if22", "g",
    ];
    let set: Vec<(String, f64)> =
        whipple_names.iter().map(|&n| (n.to_string(), system.parameter(n).unwrap())).collect();
    let whipple = System::new("whipple", "benchmark", &set).unwrap();
    for v in [0.5, 3.0, 5.0, 8.0] {
        let (mut a, mut w) = (eigenvalues_at(&system, v).unwrap(), eigenvalues_at(&whipple, v).unwrap());
        let key = |z: &Complex<f64>| (z.re, z.im);
        a.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
        w.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
        for (x, y) in a.iter().zip(&w) {
            assert!((x - y).norm() <= 1e-10 * y.norm().max(1.0), "at {v} m/s: arms {x}, Whipple {y}");
        }
    }
}

#[test]
fn the_nominal_arms_reach_the_grips_as_the_seated_rider_does() {
    // Solving the eight arm constraints from the chapter's guesses lands on the seated pose's arm
    // angles (bicycle::rider's right_arm_angles), and the left arm mirrors the right.
    let system = arms(&[]);
    let (q, _) = upright(&system, 5.0).unwrap();
    let info = system.info();
    let at = |name: &str| q[info.coordinate(name).unwrap()];
    let seated = bicycle::rider::seat(
        &bicycle::rider::Rider::builtin("jason").unwrap(),
        &bicycle::rider::BicycleGeometry::builtin("rigid").unwrap(),
    )
    .unwrap();
    let expected = seated.arms.right_arm_angles(at("q5"));
    for (name, want) in ["q9", "q10", "q11", "q12"].iter().zip(expected) {
        assert!(abs_diff_eq!(at(name), want, epsilon = 1e-9), "{name}: solved {} seated {want}", at(name));
    }
    for (right, left, sign) in
        [("q9", "q13", -1.0), ("q10", "q14", 1.0), ("q11", "q15", -1.0), ("q12", "q16", 1.0)]
    {
        assert!(abs_diff_eq!(at(left), sign * at(right), epsilon = 1e-12), "{left} mirrors {right}");
    }
}

/// The exact linearisation with eight dependent arm coordinates, `A` and `B`, against central
/// differences of the nonlinear state derivative that re-solve all nine holonomic constraints after
/// each perturbation.
#[test]
fn exact_linearisation_agrees_with_constraint_solving_central_differences() {
    validation::assert_full_linearisation_agrees_with_central_differences(&arms(&[]), 4.0);
}

#[test]
fn seated_by_the_2011_rules_jason_gives_the_chapters_eigenvalues() {
    // The eigenvalues printed on Figures 4.6-4.9. The dissertation's rider parameters come from the
    // 2011 BicycleParameters (knuckles on the grips, arch on the bottom bracket): seated that way the
    // model lands within 0.07 of every printed value (measured: largest 0.062, the fast real mode at
    // 8 m/s). Today's rules (thumb on the grips, heel on the bottom bracket) move the oscillatory
    // mode's frequency by up to 0.41 rad/s at 3 m/s: the mode is that sensitive to the arm geometry
    // (crates/bicycle/examples/arms_chapter.rs prints the sensitivities).
    let chapter = [
        (0.5, [-2.958, 2.882], [-0.355, 1.875]),
        (3.0, [-2.764, 2.253], [-2.106, 1.449]),
        (5.0, [-5.147, 1.450], [-2.086, 1.860]),
        (8.0, [-9.065, 0.596], [-2.061, 3.806]),
    ];
    let system = System::new("arms", "rigid+jason@2011", &[]).unwrap();
    for (v, real, pair) in chapter {
        let (mut ours, pairs) = modes(&system, v);
        ours.sort_by(f64::total_cmp);
        for (a, b) in ours.iter().zip(real).chain([(&pairs[0].re, pair[0]), (&pairs[0].im, pair[1])]) {
            assert!(abs_diff_eq!(*a, b, epsilon = 0.07), "at {v} m/s: ours {a}, the chapter's {b}");
        }
    }
}
