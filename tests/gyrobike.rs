//! The chapter's GyroBike findings (Moore 2012, "Front wheel flywheel"), from the `gyro` model with
//! the GyroBike parameter sets (moorepants/gyrobike@c2e56a9).

use bicycle::modes::{critical_speeds, eigenvalues_at};
use bicycle::System;

fn rpm(r: f64) -> Vec<(String, f64)> {
    // The flywheel spins the same way as the front wheel when moving forward (u8 < 0).
    vec![("u9".to_string(), -r * 2.0 * std::f64::consts::PI / 60.0)]
}

fn most_unstable(system: &System, v: f64, flywheel_rpm: f64) -> f64 {
    eigenvalues_at(&system.clone().with_nominal(&rpm(flywheel_rpm)), v)
        .unwrap()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn a_spinning_flywheel_stabilises_the_riderless_gyrobike_at_walking_pace() {
    // "the very unstable system at low speeds can certainly be made stable by increasing the angular
    // velocity of the flywheel. In particular the bicycle becomes stable around 1000 rpm but ...
    // increasing the velocity too much (> 3500 rpm) results in an unstable system."
    let bike = System::new("gyro", "gyrobike", &[]).unwrap();
    for r in [0.0, 500.0] {
        assert!(most_unstable(&bike, 0.5, r) > 1.0, "unstable at 0.5 m/s with the flywheel at {r} rpm");
    }
    for r in [1500.0, 2000.0, 3000.0] {
        assert!(most_unstable(&bike, 0.5, r) < 0.0, "stable at 0.5 m/s with the flywheel at {r} rpm");
    }
    assert!(most_unstable(&bike, 0.5, 5000.0) > 0.0, "unstable again with the flywheel at 5000 rpm");
}

#[test]
fn the_child_rider_raises_the_weave_speed_by_about_one_metre_per_second() {
    // "Figure 4.10 depicts ... a relatively low weave critical speed (~2.25 m/s)"; "Figure 4.12 shows
    // that the weave critical speed with a rider is only about 1 m/s greater than without a rider."
    let alone = critical_speeds(&System::new("gyro", "gyrobike", &[]).unwrap(), 10.0).unwrap();
    let child = critical_speeds(&System::new("gyro", "gyrobike-child", &[]).unwrap(), 10.0).unwrap();
    let (w0, w1) = (alone.weave.unwrap(), child.weave.unwrap());
    assert!((2.0..2.6).contains(&w0), "riderless weave speed {w0}");
    assert!((0.5..1.5).contains(&(w1 - w0)), "the rider adds {} m/s", w1 - w0);
}
