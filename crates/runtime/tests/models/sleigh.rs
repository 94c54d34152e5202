//! The Chaplygin sleigh, written by hand: a rigid body on a knife edge whose mass centre is offset
//! from the contact, the classic nonholonomic system (no holonomic constraints).
//!
//! `q = [x, y, theta]` (mass centre G and heading), `u = q'`. The knife edge P sits a distance `a`
//! behind G along the body axis `e1 = (cos, sin)`; it cannot slip sideways: `v_P . e2 = 0`, i.e.
//! `B = [-sin, cos, -a]`, with `theta'` as the dependent speed. `M = diag(m, m, I)`,
//! `F = [Fp cos, Fp sin, tau]` (push `Fp` along `e1` at G, torque `tau`). Newton-Euler with the side
//! force `lam e2` at P gives, for the forward speed `V = v . e1` and `w = theta'`:
//! `m (V' - a w^2) = Fp`, `(I + m a^2) w' = tau - m a V w`, `lam = m (V w + a w')`.

use approx::abs_diff_eq;
use kane_runtime::{
    accelerations, dependent_speeds, eigenvalues, Model, ModelInfo, Physics, Roles, Var, Workspace,
};

use crate::check::check_linearization;

/// A variable of this hand-written model (its unit is written in the doc).
const fn var(name: &'static str, doc: &'static str) -> Var {
    Var::new(name, doc, "")
}

static INFO: ModelInfo = ModelInfo {
    name: "sleigh",
    doc: "Chaplygin sleigh: rigid body on a knife edge behind its mass centre.",
    coordinates: &[
        var("x", "mass centre x (m)"),
        var("y", "mass centre y (m)"),
        var("theta", "heading (rad)"),
    ],
    speeds: &[var("u1", "x' (m/s)"), var("u2", "y' (m/s)"), var("u3", "theta' (rad/s)")],
    inputs: &[var("Fp", "push along the body axis at G (N)"), var("tau", "yaw torque (N m)")],
    parameters: &[
        var("m", "mass (kg)"),
        var("I", "yaw inertia about G (kg m^2)"),
        var("a", "G ahead of P (m)"),
    ],
    dependent_coordinates: &[],
    dependent_speeds: &[2],
    outputs: &[],
    linear_outputs: &[],
    operation_counts: &[],
    components: &[],
    roles: Roles::NONE,
    physics: Physics::NONE,
};

pub struct Sleigh;

impl Model for Sleigh {
    fn info(&self) -> &'static ModelInfo {
        &INFO
    }
    fn kinematics(&self, _q: &[f64], u: &[f64], _p: &[f64], qdot: &mut [f64]) {
        qdot.copy_from_slice(u);
    }
    fn kinematics_jacobian(&self, _q: &[f64], _u: &[f64], _p: &[f64], dq: &mut [f64], du: &mut [f64]) {
        dq.fill(0.0);
        du.fill(0.0);
        for i in 0..3 {
            du[i * 3 + i] = 1.0;
        }
    }
    fn mass_matrix(&self, _q: &[f64], p: &[f64], m: &mut [f64]) {
        m.fill(0.0);
        m[0] = p[0];
        m[4] = p[0];
        m[8] = p[1];
    }
    fn forcing(&self, q: &[f64], _u: &[f64], r: &[f64], _p: &[f64], f: &mut [f64]) {
        let (s, c) = q[2].sin_cos();
        f.copy_from_slice(&[r[0] * c, r[0] * s, r[1]]);
    }
    fn constraint_matrix(&self, q: &[f64], p: &[f64], b: &mut [f64]) {
        let (s, c) = q[2].sin_cos();
        b.copy_from_slice(&[-s, c, -p[2]]);
    }
    fn constraint_bias(&self, q: &[f64], u: &[f64], _p: &[f64], bias: &mut [f64]) {
        let (s, c) = q[2].sin_cos();
        bias[0] = -(c * u[0] + s * u[1]) * u[2];
    }
    fn holonomic(&self, _q: &[f64], _p: &[f64], _fh: &mut [f64]) {}
    fn holonomic_jacobian(&self, _q: &[f64], _p: &[f64], _jac: &mut [f64]) {}
    fn dynamics_jacobian(
        &self,
        q: &[f64],
        _u: &[f64],
        _a: &[f64],
        lam: &[f64],
        r: &[f64],
        _p: &[f64],
        dq: &mut [f64],
        du: &mut [f64],
        dr: &mut [f64],
    ) {
        // R = [m a1 - Fp c + s lam, m a2 - Fp s - c lam, I a3 - tau + a lam].
        let (s, c) = q[2].sin_cos();
        dq.fill(0.0);
        dq[2] = r[0] * s + c * lam[0];
        dq[5] = -r[0] * c + s * lam[0];
        du.fill(0.0);
        dr.copy_from_slice(&[-c, 0.0, -s, 0.0, 0.0, -1.0]);
    }
    fn velocity_constraint_jacobian(&self, q: &[f64], u: &[f64], _p: &[f64], dq: &mut [f64]) {
        let (s, c) = q[2].sin_cos();
        dq.copy_from_slice(&[0.0, 0.0, -c * u[0] - s * u[1]]);
    }
    fn acceleration_constraint_jacobian(
        &self,
        q: &[f64],
        u: &[f64],
        a: &[f64],
        _p: &[f64],
        dq: &mut [f64],
        du: &mut [f64],
    ) {
        // C = -s a1 + c a2 - a a3 - (c u1 + s u2) u3.
        let (s, c) = q[2].sin_cos();
        dq.copy_from_slice(&[0.0, 0.0, -c * a[0] - s * a[1] - (-s * u[0] + c * u[1]) * u[2]]);
        du.copy_from_slice(&[-c * u[2], -s * u[2], -(c * u[0] + s * u[1])]);
    }
}

const MASS: f64 = 2.3;
const INERTIA: f64 = 0.4;
const OFFSET: f64 = 0.35;
const P: [f64; 3] = [MASS, INERTIA, OFFSET];

/// Consistent state with heading `theta`, forward speed `v` and yaw rate `w` (solved as dependent).
fn state(theta: f64, v: f64, w: f64) -> ([f64; 3], [f64; 3]) {
    let (s, c) = theta.sin_cos();
    // v_G = V e1 + a w e2.
    let mut u = [v * c - OFFSET * w * s, v * s + OFFSET * w * c, 0.0];
    let q = [0.7, -1.3, theta];
    dependent_speeds(&Sleigh, &q, &mut u, &P, &mut Workspace::new(&Sleigh)).unwrap();
    assert!(abs_diff_eq!(u[2], w, epsilon = 1e-14), "dependent yaw rate {} vs {w}", u[2]);
    (q, u)
}

fn check_accelerations(theta: f64, v: f64, w: f64, push: f64, tau: f64) {
    let (q, u) = state(theta, v, w);
    let mut ws = Workspace::new(&Sleigh);
    let (acc, lam) = accelerations(&Sleigh, &q, &u, &[push, tau], &P, &mut ws).unwrap();
    let w_dot = (tau - MASS * OFFSET * v * w) / (INERTIA + MASS * OFFSET * OFFSET);
    let along = push / MASS;
    let across = v * w + OFFSET * w_dot;
    let (s, c) = theta.sin_cos();
    let expected = [along * c - across * s, along * s + across * c, w_dot];
    for i in 0..3 {
        assert!(abs_diff_eq!(acc[i], expected[i], epsilon = 1e-13), "a = {acc:?}, expected {expected:?}");
    }
    assert!(abs_diff_eq!(lam[0], MASS * across, epsilon = 1e-13), "lam = {lam:?}");
}

#[test]
fn accelerations_match_the_closed_form() {
    check_accelerations(0.0, 0.0, 0.0, 0.0, 0.0);
    check_accelerations(0.3, 1.2, 0.5, 0.2, 0.1);
    check_accelerations(-2.0, -0.7, 1.5, 0.0, -0.3);
    check_accelerations(std::f64::consts::FRAC_PI_2, 2.0, -0.8, 1.0, 0.0);
}

#[test]
fn linearization_agrees_with_central_differences() {
    for (theta, v, w, push, tau) in
        [(0.0, 1.0, 0.0, 0.0, 0.0), (0.3, 1.2, 0.5, 0.2, 0.1), (-2.0, -0.7, 1.5, 0.0, -0.3)]
    {
        let (q, u) = state(theta, v, w);
        check_linearization(&Sleigh, &q, &u, &[push, tau], &P, 1e-7);
    }
}

#[test]
fn straight_running_is_stable_with_the_known_yaw_eigenvalue() {
    // Linearised about w = 0: w' = -m a V w / (I + m a^2); the other four eigenvalues are zero.
    let v = 1.4;
    let (q, u) = state(0.6, v, 0.0);
    let lin = kane_runtime::linearize(&Sleigh, &q, &u, &[0.0, 0.0], &P).unwrap();
    assert_eq!(lin.states, ["x", "y", "theta", "u1", "u2"]);
    let values = eigenvalues(&lin.a).unwrap();
    let expected = -MASS * OFFSET * v / (INERTIA + MASS * OFFSET * OFFSET);
    assert!(abs_diff_eq!(values[0].re, expected, epsilon = 1e-12) && values[0].im == 0.0, "{values:?}");
    for z in &values[1..] {
        assert!(z.norm() < 1e-6, "{values:?}");
    }
}
