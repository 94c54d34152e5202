//! The rider's arms (Moore 2012, "Rider Arms").
//!
//! Four rigid bodies connect the rear frame to the handlebar: right and left upper arms G and I,
//! oriented from the rear frame by body-fixed 1-2-3 rotations (the next coordinates: `q9, q10, q11`
//! and `q13, q14, q15` on the Whipple bicycle), and lower arms H and J, turned from them by simple
//! rotations about their 2-axes at the elbows (`q12`, `q16`). The shoulders are at `(d6, +-d7, d8)`
//! in the rear frame from the rear wheel centre, the grips at `(d9, +-d10, d11)` in the front frame
//! from the front wheel centre (right positive); upper and lower arms are `d12`, `d13` long, with
//! their mass centres `l5`, `l6` along their 3-axes from the shoulder and the elbow, and inertias
//! symmetric about their 3-axes. Eight holonomic constraints make every arm coordinate dependent:
//! each hand is on its grip (three each), and each arm "hangs down", its elbow axis having no
//! component along the roll frame's downward `b3`. The model keeps the Whipple bicycle's three
//! degrees of freedom, with the arms' inertia acting on the steering.

use crate::whipple::Bicycle;
use crate::Component;
use kane::{Inertia, MechanicsError, ReferenceFrame, RigidBody};

/// The `arms` component.
pub const COMPONENT: Component = Component {
    name: "arms",
    summary: "the rider's arms from the shoulders to the handlebar grips",
    source: "models/src/arms.rs",
    add,
};

/// The chapter's starting guesses for the right arm, `q9..q12` (arms_model_numeric_hints); the left
/// arm mirrors them.
const RIGHT_ARM_GUESS: [f64; 4] = [-0.0257, -0.2245, 0.2572, 1.288];

/// Add the arms to a bicycle whose rear frame carries the rest of the rider.
pub fn add(bike: &mut Bicycle) -> Result<(), MechanicsError> {
    let k = bike.next_number();
    let sys = &mut bike.system;
    let mut p = |name: &str, doc: &str, unit: &str| sys.add_parameter(name, doc, unit);
    let d6 = p("d6", "shoulders from the rear wheel centre along c1", "m")?;
    let d7 = p("d7", "shoulders from the rear wheel centre along c2, each side", "m")?;
    let d8 = p("d8", "shoulders from the rear wheel centre along c3", "m")?;
    let d9 = p("d9", "grips from the front wheel centre along e1", "m")?;
    let d10 = p("d10", "grips from the front wheel centre along e2, each side", "m")?;
    let d11 = p("d11", "grips from the front wheel centre along e3", "m")?;
    let d12 = p("d12", "upper arm length, shoulder to elbow", "m")?;
    let d13 = p("d13", "lower arm length, elbow to the hand on the grip", "m")?;
    let l5 = p("l5", "upper arm mass centre from the shoulder along its 3-axis", "m")?;
    let l6 = p("l6", "lower arm mass centre from the elbow along its 3-axis", "m")?;
    let arms = [
        ("right", 1.0, ["mg", "ig11", "ig33"], ["mh", "ih11", "ih33"], ["G", "H"]),
        ("left", -1.0, ["mi", "ii11", "ii33"], ["mj", "ij11", "ij33"], ["I", "J"]),
    ];
    let mut declared = Vec::new();
    for (side, _, upper, lower, _) in arms {
        let mut masses = Vec::new();
        for (names, what) in [(upper, "upper"), (lower, "lower")] {
            masses.push(p(names[0], &format!("{side} {what} arm mass"), "kg")?);
            masses.push(p(
                names[1],
                &format!(
                    "{side} {what} arm moment of inertia about its 1- and 2-axes, through its mass centre"
                ),
                "kg m^2",
            )?);
            masses.push(p(
                names[2],
                &format!("{side} {what} arm moment of inertia about its 3-axis"),
                "kg m^2",
            )?);
        }
        declared.push(masses);
    }
    let (c, e, b) = (bike.frames.c, bike.frames.e, bike.frames.b);
    let (rear, front) = (bike.points.rear_wheel_center, bike.points.front_wheel_center);
    for (n, ((side, sign, _, _, letters), m)) in arms.into_iter().zip(declared).enumerate() {
        let first = k + 4 * n;
        let mut q = Vec::new();
        for (i, what) in ["abduction", "elevation", "rotation"].iter().enumerate() {
            let doc =
                format!("{side} upper arm {what}: body-fixed 1-2-3 angle {} from the rear frame", i + 1);
            q.push(sys.add_dependent_coordinate(&format!("q{}", first + i), &doc, "rad")?.0);
        }
        let doc = format!("{side} elbow angle, lower arm from upper arm about its 2-axis");
        q.push(sys.add_dependent_coordinate(&format!("q{}", first + 3), &doc, "rad")?.0);
        for (i, (&qi, guess)) in q.iter().zip(RIGHT_ARM_GUESS).enumerate() {
            // The left arm mirrors the right: abduction and rotation change sign.
            let mirror = if sign < 0.0 && (i == 0 || i == 2) { -1.0 } else { 1.0 };
            sys.set_guess(qi, mirror * guess);
        }
        let upper = ReferenceFrame::new(letters[0]).orient_body_fixed(c, [q[0], q[1], q[2]], "123");
        let lower = ReferenceFrame::new(letters[1]).orient_axis(upper, &upper.y(), q[3]);
        let shoulder = rear.locate_new(&format!("s_{side}"), d6 * c.x() + sign * d7 * c.y() + d8 * c.z());
        let elbow = shoulder.locate_new(&format!("e_{side}"), d12 * upper.z());
        let hand = elbow.locate_new(&format!("h_{side}"), d13 * lower.z());
        let grip = front.locate_new(&format!("g_{side}"), d9 * e.x() + sign * d10 * e.y() + d11 * e.z());
        let upper_center = shoulder.locate_new(&format!("go_{side}"), l5 * upper.z());
        let lower_center = elbow.locate_new(&format!("ho_{side}"), l6 * lower.z());
        let inertia = |f: ReferenceFrame, i11, i33| Inertia::diagonal(f, i11, i11, i33);
        sys.add_body(RigidBody::new(
            &format!("{side} upper arm"),
            upper_center,
            upper,
            m[0],
            inertia(upper, m[1], m[2]),
        ));
        sys.add_body(RigidBody::new(
            &format!("{side} lower arm"),
            lower_center,
            lower,
            m[3],
            inertia(lower, m[4], m[5]),
        ));
        // The hand on the grip, in rear-frame components; the elbow axis level in the roll frame.
        let miss = hand.pos_from(grip)?;
        for axis in [c.x(), c.y(), c.z()] {
            sys.add_holonomic_constraint(miss.dot(&axis)?);
        }
        sys.add_holonomic_constraint(upper.y().dot(&b.z())?);
    }
    Ok(())
}
