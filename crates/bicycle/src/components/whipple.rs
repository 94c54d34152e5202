//! The Whipple bicycle, the base of every model (`models/src/whipple.rs`): the benchmark set, the
//! rider lumped into the rear frame, the geometry a parameter set must have, and points of the
//! rear frame given in the benchmark frame.

use super::{Component, GeometryCheck, RiderPart};
use crate::params::{benchmark_to_moore, rear_frame_point, ParamError, ParameterSet};
use crate::rider::{BicycleGeometry, Seated};

/// The `whipple` component.
pub struct Whipple;

impl Component for Whipple {
    fn name(&self) -> &'static str {
        "whipple"
    }
    fn chapter_set(&self) -> &'static str {
        "benchmark"
    }
    fn rider(&self) -> RiderPart {
        RiderPart::Seats { set: lumped, how: "the rider lumped into the rear frame" }
    }
    fn geometry_check(&self) -> Option<GeometryCheck> {
        Some(check_geometry)
    }
}

/// The bicycle with the rigid rider lumped into its rear frame.
fn lumped(seated: &Seated, _: &BicycleGeometry) -> ParameterSet {
    benchmark_to_moore(&seated.combined)
}

/// The index of the rear wheel radius among `info`'s parameters: with the pitch, what a rear-frame
/// point given in the benchmark frame ([`rear_frame_point`]) moves with.
pub fn rear_wheel_radius(info: &kane_runtime::ModelInfo) -> Option<usize> {
    info.parameter("rr")
}

/// [`rear_frame_point`] with the rear wheel radius of `set`.
pub fn set_rear_frame_point(set: &ParameterSet, pitch: f64, x: f64, z: f64) -> Result<[f64; 2], ParamError> {
    let rr = set.get("rr").ok_or(ParamError::Missing { set: set.name.clone(), name: "rr".into() })?;
    Ok(rear_frame_point(rr, pitch, x, z))
}

/// Checks the Whipple bicycle's geometry at its nominal pitch `pitch` (the steer axis tilt): the
/// tilt strictly between -pi/2 and pi/2, a positive wheelbase, and both frames' mass centres above
/// the ground. `get` gives a base parameter's value by name.
pub fn check_geometry(get: &dyn Fn(&str) -> f64, pitch: f64) -> Result<(), ParamError> {
    let broken = |why: String| Err(ParamError::Geometry { why });
    if !(pitch.is_finite() && pitch.abs() < std::f64::consts::FRAC_PI_2) {
        return broken(format!(
            "its steer axis tilt (the nominal pitch, from rr, rf, d1, d2, d3) is {pitch:.6} rad, \
             and it must be strictly between -pi/2 and pi/2"
        ));
    }
    let (sin, cos, tan) = (pitch.sin(), pitch.cos(), pitch.tan());
    let (rr, rf) = (get("rr"), get("rf"));
    let (d1, d3) = (get("d1"), get("d3"));
    let wheelbase = (d1 + d3) / cos + (rr - rf) * tan;
    // A wheelbase of zero computes to rounding noise of the lengths it cancels from.
    let noise = 1e-12 * ((d1.abs() + d3.abs()) / cos + (rr + rf) * tan.abs());
    if wheelbase <= noise {
        return broken(format!(
            "its wheelbase (from rr, rf, d1, d3 at the nominal pitch {pitch:.6} rad) is {wheelbase:.6} m, \
             and it must be positive"
        ));
    }
    // Heights along n3 (down): a mass centre above the ground has a negative one.
    let rear = -rr - get("l1") * sin + get("l2") * cos;
    let front = -rf - get("l3") * sin + get("l4") * cos;
    for (height, frame, names) in [(rear, "rear", "rr, l1, l2"), (front, "front", "rf, l3, l4")] {
        if height >= 0.0 {
            return broken(format!(
                "the {frame} frame's mass centre (from {names} at the nominal pitch {pitch:.6} rad) is \
                 {:.6} m below the ground, and it must be above it",
                height
            ));
        }
    }
    Ok(())
}
