//! Parameter sets of a rider seated on a bicycle (`--params rigid+jason`). What the rider's segments
//! become depends on the model: lumped into the rear frame for the Whipple bicycle; for the leaning
//! rider, the upper body above the seat is the leaning body; for the arms model, the four arm
//! segments are its arms and the rest of the rider is lumped.

use yeadon::{MassProperties, SegmentId};

use super::error::RiderError;
use super::frames::lump_into_rear_frame;
use super::geometry::BicycleGeometry;
use super::riders::Rider;
use super::seat::{seat_with, Seated, Seating};
use crate::params::{benchmark_to_moore, ParameterSet, CONVERSION};

/// The segments the leaning rider's upper body is made of: thorax, chest and head, and the arms.
/// The pelvis and legs stay with the rear frame; the lean hinge is at the seat.
const UPPER_BODY: [SegmentId; 6] =
    [SegmentId::T, SegmentId::C, SegmentId::A1, SegmentId::A2, SegmentId::B1, SegmentId::B2];

/// The pelvis and legs.
const LOWER_BODY: [SegmentId; 5] = [SegmentId::P, SegmentId::J1, SegmentId::J2, SegmentId::K1, SegmentId::K2];

/// The built-in rider `rider` seated on the built-in bicycle `bicycle`, as the parameters of a model
/// with `components` (the first is the base, the Whipple bicycle).
pub fn seated_set(bicycle: &str, rider: &str, components: &[&str]) -> Result<ParameterSet, RiderError> {
    seated_set_with(bicycle, rider, components, &Seating::default())
}

/// [`seated_set`] with other seating rules (the 2011 ones behind the dissertation's numbers).
pub fn seated_set_with(
    bicycle: &str,
    rider: &str,
    components: &[&str],
    seating: &Seating,
) -> Result<ParameterSet, RiderError> {
    let geometry = BicycleGeometry::builtin(bicycle)?;
    let seated = seat_with(&Rider::builtin(rider)?, &geometry, seating)?;
    let has = |c: &str| components.contains(&c);
    if has("flexible_rider") {
        return Err(RiderError::NotForModel { component: "flexible_rider" });
    }
    let (mut set, how) = if has("arms") {
        let arms = &seated.arms;
        let mut set = benchmark_to_moore(&arms.armless);
        for (name, value, _) in arms.moore(&geometry.benchmark) {
            set.set(&format!("arms.{name}"), value);
        }
        (set, "the arm segments (hand point: knuckles) as the arms, the rest of the rider lumped into the rear frame")
    } else if has("lean") {
        (leaning(&seated, &geometry), "the upper body above the seat as the leaning body, the pelvis and legs lumped into the rear frame")
    } else {
        (benchmark_to_moore(&seated.combined), "the rider lumped into the rear frame")
    };
    let rules = if *seating == Seating::bicycleparameters_2011() { "@2011" } else { "" };
    set.name = format!("{bicycle}+{rider}{rules}");
    set.source = format!(
        "rider {rider} (Yeadon measurements) seated on bicycle {bicycle} by bicycle::rider as \
         BicycleParameters does, {how}; the sources are in crates/bicycle/data/riders and \
         data/bicycles; {CONVERSION}"
    );
    Ok(set)
}

/// The leaning rider's parameters: the hinge at the seat, the upper body as the leaning body G
/// (whose axes are the benchmark axes at zero lean), the pelvis and legs in the rear frame.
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
