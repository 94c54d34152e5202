//! Linear responses (`bicycle::response`) checked against each other and the chapter's claim.

use approx::{abs_diff_eq, assert_abs_diff_eq, relative_eq};
use bicycle::response::{bode, time_response};
use bicycle::System;

#[test]
fn a_lateral_force_one_metre_above_the_rear_contact_responds_like_a_roll_torque() {
    // "If the force is applied directly above the rear wheel contact at a height of unity from the
    // ground, the response will be identical." (Moore 2012, Lateral Force Input)
    let (rr, lam) = (0.3, std::f64::consts::PI / 10.0);
    let point = [("d4".to_string(), (1.0 - rr) * lam.sin()), ("d5".to_string(), -(1.0 - rr) * lam.cos())];
    let lateral = System::new("lateral", "benchmark", &point).unwrap();
    let torque = time_response(&lateral, 5.0, "T4", false, 4.0, 201).unwrap();
    let force = time_response(&lateral, 5.0, "Fcl", false, 4.0, 201).unwrap();
    let scale = torque.x.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    for (a, b) in torque.x.iter().flatten().zip(force.x.iter().flatten()) {
        assert_abs_diff_eq!(a, b, epsilon = 1e-12 * scale);
    }
}

#[test]
fn the_impulse_response_is_the_rate_of_the_step_response() {
    let system = System::new("whipple", "benchmark", &[]).unwrap();
    let (h, n) = (1e-3, 3001);
    let step = time_response(&system, 5.0, "T7", true, (n - 1) as f64 * h, n).unwrap();
    let impulse = time_response(&system, 5.0, "T7", false, (n - 1) as f64 * h, n).unwrap();
    for k in (1..n - 1).step_by(100) {
        for s in 0..4 {
            let rate = (step.x[k + 1][s] - step.x[k - 1][s]) / (2.0 * h);
            let exact = impulse.x[k][s];
            assert!(
                abs_diff_eq!(rate, exact, epsilon = 1e-4 * (1.0 + exact.abs())),
                "state {s} at step {k}: {rate} vs {exact}"
            );
        }
    }
}

#[test]
fn the_step_response_settles_to_the_zero_frequency_gain() {
    // 5 m/s is inside the benchmark's stable speed range, so a step settles where |H(0)| says.
    let system = System::new("whipple", "benchmark", &[]).unwrap();
    let settled = time_response(&system, 5.0, "T7", true, 120.0, 1201).unwrap();
    let gain = bode(&system, 5.0, "T7", &[1e-9]).unwrap();
    for (s, name) in gain.states.iter().enumerate().filter(|(_, n)| n.starts_with('q')) {
        let final_value = settled.x.last().unwrap()[s];
        let magnitude = 10f64.powf(gain.magnitude_db[0][s] / 20.0);
        assert!(
            relative_eq!(final_value.abs(), magnitude, max_relative = 1e-6),
            "{name}: {final_value} vs |H(0)| = {magnitude}"
        );
    }
}
