//! Kinematics: where each segment's origin is and how its axes point, for a body in a configuration.
//!
//! The Yeadon frame: origin at the centre of the `Ls0` stadium (hip joint centre level), x to the
//! body's left, y backward, z up; in the zero configuration the body stands upright facing -y with
//! its arms and legs hanging.

use nalgebra::{Matrix3, Vector3};

use crate::body::Body;
use crate::configuration::{index_of, Configuration};
use crate::inertia::euler_123;
use crate::segment::{Landmark, SegmentId};

/// The origin and orientation of every segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Segment origins in the Yeadon frame, in [`SegmentId::ALL`] order \[m\].
    pub origins: [Vector3<f64>; 11],
    /// Segment orientations (`v_yeadon = R v_segment`), in [`SegmentId::ALL`] order.
    pub orientations: [Matrix3<f64>; 11],
}

impl Pose {
    /// The pose of `body` in `configuration`.
    pub fn new(body: &Body, configuration: &Configuration) -> Pose {
        let q = |name: &str| configuration.at_index(index_of(name).expect("known angle"));
        let up = |id: SegmentId| Vector3::new(0.0, 0.0, body.segment_length(id));
        let mut o = [Vector3::zeros(); 11];
        let mut r = [Matrix3::identity(); 11];
        use SegmentId::*;
        let set =
            |o: &mut [Vector3<f64>; 11], r: &mut [Matrix3<f64>; 11], id: SegmentId, origin, rotation| {
                o[id.index()] = origin;
                r[id.index()] = rotation;
            };

        let rp = euler_123(q("somersault"), q("tilt"), q("twist"));
        set(&mut o, &mut r, P, Vector3::zeros(), rp);
        let rt = rp * euler_123(q("PTsagittalFlexion"), q("PTbending"), 0.0);
        let ot = rp * up(P);
        set(&mut o, &mut r, T, ot, rt);
        let rc = rt * euler_123(q("TCsagittalSpinalFlexion"), 0.0, q("TCspinalTorsion"));
        let oc = ot + rt * up(T);
        set(&mut o, &mut r, C, oc, rc);

        let (half_width, shoulder_height) = body.shoulder;
        for (upper, lower, x, [e, a, rot, elbow]) in [
            (A1, A2, half_width, ["CA1extension", "CA1adduction", "CA1rotation", "A1A2extension"]),
            (B1, B2, -half_width, ["CB1extension", "CB1abduction", "CB1rotation", "B1B2extension"]),
        ] {
            let ru = rc * euler_123(q(e), q(a), q(rot));
            let ou = oc + rc * Vector3::new(x, 0.0, shoulder_height);
            set(&mut o, &mut r, upper, ou, ru);
            let rl = ru * euler_123(q(elbow), 0.0, 0.0);
            set(&mut o, &mut r, lower, ou - ru * up(upper), rl);
        }
        for (thigh, shank, x, [e, a, knee]) in [
            (J1, J2, body.hip, ["PJ1extension", "PJ1adduction", "J1J2flexion"]),
            (K1, K2, -body.hip, ["PK1extension", "PK1abduction", "K1K2flexion"]),
        ] {
            let rh = rp * euler_123(q(e), q(a), 0.0);
            let oh = rp * Vector3::new(x, 0.0, 0.0);
            set(&mut o, &mut r, thigh, oh, rh);
            let rk = rh * euler_123(q(knee), 0.0, 0.0);
            set(&mut o, &mut r, shank, oh - rh * up(thigh), rk);
        }
        Pose { origins: o, orientations: r }
    }

    /// Origin of segment `id` \[m\].
    pub fn origin(&self, id: SegmentId) -> Vector3<f64> {
        self.origins[id.index()]
    }

    /// Orientation of segment `id`.
    pub fn orientation(&self, id: SegmentId) -> Matrix3<f64> {
        self.orientations[id.index()]
    }

    /// Position of `landmark` in the Yeadon frame \[m\].
    pub fn landmark(&self, body: &Body, landmark: Landmark) -> Vector3<f64> {
        let (id, local) = body.landmark_local(landmark);
        self.origin(id) + self.orientation(id) * local
    }
}
