//! `sensitivity` (issue 26, item 2) against what dimensional analysis makes exact: a critical speed
//! of the Whipple bicycle is `sqrt(g L)` times a function of dimensionless groups, so its
//! elasticities satisfy Euler's theorem for homogeneous functions.

use bicycle::commands::sensitivity;
use bicycle::System;

/// The same in benchmark form: the conversion's Jacobian is exact, so the relations hold there too
/// (the steer axis tilt, an angle, has no dimension), and the trail's derivative is the one a
/// central difference of the benchmark set gives.
#[test]
fn benchmark_form_obeys_dimensional_analysis() {
    let system = System::new("whipple", "benchmark", &[]).unwrap();
    let report = sensitivity(&system, None, 10.0, true).unwrap();
    assert!(report.parameters.iter().any(|p| p.name == "lam") && report.parameters.len() == 26);
    for (j, q) in report.quantities.iter().enumerate() {
        let sum = |unit: &str| {
            report.parameters.iter().filter(|p| p.unit == unit).map(|p| p.elasticity[j].unwrap()).sum::<f64>()
        };
        let (lengths, inertias, masses) = (sum("m"), sum("kg m^2"), sum("kg"));
        assert!((lengths + 2.0 * inertias - 0.5).abs() < 1e-9, "{}: {lengths} + 2 {inertias}", q.name);
        assert!((masses + inertias).abs() < 1e-9, "{}: {masses} + {inertias}", q.name);
    }
    let c = report.parameters.iter().find(|p| p.name == "c").unwrap();
    let weave = |x: f64| {
        let s = system.with_values(&[("c".into(), x)]).unwrap();
        bicycle::modes::critical_speeds(&s, 10.0).unwrap().weave.unwrap()
    };
    let h = 1e-6;
    let difference = (weave(0.08 + h) - weave(0.08 - h)) / (2.0 * h);
    assert!(
        (c.derivative[0] - difference).abs() < 1e-6 * difference.abs(),
        "{} vs {difference}",
        c.derivative[0]
    );
}

/// The elasticity of every critical speed is 1/2 for gravity; scaling every length by `s` and
/// every moment of inertia by `s^2` scales the speeds by `sqrt(s)` (lengths' elasticities plus
/// twice the inertias' sum to 1/2), and scaling every mass and inertia together changes nothing
/// (their elasticities sum to zero). Each to 1e-9, on the benchmark bicycle and the measured Rigid.
#[test]
fn elasticities_obey_dimensional_analysis() {
    for set in ["benchmark", "rigid"] {
        let system = System::new("whipple", set, &[]).unwrap();
        let report = sensitivity(&system, None, 10.0, false).unwrap();
        assert_eq!(report.quantities.len(), 3, "{set}: weave, capsize and bifurcation speeds");
        for (j, q) in report.quantities.iter().enumerate() {
            let sum = |unit: &str| {
                report
                    .parameters
                    .iter()
                    .filter(|p| p.unit == unit)
                    .map(|p| p.elasticity[j].unwrap())
                    .sum::<f64>()
            };
            let (lengths, inertias, masses, gravity) = (sum("m"), sum("kg m^2"), sum("kg"), sum("m/s^2"));
            assert!((gravity - 0.5).abs() < 1e-9, "{set} {}: gravity {gravity}", q.name);
            assert!(
                (lengths + 2.0 * inertias - 0.5).abs() < 1e-9,
                "{set} {}: {lengths} + 2 {inertias}",
                q.name
            );
            assert!((masses + inertias).abs() < 1e-9, "{set} {}: {masses} + {inertias}", q.name);
        }
        // Ranked: no parameter has a larger elasticity than one above it.
        let largest: Vec<f64> = report
            .parameters
            .iter()
            .map(|p| p.elasticity.iter().flatten().fold(0.0f64, |m, e| m.max(e.abs())))
            .collect();
        assert!(largest.windows(2).all(|w| w[0] >= w[1]), "{set}: not ranked");
    }
}

/// At a speed, each eigenvalue's sensitivities: the weave pair's real part at 5 m/s moves with the
/// trail as a difference of the model's own eigenvalues says (derivatives are exact; this checks
/// the naming and the plumbing).
#[test]
fn eigenvalue_sensitivities_at_a_speed_match_differences() {
    let system = System::new("whipple", "benchmark", &[]).unwrap();
    let report = sensitivity(&system, Some(5.0), 10.0, false).unwrap();
    let j = report.quantities.iter().position(|q| q.name.starts_with("re weave")).expect("the weave");
    let rf = report.parameters.iter().find(|p| p.name == "rf").unwrap();
    let re_weave = |x: f64| {
        let s = system.with_parameters(&[("rf".into(), x)]).unwrap();
        let e = bicycle::modes::eigenvalues_at(&s, 5.0).unwrap();
        e.iter().filter(|z| z.im != 0.0).map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
    };
    let h = 1e-5;
    let difference = (re_weave(0.35 + h) - re_weave(0.35 - h)) / (2.0 * h);
    assert!(
        (rf.derivative[j] - difference).abs() < 1e-6 * difference.abs(),
        "{} vs {difference}",
        rf.derivative[j]
    );
}
