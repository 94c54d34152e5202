//! The 11 segments (rigid bodies) of the model, the landmarks along them, and a posed segment's
//! frame and mass properties.

use nalgebra::{Matrix3, Vector3};

use crate::inertia::MassProperties;

/// The segments, in the yeadon package's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SegmentId {
    /// Pelvis: solids s0, s1; origin at the hip joint centre level (the Yeadon origin).
    P,
    /// Thorax: s2; origin at the lowest front rib level Ls2.
    T,
    /// Chest and head: s3-s7; origin at the nipple level Ls3.
    C,
    /// Left upper arm: a0, a1; origin at the left shoulder joint centre.
    A1,
    /// Left forearm and hand: a2-a6; origin at the left elbow.
    A2,
    /// Right upper arm: b0, b1; origin at the right shoulder joint centre.
    B1,
    /// Right forearm and hand: b2-b6; origin at the right elbow.
    B2,
    /// Left thigh: j0-j2; origin at the left hip joint centre.
    J1,
    /// Left shank and foot: j3-j8; origin at the left knee.
    J2,
    /// Right thigh: k0-k2; origin at the right hip joint centre.
    K1,
    /// Right shank and foot: k3-k8; origin at the right knee.
    K2,
}

impl SegmentId {
    /// All segments in order.
    pub const ALL: [SegmentId; 11] = [
        SegmentId::P,
        SegmentId::T,
        SegmentId::C,
        SegmentId::A1,
        SegmentId::A2,
        SegmentId::B1,
        SegmentId::B2,
        SegmentId::J1,
        SegmentId::J2,
        SegmentId::K1,
        SegmentId::K2,
    ];

    /// Position in [`ALL`](Self::ALL).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The package's short name, e.g. `A1`.
    pub fn name(self) -> &'static str {
        ["P", "T", "C", "A1", "A2", "B1", "B2", "J1", "J2", "K1", "K2"][self.index()]
    }

    /// The segment called `name` (`P`, ..., `K2`).
    pub fn from_name(name: &str) -> Option<SegmentId> {
        SegmentId::ALL.into_iter().find(|s| s.name() == name)
    }

    /// True for the limb segments, which are built from their origin toward their own -z.
    pub fn is_limb(self) -> bool {
        !matches!(self, SegmentId::P | SegmentId::T | SegmentId::C)
    }
}

/// Left or right.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// The body's left (+x in the Yeadon frame).
    Left,
    /// The body's right (-x).
    Right,
}

/// Points on the limbs: the joint centres and the measured levels, each on its segment's axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Landmark {
    /// Shoulder joint centre (level 0 of the arm; origin of A1/B1).
    Shoulder(Side),
    /// Elbow joint centre (arm level 2; origin of A2/B2).
    Elbow(Side),
    /// Wrist joint centre (arm level 4).
    Wrist(Side),
    /// Base of the thumb (arm level 5).
    ThumbBase(Side),
    /// Knuckles (arm level 6).
    Knuckles(Side),
    /// Fingernails (arm level 7, the end of the hand).
    Fingernails(Side),
    /// Hip joint centre (leg level 0; origin of J1/K1).
    Hip(Side),
    /// Knee joint centre (leg level 3; origin of J2/K2).
    Knee(Side),
    /// Ankle joint centre (leg level 5).
    Ankle(Side),
    /// Heel (leg level 6).
    Heel(Side),
    /// Arch (leg level 7, midway between heel and ball).
    Arch(Side),
    /// Ball of the foot (leg level 8).
    Ball(Side),
    /// Toe nails (leg level 9, the end of the foot).
    ToeNails(Side),
}

impl Landmark {
    /// The segment the landmark is on and the number of that segment's solids between its origin and
    /// the landmark.
    pub(crate) fn location(self) -> (SegmentId, usize) {
        use Landmark::*;
        use SegmentId::*;
        let (left, right, solids) = match self {
            Shoulder(_) => (A1, B1, 0),
            Elbow(_) => (A2, B2, 0),
            Wrist(_) => (A2, B2, 2),
            ThumbBase(_) => (A2, B2, 3),
            Knuckles(_) => (A2, B2, 4),
            Fingernails(_) => (A2, B2, 5),
            Hip(_) => (J1, K1, 0),
            Knee(_) => (J2, K2, 0),
            Ankle(_) => (J2, K2, 2),
            Heel(_) => (J2, K2, 3),
            Arch(_) => (J2, K2, 4),
            Ball(_) => (J2, K2, 5),
            ToeNails(_) => (J2, K2, 6),
        };
        match self.side() {
            Side::Left => (left, solids),
            Side::Right => (right, solids),
        }
    }

    /// The side the landmark is on.
    pub fn side(self) -> Side {
        use Landmark::*;
        match self {
            Shoulder(s) | Elbow(s) | Wrist(s) | ThumbBase(s) | Knuckles(s) | Fingernails(s) | Hip(s)
            | Knee(s) | Ankle(s) | Heel(s) | Arch(s) | Ball(s) | ToeNails(s) => s,
        }
    }
}

/// A segment placed in the Yeadon frame: its joint, its axes, and its mass properties both in its own
/// frame and in the Yeadon frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Which segment.
    pub id: SegmentId,
    /// Position of the segment's origin (its proximal joint) in the Yeadon frame \[m\].
    pub origin: Vector3<f64>,
    /// Orientation: the segment's axes as columns in the Yeadon frame (`v_yeadon = R v_segment`).
    pub orientation: Matrix3<f64>,
    /// Distance from the origin to the far end of the last solid \[m\].
    pub length: f64,
    /// Mass properties in the segment's own frame (mass centre from the origin, on the z axis).
    pub local: MassProperties,
    /// Mass properties in the Yeadon frame (mass centre from the Yeadon origin).
    pub global: MassProperties,
}

impl Segment {
    /// Unit vector along the segment from its origin toward its far end, in the Yeadon frame.
    pub fn axis(&self) -> Vector3<f64> {
        let z = self.orientation.column(2).into_owned();
        if self.id.is_limb() {
            -z
        } else {
            z
        }
    }

    /// Distance of the mass centre from the origin along [`axis`](Self::axis) \[m\].
    pub fn center_distance(&self) -> f64 {
        if self.id.is_limb() {
            -self.local.center.z
        } else {
            self.local.center.z
        }
    }
}
