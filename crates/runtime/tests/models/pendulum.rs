//! A point-mass pendulum in Cartesian coordinates, written by hand: the smallest model with a
//! holonomic constraint, a dependent coordinate and a dependent speed.
//!
//! `q = [x, y]`, `u = [x', y']`, rod length `l`: `f_h = x^2 + y^2 - l^2` (y dependent),
//! `B = [x, y]` (u2 dependent), `b = u1^2 + u2^2`, `M = m I`, `F = [Fx, -m g]`, so `lam` is the rod
//! tension divided by `-l` (the constraint force is `lam [x, y]`).

use approx::{abs_diff_eq, assert_abs_diff_eq, assert_relative_eq};
use kane_runtime::{
    accelerations, dependent_speeds, eigenvalues, integrate, linearize, projected_state_derivative,
    solve_configuration, DMatrix, Model, ModelInfo, OdeOptions, Physics, Roles, RuntimeError, Var, Workspace,
};

use crate::check::check_linearization;

/// A variable of this hand-written model (its unit is written in the doc).
const fn var(name: &'static str, doc: &'static str) -> Var {
    Var::new(name, doc, "")
}

static INFO: ModelInfo = ModelInfo {
    name: "pendulum",
    doc: "Point mass on a massless rod, in Cartesian coordinates.",
    coordinates: &[var("x", "horizontal position (m)"), var("y", "vertical position, up (m)")],
    speeds: &[var("u1", "x' (m/s)"), var("u2", "y' (m/s)")],
    inputs: &[var("Fx", "horizontal force on the mass (N)")],
    parameters: &[var("m", "mass (kg)"), var("g", "gravity (m/s^2)"), var("l", "rod length (m)")],
    dependent_coordinates: &[1],
    dependent_speeds: &[1],
    outputs: &[],
    linear_outputs: &[],
    operation_counts: &[],
    components: &[],
    roles: Roles::NONE,
    physics: Physics::NONE,
};

pub struct Pendulum;

impl Model for Pendulum {
    fn info(&self) -> &'static ModelInfo {
        &INFO
    }
    fn kinematics(&self, _q: &[f64], u: &[f64], _p: &[f64], qdot: &mut [f64]) {
        qdot.copy_from_slice(u);
    }
    fn kinematics_jacobian(&self, _q: &[f64], _u: &[f64], _p: &[f64], dq: &mut [f64], du: &mut [f64]) {
        dq.fill(0.0);
        du.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
    }
    fn mass_matrix(&self, _q: &[f64], p: &[f64], m: &mut [f64]) {
        m.copy_from_slice(&[p[0], 0.0, 0.0, p[0]]);
    }
    fn forcing(&self, _q: &[f64], _u: &[f64], r: &[f64], p: &[f64], f: &mut [f64]) {
        f.copy_from_slice(&[r[0], -p[0] * p[1]]);
    }
    fn constraint_matrix(&self, q: &[f64], _p: &[f64], b: &mut [f64]) {
        b.copy_from_slice(q);
    }
    fn constraint_bias(&self, _q: &[f64], u: &[f64], _p: &[f64], bias: &mut [f64]) {
        bias[0] = u[0] * u[0] + u[1] * u[1];
    }
    fn holonomic(&self, q: &[f64], p: &[f64], fh: &mut [f64]) {
        fh[0] = q[0] * q[0] + q[1] * q[1] - p[2] * p[2];
    }
    fn holonomic_jacobian(&self, q: &[f64], _p: &[f64], jac: &mut [f64]) {
        jac.copy_from_slice(&[2.0 * q[0], 2.0 * q[1]]);
    }
    fn dynamics_jacobian(
        &self,
        _q: &[f64],
        _u: &[f64],
        _a: &[f64],
        lam: &[f64],
        _r: &[f64],
        _p: &[f64],
        dq: &mut [f64],
        du: &mut [f64],
        dr: &mut [f64],
    ) {
        // R = [m a1 - Fx - x lam, m a2 + m g - y lam].
        dq.copy_from_slice(&[-lam[0], 0.0, 0.0, -lam[0]]);
        du.fill(0.0);
        dr.copy_from_slice(&[-1.0, 0.0]);
    }
    fn velocity_constraint_jacobian(&self, _q: &[f64], u: &[f64], _p: &[f64], dq: &mut [f64]) {
        dq.copy_from_slice(u);
    }
    fn acceleration_constraint_jacobian(
        &self,
        _q: &[f64],
        u: &[f64],
        a: &[f64],
        _p: &[f64],
        dq: &mut [f64],
        du: &mut [f64],
    ) {
        dq.copy_from_slice(a);
        du.copy_from_slice(&[2.0 * u[0], 2.0 * u[1]]);
    }
}

const M: f64 = 1.7;
const G: f64 = 9.81;
const L: f64 = 0.8;
const P: [f64; 3] = [M, G, L];

/// Consistent state at angle `theta` from the bottom with speed `v` along increasing `theta`.
fn state(theta: f64, v: f64) -> ([f64; 2], [f64; 2]) {
    let mut ws = Workspace::new(&Pendulum);
    let mut q = [L * theta.sin(), -0.9 * L * theta.cos()];
    solve_configuration(&Pendulum, &mut q, &P, &mut ws).unwrap();
    let mut u = [v * theta.cos(), 123.0];
    dependent_speeds(&Pendulum, &q, &mut u, &P, &mut ws).unwrap();
    (q, u)
}

fn check_configuration(x: f64, y_guess: f64, expected_y: f64) {
    let mut ws = Workspace::new(&Pendulum);
    let mut q = [x, y_guess];
    let report = solve_configuration(&Pendulum, &mut q, &P, &mut ws).unwrap();
    assert_eq!(q[0], x, "the independent coordinate is kept");
    // The expected value itself carries round-off amplified by 1 / |df_h/dy|.
    assert!(abs_diff_eq!(q[1], expected_y, epsilon = 1e-14 * L), "y = {} but expected {expected_y}", q[1]);
    assert!(report.residual <= 1e-14 * L * L, "{report:?}");
    assert!(report.iterations <= 20, "{report:?}");
}

#[test]
fn configuration_solves_the_dependent_coordinate_on_the_guessed_branch() {
    check_configuration(0.3, -0.5, -(L * L - 0.09f64).sqrt());
    check_configuration(0.3, 0.1, (L * L - 0.09f64).sqrt());
    check_configuration(-0.79, -10.0, -(L * L - 0.79f64 * 0.79).sqrt());
    check_configuration(0.0, -L, -L);
}

#[test]
fn impossible_configuration_is_an_error_naming_the_coordinate() {
    let mut ws = Workspace::new(&Pendulum);
    let mut q = [1.5 * L, -0.5 * L];
    let err = solve_configuration(&Pendulum, &mut q, &P, &mut ws).unwrap_err();
    assert!(matches!(err, RuntimeError::ConfigurationNotConverged { .. }), "{err}");
    let message = err.to_string();
    assert!(message.starts_with("configuration did not converge: dependent coordinates y left"), "{message}");
}

#[test]
fn singular_blocks_are_errors_naming_the_dependent_variables() {
    let mut ws = Workspace::new(&Pendulum);
    let mut q = [0.5 * L, 0.0];
    let err = solve_configuration(&Pendulum, &mut q, &P, &mut ws).unwrap_err();
    assert_eq!(err, RuntimeError::SingularHolonomicJacobian { coordinates: vec!["y".into()] });
    // Horizontal rod: the constraint does not involve u2.
    let q = [L, 0.0];
    let mut u = [0.0, 1.0];
    let err = dependent_speeds(&Pendulum, &q, &mut u, &P, &mut ws).unwrap_err();
    assert_eq!(err, RuntimeError::SingularConstraintMatrix { speeds: vec!["u2".into()] });
    assert!(err.to_string().contains("dependent speeds u2"), "{err}");
}

#[test]
fn bad_arguments_are_errors() {
    let mut ws = Workspace::new(&Pendulum);
    let mut q = [0.1];
    let err = solve_configuration(&Pendulum, &mut q, &P, &mut ws).unwrap_err();
    assert_eq!(err.to_string(), "invalid argument: q has 1 values but the model has 2");
    let (q, u) = state(0.2, 0.0);
    let p = [f64::NAN, G, L];
    let err = accelerations(&Pendulum, &q, &u, &[0.0], &p, &mut ws).unwrap_err();
    assert!(matches!(err, RuntimeError::NonFinite { quantity: "mass matrix row", .. }), "{err}");
    let err = linearize(&Pendulum, &[0.1, -L], &[0.0, 0.0], &[0.0], &P).unwrap_err();
    assert!(matches!(err, RuntimeError::InconsistentOperatingPoint { constraint: "holonomic", .. }), "{err}");
    let err = linearize(&Pendulum, &[0.0, -L], &[0.0, 0.5], &[0.0], &P).unwrap_err();
    assert!(matches!(err, RuntimeError::InconsistentOperatingPoint { constraint: "velocity", .. }), "{err}");
}

fn check_accelerations(theta: f64, v: f64, fx: f64) {
    let (q, u) = state(theta, v);
    assert!(abs_diff_eq!(u[1], v * theta.sin(), epsilon = 1e-14), "dependent speed {u:?}");
    let mut ws = Workspace::new(&Pendulum);
    let (a, lam) = accelerations(&Pendulum, &q, &u, &[fx], &P, &mut ws).unwrap();
    let (e_t, e_r) = ([theta.cos(), theta.sin()], [theta.sin(), -theta.cos()]);
    let tangential = -G * theta.sin() + fx / M * theta.cos();
    let radial = -v * v / L;
    for i in 0..2 {
        let expected = tangential * e_t[i] + radial * e_r[i];
        assert!(abs_diff_eq!(a[i], expected, epsilon = 1e-13), "a = {a:?} at theta = {theta}");
    }
    let applied_radial = fx * e_r[0] - M * G * e_r[1];
    let expected_lam = (M * radial - applied_radial) / L;
    assert!(abs_diff_eq!(lam[0], expected_lam, epsilon = 1e-12), "lam = {lam:?}, expected {expected_lam}");
}

#[test]
fn accelerations_match_the_closed_form() {
    check_accelerations(0.0, 0.0, 0.0);
    check_accelerations(0.4, 0.0, 0.0);
    check_accelerations(0.4, 0.7, 0.3);
    check_accelerations(-1.2, -2.0, 1.0);
    check_accelerations(2.5, 1.5, -0.4);
}

#[test]
fn linearization_about_the_bottom_is_the_small_angle_oscillator() {
    let (q, u) = state(0.0, 0.0);
    let lin = linearize(&Pendulum, &q, &u, &[0.0], &P).unwrap();
    assert_eq!(lin.states, ["x", "u1"]);
    assert_eq!(lin.inputs, ["Fx"]);
    let w2 = G / L;
    // The names fix the shapes: A is 2 x 2, B is 2 x 1.
    assert_abs_diff_eq!(lin.a, DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w2, 0.0]), epsilon = 1e-13);
    assert_abs_diff_eq!(lin.b, DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / M]), epsilon = 1e-15);
    let values = eigenvalues(&lin.a).unwrap();
    for (z, sign) in values.iter().zip([-1.0, 1.0]) {
        assert!(z.re.abs() < 1e-14 && abs_diff_eq!(z.im, sign * w2.sqrt(), epsilon = 1e-13), "{values:?}");
    }
    let so = lin.canonical_second_order().unwrap();
    assert_abs_diff_eq!(so.m[(0, 0)], M, epsilon = 1e-14);
    assert!(so.c[(0, 0)].abs() < 1e-14);
    assert_abs_diff_eq!(so.k[(0, 0)], M * G / L, epsilon = 1e-12);
}

#[test]
fn linearization_agrees_with_central_differences() {
    for (theta, v, fx) in [(0.0, 0.0, 0.0), (0.4, 0.7, 0.3), (-1.1, -1.5, 2.0), (2.6, 0.9, -0.5)] {
        let (q, u) = state(theta, v);
        check_linearization(&Pendulum, &q, &u, &[fx], &P, 1e-7);
    }
}

/// Complete elliptic integral of the first kind `K(k)` by the arithmetic-geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    std::f64::consts::PI / (2.0 * a)
}

#[test]
fn simulation_conserves_energy_and_stops_at_the_bottom() {
    let theta0 = 1.0;
    let (q, u) = state(theta0, 0.0);
    let x0 = [q[0], q[1], u[0], u[1]];
    let energy = |x: &[f64]| 0.5 * M * (x[2] * x[2] + x[3] * x[3]) + M * G * x[1];
    let e0 = energy(&x0);
    let times: Vec<f64> = (0..=100).map(|i| 0.1 * i as f64).collect();
    let options = OdeOptions { rtol: 1e-11, atol: 1e-12, max_steps: 20000, ..OdeOptions::default() };
    let mut ws = Workspace::new(&Pendulum);
    let rhs = |_t: f64, x: &[f64], dx: &mut [f64]| {
        projected_state_derivative(&Pendulum, x, &[0.0], &P, &mut ws, dx)
    };
    let solution = integrate(rhs, &x0, &times, &options, None).unwrap();
    assert_eq!(solution.t.len(), times.len());
    let mut ws = Workspace::new(&Pendulum);
    for x in &solution.x {
        let mut x = x.clone();
        kane_runtime::project(&Pendulum, &mut x, &P, &mut ws).unwrap();
        assert_relative_eq!(energy(&x), e0, max_relative = 1e-9);
        assert_abs_diff_eq!(x[0] * x[0] + x[1] * x[1], L * L, epsilon = 1e-14);
    }

    // Released at theta0 from rest, the mass first passes the bottom after a quarter period.
    let quarter = elliptic_k((0.5 * theta0).sin()) * (L / G).sqrt();
    let mut ws = Workspace::new(&Pendulum);
    let rhs = |_t: f64, x: &[f64], dx: &mut [f64]| {
        projected_state_derivative(&Pendulum, x, &[0.0], &P, &mut ws, dx)
    };
    let mut crosses_bottom = |_t: f64, x: &[f64]| x[0];
    let solution = integrate(rhs, &x0, &times, &options, Some(&mut crosses_bottom)).unwrap();
    let event = solution.event.expect("the pendulum swings through the bottom");
    assert!(
        abs_diff_eq!(event.t, quarter, epsilon = 1e-9),
        "event at {} but quarter period is {quarter}",
        event.t
    );
    assert!(event.x[0].abs() < 1e-9);
}
