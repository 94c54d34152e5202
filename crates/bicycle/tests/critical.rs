//! The critical speeds solved on the characteristic polynomial (`modes::critical_speeds` for a
//! four-state model) against the scan of eigenvalues (`modes::critical_speeds_scanned`): the same
//! crossings, at the same speeds, for every shipped Whipple bicycle with and without a rider.

use bicycle::modes::{critical_speeds, critical_speeds_scanned};
use bicycle::params::BUILTIN_NAMES;
use bicycle::rider::{BUILTIN_BICYCLES, BUILTIN_RIDERS};
use bicycle::System;

#[test]
fn the_polynomial_finds_the_scans_crossings_at_the_same_speeds() {
    let mut sets: Vec<String> = BUILTIN_NAMES.iter().map(|s| s.to_string()).collect();
    for (i, bicycle) in BUILTIN_BICYCLES.iter().enumerate() {
        sets.push(bicycle.to_string());
        sets.push(format!("{bicycle}+{}", BUILTIN_RIDERS[i % BUILTIN_RIDERS.len()]));
    }
    let mut compared = 0;
    for set in &sets {
        let Ok(system) = System::new("whipple", set, &[]) else { continue };
        for max in [10.0, 30.0] {
            let (fast, scanned) =
                (critical_speeds(&system, max).unwrap(), critical_speeds_scanned(&system, max).unwrap());
            for (what, a, b) in [
                ("weave", fast.weave, scanned.weave),
                ("capsize", fast.capsize, scanned.capsize),
                ("bifurcation", fast.bifurcation, scanned.bifurcation),
            ] {
                match (a, b) {
                    (Some(a), Some(b)) => {
                        assert!((a - b).abs() <= 1e-10 * b.abs().max(1.0), "{set} {what}: {a} vs {b}")
                    }
                    (a, b) => assert_eq!(a, b, "{set} {what} up to {max} m/s"),
                }
            }
            compared += 1;
        }
    }
    assert!(compared >= 40, "{compared} sets compared");
}
