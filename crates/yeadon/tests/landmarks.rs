//! Joint centres and measured levels: where callers find shoulders, elbows, hands, hips, knees and
//! feet.

use approx::assert_abs_diff_eq;
use nalgebra::Vector3;
use yeadon::{Configuration, Human, Landmark, Measurements, Options, SegmentId, Side};

fn male1(cfg: &Configuration) -> Human {
    let m = Measurements::parse(include_str!("data/male1.txt"), "male1.txt").unwrap();
    Human::new(&m, cfg, &Options::default()).unwrap()
}

/// `landmark` of the zero-configuration male1 is at `expected` (m), within 1e-12.
fn check(landmark: Landmark, expected: [f64; 3]) {
    let p = male1(&Configuration::zero()).landmark(landmark);
    assert!((p - Vector3::from(expected)).norm() < 1e-12, "{landmark:?}: {p:?} vs {expected:?}");
}

/// The mean of a male1 left and right measurement, cm to m.
fn avg(left: f64, right: f64) -> f64 {
    0.005 * (left + right)
}

#[test]
fn the_package_segment_positions() {
    // yeadon/tests/test_human.py test_segment_pos.
    let h = male1(&Configuration::zero());
    assert_abs_diff_eq!(h.segment(SegmentId::A1).origin.z, 0.472, epsilon = 1e-12);
    assert_abs_diff_eq!(h.segment(SegmentId::A2).origin.z, 0.2085, epsilon = 1e-12);
    assert_abs_diff_eq!(h.segment(SegmentId::J2).origin.z, -0.424, epsilon = 1e-12);
    assert_abs_diff_eq!(h.landmark(Landmark::ToeNails(Side::Left)).z, -1.02, epsilon = 1e-12);
}

#[test]
fn arm_levels() {
    let x = 0.303 / 2.0;
    let shoulder = 0.472;
    let elbow = shoulder - avg(26.1, 26.6);
    let wrist = shoulder - avg(50.8, 51.9);
    check(Landmark::Shoulder(Side::Left), [x, 0.0, shoulder]);
    check(Landmark::Shoulder(Side::Right), [-x, 0.0, shoulder]);
    check(Landmark::Elbow(Side::Right), [-x, 0.0, elbow]);
    check(Landmark::Wrist(Side::Left), [x, 0.0, wrist]);
    check(Landmark::ThumbBase(Side::Left), [x, 0.0, wrist - avg(3.0, 1.5)]);
    check(Landmark::Knuckles(Side::Left), [x, 0.0, wrist - avg(8.8, 7.2)]);
    check(Landmark::Fingernails(Side::Right), [-x, 0.0, wrist - avg(17.7, 16.6)]);
}

#[test]
fn leg_levels() {
    let (p, w) = (0.869, 0.324);
    let (t, r) = (
        (std::f64::consts::PI * w - p) / (2.0 * std::f64::consts::PI - 4.0),
        (p - 2.0 * w) / (2.0 * std::f64::consts::PI - 4.0),
    );
    let x = (t + r) / 2.0;
    let ankle = -avg(81.6, 80.6);
    check(Landmark::Hip(Side::Left), [x, 0.0, 0.0]);
    check(Landmark::Knee(Side::Right), [-x, 0.0, -avg(42.6, 42.2)]);
    check(Landmark::Ankle(Side::Left), [x, 0.0, ankle]);
    check(Landmark::Heel(Side::Left), [x, 0.0, ankle - avg(2.5, 2.5)]);
    check(Landmark::Arch(Side::Left), [x, 0.0, ankle - 0.5 * (avg(2.5, 2.5) + avg(14.9, 14.5))]);
    check(Landmark::Ball(Side::Right), [-x, 0.0, ankle - avg(14.9, 14.5)]);
}

#[test]
fn landmarks_follow_the_joints() {
    let mut cfg = Configuration::zero();
    cfg.set("somersault", 0.3).unwrap();
    cfg.set("PJ1extension", -1.5).unwrap();
    cfg.set("J1J2flexion", 1.4).unwrap();
    cfg.set("CB1extension", -0.7).unwrap();
    cfg.set("B1B2extension", -1.0).unwrap();
    let h = male1(&cfg);
    for (near, far, segment) in [
        (Landmark::Hip(Side::Left), Landmark::Knee(Side::Left), SegmentId::J1),
        (Landmark::Shoulder(Side::Right), Landmark::Elbow(Side::Right), SegmentId::B1),
        (Landmark::Elbow(Side::Right), Landmark::Knuckles(Side::Right), SegmentId::B2),
    ] {
        let s = h.segment(segment);
        let (a, b) = (h.landmark(near), h.landmark(far));
        assert!((a - s.origin).norm() < 1e-15);
        assert!(((b - a).normalize() - s.axis()).norm() < 1e-14);
    }
    let upper = h.segment(SegmentId::B1);
    assert_abs_diff_eq!(upper.length, avg(26.1, 26.6), epsilon = 1e-15);
    assert!(
        (h.landmark(Landmark::Elbow(Side::Right)) - (upper.origin + upper.axis() * upper.length)).norm()
            < 1e-15
    );
}
