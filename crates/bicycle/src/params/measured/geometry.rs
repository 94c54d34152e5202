//! Wheel radii, steer axis tilt, wheelbase, trail and the handlebar's reference point, as
//! BicycleParameters' `geometry.calculate_benchmark_geometry` computes them.

use std::f64::consts::PI;

use super::file::Measurements;
use super::uncertain::Uncertain;
use crate::params::error::ParamError;

/// The bicycle's geometry in benchmark terms.
#[allow(non_snake_case)]
pub(super) struct Geometry {
    pub rF: Uncertain,
    pub rR: Uncertain,
    pub lam: Uncertain,
    pub w: Uncertain,
    /// The trail.
    pub c: Uncertain,
}

/// The geometry from the measurements: radii from the rolled distances, then either route A (the
/// wheelbase `w`, head tube angle `gamma` in degrees and fork offset `f` measured directly) or, if
/// there is no `w`, route B (heights and diameters measured on a table, `calculate_abc_geometry`).
#[allow(non_snake_case)]
pub(super) fn geometry(m: &Measurements) -> Result<Geometry, ParamError> {
    let rF = m.get("dF")? / (2.0 * PI * m.get("nF")?);
    let rR = m.get("dR")? / (2.0 * PI * m.get("nR")?);
    let (lam, w, offset) = if m.has("w") {
        let lam = PI / 180.0 * (90.0 - m.get("gamma")?);
        (lam, m.get("w")?.clone(), m.get("f")?.clone())
    } else {
        abc_geometry(m, &rF, &rR)?
    };
    let c = (&rF * lam.sin() - &offset) / lam.cos();
    Ok(Geometry { rF, rR, lam, w, c })
}

/// Route B: the rear wheel's offset `a` from the steer axis, the fork offset `b` and the distance
/// `c` between their feet along the axis, from the table measurements; the tilt solves
/// `sin lam = (rF - rR + c cos lam) / (a + b)`. Returns the tilt, the wheelbase and the fork offset.
///
/// As BicycleParameters does it, the tilt is a new independent variable: its value the root, its
/// standard deviation that of the root finder's starting guess `atan(c / (a + b))`, and it is
/// correlated with none of the measurements it comes from.
#[allow(non_snake_case)]
fn abc_geometry(
    m: &Measurements,
    rF: &Uncertain,
    rR: &Uncertain,
) -> Result<(Uncertain, Uncertain, Uncertain), ParamError> {
    let g = |name| m.get(name);
    let a = g("h1")? + g("h2")? - g("h3")? + g("d1")? / 2.0 - g("d2")? / 2.0;
    let b = g("h4")? - g("d3")? / 2.0 - g("h5")? + g("d4")? / 2.0;
    let d = g("d")? + (g("d2")? + g("d3")?) / 2.0;
    let c = (d.squared() - (&a - &b).squared()).sqrt();
    let guess = (&c / (&a + &b)).atan();
    let root = tilt_root(a.value() + b.value(), c.value(), rF.value() - rR.value(), guess.value());
    let lam = Uncertain::variable(root, guess.std_dev());
    let w = (&a + &b) * lam.cos() + &c * lam.sin();
    Ok((lam, w, b))
}

/// The root of `sin lam - (dr + c cos lam) / ab` near `start`, by Newton's method to round-off
/// (BicycleParameters' secant method stops within 1.4e-14 of it).
fn tilt_root(ab: f64, c: f64, dr: f64, start: f64) -> f64 {
    let mut lam = start;
    for _ in 0..100 {
        let f = lam.sin() - (dr + c * lam.cos()) / ab;
        let df = lam.cos() + c * lam.sin() / ab;
        let step = f / df;
        lam -= step;
        if step.abs() <= 1e-16 * lam.abs().max(1.0) {
            break;
        }
    }
    lam
}

/// Where the handlebar's reference point is (split forks only: `geometry.calculate_l1_l2` and
/// `fwheel_to_handlebar_ref`): `(u1, u2)` back from and up from the front wheel centre, so the point
/// is at `(w - u1, -rF - u2)`.
pub(super) fn handlebar_reference(
    m: &Measurements,
    lam: &Uncertain,
) -> Result<(Uncertain, Uncertain), ParamError> {
    let g = |name| m.get(name);
    let r5 = g("d5")? / 2.0;
    let r6 = g("d6")? / 2.0;
    let l1 = g("h7")? - g("h6")? + &r5 - &r6;
    let l0 = g("l")? - &r5 - &r6;
    let l2 = &l0 * (&l1 / &l0).asin().cos();
    let u1 = &l2 * lam.sin() - &l1 * lam.cos();
    let u2 = &u1 / lam.tan() + &l1 / lam.sin();
    Ok((u1, u2))
}
