//! Riders from body measurements in every analysis: `--params BICYCLE+RIDER` seats a Yeadon rider,
//! and each model takes the parts of the rider it models as its own bodies.

use approx::{abs_diff_eq, assert_abs_diff_eq};
use bicycle::modes::eigenvalues_at;
use bicycle::params::benchmark_to_moore;
use bicycle::rider::{seat, BicycleGeometry, Rider};
use bicycle::System;

fn slowest(mut e: Vec<kane_runtime::Complex<f64>>, n: usize) -> Vec<kane_runtime::Complex<f64>> {
    e.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    e.truncate(n);
    e.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    e
}

#[test]
fn a_seated_rider_is_lumped_into_the_whipple_rear_frame() {
    let system = System::new("whipple", "rigid+jason", &[]).unwrap();
    let seated =
        seat(&Rider::builtin("jason").unwrap(), &BicycleGeometry::builtin("rigid").unwrap()).unwrap();
    let expected = benchmark_to_moore(&seated.combined);
    for (v, &x) in system.info().parameters.iter().zip(system.p()) {
        assert_eq!(Some(x), expected.get(v.name), "{}", v.name);
    }
    assert_abs_diff_eq!(system.parameter("mc").unwrap(), 83.5 + 22.9, epsilon = 1e-12);
    // The bicycle alone is a set too, and the lateral-force point comes with the Rigid bicycle.
    let bare = System::new("whipple", "rigid", &[]).unwrap();
    assert_eq!(bare.parameter("mc"), Some(22.9));
    // moore2012_parameter_sets.json's lateral_force_points.recomputed_RigidJason_moore came from
    // the shipped RigidBenchmark.txt (12 digits), which the TOML bicycle holds; the built-in Rigid,
    // computed from the raw file, is within 4e-12 of it (d4 within 2e-14).
    let toml = concat!(env!("CARGO_MANIFEST_DIR"), "/../crates/bicycle/tests/data/bicycles/rigid.toml");
    let lateral = System::new("lateral", &format!("{toml}+jason"), &[]).unwrap();
    assert_abs_diff_eq!(lateral.parameter("d4").unwrap(), 0.37909067323015344, epsilon = 1e-14);
    let builtin = System::new("lateral", "rigid+jason", &[]).unwrap();
    assert_abs_diff_eq!(builtin.parameter("d4").unwrap(), 0.37909067323015344, epsilon = 1e-13);
}

#[test]
fn a_leaning_rider_is_the_seated_riders_upper_body_and_a_stiff_hinge_welds_it_back() {
    // The child on the GyroBike, leaning: with a stiff lean joint its eigenvalues converge to those
    // of the Whipple model with the whole child lumped into the rear frame.
    let rigid = System::new("whipple", "gyro+child", &[]).unwrap();
    let stiff = [("k9".to_string(), 1e7), ("c9".to_string(), 0.0)];
    let lean = System::new("lean", "gyro+child", &stiff).unwrap();
    let mass = lean.parameter("mc").unwrap() + lean.parameter("mg").unwrap();
    assert!(
        abs_diff_eq!(mass, rigid.parameter("mc").unwrap(), epsilon = 1e-12),
        "the rider is split, not lost"
    );
    // Torso, head and arms: 44% of the child (Jason's are 58% of him).
    assert!(
        (0.4..0.5).contains(&(lean.parameter("mg").unwrap() / 18.96)),
        "{}",
        lean.parameter("mg").unwrap()
    );
    for v in [1.0, 3.0, 6.0] {
        let (l, w) =
            (slowest(eigenvalues_at(&lean, v).unwrap(), 4), slowest(eigenvalues_at(&rigid, v).unwrap(), 4));
        for (a, b) in l.iter().zip(&w) {
            assert!((a - b).norm() < 1e-4 * b.norm().max(1.0), "at {v} m/s: leaning {a}, rigid {b}");
        }
    }
}

#[test]
fn a_gyrobike_with_a_leaning_child_is_assembled_from_its_parts() {
    // The combination: bicycle and rider from measurements, the flywheel from the GyroBike.
    let set = [("k9".to_string(), 128.0), ("c9".to_string(), 50.0)];
    let s = System::new("gyro+lean", "gyro+child+gyrobike-flywheel", &set).unwrap();
    assert_eq!(s.parameter("mg_gyro"), Some(3.0390688));
    assert_eq!(s.parameter("mg_lean"), System::new("lean", "gyro+child", &[]).unwrap().parameter("mg"));
    assert_eq!(eigenvalues_at(&s, 2.0).unwrap().len(), 6);
}

#[test]
fn models_that_do_not_take_a_rider_say_so() {
    let err = System::new("flexible_rider", "rigid+jason", &[]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "a seated rider does not give the `flexible_rider` component's parameters: its lower and upper \
         bodies are de Lorenzo's (a seat spring, a lumbar joint with lean and twist), which do not map onto \
         Yeadon's segments without joint stiffnesses and damping that Yeadon measurements do not give (give \
         a parameter set for it instead)"
    );
    let err = System::new("whipple", "jason", &[]).unwrap_err();
    assert!(err.to_string().starts_with("rider `jason` needs a bicycle to sit on"), "{err}");
}
