//! The rider's arms (`models/src/arms.rs`): a seated Yeadon rider's four arm segments as the arms,
//! the rest of the rider lumped into the rear frame.

use super::{Component, RiderPart};
use crate::params::{benchmark_to_moore, Benchmark, ParameterSet};
use crate::rider::{ArmsParameters, BicycleGeometry, Seated};

/// The `arms` component.
pub struct Arms;

impl Component for Arms {
    fn name(&self) -> &'static str {
        "arms"
    }
    fn chapter_set(&self) -> &'static str {
        "rigid+jason"
    }
    fn rider(&self) -> RiderPart {
        RiderPart::Seats {
            set: with_arms,
            how: "the arm segments (hand point: knuckles) as the arms, the rest of the rider lumped into the rear frame",
        }
    }
}

/// The armless bicycle and rider, and the arm segments as the arms' parameters.
fn with_arms(seated: &Seated, geometry: &BicycleGeometry) -> ParameterSet {
    let arms = &seated.arms;
    let mut set = benchmark_to_moore(&arms.armless);
    for (name, value, _) in arms_parameters(arms, &geometry.benchmark) {
        set.set(&format!("arms.{name}"), value);
    }
    set
}

/// The arms model's parameters of a seated rider's arms by their names, with what each is, from the formulas of
/// `arms_model_numeric_hints` (arms.py). `bicycle` is the bicycle without rider (for `lam`, `rR`,
/// `rF`, `w`).
pub fn arms_parameters(arms: &ArmsParameters, bicycle: &Benchmark) -> Vec<(&'static str, f64, &'static str)> {
    let (s, c) = bicycle.lam.sin_cos();
    let [shoulder, _] = arms.shoulders;
    let [hand, _] = arms.hands;
    let d11 = (hand.z + bicycle.rF) * c + (hand.x - bicycle.w) * s;
    let (g, h, i, j) = (&arms.right_upper, &arms.right_lower, &arms.left_upper, &arms.left_lower);
    vec![
        (
            "d6",
            shoulder.x * c - shoulder.z * s - bicycle.rR * s,
            "right shoulder from the rear wheel centre along c1 [m]",
        ),
        (
            "d7",
            shoulder.y.abs(),
            "shoulders from the rear wheel centre along -/+c2 (half the shoulder width) [m]",
        ),
        (
            "d8",
            shoulder.x * s + shoulder.z * c + bicycle.rR * c,
            "right shoulder from the rear wheel centre along c3 [m]",
        ),
        (
            "d9",
            (hand.x - bicycle.w - d11 * s) / c,
            "right grip (the hand point) from the front wheel centre along e1 [m]",
        ),
        ("d10", hand.y.abs(), "grips from the front wheel centre along -/+e2 [m]"),
        ("d11", d11, "right grip from the front wheel centre along e3 [m]"),
        ("d12", g.length, "upper arm length, shoulder to elbow [m]"),
        ("d13", h.length, "lower arm length, elbow to the hand point [m]"),
        ("l5", g.center_distance, "upper arm mass centre from the shoulder along g3 [m]"),
        ("l6", h.center_distance, "lower arm mass centre from the elbow along h3 [m]"),
        ("mg", g.mass, "right upper arm mass [kg]"),
        ("mh", h.mass, "right lower arm and hand mass [kg]"),
        ("mi", i.mass, "left upper arm mass [kg]"),
        ("mj", j.mass, "left lower arm and hand mass [kg]"),
        ("ig11", g.symmetric.0, "right upper arm moment about g1 = g2 through its mass centre [kg m^2]"),
        ("ig33", g.symmetric.1, "right upper arm moment about g3 [kg m^2]"),
        ("ih11", h.symmetric.0, "right lower arm moment about h1 = h2 through its mass centre [kg m^2]"),
        ("ih33", h.symmetric.1, "right lower arm moment about h3 [kg m^2]"),
        ("ii11", i.symmetric.0, "left upper arm moment about i1 = i2 through its mass centre [kg m^2]"),
        ("ii33", i.symmetric.1, "left upper arm moment about i3 [kg m^2]"),
        ("ij11", j.symmetric.0, "left lower arm moment about j1 = j2 through its mass centre [kg m^2]"),
        ("ij33", j.symmetric.1, "left lower arm moment about j3 [kg m^2]"),
    ]
}

#[cfg(test)]
#[path = "arms_tests.rs"]
mod tests;
