//! Basu-Mandal, Chatterjee and Papadopoulos (2007), "Hands-free circular motions of a benchmark
//! bicycle", Proc. R. Soc. A 463:1983-2003, Table 1: the nonlinear benchmark.
//!
//! One strongly nonlinear state of the benchmark bicycle (roll 35.6 degrees, steer -13 degrees) and its
//! accelerations from two independent derivations, to 12-14 significant figures. The state and the
//! expected `u'` in Moore's coordinates, written out below as `Q`, `U` and `UDOT`, are Table 1's
//! converted by DynamicistToolKit (moorepants/DynamicistToolKit@95e401d, dtk/bicycle.py
//! `basu_to_moore_input`) and checked by SymBRiM (mechmotum/symbrim@47b954c,
//! tests/test_bicycle/test_whipple_bicycle.py); `TABLE_1` is the table in its own coordinates.

use approx::relative_eq;
use bicycle::models::whipple::Whipple;
use bicycle::params::ParameterSet;
use kane_runtime::Model;
use nalgebra::{DMatrix, DVector};

const Q: [f64; 8] =
    [-0.0, -0.17447337661787718, -0.0, 0.6206670416476966, 0.3300446174593725, -0.0, -0.2311385135743, -0.0];
const U: [f64; 8] = [
    2.6703213326046784,
    -2.453592884421596e-14,
    -0.7830033527065,
    -0.6068425835418,
    0.0119185528069,
    -8.912989661489,
    -0.4859824687093,
    -8.0133620584155,
];
const UDOT: [f64; 8] = [
    0.5903429412631302,
    -2.090870556233152,
    -0.8353281706376822,
    7.855528112824374,
    -0.12055438978863461,
    -1.8472554144218631,
    4.6198904039391895,
    -2.4548072904552343,
];

/// Solve the saddle-point system of the constrained accelerations directly (an oracle independent
/// of the runtime's solver).
fn accelerations(q: &[f64], u: &[f64], p: &[f64]) -> Vec<f64> {
    let m = Whipple;
    let (nu, nc) = (8, 5);
    let (mut mm, mut f, mut b, mut bias) = (vec![0.0; 64], vec![0.0; 8], vec![0.0; 40], vec![0.0; 5]);
    m.state_terms(q, u, &[0.0; 3], p, &mut mm, &mut f, &mut b, &mut bias);
    let mut k = DMatrix::zeros(nu + nc, nu + nc);
    let mut rhs = DVector::zeros(nu + nc);
    for i in 0..nu {
        for j in 0..nu {
            k[(i, j)] = mm[i * nu + j];
        }
        rhs[i] = f[i];
    }
    for c in 0..nc {
        for j in 0..nu {
            k[(nu + c, j)] = b[c * nu + j];
            k[(j, nu + c)] = -b[c * nu + j];
        }
        rhs[nu + c] = -bias[c];
    }
    let x = k.lu().solve(&rhs).expect("nonsingular");
    x.iter().take(nu).copied().collect()
}

#[test]
fn every_acceleration_matches_table_1() {
    let p = ParameterSet::load("benchmark").unwrap().model_vector(Whipple.info()).unwrap();
    let mut fh = [0.0];
    Whipple.holonomic(&Q, &p, &mut fh);
    // The published state has 13-14 significant figures, so it satisfies the constraint to ~1e-13.
    assert!(fh[0].abs() < 1e-12, "the state satisfies the holonomic constraint: {}", fh[0]);
    let mut b = [0.0; 40];
    Whipple.constraint_matrix(&Q, &p, &mut b);
    for c in 0..5 {
        let r: f64 = (0..8).map(|j| b[c * 8 + j] * U[j]).sum();
        assert!(r.abs() < 1e-12, "velocity constraint {c} residual {r}");
    }
    let a = accelerations(&Q, &U, &p);
    for i in 0..8 {
        assert!(
            relative_eq!(a[i], UDOT[i], max_relative = 1e-11),
            "u{}' = {} but Table 1 gives {} (relative error {:e})",
            i + 1,
            a[i],
            UDOT[i],
            (a[i] - UDOT[i]).abs() / UDOT[i].abs()
        );
    }
}

/// Table 1's published second derivatives (Basu-Mandal coordinates) and their significant figures.
const TABLE_1: [(&str, f64, i32); 9] = [
    ("xdd", -0.5041626315047, 13),
    ("ydd", -0.3449706619454, 13),
    ("zdd", -1.460452833298, 13),
    ("thetadd", 0.8353281706379, 13),
    ("psidd", -7.8555281128244, 14),
    ("phidd", 0.1205543897884, 13),
    ("psifdd", -4.6198904039403, 14),
    ("betardd", 1.8472554144217, 14),
    ("betafdd", 2.454807290455, 13),
];

/// Moore's accelerations in Basu-Mandal's coordinates: x, y, z locate the rear wheel centre
/// (`x = rr sin q3 sin q4 - q1`, `y = rr cos q3 sin q4 + q2`, `z = rr cos q4`), the angles are
/// `theta = -q3`, `psi = pi/2 - q4`, `phi = pi + lam - q5`, `psif = -q7`, `betar = -q6`, `betaf = -q8`.
fn to_basu(udot: &[f64], rr: f64) -> [f64; 9] {
    let (s3, c3, s4, c4) = (Q[2].sin(), Q[2].cos(), Q[3].sin(), Q[3].cos());
    let (u3, u4, a3, a4) = (U[2], U[3], udot[2], udot[3]);
    let w2 = u3 * u3 + u4 * u4;
    let fdd = rr * (-s3 * s4 * w2 + 2.0 * c3 * c4 * u3 * u4 + c3 * s4 * a3 + s3 * c4 * a4);
    let gdd = rr * (-c3 * s4 * w2 - 2.0 * s3 * c4 * u3 * u4 - s3 * s4 * a3 + c3 * c4 * a4);
    let hdd = rr * (-c4 * u4 * u4 - s4 * a4);
    [fdd - udot[0], gdd + udot[1], hdd, -udot[2], -udot[3], -udot[4], -udot[6], -udot[5], -udot[7]]
}

#[test]
fn second_derivatives_match_table_1_in_its_own_coordinates() {
    let set = ParameterSet::load("benchmark").unwrap();
    let p = set.model_vector(Whipple.info()).unwrap();
    let basu = to_basu(&accelerations(&Q, &U, &p), set.get("rr").unwrap());
    for ((name, published, figures), ours) in TABLE_1.iter().zip(basu) {
        // Agreement to at least 11 significant figures (the table has 13-14).
        assert!(
            relative_eq!(ours, *published, max_relative = 1e-11),
            "{name} = {ours} but Table 1 gives {published} ({figures} figures; relative error {:e})",
            (ours - published).abs() / published.abs()
        );
    }
}
