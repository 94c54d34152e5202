//! A leaning rider (Moore 2012, "Leaning rider extension").
//!
//! The rider's upper body G is an inverted pendulum hinged to the rear frame on a line that is
//! horizontal in the nominal configuration, `d4` below the rear wheel centre (negative: above), at
//! `-d4 sin(lam) c1 + d4 cos(lam) c3`, where `lam` is the nominal pitch (the steer axis tilt). G is
//! the rear frame turned back by `lam` about `c2`, then leaned by the next coordinate (`q9` on the
//! Whipple bicycle) about its 1-axis; its mass centre is at `l5 g1 + l6 g3` from the hinge. Between G
//! and the rear frame act the rider's lean torque `T9` and a passive spring-damper `k9`, `c9`.

use crate::whipple::Bicycle;
use crate::Component;
use kane::{Derivation, Element, Expr, Inertia, MechanicsError, ReferenceFrame, RigidBody};

/// The `lean` component.
pub const COMPONENT: Component = Component {
    name: "lean",
    summary: "the rider's upper body leaning on a hinge with a passive spring-damper",
    source: "models/src/lean.rs",
    add,
};

/// Add the leaning upper body to a bicycle.
pub fn add(bike: &mut Bicycle) -> Result<(), MechanicsError> {
    let k = bike.next_number();
    let sys = &mut bike.system;
    let (q, _) =
        sys.add_coordinate(&format!("q{k}"), "upper body lean angle relative to the rear frame", "rad")?;
    let d4 =
        sys.add_parameter("d4", "distance from the rear wheel centre down to the lean hinge line", "m")?;
    let l5 = sys.add_parameter("l5", "upper body mass centre from the hinge along g1", "m")?;
    let l6 = sys.add_parameter("l6", "upper body mass centre from the hinge along g3", "m")?;
    let lam = sys.add_parameter("lam", "nominal pitch of the rear frame (steer axis tilt)", "rad")?;
    sys.add_derived(lam, Derivation::NominalPitch);
    let mg = sys.add_parameter("mg", "upper body mass", "kg")?;
    let ig11 = sys.add_parameter("ig11", "upper body moment of inertia about g1", "kg m^2")?;
    let ig22 = sys.add_parameter("ig22", "upper body moment of inertia about g2", "kg m^2")?;
    let ig33 = sys.add_parameter("ig33", "upper body moment of inertia about g3", "kg m^2")?;
    let ig31 = sys.add_parameter("ig31", "upper body product of inertia in g3, g1", "kg m^2")?;
    let k9 = sys.add_parameter("k9", "passive lean stiffness", "N m/rad")?;
    let c9 = sys.add_parameter("c9", "passive lean damping", "N m s/rad")?;
    let torque =
        sys.add_input(&format!("T{k}"), "rider's lean torque on the upper body from the rear frame", "N m")?;

    let c = bike.frames.c;
    let upright = ReferenceFrame::new("Cl").orient_axis(c, &c.y(), -lam);
    let g = ReferenceFrame::new("G").orient_axis(upright, &upright.x(), q);
    let hinge =
        bike.points.rear_wheel_center.locate_new("cg", -(d4 * lam.sin()) * c.x() + d4 * lam.cos() * c.z());
    let center = hinge.locate_new("go", l5 * g.x() + l6 * g.z());
    let z = Expr::zero();
    sys.add_body(RigidBody::new("upper body", center, g, mg, Inertia::new(g, ig11, ig22, ig33, z, z, ig31)));
    sys.add_element(Element::Torque { torque, axis: g.x(), on: g, from: c });
    sys.add_reduced_coordinate(q);
    sys.add_reduced_input(torque);
    sys.add_element(Element::TorsionalSpringDamper {
        stiffness: k9,
        damping: c9,
        angle: q,
        axis: g.x(),
        on: g,
        from: c,
    });
    Ok(())
}
