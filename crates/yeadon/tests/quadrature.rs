//! Every solid's mass, mass centre and inertia by direct integration over its volume, against the
//! closed forms; and posed bodies as clouds of the solids' quadrature points, against the posed
//! mass properties. The yeadon package's slips ([`Emulation::Yeadon11To201`]) fail both.
//!
//! A solid is a stack of stadium sections of half-width `t(s) + r(s)` along x and depth `2 r(s)`
//! along y, at height `z = h s`. Its volume is the image of the box `s` in [0, 1], `phi` in
//! [-pi/2, pi/2], `u` in [-1, 1] under
//!
//! `z = h s`, `y = r sin(phi)`, `x = (t + r cos(phi)) u`, Jacobian `h r cos(phi) (t + r cos(phi))`:
//!
//! at each level `y` runs across the section and `x` between its two curved ends. This shares
//! nothing with the crate's rectangle-plus-half-discs integrals. Every integrand (1, a coordinate,
//! or a product of two, times the Jacobian) is a polynomial of degree at most 2 in `u` and at most
//! 4 in `s` (the semi-ellipsoid, `t = 0` and `r^2 = R^2 (1 - s^2)`, has only even powers of `r`), so
//! Gauss-Legendre rules of 2 and 4 points are exact in those; in `phi` it is a trigonometric
//! polynomial of degree at most 4, an entire function, for which 24 Gauss-Legendre points leave an
//! error far below round-off (`doubling_the_rule_changes_nothing` checks). What remains is the
//! rounding of a few thousand terms: the tolerances are 1e-13 relative.

use crate::common;
use approx::{abs_diff_eq, assert_abs_diff_eq, assert_relative_eq, relative_eq};
use common::crazy;
use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};
use yeadon::solid::{Arithmetic, Shape, Solid};
use yeadon::{
    Alignment, Body, Configuration, Emulation, Human, MassProperties, Measurements, Options, SegmentId,
    Stadium,
};

const D: f64 = 1000.0;

/// `n`-point Gauss-Legendre nodes and weights on [-1, 1] (Newton's method on `P_n`).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            loop {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let k = k as f64;
                    (p0, p1) = (p1, ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k);
                }
                let dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-15 {
                    return (x, 2.0 / ((1.0 - x * x) * dp * dp));
                }
            }
        })
        .collect()
}

/// The rule on [a, b].
fn rule(n: usize, a: f64, b: f64) -> Vec<(f64, f64)> {
    gauss_legendre(n)
        .into_iter()
        .map(|(x, w)| (0.5 * (a + b) + 0.5 * (b - a) * x, 0.5 * (b - a) * w))
        .collect()
}

/// The section of `shape` at `s`: thickness `t` and radius `r`.
fn section(shape: &Shape, s: f64) -> (f64, f64) {
    match *shape {
        Shape::StadiumSolid { near, far } => (
            near.thickness + (far.thickness - near.thickness) * s,
            near.radius + (far.radius - near.radius) * s,
        ),
        Shape::SemiEllipsoid { radius } => (0.0, radius * (1.0 - s * s).sqrt()),
    }
}

/// Quadrature points of `solid` in its own frame (origin at the near face centre, z along it) with
/// their masses; `n_phi` points across each section.
fn cloud(solid: &Solid, n_phi: usize) -> Vec<(Vector3<f64>, f64)> {
    let h = solid.height;
    let turned = match solid.shape {
        Shape::StadiumSolid { near, far } => {
            near.alignment == Alignment::AnteroPosterior || far.alignment == Alignment::AnteroPosterior
        }
        Shape::SemiEllipsoid { .. } => false,
    };
    let mut points = Vec::new();
    for (s, ws) in rule(4, 0.0, 1.0) {
        let (t, r) = section(&solid.shape, s);
        for (phi, wp) in rule(n_phi, -PI / 2.0, PI / 2.0) {
            let half = t + r * phi.cos();
            for (u, wu) in rule(2, -1.0, 1.0) {
                let (x, y) = (half * u, r * phi.sin());
                let p = if turned { Vector3::new(y, x, h * s) } else { Vector3::new(x, y, h * s) };
                points.push((p, solid.density * ws * wp * wu * h * r * phi.cos() * half));
            }
        }
    }
    points
}

/// Mass, mass centre and inertia about it of weighted points.
fn mass_properties(points: &[(Vector3<f64>, f64)]) -> MassProperties {
    let mass: f64 = points.iter().map(|(_, m)| m).sum();
    let center = points.iter().fold(Vector3::zeros(), |a, (p, m)| a + p * *m) / mass;
    // Each entry from its own squares (`|d|^2 - d_z^2` would cancel for a long thin solid).
    let inertia = points.iter().fold(Matrix3::zeros(), |a, (p, m)| {
        let (x, y, z) = (p.x - center.x, p.y - center.y, p.z - center.z);
        a + Matrix3::new(
            y * y + z * z,
            -x * y,
            -x * z,
            -x * y,
            x * x + z * z,
            -y * z,
            -x * z,
            -y * z,
            x * x + y * y,
        ) * *m
    });
    MassProperties { mass, center, inertia }
}

/// Relative differences: the mass; the centre against the body's size (its radius of gyration,
/// since a centre can lie near the origin); the inertia against its largest entry.
fn differences(got: &MassProperties, want: &MassProperties) -> (f64, f64, f64) {
    let size = (want.inertia.trace() / want.mass).sqrt();
    (
        (got.mass - want.mass).abs() / want.mass,
        (got.center - want.center).abs().max() / size,
        (got.inertia - want.inertia).abs().max() / want.inertia.abs().max(),
    )
}

/// The solid's closed forms against the quadrature: mass, the centre's height, each principal moment
/// (each relative to itself), and no products of inertia or sideways centre.
fn check_solid(s: &Solid) {
    let q = mass_properties(&cloud(s, 24));
    // Relative to the quadrature's value alone: no absolute floor, as the moments can be tiny.
    let close = |a: f64, b: f64| relative_eq!(a, b, epsilon = 0.0, max_relative = 1e-13);
    assert!(close(s.mass, q.mass), "{}: mass {} vs {}", s.name, s.mass, q.mass);
    assert!(close(s.center, q.center.z), "{}: centre {} vs {}", s.name, s.center, q.center.z);
    assert!(q.center.xy().norm() < 1e-15 * s.height, "{}: centre {:?}", s.name, q.center);
    for k in 0..3 {
        let (got, want) = (s.moments[k], q.inertia[(k, k)]);
        assert!(close(got, want), "{}: moment {k} {got} vs {want}", s.name);
    }
    let products = q.inertia - Matrix3::from_diagonal(&q.inertia.diagonal());
    assert!(products.abs().max() < 1e-15 * q.inertia.abs().max(), "{}: {products}", s.name);
}

fn stadium_solid(near: Stadium, far: Stadium, h: f64, arithmetic: Arithmetic) -> Solid {
    Solid::stadium_solid("x", "test", near, far, h, D, arithmetic)
}

/// Stadium solids of every kind the model builds, and some it does not.
fn shapes() -> Vec<(Stadium, Stadium, f64)> {
    let circle = |r: f64| Stadium::circle(2.0 * PI * r);
    vec![
        (Stadium::new(0.06, 0.09), Stadium::new(0.06, 0.09), 0.2), // a prism
        (circle(0.06), circle(0.04), 0.3),                         // a truncated cone
        (circle(0.03), circle(0.06), 0.1),                         // widening
        (circle(0.05), circle(0.0), 0.12),                         // a whole cone
        (Stadium::new(0.065, 0.097), Stadium::new(0.05, 0.094), 0.049), // torso-like
        (Stadium::new(0.0, 0.03), Stadium::new(0.02, 0.025), 0.1), // circle to stadium
        (Stadium::new(0.03, 0.02), circle(0.024), 0.05),           // stadium to circle
        (Stadium::new(0.15, 0.01), Stadium::new(0.02, 0.04), 0.02), // flat and wide to round
        (Stadium::new(0.001, 0.002), Stadium::new(0.004, 0.001), 0.9), // long and thin
        (circle(0.03), Stadium::new(0.02, 0.025).turned(), 0.04),  // ankle to heel, front to back
        (Stadium::new(0.02, 0.025).turned(), circle(0.035), 0.06), // heel to arch
    ]
}

#[test]
fn stadium_solids_match_volume_quadrature() {
    for (near, far, h) in shapes() {
        check_solid(&stadium_solid(near, far, h, Arithmetic::default()));
        check_solid(&stadium_solid(far, near, h, Arithmetic::default()));
    }
}

#[test]
fn semi_ellipsoids_match_volume_quadrature() {
    for (r, h) in [(0.09, 0.11), (0.1, 0.03), (0.02, 0.3), (1.0, 1.0)] {
        check_solid(&Solid::semi_ellipsoid("s7", "above ear", 2.0 * PI * r, h, D));
    }
}

fn jason() -> Measurements {
    Measurements::parse(include_str!("data/JasonYeadonMeas.txt"), "JasonYeadonMeas.txt").unwrap()
}

#[test]
fn every_solid_of_a_measured_body_matches_volume_quadrature() {
    for symmetric in [true, false] {
        let body = Body::new(&jason(), &Options { symmetric, ..Options::default() }).unwrap();
        assert_eq!(body.solids().len(), 40);
        body.solids().iter().for_each(check_solid);
    }
}

#[test]
fn doubling_the_rule_changes_nothing() {
    let mut solids: Vec<Solid> =
        shapes().into_iter().map(|(a, b, h)| stadium_solid(a, b, h, Arithmetic::default())).collect();
    solids.push(Solid::semi_ellipsoid("s7", "above ear", 0.6, 0.11, D));
    for s in &solids {
        let (a, b) = (mass_properties(&cloud(s, 24)), mass_properties(&cloud(s, 48)));
        let (m, c, i) = differences(&a, &b);
        assert!(m < 1e-14 && c < 1e-14 && i < 1e-14, "{:?}: {m:e} {c:e} {i:e}", s.shape);
    }
}

#[test]
fn the_published_arithmetic_departs_from_the_quadrature() {
    // The x-moment term: `4 r t^3 / 3` for `4 t r^3 / 3` in the section's second moment about x, so
    // the moment about x is off by D h times the integral of `4 (r t^3 - t r^3) / 3` along the
    // solid, and nothing else moves.
    let (near, far, h) = (Stadium::new(0.065, 0.097), Stadium::new(0.05, 0.094), 0.049);
    let published = stadium_solid(near, far, h, Arithmetic { yeadon_x_moment: true, ..Default::default() });
    let q = mass_properties(&cloud(&published, 24));
    let slip: f64 = rule(4, 0.0, 1.0)
        .into_iter()
        .map(|(s, w)| {
            let (t, r) = section(&published.shape, s);
            w * D * h * 4.0 / 3.0 * (r * t.powi(3) - t * r.powi(3))
        })
        .sum();
    assert!(slip.abs() > 1e-3 * q.inertia[(0, 0)], "{slip}");
    let x_moment = q.inertia[(0, 0)];
    assert_abs_diff_eq!(published.moments.x - x_moment, slip, epsilon = 1e-13 * x_moment);
    assert_relative_eq!(published.moments.y, q.inertia[(1, 1)], epsilon = 0.0, max_relative = 1e-13);
    assert_relative_eq!(published.mass, q.mass, epsilon = 0.0, max_relative = 1e-13);

    // The mirrored cone centre: a truncated cone's centre at `h - c` for `c`.
    let (a, b) = (Stadium::circle(0.4), Stadium::circle(0.25));
    let mirrored = stadium_solid(a, b, 0.3, Arithmetic { mirrored_cone_center: true, ..Default::default() });
    let c = mass_properties(&cloud(&mirrored, 24)).center.z;
    assert_abs_diff_eq!(mirrored.center, 0.3 - c, epsilon = 1e-15);
    assert!((mirrored.center - c).abs() > 0.01, "{c}");

    // yeadon 0.95's cone rule: a circle at the origin end makes the whole solid a cone.
    let coned = stadium_solid(
        Stadium::circle(0.2),
        Stadium::new(0.02, 0.025),
        0.1,
        Arithmetic { cone_from_circle: true, ..Default::default() },
    );
    let q = mass_properties(&cloud(&coned, 24));
    assert!((coned.mass - q.mass).abs() > 0.1 * q.mass, "{} vs {}", coned.mass, q.mass);

    // In a measured body, under the emulation of yeadon 1.1-2.0.1: each of the 21 solids with
    // straight sides has a transverse moment off (about y for the two turned heel solids of each
    // foot), and each of the 18 truncated cones its centre; every other number is exact.
    let body =
        Body::new(&jason(), &Options { emulation: Emulation::Yeadon11To201, ..Options::default() }).unwrap();
    let (mut moments, mut centers) = (0, 0);
    for s in body.solids() {
        let q = mass_properties(&cloud(s, 24));
        let (sides, cone) = match s.shape {
            Shape::StadiumSolid { near, far } => {
                let sides = near.thickness > 0.0 || far.thickness > 0.0;
                (sides, !sides)
            }
            Shape::SemiEllipsoid { .. } => (false, false),
        };
        let off = |a: f64, b: f64| (a - b).abs() > 1e-9 * b.abs();
        let moment = off(s.moments.x, q.inertia[(0, 0)]) || off(s.moments.y, q.inertia[(1, 1)]);
        assert_eq!(moment, sides, "{}", s.name);
        assert_eq!(off(s.center, q.center.z), cone, "{}", s.name);
        assert!(!off(s.mass, q.mass) && !off(s.moments.z, q.inertia[(2, 2)]), "{}", s.name);
        moments += usize::from(moment);
        centers += usize::from(cone);
    }
    assert_eq!((moments, centers), (21, 18));
}

/// The posed body as one cloud: each solid's points placed along its segment (limbs stack toward
/// the segment's -z; a section is symmetric in x and in y, so which of them a limb's solids flip
/// does not matter) and carried into the Yeadon frame by the segment's origin and orientation.
fn posed_cloud(human: &Human) -> Vec<Vec<(Vector3<f64>, f64)>> {
    SegmentId::ALL
        .iter()
        .map(|&id| {
            let segment = human.segment(id);
            let direction = if id.is_limb() { -1.0 } else { 1.0 };
            let mut face = 0.0;
            let mut points = Vec::new();
            for solid in human.body().segment_solids(id) {
                for (p, m) in cloud(solid, 24) {
                    let local = Vector3::new(p.x, p.y, direction * (face + p.z));
                    points.push((segment.origin + segment.orientation * local, m));
                }
                face += solid.height;
            }
            points
        })
        .collect()
}

fn configurations() -> [Configuration; 3] {
    let rigid = include_str!("data/JasonRigidYeadonCFG.txt");
    [Configuration::zero(), Configuration::parse(rigid, "JasonRigidYeadonCFG.txt").unwrap(), crazy()]
}

#[test]
fn posed_bodies_match_their_point_clouds() {
    for cfg in configurations() {
        let human = Human::new(&jason(), &cfg, &Options::default()).unwrap();
        let clouds = posed_cloud(&human);
        for (id, points) in SegmentId::ALL.iter().zip(&clouds) {
            let (m, c, i) = differences(&human.segment(*id).global, &mass_properties(points));
            assert!(m < 1e-13 && c < 1e-13 && i < 1e-13, "{id:?}: {m:e} {c:e} {i:e}");
        }
        let all: Vec<_> = clouds.concat();
        let (m, c, i) = differences(human.mass_properties(), &mass_properties(&all));
        assert!(m < 1e-13 && c < 1e-13 && i < 1e-13, "{m:e} {c:e} {i:e}");
    }
}

#[test]
fn the_emulated_package_misses_the_point_clouds() {
    // The slips leave the solids' shapes and masses alone, so the cloud of an emulated body is the
    // exact body's; its own mass properties miss it by the mirrored cone centres, the x-moment term
    // and, once posed, the transposed rotation.
    for cfg in configurations() {
        let options = Options { emulation: Emulation::Yeadon11To201, ..Options::default() };
        let human = Human::new(&jason(), &cfg, &options).unwrap();
        let cloud = mass_properties(&posed_cloud(&human).concat());
        let exact = Human::new(&jason(), &cfg, &Options::default()).unwrap();
        let (m, c, i) = differences(exact.mass_properties(), &cloud);
        assert!(m < 1e-13 && c < 1e-13 && i < 1e-13, "{m:e} {c:e} {i:e}");
        let (m, _, i) = differences(human.mass_properties(), &cloud);
        let moved = (human.center_of_mass() - cloud.center).norm();
        assert!(m < 1e-13 && moved > 1e-3 && i > 1e-2, "{m:e} {moved:e} {i:e}");
    }
}

#[test]
fn the_rule_is_right() {
    // Gauss-Legendre with n points integrates x^k exactly for k < 2n.
    for n in [2, 4, 24] {
        for k in 0..2 * n {
            let got: f64 = gauss_legendre(n).iter().map(|(x, w)| w * x.powi(k as i32)).sum();
            let want = if k % 2 == 0 { 2.0 / (k as f64 + 1.0) } else { 0.0 };
            assert!(abs_diff_eq!(got, want, epsilon = 1e-14), "n {n}, x^{k}: {got} vs {want}");
        }
    }
}
