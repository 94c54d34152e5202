//! The de Lorenzo flexible rider (Moore 2012, "David de Lorenzo extension"; Moore, Peterson et al.
//! 2007).
//!
//! The rear frame carries only the bicycle; the rider is two bodies. The lower body H (legs and
//! hips) leans by the first coordinate (`q9` on the Whipple bicycle) about a longitudinal axis
//! through the foot pivot, `d4` below the rear wheel centre along the frame's nominal vertical; a
//! lateral linear spring-damper (`k9`, `c9`) ties its hip to the seat. The upper body J (torso, arms,
//! head) leans by `q10` relative to the lower body about a longitudinal axis at the hip, `d5` from
//! the foot pivot along `h3` (negative: above), and twists by `q11` about its long axis, each against
//! a torsional spring-damper (`k10`, `c10`; `k11`, `c11`). The rider's frames are the rear frame
//! turned back by `lam`, the nominal pitch, so they are level and upright in the nominal
//! configuration. Torques `T9`, `T10`, `T11` act at the three joints. Every stiffness is multiplied
//! by `stiffness_factor` and every damping by `damping_factor`, so one sweep scales them all.
//!
//! With the 2007 numbers (the `delorenzo` set) the upright rider is unstable at every speed through
//! a real root, the upper body toppling in lean and twist together: its mass centre is `l7` ahead
//! of the twist axis, so gravity couples the twist with the upper body's lean over the ground by
//! `-mj g l7` (-200 N m/rad), against `k11` (20.5) and the lean's net stiffness `k10 + mj g l8`
//! (10.1). The seat spring is not the cause (the root is as fast with a rigid seat). `bfr01 = 1`
//! takes the coupling out of the twist equation (`tests/flexible_rider.rs`).

use crate::whipple::Bicycle;
use crate::Component;
use kane::{Derivation, Element, Expr, Inertia, MechanicsError, ReferenceFrame, RigidBody, Rule};

/// The `flexible_rider` component.
pub const COMPONENT: Component = Component {
    name: "flexible_rider",
    summary: "the de Lorenzo flexible rider: lower body leaning on a foot pivot with a lateral seat spring, upper body leaning and twisting at the hip",
    source: "models/src/flexible_rider.rs",
    add,
};

/// Add the flexible rider to a bicycle whose rear frame is the bicycle alone.
pub fn add(bike: &mut Bicycle) -> Result<(), MechanicsError> {
    let k = bike.next_number();
    let sys = &mut bike.system;
    let (q_lower, _) =
        sys.add_coordinate(&format!("q{k}"), "lower body lean relative to the rear frame", "rad")?;
    let (q_upper, _) =
        sys.add_coordinate(&format!("q{}", k + 1), "upper body lean relative to the lower body", "rad")?;
    let (q_twist, _) =
        sys.add_coordinate(&format!("q{}", k + 2), "upper body twist about its long axis", "rad")?;
    let mut p = |name: &str, doc: &str, unit: &str| sys.add_parameter(name, doc, unit);
    let lam = p("lam", "nominal pitch of the rear frame (steer axis tilt)", "rad")?;
    let d4 = p("d4", "foot pivot from the rear wheel centre, down along the frame's nominal vertical", "m")?;
    let d5 = p("d5", "hip from the foot pivot along h3 (negative: above)", "m")?;
    let l5 = p("l5", "lower body mass centre from the foot pivot along h1", "m")?;
    let l6 = p("l6", "lower body mass centre from the foot pivot along h3", "m")?;
    let l7 = p("l7", "upper body mass centre from the hip along j1", "m")?;
    let l8 = p("l8", "upper body mass centre from the hip along j3", "m")?;
    let mh = p("mh", "lower body mass", "kg")?;
    let mj = p("mj", "upper body mass", "kg")?;
    let ih = [
        p("ih11", "lower body moment of inertia about h1", "kg m^2")?,
        p("ih22", "lower body moment of inertia about h2", "kg m^2")?,
        p("ih33", "lower body moment of inertia about h3", "kg m^2")?,
        p("ih31", "lower body product of inertia in h3, h1", "kg m^2")?,
    ];
    let ij = [
        p("ij11", "upper body moment of inertia about j1", "kg m^2")?,
        p("ij22", "upper body moment of inertia about j2", "kg m^2")?,
        p("ij33", "upper body moment of inertia about j3", "kg m^2")?,
        p("ij31", "upper body product of inertia in j3, j1", "kg m^2")?,
    ];
    let k9 = p("k9", "lateral stiffness of the seat (crotch) spring", "N/m")?;
    let c9 = p("c9", "lateral damping of the seat (crotch) damper", "N s/m")?;
    let k10 = p("k10", "upper body lean stiffness at the hip", "N m/rad")?;
    let c10 = p("c10", "upper body lean damping at the hip", "N m s/rad")?;
    let k11 = p("k11", "upper body twist stiffness", "N m/rad")?;
    let c11 = p("c11", "upper body twist damping", "N m s/rad")?;
    let fk = p("stiffness_factor", "factor on every rider stiffness", "")?;
    let fc = p("damping_factor", "factor on every rider damping", "")?;
    let bfr01 = p(
        "bfr01",
        "1: the upper body's mass centre moves as in the 2007 model BFR_01.AL (fixed in the lean frame about the lower body's mass centre, not twisting), to compare with numbers published from it; 0: exact",
        "",
    )?;
    sys.add_derived(lam, Derivation::NominalPitch);
    let why = "it must be 0 (exact kinematics) or 1 (the 2007 model's kinematic slip)";
    sys.add_rule(bfr01, Rule::OneOf(vec![0.0, 1.0]), why);
    let t_lower = sys.add_input(&format!("T{k}"), "torque on the lower body from the rear frame", "N m")?;
    let t_upper =
        sys.add_input(&format!("T{}", k + 1), "lean torque on the upper body from the lower body", "N m")?;
    let t_twist =
        sys.add_input(&format!("T{}", k + 2), "twist torque on the upper body at the hip", "N m")?;

    let c = bike.frames.c;
    let d = ReferenceFrame::new("D").orient_axis(c, &c.y(), -lam);
    let h = ReferenceFrame::new("H").orient_axis(d, &d.x(), q_lower);
    let i = ReferenceFrame::new("I").orient_axis(h, &h.x(), q_upper);
    let j = ReferenceFrame::new("J").orient_axis(i, &i.z(), q_twist);
    let foot = bike.points.rear_wheel_center.locate_new("dh", d4 * d.z());
    let lower_center = foot.locate_new("ho", l5 * h.x() + l6 * h.z());
    let hip = foot.locate_new("hi", d5 * h.z());
    let upper_center = hip.locate_new("jo", l7 * j.x() + l8 * j.z());
    // BFR_01.AL, the 2007 model the chapter's numbers came from, took this velocity from
    // V2PTS(N,I,HO,JO): as if the mass centre were fixed in the lean frame I about the lower body's
    // mass centre, so the twist does not move it and the lean swings it about the wrong point.
    // `bfr01 = 1` reproduces that (the velocity, hence the partial velocities and the linear
    // model, are BFR_01's); `bfr01 = 0` is the exact kinematics. The twist's partial velocity of the
    // mass centre is then zero: the twist equation loses gravity's lean terms (-mj g l7, which the
    // lean equations keep) and the inertia mj l7^2, and with them the exact model's real root.
    let n = bike.frames.n;
    let exact = upper_center.vel(n)?;
    let slipped = lower_center.vel(n)? + i.ang_vel_in(n)?.cross(&upper_center.pos_from(lower_center)?)?;
    upper_center.set_vel(n, exact.clone() + bfr01 * (slipped - exact));
    // The seat point: on the frame's vertical through the foot pivot, level with the hip, so the
    // spring between it and the hip stays along d2.
    let seat = foot.locate_new("ds", hip.pos_from(foot)?.dot(&d.z())? * d.z());
    let z = Expr::zero();
    let inertia = |f, [xx, yy, zz, zx]: [Expr; 4]| Inertia::new(f, xx, yy, zz, z, z, zx);
    sys.add_body(RigidBody::new("lower body", lower_center, h, mh, inertia(h, ih)));
    sys.add_body(RigidBody::new("upper body", upper_center, j, mj, inertia(j, ij)));

    sys.add_element(Element::LinearSpringDamper {
        stiffness: fk * k9,
        damping: fc * c9,
        direction: d.y(),
        on: hip,
        from: seat,
    });
    let joints = [(q_upper, k10, c10, h.x(), i, h, t_upper), (q_twist, k11, c11, i.z(), j, i, t_twist)];
    for (angle, stiffness, damping, axis, on, from, torque) in joints {
        let (stiffness, damping) = (fk * stiffness, fc * damping);
        sys.add_element(Element::TorsionalSpringDamper {
            stiffness,
            damping,
            angle,
            axis: axis.clone(),
            on,
            from,
        });
        sys.add_element(Element::Torque { torque, axis, on, from });
    }
    sys.add_element(Element::Torque { torque: t_lower, axis: d.x(), on: h, from: c });
    for q in [q_lower, q_upper, q_twist] {
        sys.add_reduced_coordinate(q);
    }
    for t in [t_lower, t_upper, t_twist] {
        sys.add_reduced_input(t);
    }
    Ok(())
}
