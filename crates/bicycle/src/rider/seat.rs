//! Seating a rider: the arm and leg angles that put the hands on the grips and the feet on the
//! bottom bracket, as BicycleParameters' `rider.rider_on_bike` solves them, and the seated rider's
//! mass properties in the benchmark frame.
//!
//! BicycleParameters (2014 on) keeps the configuration file's torso (the hunch is its somersault)
//! and solves, for the left side: `PJ1extension`, `J1J2flexion` so the heel level of the foot is at the
//! bottom bracket (in the sagittal plane; the foot stays at hip width); `CA1extension`,
//! `CA1adduction`, `CA1rotation`, `A1A2extension` so the base of the thumb is at the left grip and the
//! elbow's hinge axis is horizontal. The right side mirrors the left (`PK1extension = PJ1extension`,
//! `K1K2flexion = J1J2flexion`, `CB1extension = CA1extension`, `CB1abduction = -CA1adduction`,
//! `CB1rotation = -CA1rotation`, `B1B2extension = A1A2extension`). BicycleParameters writes these
//! equations for a torso posed by the somersault alone; here they are the body's own kinematics, so
//! any torso pose works, and a body that is not left-right symmetric gets its right side solved too.
//! The 2011 version (which computed the dissertation's rider parameters) put the knuckles on the
//! grips and the arch of the foot on the bottom bracket, and kept the shoulder rotation at zero:
//! [`Seating::bicycleparameters_2011`].

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use yeadon::configuration::range;
use yeadon::{Body, Configuration, Human, Landmark, MassProperties, Pose, SegmentId, Side};

use super::arms::ArmsParameters;
use super::error::RiderError;
use super::frames::{lump_into_rear_frame, yeadon_to_benchmark, Contacts};
use super::riders::{Hunch, Rider};
use crate::params::Benchmark;
use crate::params::BicycleGeometry;

/// The hand level put on the grip.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HandPoint {
    /// Base of the thumb (arm level 5): BicycleParameters since 2014.
    ThumbBase,
    /// Knuckles (arm level 6): BicycleParameters in 2011, and Moore's arms model.
    Knuckles,
}

/// The foot level put on the bottom bracket.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FootPoint {
    /// Heel (leg level 6): BicycleParameters since 2014.
    Heel,
    /// Arch (leg level 7): BicycleParameters in 2011.
    Arch,
}

/// What fixes the upper arm's rotation about its own axis, the fourth arm unknown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArmTwist {
    /// The elbow's hinge axis is horizontal (BicycleParameters since 2014; Moore's arms model assumes
    /// the same, "arms hang down").
    HorizontalElbowAxis,
    /// No shoulder rotation (`CA1rotation = 0`; BicycleParameters in 2011).
    NoShoulderRotation,
}

/// How to seat a rider.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Seating {
    /// Hand level on the grips.
    pub hands: HandPoint,
    /// Foot level on the bottom bracket.
    pub feet: FootPoint,
    /// The fourth arm condition.
    pub arm_twist: ArmTwist,
}

impl Default for Seating {
    fn default() -> Self {
        Seating::bicycleparameters()
    }
}

impl Seating {
    /// BicycleParameters since 2014 (`rider.py`): thumb base on the grips, heel on the bottom
    /// bracket, elbow hinge horizontal.
    pub fn bicycleparameters() -> Seating {
        Seating {
            hands: HandPoint::ThumbBase,
            feet: FootPoint::Heel,
            arm_twist: ArmTwist::HorizontalElbowAxis,
        }
    }

    /// BicycleParameters in 2011 (the dissertation's rider parameters): knuckles on the grips, arch on
    /// the bottom bracket, no shoulder rotation.
    pub fn bicycleparameters_2011() -> Seating {
        Seating { hands: HandPoint::Knuckles, feet: FootPoint::Arch, arm_twist: ArmTwist::NoShoulderRotation }
    }
}

/// The seated rider's mass properties in the benchmark frame, with the benchmark's names.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiderInertia {
    /// Mass \[kg\].
    pub mB: f64,
    /// Mass centre, forward \[m\].
    pub xB: f64,
    /// Mass centre, to the right \[m\] (zero for a symmetric rider, to round-off).
    pub yB: f64,
    /// Mass centre, down \[m\].
    pub zB: f64,
    /// Inertia about the mass centre, `xx` \[kg m^2\].
    pub IBxx: f64,
    /// `yy` \[kg m^2\].
    pub IByy: f64,
    /// `zz` \[kg m^2\].
    pub IBzz: f64,
    /// `xz` \[kg m^2\].
    pub IBxz: f64,
    /// The full inertia about the mass centre, benchmark axes \[kg m^2\].
    pub inertia: Matrix3<f64>,
}

impl RiderInertia {
    /// The benchmark-named values, in the benchmark's order (`mB`, `xB`, `yB`, `zB`, `IBxx`, `IByy`,
    /// `IBzz`, `IBxz`), as reports and the Python dict list them.
    pub fn named(&self) -> [(&'static str, f64); 8] {
        [
            ("mB", self.mB),
            ("xB", self.xB),
            ("yB", self.yB),
            ("zB", self.zB),
            ("IBxx", self.IBxx),
            ("IByy", self.IByy),
            ("IBzz", self.IBzz),
            ("IBxz", self.IBxz),
        ]
    }

    /// From mass properties in the benchmark frame.
    pub fn from_mass(p: &MassProperties) -> RiderInertia {
        let i = p.inertia;
        RiderInertia {
            mB: p.mass,
            xB: p.center.x,
            yB: p.center.y,
            zB: p.center.z,
            IBxx: i[(0, 0)],
            IByy: i[(1, 1)],
            IBzz: i[(2, 2)],
            IBxz: i[(2, 0)],
            inertia: i,
        }
    }

    /// Back to mass properties in the benchmark frame.
    pub fn mass_properties(&self) -> MassProperties {
        MassProperties {
            mass: self.mB,
            center: Vector3::new(self.xB, self.yB, self.zB),
            inertia: self.inertia,
        }
    }
}

/// A rider seated on a bicycle.
#[derive(Clone, Debug, PartialEq)]
pub struct Seated {
    /// The rider's name.
    pub rider_name: String,
    /// The bicycle's name.
    pub bicycle_name: String,
    /// All 21 joint angles of the seated pose, current Yeadon names \[rad\].
    pub configuration: Configuration,
    /// The posed body, Yeadon frame.
    pub human: Human,
    /// Seat, bottom bracket and grips, benchmark frame.
    pub contacts: Contacts,
    /// The rider alone, benchmark frame.
    pub rider: RiderInertia,
    /// The bicycle with the rigid rider lumped into the rear frame B.
    pub combined: Benchmark,
    /// The rider's arm segments, for Moore's arms model (hand point: knuckles, as arms.py).
    pub arms: ArmsParameters,
    /// How the rider was seated.
    pub seating: Seating,
    /// What did not fit, one sentence each (only the 2011 rule can leave a hand off its grip).
    pub warnings: Vec<String>,
}

impl Seated {
    /// The arms data with another hand point.
    pub fn arms_with(&self, hand: HandPoint, bicycle: &BicycleGeometry) -> ArmsParameters {
        ArmsParameters::new(&self.human, &self.contacts, &bicycle.benchmark, hand)
    }

    /// A landmark of the seated rider in the benchmark frame.
    pub fn landmark(&self, landmark: Landmark) -> Vector3<f64> {
        self.contacts.to_benchmark(&self.human.landmark(landmark))
    }
}

/// Seats `rider` on `bicycle` as BicycleParameters does today ([`Seating::bicycleparameters`]).
pub fn seat(rider: &Rider, bicycle: &BicycleGeometry) -> Result<Seated, RiderError> {
    seat_with(rider, bicycle, &Seating::default())
}

/// The elbow flexion \[rad\] (20 degrees) that the default hunch gives a rider with no
/// configuration file for the bicycle: about what BicycleParameters' configurations give adult riders
/// on upright bicycles (Jason on the Browser 0.25 rad, on the Balance Assist 0.45 rad).
pub const DEFAULT_ELBOW_FLEXION: f64 = std::f64::consts::PI / 9.0;

/// The largest default hunch \[rad\] (the somersault; 75 degrees forward of upright).
const MAX_DEFAULT_HUNCH: f64 = 75.0 * std::f64::consts::PI / 180.0;

/// Seats `rider` on `bicycle` with the given seating rules: with the rider's configuration's hunch,
/// or, for [`Hunch::Default`], with the smallest hunch (somersault, from upright) that bends the
/// elbows by [`DEFAULT_ELBOW_FLEXION`] (upright where even that bends them more).
pub fn seat_with(rider: &Rider, bicycle: &BicycleGeometry, seating: &Seating) -> Result<Seated, RiderError> {
    let body = Body::new(&rider.measurements, &rider.options)?;
    let contacts = Contacts::of(bicycle).map_err(|e| RiderError::Unreachable {
        rider: rider.name.clone(),
        bicycle: bicycle.name.clone(),
        target: "the grips",
        detail: e.0,
    })?;
    let solver =
        Solver { body: &body, contacts: &contacts, rider: &rider.name, bicycle: &bicycle.name, seating };
    let (cfg, mut warnings) = match rider.hunch {
        Hunch::Configured(_) => solver.pose(rider.configuration.clone())?,
        Hunch::Default => solver.default_hunch(&rider.configuration)?,
    };
    warnings.extend(bicycle.seat_or_default().1);
    let human = Human::posed(body, cfg.clone());
    let rider_mass = contacts.mass_to_benchmark(human.mass_properties());
    let combined = lump_into_rear_frame(&bicycle.benchmark, &rider_mass);
    let arms = ArmsParameters::new(&human, &contacts, &bicycle.benchmark, HandPoint::Knuckles);
    Ok(Seated {
        rider_name: rider.name.clone(),
        bicycle_name: bicycle.name.clone(),
        configuration: cfg,
        human,
        contacts,
        rider: RiderInertia::from_mass(&rider_mass),
        combined,
        arms,
        seating: *seating,
        warnings,
    })
}

/// The right side's angles from the left side's: (right, left, sign).
const MIRROR: [(&str, &str, f64); 6] = [
    ("PK1extension", "PJ1extension", 1.0),
    ("K1K2flexion", "J1J2flexion", 1.0),
    ("CB1extension", "CA1extension", 1.0),
    ("CB1abduction", "CA1adduction", -1.0),
    ("CB1rotation", "CA1rotation", -1.0),
    ("B1B2extension", "A1A2extension", 1.0),
];

/// Places one limb at a time by Newton's method on the body's own kinematics.
struct Solver<'a> {
    body: &'a Body,
    contacts: &'a Contacts,
    rider: &'a str,
    bicycle: &'a str,
    seating: &'a Seating,
}

impl Solver<'_> {
    /// The configuration `cfg` with its limbs placed (its torso kept), and what did not fit.
    fn pose(&self, mut cfg: Configuration) -> Result<(Configuration, Vec<String>), RiderError> {
        let body = self.body;
        let mut warnings = Vec::new();
        let cfg0 = cfg.clone();
        let angle = |name| cfg0.get(name).expect("angle");
        // A left-right symmetric body in a symmetric torso pose: the right side mirrors the left
        // exactly (as BicycleParameters sets it); otherwise the right side is solved too.
        let mirror =
            body.measurements().iter().all(|(name, value)| match yeadon::measurements::mirror_name(name) {
                Some(other) => body.measurements().get(&other) == Some(value),
                None => true,
            }) && ["tilt", "twist", "PTbending", "TCspinalTorsion"].iter().all(|n| angle(n) == 0.0)
                && angle("PK1abduction") == -angle("PJ1adduction");
        for side in [Side::Left, Side::Right] {
            if side == Side::Right && mirror {
                for (right, left, sign) in MIRROR {
                    let value = sign * cfg.get(left).expect("angle");
                    self.set(&mut cfg, right, value)?;
                }
                break;
            }
            self.leg(&mut cfg, side)?;
            let miss = self.arm(&mut cfg, side)?;
            if miss > 1e-9 {
                let hand = if side == Side::Left { "left" } else { "right" };
                warnings.push(format!(
                    "the {hand} hand misses its grip by {:.1} mm: with no shoulder rotation (the 2011 rule) the grip is out of reach",
                    miss * 1e3
                ));
                if mirror {
                    warnings.push(warnings[0].replace("left", "right"));
                }
            }
        }
        Ok((cfg, warnings))
    }

    /// [`pose`](Self::pose) with the smallest somersault (from upright, 0, to
    /// [`MAX_DEFAULT_HUNCH`]) at which the left elbow bends by [`DEFAULT_ELBOW_FLEXION`]: a scan in
    /// steps of 0.05 rad for the first hunch that bends it that far, then bisection to 1e-12 rad.
    /// A hunch at which the hands cannot reach the grips counts as too little.
    fn default_hunch(&self, base: &Configuration) -> Result<(Configuration, Vec<String>), RiderError> {
        let at = |hunch: f64| {
            let mut cfg = base.clone();
            cfg.set_unchecked("somersault", hunch);
            self.pose(cfg)
        };
        let bent = |posed: &(Configuration, Vec<String>)| {
            -posed.0.get("A1A2extension").expect("angle") >= DEFAULT_ELBOW_FLEXION
        };
        let steps = (MAX_DEFAULT_HUNCH / 0.05).ceil() as usize;
        let (mut low, mut high, mut found) = (0.0, 0.0, None);
        let mut last = None;
        for k in 0..=steps {
            let hunch = (k as f64 * 0.05).min(MAX_DEFAULT_HUNCH);
            match at(hunch) {
                Ok(posed) if bent(&posed) => {
                    (high, found) = (hunch, Some(posed));
                    break;
                }
                result => {
                    low = hunch;
                    last = Some(result);
                }
            }
        }
        let Some(mut best) = found else {
            return Err(match last {
                Some(Ok((cfg, _))) => RiderError::NoDefaultHunch {
                    rider: self.rider.into(),
                    bicycle: self.bicycle.into(),
                    flexion: -cfg.get("A1A2extension").expect("angle"),
                },
                Some(Err(e)) => e,
                None => unreachable!("the scan tries at least one hunch"),
            });
        };
        if high == 0.0 {
            return Ok(best);
        }
        while high - low > 1e-12 {
            let mid = 0.5 * (low + high);
            match at(mid) {
                Ok(posed) if bent(&posed) => (high, best) = (mid, posed),
                _ => low = mid,
            }
        }
        Ok(best)
    }

    /// Sets angle `name`, checking its range.
    fn set(&self, cfg: &mut Configuration, name: &'static str, value: f64) -> Result<(), RiderError> {
        let (low, high) = range(name).expect("known angle");
        if !(low..=high).contains(&value) {
            return Err(RiderError::AngleOutOfRange {
                rider: self.rider.into(),
                bicycle: self.bicycle.into(),
                angle: name,
                value,
                low,
                high,
            });
        }
        cfg.set(name, value).map_err(RiderError::from)
    }

    /// A landmark in the benchmark frame for the configuration `cfg`.
    fn point(&self, pose: &Pose, landmark: Landmark) -> Vector3<f64> {
        self.contacts.to_benchmark(&pose.landmark(self.body, landmark))
    }

    fn leg(&self, cfg: &mut Configuration, side: Side) -> Result<(), RiderError> {
        let names: [&'static str; 2] = if side == Side::Left {
            ["PJ1extension", "J1J2flexion"]
        } else {
            ["PK1extension", "K1K2flexion"]
        };
        let foot = match self.seating.feet {
            FootPoint::Heel => Landmark::Heel(side),
            FootPoint::Arch => Landmark::Arch(side),
        };
        let target = self.contacts.bottom_bracket;
        // Reach: hip to bottom bracket in the sagittal plane against thigh plus shank-to-foot.
        let pose = Pose::new(self.body, cfg);
        let hip = self.point(&pose, Landmark::Hip(side));
        let reach = self.body.segment_length(thigh(side)) + self.offset(foot);
        let distance = ((hip.x - target.x).powi(2) + (hip.z - target.z).powi(2)).sqrt();
        if distance >= reach {
            return Err(self.unreachable("the bottom bracket", distance, reach, "leg"));
        }
        let residual = |c: &Configuration| {
            let p = self.point(&Pose::new(self.body, c), foot) - target;
            vec![p.x, p.z]
        };
        let guess = [-90f64.to_radians(), 75f64.to_radians()];
        self.newton(
            cfg,
            &names,
            &guess,
            residual,
            if side == Side::Left { "left leg" } else { "right leg" },
        )?;
        Ok(())
    }

    /// Places an arm; returns how far the hand misses the grip (zero but for the 2011 rule).
    fn arm(&self, cfg: &mut Configuration, side: Side) -> Result<f64, RiderError> {
        let (upper, names, sign): (SegmentId, [&'static str; 4], f64) = match side {
            Side::Left => {
                (SegmentId::A1, ["CA1extension", "CA1adduction", "CA1rotation", "A1A2extension"], 1.0)
            }
            Side::Right => {
                (SegmentId::B1, ["CB1extension", "CB1abduction", "CB1rotation", "B1B2extension"], -1.0)
            }
        };
        let hand = match self.seating.hands {
            HandPoint::ThumbBase => Landmark::ThumbBase(side),
            HandPoint::Knuckles => Landmark::Knuckles(side),
        };
        let grip = if side == Side::Left { self.contacts.left_grip } else { self.contacts.right_grip };
        let pose = Pose::new(self.body, cfg);
        let shoulder = self.point(&pose, Landmark::Shoulder(side));
        let reach = self.body.segment_length(upper) + self.offset(hand);
        let distance = (grip - shoulder).norm();
        if distance >= reach {
            return Err(self.unreachable("the grips", distance, reach, "arm"));
        }
        let limb = if side == Side::Left { "left arm" } else { "right arm" };
        let to_benchmark = yeadon_to_benchmark();
        let position = |c: &Configuration| -> (Vector3<f64>, Pose) {
            let pose = Pose::new(self.body, c);
            (self.point(&pose, hand) - grip, pose)
        };
        let guess = self.arm_guess(&pose, side, grip, reach - self.body.segment_length(upper), sign);
        match self.seating.arm_twist {
            ArmTwist::HorizontalElbowAxis => {
                let residual = |c: &Configuration| {
                    let (p, pose) = position(c);
                    let hinge = to_benchmark * pose.orientation(upper).column(0);
                    vec![p.x, p.y, p.z, hinge.z]
                };
                self.newton(cfg, &names, &guess, residual, limb)
            }
            ArmTwist::NoShoulderRotation => {
                // BicycleParameters 2011: the elbow from the triangle (so the hand is at the grip's
                // distance), no shoulder rotation, then the two shoulder angles that bring the hand
                // closest to the grip (fmin); with no rotation the grip may be out of reach.
                self.set(cfg, names[2], 0.0)?;
                self.set(cfg, names[3], guess[3])?;
                let residual = |c: &Configuration| {
                    let p = position(c).0;
                    vec![p.x, p.y, p.z]
                };
                self.newton(cfg, &names[..2], &guess[..2], residual, limb)
            }
        }
    }

    /// A start for the arm angles: the elbow bent by the triangle of upper arm, forearm and the
    /// shoulder-to-grip distance, the upper arm pointing at the grip but turned back by the triangle's
    /// shoulder angle (the forearm bends forward), no shoulder rotation beyond BicycleParameters' 2
    /// degrees.
    fn arm_guess(&self, pose: &Pose, side: Side, grip: Vector3<f64>, forearm: f64, sign: f64) -> [f64; 4] {
        let upper = self.body.segment_length(if side == Side::Left { SegmentId::A1 } else { SegmentId::B1 });
        let shoulder = pose.landmark(self.body, Landmark::Shoulder(side));
        let grip = yeadon_to_benchmark() * (grip - self.contacts.seat);
        let v = pose.orientation(SegmentId::C).transpose() * (grip - shoulder);
        let d = v.norm();
        let cos_elbow =
            ((d * d - upper * upper - forearm * forearm) / (2.0 * upper * forearm)).clamp(-1.0, 1.0);
        let elbow = cos_elbow.acos();
        let at_shoulder = (forearm * elbow.sin() / d).clamp(-1.0, 1.0).asin();
        let u = v / d;
        let adduction = (-u.x).clamp(-1.0, 1.0).asin();
        let extension = u.y.atan2(-u.z) + at_shoulder;
        [extension, adduction, sign * 2f64.to_radians(), -elbow]
    }

    /// Distance along its segment from the segment's origin to a hand or foot landmark.
    fn offset(&self, landmark: Landmark) -> f64 {
        self.body.landmark_local(landmark).1.norm()
    }

    fn unreachable(&self, target: &'static str, distance: f64, reach: f64, limb: &str) -> RiderError {
        RiderError::Unreachable {
            rider: self.rider.into(),
            bicycle: self.bicycle.into(),
            target,
            detail: format!("it is {distance:.4} m away and the {limb} reaches {reach:.4} m"),
        }
    }

    /// Newton's method on `residual` over the angles `names`, from `guess`: Levenberg-Marquardt steps
    /// with a forward-difference Jacobian, which become plain Newton steps near the solution. With
    /// more residuals than angles it is a least-squares fit and any miss is accepted (and returned);
    /// otherwise the residual must vanish. Leaves the solution in `cfg`.
    fn newton(
        &self,
        cfg: &mut Configuration,
        names: &[&'static str],
        guess: &[f64],
        residual: impl Fn(&Configuration) -> Vec<f64>,
        limb: &'static str,
    ) -> Result<f64, RiderError> {
        let n = names.len();
        let at = |x: &DVector<f64>| {
            let mut c = cfg.clone();
            for (name, v) in names.iter().zip(x.iter()) {
                // Intermediate iterates may leave a joint's range; only the solution is checked.
                c.set_unchecked(name, *v);
            }
            DVector::from_vec(residual(&c))
        };
        let mut x = DVector::from_column_slice(guess);
        let mut r = at(&x);
        let least_squares = r.len() > n;
        let (mut iterations, mut damping) = (0, 1e-6);
        while r.norm() > 1e-14 && iterations < 200 && damping < 1e12 {
            iterations += 1;
            let mut jacobian = DMatrix::zeros(r.len(), n);
            for j in 0..n {
                let h = 1e-7;
                let mut xh = x.clone();
                xh[j] += h;
                jacobian.set_column(j, &((at(&xh) - &r) / h));
            }
            let normal = jacobian.transpose() * &jacobian;
            let gradient = jacobian.transpose() * &r;
            loop {
                let mut damped = normal.clone();
                for k in 0..n {
                    damped[(k, k)] += damping * (normal[(k, k)] + 1e-12);
                }
                let Some(step) = damped.lu().solve(&(-&gradient)) else {
                    damping *= 10.0;
                    continue;
                };
                let small = step.norm() < 1e-15;
                let trial = &x + step;
                let rt = at(&trial);
                if least_squares && (small || r.norm() - rt.norm() < 1e-15 * r.norm()) {
                    damping = f64::INFINITY;
                    if rt.norm() < r.norm() {
                        (x, r) = (trial, rt);
                    }
                    break;
                }
                if rt.norm() < r.norm() {
                    (x, r) = (trial, rt);
                    damping = (damping / 10.0).max(1e-15);
                    break;
                }
                damping *= 10.0;
                if damping > 1e12 {
                    break;
                }
            }
        }
        if !least_squares && r.norm() > 1e-10 {
            return Err(RiderError::NoConvergence {
                rider: self.rider.into(),
                bicycle: self.bicycle.into(),
                limb,
                residual: r.norm(),
                iterations,
            });
        }
        for (name, v) in names.iter().zip(x.iter()) {
            self.set(cfg, name, *v)?;
        }
        Ok(r.norm())
    }
}

fn thigh(side: Side) -> SegmentId {
    if side == Side::Left {
        SegmentId::J1
    } else {
        SegmentId::K1
    }
}
