//! Kane's method on textbook systems, checked at random states against closed forms derived by hand
//! (Newton-Euler or Lagrange on paper, written out below in plain `f64`), never against the engine.

use crate::common;
use crate::systems;

use approx::{assert_abs_diff_eq, assert_relative_eq, relative_eq};
use common::{rows, Numeric, Rng};
use kane::{EquationSet, Expr, KanesMethod, MechanicsError, Particle, Point, ReferenceFrame, Vector};
use std::f64::consts::PI;
use systems::{Angles, Links, System};

const TOL: f64 = 1e-11;

/// A state: parameter and input values by name, coordinates `q1..`, speeds `u1..`.
struct State {
    params: Vec<(&'static str, f64)>,
    inputs: Vec<(&'static str, f64)>,
    q: Vec<f64>,
    u: Vec<f64>,
}

impl State {
    fn values(&self) -> Vec<(Expr, f64)> {
        let mut v: Vec<(Expr, f64)> = self.params.iter().map(|&(n, x)| (Expr::constant(n), x)).collect();
        v.extend(self.inputs.iter().map(|&(n, x)| (Expr::dynamic(n), x)));
        v.extend(self.q.iter().enumerate().map(|(i, &x)| (Expr::dynamic(&format!("q{}", i + 1)), x)));
        v.extend(self.u.iter().enumerate().map(|(i, &x)| (Expr::dynamic(&format!("u{}", i + 1)), x)));
        v
    }

    fn p(&self, name: &str) -> f64 {
        self.params
            .iter()
            .chain(&self.inputs)
            .find(|p| p.0 == name)
            .unwrap_or_else(|| panic!("no `{name}`"))
            .1
    }
}

/// Derive `build`'s equations in a fresh arena and evaluate them at each state.
fn derive_and_eval(build: impl FnOnce() -> System, states: &[State]) -> Vec<Numeric> {
    kane::with_new_arena(|| {
        let eqs: EquationSet = build().kane.equations().expect("equations");
        states.iter().map(|s| Numeric::new(&eqs, &s.values())).collect()
    })
}

fn random_params(rng: &mut Rng, names: &[&'static str], lo: f64, hi: f64) -> Vec<(&'static str, f64)> {
    names.iter().map(|&n| (n, rng.uniform(lo, hi))).collect()
}

// ---------------------------------------------------------------------------------------------------
// Simple pendulum: m l^2 q'' = -m g l sin q - k q - c q' + T.

fn check_pendulum(states: &[State]) {
    for (s, num) in states.iter().zip(derive_and_eval(systems::pendulum, states)) {
        let (m, l, g, k, c, t) = (s.p("m"), s.p("l"), s.p("g"), s.p("k"), s.p("c"), s.p("T"));
        let (q, u) = (s.q[0], s.u[0]);
        assert_relative_eq!(num.mass_matrix[0][0], m * l * l, epsilon = TOL, max_relative = TOL);
        assert_relative_eq!(
            num.forcing[0],
            -m * g * l * q.sin() - k * q - c * u + t,
            epsilon = TOL,
            max_relative = TOL
        );
        assert_relative_eq!(num.kinematics[0], u, epsilon = TOL, max_relative = TOL);
    }
}

fn pendulum_state(rng: &mut Rng) -> State {
    State {
        params: random_params(rng, &["m", "l", "g", "k", "c"], 0.3, 3.0),
        inputs: vec![("T", rng.uniform(-2.0, 2.0))],
        q: vec![rng.uniform(-PI, PI)],
        u: vec![rng.uniform(-3.0, 3.0)],
    }
}

#[test]
fn pendulum_random_states() {
    let mut rng = Rng::new(1);
    check_pendulum(&(0..10).map(|_| pendulum_state(&mut rng)).collect::<Vec<_>>());
}

#[test]
fn pendulum_hanging_at_rest_is_unforced() {
    let params = vec![("m", 1.3), ("l", 0.7), ("g", 9.81), ("k", 0.0), ("c", 0.0)];
    check_pendulum(&[State { params, inputs: vec![("T", 0.0)], q: vec![0.0], u: vec![0.0] }]);
}

// ---------------------------------------------------------------------------------------------------
// Double pendulum. With absolute angles t1, t2, mass centres at a1, a2 from the joints, central
// moments I1, I2 (Lagrange):
//   M = [[m1 a1^2 + I1 + m2 l1^2, m2 l1 a2 cos(t1 - t2)], [.., m2 a2^2 + I2]]
//   F = [-m2 l1 a2 sin(t1 - t2) t2'^2 - (m1 a1 + m2 l1) g sin t1,
//         m2 l1 a2 sin(t1 - t2) t1'^2 - m2 a2 g sin t2]
// With the relative angle q2 = t2 - t1, t = T q with T = [[1, 0], [1, 1]]: M_q = T' M T, F_q = T' F.

fn double_pendulum_closed_form(links: Links, angles: Angles, s: &State) -> ([[f64; 2]; 2], [f64; 2]) {
    let (m1, m2, l1, l2, g) = (s.p("m1"), s.p("m2"), s.p("l1"), s.p("l2"), s.p("g"));
    let (a1, a2, i1, i2) = match links {
        Links::Particles => (l1, l2, 0.0, 0.0),
        Links::Rods => (l1 / 2.0, l2 / 2.0, m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0),
    };
    let relative = matches!(angles, Angles::Relative);
    let (t1, t2) = (s.q[0], if relative { s.q[0] + s.q[1] } else { s.q[1] });
    let (w1, w2) = (s.u[0], if relative { s.u[0] + s.u[1] } else { s.u[1] });
    let (sd, cd) = ((t1 - t2).sin(), (t1 - t2).cos());
    let m = [[m1 * a1 * a1 + i1 + m2 * l1 * l1, m2 * l1 * a2 * cd], [m2 * l1 * a2 * cd, m2 * a2 * a2 + i2]];
    let f = [
        -m2 * l1 * a2 * sd * w2 * w2 - (m1 * a1 + m2 * l1) * g * t1.sin(),
        m2 * l1 * a2 * sd * w1 * w1 - m2 * a2 * g * t2.sin(),
    ];
    if !relative {
        return (m, f);
    }
    let t = [[1.0, 0.0], [1.0, 1.0]];
    let mut mq = [[0.0; 2]; 2];
    for (i, row) in mq.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..2)
                .flat_map(|k| (0..2).map(move |l| (k, l)))
                .map(|(k, l)| t[k][i] * m[k][l] * t[l][j])
                .sum();
        }
    }
    let fq = [t[0][0] * f[0] + t[1][0] * f[1], t[0][1] * f[0] + t[1][1] * f[1]];
    (mq, fq)
}

fn check_double_pendulum(links: Links, angles: Angles, seed: u64) {
    let mut rng = Rng::new(seed);
    let states: Vec<State> = (0..8)
        .map(|_| State {
            params: random_params(&mut rng, &["m1", "m2", "l1", "l2", "g"], 0.3, 3.0),
            inputs: vec![],
            q: vec![rng.uniform(-PI, PI), rng.uniform(-PI, PI)],
            u: vec![rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)],
        })
        .collect();
    for (s, num) in states.iter().zip(derive_and_eval(|| systems::double_pendulum(links, angles), &states)) {
        let (m, f) = double_pendulum_closed_form(links, angles, s);
        let what = format!("double pendulum {links:?} {angles:?}");
        let (got, want) = (rows(&num.mass_matrix), m.map(|r| r.to_vec()));
        assert!(
            relative_eq!(got[..], rows(&want)[..], epsilon = TOL, max_relative = TOL),
            "{what} M: {got:?} vs {want:?}"
        );
        assert!(
            relative_eq!(num.forcing[..], f[..], epsilon = TOL, max_relative = TOL),
            "{what} F: {:?} vs {f:?}",
            num.forcing
        );
    }
}

#[test]
fn double_pendulum_particles_absolute_angles() {
    check_double_pendulum(Links::Particles, Angles::Absolute, 2);
}

#[test]
fn double_pendulum_particles_relative_angle() {
    check_double_pendulum(Links::Particles, Angles::Relative, 3);
}

#[test]
fn double_pendulum_rods_absolute_angles() {
    check_double_pendulum(Links::Rods, Angles::Absolute, 4);
}

#[test]
fn double_pendulum_rods_relative_angle() {
    check_double_pendulum(Links::Rods, Angles::Relative, 5);
}

// ---------------------------------------------------------------------------------------------------
// Free rigid body with body-fixed speeds u = w_B: Euler's equations I w' = -(w x I w), so M = I and
// F = -(u x I u).

fn check_rigid_body(sequence: &'static str, products: bool, seed: u64) {
    let mut rng = Rng::new(seed);
    let states: Vec<State> = (0..8)
        .map(|_| {
            let mut params = vec![
                ("m", rng.uniform(0.5, 2.0)),
                ("ixx", rng.uniform(1.0, 2.0)),
                ("iyy", rng.uniform(1.0, 2.0)),
                ("izz", rng.uniform(1.0, 2.0)),
            ];
            for name in ["ixy", "iyz", "izx"] {
                params.push((name, if products { rng.uniform(-0.3, 0.3) } else { 0.0 }));
            }
            State {
                params,
                inputs: vec![],
                // Keep away from the gimbal lock at q2 = +-pi/2.
                q: vec![rng.uniform(-PI, PI), rng.uniform(-1.2, 1.2), rng.uniform(-PI, PI)],
                u: (0..3).map(|_| rng.uniform(-3.0, 3.0)).collect(),
            }
        })
        .collect();
    for (s, num) in states.iter().zip(derive_and_eval(|| systems::rigid_body(sequence), &states)) {
        let i = [
            [s.p("ixx"), s.p("ixy"), s.p("izx")],
            [s.p("ixy"), s.p("iyy"), s.p("iyz")],
            [s.p("izx"), s.p("iyz"), s.p("izz")],
        ];
        let w = &s.u;
        let h: Vec<f64> = (0..3).map(|r| (0..3).map(|c| i[r][c] * w[c]).sum()).collect();
        let gyro = [w[1] * h[2] - w[2] * h[1], w[2] * h[0] - w[0] * h[2], w[0] * h[1] - w[1] * h[0]];
        let what = format!("rigid body {sequence} (products: {products})");
        let (got, want) = (rows(&num.mass_matrix), i.map(|r| r.to_vec()));
        assert!(
            relative_eq!(got[..], rows(&want)[..], epsilon = TOL, max_relative = TOL),
            "{what} M: {got:?} vs {want:?}"
        );
        let want = gyro.map(|x| -x);
        assert!(
            relative_eq!(num.forcing[..], want[..], epsilon = TOL, max_relative = TOL),
            "{what} F: {:?} vs {want:?}",
            num.forcing
        );
    }
}

#[test]
fn rigid_body_321_principal_axes() {
    check_rigid_body("321", false, 6);
}

#[test]
fn rigid_body_321_products_of_inertia() {
    check_rigid_body("321", true, 7);
}

#[test]
fn rigid_body_123_principal_axes() {
    check_rigid_body("123", false, 8);
}

#[test]
fn rigid_body_123_products_of_inertia() {
    check_rigid_body("123", true, 9);
}

// ---------------------------------------------------------------------------------------------------
// Rolling disc, Newton-Euler in the lean frame L (axisymmetric disc, so its inertia is constant there).
// w = D's angular velocity in L components: w1 = lean', w2 = yaw' sin(lean) + spin', w3 = yaw' cos(lean);
// L's own angular velocity is (w1, W2, w3) with W2 = yaw' sin(lean). Rolling: v_C = r (w2, -w1, 0), so
// a_C = r (w2' + w1 w3, -w1' + w2 w3, -w1^2 - W2 w2). Contact force R = m a_C + m g (0, sin, cos) (in
// L); Euler about C with the moment (-r L.z) x R = (r R2, -r R1, 0) gives
//   (J + m r^2) w2' = -m r^2 w1 w3
//   (I + m r^2) w1' = -I W2 w3 + (J + m r^2) w2 w3 + m g r sin(lean)
//   I w3' = I W2 w1 - J w1 w2
// with I = id and J = ia. The rolling constraints are x' = r spin' cos(yaw), y' = r spin' sin(yaw).

struct Disc {
    /// (yaw, lean, spin, x, y)''.
    accelerations: [f64; 5],
    /// Contact force components along Y.x and Y.y (the multipliers of the rows v.Y.x, v.Y.y).
    friction: [f64; 2],
}

fn disc_closed_form(s: &State) -> Disc {
    let (m, r, g, i, j) = (s.p("m"), s.p("r"), s.p("g"), s.p("id"), s.p("ia"));
    let (yaw, lean) = (s.q[0], s.q[1]);
    let (dyaw, dlean, dspin) = (s.u[0], s.u[1], s.u[2]);
    let (sl, cl) = lean.sin_cos();
    let (w1, w2, w3, big_w2) = (dlean, dyaw * sl + dspin, dyaw * cl, dyaw * sl);
    let dw2 = -m * r * r * w1 * w3 / (j + m * r * r);
    let dw1 = (-i * big_w2 * w3 + (j + m * r * r) * w2 * w3 + m * g * r * sl) / (i + m * r * r);
    let dw3 = (i * big_w2 * w1 - j * w1 * w2) / i;
    let ddyaw = (dw3 + dyaw * sl * dlean) / cl;
    let ddspin = dw2 - ddyaw * sl - dyaw * cl * dlean;
    let (sy, cy) = yaw.sin_cos();
    let ddx = r * ddspin * cy - r * dspin * sy * dyaw;
    let ddy = r * ddspin * sy + r * dspin * cy * dyaw;
    let rf = [
        m * r * (dw2 + w1 * w3),
        m * r * (-dw1 + w2 * w3) + m * g * sl,
        m * r * (-w1 * w1 - big_w2 * w2) + m * g * cl,
    ];
    Disc { accelerations: [ddyaw, dw1, ddspin, ddx, ddy], friction: [rf[0], rf[1] * cl - rf[2] * sl] }
}

fn disc_params(rng: &mut Rng) -> Vec<(&'static str, f64)> {
    let (m, r) = (rng.uniform(0.5, 3.0), rng.uniform(0.2, 1.0));
    // Any axisymmetric body will do; perturb the thin disc's moments so no identity is special.
    let (id, ia) = (m * r * r / 4.0 * rng.uniform(0.8, 1.2), m * r * r / 2.0 * rng.uniform(0.8, 1.2));
    vec![("m", m), ("r", r), ("g", rng.uniform(5.0, 12.0)), ("id", id), ("ia", ia)]
}

/// A disc state with free yaw, lean, spin rates; the contact speeds follow from rolling.
fn disc_state(params: Vec<(&'static str, f64)>, q: [f64; 3], xy: [f64; 2], rates: [f64; 3]) -> State {
    let r = params.iter().find(|p| p.0 == "r").unwrap().1;
    let (sy, cy) = q[0].sin_cos();
    let u = vec![rates[0], rates[1], rates[2], r * rates[2] * cy, r * rates[2] * sy];
    State { params, inputs: vec![], q: vec![q[0], q[1], q[2], xy[0], xy[1]], u }
}

/// Check the constraints and the reduced dynamics; returns the accelerations of each state.
fn check_rolling_disc(states: &[State]) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    for (s, num) in states.iter().zip(derive_and_eval(systems::rolling_disc, states)) {
        let (r, yaw) = (s.p("r"), s.q[0]);
        let (sy, cy) = yaw.sin_cos();
        // The rows are v_contact . Y.x and v_contact . Y.y, by hand:
        //   x' cos(yaw) + y' sin(yaw) - r spin' and -x' sin(yaw) + y' cos(yaw).
        let b = vec![vec![0.0, 0.0, -r, cy, sy], vec![0.0, 0.0, 0.0, -sy, cy]];
        assert_relative_eq!(
            rows(&num.constraint_matrix)[..],
            rows(&b)[..],
            epsilon = TOL,
            max_relative = TOL
        );
        assert_abs_diff_eq!(num.constraint_residual(&s.u)[..], [0.0; 2][..], epsilon = TOL);
        // b = (dB/dt) u: yaw' (-x' sin + y' cos), -yaw' (x' cos + y' sin).
        let (dyaw, dx, dy) = (s.u[0], s.u[3], s.u[4]);
        let bias = [dyaw * (-dx * sy + dy * cy), -dyaw * (dx * cy + dy * sy)];
        assert_relative_eq!(num.constraint_bias[..], bias[..], epsilon = TOL, max_relative = TOL);
        let (acc, lam) = num.reduce();
        let want = disc_closed_form(s);
        assert_relative_eq!(acc[..], want.accelerations[..], epsilon = 1e-9, max_relative = 1e-9);
        assert_relative_eq!(lam[..], want.friction[..], epsilon = 1e-9, max_relative = 1e-9);
        out.push(acc);
    }
    out
}

#[test]
fn rolling_disc_random_states() {
    let mut rng = Rng::new(10);
    let states: Vec<State> = (0..8)
        .map(|_| {
            let params = disc_params(&mut rng);
            let q = [rng.uniform(-PI, PI), rng.uniform(-1.2, 1.2), rng.uniform(-PI, PI)];
            let xy = [rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)];
            let rates = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), rng.uniform(-10.0, 10.0)];
            disc_state(params, q, xy, rates)
        })
        .collect();
    check_rolling_disc(&states);
}

#[test]
fn rolling_disc_upright_rolling_straight_is_steady() {
    let params = vec![("m", 2.0), ("r", 0.5), ("g", 9.81), ("id", 0.125), ("ia", 0.25)];
    let s = disc_state(params, [0.4, 0.0, 1.0], [0.0, 0.0], [0.0, 0.0, 4.0]);
    let acc = &check_rolling_disc(std::slice::from_ref(&s))[0];
    assert_abs_diff_eq!(acc[..], [0.0; 5][..], epsilon = TOL);
}

/// Steady turning: constant lean with lean' = 0 and yaw rate `yaw'`; the lean equation vanishes when
/// (J + m r^2) w2 w3 = I W2 w3 - m g r sin(lean), which fixes the spin rate. Then every angle's
/// acceleration vanishes (the contact point goes round a circle).
fn check_steady_turn(params: Vec<(&'static str, f64)>, lean: f64, dyaw: f64, detune: f64) -> [f64; 3] {
    let p = |n: &str| params.iter().find(|p| p.0 == n).unwrap().1;
    let (m, r, g, i, j) = (p("m"), p("r"), p("g"), p("id"), p("ia"));
    let (sl, cl) = lean.sin_cos();
    let w3 = dyaw * cl;
    let w2 = (i * dyaw * sl * w3 - m * g * r * sl) / ((j + m * r * r) * w3);
    let dspin = w2 - dyaw * sl + detune;
    let s = disc_state(params, [0.3, lean, -0.7], [1.0, 2.0], [dyaw, 0.0, dspin]);
    let acc = &check_rolling_disc(std::slice::from_ref(&s))[0];
    [acc[0], acc[1], acc[2]]
}

#[test]
fn rolling_disc_steady_turn() {
    let mut rng = Rng::new(11);
    for _ in 0..5 {
        let params = disc_params(&mut rng);
        let lean = rng.uniform(0.1, 0.8) * if rng.uniform(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
        let dyaw = rng.uniform(0.5, 3.0) * if rng.uniform(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
        let steady = check_steady_turn(params.clone(), lean, dyaw, 0.0);
        assert_abs_diff_eq!(steady[..], [0.0; 3][..], epsilon = 1e-9);
        // The check discriminates: a wrong spin rate makes the disc fall or rise.
        let detuned = check_steady_turn(params, lean, dyaw, 0.5);
        assert!(detuned[1].abs() > 1e-3, "detuned lean acceleration {}", detuned[1]);
    }
}

// ---------------------------------------------------------------------------------------------------
// Four-bar linkage, reduced by hand to the crank angle q1 with the kinematic coefficients
// k_i = dq_i/dq1 and k_i' = d^2 q_i/dq1^2 of the loop closure
//   a cos q1 + b cos q2 - c cos q3 - d = 0,  a sin q1 + b sin q2 - c sin q3 = 0.
// Lagrange with T = Meff(q1) q1'^2 / 2: Meff q1'' + C q1'^2 = Q, where
//   Meff = sum m_i |dG_i/dq1|^2 + I_i k_i^2,  C = sum m_i dG_i/dq1 . d^2G_i/dq1^2 + I_i k_i k_i',
//   Q = T - g sum m_i d(G_i . N.y)/dq1.

struct Bars {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    m: [f64; 3],
    g: f64,
    torque: f64,
}

impl Bars {
    fn new(s: &State) -> Bars {
        Bars {
            a: s.p("a"),
            b: s.p("b"),
            c: s.p("c"),
            d: s.p("d"),
            m: [s.p("m1"), s.p("m2"), s.p("m3")],
            g: s.p("g"),
            torque: s.p("T"),
        }
    }

    /// The assembled configuration (q2, q3) for crank angle q1, joint B above the line from A to D:
    /// the intersection of the circles of radius b about A and c about D.
    fn assemble(&self, q1: f64) -> (f64, f64) {
        let (ax, ay) = (self.a * q1.cos(), self.a * q1.sin());
        let (ex, ey) = (self.d - ax, -ay);
        let e = ex.hypot(ey);
        let (ex, ey) = (ex / e, ey / e);
        let along = (self.b * self.b - self.c * self.c + e * e) / (2.0 * e);
        let up = (self.b * self.b - along * along).sqrt();
        let (bx, by) = (ax + along * ex - up * ey, ay + along * ey + up * ex);
        ((by - ay).atan2(bx - ax), by.atan2(bx - self.d))
    }

    fn loop_closure(&self, q: &[f64]) -> [f64; 2] {
        let (a, b, c, d) = (self.a, self.b, self.c, self.d);
        [
            a * q[0].cos() + b * q[1].cos() - c * q[2].cos() - d,
            a * q[0].sin() + b * q[1].sin() - c * q[2].sin(),
        ]
    }

    /// `d(loop closure)/dq`.
    fn jacobian(&self, q: &[f64]) -> Vec<Vec<f64>> {
        let (a, b, c) = (self.a, self.b, self.c);
        vec![
            vec![-a * q[0].sin(), -b * q[1].sin(), c * q[2].sin()],
            vec![a * q[0].cos(), b * q[1].cos(), -c * q[2].cos()],
        ]
    }

    /// `(d/dt jacobian) q'`.
    fn bias(&self, q: &[f64], u: &[f64]) -> [f64; 2] {
        let (a, b, c) = (self.a, self.b, self.c);
        [
            -a * q[0].cos() * u[0] * u[0] - b * q[1].cos() * u[1] * u[1] + c * q[2].cos() * u[2] * u[2],
            -a * q[0].sin() * u[0] * u[0] - b * q[1].sin() * u[1] * u[1] + c * q[2].sin() * u[2] * u[2],
        ]
    }

    /// First and second kinematic coefficients `[1, k2, k3]`, `[0, k2', k3']`.
    fn coefficients(&self, q: &[f64]) -> ([f64; 3], [f64; 3]) {
        let (a, b, c) = (self.a, self.b, self.c);
        let (s1, c1, s2, c2, s3, c3) =
            (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos(), q[2].sin(), q[2].cos());
        let k2 = a * (q[2] - q[0]).sin() / (b * (q[1] - q[2]).sin());
        let k3 = a * (q[1] - q[0]).sin() / (c * (q[1] - q[2]).sin());
        // Second derivative of the loop closure: [[-b s2, c s3], [b c2, -c c3]] [k2'; k3'] = rhs.
        let r1 = a * c1 + b * c2 * k2 * k2 - c * c3 * k3 * k3;
        let r2 = a * s1 + b * s2 * k2 * k2 - c * s3 * k3 * k3;
        let det = b * c * (q[1] - q[2]).sin();
        let dk2 = -c * (r1 * c3 + r2 * s3) / det;
        let dk3 = -b * (r2 * s2 + r1 * c2) / det;
        ([1.0, k2, k3], [0.0, dk2, dk3])
    }

    /// Crank acceleration from the one-degree-of-freedom Lagrangian.
    fn crank_acceleration(&self, q: &[f64], u1: f64) -> f64 {
        let (a, b, c) = (self.a, self.b, self.c);
        let (k, dk) = self.coefficients(q);
        let (s, co): (Vec<f64>, Vec<f64>) = q.iter().map(|x| x.sin_cos()).unzip();
        let dir = |i: usize| [-s[i], co[i]];
        let inward = |i: usize| [-co[i], -s[i]];
        // dG_i/dq1 and d^2 G_i/dq1^2 for the three mass centres.
        let lin = |x: f64, v: [f64; 2], y: f64, w: [f64; 2]| [x * v[0] + y * w[0], x * v[1] + y * w[1]];
        let dg = [
            lin(a / 2.0, dir(0), 0.0, dir(0)),
            lin(a, dir(0), b / 2.0 * k[1], dir(1)),
            lin(c / 2.0 * k[2], dir(2), 0.0, dir(2)),
        ];
        let d2g = [
            lin(a / 2.0, inward(0), 0.0, inward(0)),
            {
                let p = lin(a, inward(0), b / 2.0 * k[1] * k[1], inward(1));
                [p[0] - b / 2.0 * dk[1] * s[1], p[1] + b / 2.0 * dk[1] * co[1]]
            },
            lin(c / 2.0 * dk[2], dir(2), c / 2.0 * k[2] * k[2], inward(2)),
        ];
        let inertia = [a, b, c].iter().zip(&self.m).map(|(l, m)| m * l * l / 12.0).collect::<Vec<_>>();
        let dot = |x: [f64; 2], y: [f64; 2]| x[0] * y[0] + x[1] * y[1];
        let meff: f64 = (0..3).map(|i| self.m[i] * dot(dg[i], dg[i]) + inertia[i] * k[i] * k[i]).sum();
        let cc: f64 = (0..3).map(|i| self.m[i] * dot(dg[i], d2g[i]) + inertia[i] * k[i] * dk[i]).sum();
        let q_gen: f64 = self.torque - self.g * (0..3).map(|i| self.m[i] * dg[i][1]).sum::<f64>();
        (q_gen - cc * u1 * u1) / meff
    }
}

fn four_bar_state(rng: &mut Rng, q1: f64) -> State {
    // A Grashof crank-rocker: the crank is the shortest link and s + l < p + q, so it assembles for
    // every crank angle and never reaches a dead point.
    let params = vec![
        ("a", rng.uniform(0.2, 0.3)),
        ("b", rng.uniform(0.8, 1.0)),
        ("c", rng.uniform(0.6, 0.8)),
        ("d", rng.uniform(0.9, 1.0)),
        ("m1", rng.uniform(0.5, 2.0)),
        ("m2", rng.uniform(0.5, 2.0)),
        ("m3", rng.uniform(0.5, 2.0)),
        ("g", rng.uniform(5.0, 12.0)),
    ];
    let inputs = vec![("T", rng.uniform(-2.0, 2.0))];
    let mut s = State { params, inputs, q: vec![q1, 0.0, 0.0], u: vec![0.0; 3] };
    let bars = Bars::new(&s);
    let (q2, q3) = bars.assemble(q1);
    s.q = vec![q1, q2, q3];
    let (k, _) = bars.coefficients(&s.q);
    let u1 = rng.uniform(-5.0, 5.0);
    s.u = k.iter().map(|k| k * u1).collect();
    s
}

fn check_four_bar(states: &[State]) {
    for (s, num) in states.iter().zip(derive_and_eval(systems::four_bar, states)) {
        let bars = Bars::new(s);
        assert_abs_diff_eq!(bars.loop_closure(&s.q)[..], [0.0; 2][..], epsilon = TOL);
        assert_abs_diff_eq!(num.holonomic[..], [0.0; 2][..], epsilon = TOL);
        // B = df_h/dq
        let jacobian = bars.jacobian(&s.q);
        assert_relative_eq!(
            rows(&num.constraint_matrix)[..],
            rows(&jacobian)[..],
            epsilon = TOL,
            max_relative = TOL
        );
        assert_abs_diff_eq!(num.constraint_residual(&s.u)[..], [0.0; 2][..], epsilon = TOL);
        assert_relative_eq!(
            num.constraint_bias[..],
            bars.bias(&s.q, &s.u)[..],
            epsilon = TOL,
            max_relative = TOL
        );
        let (acc, _) = num.reduce();
        let (k, dk) = bars.coefficients(&s.q);
        let dd1 = bars.crank_acceleration(&s.q, s.u[0]);
        let want: Vec<f64> = (0..3).map(|i| k[i] * dd1 + dk[i] * s.u[0] * s.u[0]).collect();
        assert_relative_eq!(acc[..], want[..], epsilon = 1e-9, max_relative = 1e-9);
    }
}

#[test]
fn four_bar_random_states() {
    let mut rng = Rng::new(12);
    let states: Vec<State> = (0..8)
        .map(|_| {
            let q1 = rng.uniform(-PI, PI);
            four_bar_state(&mut rng, q1)
        })
        .collect();
    check_four_bar(&states);
}

#[test]
fn four_bar_f_h_off_the_constraint_surface() {
    // Away from an assembled configuration f_h is the loop-closure gap itself.
    let mut rng = Rng::new(13);
    let mut s = four_bar_state(&mut rng, 0.5);
    s.q = vec![0.5, 0.3, 1.9];
    let num = &derive_and_eval(systems::four_bar, std::slice::from_ref(&s))[0];
    assert_relative_eq!(
        num.holonomic[..],
        Bars::new(&s).loop_closure(&s.q)[..],
        epsilon = TOL,
        max_relative = TOL
    );
}

// ---------------------------------------------------------------------------------------------------
// Linear spring-damper: a particle at (x, y) tied to the origin, F = -(k (rho - L) + c rho') (x, y) / rho.

#[test]
fn spring_particle_random_states() {
    let mut rng = Rng::new(14);
    let states: Vec<State> = (0..8)
        .map(|_| State {
            params: random_params(&mut rng, &["m", "k", "c", "L"], 0.3, 3.0),
            inputs: vec![],
            q: vec![rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)],
            u: vec![rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)],
        })
        .collect();
    for (s, num) in states.iter().zip(derive_and_eval(systems::spring_particle, &states)) {
        let (m, k, c, rest) = (s.p("m"), s.p("k"), s.p("c"), s.p("L"));
        let (x, y) = (s.q[0], s.q[1]);
        let rho = x.hypot(y);
        let drho = (x * s.u[0] + y * s.u[1]) / rho;
        let tension = k * (rho - rest) + c * drho;
        assert_relative_eq!(
            rows(&num.mass_matrix)[..],
            [&[m, 0.0][..], &[0.0, m]][..],
            epsilon = TOL,
            max_relative = TOL
        );
        let want = [-tension * x / rho, -tension * y / rho];
        assert_relative_eq!(num.forcing[..], want[..], epsilon = TOL, max_relative = TOL);
    }
}

// ---------------------------------------------------------------------------------------------------
// Errors in a description: the equation set is refused with the culprit named.

/// A particle free in space at `(q1, q2, q3)` with `u_i = q_i'`, nothing else.
fn free_particle() -> (KanesMethod, Vec<Expr>, Vec<Expr>) {
    let q: Vec<Expr> = (1..=3).map(|i| Expr::dynamic(&format!("q{i}"))).collect();
    let u: Vec<Expr> = (1..=3).map(|i| Expr::dynamic(&format!("u{i}"))).collect();
    let n = ReferenceFrame::new("N");
    let o = Point::new("O");
    o.set_vel(n, Vector::zero());
    let p = o.locate_new("P", Vector::from_components(n, [q[0], q[1], q[2]]));
    let mut kane = KanesMethod::new(n);
    kane.coordinates(&q, &[]).speeds(&u, &[]).particle(Particle::new("P", p, Expr::constant("m")));
    kane.parameters(&[Expr::constant("m")]);
    for i in 0..3 {
        kane.kinematic(q[i], u[i]);
    }
    (kane, q, u)
}

fn check_error(build: impl FnOnce() -> KanesMethod, want: MechanicsError, message: &str) {
    kane::with_new_arena(|| {
        let got = build().equations().map(|_| ()).expect_err("the description should be refused");
        assert_eq!(got, want);
        assert_eq!(got.to_string(), message);
    })
}

#[test]
fn error_constraint_product_of_speeds() {
    check_error(
        || {
            let (mut kane, _, u) = free_particle();
            kane.speeds(&u, &[u[1]]).nonholonomic(u[0] * u[1]);
            kane
        },
        MechanicsError::NonlinearConstraint {
            constraint: "nonholonomic constraint 1".into(),
            speed: "u1".into(),
            other: "u2".into(),
        },
        "nonholonomic constraint 1 is not linear in the speeds: its coefficient of `u1` depends on `u2`",
    );
}

#[test]
fn error_constraint_square_of_a_coordinate_rate() {
    // Written with q1', which the kinematic equations turn into u1.
    check_error(
        || {
            let (mut kane, q, u) = free_particle();
            kane.speeds(&u, &[u[2]]).nonholonomic(q[0].dt().powi(2) + u[2]);
            kane
        },
        MechanicsError::NonlinearConstraint {
            constraint: "nonholonomic constraint 1".into(),
            speed: "u1".into(),
            other: "u1".into(),
        },
        "nonholonomic constraint 1 is not linear in the speeds: its coefficient of `u1` depends on `u1`",
    );
}

#[test]
fn error_names_the_second_constraint() {
    check_error(
        || {
            let (mut kane, _, u) = free_particle();
            kane.speeds(&u, &[u[1], u[2]]).nonholonomic(u[0] - u[1]).nonholonomic(u[2] * u[0].sin());
            kane
        },
        MechanicsError::NonlinearConstraint {
            constraint: "nonholonomic constraint 2".into(),
            speed: "u1".into(),
            other: "u1".into(),
        },
        "nonholonomic constraint 2 is not linear in the speeds: its coefficient of `u1` depends on `u1`",
    );
}

#[test]
fn error_constraint_not_vanishing_with_the_speeds() {
    check_error(
        || {
            let (mut kane, q, u) = free_particle();
            kane.speeds(&u, &[u[0]]).nonholonomic(u[0] + q[1]);
            kane
        },
        MechanicsError::AffineConstraint {
            constraint: "nonholonomic constraint 1".into(),
            remainder: "q2".into(),
        },
        "nonholonomic constraint 1 is not of the form B(q) u = 0: `q2` does not vanish with the speeds",
    );
}

#[test]
fn error_missing_kinematics() {
    check_error(
        || {
            let q: Vec<Expr> = (1..=2).map(|i| Expr::dynamic(&format!("q{i}"))).collect();
            let u: Vec<Expr> = (1..=2).map(|i| Expr::dynamic(&format!("u{i}"))).collect();
            let n = ReferenceFrame::new("N");
            let o = Point::new("O");
            o.set_vel(n, Vector::zero());
            let p = o.locate_new("P", n.x() * q[0] + n.y() * q[1]);
            let mut kane = KanesMethod::new(n);
            kane.coordinates(&q, &[]).speeds(&u, &[]).kinematic(q[0], u[0]).particle(Particle::new(
                "P",
                p,
                Expr::constant("m"),
            ));
            kane
        },
        MechanicsError::MissingKinematics("q2".into()),
        "coordinate `q2` has no kinematic differential equation",
    );
}

#[test]
fn error_undeclared_parameter() {
    check_error(
        || {
            let mut kane = systems::pendulum().kane;
            let [m, l, k, c] = ["m", "l", "k", "c"].map(Expr::constant);
            kane.parameters(&[m, l, k, c]);
            kane
        },
        MechanicsError::UndeclaredSymbol("g".into()),
        "the equations depend on `g`, which is not a declared coordinate, speed, input or parameter",
    );
}

#[test]
fn error_undeclared_input() {
    check_error(
        || {
            let mut kane = systems::pendulum().kane;
            kane.inputs(&[]);
            kane
        },
        MechanicsError::UndeclaredSymbol("T".into()),
        "the equations depend on `T`, which is not a declared coordinate, speed, input or parameter",
    );
}

#[test]
fn error_dependent_speed_count() {
    check_error(
        || {
            let (mut kane, _, u) = free_particle();
            kane.nonholonomic(u[0] - u[1]);
            kane
        },
        MechanicsError::CountMismatch {
            what: "velocity constraints",
            count: 0,
            kind: "speeds",
            constraints: 1,
        },
        "velocity constraints: 0 dependent speeds but 1 constraints",
    );
}

#[test]
fn error_unrelated_frames() {
    kane::with_new_arena(|| {
        let (mut kane, q, _) = free_particle();
        let m = ReferenceFrame::new("M");
        let o = Point::new("O2");
        o.set_vel(kane.frame(), Vector::zero());
        let p = o.locate_new("P2", m.x() * q[0]);
        kane.particle(Particle::new("P2", p, Expr::constant("m")));
        let err = kane.equations().map(|_| ()).expect_err("frames M and N are unrelated");
        assert!(matches!(err, MechanicsError::UnrelatedFrames(_)), "{err:?}");
        assert_eq!(err.to_string(), "frames `M` and `N` are not related by any chain of orientations");
    })
}
