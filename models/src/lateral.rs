//! A lateral force input (Moore 2012, "Lateral Force Input").
//!
//! A force `Fcl` along the ground's `n2` acts at the point `c_l` of the rear frame, at `d4 c1 + d5 c3`
//! from the rear wheel centre (in the frame's mid-plane). Applied 1 m straight above the rear contact
//! point it is the same input as the roll torque `T4`; elsewhere it also steers.

use crate::whipple::Bicycle;
use crate::Component;
use kane::{Derivation, Element, MechanicsError};

/// The `lateral` component.
pub const COMPONENT: Component = Component {
    name: "lateral",
    summary: "a lateral force Fcl along n2 at a point c_l of the rear frame",
    source: "models/src/lateral.rs",
    add,
};

/// Add the lateral force to a bicycle.
pub fn add(bike: &mut Bicycle) -> Result<(), MechanicsError> {
    let sys = &mut bike.system;
    let d4 = sys.add_parameter("d4", "lateral-force point from the rear wheel centre along c1", "m")?;
    let d5 = sys.add_parameter("d5", "lateral-force point from the rear wheel centre along c3", "m")?;
    // BicycleParameters gives the point as `xcl`, `zcl`: from the rear contact in the benchmark frame.
    for (d, axis) in [(d4, 1), (d5, 3)] {
        sys.add_derived(d, Derivation::BenchmarkPoint { x: "xcl".into(), z: "zcl".into(), axis });
    }
    let fcl = sys.add_input("Fcl", "lateral force on the rear frame at c_l, along n2", "N")?;
    let (c, n) = (bike.frames.c, bike.frames.n);
    let point = bike.points.rear_wheel_center.locate_new("cl", d4 * c.x() + d5 * c.z());
    sys.add_element(Element::Force { force: fcl * n.y(), on: point, from: bike.points.origin });
    sys.add_reduced_input(fcl);
    Ok(())
}
