//! Physical invariants of the whole body: rigid rotations only rotate the inertia, mass does not
//! depend on the pose, principal moments obey the triangle inequality.

use approx::{assert_abs_diff_eq, assert_relative_eq};
use nalgebra::{Matrix3, SymmetricEigen};
use yeadon::{euler_123, Configuration, Emulation, Human, Measurements, Options, SegmentId};

fn jason(emulation: Emulation, angles: &[(&str, f64)]) -> Human {
    let m = Measurements::parse(include_str!("data/JasonYeadonMeas.txt"), "JasonYeadonMeas.txt").unwrap();
    let mut cfg = Configuration::zero();
    for &(name, value) in angles {
        cfg.set(name, value).unwrap();
    }
    Human::new(&m, &cfg, &Options { emulation, ..Options::default() }).unwrap()
}

/// A pose with every limb and spine joint bent.
const LIMBS: [(&str, f64); 12] = [
    ("PTsagittalFlexion", 0.3),
    ("TCspinalTorsion", -0.2),
    ("CA1extension", -0.8),
    ("CA1adduction", -0.3),
    ("CA1rotation", 0.4),
    ("CB1extension", 0.2),
    ("B1B2extension", -1.1),
    ("A1A2extension", -0.6),
    ("PJ1extension", -1.2),
    ("J1J2flexion", 1.0),
    ("PK1abduction", 0.3),
    ("K1K2flexion", 0.4),
];

fn sorted_eigenvalues(i: &Matrix3<f64>) -> [f64; 3] {
    let mut e: Vec<f64> = SymmetricEigen::new(*i).eigenvalues.iter().copied().collect();
    e.sort_by(f64::total_cmp);
    [e[0], e[1], e[2]]
}

/// The body turned rigidly by somersault, tilt, twist = `a`: checks the mass, the rotated mass
/// centre and the trace, and returns how far the inertia is from `R I R^T` and how far the principal
/// moments moved.
fn rigid_rotation_errors(emulation: Emulation, a: [f64; 3]) -> (f64, f64) {
    let upright = jason(emulation, &LIMBS);
    let mut angles = LIMBS.to_vec();
    angles.extend([("somersault", a[0]), ("tilt", a[1]), ("twist", a[2])]);
    let turned = jason(emulation, &angles);
    let r = euler_123(a[0], a[1], a[2]);
    assert_abs_diff_eq!(turned.mass(), upright.mass(), epsilon = 1e-12);
    assert!((turned.center_of_mass() - r * upright.center_of_mass()).norm() < 1e-14);
    assert_abs_diff_eq!(turned.inertia().trace(), upright.inertia().trace(), epsilon = 1e-12);
    let (e, f) = (sorted_eigenvalues(&turned.inertia()), sorted_eigenvalues(&upright.inertia()));
    let moved = e.iter().zip(f).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    ((turned.inertia() - r * upright.inertia() * r.transpose()).abs().max(), moved)
}

#[test]
fn turning_the_whole_body_only_rotates_its_inertia() {
    for a in [[0.3, 0.0, 0.0], [0.0, -0.4, 0.0], [0.0, 0.0, 1.0], [0.2845, 0.1, -0.7]] {
        let (error, moved) = rigid_rotation_errors(Emulation::None, a);
        assert!(error < 1e-12 && moved < 1e-12, "{a:?}: {error:e} {moved:e}");
    }
}

#[test]
fn the_package_transposed_rotation_breaks_rigid_invariance() {
    // yeadon 1.1-2.0.1 rotate each segment's inertia the wrong way round, so a whole-body somersault
    // changes the body's principal moments (the trace survives: it is rotation invariant either way).
    let (error, moved) = rigid_rotation_errors(Emulation::Yeadon11To201, [0.2845, 0.0, 0.0]);
    assert!(error > 1e-2 && moved > 1e-2, "{error:e} {moved:e}");
}

#[test]
fn mass_does_not_depend_on_the_pose() {
    let m0 = jason(Emulation::None, &[]).mass();
    for angles in [&LIMBS[..], &[("somersault", 3.0), ("J1J2flexion", 3.1)], &[("CB1abduction", 4.0)]] {
        assert_relative_eq!(jason(Emulation::None, angles).mass(), m0, max_relative = 1e-12);
    }
}

#[test]
fn principal_moments_obey_the_triangle_inequality() {
    let h = jason(Emulation::None, &LIMBS);
    let mut inertias = vec![h.inertia()];
    inertias.extend(SegmentId::ALL.iter().map(|&id| h.segment(id).global.inertia));
    for i in inertias {
        let [a, b, c] = sorted_eigenvalues(&i);
        assert!(a > 0.0 && a + b >= c * (1.0 - 1e-12), "{a} {b} {c}");
    }
}

#[test]
fn the_upright_symmetric_body_has_no_lateral_products() {
    let h = jason(Emulation::None, &[("somersault", 0.28), ("J1J2flexion", 1.0), ("K1K2flexion", 1.0)]);
    let i = h.inertia();
    assert!(h.center_of_mass().x.abs() < 1e-15);
    assert!(i[(0, 1)].abs() < 1e-14 && i[(0, 2)].abs() < 1e-14, "{i}");
}

#[test]
fn segment_inertia_in_its_own_frame_rotates_to_the_global_one() {
    let h = jason(Emulation::None, &LIMBS);
    for s in h.segments() {
        let r = s.orientation;
        assert_abs_diff_eq!(r.transpose() * r, Matrix3::identity(), epsilon = 1e-15);
        assert_abs_diff_eq!(s.global.inertia, r * s.local.inertia * r.transpose(), epsilon = 1e-15);
        assert!((s.global.center - (s.origin + r * s.local.center)).norm() < 1e-15);
        assert!(s.local.center.x == 0.0 && s.local.center.y == 0.0);
    }
}
