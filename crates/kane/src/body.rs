//! Rigid bodies, particles, inertia dyadics and loads.

use crate::arena::Expr;
use crate::error::MechanicsError;
use crate::frame::{mat_vec, Mat3, ReferenceFrame};
use crate::point::Point;
use crate::vector::Vector;

/// An inertia dyadic, stored as its symmetric matrix in a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Inertia {
    /// The frame the matrix is expressed in.
    pub frame: ReferenceFrame,
    /// `matrix[i][j] = f_i . I . f_j`.
    pub matrix: Mat3,
}

impl Inertia {
    /// The inertia with moments `ixx, iyy, izz` and products `ixy, iyz, izx` in `frame`
    /// (products as the tensor's off-diagonal entries, not their negatives).
    pub fn new(
        frame: ReferenceFrame,
        ixx: Expr,
        iyy: Expr,
        izz: Expr,
        ixy: Expr,
        iyz: Expr,
        izx: Expr,
    ) -> Inertia {
        Inertia { frame, matrix: [[ixx, ixy, izx], [ixy, iyy, iyz], [izx, iyz, izz]] }
    }

    /// Principal moments in `frame`.
    pub fn diagonal(frame: ReferenceFrame, ixx: Expr, iyy: Expr, izz: Expr) -> Inertia {
        let z = Expr::zero();
        Inertia::new(frame, ixx, iyy, izz, z, z, z)
    }

    /// `I . v`, in the inertia's frame.
    pub fn dot(&self, v: &Vector) -> Result<Vector, MechanicsError> {
        let c = v.to_matrix(self.frame)?;
        Ok(Vector::from_components(self.frame, mat_vec(&self.matrix, &c)))
    }
}

/// A rigid body: mass centre, body-fixed frame, mass and central inertia.
#[derive(Clone, Debug)]
pub struct RigidBody {
    /// Name (for messages).
    pub name: String,
    /// Mass centre.
    pub mass_center: Point,
    /// Body-fixed frame.
    pub frame: ReferenceFrame,
    /// Mass.
    pub mass: Expr,
    /// Inertia about the mass centre.
    pub inertia: Inertia,
}

impl RigidBody {
    /// A rigid body.
    pub fn new(
        name: &str,
        mass_center: Point,
        frame: ReferenceFrame,
        mass: Expr,
        inertia: Inertia,
    ) -> RigidBody {
        RigidBody { name: name.to_string(), mass_center, frame, mass, inertia }
    }
}

/// A particle: a point with mass.
#[derive(Clone, Debug)]
pub struct Particle {
    /// Name (for messages).
    pub name: String,
    /// Where it is.
    pub point: Point,
    /// Mass.
    pub mass: Expr,
}

impl Particle {
    /// A particle.
    pub fn new(name: &str, point: Point, mass: Expr) -> Particle {
        Particle { name: name.to_string(), point, mass }
    }
}

/// A force acting at a point or a torque acting on a frame.
#[derive(Clone, Debug)]
pub enum Load {
    /// A force applied at a point.
    Force(Point, Vector),
    /// A torque (couple) applied to a frame.
    Torque(ReferenceFrame, Vector),
}
