//! The Whipple bicycle in Moore's (2012) formulation, built on `kane::System`.
//!
//! Frames: N (ground, `n3` down), A (yaw `q3` about `n3`), B (roll `q4` about `a1`), C (rear frame,
//! pitch `q5` about `b2`; `c3` lies along the steer axis), D (rear wheel, `q6` about `c2`), E (front
//! frame, steer `q7` about `c3`), F (front wheel, `q8` about `e2`). The rear contact point is at
//! `q1 n1 + q2 n2`. Both knife-edge wheels roll without slip (four nonholonomic constraints) and the
//! front wheel touches the ground (one holonomic constraint, pitch `q5` dependent). Inputs: roll torque
//! `T4` (on the rear frame from the ground), rear wheel torque `T6` and steer torque `T7`.
//!
//! [`Bicycle::new`] exposes every frame and point, so the chapter's extensions (see `crate::COMPONENTS`)
//! add themselves to it without touching this file.

use kane::{
    Element, Expr, Inertia, MechanicsError, ModelDescription, Point, ReferenceFrame, RigidBody, Rule, System,
};

/// The Whipple bicycle under construction: the `kane` system with the bicycle's frames and points,
/// ready for extensions to add coordinates, bodies, elements and constraints to.
pub struct Bicycle {
    /// The model being built.
    pub system: System,
    /// Ground, yaw, roll, rear frame, rear wheel, front frame, front wheel.
    pub frames: Frames,
    /// Named points.
    pub points: Points,
    /// The coordinates `q1..q8` and speeds `u1..u8`, in order.
    pub coordinates: [Expr; 8],
    /// See [`Bicycle::coordinates`].
    pub speeds: [Expr; 8],
    /// The knife edges' lateral no-slip constraints, rear and front (the contact velocity of each
    /// wheel along `a2`), for a tyre contact to take back.
    pub lateral_no_slip: [Expr; 2],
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

/// Moore's Whipple parameters with their meaning and unit.
pub const PARAMETERS: [(&str, &str, &str); 26] = [
    ("rf", "front wheel radius", "m"),
    ("rr", "rear wheel radius", "m"),
    ("d1", "perpendicular distance from the steer axis to the rear wheel centre", "m"),
    ("d2", "distance along the steer axis between the rear and front offset lines", "m"),
    ("d3", "perpendicular distance from the steer axis to the front wheel centre", "m"),
    ("l1", "rear frame mass centre from the rear wheel centre along c1", "m"),
    ("l2", "rear frame mass centre from the rear wheel centre along c3", "m"),
    ("l3", "front frame mass centre from the front wheel centre along e1", "m"),
    ("l4", "front frame mass centre from the front wheel centre along e3", "m"),
    ("mc", "rear frame mass", "kg"),
    ("md", "rear wheel mass", "kg"),
    ("me", "front frame mass", "kg"),
    ("mf", "front wheel mass", "kg"),
    ("ic11", "rear frame moment of inertia about c1", "kg m^2"),
    ("ic22", "rear frame moment of inertia about c2", "kg m^2"),
    ("ic33", "rear frame moment of inertia about c3", "kg m^2"),
    ("ic31", "rear frame product of inertia in c3, c1", "kg m^2"),
    ("id11", "rear wheel moment of inertia about a diameter", "kg m^2"),
    ("id22", "rear wheel moment of inertia about its axle", "kg m^2"),
    ("ie11", "front frame moment of inertia about e1", "kg m^2"),
    ("ie22", "front frame moment of inertia about e2", "kg m^2"),
    ("ie33", "front frame moment of inertia about e3", "kg m^2"),
    ("ie31", "front frame product of inertia in e3, e1", "kg m^2"),
    ("if11", "front wheel moment of inertia about a diameter", "kg m^2"),
    ("if22", "front wheel moment of inertia about its axle", "kg m^2"),
    ("g", "acceleration due to gravity", "m/s^2"),
];

/// Coordinates with their meaning and unit, in order.
pub const COORDINATES: [(&str, &str, &str); 8] = [
    ("q1", "rear contact point along n1", "m"),
    ("q2", "rear contact point along n2", "m"),
    ("q3", "yaw angle of the rear frame", "rad"),
    ("q4", "roll angle of the rear frame", "rad"),
    ("q5", "pitch angle of the rear frame (dependent)", "rad"),
    ("q6", "rear wheel rotation angle relative to the rear frame", "rad"),
    ("q7", "steer angle", "rad"),
    ("q8", "front wheel rotation angle relative to the front frame", "rad"),
];

/// Inputs with their meaning and unit, in order.
pub const INPUTS: [(&str, &str, &str); 3] = [
    ("T4", "roll torque on the rear frame from the ground", "N m"),
    ("T6", "rear wheel torque from the rear frame", "N m"),
    ("T7", "steer torque from the rear frame on the front frame", "N m"),
];

impl Bicycle {
    /// Build the Whipple bicycle.
    pub fn new() -> Result<Bicycle, MechanicsError> {
        let n = ReferenceFrame::new("N");
        let origin = Point::new("O");
        let mut sys = System::new("whipple", n, origin);
        let mut q = Vec::new();
        let mut u = Vec::new();
        for (name, doc, unit) in COORDINATES {
            let (qi, ui) = if name == "q5" {
                sys.add_dependent_coordinate(name, doc, unit)?
            } else {
                sys.add_coordinate(name, doc, unit)?
            };
            q.push(qi);
            u.push(ui);
        }
        for i in [0, 1, 2, 7] {
            sys.make_speed_dependent(u[i]);
        }
        let mut inputs = Vec::new();
        for (name, doc, unit) in INPUTS {
            inputs.push(sys.add_input(name, doc, unit)?);
        }
        let mut p = std::collections::HashMap::new();
        for (name, doc, unit) in PARAMETERS {
            p.insert(name, sys.add_parameter(name, doc, unit)?);
        }
        let s = |name: &str| p[name];
        let (rf, rr, d1, d2, d3) = (s("rf"), s("rr"), s("d1"), s("d2"), s("d3"));
        let (l1, l2, l3, l4) = (s("l1"), s("l2"), s("l3"), s("l4"));
        let z = Expr::zero();
        for radius in ["rf", "rr"] {
            sys.add_rule(s(radius), Rule::Positive, "a wheel radius must be positive");
        }
        for mass in ["mc", "md", "me", "mf"] {
            sys.add_rule(s(mass), Rule::Positive, "a mass must be positive");
        }
        sys.add_rule(s("g"), Rule::NonNegative, "gravity must not be negative (n3 points down)");

        let a = ReferenceFrame::new("A").orient_axis(n, &n.z(), q[2]);
        let b = ReferenceFrame::new("B").orient_axis(a, &a.x(), q[3]);
        let c = ReferenceFrame::new("C").orient_axis(b, &b.y(), q[4]);
        let d = ReferenceFrame::new("D").orient_axis(c, &c.y(), q[5]);
        let e = ReferenceFrame::new("E").orient_axis(c, &c.z(), q[6]);
        let f = ReferenceFrame::new("F").orient_axis(e, &e.y(), q[7]);

        let rear_contact = origin.locate_new("dn", q[0] * n.x() + q[1] * n.y());
        let rear_wheel_center = rear_contact.locate_new("do", -(rr * b.z()));
        let rear_frame_center = rear_wheel_center.locate_new("co", l1 * c.x() + l2 * c.z());
        let steer_axis_point = rear_wheel_center.locate_new("ce", d1 * c.x());
        let front_wheel_center = steer_axis_point.locate_new("fo", d2 * c.z() + d3 * e.x());
        let front_frame_center = front_wheel_center.locate_new("eo", l3 * e.x() + l4 * e.z());
        // The front contact is rf from the wheel centre along the unit vector in the wheel plane
        // closest to straight down: (a3 - (a3.e2) e2) / sqrt(1 - (a3.e2)^2).
        let a3_e2 = a.z().dot(&e.y())?;
        let down_in_wheel_plane = (a.z() - a3_e2 * e.y()) * (1 - a3_e2 * a3_e2).sqrt().recip();
        let front_contact = front_wheel_center.locate_new("fn", rf * down_in_wheel_plane.clone());
        sys.add_holonomic_constraint(front_contact.pos_from(rear_contact)?.dot(&a.z())?);

        // Rolling without slip: the wheel material points at the contacts have zero velocity.
        let rear_wheel_contact_vel = rear_wheel_center.vel(n)? + d.ang_vel_in(n)?.cross(&(rr * b.z()))?;
        let front_wheel_contact_vel =
            front_wheel_center.vel(n)? + f.ang_vel_in(n)?.cross(&(rf * down_in_wheel_plane))?;
        let mut lateral_no_slip = [z; 2];
        for (v, lateral) in
            [rear_wheel_contact_vel, front_wheel_contact_vel].into_iter().zip(&mut lateral_no_slip)
        {
            sys.add_nonholonomic_constraint(v.dot(&a.x())?);
            *lateral = v.dot(&a.y())?;
            sys.add_nonholonomic_constraint(*lateral);
        }

        sys.set_gravity(s("g") * a.z());
        sys.set_parameter_role("gravity", s("g"));
        let inertia = |frame, xx: &str, yy: &str, zz: &str, zx: Option<&str>| {
            Inertia::new(frame, s(xx), s(yy), s(zz), z, z, zx.map_or(z, s))
        };
        sys.add_body(RigidBody::new(
            "rear frame",
            rear_frame_center,
            c,
            s("mc"),
            inertia(c, "ic11", "ic22", "ic33", Some("ic31")),
        ));
        sys.add_body(RigidBody::new(
            "rear wheel",
            rear_wheel_center,
            d,
            s("md"),
            inertia(c, "id11", "id22", "id11", None),
        ));
        sys.add_body(RigidBody::new(
            "front frame",
            front_frame_center,
            e,
            s("me"),
            inertia(e, "ie11", "ie22", "ie33", Some("ie31")),
        ));
        sys.add_body(RigidBody::new(
            "front wheel",
            front_wheel_center,
            f,
            s("mf"),
            inertia(e, "if11", "if22", "if11", None),
        ));

        let (t4, t6, t7) = (inputs[0], inputs[1], inputs[2]);
        sys.add_element(Element::Torque { torque: t4, axis: a.x(), on: c, from: n });
        sys.add_element(Element::Torque { torque: t6, axis: c.y(), on: d, from: c });
        sys.add_element(Element::Torque { torque: t7, axis: c.z(), on: e, from: c });

        // Where the front wheel touches the ground, across the direction of travel: what a rider
        // steering along a path feeds back (the lateral loop of the manual control model).
        let front_lateral = front_contact.pos_from(origin)?.dot(&n.y())?;
        sys.add_output("front_contact_n2", "front contact point along n2", "m", front_lateral);
        sys.set_output_role("front_lateral", "front_contact_n2");
        let ahead = front_contact.pos_from(rear_contact)?.dot(&n.x())?;
        sys.add_output("front_ahead", "front contact point ahead of the rear contact along n1", "m", ahead);
        sys.set_output_role("front_ahead", "front_ahead");
        sys.set_coordinate_role("lateral", q[1]);
        sys.set_coordinate_role("yaw", q[2]);
        sys.set_coordinate_role("roll", q[3]);
        sys.set_coordinate_role("pitch", q[4]);
        sys.set_coordinate_role("steer", q[6]);
        sys.set_forward_speed(u[5], rr, -1.0);
        sys.set_heading(q[2], u[0], u[1]);
        sys.add_reduced_coordinate(q[3]);
        sys.add_reduced_coordinate(q[6]);
        sys.add_reduced_input(t4);
        sys.add_reduced_input(t7);
        Ok(Bicycle {
            system: sys,
            frames: Frames { n, a, b, c, d, e, f },
            lateral_no_slip,
            coordinates: q.clone().try_into().expect("eight coordinates"),
            speeds: u.clone().try_into().expect("eight speeds"),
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
        })
    }

    /// The number an extension's next coordinate takes: `9` for the first extension's first
    /// coordinate, then `10`, ... (the chapter numbers each extension alone from `q9`).
    pub fn next_number(&self) -> usize {
        self.system.coordinate_count() + 1
    }

    /// A parameter of the bicycle or of an extension already added, by name.
    pub fn parameter(&self, name: &str) -> Result<Expr, MechanicsError> {
        self.system.parameter(name)
    }
}

/// Doc of the `whipple` model.
pub const DOC: &str = "The Carvallo-Whipple bicycle in Moore's (2012) formulation: four rigid bodies, knife-edge wheels rolling without slip.";

/// The `whipple` model: the bicycle alone.
pub fn model() -> Result<ModelDescription, MechanicsError> {
    Bicycle::new()?.system.describe("whipple", DOC, "models/src/whipple.rs")
}
