//! The two solids of the model: the stadium solid (a linear loft between two stadia) and the
//! semi-ellipsoid of the head, with their mass, mass centre and principal moments of inertia.
//!
//! The stadium solid's integrals are computed exactly (four-point Gauss-Legendre is exact for the
//! degree-six polynomials in the loft parameter), so circles, cones and prisms need no special case.
//! Yeadon 1990-ii Appendix B, and the yeadon package with it, gives the moment about the solid's
//! x axis (its long, medio-lateral axis) with `4 r t^3 / 3` where the cross-section's second moment
//! is `4 t r^3 / 3`; that breaks the perpendicular-axis theorem for a thin slice. This crate uses the
//! correct term; [`Arithmetic`] reproduces the published one and the package's other slips.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};

use crate::stadium::{Alignment, Stadium};

/// Choices that reproduce the yeadon package's arithmetic where it differs from exact integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Arithmetic {
    /// Use the published `4 r t^3 / 3` term in the moment about x (every yeadon release, 0.8 through
    /// 2.0.1).
    pub yeadon_x_moment: bool,
    /// When the stadium at the solid's origin end is a circle, treat the whole solid as a truncated
    /// cone, ignoring the other end's straight sides (yeadon 0.8-0.95, which set `b = 1` when
    /// `t0 = 0`).
    pub cone_from_circle: bool,
    /// Place the mass centre of a circle-to-circle solid (a truncated cone) at its mirror image about
    /// mid-height (yeadon 1.0-2.0.1: since 2013-02 such solids swap their stadia to avoid `t0 = 0` and
    /// then keep the mass centre measured from the wrong end).
    pub mirrored_cone_center: bool,
}

/// The shape of a solid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A linear loft from the stadium at the solid's origin end (`near`) to the one at the far end.
    StadiumSolid {
        /// The stadium at the end nearer the segment's origin.
        near: Stadium,
        /// The stadium at the other end.
        far: Stadium,
    },
    /// Half an ellipsoid of revolution on a circular base of radius `radius` (the top of the head).
    SemiEllipsoid {
        /// Base radius \[m\].
        radius: f64,
    },
}

/// One of the 40 solids, with its mass properties in its own frame: origin at the centre of the
/// near face, z along the solid away from it, x along the stadia's medio-lateral axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solid {
    /// The yeadon package's name: `s0`..`s7`, `a0`..`a6`, `b0`..`b6`, `j0`..`j8`, `k0`..`k8`.
    pub name: &'static str,
    /// The level the solid starts at, e.g. `hip joint centre`.
    pub label: &'static str,
    /// Shape.
    pub shape: Shape,
    /// Length along the segment axis \[m\].
    pub height: f64,
    /// Density \[kg/m^3\] (after any scaling to the measured total mass).
    pub density: f64,
    /// Mass \[kg\].
    pub mass: f64,
    /// Distance of the mass centre from the near face, along the solid \[m\].
    pub center: f64,
    /// Principal moments about the mass centre, solid axes (x, y, z) \[kg m^2\].
    pub moments: Vector3<f64>,
}

/// Four-point Gauss-Legendre nodes and weights on [0, 1].
const GAUSS: [(f64, f64); 4] = [
    (0.5 - 0.5 * 0.861_136_311_594_052_6, 0.5 * 0.347_854_845_137_453_9),
    (0.5 - 0.5 * 0.339_981_043_584_856_3, 0.5 * 0.652_145_154_862_546_1),
    (0.5 + 0.5 * 0.339_981_043_584_856_3, 0.5 * 0.652_145_154_862_546_1),
    (0.5 + 0.5 * 0.861_136_311_594_052_6, 0.5 * 0.347_854_845_137_453_9),
];

impl Solid {
    /// A stadium solid of height `height` and density `density`.
    pub fn stadium_solid(
        name: &'static str,
        label: &'static str,
        near: Stadium,
        far: Stadium,
        height: f64,
        density: f64,
        arithmetic: Arithmetic,
    ) -> Solid {
        let (r0, r1) = (near.radius, far.radius);
        let (t0, mut t1) = (near.thickness, far.thickness);
        if arithmetic.cone_from_circle && t0 == 0.0 {
            t1 = 0.0;
        }
        // Integrals over the loft parameter s in [0, 1] (z = h s) of the cross-section's area A,
        // s A, s^2 A and its second moments about its own x and y axes and its polar moment.
        let (mut a, mut sa, mut ssa, mut jx, mut jy, mut jz) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for (s, w) in GAUSS {
            let r = r0 + (r1 - r0) * s;
            let t = t0 + (t1 - t0) * s;
            let area = 4.0 * r * t + PI * r * r;
            // Second moments of the section: y^2 over the rectangle 2t x 2r and the two half discs...
            let y2 = if arithmetic.yeadon_x_moment {
                4.0 * r * t.powi(3) / 3.0
            } else {
                4.0 * t * r.powi(3) / 3.0
            } + PI * r.powi(4) / 4.0;
            // ... and x^2, the half discs' centres being t off the axis.
            let x2 = 4.0 * r * t.powi(3) / 3.0
                + PI * r * r * t * t
                + 8.0 * t * r.powi(3) / 3.0
                + PI * r.powi(4) / 4.0;
            let polar =
                4.0 * r * t.powi(3) / 3.0 + PI * r * r * t * t + 4.0 * t * r.powi(3) + PI * r.powi(4) / 2.0;
            a += w * area;
            sa += w * s * area;
            ssa += w * s * s * area;
            jx += w * y2;
            jy += w * x2;
            jz += w * polar;
        }
        let (d, h) = (density, height);
        let mass = d * h * a;
        let mut center = d * h * h * sa / mass;
        let z2 = d * h.powi(3) * ssa - mass * center * center;
        if arithmetic.mirrored_cone_center && t0 == 0.0 && t1 == 0.0 {
            center = h - center;
        }
        let mut moments = Vector3::new(d * h * jx + z2, d * h * jy + z2, d * h * jz);
        if near.alignment == Alignment::AnteroPosterior || far.alignment == Alignment::AnteroPosterior {
            moments.swap_rows(0, 1);
        }
        Solid {
            name,
            label,
            shape: Shape::StadiumSolid { near, far },
            height,
            density,
            mass,
            center,
            moments,
        }
    }

    /// The semi-ellipsoid of base perimeter `perimeter` and height `height`, base at the near face.
    pub fn semi_ellipsoid(
        name: &'static str,
        label: &'static str,
        perimeter: f64,
        height: f64,
        density: f64,
    ) -> Solid {
        let r = perimeter / (2.0 * PI);
        let (d, h) = (density, height);
        let mass = d * 2.0 / 3.0 * PI * r * r * h;
        let transverse = d * PI * (2.0 / 15.0 * r * r * h * (r * r + h * h) - 3.0 / 32.0 * r * r * h.powi(3));
        let axial = d * 4.0 / 15.0 * PI * r.powi(4) * h;
        Solid {
            name,
            label,
            shape: Shape::SemiEllipsoid { radius: r },
            height,
            density,
            mass,
            center: 3.0 / 8.0 * h,
            moments: Vector3::new(transverse, transverse, axial),
        }
    }

    /// The principal inertia about the mass centre as a matrix in the solid's axes.
    pub fn inertia(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&self.moments)
    }

    /// The same solid with its density (and so its mass and inertia) multiplied by `factor`.
    pub fn scaled(self, factor: f64) -> Solid {
        Solid {
            density: self.density * factor,
            mass: self.mass * factor,
            moments: self.moments * factor,
            ..self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cylinder() {
        let c = Stadium::circle(2.0 * PI * 0.1);
        let s = Solid::stadium_solid("x", "x", c, c, 0.5, 1000.0, Arithmetic::default());
        let m = 1000.0 * PI * 0.01 * 0.5;
        assert!((s.mass - m).abs() < 1e-12);
        assert!((s.center - 0.25).abs() < 1e-15);
        let transverse = m * (3.0 * 0.01 + 0.25) / 12.0;
        assert!((s.moments - Vector3::new(transverse, transverse, m * 0.01 / 2.0)).norm() < 1e-12);
    }
}
