//! `yeadon`: Yeadon's (1990) inertia model of the human body.
//!
//! 95 body measurements build 39 stadium solids and a semi-ellipsoid, grouped into 11 rigid segments
//! (pelvis, thorax, chest-head, upper arms, forearm-hands, thighs, shank-feet) posed by 21 joint
//! angles. The result is each solid's, each segment's and the whole body's mass, mass centre and
//! inertia in the Yeadon frame: origin at the centre of the hip joint centre stadium `Ls0`, x to the
//! left, y backward, z up.
//!
//! It follows the yeadon Python package (chrisdembia/yeadon) in its inputs and geometry, but not in
//! three slips of its arithmetic, which [`Emulation`] can reproduce for comparison: the x-moment
//! term of Yeadon 1990-ii's stadium solid (see [`solid`]; every release), the mass centre of each
//! truncated cone mirrored about its mid-height (from 1.0), and the inertia rotation transposed
//! (from 1.1). All three are in every release from 1.1 through 2.0.1, the newest, and
//! [`Emulation::Yeadon11To201`] reproduces yeadon 2.0.1 to round-off (the body's and the segments'
//! masses and inertias within 1e-15 relative, mass centres within 3e-16 m, posed or not).
//! Integrating every solid over its volume and the posed body as a cloud of points
//! (`tests/quadrature.rs`) agrees with this crate's exact model to 1e-13 and not with the package.
//! The slips matter on a bicycle: seated on the Rigid, Jason's benchmark inertia is larger under the
//! package's arithmetic by 2.0% in `IBxx`, 1.9% in `IByy`, 1.3% in `IBzz` and 1.3% in `IBxz`, and
//! his mass centre 4.7 mm lower, chiefly from the cone mass centres. yeadon 0.8-0.95's acromion and
//! cone rule are [`Emulation::Yeadon095`].
//!
//! Not reproduced at all: the package's building of the right arm from the left arm's stadia (so
//! with `symmetric: false` the right arm differs), and two faults of its state from 1.0 through
//! 2.0.1: `Human(measurements, "cfg.txt")` reads the configuration file but leaves the body in the
//! zero configuration (2.0's `set_CFG_from_file` poses it), and scaling a body to a measured
//! `totalmass` scales the class's densities, and so every body built after it in the same process.
//!
//! ```
//! use yeadon::{Configuration, Human, Measurements, Options};
//!
//! let m = Measurements::parse(include_str!("../tests/data/male1.txt"), "male1.txt").unwrap();
//! let human = Human::new(&m, &Configuration::zero(), &Options::default()).unwrap();
//! assert!((human.mass() - 58.200488588422544).abs() < 1e-9);
//! assert!(human.center_of_mass().x.abs() < 1e-15);
//! ```
#![warn(missing_docs)]

pub mod body;
pub mod configuration;
pub mod density;
pub mod error;
pub mod human;
pub mod inertia;
pub mod measurements;
pub mod pose;
pub mod segment;
pub mod solid;
pub mod stadium;
mod text;

pub use body::{Body, Emulation, Options, Quirks, Warning};
pub use configuration::{Configuration, ANGLE_NAMES};
pub use density::{DensitySet, Group};
pub use error::{Problem, YeadonError};
pub use human::Human;
pub use inertia::{euler_123, MassProperties};
pub use measurements::{Measurements, MEASUREMENT_NAMES};
pub use pose::Pose;
pub use segment::{Landmark, Segment, SegmentId, Side};
pub use solid::{Arithmetic, Shape, Solid};
pub use stadium::{Alignment, Stadium};
pub use text::Separator;
