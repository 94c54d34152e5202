//! The chapter's leaning-rider findings (Moore 2012, "Leaning rider extension"), from the `lean`
//! model with the Browser bicycle and rider Jason (BicycleParameters@e061bc9).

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
