//! Tyres that slip: each wheel's lateral no-slip constraint replaced by a tyre force at its contact.
//!
//! The rear contact's speeds become the yaw frame's (`q1' = cos q3 u1 - sin q3 u2`,
//! `q2' = sin q3 u1 + cos q3 u2`): `u1` along the heading, `u2` the lateral slip speed. Both
//! lateral constraints are taken back and `u2`, `u3` (yaw rate) become independent; the
//! longitudinal rolling constraints (`u1`, `u8` dependent) and the front contact (`q5`) stay. At
//! each contact the ground pushes the tyre along its lateral ground direction (rear `a2`; front
//! `g2 = a3 x g1`, `g1 = unit(e2 x a3)` the wheel's heading) and twists the wheel about the
//! downward `a3`. A force at the geometric contact is exact: the wheel's material point there moves
//! differently only along the heading.
//!
//! The law is linear, per unit normal load, with first-order relaxation (Pacejka's transient slip):
//! the relaxed slip `alpha` of each tyre is a state with `sigma alpha' = v_y - v_x alpha` (so it
//! tends to `v_y / v_x`, the tangent of the slip angle, over the relaxation length `sigma`; regular
//! at standstill), the lateral force `Fz (-ca alpha + cg gamma)` and the moment
//! `Fz (cma alpha + cmg gamma)`, the camber `gamma` acting at once (rear `q4`, front
//! `asin(e2 . a3)`). Signs as `bicycle::tyre`: `a2` right, `a3` down, camber positive leaning right.
//! Each contact also takes a lateral force and a moment as inputs (the kick plate's push; a
//! nonlinear law's difference from the linear one). The normal loads are the static balance of the
//! masses declared before this component (so it comes last): `Fz_f = g sum(m x) / w`,
//! `Fz_r = g sum(m) - Fz_f`, `x` each mass centre's distance ahead of the rear contact along `a1`
//! and `w` the front contact's. At the upright motion that is the exact static load; the load
//! transfer of braking and of a steady turn is left out (second order in roll at the upright).
//!
//! `kickplate_tyres` is the same contact with the force and the moment (per unit load) the states,
//! as mechmotum/bicycle-kickplate-model relaxes them (camber lagging too, the moment over its own
//! length `sigmaz`): for comparing with that model by name.

use crate::whipple::Bicycle;
use crate::Component;
use kane::{Element, Expr, MechanicsError, Rule};

/// The `tyres` component.
pub const COMPONENT: Component = Component {
    name: "tyres",
    summary: "tyres that slip: linear tyre forces with relaxation instead of knife-edge lateral contact",
    source: "models/src/tyres.rs",
    add,
};

/// Each tyre's parameters (local name without the wheel's `_r` or `_f`, doc, unit).
pub const TYRE_PARAMETERS: [(&str, &str, &str); 5] = [
    ("ca", "cornering stiffness per unit normal load", "1/rad"),
    ("cg", "camber stiffness per unit normal load", "1/rad"),
    ("cma", "aligning moment stiffness per unit normal load (pneumatic trail times ca)", "m/rad"),
    ("cmg", "camber (twisting) moment stiffness per unit normal load", "m/rad"),
    ("sigma", "relaxation length", "m"),
];

/// The `kickplate_tyres` component: the same contact with the force and moment relaxed as
/// mechmotum/bicycle-kickplate-model@6cc4d65 relaxes them (model.py:407-437), for comparing with
/// it by name.
pub const KICKPLATE_COMPONENT: Component = Component {
    name: "kickplate_tyres",
    summary: "tyres that slip with the force and moment relaxed as the kick-plate model relaxes them",
    source: "models/src/tyres.rs",
    add: add_kickplate,
};

/// How a tyre's force builds up as it rolls.
#[derive(Clone, Copy, PartialEq)]
enum Relaxation {
    /// The relaxed slip is the state (Pacejka's transient slip); camber acts at once.
    Slip,
    /// The force and the moment per unit load are the states, each lagging its steady value
    /// `-ca v_y / v_x + cg gamma`, `cma v_y / v_x + cmg gamma` over its relaxation length,
    /// `(sigma / v_x) f' + f = f_ss` (the kick-plate model's form, camber lagging too), multiplied
    /// through by `v_x` so it is regular at standstill. That model relaxes the force itself at its
    /// tyres' dynamic load; at the upright motion, where the load is constant, the two are one
    /// linear model.
    Forces,
}

/// Add slipping tyres to a bicycle (last: the normal loads count the masses declared so far).
pub fn add(bike: &mut Bicycle) -> Result<(), MechanicsError> {
    add_with(bike, Relaxation::Slip)
}

/// Add tyres relaxed as the kick-plate model relaxes them ([`Relaxation::Forces`]).
pub fn add_kickplate(bike: &mut Bicycle) -> Result<(), MechanicsError> {
    add_with(bike, Relaxation::Forces)
}

fn add_with(bike: &mut Bicycle, relaxation: Relaxation) -> Result<(), MechanicsError> {
    let (n, a, d, e, f) = (bike.frames.n, bike.frames.a, bike.frames.d, bike.frames.e, bike.frames.f);
    let points = bike.points;
    let [q1, q2, q3, q4, ..] = bike.coordinates;
    let [u1, u2, u3, ..] = bike.speeds;
    let lateral_no_slip = bike.lateral_no_slip;
    let sys = &mut bike.system;

    // The rear contact's speeds in the yaw frame, and the lateral constraints taken back.
    sys.set_kinematics(q1, q3.cos() * u1 - q3.sin() * u2)?;
    sys.set_kinematics(q2, q3.sin() * u1 + q3.cos() * u2)?;
    for c in lateral_no_slip {
        sys.remove_nonholonomic_constraint(c)?;
    }
    sys.make_speed_independent(u2);
    sys.make_speed_independent(u3);
    sys.clear_heading();

    // Static normal loads from the masses so far.
    let g = sys.parameter("g")?;
    let (rear, front) = (points.rear_contact, points.front_contact);
    let mut total = Vec::new();
    let mut moment = Vec::new();
    for (point, mass) in sys.masses() {
        total.push(mass);
        moment.push(mass * point.pos_from(rear)?.dot(&a.x())?);
    }
    let wheelbase = front.pos_from(rear)?.dot(&a.x())?;
    let load_front = g * Expr::sum(moment) * wheelbase.recip();
    let load_rear = g * Expr::sum(total) - load_front;

    // Each contact's lateral ground direction, velocity along its heading and lateral direction (the
    // rear contact's are its speeds), camber and wheel.
    let sin_camber_front = a.z().dot(&e.y())?;
    let g1 = e.y().cross(&a.z())? * (1 - sin_camber_front * sin_camber_front).sqrt().recip();
    let g2 = a.z().cross(&g1)?;
    let front_velocity = front.vel(n)?;
    let (front_vx, front_vy) = (front_velocity.dot(&g1)?, front_velocity.dot(&g2)?);
    let contacts = [
        ("r", "rear", rear, d, a.y(), (u1, u2), q4, load_rear),
        ("f", "front", front, f, g2, (front_vx, front_vy), sin_camber_front.asin(), load_front),
    ];
    for (wheel, name, point, frame, lateral, (vx, vy), camber, load) in contacts {
        let mut p = |local: &str, doc: &str, unit: &str| {
            sys.add_parameter(&format!("{local}_{wheel}"), &format!("{name} tyre {doc}"), unit)
        };
        let [ca, cg, cma, cmg, sigma] = TYRE_PARAMETERS.map(|(local, doc, unit)| p(local, doc, unit));
        let (ca, cg, cma, cmg, sigma) = (ca?, cg?, cma?, cmg?, sigma?);
        sys.add_rule(sigma, Rule::Positive, "a relaxation length must be positive");
        sys.add_rule(ca, Rule::NonNegative, "a cornering stiffness must not be negative");
        let force_input = sys.add_input(
            &format!("Fy{wheel}"),
            &format!("lateral force on the {name} tyre at its contact from the ground, to the right"),
            "N",
        )?;
        let moment_input = sys.add_input(
            &format!("Mz{wheel}"),
            &format!("moment on the {name} wheel about the downward vertical from the ground"),
            "N m",
        )?;
        let (force, twist, states) = match relaxation {
            Relaxation::Slip => {
                let slip = sys.add_state(
                    &format!("alpha_{wheel}"),
                    &format!("{name} tyre slip, relaxed: the tangent of its slip angle when steady"),
                    "rad",
                )?;
                sys.set_kinematics(slip, (vy - vx * slip) * sigma.recip())?;
                (load * (cg * camber - ca * slip), load * (cma * slip + cmg * camber), vec![slip])
            }
            Relaxation::Forces => {
                let sigma_z = sys.add_parameter(
                    &format!("sigmaz_{wheel}"),
                    &format!("{name} tyre relaxation length of the moment"),
                    "m",
                )?;
                sys.add_rule(sigma_z, Rule::Positive, "a relaxation length must be positive");
                // Per unit load, so the states are of the size of angles (as the mode names compare
                // them); with the load constant at the upright motion the linear model is the same.
                let doc = |what: &str| format!("{name} tyre {what} per unit load, relaxed");
                let force = sys.add_state(&format!("f_{wheel}"), &doc("lateral force"), "1")?;
                let twist = sys.add_state(&format!("m_{wheel}"), &doc("moment"), "m")?;
                let steady_force = cg * vx * camber - ca * vy;
                let steady_twist = cma * vy + cmg * vx * camber;
                sys.set_kinematics(force, (steady_force - vx * force) * sigma.recip())?;
                sys.set_kinematics(twist, (steady_twist - vx * twist) * sigma_z.recip())?;
                (load * force, load * twist, vec![force, twist])
            }
        };
        sys.add_element(Element::Force {
            force: (force + force_input) * lateral.clone(),
            on: point,
            from: points.origin,
        });
        sys.add_element(Element::Torque { torque: twist + moment_input, axis: a.z(), on: frame, from: n });
        let yaw_rate = frame.ang_vel_in(n)?.dot(&a.z())?;
        let mut output = |what: &str, doc: &str, unit: &str, expr: Expr| {
            sys.add_output(&format!("{what}_{wheel}"), &format!("{name} tyre's {doc}"), unit, expr)
        };
        output("load", "static normal load", "N", load);
        output("camber", "camber angle (leaning right positive)", "rad", camber);
        output("slip_velocity", "contact velocity along its lateral ground direction", "m/s", vy);
        output("heading_velocity", "contact velocity along its heading", "m/s", vx);
        output("wheel_yaw_rate", "wheel's angular velocity about the downward vertical", "rad/s", yaw_rate);
        output("force", "lateral force by the linear law (without the input)", "N", force);
        output("moment", "moment by the linear law (without the input)", "N m", twist);
        for state in states {
            sys.add_reduced_coordinate(state);
        }
        sys.add_reduced_input(force_input);
    }
    sys.add_reduced_speed(u2);
    sys.add_reduced_speed(u3);
    Ok(())
}
