//! The test systems, shared by the mechanics tests and the derivation benchmark.
//!
//! Each constructor builds its frames, points, bodies and loads in the current arena and returns the
//! `KanesMethod` description. Symbols are named so a test can get them back by name:
//! `Expr::dynamic("q1")`, `Expr::dynamic("u1")`, `Expr::constant("m")`. Coordinates are `q1..`,
//! speeds `u1..` with `u_i = q_i'` unless the constructor says otherwise.
#![allow(dead_code)]

use kane::{Element, Expr, Inertia, KanesMethod, Load, Particle, Point, ReferenceFrame, RigidBody, Vector};

/// A system ready for `equations()`, with its coordinates and speeds in order.
pub struct System {
    /// The description.
    pub kane: KanesMethod,
    /// Coordinates `q1..`.
    pub q: Vec<Expr>,
    /// Speeds `u1..`.
    pub u: Vec<Expr>,
}

fn constants(names: &[&str]) -> Vec<Expr> {
    names.iter().map(|n| Expr::constant(n)).collect()
}

fn dynamics(prefix: &str, n: usize) -> Vec<Expr> {
    (1..=n).map(|i| Expr::dynamic(&format!("{prefix}{i}"))).collect()
}

/// A fixed point `O` in `n`.
fn origin(n: ReferenceFrame) -> Point {
    let o = Point::new("O");
    o.set_vel(n, Vector::zero());
    o
}

fn gravity(p: Point, m: Expr, g: Expr, down: Vector) -> Load {
    Load::Force(p, down * (m * g))
}

/// Simple pendulum: a particle of mass `m` at distance `l` from a fixed pivot, angle `q1` from the
/// downward vertical (`-N.y`) about `N.z`, gravity `g` along `-N.y`; a torsional spring-damper
/// (`k`, `c`, zero at `q1 = 0`) at the pivot and an applied torque `T` (input) on the rod.
pub fn pendulum() -> System {
    let [m, l, g, k, c] = ["m", "l", "g", "k", "c"].map(Expr::constant);
    let (q, u, torque) = (Expr::dynamic("q1"), Expr::dynamic("u1"), Expr::dynamic("T"));
    let n = ReferenceFrame::new("N");
    let a = ReferenceFrame::new("A").orient_axis(n, &n.z(), q);
    let bob = origin(n).locate_new("P", -(a.y() * l));
    let mut kane = KanesMethod::new(n);
    kane.coordinates(&[q], &[])
        .speeds(&[u], &[])
        .kinematic(q, u)
        .particle(Particle::new("P", bob, m))
        .load(gravity(bob, m, g, -n.y()))
        .load(Load::Torque(a, n.z() * torque))
        .inputs(&[torque])
        .parameters(&[m, l, g, k, c]);
    let spring =
        Element::TorsionalSpringDamper { stiffness: k, damping: c, angle: q, axis: n.z(), on: a, from: n };
    for load in spring.loads().expect("related frames") {
        kane.load(load);
    }
    System { kane, q: vec![q], u: vec![u] }
}

/// What the links of the double pendulum are.
#[derive(Clone, Copy, Debug)]
pub enum Links {
    /// Massless rods with particles `m1`, `m2` at their ends.
    Particles,
    /// Uniform rods of masses `m1`, `m2` (mass centres half way, central inertia `m l^2 / 12`).
    Rods,
}

/// How the second angle is measured.
#[derive(Clone, Copy, Debug)]
pub enum Angles {
    /// Both angles from the downward vertical (second frame oriented from `N`).
    Absolute,
    /// The second angle relative to the first link (second frame oriented from the first).
    Relative,
}

/// Planar double pendulum in the `N.x, N.y` plane, lengths `l1`, `l2`, gravity `g` along `-N.y`, angles
/// about `N.z` measured from the downward vertical.
pub fn double_pendulum(links: Links, angles: Angles) -> System {
    let [m1, m2, l1, l2, g] = ["m1", "m2", "l1", "l2", "g"].map(Expr::constant);
    let q = dynamics("q", 2);
    let u = dynamics("u", 2);
    let n = ReferenceFrame::new("N");
    let a = ReferenceFrame::new("A").orient_axis(n, &n.z(), q[0]);
    let b_parent = match angles {
        Angles::Absolute => n,
        Angles::Relative => a,
    };
    let b = ReferenceFrame::new("B").orient_axis(b_parent, &b_parent.z(), q[1]);
    let o = origin(n);
    let joint = o.locate_new("J", -(a.y() * l1));
    let tip = joint.locate_new("P2", -(b.y() * l2));
    let mut kane = KanesMethod::new(n);
    kane.coordinates(&q, &[])
        .speeds(&u, &[])
        .kinematic(q[0], u[0])
        .kinematic(q[1], u[1])
        .parameters(&[m1, m2, l1, l2, g]);
    match links {
        Links::Particles => {
            kane.particle(Particle::new("P1", joint, m1))
                .particle(Particle::new("P2", tip, m2))
                .load(gravity(joint, m1, g, -n.y()))
                .load(gravity(tip, m2, g, -n.y()));
        }
        Links::Rods => {
            let half = Expr::rational(1, 2);
            let g1 = o.locate_new("G1", -(a.y() * (half * l1)));
            let g2 = joint.locate_new("G2", -(b.y() * (half * l2)));
            let rod = |f: ReferenceFrame, m: Expr, l: Expr| {
                let i = Expr::rational(1, 12) * m * l.powi(2);
                Inertia::diagonal(f, i, Expr::zero(), i)
            };
            kane.body(RigidBody::new("A", g1, a, m1, rod(a, m1, l1)))
                .body(RigidBody::new("B", g2, b, m2, rod(b, m2, l2)))
                .load(gravity(g1, m1, g, -n.y()))
                .load(gravity(g2, m2, g, -n.y()));
        }
    }
    System { kane, q, u }
}

/// A free rigid body about its fixed mass centre, oriented by the body-fixed `sequence` (`"321"` or
/// `"123"`) through `q1, q2, q3`, with body-fixed speeds: `u1, u2, u3` are the components of its
/// angular velocity in its own frame, and `q' = W(q) u` is written out by hand for each sequence.
/// Inertia `ixx, iyy, izz, ixy, iyz, izx` in the body frame, no loads.
pub fn rigid_body(sequence: &str) -> System {
    let p = constants(&["m", "ixx", "iyy", "izz", "ixy", "iyz", "izx"]);
    let q = dynamics("q", 3);
    let u = dynamics("u", 3);
    let n = ReferenceFrame::new("N");
    let b = ReferenceFrame::new("B").orient_body_fixed(n, [q[0], q[1], q[2]], sequence);
    let (s2, c2) = (q[1].sin(), q[1].cos());
    let (s3, c3) = (q[2].sin(), q[2].cos());
    // Inverting w_B = W^-1(q) q' for each sequence (derived by hand, see the tests).
    let rates = match sequence {
        // w = [q3' - q1' s2, q1' c2 s3 + q2' c3, q1' c2 c3 - q2' s3]
        "321" => {
            let t = u[1] * s3 + u[2] * c3;
            [t / c2, u[1] * c3 - u[2] * s3, u[0] + t * s2 / c2]
        }
        // w = [q1' c2 c3 + q2' s3, -q1' c2 s3 + q2' c3, q1' s2 + q3']
        "123" => {
            let t = u[0] * c3 - u[1] * s3;
            [t / c2, u[0] * s3 + u[1] * c3, u[2] - t * s2 / c2]
        }
        _ => panic!("no hand-written kinematics for sequence {sequence}"),
    };
    let inertia = Inertia::new(b, p[1], p[2], p[3], p[4], p[5], p[6]);
    let mut kane = KanesMethod::new(n);
    kane.coordinates(&q, &[])
        .speeds(&u, &[])
        .kinematic(q[0], rates[0])
        .kinematic(q[1], rates[1])
        .kinematic(q[2], rates[2])
        .body(RigidBody::new("B", origin(n), b, p[0], inertia))
        .parameters(&p);
    System { kane, q, u }
}

/// A disc of radius `r` rolling without slip on the horizontal plane `N.x, N.y` (`N.z` up), gravity
/// `g`. Coordinates: `q1` yaw about `N.z` (frame `Y`, heading `Y.x`), `q2` lean about `Y.x` (frame `L`,
/// `L.y` the disc's axle, `L.z` from the contact to the centre), `q3` spin about `L.y` (frame `D`), and
/// `q4, q5` the contact point's `N.x, N.y`. Mass `m`, central moments `id` (diameters) and `ia` (axle).
/// The two rolling constraints (contact material point at rest, components along `Y.x` and `Y.y`) make
/// `u4, u5` dependent.
pub fn rolling_disc() -> System {
    let [m, r, g, id, ia] = ["m", "r", "g", "id", "ia"].map(Expr::constant);
    let q = dynamics("q", 5);
    let u = dynamics("u", 5);
    let n = ReferenceFrame::new("N");
    let y = ReferenceFrame::new("Y").orient_axis(n, &n.z(), q[0]);
    let l = ReferenceFrame::new("L").orient_axis(y, &y.x(), q[1]);
    let d = ReferenceFrame::new("D").orient_axis(l, &l.y(), q[2]);
    let contact = origin(n).locate_new("P", n.x() * q[3] + n.y() * q[4]);
    let centre = contact.locate_new("C", l.z() * r);
    let v_centre = centre.vel(n).expect("centre velocity");
    let w = d.ang_vel_in(n).expect("disc angular velocity");
    let v_contact = v_centre + w.cross(&(-(l.z() * r))).expect("cross");
    let mut kane = KanesMethod::new(n);
    kane.coordinates(&q, &[]).speeds(&u, &[u[3], u[4]]);
    for i in 0..5 {
        kane.kinematic(q[i], u[i]);
    }
    kane.nonholonomic(v_contact.dot(&y.x()).expect("dot"))
        .nonholonomic(v_contact.dot(&y.y()).expect("dot"))
        .body(RigidBody::new("D", centre, d, m, Inertia::diagonal(d, id, ia, id)))
        .load(gravity(centre, m, g, -n.z()))
        .parameters(&[m, r, g, id, ia]);
    System { kane, q, u }
}

/// A planar four-bar linkage of uniform rods: crank `a` pinned at `O`, coupler `b`, rocker `c` pinned at
/// `D = O + d N.x`; absolute angles `q1, q2, q3` about `N.z` from `N.x`. Masses `m1, m2, m3`, gravity `g`
/// along `-N.y`, input torque `T` on the crank. Loop closure (two holonomic constraints) makes `q2, q3`
/// and `u2, u3` dependent.
pub fn four_bar() -> System {
    let p = ["a", "b", "c", "d", "m1", "m2", "m3", "g"].map(Expr::constant);
    let [a, b, c, d, m1, m2, m3, g] = p;
    let torque = Expr::dynamic("T");
    let q = dynamics("q", 3);
    let u = dynamics("u", 3);
    let n = ReferenceFrame::new("N");
    let frames: Vec<ReferenceFrame> = ["A", "B", "C"]
        .iter()
        .zip(&q)
        .map(|(name, &qi)| ReferenceFrame::new(name).orient_axis(n, &n.z(), qi))
        .collect();
    let half = Expr::rational(1, 2);
    let o = origin(n);
    let pin_d = o.locate_new("D", n.x() * d);
    let joint_a = o.locate_new("JA", frames[0].x() * a);
    let joint_b = joint_a.locate_new("JB", frames[1].x() * b);
    let joint_b_rocker = pin_d.locate_new("JB'", frames[2].x() * c);
    let centres = [
        o.locate_new("G1", frames[0].x() * (half * a)),
        joint_a.locate_new("G2", frames[1].x() * (half * b)),
        pin_d.locate_new("G3", frames[2].x() * (half * c)),
    ];
    let gap = joint_b.pos_from(joint_b_rocker).expect("loop");
    let mut kane = KanesMethod::new(n);
    kane.coordinates(&q, &[q[1], q[2]])
        .speeds(&u, &[u[1], u[2]])
        .holonomic(gap.dot(&n.x()).expect("dot"))
        .holonomic(gap.dot(&n.y()).expect("dot"))
        .load(Load::Torque(frames[0], n.z() * torque))
        .inputs(&[torque])
        .parameters(&p);
    for (i, ((&m, &len), &f)) in [m1, m2, m3].iter().zip(&[a, b, c]).zip(&frames).enumerate() {
        let moment = Expr::rational(1, 12) * m * len.powi(2);
        kane.kinematic(q[i], u[i])
            .body(RigidBody::new(
                &format!("bar{}", i + 1),
                centres[i],
                f,
                m,
                Inertia::diagonal(f, Expr::zero(), moment, moment),
            ))
            .load(gravity(centres[i], m, g, -n.y()));
    }
    System { kane, q, u }
}

/// A particle of mass `m` in the plane at `(q1, q2)`, tied to the fixed origin by a linear
/// spring-damper of stiffness `k`, damping `c` and rest length `L`.
pub fn spring_particle() -> System {
    let [m, k, c, rest] = ["m", "k", "c", "L"].map(Expr::constant);
    let q = dynamics("q", 2);
    let u = dynamics("u", 2);
    let n = ReferenceFrame::new("N");
    let o = origin(n);
    let p = o.locate_new("P", n.x() * q[0] + n.y() * q[1]);
    let mut kane = KanesMethod::new(n);
    kane.coordinates(&q, &[])
        .speeds(&u, &[])
        .kinematic(q[0], u[0])
        .kinematic(q[1], u[1])
        .particle(Particle::new("P", p, m))
        .parameters(&[m, k, c, rest]);
    let spring = Element::LengthSpringDamper { stiffness: k, damping: c, rest_length: rest, a: o, b: p };
    for load in spring.loads().expect("related points") {
        kane.load(load);
    }
    System { kane, q, u }
}
