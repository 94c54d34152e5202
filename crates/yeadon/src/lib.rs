//! `yeadon`: Yeadon's (1990) inertia model of the human body.
//!
//! 95 body measurements build 39 stadium solids and a semi-ellipsoid, grouped into 11 rigid segments
//! (pelvis, thorax, chest-head, upper arms, forearm-hands, thighs, shank-feet) posed by 21 joint
//! angles. The result is each solid's, each segment's and the whole body's mass, mass centre and
//! inertia in the Yeadon frame: origin at the centre of the hip joint centre stadium `Ls0`, x to the
//! left, y backward, z up.
//!
//! It follows the yeadon Python package (chrisdembia/yeadon) in its inputs and geometry, but not in
//! three published slips, which [`Emulation`] can reproduce for comparison: the x-moment formula of
//! Yeadon 1990-ii (see [`solid`]), the transposed inertia rotation of yeadon 1.1-1.5, and yeadon
//! 0.8-0.95's acromion and cone rule. The package's building of the right arm from the left arm's
//! stadia is not reproduced at all.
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
