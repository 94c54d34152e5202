//! The Whipple bicycle with a flywheel in the front wheel: the GyroBike (Moore 2012, "Front wheel
//! flywheel").
//!
//! A symmetric rigid body G (mass `mg`, diametral inertia `ig11`, spin inertia `ig22`) has its mass
//! centre at the front wheel centre and spins about the front wheel axis `e2` through `q9`, measured
//! relative to the front wheel; `T9` drives it from the front wheel.

use crate::whipple::Whipple;
use crate::ModelDescription;
use kane::{Inertia, Load, ReferenceFrame, RigidBody};

/// The `gyro` model of the catalogue.
pub fn model() -> ModelDescription {
    let mut w = Whipple::new();
    let (q9, _) = w.add_coordinate("q9", "flywheel angle relative to the front wheel [rad]");
    let mg = w.add_parameter("mg", "flywheel mass [kg]");
    let ig11 = w.add_parameter("ig11", "flywheel moment of inertia about a diameter [kg m^2]");
    let ig22 = w.add_parameter("ig22", "flywheel moment of inertia about its spin axis [kg m^2]");
    let t9 = w.add_input("T9", "torque from the front wheel on the flywheel [N m]");
    let (e, f) = (w.frames.e, w.frames.f);
    let g = ReferenceFrame::new("G").orient_simple(f, 2, q9);
    let center = w.points.front_wheel_center;
    w.add_body(RigidBody::new("flywheel", center, g, mg, Inertia::diagonal(e, ig11, ig22, ig11)));
    w.loads.push(Load::Torque(g, t9 * e.y()));
    w.loads.push(Load::Torque(f, -(t9 * e.y())));
    w.describe(
        "gyro",
        "The Whipple bicycle with a flywheel spinning in the front wheel, the GyroBike (Moore 2012).",
        "models/src/gyro.rs",
    )
}
