//! The Whipple bicycle in Moore's (2012) formulation.
//!
//! Frames: N (ground, `n3` down), A (yaw `q3` about `n3`), B (roll `q4` about `a1`), C (rear frame,
//! pitch `q5` about `b2`; `c3` lies along the steer axis), D (rear wheel, `q6` about `c2`), E (front
//! frame, steer `q7` about `c3`), F (front wheel, `q8` about `e2`). The rear contact point is at
//! `q1 n1 + q2 n2`. Both knife-edge wheels roll without slip (four nonholonomic constraints) and the
//! front wheel touches the ground (one holonomic constraint, pitch `q5` dependent). Inputs: roll torque
//! `T4` (on the rear frame from the ground), rear wheel torque `T6` and steer torque `T7`.
//!
//! [`Whipple::new`] exposes every frame, point and symbol so the chapter's extensions add bodies,
//! coordinates and loads to it instead of copying it.

use crate::ModelDescription;
use kane::{Expr, Inertia, KanesMethod, Load, Point, ReferenceFrame, RigidBody, Vector};

/// Symbols, frames, points and bodies of the Whipple bicycle, ready to be extended: an extension adds
/// coordinates, inputs, parameters, bodies and loads, then calls [`Whipple::describe`].
pub struct Whipple {
    /// Coordinates: `q1..q8`, then any an extension adds.
    pub q: Vec<Expr>,
    /// Speeds `u_i = q_i'`, in the order of `q`.
    pub u: Vec<Expr>,
    /// Dependent coordinates (`q5`) and speeds (`u1, u2, u3, u5, u8`), plus any an extension adds.
    pub dependent: Vec<Expr>,
    /// Inputs: `T4`, `T6`, `T7`, then any an extension adds.
    pub inputs: Vec<Expr>,
    /// Parameters: Moore's Whipple parameters (see [`PARAMETERS`]), then any an extension adds.
    pub p: Vec<Expr>,
    /// Ground, yaw, roll, rear frame, rear wheel, front frame, front wheel.
    pub frames: Frames,
    /// Named points.
    pub points: Points,
    /// Rear frame, rear wheel, front frame, front wheel, then any an extension adds.
    pub bodies: Vec<RigidBody>,
    /// Gravity and the input torques, then any an extension adds.
    pub loads: Vec<Load>,
    /// Holonomic constraints: the front contact point in the ground plane.
    pub holonomic: Vec<Expr>,
    /// No-slip constraints: rear contact along `a1`, `a2`, front contact along `a1`, `a2`.
    pub nonholonomic: Vec<Expr>,
    /// Potential energy of conservative loads other than gravity (springs an extension adds).
    pub spring_energy: Vec<Expr>,
    /// Doc line of every coordinate, speed, input and parameter, by name.
    pub docs: Vec<(String, String)>,
}

/// The Whipple model's reference frames.
#[derive(Clone, Copy)]
pub struct Frames {
    /// Ground (inertial), `n3` pointing down.
    pub n: ReferenceFrame,
    /// Yaw frame.
    pub a: ReferenceFrame,
    /// Roll frame.
    pub b: ReferenceFrame,
    /// Rear frame.
    pub c: ReferenceFrame,
    /// Rear wheel.
    pub d: ReferenceFrame,
    /// Front frame (fork and handlebar).
    pub e: ReferenceFrame,
    /// Front wheel.
    pub f: ReferenceFrame,
}

/// The Whipple model's points.
#[derive(Clone, Copy)]
pub struct Points {
    /// Fixed origin.
    pub origin: Point,
    /// Rear contact point (in the ground plane).
    pub rear_contact: Point,
    /// Rear wheel centre `do`.
    pub rear_wheel_center: Point,
    /// Rear frame mass centre `co`.
    pub rear_frame_center: Point,
    /// Steer axis point `ce` on the rear offset line.
    pub steer_axis_point: Point,
    /// Front wheel centre `fo`.
    pub front_wheel_center: Point,
    /// Front frame mass centre `eo`.
    pub front_frame_center: Point,
    /// Front contact point `fn`.
    pub front_contact: Point,
}

/// Moore's Whipple parameters with their meaning.
pub const PARAMETERS: [(&str, &str); 26] = [
    ("rf", "front wheel radius [m]"),
    ("rr", "rear wheel radius [m]"),
    ("d1", "perpendicular distance from the steer axis to the rear wheel centre [m]"),
    ("d2", "distance along the steer axis between the rear and front offset lines [m]"),
    ("d3", "perpendicular distance from the steer axis to the front wheel centre [m]"),
    ("l1", "rear frame mass centre from the rear wheel centre along c1 [m]"),
    ("l2", "rear frame mass centre from the rear wheel centre along c3 [m]"),
    ("l3", "front frame mass centre from the front wheel centre along e1 [m]"),
    ("l4", "front frame mass centre from the front wheel centre along e3 [m]"),
    ("mc", "rear frame mass [kg]"),
    ("md", "rear wheel mass [kg]"),
    ("me", "front frame mass [kg]"),
    ("mf", "front wheel mass [kg]"),
    ("ic11", "rear frame moment of inertia about c1 [kg m^2]"),
    ("ic22", "rear frame moment of inertia about c2 [kg m^2]"),
    ("ic33", "rear frame moment of inertia about c3 [kg m^2]"),
    ("ic31", "rear frame product of inertia in c3, c1 [kg m^2]"),
    ("id11", "rear wheel moment of inertia about a diameter [kg m^2]"),
    ("id22", "rear wheel moment of inertia about its axle [kg m^2]"),
    ("ie11", "front frame moment of inertia about e1 [kg m^2]"),
    ("ie22", "front frame moment of inertia about e2 [kg m^2]"),
    ("ie33", "front frame moment of inertia about e3 [kg m^2]"),
    ("ie31", "front frame product of inertia in e3, e1 [kg m^2]"),
    ("if11", "front wheel moment of inertia about a diameter [kg m^2]"),
    ("if22", "front wheel moment of inertia about its axle [kg m^2]"),
    ("g", "acceleration due to gravity [m/s^2]"),
];

/// Coordinate docs, in order.
pub const COORDINATES: [(&str, &str); 8] = [
    ("q1", "rear contact point along n1 [m]"),
    ("q2", "rear contact point along n2 [m]"),
    ("q3", "yaw angle of the rear frame [rad]"),
    ("q4", "roll angle of the rear frame [rad]"),
    ("q5", "pitch angle of the rear frame (dependent) [rad]"),
    ("q6", "rear wheel rotation angle relative to the rear frame [rad]"),
    ("q7", "steer angle [rad]"),
    ("q8", "front wheel rotation angle relative to the front frame [rad]"),
];

/// Input docs, in order.
pub const INPUTS: [(&str, &str); 3] = [
    ("T4", "roll torque on the rear frame from the ground [N m]"),
    ("T6", "rear wheel torque from the rear frame [N m]"),
    ("T7", "steer torque from the rear frame on the front frame [N m]"),
];

fn sym(name: &str) -> Expr {
    Expr::constant(name)
}

impl Whipple {
    /// Build the Whipple bicycle.
    pub fn new() -> Whipple {
        let q: Vec<Expr> = (1..=8).map(|i| Expr::dynamic(&format!("q{i}"))).collect();
        let u: Vec<Expr> = (1..=8).map(|i| Expr::dynamic(&format!("u{i}"))).collect();
        let inputs = vec![Expr::dynamic("T4"), Expr::dynamic("T6"), Expr::dynamic("T7")];
        let p: Vec<Expr> = PARAMETERS.iter().map(|(name, _)| sym(name)).collect();
        let s = |name: &str| sym(name);
        let (rf, rr, d1, d2, d3) = (s("rf"), s("rr"), s("d1"), s("d2"), s("d3"));
        let (l1, l2, l3, l4) = (s("l1"), s("l2"), s("l3"), s("l4"));
        let z = Expr::zero();

        let n = ReferenceFrame::new("N");
        let a = ReferenceFrame::new("A").orient_simple(n, 3, q[2]);
        let b = ReferenceFrame::new("B").orient_simple(a, 1, q[3]);
        let c = ReferenceFrame::new("C").orient_simple(b, 2, q[4]);
        let d = ReferenceFrame::new("D").orient_simple(c, 2, q[5]);
        let e = ReferenceFrame::new("E").orient_simple(c, 3, q[6]);
        let f = ReferenceFrame::new("F").orient_simple(e, 2, q[7]);

        let origin = Point::new("O");
        origin.set_vel(n, Vector::zero());
        let rear_contact = origin.locate_new("dn", q[0] * n.x() + q[1] * n.y());
        let rear_wheel_center = rear_contact.locate_new("do", -(rr * b.z()));
        let rear_frame_center = rear_wheel_center.locate_new("co", l1 * c.x() + l2 * c.z());
        let steer_axis_point = rear_wheel_center.locate_new("ce", d1 * c.x());
        let front_wheel_center = steer_axis_point.locate_new("fo", d2 * c.z() + d3 * e.x());
        let front_frame_center = front_wheel_center.locate_new("eo", l3 * e.x() + l4 * e.z());
        // The front contact is rf from the wheel centre along the unit vector in the wheel plane
        // closest to straight down: (a3 - (a3.e2) e2) / sqrt(1 - (a3.e2)^2).
        let a3_e2 = a.z().dot(&e.y()).expect("related frames");
        let down_in_wheel_plane = (a.z() - a3_e2 * e.y()) * (1 - a3_e2 * a3_e2).sqrt().recip();
        let front_contact = front_wheel_center.locate_new("fn", rf * down_in_wheel_plane.clone());

        let holonomic =
            front_contact.pos_from(rear_contact).and_then(|r| Ok(r.dot(&a.z())?)).expect("related");

        // Rolling without slip: the wheel material points at the contacts have zero velocity.
        let rear_wheel_contact_vel = rear_wheel_center.vel(n).expect("velocity")
            + d.ang_vel_in(n).expect("related").cross(&(rr * b.z())).expect("related");
        let front_wheel_contact_vel = front_wheel_center.vel(n).expect("velocity")
            + f.ang_vel_in(n).expect("related").cross(&(rf * down_in_wheel_plane)).expect("related");
        let nonholonomic = vec![
            rear_wheel_contact_vel.dot(&a.x()).expect("related"),
            rear_wheel_contact_vel.dot(&a.y()).expect("related"),
            front_wheel_contact_vel.dot(&a.x()).expect("related"),
            front_wheel_contact_vel.dot(&a.y()).expect("related"),
        ];

        let (mc, md, me, mf) = (s("mc"), s("md"), s("me"), s("mf"));
        let whipple_bodies = vec![
            RigidBody::new(
                "rear frame",
                rear_frame_center,
                c,
                mc,
                Inertia::new(c, s("ic11"), s("ic22"), s("ic33"), z, z, s("ic31")),
            ),
            RigidBody::new(
                "rear wheel",
                rear_wheel_center,
                d,
                md,
                Inertia::diagonal(c, s("id11"), s("id22"), s("id11")),
            ),
            RigidBody::new(
                "front frame",
                front_frame_center,
                e,
                me,
                Inertia::new(e, s("ie11"), s("ie22"), s("ie33"), z, z, s("ie31")),
            ),
            RigidBody::new(
                "front wheel",
                front_wheel_center,
                f,
                mf,
                Inertia::diagonal(e, s("if11"), s("if22"), s("if11")),
            ),
        ];
        let mut docs: Vec<(String, String)> = Vec::new();
        docs.extend(COORDINATES.iter().map(|(n, d)| (n.to_string(), d.to_string())));
        docs.extend(COORDINATES.iter().map(|(n, d)| (n.replace('q', "u"), rate_doc(n, d))));
        docs.extend(INPUTS.iter().map(|(n, d)| (n.to_string(), d.to_string())));
        docs.extend(PARAMETERS.iter().map(|(n, d)| (n.to_string(), d.to_string())));
        let dependent = vec![q[4], u[0], u[1], u[2], u[4], u[7]];
        let mut w = Whipple {
            q,
            u,
            dependent,
            inputs,
            p,
            frames: Frames { n, a, b, c, d, e, f },
            points: Points {
                origin,
                rear_contact,
                rear_wheel_center,
                rear_frame_center,
                steer_axis_point,
                front_wheel_center,
                front_frame_center,
                front_contact,
            },
            bodies: Vec::new(),
            loads: Vec::new(),
            holonomic: vec![holonomic],
            nonholonomic,
            spring_energy: Vec::new(),
            docs,
        };
        for body in whipple_bodies {
            w.add_body(body);
        }
        let (t4, t6, t7) = (w.inputs[0], w.inputs[1], w.inputs[2]);
        w.loads.push(Load::Torque(c, t4 * a.x() - t6 * c.y() - t7 * c.z()));
        w.loads.push(Load::Torque(d, t6 * c.y()));
        w.loads.push(Load::Torque(e, t7 * c.z()));
        w
    }

    /// Add an independent coordinate `name` with its speed (`q9` gives `u9`, `u9 = q9'`).
    pub fn add_coordinate(&mut self, name: &str, doc: &str) -> (Expr, Expr) {
        let speed = name.replacen('q', "u", 1);
        let (q, u) = (Expr::dynamic(name), Expr::dynamic(&speed));
        self.q.push(q);
        self.u.push(u);
        self.docs.push((name.to_string(), doc.to_string()));
        self.docs.push((speed, rate_doc(name, doc)));
        (q, u)
    }

    /// Add a specified input (a force or torque).
    pub fn add_input(&mut self, name: &str, doc: &str) -> Expr {
        let r = Expr::dynamic(name);
        self.inputs.push(r);
        self.docs.push((name.to_string(), doc.to_string()));
        r
    }

    /// Add a parameter.
    pub fn add_parameter(&mut self, name: &str, doc: &str) -> Expr {
        let p = Expr::constant(name);
        self.p.push(p);
        self.docs.push((name.to_string(), doc.to_string()));
        p
    }

    /// Add a rigid body and its weight.
    pub fn add_body(&mut self, body: RigidBody) {
        let weight = body.mass * Expr::constant("g") * self.frames.a.z();
        self.loads.push(Load::Force(body.mass_center, weight));
        self.bodies.push(body);
    }

    /// Derive the equations and describe the model for code generation.
    pub fn describe(&self, name: &'static str, doc: &'static str, source: &'static str) -> ModelDescription {
        let equations = self.kanes_method().equations().unwrap_or_else(|e| panic!("model `{name}`: {e}"));
        ModelDescription {
            name,
            doc,
            source,
            outputs: self.energy_outputs(&equations),
            equations,
            docs: self.docs.clone(),
        }
    }

    /// Potential energy: gravity (heights above the ground plane; `n3` points down, so a mass
    /// centre's height is `-r . n3`) plus the springs of [`Whipple::spring_energy`].
    pub fn potential_energy(&self) -> Expr {
        let (origin, n) = (self.points.origin, self.frames.n);
        let g = Expr::constant("g");
        let gravity = self.bodies.iter().map(|b| {
            let depth =
                b.mass_center.pos_from(origin).and_then(|r| Ok(r.dot(&n.z())?)).expect("related points");
            -(b.mass * g * depth)
        });
        Expr::sum(gravity.chain(self.spring_energy.iter().copied()))
    }

    /// The energies as named outputs, for conservation checks and simulation reports.
    pub fn energy_outputs(&self, equations: &kane::EquationSet) -> Vec<(String, String, Expr)> {
        vec![
            ("kinetic_energy".into(), "kinetic energy of all bodies [J]".into(), equations.kinetic_energy()),
            (
                "potential_energy".into(),
                "potential energy: gravity above the ground plane, and springs [J]".into(),
                self.potential_energy(),
            ),
        ]
    }

    /// Kane's method set up for this bicycle (extensions add to it before deriving).
    pub fn kanes_method(&self) -> KanesMethod {
        let dependent = |list: &[Expr]| -> Vec<Expr> {
            list.iter().copied().filter(|x| self.dependent.contains(x)).collect()
        };
        let mut km = KanesMethod::new(self.frames.n);
        km.coordinates(&self.q, &dependent(&self.q)).speeds(&self.u, &dependent(&self.u));
        for (&q, &u) in self.q.iter().zip(&self.u) {
            km.kinematic(q, u);
        }
        for &f in &self.holonomic {
            km.holonomic(f);
        }
        for &c in &self.nonholonomic {
            km.nonholonomic(c);
        }
        for body in &self.bodies {
            km.body(body.clone());
        }
        for load in &self.loads {
            km.load(load.clone());
        }
        km.inputs(&self.inputs).parameters(&self.p);
        km
    }
}

impl Default for Whipple {
    fn default() -> Self {
        Whipple::new()
    }
}

/// `rate of q4: roll angle ... [rad/s]` from the coordinate's doc.
fn rate_doc(name: &str, doc: &str) -> String {
    format!("rate of {name}: {doc}").replace("[m]", "[m/s]").replace("[rad]", "[rad/s]")
}

/// The `whipple` model of the catalogue.
pub fn model() -> ModelDescription {
    Whipple::new().describe(
        "whipple",
        "The Carvallo-Whipple bicycle in Moore's (2012) formulation: four rigid bodies, knife-edge wheels rolling without slip.",
        "models/src/whipple.rs",
    )
}
