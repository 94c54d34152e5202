//! Mass, mass centre and inertia of rigid parts, and the rotations that place them.
//!
//! Rotation matrices `R` map a vector expressed in a rotated frame B to the parent frame A:
//! `v_A = R v_B`; an inertia expressed in B is then `R I_B R^T` in A.

use nalgebra::{Matrix3, Vector3};

/// Mass \[kg\], mass centre \[m\] and inertia about the mass centre \[kg m^2\] of a rigid part, in one
/// frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// Mass \[kg\].
    pub mass: f64,
    /// Mass centre \[m\].
    pub center: Vector3<f64>,
    /// Inertia about the mass centre \[kg m^2\].
    pub inertia: Matrix3<f64>,
}

impl MassProperties {
    /// A part with nothing in it (the neutral element of [`combine`](Self::combine)).
    pub fn zero() -> MassProperties {
        MassProperties { mass: 0.0, center: Vector3::zeros(), inertia: Matrix3::zeros() }
    }

    /// The parts taken as one rigid body: total mass, joint mass centre, and the inertia about it
    /// (parallel-axis theorem).
    pub fn combine<'a>(parts: impl IntoIterator<Item = &'a MassProperties>) -> MassProperties {
        let parts: Vec<&MassProperties> = parts.into_iter().collect();
        let mass: f64 = parts.iter().map(|p| p.mass).sum();
        if mass == 0.0 {
            return MassProperties::zero();
        }
        let center = parts.iter().fold(Vector3::zeros(), |acc, p| acc + p.center * p.mass) / mass;
        let inertia = parts.iter().fold(Matrix3::zeros(), |acc, p| acc + p.inertia_about(&center));
        MassProperties { mass, center, inertia }
    }

    /// Inertia about `point` (same frame) by the parallel-axis theorem.
    pub fn inertia_about(&self, point: &Vector3<f64>) -> Matrix3<f64> {
        self.inertia + parallel_axis(self.mass, &(point - self.center))
    }

    /// The same part expressed in a frame where points are `translation + rotation p` and
    /// inertias `rotation I rotation^T`.
    pub fn transformed(&self, rotation: &Matrix3<f64>, translation: &Vector3<f64>) -> MassProperties {
        MassProperties {
            mass: self.mass,
            center: translation + rotation * self.center,
            inertia: rotation * self.inertia * rotation.transpose(),
        }
    }
}

/// The inertia a point mass `mass` at offset `d` adds about the origin: `m (|d|^2 E - d d^T)`.
pub fn parallel_axis(mass: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * mass
}

/// Rotation about x by `angle` (`v_A = R v_B`).
pub fn rot_x(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Rotation about y by `angle`.
pub fn rot_y(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Rotation about z by `angle`.
pub fn rot_z(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Body-fixed x-y-z (1-2-3) rotation: about x by `a`, then the new y by `b`, then the new z by `c`.
pub fn euler_123(a: f64, b: f64, c: f64) -> Matrix3<f64> {
    rot_x(a) * rot_y(b) * rot_z(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Matrix3<f64>, b: &Matrix3<f64>) -> bool {
        (a - b).abs().max() < 1e-14
    }

    #[test]
    fn euler_123_is_the_product_of_simple_rotations() {
        let r = euler_123(0.3, -0.2, 1.1);
        assert!(close(&(r * r.transpose()), &Matrix3::identity()));
        // The third column is the rotated z axis: (s2, -s1 c2, c1 c2).
        let (s1, c1, s2, c2) = (0.3f64.sin(), 0.3f64.cos(), (-0.2f64).sin(), (-0.2f64).cos());
        assert!((r.column(2) - Vector3::new(s2, -s1 * c2, c1 * c2)).norm() < 1e-15);
    }

    #[test]
    fn combining_two_point_masses() {
        let a = MassProperties { mass: 1.0, center: Vector3::new(1.0, 0.0, 0.0), inertia: Matrix3::zeros() };
        let b = MassProperties { mass: 3.0, center: Vector3::new(-1.0, 0.0, 0.0), inertia: Matrix3::zeros() };
        let ab = MassProperties::combine([&a, &b]);
        assert_eq!(ab.mass, 4.0);
        assert!((ab.center - Vector3::new(-0.5, 0.0, 0.0)).norm() < 1e-15);
        // 1 kg at 1.5 m and 3 kg at 0.5 m from the centre: 2.25 + 0.75 = 3 about y and z.
        assert!(close(&ab.inertia, &Matrix3::from_diagonal(&Vector3::new(0.0, 3.0, 3.0))));
    }

    #[test]
    fn transforming_moves_and_rotates() {
        let p = MassProperties {
            mass: 2.0,
            center: Vector3::new(1.0, 2.0, 3.0),
            inertia: Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)),
        };
        let r = rot_z(std::f64::consts::FRAC_PI_2);
        let q = p.transformed(&r, &Vector3::new(0.0, 0.0, 1.0));
        assert!((q.center - Vector3::new(-2.0, 1.0, 4.0)).norm() < 1e-15);
        assert!(close(&q.inertia, &Matrix3::from_diagonal(&Vector3::new(2.0, 1.0, 3.0))));
    }
}
