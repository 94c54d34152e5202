//! Meijaard, Papadopoulos, Ruina and Schwab (2007): the linear benchmark, from the exact
//! linearisation of the nonlinear Whipple model.
//!
//! The oracle values, written out below: the paper's canonical matrices and Table 2 eigenvalues
//! (Proc. R. Soc. A 463:1955-1982), recomputed to 20 (17) digits with 40-digit arithmetic
//! from the exact benchmark parameters, which agree with the paper's printed digits; the critical
//! speeds of Table 2(a); and the state-space matrices at 5.2 m/s as DynamicistToolKit prints them, to
//! 8 digits (dtk.bicycle.benchmark_state_space, moorepants/DynamicistToolKit@95e401d).

// Reference values keep every digit of their source.
#![allow(clippy::excessive_precision)]

use approx::{abs_diff_eq, assert_abs_diff_eq, relative_eq};
use bicycle::linear::{canonical, linearize_reduced};
use bicycle::modes::{critical_speeds, eigenvalues_at, whipple_modes};
use bicycle::System;
use kane_runtime::DMatrix;

fn benchmark() -> System {
    System::new("whipple", "benchmark", &[]).unwrap()
}

/// Entry-wise comparison: relative for nonzero expectations, absolute for zero ones.
fn check_matrix(name: &str, got: &DMatrix<f64>, expected: [[f64; 2]; 2], tol: f64) {
    for i in 0..2 {
        for j in 0..2 {
            let (g, e) = (got[(i, j)], expected[i][j]);
            let (absolute, error) = if e == 0.0 { (tol, g.abs()) } else { (0.0, (g - e).abs() / e.abs()) };
            assert!(
                relative_eq!(g, e, epsilon = absolute, max_relative = tol),
                "{name}[{i}][{j}] = {g:.17} but the benchmark gives {e:.17} (error {error:e})"
            );
        }
    }
}

#[test]
fn canonical_matrices_equal_the_benchmark_to_1e_12() {
    let c = canonical(&benchmark()).unwrap();
    check_matrix(
        "M",
        &c.m,
        [[80.81722, 2.3194133220870913477], [2.3194133220870913477, 0.29784188199685552999]],
        1e-12,
    );
    check_matrix(
        "C1",
        &c.c1,
        [[0.0, 33.866413914924943883], [-0.85035641456978437036, 1.6854039739755967411]],
        1e-12,
    );
    check_matrix(
        "K0",
        &c.k0,
        [[-80.95, -2.5995168524987164073], [-2.5995168524987164073, -0.80329488458617688081]],
        1e-12,
    );
    check_matrix("K2", &c.k2, [[0.0, 76.597345895732221519], [0.0, 2.6543152379460402523]], 1e-12);
}

/// Table 2 (b, c): eigenvalues at 0..10 m/s, recomputed to 17 digits.
const EIGENVALUES: [(f64, [f64; 4], f64); 11] = [
    // (speed, [caster, capsize, weave re (or second positive real root), third], weave |im|)
    (0.0, [-5.5309437176539346, -3.1316432479065557, 3.1316432479065557, 5.5309437176539346], 0.0),
    (
        1.0,
        [-7.1100801463744077, -3.1342312506657842, 3.5269617099006942, 3.5269617099006942],
        0.80774027519931005,
    ),
    (
        2.0,
        [-8.6738798483173716, -3.0715864564151425, 2.6823451751274535, 2.6823451751274535],
        1.6806629659067578,
    ),
    (
        3.0,
        [-10.351014672459228, -2.633661372536653, 1.7067560566397352, 1.7067560566397352],
        2.3158244738432436,
    ),
    (
        4.0,
        [-12.15861426576444, -1.4294442736132575, 0.41325331521124132, 0.41325331521124132],
        3.0791081860320536,
    ),
    (
        5.0,
        [-14.078389692798247, -0.32286642900408708, -0.77534188219584193, -0.77534188219584193],
        4.4648677137882251,
    ),
    (
        6.0,
        [-16.085371230980284, -0.0040669007697033624, -1.5264448658414171, -1.5264448658414171],
        5.876730605987084,
    ),
    (
        7.0,
        [-18.157884661252021, 0.10268170574766416, -2.1387564425836343, -2.1387564425836343],
        7.1952591332980426,
    ),
    (
        8.0,
        [-20.279408943945663, 0.1432787976571295, -2.6934868358109477, -2.6934868358109477],
        8.4603797139693359,
    ),
    (
        9.0,
        [-22.437885590408591, 0.15790184030917298, -3.2167540225249075, -3.2167540225249075],
        9.693773515317822,
    ),
    (
        10.0,
        [-24.624596350174, 0.16105338653171554, -3.7201684043728757, -3.7201684043728757],
        10.906811394762882,
    ),
];

#[test]
fn eigenvalues_equal_table_2_to_1e_11() {
    let system = benchmark();
    for (v, [caster, capsize, w1, w2], weave_im) in EIGENVALUES {
        let modes = whipple_modes(&eigenvalues_at(&system, v).unwrap()).expect("four eigenvalues");
        let check = |what: &str, got: f64, expected: f64| {
            assert!(
                relative_eq!(got, expected, epsilon = 1e-11, max_relative = 1e-11),
                "{what} at {v} m/s is {got:.16} but Table 2 gives {expected:.16}"
            );
        };
        check("caster", modes.caster.re, caster);
        check("capsize", modes.capsize.re, capsize);
        check("weave (first root)", modes.weave[0].re, w1);
        check("weave (second root)", modes.weave[1].re, w2);
        check("weave frequency", modes.weave[0].im.abs(), weave_im);
        check("weave frequency", modes.weave[1].im.abs(), weave_im);
    }
}

#[test]
fn critical_speeds_equal_table_2a_to_1e_10() {
    let c = critical_speeds(&benchmark(), 10.0).unwrap();
    let check = |what: &str, got: Option<f64>, expected: f64| {
        let got = got.unwrap_or_else(|| panic!("no {what} speed found"));
        assert!(
            relative_eq!(got, expected, epsilon = 1e-10, max_relative = 1e-10),
            "{what} speed {got:.16} but Table 2(a) gives {expected:.16}"
        );
    };
    check("weave", c.weave, 4.2923825363411039587);
    check("capsize", c.capsize, 6.0242620153883588899);
    check("bifurcation", c.bifurcation, 0.68428307889245579629);
}

#[test]
fn state_space_at_5_2_m_per_s_equals_the_printed_digits() {
    let lin = linearize_reduced(&benchmark(), 5.2).unwrap();
    assert_eq!(lin.states, ["q4", "q7", "u4", "u7"]);
    assert_eq!(lin.inputs, ["T4", "T7"]);
    let a = [
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [9.48977445, -24.66951001, -0.54871674, -1.71868007],
        [11.71947687, -22.40642251, 19.11938721, -16.04130074],
    ];
    let b = [[0.0, 0.0], [0.0, 0.0], [0.01593498, -0.12409203], [-0.12409203, 4.32384018]];
    // Moore's roll and steer have the benchmark's signs, so the matrices compare directly; printed to
    // 8 decimals, so they agree to half a unit in the last place.
    let printed = |name: &str, got: &DMatrix<f64>, expected: &[&[f64]]| {
        for (i, row) in expected.iter().enumerate() {
            for (j, &e) in row.iter().enumerate() {
                let g = got[(i, j)];
                assert!(
                    abs_diff_eq!(g, e, epsilon = 5e-9),
                    "{name}[{i}][{j}] = {g} but the printed value is {e}"
                );
            }
        }
    };
    printed("A", &lin.a, &a.iter().map(|r| &r[..]).collect::<Vec<_>>());
    printed("B", &lin.b, &b.iter().map(|r| &r[..]).collect::<Vec<_>>());
}

/// The exact linearisation of the full model (dependent pitch, dependent speeds), `A` and `B`, agrees
/// with central differences of the nonlinear state derivative that re-solve the constraints after each
/// perturbation.
#[test]
fn exact_linearisation_agrees_with_constraint_solving_central_differences() {
    validation::assert_full_linearisation_agrees_with_central_differences(&benchmark(), 3.7);
}

/// Eigenvectors of the benchmark at 5 m/s: `A v = lambda v`, unit length, roll component real and
/// positive when asked; a sweep keeps vectors with their tracked eigenvalues.
#[test]
fn eigenvectors_are_unit_phase_fixed_and_tracked() {
    use bicycle::modes::{speed_sweep, state_index, Vectors};
    let system = benchmark();
    let roll = state_index(&system, 5.0, "q4").unwrap();
    let sweep = speed_sweep(&system, &[4.9, 5.0], Vectors::Phase(Some(roll))).unwrap();
    let a = linearize_reduced(&system, 5.0).unwrap().a.map(|x| kane_runtime::Complex::new(x, 0.0));
    for (lambda, v) in sweep.eigenvalues[1].iter().zip(&sweep.eigenvectors[1]) {
        let residual = (&a * v - v * *lambda).norm();
        assert!(residual < 1e-12 * (1.0 + lambda.norm()), "A v - lambda v = {residual:e} for {lambda}");
        assert_abs_diff_eq!(v.norm(), 1.0, epsilon = 1e-14);
        assert!(v[roll].im == 0.0 && v[roll].re > 0.0, "roll component {} is not real and positive", v[roll]);
    }
}
