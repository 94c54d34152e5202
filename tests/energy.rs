//! Physics check of the nonlinear Whipple model and the runtime together: the unforced bicycle
//! conserves energy along a trajectory, and the integrated state stays on its constraint manifold.

use approx::relative_eq;
use bicycle::linear::upright;
use bicycle::modes::linspace;
use bicycle::System;
use kane_runtime::{integrate, project, projected_state_derivative, OdeOptions, Workspace};

#[test]
fn unforced_whipple_conserves_energy_for_five_seconds() {
    check_energy("whipple", "benchmark", &[], &[], 5.0);
}

#[test]
fn gyrobike_with_a_free_spinning_flywheel_conserves_energy() {
    // 1000 rpm relative to the front wheel, no flywheel torque.
    check_energy("gyro", "gyrobike", &[], &[("u9", -1000.0 * std::f64::consts::PI / 30.0)], 5.0);
}

#[test]
fn leaning_rider_on_an_undamped_spring_conserves_energy() {
    // k9 = 128 N m/rad with no damping: the spring's energy is part of the potential energy.
    check_energy("lean", "browser-jason-lean", &[("k9", 128.0)], &[], 2.0);
}

#[test]
fn flexible_rider_with_the_dampers_off_conserves_energy() {
    // The seat, lean and twist springs store their energy; the rider's static instability (see
    // tests/flexible_rider.rs) only grows the motion over 1 s.
    check_energy("flexible_rider", "delorenzo", &[("damping_factor", 0.0)], &[], 1.0);
}

#[test]
fn rider_arms_conserve_energy() {
    // Eight dependent arm coordinates, re-solved at every step. The model has no stable speed: after
    // the kick it falls over (roll passes 60 degrees at 1.22 s), so the first second is checked.
    check_energy("arms", "rigid+jason", &[], &[], 1.0);
}

/// Integrate the unforced model from its upright motion at 4.6 m/s with a 0.5 rad/s roll rate (and
/// any extra initial speeds) and check energy and the holonomic constraint along the way.
fn check_energy(name: &str, params: &str, overrides: &[(&str, f64)], speeds: &[(&str, f64)], t_end: f64) {
    let overrides: Vec<(String, f64)> = overrides.iter().map(|&(n, x)| (n.to_string(), x)).collect();
    let system = System::new(name, params, &overrides).unwrap();
    let (model, p, info) = (system.model(), system.p().to_vec(), system.info());
    let nq = info.nq();
    // 4.6 m/s (inside the stable speed range) with a 0.5 rad/s roll rate kick.
    let extra: Vec<(String, f64)> = speeds.iter().map(|&(n, x)| (n.to_string(), x)).collect();
    let (q0, mut u0) = upright(&system.clone().with_nominal(&extra), 4.6).unwrap();
    u0[info.speed("u4").unwrap()] = 0.5;
    let mut x0: Vec<f64> = q0.iter().chain(&u0).copied().collect();
    let mut ws = Workspace::new(model);
    project(model, &mut x0, &p, &mut ws).unwrap();

    let r = vec![0.0; info.nr()];
    let times = linspace(0.0, t_end, 101);
    let options = OdeOptions { rtol: 1e-11, atol: 1e-12, ..OdeOptions::default() };
    let rhs = |_t: f64, x: &[f64], dx: &mut [f64]| projected_state_derivative(model, x, &r, &p, &mut ws, dx);
    let solution = integrate(rhs, &x0, &times, &options, None).unwrap();
    assert_eq!(solution.t.len(), times.len(), "{name}: integrated to {t_end} s");

    let mut ws = Workspace::new(model);
    let energy = |x: &[f64], ws: &mut Workspace| -> f64 {
        let mut y = x.to_vec();
        project(model, &mut y, &p, ws).unwrap();
        let mut out = vec![0.0; info.outputs.len()];
        model.outputs(&y[..nq], &y[nq..], &p, &mut out);
        info.energy(&out)
    };
    let e0 = energy(&x0, &mut ws);
    let mut fh = vec![0.0; info.nh()];
    let mut roll_max: f64 = 0.0;
    for (t, x) in solution.t.iter().zip(&solution.x) {
        let e = energy(x, &mut ws);
        // Measured: 2e-13 after 5 s with these tolerances.
        assert!(
            relative_eq!(e, e0, max_relative = 1e-11),
            "{name}: energy drifted by {:e} (relative) at t = {t}",
            (e - e0).abs() / e0.abs()
        );
        // The integrated pitch itself stays on the manifold (measured: 2e-14 after 5 s).
        model.holonomic(&x[..nq], &p, &mut fh);
        assert!(fh[0].abs() < 1e-12, "{name}: holonomic residual {} at t = {t}", fh[0]);
        roll_max = roll_max.max(x[info.coordinate("q4").unwrap()].abs());
    }
    // The roll kick really moved the bicycle.
    assert!(roll_max > 0.01, "{name}: the roll kick produced no motion ({roll_max})");
}
