//! The posed human: every solid and segment, and the whole body, with mass, mass centre and inertia
//! about the mass centre in the Yeadon frame.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};

use crate::body::{Body, Options, Warning};
use crate::configuration::Configuration;
use crate::error::YeadonError;
use crate::inertia::MassProperties;
use crate::measurements::Measurements;
use crate::pose::Pose;
use crate::segment::{Landmark, Segment, SegmentId};
use crate::solid::Solid;

/// A body in a configuration (see the crate doc for the frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Human {
    body: Body,
    configuration: Configuration,
    pose: Pose,
    segments: Vec<Segment>,
    solids: Vec<MassProperties>,
    whole: MassProperties,
}

impl Human {
    /// Builds the body from `measurements` and poses it in `configuration`.
    pub fn new(
        measurements: &Measurements,
        configuration: &Configuration,
        options: &Options,
    ) -> Result<Human, YeadonError> {
        Ok(Human::posed(Body::new(measurements, options)?, configuration.clone()))
    }

    /// Reads a measurement file and a configuration file (or uses the zero configuration).
    pub fn from_files(
        measurements: impl AsRef<Path>,
        configuration: Option<&Path>,
        options: &Options,
    ) -> Result<Human, YeadonError> {
        let m = Measurements::from_file(measurements)?;
        let c = match configuration {
            Some(path) => Configuration::from_file(path)?,
            None => Configuration::zero(),
        };
        Human::new(&m, &c, options)
    }

    /// Poses an already built body.
    pub fn posed(body: Body, configuration: Configuration) -> Human {
        let pose = Pose::new(&body, &configuration);
        let transposed = body.options().emulation.quirks().transposed_rotation;
        let to_yeadon = |local: &MassProperties, origin: &Vector3<f64>, r: &Matrix3<f64>| {
            let mut global = local.transformed(r, origin);
            if transposed {
                global.inertia = r.transpose() * local.inertia * r;
            }
            global
        };
        let mut segments = Vec::with_capacity(11);
        let mut solids = Vec::with_capacity(40);
        for id in SegmentId::ALL {
            let (origin, r) = (pose.origin(id), pose.orientation(id));
            let local = *body.segment_local(id);
            segments.push(Segment {
                id,
                origin,
                orientation: r,
                length: body.segment_length(id),
                local,
                global: to_yeadon(&local, &origin, &r),
            });
            let model = &body.segments[id.index()];
            for (solid, face) in body.segment_solids(id).iter().zip(&model.faces) {
                let part = MassProperties {
                    mass: solid.mass,
                    center: Vector3::new(0.0, 0.0, model.direction * (face + solid.center)),
                    inertia: solid.inertia(),
                };
                solids.push(to_yeadon(&part, &origin, &r));
            }
        }
        let whole = MassProperties::combine(segments.iter().map(|s| &s.global));
        Human { body, configuration, pose, segments, solids, whole }
    }

    /// The same body in another configuration.
    pub fn reposed(&self, configuration: Configuration) -> Human {
        Human::posed(self.body.clone(), configuration)
    }

    /// The unposed body.
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// The configuration.
    pub fn configuration(&self) -> &Configuration {
        &self.configuration
    }

    /// Segment origins and orientations.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// Total mass \[kg\].
    pub fn mass(&self) -> f64 {
        self.whole.mass
    }

    /// Mass centre in the Yeadon frame \[m\].
    pub fn center_of_mass(&self) -> Vector3<f64> {
        self.whole.center
    }

    /// Inertia about the mass centre in the Yeadon frame \[kg m^2\].
    pub fn inertia(&self) -> Matrix3<f64> {
        self.whole.inertia
    }

    /// Whole-body mass properties in the Yeadon frame.
    pub fn mass_properties(&self) -> &MassProperties {
        &self.whole
    }

    /// Segment `id`, placed.
    pub fn segment(&self, id: SegmentId) -> &Segment {
        &self.segments[id.index()]
    }

    /// The 11 segments in [`SegmentId::ALL`] order.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The 40 solids (shape, own-frame properties) in the package's order.
    pub fn solids(&self) -> &[Solid] {
        self.body.solids()
    }

    /// Mass properties of solid `index` (of [`solids`](Self::solids)) in the Yeadon frame.
    pub fn solid_global(&self, index: usize) -> &MassProperties {
        &self.solids[index]
    }

    /// The solid named `name` (`s0`, ..., `k8`) and its Yeadon-frame mass properties.
    pub fn solid(&self, name: &str) -> Option<(&Solid, &MassProperties)> {
        let i = self.body.solids().iter().position(|s| s.name == name)?;
        Some((&self.body.solids()[i], &self.solids[i]))
    }

    /// The listed segments taken as one rigid body, in the Yeadon frame.
    pub fn combine(&self, ids: &[SegmentId]) -> MassProperties {
        MassProperties::combine(ids.iter().map(|id| &self.segments[id.index()].global))
    }

    /// Position of `landmark` in the Yeadon frame \[m\].
    pub fn landmark(&self, landmark: Landmark) -> Vector3<f64> {
        self.pose.landmark(&self.body, landmark)
    }

    /// Stadia that were made circles (the yeadon package's warnings), one sentence each.
    pub fn warnings(&self) -> &[Warning] {
        self.body.warnings()
    }
}
