//! The chapter's leaning-rider findings (Moore 2012, "Leaning rider extension"), from the `lean`
//! model with the Browser bicycle and rider Jason (BicycleParameters@e061bc9).

use approx::assert_relative_eq;
use bicycle::modes::{critical_speeds, eigenvalues_at};
use bicycle::System;

fn largest_real_part(system: &System, v: f64) -> f64 {
    eigenvalues_at(system, v).unwrap().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn without_passive_stiffness_a_fast_rider_mode_doubles_in_a_tenth_of_a_second_at_every_speed() {
    // "Notice that the largest eigenvalue is much larger than those reported in Schwab and Peterson
    // with a time to double of about a tenth of a second"; "a very fast, unstable eigenmode which is
    // constant with respect to speed".
    let lean = System::new("lean", "browser-jason-lean", &[]).unwrap();
    let rates: Vec<f64> = [0.0, 2.5, 5.0, 7.5, 10.0].iter().map(|&v| largest_real_part(&lean, v)).collect();
    for (&v, &rate) in [0.0, 2.5, 5.0, 7.5, 10.0].iter().zip(&rates) {
        let doubling = std::f64::consts::LN_2 / rate;
        assert!((0.07..0.14).contains(&doubling), "time to double {doubling} s at {v} m/s");
    }
    let (lo, hi) = rates.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
    assert!(hi - lo < 0.1 * hi, "the rider mode's growth rate varies from {lo} to {hi} across speed");
}

#[test]
fn de_lorenzos_passive_lean_stiffness_and_damping_restore_a_stable_speed_range() {
    // "The parameters used are taken from [DLH96], ... k9 = 128 N-m/rad and c9 = 50 N-m/rad/s", with
    // which "the stable speed range observed in the Whipple model is restored" (Figure 4.16).
    let set = [("k9".to_string(), 128.0), ("c9".to_string(), 50.0)];
    let lean = System::new("lean", "browser-jason-lean", &set).unwrap();
    let c = critical_speeds(&lean, 10.0).unwrap();
    let (weave, capsize) = (c.weave.expect("a weave speed"), c.capsize.expect("a capsize speed"));
    assert!(weave < capsize, "stable between {weave} and {capsize} m/s");
    let middle = 0.5 * (weave + capsize);
    assert!(largest_real_part(&lean, middle) < 0.0, "every mode is stable at {middle} m/s");
    // Without the passive joint there is no stable speed at all.
    let free = System::new("lean", "browser-jason-lean", &[]).unwrap();
    assert!(largest_real_part(&free, middle) > 1.0);
}

#[test]
fn the_manual_controller_cannot_stabilize_the_free_leaning_rider_but_does_with_de_lorenzos_hip() {
    // The chapter: "We found that root difficult to stabilize when employing a manual control model
    // based on the one presented in Chapter Control" (Hess, Moore and Hubbard's, published gain
    // rules). The answer, from the rules on this model: with k9 = c9 = 0 they find gains at every
    // speed from 2.75 to 10 m/s (none at 2.25-2.5 m/s, where the roll-rate loop reaches no 10 dB
    // peak), but the closed loop keeps the rider's lean root, moved only from 7.30 to 7.01 1/s at
    // 5 m/s; with k9 = 128 N m/rad, c9 = 50 N m s/rad the closed loop is stable from 2.25 m/s on,
    // and the handling quality metric falls with speed (5.30 at 5 m/s).
    use bicycle::control::design::{design, Options};
    use bicycle::control::Failure;
    let free = System::new("lean", "browser-jason-lean", &[]).unwrap();
    let hip =
        System::new("lean", "browser-jason-lean", &[("k9".into(), 128.0), ("c9".into(), 50.0)]).unwrap();
    let mut previous_hqm = f64::INFINITY;
    for k in 0..=32 {
        let v = 2.0 + 0.25 * f64::from(k);
        match design(&free, v, &Options::default()).unwrap() {
            Err(Failure::Unstable { eigenvalue, .. }) => {
                assert!(v >= 2.75 || v == 2.0, "{v} m/s");
                assert!(eigenvalue.im == 0.0 && (6.7..7.2).contains(&eigenvalue.re), "{v} m/s: {eigenvalue}");
                if v == 5.0 {
                    assert_relative_eq!(eigenvalue.re, 7.010775, max_relative = 1e-6);
                }
            }
            Err(Failure::NoGain { .. }) => assert!(v == 2.25 || v == 2.5, "{v} m/s"),
            other => panic!("{v} m/s: the free leaning rider is not unstable under control: {other:?}"),
        }
        match design(&hip, v, &Options::default()).unwrap() {
            Ok(d) => {
                assert!(v >= 2.25, "{v} m/s");
                assert!(d.hqm_peak.0 < previous_hqm, "{v} m/s: the metric does not fall with speed");
                previous_hqm = d.hqm_peak.0;
                if v == 5.0 {
                    assert_relative_eq!(d.hqm_peak.0, 5.302230546, max_relative = 1e-8);
                }
            }
            Err(f) => assert!(v < 2.25, "{v} m/s: {f}"),
        }
    }
}
