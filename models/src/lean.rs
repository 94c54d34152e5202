//! The Whipple bicycle with a leaning rider (Moore 2012, "Leaning rider extension").
//!
//! The rider's upper body G is an inverted pendulum hinged to the rear frame on a line that is
//! horizontal in the nominal configuration, `d4` below the rear wheel centre (negative: above), at
//! `-d4 sin(lam) c1 + d4 cos(lam) c3`, where `lam` is the nominal pitch (the steer axis tilt). G is
//! the rear frame turned back by `lam` about `c2`, then leaned by `q9` about its 1-axis; its mass
//! centre is at `l5 g1 + l6 g3` from the hinge. Between G and the rear frame act the rider's lean
//! torque `T9` and a passive spring-damper `-(k9 q9 + c9 u9)`.

use crate::whipple::Whipple;
use crate::ModelDescription;
use kane::{Expr, Inertia, Load, ReferenceFrame, RigidBody};

/// The `lean` model of the catalogue.
pub fn model() -> ModelDescription {
    let mut w = Whipple::new();
    let (q9, u9) = w.add_coordinate("q9", "upper body lean angle relative to the rear frame [rad]");
    let d4 = w.add_parameter("d4", "distance from the rear wheel centre down to the lean hinge line [m]");
    let l5 = w.add_parameter("l5", "upper body mass centre from the hinge along g1 [m]");
    let l6 = w.add_parameter("l6", "upper body mass centre from the hinge along g3 [m]");
    let lam = w.add_parameter("lam", "nominal pitch of the rear frame (steer axis tilt) [rad]");
    let mg = w.add_parameter("mg", "upper body mass [kg]");
    let ig11 = w.add_parameter("ig11", "upper body moment of inertia about g1 [kg m^2]");
    let ig22 = w.add_parameter("ig22", "upper body moment of inertia about g2 [kg m^2]");
    let ig33 = w.add_parameter("ig33", "upper body moment of inertia about g3 [kg m^2]");
    let ig31 = w.add_parameter("ig31", "upper body product of inertia in g3, g1 [kg m^2]");
    let k9 = w.add_parameter("k9", "passive lean stiffness [N m/rad]");
    let c9 = w.add_parameter("c9", "passive lean damping [N m s/rad]");
    let t9 = w.add_input("T9", "rider's lean torque on the upper body from the rear frame [N m]");

    let c = w.frames.c;
    let upright = ReferenceFrame::new("Cl").orient_simple(c, 2, -lam);
    let g = ReferenceFrame::new("G").orient_simple(upright, 1, q9);
    let hinge =
        w.points.rear_wheel_center.locate_new("cg", -(d4 * lam.sin()) * c.x() + d4 * lam.cos() * c.z());
    let center = hinge.locate_new("go", l5 * g.x() + l6 * g.z());
    let z = Expr::zero();
    w.add_body(RigidBody::new("upper body", center, g, mg, Inertia::new(g, ig11, ig22, ig33, z, z, ig31)));
    let torque = t9 - k9 * q9 - c9 * u9;
    w.loads.push(Load::Torque(g, torque * g.x()));
    w.loads.push(Load::Torque(c, -(torque * g.x())));
    w.spring_energy.push(Expr::rational(1, 2) * k9 * q9 * q9);
    w.describe(
        "lean",
        "The Whipple bicycle with the rider's upper body leaning on a hinge with a passive spring-damper (Moore 2012).",
        "models/src/lean.rs",
    )
}
