//! Points: positions relative to other points, velocities and accelerations in a frame.

use crate::arena;
use crate::error::MechanicsError;
use crate::frame::ReferenceFrame;
use crate::vector::Vector;

/// A point: a small `Copy` id into the current arena's point table.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Point(pub(crate) u32);

#[derive(Clone, Debug)]
pub(crate) struct PointData {
    pub name: String,
    /// The point this one is located from, and the position vector from it.
    pub parent: Option<(Point, Vector)>,
    /// Velocities set explicitly (or by the two-point theorem), per frame.
    pub velocities: Vec<(ReferenceFrame, Vector)>,
}

impl Point {
    /// A new point with no position relative to any other point.
    pub fn new(name: &str) -> Point {
        arena::with_mut(|a| {
            let id = Point(a.points.len() as u32);
            a.points.push(PointData { name: name.to_string(), parent: None, velocities: Vec::new() });
            id
        })
    }

    /// A new point at `offset` from `self`.
    pub fn locate_new(self, name: &str, offset: Vector) -> Point {
        let p = Point::new(name);
        arena::with_mut(|a| a.points[p.0 as usize].parent = Some((self, offset)));
        p
    }

    /// The point's name.
    pub fn name(self) -> String {
        arena::with(|a| a.points[self.0 as usize].name.clone())
    }

    fn data(self) -> PointData {
        arena::with(|a| a.points[self.0 as usize].clone())
    }

    /// Chain of (point, offset from its parent) up to the root point.
    fn ancestors(self) -> Vec<(Point, Vector)> {
        let mut out = Vec::new();
        let mut p = self;
        while let Some((parent, r)) = p.data().parent {
            out.push((p, r));
            p = parent;
        }
        out.push((p, Vector::zero()));
        out
    }

    /// Position of `self` relative to `other`.
    pub fn pos_from(self, other: Point) -> Result<Vector, MechanicsError> {
        let up = self.ancestors();
        let other_up = other.ancestors();
        let common = up
            .iter()
            .map(|x| x.0)
            .find(|p| other_up.iter().any(|y| y.0 == *p))
            .ok_or_else(|| MechanicsError::UnrelatedPoints(self.name(), other.name()))?;
        let sum = |chain: &[(Point, Vector)]| -> Vector {
            chain.iter().take_while(|x| x.0 != common).map(|x| x.1.clone()).sum()
        };
        Ok(sum(&up) - sum(&other_up))
    }

    /// Set the velocity of this point in `frame`.
    pub fn set_vel(self, frame: ReferenceFrame, v: Vector) {
        arena::with_mut(|a| {
            let vs = &mut a.points[self.0 as usize].velocities;
            vs.retain(|x| x.0 != frame);
            vs.push((frame, v));
        })
    }

    /// Velocity in `frame`: the one set explicitly, or the parent's velocity plus the time derivative
    /// of the offset in `frame`.
    pub fn vel(self, frame: ReferenceFrame) -> Result<Vector, MechanicsError> {
        let d = self.data();
        if let Some((_, v)) = d.velocities.iter().find(|x| x.0 == frame) {
            return Ok(v.clone());
        }
        match d.parent {
            Some((parent, r)) => Ok(parent.vel(frame)? + r.dt(frame)?),
            None => Err(MechanicsError::NoVelocity(d.name, frame.name())),
        }
    }

    /// Two-point theorem for `self` and `other` fixed in `body`: `v = v_other + w_body x r`; the
    /// result is also stored as this point's velocity in `frame`.
    pub fn v2pt_theory(
        self,
        other: Point,
        frame: ReferenceFrame,
        body: ReferenceFrame,
    ) -> Result<Vector, MechanicsError> {
        let r = self.pos_from(other)?;
        let v = other.vel(frame)? + body.ang_vel_in(frame)?.cross(&r)?;
        self.set_vel(frame, v.clone());
        Ok(v)
    }

    /// Acceleration in `frame`, the time derivative of the velocity.
    pub fn acc(self, frame: ReferenceFrame) -> Result<Vector, MechanicsError> {
        Ok(self.vel(frame)?.dt(frame)?)
    }
}
