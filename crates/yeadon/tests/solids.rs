//! Each solid against closed forms (`quadrature.rs` integrates every solid over its volume).

use approx::{assert_abs_diff_eq, assert_relative_eq, relative_eq};
use std::f64::consts::PI;

use yeadon::solid::{Arithmetic, Solid};
use yeadon::Stadium;

const D: f64 = 1000.0;

fn solid(near: Stadium, far: Stadium, h: f64) -> Solid {
    Solid::stadium_solid("x", "test", near, far, h, D, Arithmetic::default())
}

/// Mass, mass centre (from the near face) and principal moments about the mass centre, within `rel`.
fn check(s: &Solid, mass: f64, center: f64, moments: [f64; 3], rel: f64) {
    let close = |a: f64, b: f64| relative_eq!(a, b, epsilon = rel * 1e-12, max_relative = rel);
    assert!(close(s.mass, mass), "mass {} vs {mass}", s.mass);
    assert!(close(s.center, center), "center {} vs {center}", s.center);
    for (k, (got, want)) in s.moments.iter().zip(moments).enumerate() {
        assert!(close(*got, want), "moment {k}: {got} vs {want}");
    }
}

#[test]
fn equal_stadia_make_a_prism() {
    let (t, r, h) = (0.06, 0.09, 0.2);
    let s = Stadium::new(t, r);
    // A 2t x 2r x h box and a cylinder of radius r (the two half discs joined).
    let (mb, mc) = (D * 4.0 * t * r * h, D * PI * r * r * h);
    let ix = mb * (4.0 * r * r + h * h) / 12.0 + mc * (3.0 * r * r + h * h) / 12.0;
    let iz = mb * (4.0 * t * t + 4.0 * r * r) / 12.0 + mc * (r * r / 2.0 + t * t + 8.0 * t * r / (3.0 * PI));
    let iy = iz - ix + (mb + mc) * h * h / 6.0;
    check(&solid(s, s, h), mb + mc, h / 2.0, [ix, iy, iz], 1e-13);
}

#[test]
fn circle_to_circle_is_a_truncated_cone() {
    let (r0, r1, h) = (0.06, 0.04, 0.3);
    let (a, b) = (Stadium::circle(2.0 * PI * r0), Stadium::circle(2.0 * PI * r1));
    let sum = r0 * r0 + r0 * r1 + r1 * r1;
    let mass = D * PI * h * sum / 3.0;
    let center = h * (r0 * r0 + 2.0 * r0 * r1 + 3.0 * r1 * r1) / (4.0 * sum);
    let axial = 3.0 * mass / 10.0 * (r0.powi(5) - r1.powi(5)) / (r0.powi(3) - r1.powi(3));
    // About the near face: discs of radius r(s) = r0 + (r1 - r0) s at z = h s, each pi r^4 / 4 about
    // a diameter and pi r^2 z^2 from the face's axis.
    let r4 = (r0.powi(4) + r0.powi(3) * r1 + r0 * r0 * r1 * r1 + r0 * r1.powi(3) + r1.powi(4)) / 5.0;
    let r2s2 = r0 * r0 / 30.0 + r0 * r1 / 10.0 + r1 * r1 / 5.0;
    let transverse = D * h * (PI / 4.0 * r4 + PI * h * h * r2s2) - mass * center * center;
    let cone = solid(a, b, h);
    check(&cone, mass, center, [transverse, transverse, axial], 1e-13);
    assert_eq!(cone.moments.x, cone.moments.y, "a cone is axisymmetric");
}

#[test]
fn a_cone_reversed_has_its_centre_at_the_mirror_image() {
    let (a, b, h) = (Stadium::circle(0.4), Stadium::circle(0.25), 0.3);
    let (forward, backward) = (solid(a, b, h), solid(b, a, h));
    assert_abs_diff_eq!(forward.center + backward.center, h, epsilon = 1e-15);
    assert!((forward.moments - backward.moments).norm() < 1e-15);
}

#[test]
fn a_thin_slice_obeys_the_perpendicular_axis_theorem() {
    let s = Stadium::new(0.08, 0.05);
    let thin = solid(s, s, 1e-6);
    let m = thin.moments;
    assert_relative_eq!(m.x + m.y, m.z, epsilon = 0.0, max_relative = 1e-9);
    // The published x-moment term (4 r t^3 / 3 for 4 t r^3 / 3) breaks it whenever t != r.
    let published = Solid::stadium_solid(
        "x",
        "",
        s,
        s,
        1e-6,
        D,
        Arithmetic { yeadon_x_moment: true, ..Default::default() },
    );
    let p = published.moments;
    let expected = D * 1e-6 * 4.0 / 3.0 * (0.05 * 0.08f64.powi(3) - 0.08 * 0.05f64.powi(3));
    assert_relative_eq!(p.x + p.y - p.z, expected, epsilon = 0.0, max_relative = 1e-6);
}

#[test]
fn semi_ellipsoid_against_its_formulas() {
    let (r, h) = (0.09, 0.11);
    let s = Solid::semi_ellipsoid("s7", "above ear", 2.0 * PI * r, h, D);
    let mass = D * 2.0 / 3.0 * PI * r * r * h;
    let axial = D * 4.0 / 15.0 * PI * r.powi(4) * h;
    let transverse = D * PI * (2.0 / 15.0 * r * r * h * (r * r + h * h) - 3.0 / 32.0 * r * r * h.powi(3));
    check(&s, mass, 3.0 * h / 8.0, [transverse, transverse, axial], 1e-14);
}

#[test]
fn front_to_back_stadia_swap_the_transverse_moments() {
    let (a, b) = (Stadium::new(0.02, 0.04), Stadium::circle(0.25));
    let (side, turned) = (solid(a, b, 0.05), solid(a.turned(), b, 0.05));
    assert_eq!((turned.moments.x, turned.moments.y), (side.moments.y, side.moments.x));
}
