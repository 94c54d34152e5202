//! Each solid against closed forms and an independent slice-by-slice integration.

use std::f64::consts::PI;

use yeadon::solid::{Arithmetic, Solid};
use yeadon::Stadium;

const D: f64 = 1000.0;

fn solid(near: Stadium, far: Stadium, h: f64) -> Solid {
    Solid::stadium_solid("x", "test", near, far, h, D, Arithmetic::default())
}

/// Mass, mass centre (from the near face) and principal moments about the mass centre, within `rel`.
fn check(s: &Solid, mass: f64, center: f64, moments: [f64; 3], rel: f64) {
    let close = |a: f64, b: f64| (a - b).abs() <= rel * b.abs().max(1e-12);
    assert!(close(s.mass, mass), "mass {} vs {mass}", s.mass);
    assert!(close(s.center, center), "center {} vs {center}", s.center);
    for (k, (got, want)) in s.moments.iter().zip(moments).enumerate() {
        assert!(close(*got, want), "moment {k}: {got} vs {want}");
    }
}

/// Mass, centre and moments by Simpson's rule over slices, each slice a stadium of linearly varying
/// radius and thickness with its own area and second moments (rectangle plus two half discs).
fn slices(near: Stadium, far: Stadium, h: f64) -> (f64, f64, [f64; 3]) {
    let n = 2000;
    let (mut m, mut mz, mut mzz, mut jx, mut jy, mut jz) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..=n {
        let s = i as f64 / n as f64;
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        } * h
            / (3.0 * n as f64);
        let r = near.radius + (far.radius - near.radius) * s;
        let t = near.thickness + (far.thickness - near.thickness) * s;
        let z = h * s;
        let rect = 4.0 * r * t;
        let disc = PI * r * r;
        let area = rect + disc;
        // Rectangle 2t x 2r; two half discs whose centroids are 4r/(3 pi) beyond x = +-t.
        let y2 = rect * r * r / 3.0 + disc * r * r / 4.0;
        let d = 4.0 * r / (3.0 * PI);
        let half_disc_x2 = disc * (r * r / 4.0 - d * d) + disc * (t + d) * (t + d);
        let x2 = rect * t * t / 3.0 + half_disc_x2;
        m += w * D * area;
        mz += w * D * area * z;
        mzz += w * D * area * z * z;
        jx += w * D * y2;
        jy += w * D * x2;
        jz += w * D * (x2 + y2);
    }
    let c = mz / m;
    let zz = mzz - m * c * c;
    (m, c, [jx + zz, jy + zz, jz])
}

fn check_against_slices(near: Stadium, far: Stadium, h: f64) {
    let (m, c, moments) = slices(near, far, h);
    check(&solid(near, far, h), m, c, moments, 1e-10);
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
    let (_, _, [ix, iy, _]) = slices(a, b, h);
    check(&solid(a, b, h), mass, center, [ix, iy, axial], 1e-10);
    assert!((ix - iy).abs() < 1e-15, "a cone is axisymmetric");
}

#[test]
fn a_cone_reversed_has_its_centre_at_the_mirror_image() {
    let (a, b, h) = (Stadium::circle(0.4), Stadium::circle(0.25), 0.3);
    let (forward, backward) = (solid(a, b, h), solid(b, a, h));
    assert!((forward.center + backward.center - h).abs() < 1e-15);
    assert!((forward.moments - backward.moments).norm() < 1e-15);
}

#[test]
fn general_stadium_solids_match_slice_integration() {
    check_against_slices(Stadium::new(0.065, 0.097), Stadium::new(0.05, 0.094), 0.049);
    check_against_slices(Stadium::new(0.0, 0.03), Stadium::new(0.02, 0.025), 0.1);
    check_against_slices(Stadium::new(0.03, 0.02), Stadium::circle(0.15), 0.05);
}

#[test]
fn a_thin_slice_obeys_the_perpendicular_axis_theorem() {
    let s = Stadium::new(0.08, 0.05);
    let thin = solid(s, s, 1e-6);
    let m = thin.moments;
    assert!((m.x + m.y - m.z).abs() < 1e-9 * m.z, "{m:?}");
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
    assert!((p.x + p.y - p.z - expected).abs() < 1e-6 * expected, "{p:?}");
}

#[test]
fn semi_ellipsoid_against_its_formulas_and_slices() {
    let (r, h) = (0.09, 0.11);
    let s = Solid::semi_ellipsoid("s7", "above ear", 2.0 * PI * r, h, D);
    let mass = D * 2.0 / 3.0 * PI * r * r * h;
    let axial = D * 4.0 / 15.0 * PI * r.powi(4) * h;
    let transverse = D * PI * (2.0 / 15.0 * r * r * h * (r * r + h * h) - 3.0 / 32.0 * r * r * h.powi(3));
    check(&s, mass, 3.0 * h / 8.0, [transverse, transverse, axial], 1e-14);
    // Discs of radius r sqrt(1 - z^2/h^2), by Simpson's rule.
    let n = 4000;
    let (mut m, mut mz, mut mzz, mut j) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..=n {
        let z = h * i as f64 / n as f64;
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        } * h
            / (3.0 * n as f64);
        let rr = r * r * (1.0 - z * z / (h * h));
        m += w * D * PI * rr;
        mz += w * D * PI * rr * z;
        mzz += w * D * PI * rr * z * z;
        j += w * D * PI * rr * rr / 4.0;
    }
    let c = mz / m;
    check(&s, m, c, [j + mzz - m * c * c, j + mzz - m * c * c, 2.0 * j], 1e-9);
}

#[test]
fn front_to_back_stadia_swap_the_transverse_moments() {
    let (a, b) = (Stadium::new(0.02, 0.04), Stadium::circle(0.25));
    let (side, turned) = (solid(a, b, 0.05), solid(a.turned(), b, 0.05));
    assert_eq!((turned.moments.x, turned.moments.y), (side.moments.y, side.moments.x));
}
