//! A flywheel in the front wheel: the GyroBike (Moore 2012, "Front wheel flywheel").
//!
//! A symmetric rigid body G (mass `mg`, diametral inertia `ig11`, spin inertia `ig22`) has its mass
//! centre at the front wheel centre and spins about the front wheel axis `e2` through the next
//! coordinate (`q9` on the Whipple bicycle), measured relative to the front wheel; the torque `T9`
//! drives it from the front wheel. Its rate is a nominal rate of the operating point.

use crate::whipple::Bicycle;
use crate::Component;
use kane::{Element, Inertia, MechanicsError, ReferenceFrame, RigidBody};

/// The `gyro` component.
pub const COMPONENT: Component = Component {
    name: "gyro",
    summary: "a flywheel spinning in the front wheel, the GyroBike",
    source: "models/src/gyro.rs",
    add,
};

/// Add the flywheel to a bicycle.
pub fn add(bike: &mut Bicycle) -> Result<(), MechanicsError> {
    let k = bike.next_number();
    let sys = &mut bike.system;
    let (q, u) = sys.add_coordinate(&format!("q{k}"), "flywheel angle relative to the front wheel", "rad")?;
    let mg = sys.add_parameter("mg", "flywheel mass", "kg")?;
    let ig11 = sys.add_parameter("ig11", "flywheel moment of inertia about a diameter", "kg m^2")?;
    let ig22 = sys.add_parameter("ig22", "flywheel moment of inertia about its spin axis", "kg m^2")?;
    let torque = sys.add_input(&format!("T{k}"), "torque from the front wheel on the flywheel", "N m")?;
    let (e, f) = (bike.frames.e, bike.frames.f);
    let g = ReferenceFrame::new("G").orient_axis(f, &f.y(), q);
    let center = bike.points.front_wheel_center;
    sys.add_body(RigidBody::new("flywheel", center, g, mg, Inertia::diagonal(e, ig11, ig22, ig11)));
    sys.add_element(Element::Torque { torque, axis: e.y(), on: g, from: f });
    sys.add_nominal_rate(u);
    Ok(())
}
