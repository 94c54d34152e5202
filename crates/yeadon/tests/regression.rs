//! The yeadon package's own regression numbers (yeadon/tests/test_human.py at
//! chrisdembia/yeadon@9740437, the same numbers in yeadon 2.0.1's) on its sample subject male1,
//! reproduced with [`Emulation::Yeadon11To201`], and what this crate's exact model gives instead.
#![allow(clippy::excessive_precision)] // the package's numbers, digit for digit as published

use crate::common;
use approx::assert_abs_diff_eq;
use common::crazy;
use nalgebra::{Matrix3, Vector3};
use yeadon::{Configuration, DensitySet, Emulation, Human, Measurements, Options};

fn male1() -> Measurements {
    Measurements::parse(include_str!("data/male1.txt"), "male1.txt").unwrap()
}

fn human(density: DensitySet, emulation: Emulation, cfg: &Configuration) -> Human {
    Human::new(&male1(), cfg, &Options { density, symmetric: true, emulation }).unwrap()
}

/// Mass, mass centre and inertia (about the mass centre, Yeadon frame) within `tol` (absolute).
fn check(h: &Human, mass: f64, center: [f64; 3], inertia: [[f64; 3]; 3], tol: f64) {
    assert_abs_diff_eq!(h.mass(), mass, epsilon = tol);
    assert_abs_diff_eq!(h.center_of_mass(), Vector3::from(center), epsilon = tol);
    let want = Matrix3::from_row_slice(&inertia.concat());
    assert_abs_diff_eq!(h.inertia(), want, epsilon = tol);
}

fn diagonal(x: f64, y: f64, z: f64) -> [[f64; 3]; 3] {
    [[x, 0.0, 0.0], [0.0, y, 0.0], [0.0, 0.0, z]]
}

#[test]
fn male1_dempster_zero_configuration() {
    let h = human(DensitySet::Dempster, Emulation::Yeadon11To201, &Configuration::zero());
    check(
        &h,
        58.200488588422544,
        [0.0, 0.0, 0.0119967938],
        diagonal(9.63093850, 9.99497872, 0.545117742),
        1e-8,
    );
}

#[test]
fn male1_chandler_and_clauser() {
    let h = human(DensitySet::Chandler, Emulation::Yeadon11To201, &Configuration::zero());
    check(
        &h,
        54.639701113740323,
        [0.0, 0.0, 2.08057425e-03],
        diagonal(9.26910316, 9.61346162, 0.512454528),
        1e-8,
    );
    let h = human(DensitySet::Clauser, Emulation::Yeadon11To201, &Configuration::zero());
    check(
        &h,
        59.061501074879487,
        [0.0, 0.0, 0.0176605046],
        diagonal(9.6382444, 10.002298, 0.550455953),
        1e-7,
    );
}

const CRAZY_CENTER: [f64; 3] = [-0.04602766, -0.17716871, -0.05332974];
const CRAZY_INERTIA: [[f64; 3]; 3] = [
    [2.89276755, 0.43049026, -0.80508996],
    [0.43049026, 4.37335248, 0.17229662],
    [-0.80508996, 0.17229662, 4.13153827],
];

#[test]
fn male1_in_a_configuration_with_every_angle_nonzero() {
    let h = human(DensitySet::Dempster, Emulation::Yeadon11To201, &crazy());
    check(&h, 58.2004885884, CRAZY_CENTER, CRAZY_INERTIA, 1e-8);
}

/// This crate's exact model on the same subject: mass and the axial moment agree with the package;
/// the mass centre and the transverse moments differ by the package's mirrored cone mass centres
/// and its x-moment term (see `Emulation`).
#[test]
fn male1_exact_model_differs_where_the_package_slips() {
    let h = human(DensitySet::Dempster, Emulation::None, &Configuration::zero());
    check(
        &h,
        58.200488588422544,
        [0.0, 0.0, 0.017041100839],
        diagonal(9.460449042080, 9.809604041474, 0.545117742),
        1e-8,
    );
    let package = human(DensitySet::Dempster, Emulation::Yeadon11To201, &Configuration::zero());
    assert_abs_diff_eq!(h.center_of_mass().z - package.center_of_mass().z, 0.005044307, epsilon = 1e-8);
}

#[test]
fn the_emulations_are_their_quirks() {
    for e in [Emulation::Yeadon095, Emulation::Yeadon10, Emulation::Yeadon11To201] {
        let a = human(DensitySet::Dempster, e, &crazy());
        let b = human(DensitySet::Dempster, Emulation::Custom(e.quirks()), &crazy());
        assert_eq!((a.mass(), a.center_of_mass(), a.inertia()), (b.mass(), b.center_of_mass(), b.inertia()));
    }
    // yeadon 1.0 differs from 1.1-2.0.1 only in the rotation, which a zero configuration does not
    // see.
    let (a, b) = (
        human(DensitySet::Dempster, Emulation::Yeadon10, &Configuration::zero()),
        human(DensitySet::Dempster, Emulation::Yeadon11To201, &Configuration::zero()),
    );
    assert_eq!(a.inertia(), b.inertia());
    let (a, b) = (
        human(DensitySet::Dempster, Emulation::Yeadon10, &crazy()),
        human(DensitySet::Dempster, Emulation::Yeadon11To201, &crazy()),
    );
    assert_eq!(a.center_of_mass(), b.center_of_mass());
    assert!((a.inertia() - b.inertia()).abs().max() > 1e-2);
}
