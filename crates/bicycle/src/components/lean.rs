//! The leaning rider (`models/src/lean.rs`): the Browser with Jason's upper body as the leaning
//! body, and a seated Yeadon rider's upper body above the seat as that body.

use yeadon::{MassProperties, SegmentId};

use super::{Component, RiderPart};
use crate::params::{benchmark_to_moore, ParameterSet};
use crate::rider::{lump_into_rear_frame, BicycleGeometry, Seated};

/// The `lean` component.
pub struct Lean;

impl Component for Lean {
    fn name(&self) -> &'static str {
        "lean"
    }
    fn chapter_set(&self) -> &'static str {
        "browser-jason-lean"
    }
    fn rider(&self) -> RiderPart {
        RiderPart::Seats {
            set: leaning,
            how: "the upper body above the seat as the leaning body, the pelvis and legs lumped into the rear frame",
        }
    }
}

/// The segments the leaning rider's upper body is made of: thorax, chest and head, and the arms.
/// The pelvis and legs stay with the rear frame; the lean hinge is at the seat.
const UPPER_BODY: [SegmentId; 6] =
    [SegmentId::T, SegmentId::C, SegmentId::A1, SegmentId::A2, SegmentId::B1, SegmentId::B2];

/// The pelvis and legs.
const LOWER_BODY: [SegmentId; 5] = [SegmentId::P, SegmentId::J1, SegmentId::J2, SegmentId::K1, SegmentId::K2];

/// The leaning rider's parameters: the hinge at the seat, the upper body as the leaning body G
/// (whose axes are the benchmark axes at zero lean), the pelvis and legs in the rear frame; no
/// passive stiffness or damping (the rider's own, `k9`, `c9`, are the user's to give).
fn leaning(seated: &Seated, geometry: &BicycleGeometry) -> ParameterSet {
    let contacts = &seated.contacts;
    let part =
        |ids: &[SegmentId]| -> MassProperties { contacts.mass_to_benchmark(&seated.human.combine(ids)) };
    let (upper, lower) = (part(&UPPER_BODY), part(&LOWER_BODY));
    let bicycle = &geometry.benchmark;
    let mut set = benchmark_to_moore(&lump_into_rear_frame(bicycle, &lower));
    // The hinge line is horizontal at the seat's height, through the point above the rear wheel
    // centre: d4 below the wheel centre (negative: above).
    let seat_height = -contacts.seat.z;
    let i = upper.inertia;
    let lean = [
        ("d4", bicycle.rR - seat_height),
        ("l5", upper.center.x),
        ("l6", upper.center.z + seat_height),
        ("mg", upper.mass),
        ("ig11", i[(0, 0)]),
        ("ig22", i[(1, 1)]),
        ("ig33", i[(2, 2)]),
        ("ig31", i[(2, 0)]),
        ("k9", 0.0),
        ("c9", 0.0),
    ];
    for (name, value) in lean {
        set.set(&format!("lean.{name}"), value);
    }
    set
}
