//! The nominal configuration of the benchmark bicycle: with roll and steer zero, both wheels touch the
//! ground when the rear frame is pitched by exactly the steer axis tilt (Moore's C frame has its 3-axis
//! along the steer axis), which for the benchmark is pi/10.

use approx::{abs_diff_eq, assert_abs_diff_eq};
use bicycle::linear::upright;
use bicycle::System;

#[test]
fn nominal_pitch_is_the_steer_axis_tilt() {
    let system = System::new("whipple", "benchmark", &[]).unwrap();
    for v in [0.0, 5.0] {
        let (q, u) = upright(&system, v).unwrap();
        let pitch = q[system.info().coordinate("q5").unwrap()];
        let tilt = std::f64::consts::PI / 10.0;
        assert!(abs_diff_eq!(pitch, tilt, epsilon = 1e-14), "pitch {pitch:.17} vs pi/10 = {tilt:.17}");
        // Rolling straight: the front wheel turns at v / rf, yaw and pitch rates vanish.
        let rate = |name: &str| u[system.info().speed(name).unwrap()];
        assert_abs_diff_eq!(rate("u8"), -v / 0.35, epsilon = 1e-13 * v.max(1.0));
        assert!(rate("u3").abs() < 1e-15 && rate("u5").abs() < 1e-15);
    }
}
