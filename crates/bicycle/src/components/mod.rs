//! What the library knows about each model component beyond its equations, one file per component
//! behind [`Component`]: the built-in sets the chapter analyses it with, how a seated Yeadon rider
//! becomes its parameters, and the geometry its parameters must have. What is structural (which parameters
//! are masses, inertias, switches, derived values) the model declares itself, in
//! `ModelInfo::physics`; adding a component is its file in `models/`, its file here and a line in
//! [`ALL`].

mod arms;
mod flexible_rider;
mod gyro;
mod lateral;
mod lean;
mod tyres;
mod whipple;

use crate::params::{ParamError, ParameterSet, Uncertain, CONVERSION};
use crate::rider::{
    seat_with, BicycleGeometry, Hunch, Rider, RiderError, Seated, Seating, DEFAULT_ELBOW_FLEXION,
};

pub use arms::arms_parameters;
pub(crate) use tyres::{
    parameters as tyre_parameters, static_loads as tyre_static_loads, wheels as tyre_wheels, Wheel,
};
pub use whipple::{check_geometry, rear_wheel_radius, set_rear_frame_point};

/// A model component as the analyses see it (the equations' side is `models/src/<name>.rs`).
pub trait Component: Sync {
    /// Its name in model names (`lean`).
    fn name(&self) -> &'static str;

    /// The whole parameter set (built-in names joined by `+`) the chapter analyses the bicycle with
    /// this component alone with.
    fn chapter_set(&self) -> &'static str;

    /// A built-in set holding only this component's own values, to join to a set of another model
    /// (the flywheel's to a leaning rider's); `None` where its values come with the bicycle it is
    /// on (a rider's).
    fn own_set(&self) -> Option<&'static str> {
        None
    }

    /// Whether it is a wheel contact (tyres): its own set joins the chapter set of the others
    /// (`browser-jason-lean+schwalbe-400kpa` for `lean+tyres`), whatever the bicycle and rider.
    fn contact(&self) -> bool {
        false
    }

    /// How a Yeadon rider seated on a bicycle becomes this component's parameters.
    fn rider(&self) -> RiderPart {
        RiderPart::None
    }

    /// What this component's geometry must be at the nominal pitch, if it says (the base: a
    /// positive wheelbase, mass centres above the ground): called with its parameters by their
    /// component-local names and the pitch, which is solved only for a model whose components check.
    fn geometry_check(&self) -> Option<GeometryCheck> {
        None
    }
}

/// A component's geometry check: its parameters by local name, the nominal pitch.
pub type GeometryCheck = fn(&dyn Fn(&str) -> f64, f64) -> Result<(), ParamError>;

/// What a component makes of a seated rider.
#[derive(Clone, Copy)]
pub enum RiderPart {
    /// Nothing: the rider goes where the other components put it (the base lumps it into the rear
    /// frame).
    None,
    /// The whole parameter set of the bicycle with the rider seated, the rider's segments split
    /// between this component's bodies and the rear frame, and how (for the set's source).
    Seats {
        /// The set, from the seated rider and the bicycle's geometry.
        set: fn(&Seated, &BicycleGeometry) -> ParameterSet,
        /// What becomes of the rider's segments, as a phrase.
        how: &'static str,
    },
    /// Its rider cannot be made from Yeadon measurements, because (a clause).
    Unsupported(&'static str),
}

/// Every component: the base first.
pub static ALL: [&dyn Component; 8] = [
    &whipple::Whipple,
    &lateral::Lateral,
    &gyro::Gyro,
    &lean::Lean,
    &flexible_rider::FlexibleRider,
    &arms::Arms,
    &tyres::Tyres,
    &tyres::KickplateTyres,
];

/// The component called `name`.
pub fn find(name: &str) -> Option<&'static dyn Component> {
    ALL.iter().copied().find(|c| c.name() == name)
}

/// The components of a model, in its order (every name of a generated model has an entry: see the
/// test below).
pub fn of(components: &[&str]) -> Vec<&'static dyn Component> {
    components.iter().filter_map(|c| find(c)).collect()
}

/// The contact component (tyres that slip) of a model, if it has one.
pub fn contact(info: &kane_runtime::ModelInfo) -> Option<&'static dyn Component> {
    of(info.components).into_iter().find(|c| c.contact())
}

/// The knife-edge model of a model with a contact component (tyres that slip): the catalogue model
/// of its other components (`whipple` for `whipple+tyres`); `None` for a model without one.
pub fn knife_edge(info: &kane_runtime::ModelInfo) -> Option<&'static dyn kane_runtime::Model> {
    let parts = of(info.components);
    contact(info)?;
    let wanted: Vec<&str> = parts.iter().filter(|c| !c.contact()).map(|c| c.name()).collect();
    crate::models::catalogue().iter().copied().find(|m| m.info().components == wanted.as_slice())
}

/// The built-in rider `rider` seated on the built-in bicycle `bicycle` by today's rules, as the
/// parameters of a model with `components` (the first is the base, the Whipple bicycle).
pub fn seated_set(bicycle: &str, rider: &str, components: &[&str]) -> Result<ParameterSet, RiderError> {
    let geometry = BicycleGeometry::builtin(bicycle)?;
    let rider = Rider::builtin_for(rider, Some(bicycle))?;
    seated_set_with(&geometry, &rider, components, &Seating::default(), &format!("{bicycle}+{}", rider.name))
}

/// `rider` seated on `bicycle` with `seating`, as the parameters (named `name`) of a model with
/// `components`. The last component that makes something of a rider says what (the base lumps it).
/// The bicycle's uncertainties stay on the parameters the rider leaves as they were (the rider has
/// none, and the rear frame it is lumped into keeps none).
pub fn seated_set_with(
    bicycle: &BicycleGeometry,
    rider: &Rider,
    components: &[&str],
    seating: &Seating,
    name: &str,
) -> Result<ParameterSet, RiderError> {
    seated_set_of(&seat_with(rider, bicycle, seating)?, bicycle, rider, components, name)
}

/// [`seated_set_with`] of a rider already seated (`seated`, `rider` on `bicycle`): for a caller
/// that also wants the seated rider (the explorer draws it).
pub fn seated_set_of(
    seated: &Seated,
    bicycle: &BicycleGeometry,
    rider: &Rider,
    components: &[&str],
    name: &str,
) -> Result<ParameterSet, RiderError> {
    let parts = of(components);
    let part = parts.iter().rev().find_map(|c| match c.rider() {
        RiderPart::None => None,
        RiderPart::Unsupported(why) => Some(Err(RiderError::NotForModel { component: c.name(), why })),
        RiderPart::Seats { set, how } => Some(Ok((set, how))),
    });
    let base = parts.first().map_or("", |c| c.name());
    let not_for_base = RiderError::NotForModel { component: base, why: "it takes no rider" };
    let (make, how) = part.unwrap_or(Err(not_for_base))?;
    let mut set = make(seated, bicycle);
    let alone = bicycle.moore_set();
    for (key, value) in alone.iter() {
        if let (Some(u), Some(seated)) = (alone.uncertainty(key), set.get(key)) {
            if seated == value {
                set.set_uncertain(key, u.clone());
            }
        }
    }
    // What the rider changed by lumping itself into the rear frame keeps the bicycle's
    // uncertainties: the same lumping and conversion in `Uncertain` arithmetic, about the values set.
    if let Some(measured) = &bicycle.measured {
        let part = seated.contacts.mass_to_benchmark(seated.human.mass_properties());
        let rear =
            crate::rider::REAR_FRAME.map(|n| measured.get(n).cloned().unwrap_or(Uncertain::exact(0.0)));
        let lumped = crate::rider::lump_uncertain(&rear, &part);
        let mut moore = Vec::new();
        crate::params::convert(
            |name| match crate::rider::REAR_FRAME.iter().position(|n| *n == name) {
                Some(i) => Some(lumped[i].clone()),
                None => measured.get(name).cloned(),
            },
            |name, value| moore.push((name.to_string(), value)),
        );
        for (key, u) in moore {
            let close = |x: f64| (x - u.value()).abs() <= 1e-12 * x.abs().max(1e-9);
            if let Some(x) = set.get(&key).filter(|&x| close(x) && set.uncertainty(&key).is_none()) {
                if !u.is_exact() {
                    set.set_uncertain(&key, u.at(x));
                }
            }
        }
    }
    let hunch = match &rider.hunch {
        Hunch::Configured(file) => format!("configuration {file}"),
        Hunch::Default => format!(
            "the default hunch (somersault {:.4} rad, elbows bent {:.0} degrees)",
            seated.configuration.get("somersault").unwrap_or(0.0),
            DEFAULT_ELBOW_FLEXION.to_degrees()
        ),
    };
    for warning in &seated.warnings {
        set.warn(warning.clone());
    }
    set.name = name.to_string();
    set.source = format!(
        "rider {} (Yeadon measurements, {hunch}) seated on bicycle {} by bicycle::rider as \
         BicycleParameters does, {how}; the bicycle: {}; {CONVERSION}",
        rider.name,
        bicycle.name,
        bicycle.source_of("benchmark").unwrap_or("")
    );
    Ok(set)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::catalogue;

    #[test]
    fn every_component_of_the_catalogue_has_an_entry() {
        for info in catalogue().iter().map(|m| m.info()) {
            for c in info.components {
                assert!(
                    find(c).is_some(),
                    "component `{c}` of model `{}` has no file in components/",
                    info.name
                );
            }
        }
    }
}
