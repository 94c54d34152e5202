//! Reductions of the chapter's extensions to the Whipple bicycle (DESIGN section 7, rung 4).

use bicycle::linear::linearize_reduced;
use bicycle::System;
use kane_runtime::DMatrix;

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// The lateral-force point 1 m straight above the rear contact in the nominal configuration, in
/// Moore's form (the benchmark -> Moore formulas with xcl = 0, zcl = -1).
fn one_metre_above_rear_contact() -> Vec<(String, f64)> {
    let (rr, lam) = (0.3, std::f64::consts::PI / 10.0);
    vec![("d4".into(), (1.0 - rr) * lam.sin()), ("d5".into(), -(1.0 - rr) * lam.cos())]
}

#[test]
fn lateral_force_model_without_the_force_is_the_whipple_model() {
    let whipple = System::new("whipple", "benchmark", &[]).unwrap();
    let lateral = System::new("lateral", "benchmark", &one_metre_above_rear_contact()).unwrap();
    for v in [0.5, 3.0, 6.0] {
        let (w, l) =
            (linearize_reduced(&whipple, v, &[]).unwrap(), linearize_reduced(&lateral, v, &[]).unwrap());
        assert_eq!(l.states, w.states);
        assert!(max_abs(&(&l.a - &w.a)) <= 1e-12 * max_abs(&w.a), "A differs at {v} m/s");
    }
}

#[test]
fn lateral_force_one_metre_above_the_rear_contact_is_a_roll_torque() {
    let lateral = System::new("lateral", "benchmark", &one_metre_above_rear_contact()).unwrap();
    for v in [0.5, 3.0, 6.0] {
        let l = linearize_reduced(&lateral, v, &[]).unwrap();
        assert_eq!(l.inputs, ["T4", "T7", "Fcl"]);
        let (t4, fcl) = (l.b.column(0), l.b.column(2));
        let diff = (t4 - fcl).abs().max();
        assert!(diff <= 1e-12 * t4.abs().max(), "at {v} m/s the Fcl column {fcl} differs from T4's {t4}");
    }
}

#[test]
fn lateral_force_at_the_seat_also_steers() {
    // Rider Jason's lateral-force point (Moore 2012): below 1 m and ahead of the rear contact, so a
    // unit force is less than a unit roll torque and its steer effect differs from the roll torque's.
    let lateral = System::new("lateral", "rigid-jason", &[]).unwrap();
    let l = linearize_reduced(&lateral, 7.0, &[]).unwrap();
    let (u4, u7) =
        (l.states.iter().position(|s| s == "u4").unwrap(), l.states.iter().position(|s| s == "u7").unwrap());
    let (t4, fcl) = (l.b.column(0), l.b.column(2));
    assert!(fcl[u4].abs() < t4[u4].abs(), "a force below 1 m rolls less than a unit roll torque");
    let ratio = |c: &nalgebra::DVectorView<f64>| c[u7] / c[u4];
    assert!(
        (ratio(&fcl.as_view()) - ratio(&t4.as_view())).abs() > 1e-3,
        "the steer share differs from a roll torque's"
    );
}

#[test]
fn flywheel_turning_with_the_front_wheel_is_extra_front_wheel_inertia() {
    // With the flywheel not spinning relative to the front wheel (u9 = 0), the GyroBike's lateral
    // dynamics are the Whipple model's with the flywheel's mass and inertia added to the front wheel.
    let (mg, ig11, ig22) = (1.3, 0.05, 0.09);
    let set = |pairs: &[(&str, f64)]| pairs.iter().map(|&(n, x)| (n.to_string(), x)).collect::<Vec<_>>();
    let gyro = System::new("gyro", "benchmark", &set(&[("mg", mg), ("ig11", ig11), ("ig22", ig22)])).unwrap();
    let heavier = set(&[("mf", 3.0 + mg), ("if11", 0.1405 + ig11), ("if22", 0.28 + ig22)]);
    let whipple = System::new("whipple", "benchmark", &heavier).unwrap();
    for v in [0.5, 3.0, 6.0] {
        let (g, w) =
            (linearize_reduced(&gyro, v, &[]).unwrap(), linearize_reduced(&whipple, v, &[]).unwrap());
        assert_eq!(g.states, w.states, "the flywheel angle and rate decouple");
        assert!(max_abs(&(&g.a - &w.a)) <= 1e-12 * max_abs(&w.a), "A differs at {v} m/s");
        assert!(max_abs(&(g.b.columns(0, 2) - &w.b)) <= 1e-12 * max_abs(&w.b), "B differs at {v} m/s");
    }
}
