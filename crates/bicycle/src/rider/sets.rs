//! Parameter sets of a rider seated on a bicycle (`--params rigid+jason`). What the rider's segments
//! become is each component's to say (`crate::components`, [`RiderPart`]): lumped into the rear frame
//! by the base, the upper body above the seat as the leaning body, the arm segments as the arms.

use super::error::RiderError;
use super::geometry::BicycleGeometry;
use super::riders::Rider;
use super::seat::{seat_with, Seating};
use crate::components::{self, RiderPart};
use crate::params::{ParameterSet, CONVERSION};

/// The built-in rider `rider` seated on the built-in bicycle `bicycle`, as the parameters of a model
/// with `components` (the first is the base, the Whipple bicycle).
pub fn seated_set(bicycle: &str, rider: &str, components: &[&str]) -> Result<ParameterSet, RiderError> {
    seated_set_with(bicycle, rider, components, &Seating::default())
}

/// [`seated_set`] with other seating rules (the 2011 ones behind the dissertation's numbers). The
/// last component that makes something of a rider says what (the base lumps it).
pub fn seated_set_with(
    bicycle: &str,
    rider: &str,
    components: &[&str],
    seating: &Seating,
) -> Result<ParameterSet, RiderError> {
    let geometry = BicycleGeometry::builtin(bicycle)?;
    let seated = seat_with(&Rider::builtin(rider)?, &geometry, seating)?;
    let part = components::of(components).into_iter().rev().find_map(|c| match c.rider() {
        RiderPart::None => None,
        RiderPart::Unsupported => Some(Err(RiderError::NotForModel { component: c.name() })),
        RiderPart::Seats { set, how } => Some(Ok((set, how))),
    });
    let (make, how) = part.unwrap_or(Err(RiderError::NotForModel { component: "whipple" }))?;
    let mut set = make(&seated, &geometry);
    let rules = if *seating == Seating::bicycleparameters_2011() { "@2011" } else { "" };
    set.name = format!("{bicycle}+{rider}{rules}");
    set.source = format!(
        "rider {rider} (Yeadon measurements) seated on bicycle {bicycle} by bicycle::rider as \
         BicycleParameters does, {how}; the sources are in crates/bicycle/data/riders and \
         data/bicycles; {CONVERSION}"
    );
    Ok(set)
}
