//! Mass centres from a body hung as a torsional pendulum in several orientations
//! (BicycleParameters' `com.com_line` and `com.center_of_mass`).
//!
//! In each orientation the pendulum's axis passes through the mass centre; `a` is its perpendicular
//! distance from the body's reference point (positive to the left of the axis, seen from the
//! right) and `alpha` the angle of the head or steer tube to the horizontal. In the benchmark frame
//! (`x` forward, `z` down) the axis is the line `z = slope x + intercept`.

use std::f64::consts::PI;

use super::uncertain::Uncertain;

/// One orientation's pendulum axis in the benchmark frame.
pub(super) struct Line {
    /// The angle from the benchmark `x` axis to the pendulum frame, about `y`: `lam - alpha`.
    pub beta: Uncertain,
    pub slope: Uncertain,
    pub intercept: Uncertain,
}

/// The axis of an orientation: `alpha` in degrees, `a` from the reference point at `(x0, z0)`.
/// The rear frame's reference point is the rear axle `(0, -rR)`, a fork's the front axle
/// `(w, -rF)`, a handlebar's its reference point.
pub(super) fn com_line(
    lam: &Uncertain,
    alpha: &Uncertain,
    a: &Uncertain,
    x0: &Uncertain,
    z0: &Uncertain,
) -> Line {
    let beta = lam - alpha * (PI / 180.0);
    let slope = -beta.tan();
    let intercept = -a / beta.cos() + z0 + x0 * beta.tan();
    Line { beta, slope, intercept }
}

/// The mass centre `(x, z)` as BicycleParameters finds it: not a least-squares point but the mean
/// of the intersections of every pair of lines (for three lines, the centroid of their triangle).
pub(super) fn mass_centre(lines: &[Line]) -> (Uncertain, Uncertain) {
    let mut xs = Vec::new();
    let mut zs = Vec::new();
    for (i, p) in lines.iter().enumerate() {
        for q in &lines[i + 1..] {
            // -slope_p x + z = intercept_p, -slope_q x + z = intercept_q.
            let x = (&p.intercept - &q.intercept) / (&q.slope - &p.slope);
            let z = &p.intercept + &p.slope * &x;
            xs.push(x);
            zs.push(z);
        }
    }
    (Uncertain::mean(&xs), Uncertain::mean(&zs))
}
