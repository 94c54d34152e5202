//! Combinations of the chapter's extensions reduce to their parts (issue: composable extensions), and
//! their parameter sets are assembled from the parts' sets.

use approx::{abs_diff_eq, assert_abs_diff_eq};
use bicycle::linear::linearize_reduced;
use bicycle::modes::eigenvalues_at;
use bicycle::System;
use kane_runtime::DMatrix;

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

fn set(pairs: &[(&str, f64)]) -> Vec<(String, f64)> {
    pairs.iter().map(|&(n, x)| (n.to_string(), x)).collect()
}

/// A flywheel with no mass and a spin inertia at round-off level (a zero one would leave its spin
/// undetermined), named as the model `model` names the flywheel's parameters.
fn massless_flywheel(suffix: &str) -> Vec<(String, f64)> {
    ["mg", "ig11", "ig22"].iter().zip([0.0, 5e-15, 1e-14]).map(|(n, x)| (format!("{n}{suffix}"), x)).collect()
}

/// The columns of `b` for the inputs `names`, in that order.
fn columns(lin: &kane_runtime::LinearSystem, names: &[&str]) -> DMatrix<f64> {
    let index: Vec<usize> = names
        .iter()
        .map(|n| lin.inputs.iter().position(|i| i == n).unwrap_or_else(|| panic!("no input {n}")))
        .collect();
    lin.b.select_columns(&index)
}

#[test]
fn parameter_names_are_the_chapters_unless_two_components_share_one() {
    let s = System::new("gyro+lean", "browser-jason-lean+gyrobike-flywheel", &[]).unwrap();
    let info = s.info();
    let names: Vec<&str> = info.parameters.iter().skip(26).map(|v| v.name).collect();
    assert_eq!(
        names,
        [
            "mg_gyro",
            "ig11_gyro",
            "ig22_gyro",
            "d4",
            "l5",
            "l6",
            "lam",
            "mg_lean",
            "ig11_lean",
            "ig22_lean",
            "ig33",
            "ig31",
            "k9",
            "c9"
        ]
    );
    let locals: Vec<&str> = info.parameters.iter().skip(26).map(|v| v.local).collect();
    assert_eq!(locals[..3], ["mg", "ig11", "ig22"]);
    // Coordinates and inputs are numbered in the order the components are added.
    assert_eq!(info.coordinates[8].name, "q9");
    assert_eq!(info.coordinates[9].name, "q10");
    assert_eq!(info.inputs.iter().map(|v| v.name).collect::<Vec<_>>(), ["T4", "T6", "T7", "T9", "T10"]);
    // The parts' sets fill the combination: the flywheel from the GyroBike, the rider from the Browser.
    assert_eq!(s.parameter("mg_gyro"), Some(3.0390688));
    assert_eq!(s.parameter("mg_lean"), Some(48.816));
    assert_eq!(s.parameter("rr"), Some(0.340958858855));

    let lateral_lean = System::new("lateral+lean", "browser-jason-lean+lateral-1m", &[]).unwrap();
    let names: Vec<&str> = lateral_lean.info().parameters.iter().map(|v| v.name).collect();
    assert!(names.contains(&"d4_lateral") && names.contains(&"d4_lean") && !names.contains(&"d4"));
}

#[test]
fn gyro_and_lean_with_a_massless_flywheel_is_the_leaning_rider() {
    let lean = System::new("lean", "browser-jason-lean", &[]).unwrap();
    let both = System::new("gyro+lean", "browser-jason-lean+gyrobike-flywheel", &massless_flywheel("_gyro"))
        .unwrap();
    for v in [0.5, 2.0, 5.0, 8.0] {
        let (a, b) = (eigenvalues_at(&lean, v).unwrap(), eigenvalues_at(&both, v).unwrap());
        assert_eq!(a.len(), b.len(), "at {v} m/s");
        let scale = a.iter().fold(1.0f64, |m, z| m.max(z.norm()));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).norm() <= 1e-12 * scale, "at {v} m/s: lean {x}, gyro+lean {y}");
        }
    }
}

#[test]
fn lateral_and_gyro_has_the_flywheel_dynamics_and_the_lateral_input() {
    let params = "rigid-jason+gyrobike-flywheel";
    let gyro = System::new("gyro", params, &[]).unwrap();
    let both = System::new("lateral+gyro", params, &[]).unwrap();
    let lateral = System::new("lateral", "rigid-jason", &[]).unwrap();
    let light = System::new("lateral+gyro", params, &massless_flywheel("")).unwrap();
    for v in [0.5, 3.0, 7.0] {
        let (g, gl) = (linearize_reduced(&gyro, v).unwrap(), linearize_reduced(&both, v).unwrap());
        assert_eq!(g.states, gl.states);
        // The same states, so the same shape (approx compares matrices entry by entry only).
        assert!(abs_diff_eq!(g.a, gl.a, epsilon = 1e-12 * max_abs(&g.a)), "A differs from gyro's at {v} m/s");
        let (l, ll) = (linearize_reduced(&lateral, v).unwrap(), linearize_reduced(&light, v).unwrap());
        assert_eq!(l.states, ll.states);
        let inputs = ["T4", "T7", "Fcl"];
        let (bl, bll) = (columns(&l, &inputs), columns(&ll, &inputs));
        assert!(abs_diff_eq!(bl, bll, epsilon = 1e-12 * max_abs(&bl)), "B differs from lateral's at {v} m/s");
    }
}

#[test]
fn lateral_and_lean_has_the_lean_dynamics_and_a_force_one_metre_up_is_a_roll_torque() {
    let lean = System::new("lean", "browser-jason-lean", &set(&[("k9", 128.0), ("c9", 50.0)])).unwrap();
    let both =
        System::new("lateral+lean", "browser-jason-lean+lateral-1m", &set(&[("k9", 128.0), ("c9", 50.0)]))
            .unwrap();
    for v in [0.5, 3.0, 6.0] {
        let (l, b) = (linearize_reduced(&lean, v).unwrap(), linearize_reduced(&both, v).unwrap());
        assert_eq!(l.states, b.states);
        assert!(abs_diff_eq!(l.a, b.a, epsilon = 1e-12 * max_abs(&l.a)), "A differs from lean's at {v} m/s");
        let inputs = ["T4", "T7", "T9"];
        let (bl, bb) = (columns(&l, &inputs), columns(&b, &inputs));
        assert!(abs_diff_eq!(bl, bb, epsilon = 1e-12 * max_abs(&bl)), "B differs from lean's at {v} m/s");
        // lateral-1m is given in the benchmark frame; its d4, d5 follow from this bicycle.
        let (t4, fcl) = (columns(&b, &["T4"]), columns(&b, &["Fcl"]));
        assert!(abs_diff_eq!(t4, fcl, epsilon = 1e-12 * max_abs(&t4)), "Fcl is not a roll torque at {v} m/s");
    }
}

#[test]
fn the_leaning_riders_lam_is_the_nominal_pitch() {
    // Left out, it is computed and agrees with the dict's published value; given, it must agree.
    let published = 0.399680398707;
    let derived = System::new("lean", "browser-jason-lean", &[]).unwrap();
    assert!(!bicycle::params::ParameterSet::load("browser-jason-lean").unwrap().contains("lean.lam"));
    let lam = derived.parameter("lam").unwrap();
    assert_abs_diff_eq!(lam, published, epsilon = 1e-11);
    let given = System::new("lean", "browser-jason-lean", &set_lam(published)).unwrap();
    assert_eq!(given.parameter("lam"), Some(published));
    let err = System::new("lean", "browser-jason-lean", &set_lam(0.3)).unwrap_err();
    assert!(err.to_string().starts_with("parameter `lam` = 0.3 should be 0.3996803987"), "{err}");
    // It follows the bicycle: a sweep of the front wheel radius re-derives it at every step.
    let bigger = derived.with_parameter("rf", 0.36).unwrap();
    assert!(bigger.parameter("lam").unwrap() > lam + 1e-3);
}

fn set_lam(x: f64) -> Vec<(String, f64)> {
    set(&[("lam", x)])
}
