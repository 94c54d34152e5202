//! The unposed body: the 40 solids built from the measurements, grouped into the 11 segments with
//! their mass properties in their own frames, the joint offsets, and any warnings.

use std::fmt;

use nalgebra::Vector3;

use crate::density::{DensitySet, Group};
use crate::error::{Problem, YeadonError};
use crate::inertia::MassProperties;
use crate::measurements::Measurements;
use crate::segment::{Landmark, SegmentId};
use crate::solid::{Arithmetic, Solid};
use crate::stadium::{Fit, Stadium};

/// Which published arithmetic to reproduce instead of this crate's exact model, to compare with
/// numbers the yeadon package printed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Emulation {
    /// This crate's model: the acromion as in yeadon 1.0-2.0.1 (`r = 0.57 r(Ls4)`), exact solid
    /// integrals, inertias rotated as `R I R^T`.
    #[default]
    None,
    /// yeadon 0.8-0.95 (2011-2012, used for the dissertation's riders): acromion `r = 0.6 r(Ls4)`,
    /// `t = 0.6 w(Ls4)/2 - r`; the published x-moment term; a solid whose origin-end stadium is a
    /// circle lofted as a cone.
    Yeadon095,
    /// yeadon 1.0 (2013, before 1.1): the published x-moment term and the mirrored mass centres of
    /// circle-to-circle solids (below), inertias rotated correctly.
    Yeadon10,
    /// yeadon 1.1 through 2.0.1 (2014 on; 2.0.1 is the newest release): the published x-moment
    /// term; the mass centre of every circle-to-circle solid mirrored about its mid-height; and every
    /// solid's and segment's inertia rotated into the Yeadon frame as `R^T I R` (yeadon 1.1 changed
    /// `rotate_inertia` and its callers kept passing `v_yeadon = R v_segment` matrices), which is
    /// wrong unless a segment's rotation is a half turn or its inertia is axisymmetric about the
    /// rotation axis. All three are unchanged in 2.0.1, which this reproduces to round-off (masses
    /// and inertias of the body and its segments within 1e-15 relative, mass centres within
    /// 3e-16 m, posed or not, with left and right averaged as the package's default does). Seated on
    /// the Rigid, Jason's benchmark inertia is 2.0% larger in `IBxx` and 1.9% in `IByy` with it than
    /// with [`Emulation::None`].
    Yeadon11To201,
    /// Any combination of the slips, to see what each one does.
    Custom(Quirks),
}

/// The yeadon package's departures from the exact model, one by one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Quirks {
    /// Acromion stadium `r = 0.6 r(Ls4)`, `t = 0.6 w(Ls4)/2 - r` (yeadon 0.8-0.95) instead of
    /// `r = 0.57 r(Ls4)`, `t = w(Ls4)/2 - r`.
    pub acromion_06: bool,
    /// Solid arithmetic: see [`Arithmetic`].
    pub arithmetic: Arithmetic,
    /// Solid and segment inertias rotated into the Yeadon frame as `R^T I R` (yeadon 1.1-2.0.1).
    pub transposed_rotation: bool,
}

impl Emulation {
    /// The slips this emulation reproduces.
    pub fn quirks(self) -> Quirks {
        let published = |cone_from_circle, mirrored_cone_center| Arithmetic {
            yeadon_x_moment: true,
            cone_from_circle,
            mirrored_cone_center,
        };
        match self {
            Emulation::None => Quirks::default(),
            Emulation::Yeadon095 => {
                Quirks { acromion_06: true, arithmetic: published(true, false), transposed_rotation: false }
            }
            Emulation::Yeadon10 => {
                Quirks { acromion_06: false, arithmetic: published(false, true), transposed_rotation: false }
            }
            Emulation::Yeadon11To201 => {
                Quirks { acromion_06: false, arithmetic: published(false, true), transposed_rotation: true }
            }
            Emulation::Custom(q) => q,
        }
    }
}

/// How to build a body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// Density set (default Dempster).
    pub density: DensitySet,
    /// Average left and right limb measurements before building (default true, as the package).
    pub symmetric: bool,
    /// Published arithmetic to reproduce (default none).
    pub emulation: Emulation,
}

impl Default for Options {
    fn default() -> Self {
        Options { density: DensitySet::Dempster, symmetric: true, emulation: Emulation::None }
    }
}

/// A measured stadium the model could not use as it is: the yeadon package warns and uses a circle.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    /// The stadium, e.g. `Ls1: umbilicus`.
    pub stadium: &'static str,
    /// The measurements it came from, e.g. `Ls1p` and `Ls1w`.
    pub measurements: (&'static str, &'static str),
    /// perimeter / width (or depth / width for `Ls4`).
    pub ratio: f64,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (a, b) = self.measurements;
        if a.ends_with('d') && !self.stadium.contains("heel") {
            write!(
                f,
                "stadium `{}`: depth `{a}` exceeds width `{b}` (ratio {:.3}), so it was made a circle with the width as diameter",
                self.stadium, self.ratio
            )
        } else {
            write!(
                f,
                "stadium `{}`: `{a}`/`{b}` = {:.3} is not between 2 and pi, so it was made a circle of the same perimeter",
                self.stadium, self.ratio
            )
        }
    }
}

/// A segment of the unposed body: which solids, which way they stack, and its mass properties in its
/// own frame.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SegmentModel {
    /// Indices into the body's solids.
    pub solids: std::ops::Range<usize>,
    /// +1 if the solids stack along the segment's +z, -1 along -z.
    pub direction: f64,
    /// Distance of each solid's near face from the origin, and the total length last.
    pub faces: Vec<f64>,
    /// Mass properties in the segment frame.
    pub local: MassProperties,
}

/// The unposed body (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    options: Options,
    measurements: Measurements,
    solids: Vec<Solid>,
    pub(crate) segments: Vec<SegmentModel>,
    /// Shoulder joint centres from the chest origin, in the chest frame: (x = half the Ls4 width, z).
    pub(crate) shoulder: (f64, f64),
    /// Hip joint centres from the pelvis origin, in the pelvis frame: x = half of (t + r) of Ls0.
    pub(crate) hip: f64,
    warnings: Vec<Warning>,
    scale: f64,
}

/// Builds the stadia and solids, collecting warnings and failing on impossible input.
struct Builder<'a> {
    m: &'a Measurements,
    arithmetic: Arithmetic,
    density: DensitySet,
    warnings: Vec<Warning>,
}

impl Builder<'_> {
    fn value(&self, name: &str) -> f64 {
        self.m.get(name).expect("known measurement name")
    }

    fn error(&self, name: &str, problem: Problem) -> YeadonError {
        YeadonError::at(self.m.file(), self.m.line(name), problem)
    }

    /// The stadium of perimeter `p` and width (or, with `depth`, depth) `w`.
    fn stadium(
        &mut self,
        label: &'static str,
        p: &'static str,
        w: &'static str,
    ) -> Result<Stadium, YeadonError> {
        let (pv, wv) = (self.value(p), self.value(w));
        let fit = Stadium::from_perimeter_width(pv, wv);
        self.finish(label, (p, w), fit, pv, wv)
    }

    /// The stadium of depth `d` and width `w`.
    fn stadium_dw(
        &mut self,
        label: &'static str,
        d: &'static str,
        w: &'static str,
    ) -> Result<Stadium, YeadonError> {
        let fit = Stadium::from_depth_width(self.value(d), self.value(w));
        self.finish(label, (d, w), fit, self.value(d), self.value(w))
    }

    fn finish(
        &mut self,
        label: &'static str,
        names: (&'static str, &'static str),
        fit: Fit,
        p: f64,
        w: f64,
    ) -> Result<Stadium, YeadonError> {
        match fit {
            Fit::Exact(s) => Ok(s),
            Fit::MadeCircle { stadium, ratio } => {
                self.warnings.push(Warning { stadium: label, measurements: names, ratio });
                Ok(stadium)
            }
            Fit::Impossible => Err(self.error(
                names.0,
                Problem::ImpossibleStadium { perimeter: names.0.into(), width: names.1.into(), p, w },
            )),
        }
    }

    /// A circle of perimeter `p`.
    fn circle(&self, p: &str) -> Stadium {
        Stadium::circle(self.value(p))
    }

    /// `far - near`, which must be positive: `far` is measured further along from the same origin.
    fn height(&self, near: Option<&'static str>, far: &'static str) -> Result<f64, YeadonError> {
        let h = self.value(far) - near.map_or(0.0, |n| self.value(n));
        if h > 0.0 {
            Ok(h)
        } else {
            let near = near.unwrap_or("its origin");
            Err(self.error(far, Problem::NotBeyond { name: far.into(), previous: near.into() }))
        }
    }

    fn solid(
        &self,
        name: &'static str,
        label: &'static str,
        near: Stadium,
        far: Stadium,
        h: f64,
        group: Group,
    ) -> Solid {
        Solid::stadium_solid(name, label, near, far, h, self.density.density(group), self.arithmetic)
    }
}

/// Names of one limb's measurements and solids, so both sides share one builder.
struct ArmNames {
    lengths: [&'static str; 6],
    perimeters: [&'static str; 8],
    widths: [&'static str; 4],
    solids: [&'static str; 7],
    stadia: [&'static str; 4],
}

const LEFT_ARM: ArmNames = ArmNames {
    lengths: ["La2L", "La3L", "La4L", "La5L", "La6L", "La7L"],
    perimeters: ["La0p", "La1p", "La2p", "La3p", "La4p", "La5p", "La6p", "La7p"],
    widths: ["La4w", "La5w", "La6w", "La7w"],
    solids: ["a0", "a1", "a2", "a3", "a4", "a5", "a6"],
    stadia: ["La4: wrist joint centre", "La5: base of thumb", "La6: knuckles", "La7: fingernails"],
};

const RIGHT_ARM: ArmNames = ArmNames {
    lengths: ["Lb2L", "Lb3L", "Lb4L", "Lb5L", "Lb6L", "Lb7L"],
    perimeters: ["Lb0p", "Lb1p", "Lb2p", "Lb3p", "Lb4p", "Lb5p", "Lb6p", "Lb7p"],
    widths: ["Lb4w", "Lb5w", "Lb6w", "Lb7w"],
    solids: ["b0", "b1", "b2", "b3", "b4", "b5", "b6"],
    stadia: ["Lb4: wrist joint centre", "Lb5: base of thumb", "Lb6: knuckles", "Lb7: fingernails"],
};

struct LegNames {
    lengths: [&'static str; 7],
    perimeters: [&'static str; 9],
    widths: [&'static str; 2],
    depth: &'static str,
    solids: [&'static str; 9],
    stadia: [&'static str; 3],
}

const LEFT_LEG: LegNames = LegNames {
    lengths: ["Lj1L", "Lj3L", "Lj4L", "Lj5L", "Lj6L", "Lj8L", "Lj9L"],
    perimeters: ["Lj1p", "Lj2p", "Lj3p", "Lj4p", "Lj5p", "Lj6p", "Lj7p", "Lj8p", "Lj9p"],
    widths: ["Lj8w", "Lj9w"],
    depth: "Lj6d",
    solids: ["j0", "j1", "j2", "j3", "j4", "j5", "j6", "j7", "j8"],
    stadia: ["Lj6: heel", "Lj8: ball", "Lj9: toe nails"],
};

const RIGHT_LEG: LegNames = LegNames {
    lengths: ["Lk1L", "Lk3L", "Lk4L", "Lk5L", "Lk6L", "Lk8L", "Lk9L"],
    perimeters: ["Lk1p", "Lk2p", "Lk3p", "Lk4p", "Lk5p", "Lk6p", "Lk7p", "Lk8p", "Lk9p"],
    widths: ["Lk8w", "Lk9w"],
    depth: "Lk6d",
    solids: ["k0", "k1", "k2", "k3", "k4", "k5", "k6", "k7", "k8"],
    stadia: ["Lk6: heel", "Lk8: ball", "Lk9: toe nails"],
};

const ARM_LABELS: [&str; 7] = [
    "shoulder joint centre",
    "mid-arm",
    "elbow joint centre",
    "maximum forearm perimeter",
    "wrist joint centre",
    "base of thumb",
    "knuckles",
];

const LEG_LABELS: [&str; 9] = [
    "hip joint centre",
    "crotch",
    "mid-thigh",
    "knee joint centre",
    "maximum calf perimeter",
    "ankle joint centre",
    "heel",
    "arch",
    "ball",
];

impl Body {
    /// Builds the body from `measurements` (errors name their file and lines).
    pub fn new(measurements: &Measurements, options: &Options) -> Result<Body, YeadonError> {
        let measurements = if options.symmetric { measurements.averaged() } else { measurements.clone() };
        let mut b = Builder {
            m: &measurements,
            arithmetic: options.emulation.quirks().arithmetic,
            density: options.density,
            warnings: Vec::new(),
        };
        let mut solids = Vec::with_capacity(40);

        // Torso.
        let ls0 = b.stadium("Ls0: hip joint centre", "Ls0p", "Ls0w")?;
        let ls1 = b.stadium("Ls1: umbilicus", "Ls1p", "Ls1w")?;
        let ls2 = b.stadium("Ls2: lowest front rib", "Ls2p", "Ls2w")?;
        let ls3 = b.stadium("Ls3: nipple", "Ls3p", "Ls3w")?;
        let ls4 = b.stadium_dw("Ls4: shoulder joint centre", "Ls4d", "Ls4w")?;
        let acromion = if options.emulation.quirks().acromion_06 {
            let radius = 0.6 * ls4.radius;
            Stadium::new(0.6 * ls4.width() / 2.0 - radius, radius)
        } else {
            let radius = 0.57 * ls4.radius;
            Stadium::new(ls4.width() / 2.0 - radius, radius)
        };
        let (neck, nose, ear) = (b.circle("Ls5p"), b.circle("Ls6p"), b.circle("Ls7p"));
        let h = [
            b.height(None, "Ls1L")?,
            b.height(Some("Ls1L"), "Ls2L")?,
            b.height(Some("Ls2L"), "Ls3L")?,
            b.height(Some("Ls3L"), "Ls4L")?,
            b.height(Some("Ls4L"), "Ls5L")?,
            b.height(None, "Ls6L")?,
            b.height(Some("Ls6L"), "Ls7L")?,
            b.height(Some("Ls7L"), "Ls8L")?,
        ];
        solids.push(b.solid("s0", "hip joint centre", ls0, ls1, h[0], Group::AbdomenPelvis));
        solids.push(b.solid("s1", "umbilicus", ls1, ls2, h[1], Group::AbdomenPelvis));
        solids.push(b.solid("s2", "lowest front rib", ls2, ls3, h[2], Group::Thorax));
        solids.push(b.solid("s3", "nipple", ls3, ls4, h[3], Group::Thorax));
        solids.push(b.solid("s4", "shoulder joint centre", ls4, acromion, h[4], Group::Shoulders));
        solids.push(b.solid("s5", "acromion", neck, nose, h[5], Group::HeadNeck));
        solids.push(b.solid("s6", "beneath nose", nose, ear, h[6], Group::HeadNeck));
        let head_density = options.density.density(Group::HeadNeck);
        solids.push(Solid::semi_ellipsoid("s7", "above ear", b.value("Ls7p"), h[7], head_density));

        for arm in [&LEFT_ARM, &RIGHT_ARM] {
            let n = arm;
            let mut stadia: Vec<Stadium> = n.perimeters[..4].iter().map(|p| b.circle(p)).collect();
            for k in 0..4 {
                stadia.push(b.stadium(n.stadia[k], n.perimeters[4 + k], n.widths[k])?);
            }
            let l = |k: usize| b.value(n.lengths[k]);
            let upper = l(0);
            let heights = [
                0.5 * upper,
                upper - 0.5 * upper,
                b.height(Some(n.lengths[0]), n.lengths[1])?,
                b.height(Some(n.lengths[1]), n.lengths[2])?,
                b.height(None, n.lengths[3])?,
                b.height(Some(n.lengths[3]), n.lengths[4])?,
                b.height(Some(n.lengths[4]), n.lengths[5])?,
            ];
            let groups = [
                Group::UpperArm,
                Group::UpperArm,
                Group::Forearm,
                Group::Forearm,
                Group::Hand,
                Group::Hand,
                Group::Hand,
            ];
            for k in 0..7 {
                solids.push(b.solid(
                    n.solids[k],
                    ARM_LABELS[k],
                    stadia[k],
                    stadia[k + 1],
                    heights[k],
                    groups[k],
                ));
            }
        }

        for leg in [&LEFT_LEG, &RIGHT_LEG] {
            let n = leg;
            let hip_perimeter = std::f64::consts::PI * (ls0.radius * ls0.width()).abs().sqrt();
            let mut stadia = vec![Stadium::circle(hip_perimeter)];
            stadia.extend(n.perimeters[..5].iter().map(|p| b.circle(p)));
            stadia.push(b.stadium(n.stadia[0], n.perimeters[5], n.depth)?.turned());
            stadia.push(b.circle(n.perimeters[6]));
            stadia.push(b.stadium(n.stadia[1], n.perimeters[7], n.widths[0])?);
            stadia.push(b.stadium(n.stadia[2], n.perimeters[8], n.widths[1])?);
            let l = |k: usize| b.value(n.lengths[k]);
            let mid_thigh = 0.5 * (l(1) + l(0));
            let arch = 0.5 * (l(5) + l(4));
            // The knee beyond the crotch and the ball beyond the heel keep the mid-levels in between.
            b.height(Some(n.lengths[0]), n.lengths[1])?;
            b.height(Some(n.lengths[4]), n.lengths[5])?;
            let heights = [
                b.height(None, n.lengths[0])?,
                mid_thigh - l(0),
                l(1) - mid_thigh,
                b.height(Some(n.lengths[1]), n.lengths[2])?,
                b.height(Some(n.lengths[2]), n.lengths[3])?,
                b.height(None, n.lengths[4])?,
                arch - l(4),
                l(5) - arch,
                b.height(Some(n.lengths[5]), n.lengths[6])?,
            ];
            let groups = [
                Group::Thigh,
                Group::Thigh,
                Group::Thigh,
                Group::LowerLeg,
                Group::LowerLeg,
                Group::Foot,
                Group::Foot,
                Group::Foot,
                Group::Foot,
            ];
            for k in 0..9 {
                solids.push(b.solid(
                    n.solids[k],
                    LEG_LABELS[k],
                    stadia[k],
                    stadia[k + 1],
                    heights[k],
                    groups[k],
                ));
            }
        }
        let warnings = std::mem::take(&mut b.warnings);

        // Scale every density so the body has the measured total mass.
        let unscaled: f64 = solids.iter().map(|s| s.mass).sum();
        let scale = measurements.total_mass.map_or(1.0, |m| m / unscaled);
        if scale != 1.0 {
            solids = solids.into_iter().map(|s| s.scaled(scale)).collect();
        }

        let shoulder = (0.5 * ls4.width(), solids[3].height);
        let hip = 0.5 * (ls0.thickness + ls0.radius);
        let ranges = [0..2, 2..3, 3..8, 8..10, 10..15, 15..17, 17..22, 22..25, 25..31, 31..34, 34..40];
        let segments = SegmentId::ALL
            .iter()
            .zip(ranges)
            .map(|(id, range)| segment_model(&solids, range, if id.is_limb() { -1.0 } else { 1.0 }))
            .collect();
        Ok(Body { options: *options, measurements, solids, segments, shoulder, hip, warnings, scale })
    }

    /// The options the body was built with.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// The measurements as used (left and right averaged when symmetric).
    pub fn measurements(&self) -> &Measurements {
        &self.measurements
    }

    /// The 40 solids in the package's order (s0-s7, a0-a6, b0-b6, j0-j8, k0-k8), in their own frames.
    pub fn solids(&self) -> &[Solid] {
        &self.solids
    }

    /// The solids of segment `id`.
    pub fn segment_solids(&self, id: SegmentId) -> &[Solid] {
        &self.solids[self.segments[id.index()].solids.clone()]
    }

    /// Mass properties of segment `id` in its own frame: mass centre from its origin, inertia about
    /// the mass centre in its axes.
    pub fn segment_local(&self, id: SegmentId) -> &MassProperties {
        &self.segments[id.index()].local
    }

    /// Distance from the origin of `id` to the far end of its last solid \[m\].
    pub fn segment_length(&self, id: SegmentId) -> f64 {
        *self.segments[id.index()].faces.last().expect("segments have solids")
    }

    /// The segment a landmark is on and its position in that segment's frame.
    pub fn landmark_local(&self, landmark: Landmark) -> (SegmentId, Vector3<f64>) {
        let (id, k) = landmark.location();
        let s = &self.segments[id.index()];
        (id, Vector3::new(0.0, 0.0, s.direction * s.faces[k]))
    }

    /// Total mass \[kg\].
    pub fn mass(&self) -> f64 {
        self.segments.iter().map(|s| s.local.mass).sum()
    }

    /// The factor every density was multiplied by to reach the measured total mass (1 without one).
    pub fn density_scale(&self) -> f64 {
        self.scale
    }

    /// Stadia that were made circles, as the yeadon package warns.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }
}

/// Stacks `solids[range]` along `direction` z and sums their mass properties in the segment frame.
fn segment_model(solids: &[Solid], range: std::ops::Range<usize>, direction: f64) -> SegmentModel {
    let mut faces = vec![0.0];
    for s in &solids[range.clone()] {
        faces.push(faces.last().unwrap() + s.height);
    }
    let parts: Vec<MassProperties> = solids[range.clone()]
        .iter()
        .zip(&faces)
        .map(|(s, face)| MassProperties {
            mass: s.mass,
            center: Vector3::new(0.0, 0.0, direction * (face + s.center)),
            inertia: s.inertia(),
        })
        .collect();
    let local = MassProperties::combine(&parts);
    SegmentModel { solids: range, direction, faces, local }
}
