//! Seating a Yeadon rider on a bicycle, as BicycleParameters does (`rider.py`, `Bicycle.add_rider`):
//! solve the arm and leg angles so the rider sits on the seat with the hands on the grips and the
//! feet on the bottom bracket, express the rider's mass, mass centre and inertia in the benchmark
//! frame, and lump the rigid rider into the bicycle's rear frame. For Moore's arms model it also gives
//! the four arm segments and the bicycle with the armless rider.
//!
//! ```
//! use bicycle::rider::{seat, BicycleGeometry, Rider};
//!
//! let jason = Rider::builtin("jason").unwrap();
//! let rigid = BicycleGeometry::builtin("rigid").unwrap();
//! let seated = seat(&jason, &rigid).unwrap();
//! assert!((seated.rider.mB - 83.5).abs() < 1e-9);
//! assert!((seated.combined.mB - (83.5 + 22.9)).abs() < 1e-9);
//! ```
//!
//! Built-in data (`data/riders`, `data/bicycles`, each directory's README naming the sources): the
//! riders of BicycleParameters ([`BUILTIN_RIDERS`]) with their configuration files for particular
//! bicycles, and its measured bicycles ([`BUILTIN_BICYCLES`], computed from their raw measurements by
//! `crate::params`).

mod arms;
mod error;
mod frames;
mod riders;
mod seat;

pub use crate::data::BUILTIN_BICYCLES;
pub use crate::params::{BicycleGeometry, SeatGeometry, MEASURED_NAMES};
pub use arms::{y_rot, ArmSegment, ArmsParameters};
pub use error::RiderError;
pub use frames::{
    lump_into_rear_frame, lump_uncertain, rear_frame, with_rear_frame, yeadon_to_benchmark, Contacts,
    REAR_FRAME,
};
pub use riders::{Hunch, Rider, BUILTIN_RIDERS};
pub use seat::{
    seat, seat_with, ArmTwist, FootPoint, HandPoint, RiderInertia, Seated, Seating, DEFAULT_ELBOW_FLEXION,
};

#[cfg(test)]
mod tests;
