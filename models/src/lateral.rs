//! The Whipple bicycle with a lateral force input (Moore 2012, "Lateral Force Input").
//!
//! A force `Fcl` along the ground's `n2` acts at the point `c_l` of the rear frame, at `d4 c1 + d5 c3`
//! from the rear wheel centre (in the frame's mid-plane). Applied 1 m straight above the rear contact
//! point it is the same input as the roll torque `T4`; elsewhere it also steers.

use crate::whipple::Whipple;
use crate::ModelDescription;
use kane::Load;

/// The `lateral` model of the catalogue.
pub fn model() -> ModelDescription {
    let mut w = Whipple::new();
    let d4 = w.add_parameter("d4", "lateral-force point from the rear wheel centre along c1 [m]");
    let d5 = w.add_parameter("d5", "lateral-force point from the rear wheel centre along c3 [m]");
    let fcl = w.add_input("Fcl", "lateral force on the rear frame at c_l, along n2 [N]");
    let (c, n) = (w.frames.c, w.frames.n);
    let point = w.points.rear_wheel_center.locate_new("cl", d4 * c.x() + d5 * c.z());
    w.loads.push(Load::Force(point, fcl * n.y()));
    w.describe(
        "lateral",
        "The Whipple bicycle with a lateral force Fcl along n2 at a point c_l of the rear frame (Moore 2012).",
        "models/src/lateral.rs",
    )
}
