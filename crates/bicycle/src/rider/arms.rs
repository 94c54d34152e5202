//! The seated rider's arms for Moore's arms model (dissertation `src/extensions/arms`): the four
//! arm segments G, H (right upper and lower arm, Yeadon B1, B2) and I, J (left, A1, A2), the
//! shoulders and hands, the bicycle with the armless rider in its rear frame, and the model's
//! parameters by its names.
//!
//! Moore's frames: the rear frame C is the benchmark frame pitched by the steer axis tilt `lam`
//! (`v_C = y_rot(lam) v_benchmark`, c3 along the steer axis); each upper arm is a body-fixed 1-2-3
//! rotation of C, its 3-axis from the shoulder to the elbow; each lower arm turns about the upper
//! arm's 2-axis (the elbow hinge), its 3-axis from the elbow to the hand. The model treats each arm
//! segment as symmetric about its 3-axis (`inertia g, ig11, ig11, ig33`).

use nalgebra::{Matrix3, Vector3};
use yeadon::{Human, Landmark, MassProperties, SegmentId, Side};

use super::frames::{lump_into_rear_frame, yeadon_to_benchmark, Contacts};
use super::seat::HandPoint;
use crate::params::Benchmark;

/// One arm segment, in the benchmark frame and in its own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmSegment {
    /// Moore's body letter: `G`, `H`, `I` or `J`.
    pub body: char,
    /// The Yeadon segment.
    pub yeadon: SegmentId,
    /// Mass \[kg\].
    pub mass: f64,
    /// Upper arm: shoulder to elbow (`d12`); lower arm: elbow to the hand point (`d13`) \[m\].
    pub length: f64,
    /// Mass centre from the proximal joint along the segment (`l5`, `l6`) \[m\].
    pub center_distance: f64,
    /// Inertia about the mass centre in the Yeadon segment axes (x: the elbow hinge, which is Moore's
    /// 2-axis; y: Moore's 1-axis; z: along the segment, Moore's 3-axis up to sign) \[kg m^2\].
    pub inertia_yeadon: Matrix3<f64>,
    /// The symmetric moments the arms model uses: (transverse, the mean of Yeadon's two; axial)
    /// \[kg m^2\]. (arms.py took Yeadon's `I[0, 0]` as the transverse moment.)
    pub symmetric: (f64, f64),
    /// How far from symmetric: `|Ixx - Iyy| / mean`.
    pub asymmetry: f64,
    /// Proximal joint, benchmark frame \[m\].
    pub origin: Vector3<f64>,
    /// The Yeadon segment axes as columns in the benchmark frame.
    pub orientation: Matrix3<f64>,
    /// Mass centre and inertia in the benchmark frame.
    pub benchmark: MassProperties,
}

/// The arms data of a seated rider.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmsParameters {
    /// Which hand level the lower arm ends at.
    pub hand: HandPoint,
    /// G: right upper arm (Yeadon B1).
    pub right_upper: ArmSegment,
    /// H: right lower arm and hand (B2).
    pub right_lower: ArmSegment,
    /// I: left upper arm (A1).
    pub left_upper: ArmSegment,
    /// J: left lower arm and hand (A2).
    pub left_lower: ArmSegment,
    /// Shoulder joint centres (right, left), benchmark frame \[m\].
    pub shoulders: [Vector3<f64>; 2],
    /// Elbows (right, left), benchmark frame \[m\].
    pub elbows: [Vector3<f64>; 2],
    /// Hand points (right, left), benchmark frame \[m\].
    pub hands: [Vector3<f64>; 2],
    /// The rider without arms (P, T, C, J1, J2, K1, K2), benchmark frame.
    pub armless_rider: MassProperties,
    /// The bicycle with the armless rider lumped into its rear frame.
    pub armless: Benchmark,
}

impl ArmsParameters {
    /// The arms of `human` (Yeadon frame) seated at `contacts` on a bicycle with benchmark
    /// parameters `bicycle` (without rider).
    pub fn new(human: &Human, contacts: &Contacts, bicycle: &Benchmark, hand: HandPoint) -> ArmsParameters {
        let hand_of = |side| match hand {
            HandPoint::ThumbBase => Landmark::ThumbBase(side),
            HandPoint::Knuckles => Landmark::Knuckles(side),
        };
        let at = |l| contacts.to_benchmark(&human.landmark(l));
        let segment = |body, id, distal: Landmark| {
            let s = human.segment(id);
            let i = s.local.inertia;
            let mean = 0.5 * (i[(0, 0)] + i[(1, 1)]);
            ArmSegment {
                body,
                yeadon: id,
                mass: s.local.mass,
                length: (at(distal) - contacts.to_benchmark(&s.origin)).norm(),
                center_distance: s.center_distance(),
                inertia_yeadon: i,
                symmetric: (mean, i[(2, 2)]),
                asymmetry: (i[(0, 0)] - i[(1, 1)]).abs() / mean,
                origin: contacts.to_benchmark(&s.origin),
                orientation: yeadon_to_benchmark() * s.orientation,
                benchmark: contacts.mass_to_benchmark(&s.global),
            }
        };
        let (right, left) = (Side::Right, Side::Left);
        let armless_ids = [
            SegmentId::P,
            SegmentId::T,
            SegmentId::C,
            SegmentId::J1,
            SegmentId::J2,
            SegmentId::K1,
            SegmentId::K2,
        ];
        let armless_rider = contacts.mass_to_benchmark(&human.combine(&armless_ids));
        ArmsParameters {
            hand,
            right_upper: segment('G', SegmentId::B1, Landmark::Elbow(right)),
            right_lower: segment('H', SegmentId::B2, hand_of(right)),
            left_upper: segment('I', SegmentId::A1, Landmark::Elbow(left)),
            left_lower: segment('J', SegmentId::A2, hand_of(left)),
            shoulders: [at(Landmark::Shoulder(right)), at(Landmark::Shoulder(left))],
            elbows: [at(Landmark::Elbow(right)), at(Landmark::Elbow(left))],
            hands: [at(hand_of(right)), at(hand_of(left))],
            armless_rider,
            armless: lump_into_rear_frame(bicycle, &armless_rider),
        }
    }

    /// G, H, I, J.
    pub fn segments(&self) -> [&ArmSegment; 4] {
        [&self.right_upper, &self.right_lower, &self.left_upper, &self.left_lower]
    }

    /// The right arm's angles in Moore's coordinates implied by the seated pose: `q9, q10, q11` the
    /// body-fixed 1-2-3 rotation of G in C, `q12` the elbow about g2, with g2 along the Yeadon elbow
    /// hinge signed so that `q12 >= 0`. `lam` is the pitch of C (the steer axis tilt).
    pub fn right_arm_angles(&self, lam: f64) -> [f64; 4] {
        let to_c = y_rot(lam);
        let g3 = to_c * (self.elbows[0] - self.shoulders[0]).normalize();
        let h3 = to_c * (self.hands[0] - self.elbows[0]).normalize();
        let mut g2 = to_c * self.right_upper.orientation.column(0).into_owned();
        if g2.cross(&g3).dot(&h3) < 0.0 {
            g2 = -g2;
        }
        let g1 = g2.cross(&g3);
        let r = Matrix3::from_columns(&[g1, g2, g3]);
        let q10 = r[(0, 2)].asin();
        let q9 = (-r[(1, 2)]).atan2(r[(2, 2)]);
        let q11 = (-r[(0, 1)]).atan2(r[(0, 0)]);
        let q12 = h3.dot(&g1).atan2(h3.dot(&g3));
        [q9, q10, q11, q12]
    }
}

/// dtk's `y_rot(angle)`: the benchmark frame to Moore's pitched frame, `v_C = y_rot v_benchmark`.
pub fn y_rot(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}
