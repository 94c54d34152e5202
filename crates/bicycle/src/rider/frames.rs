//! Where the rider touches the bicycle (seat, bottom bracket, grips) in the benchmark frame, the
//! change from the Yeadon frame to the benchmark frame, and lumping a part into the rear frame.
//!
//! Benchmark frame: origin at the rear contact point, x forward, y to the right, z down. The Yeadon
//! origin (the centre of the rider's hip joint centre stadium) sits on the seat, `lst + lsp` up the
//! seat tube from the bottom bracket; the Yeadon axes (x left, y back, z up) map to benchmark
//! (-y, -x, -z), as in BicycleParameters' `yeadon_vec_to_bicycle_vec`.

use nalgebra::{Matrix3, Vector3};
use yeadon::MassProperties;

use crate::params::BicycleGeometry;
use crate::params::{Benchmark, Uncertain};

/// The rotation from Yeadon axes to benchmark axes (`v_benchmark = R v_yeadon`; its own inverse).
pub fn yeadon_to_benchmark() -> Matrix3<f64> {
    Matrix3::new(0.0, -1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, -1.0)
}

/// The points of a bicycle a rider is placed by, benchmark frame \[m\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contacts {
    /// Bottom bracket centre (the feet's target; pedals and cranks are not modelled).
    pub bottom_bracket: Vector3<f64>,
    /// The seat: where the Yeadon origin goes.
    pub seat: Vector3<f64>,
    /// Left grip (y < 0).
    pub left_grip: Vector3<f64>,
    /// Right grip (y > 0).
    pub right_grip: Vector3<f64>,
}

/// Why a bicycle's grips cannot be located.
#[derive(Clone, Debug, PartialEq)]
pub struct NoGrips(pub String);

impl Contacts {
    /// The contact points of `bicycle`: the bottom bracket from the chain stay and its height; the seat
    /// up the seat tube; each grip at half the grip width to the side, where the circles of radius
    /// `sqrt(Lhb^2 - (whb/2)^2)` about the two hubs meet above the line between the hubs.
    pub fn of(bicycle: &BicycleGeometry) -> Result<Contacts, NoGrips> {
        let (m, b) = (&bicycle.seat_or_default().0, &bicycle.benchmark);
        let bb_x = (m.lcs * m.lcs - (b.rR - m.hbb).powi(2)).sqrt();
        if bb_x.is_nan() {
            return Err(NoGrips(format!(
                "the chain stay lcs = {} m is shorter than the height between hub and bottom bracket",
                m.lcs
            )));
        }
        let bottom_bracket = Vector3::new(bb_x, 0.0, -m.hbb);
        let tube = m.lst + m.lsp;
        let seat = bottom_bracket + tube * Vector3::new(-m.lamst.cos(), 0.0, -m.lamst.sin());
        let half = 0.5 * m.whb;
        let (d_rear, d_front) =
            ((m.LhbR.powi(2) - half * half).sqrt(), (m.LhbF.powi(2) - half * half).sqrt());
        // In the x-z plane: rear hub (0, -rR), front hub (w, -rF).
        let (rear, front) = (Vector3::new(0.0, 0.0, -b.rR), Vector3::new(b.w, 0.0, -b.rF));
        let between = front - rear;
        let d = between.norm();
        let along = (d_rear * d_rear - d_front * d_front + d * d) / (2.0 * d);
        let up = (d_rear * d_rear - along * along).sqrt();
        if !(up.is_finite() && up > 0.0) {
            return Err(NoGrips(format!(
                "hub-to-grip distances LhbR = {} m and LhbF = {} m do not meet {d:.4} m apart",
                m.LhbR, m.LhbF
            )));
        }
        let unit = between / d;
        // Perpendicular to the hub line in the x-z plane, pointing up (negative z).
        let normal = Vector3::new(unit.z, 0.0, -unit.x);
        let grip = rear + unit * along + normal * up;
        Ok(Contacts {
            bottom_bracket,
            seat,
            left_grip: grip - Vector3::new(0.0, half, 0.0),
            right_grip: grip + Vector3::new(0.0, half, 0.0),
        })
    }

    /// A point given in the Yeadon frame of a rider seated here, in the benchmark frame.
    pub fn to_benchmark(&self, yeadon: &Vector3<f64>) -> Vector3<f64> {
        self.seat + yeadon_to_benchmark() * yeadon
    }

    /// Mass properties given in the Yeadon frame, in the benchmark frame.
    pub fn mass_to_benchmark(&self, yeadon: &MassProperties) -> MassProperties {
        yeadon.transformed(&yeadon_to_benchmark(), &self.seat)
    }
}

/// The rear frame B of `bicycle` as mass properties in the benchmark frame.
pub fn rear_frame(bicycle: &Benchmark) -> MassProperties {
    let b = bicycle;
    MassProperties {
        mass: b.mB,
        center: Vector3::new(b.xB, 0.0, b.zB),
        inertia: Matrix3::new(b.IBxx, 0.0, b.IBxz, 0.0, b.IByy, 0.0, b.IBxz, 0.0, b.IBzz),
    }
}

/// `bicycle` with `part` (benchmark frame) lumped into its rear frame by the parallel-axis theorem.
/// The benchmark form has no `yB`, `IBxy`, `IByz`: for a left-right symmetric part they are zero
/// (to round-off), and they are dropped, as BicycleParameters' `combine_bike_rider` does.
pub fn lump_into_rear_frame(bicycle: &Benchmark, part: &MassProperties) -> Benchmark {
    let total = MassProperties::combine([&rear_frame(bicycle), part]);
    with_rear_frame(bicycle, &total)
}

/// The names of the rear frame's values in the benchmark form, in [`lump_uncertain`]'s order.
pub const REAR_FRAME: [&str; 7] = ["mB", "xB", "zB", "IBxx", "IByy", "IBzz", "IBxz"];

/// [`lump_into_rear_frame`]'s rear frame in [`Uncertain`] arithmetic: the bicycle's measured rear
/// frame ([`REAR_FRAME`], with its uncertainties) and `part` exact, as BicycleParameters combines a
/// measured bicycle with its rider, so the lumped frame keeps the bicycle's uncertainties.
pub fn lump_uncertain(rear: &[Uncertain; 7], part: &MassProperties) -> [Uncertain; 7] {
    let [mb, xb, zb, ixx, iyy, izz, ixz] = rear;
    let (mr, c, i) = (part.mass, part.center, part.inertia);
    let m = mb + mr;
    let x = (mb * xb + mr * c.x) / &m;
    let y = (&m * 0.0 + mr * c.y) / &m;
    let z = (mb * zb + mr * c.z) / &m;
    // Each body's centre from the whole's (the bicycle's rear frame lies in the plane, y = 0).
    let (bx, by, bz) = (xb - &x, -&y, zb - &z);
    let (rx, ry, rz) = (-&x + c.x, -&y + c.y, -&z + c.z);
    let sq = |a: &Uncertain| a * a;
    [
        m.clone(),
        x.clone(),
        z.clone(),
        ixx + &(mb * &(sq(&by) + sq(&bz))) + i[(0, 0)] + mr * (sq(&ry) + sq(&rz)),
        iyy + &(mb * &(sq(&bx) + sq(&bz))) + i[(1, 1)] + mr * (sq(&rx) + sq(&rz)),
        izz + &(mb * &(sq(&bx) + sq(&by))) + i[(2, 2)] + mr * (sq(&rx) + sq(&ry)),
        ixz - &(mb * &(&bx * &bz)) + i[(2, 0)] - mr * (&rx * &rz),
    ]
}

/// `bicycle` with its rear frame replaced by `rear` (benchmark frame; lateral terms dropped).
pub fn with_rear_frame(bicycle: &Benchmark, rear: &MassProperties) -> Benchmark {
    let i = rear.inertia;
    Benchmark {
        mB: rear.mass,
        xB: rear.center.x,
        zB: rear.center.z,
        IBxx: i[(0, 0)],
        IByy: i[(1, 1)],
        IBzz: i[(2, 2)],
        IBxz: i[(2, 0)],
        ..*bicycle
    }
}
