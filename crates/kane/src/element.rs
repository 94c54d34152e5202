//! Force elements: actuators and spring-dampers. Each applies its load to one thing and the equal and
//! opposite reaction to the other, and knows its own potential energy, so a model that adds an element
//! cannot forget either.

use crate::arena::Expr;
use crate::body::Load;
use crate::error::MechanicsError;
use crate::frame::ReferenceFrame;
use crate::point::Point;
use crate::vector::Vector;

/// An actuator or a spring-damper between two frames or two points.
#[derive(Clone, Debug)]
pub enum Element {
    /// A torque `torque * axis` on frame `on`, and its reaction on `from`.
    Torque {
        /// Magnitude (an input, or any expression).
        torque: Expr,
        /// Direction.
        axis: Vector,
        /// The frame driven.
        on: ReferenceFrame,
        /// The frame that reacts.
        from: ReferenceFrame,
    },
    /// A force on point `on`, and its reaction at point `from`.
    Force {
        /// The force on `on`.
        force: Vector,
        /// The point driven.
        on: Point,
        /// The point that reacts (a fixed point for a force from the ground).
        from: Point,
    },
    /// A torsional spring-damper about `axis` for the relative angle `angle` of `on` in `from`: the
    /// torque `-(stiffness * angle + damping * angle') * axis` on `on`, the reaction on `from`, and the
    /// potential energy `stiffness * angle^2 / 2`.
    TorsionalSpringDamper {
        /// Stiffness [N m/rad].
        stiffness: Expr,
        /// Damping [N m s/rad].
        damping: Expr,
        /// The relative angle (a coordinate, usually).
        angle: Expr,
        /// The joint axis.
        axis: Vector,
        /// The frame the torque acts on.
        on: ReferenceFrame,
        /// The frame that reacts.
        from: ReferenceFrame,
    },
    /// A linear spring-damper along `direction` (a unit vector) between two points: with the
    /// extension `x = r . direction`, `r` the position of `on` from `from`, the force
    /// `-(stiffness * x + damping * x') * direction` on `on`, the reaction on `from`, and the potential
    /// energy `stiffness * x^2 / 2` (conservative when `r` stays along `direction`, as for a lateral
    /// spring between a seat and a rider).
    LinearSpringDamper {
        /// Stiffness [N/m].
        stiffness: Expr,
        /// Damping [N s/m].
        damping: Expr,
        /// The direction the spring acts along.
        direction: Vector,
        /// The point the force acts on.
        on: Point,
        /// The point that reacts.
        from: Point,
    },
    /// A spring-damper along the line between two points with tension
    /// `stiffness * (l - rest_length) + damping * l'`, `l` their distance, pulling them together; its
    /// potential energy is `stiffness * (l - rest_length)^2 / 2`.
    LengthSpringDamper {
        /// Stiffness [N/m].
        stiffness: Expr,
        /// Damping [N s/m].
        damping: Expr,
        /// Length at which the spring is relaxed.
        rest_length: Expr,
        /// One end.
        a: Point,
        /// The other end.
        b: Point,
    },
}

impl Element {
    /// The loads the element applies: the action and its reaction.
    pub fn loads(&self) -> Result<Vec<Load>, MechanicsError> {
        Ok(match self {
            Element::Torque { torque, axis, on, from } => {
                let t = axis.clone() * *torque;
                vec![Load::Torque(*on, t.clone()), Load::Torque(*from, -t)]
            }
            Element::Force { force, on, from } => {
                vec![Load::Force(*on, force.clone()), Load::Force(*from, -force.clone())]
            }
            Element::TorsionalSpringDamper { stiffness, damping, angle, axis, on, from } => {
                let t = axis.clone() * -(*stiffness * *angle + *damping * angle.dt());
                vec![Load::Torque(*on, t.clone()), Load::Torque(*from, -t)]
            }
            Element::LinearSpringDamper { stiffness, damping, direction, on, from } => {
                let x = on.pos_from(*from)?.dot(direction)?;
                let f = direction.clone() * -(*stiffness * x + *damping * x.dt());
                vec![Load::Force(*on, f.clone()), Load::Force(*from, -f)]
            }
            Element::LengthSpringDamper { stiffness, damping, rest_length, a, b } => {
                let r = b.pos_from(*a)?;
                let length = r.magnitude()?;
                let tension = *stiffness * (length - *rest_length) + *damping * length.dt();
                let unit = r.map(|x| x / length);
                vec![Load::Force(*a, unit.clone() * tension), Load::Force(*b, -(unit * tension))]
            }
        })
    }

    /// The element's potential energy (zero for actuators and dampers).
    pub fn potential_energy(&self) -> Result<Expr, MechanicsError> {
        let half = Expr::rational(1, 2);
        Ok(match self {
            Element::Torque { .. } | Element::Force { .. } => Expr::zero(),
            Element::TorsionalSpringDamper { stiffness, angle, .. } => half * *stiffness * *angle * *angle,
            Element::LinearSpringDamper { stiffness, direction, on, from, .. } => {
                let x = on.pos_from(*from)?.dot(direction)?;
                half * *stiffness * x * x
            }
            Element::LengthSpringDamper { stiffness, rest_length, a, b, .. } => {
                let stretch = b.pos_from(*a)?.magnitude()? - *rest_length;
                half * *stiffness * stretch * stretch
            }
        })
    }
}
