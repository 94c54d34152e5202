//! The model descriptions, written against `kane`'s mechanics API, and their catalogue.
//!
//! A model is the Whipple bicycle ([`whipple::Bicycle`]) plus a list of components, each a function
//! that adds itself to the bicycle: `gyro+lean` is the bicycle with the flywheel, then the leaning
//! rider. Components number their coordinates and inputs in order from `q9` (so in `gyro+lean` the
//! flywheel is `q9`, `T9` and the lean `q10`, `T10`); parameters keep the chapter's names unless two
//! components both declare one, which then carries its component's name in both (`mg_gyro`,
//! `mg_lean`; see `kane::System`). `cargo xtask generate` turns every entry of [`CATALOGUE`] into a
//! file in `generated/src/`.
#![warn(missing_docs)]

pub mod arms;
pub mod flexible_rider;
pub mod gyro;
pub mod lateral;
pub mod lean;
pub mod tyres;
pub mod whipple;

use kane::MechanicsError;
pub use kane::ModelDescription;
use whipple::Bicycle;

/// An extension of the Whipple bicycle.
#[derive(Clone, Copy)]
pub struct Component {
    /// Name, as written in a model name (`gyro`).
    pub name: &'static str,
    /// What it adds, as a phrase following "the Whipple bicycle with".
    pub summary: &'static str,
    /// The file it is described in.
    pub source: &'static str,
    /// Add it to a bicycle.
    pub add: fn(&mut Bicycle) -> Result<(), MechanicsError>,
}

/// Every component.
pub const COMPONENTS: [Component; 7] = [
    lateral::COMPONENT,
    gyro::COMPONENT,
    lean::COMPONENT,
    flexible_rider::COMPONENT,
    arms::COMPONENT,
    tyres::COMPONENT,
    tyres::KICKPLATE_COMPONENT,
];

/// The models that ship, by name: `whipple` alone, or components joined by `+` in the order they are
/// added. Adding a combination is one line here and `cargo xtask generate`.
pub const CATALOGUE: [&str; 15] = [
    "whipple",
    "lateral",
    "gyro",
    "lean",
    "flexible_rider",
    "gyro+lean",
    "lateral+lean",
    "lateral+gyro",
    "lateral+flexible_rider",
    "lateral+arms",
    "whipple+tyres",
    "lean+tyres",
    "flexible_rider+tyres",
    "lateral+arms+tyres",
    "whipple+kickplate_tyres",
];

/// What can be wrong with a model name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ModelError {
    /// A part of the name is not a component.
    #[error("model `{model}`: `{part}` is not a component (the components are: {known})")]
    UnknownComponent {
        /// The model name.
        model: String,
        /// The unknown part.
        part: String,
        /// The component names, comma separated.
        known: String,
    },
    /// A component that must come last does not.
    #[error("model `{model}`: `{part}` must come last (its normal loads count the masses of the components before it)")]
    NotLast {
        /// The model name.
        model: String,
        /// The component.
        part: &'static str,
    },
    /// Deriving the model failed.
    #[error("model `{model}`: {source}")]
    Mechanics {
        /// The model name.
        model: String,
        /// What went wrong.
        source: MechanicsError,
    },
}

/// The components of a model name (`gyro+lean`; `whipple` has none).
pub fn components(model: &str) -> Result<Vec<Component>, ModelError> {
    if model == "whipple" {
        return Ok(Vec::new());
    }
    // The base may be named (`whipple+tyres`, as `tyres`).
    let parts: Vec<Component> = model
        .strip_prefix("whipple+")
        .unwrap_or(model)
        .split('+')
        .map(|part| {
            COMPONENTS.iter().copied().find(|c| c.name == part).ok_or_else(|| ModelError::UnknownComponent {
                model: model.to_string(),
                part: part.to_string(),
                known: COMPONENTS.map(|c| c.name).join(", "),
            })
        })
        .collect::<Result<_, _>>()?;
    // The tyres' normal loads count the masses declared before them.
    let contacts = [tyres::COMPONENT.name, tyres::KICKPLATE_COMPONENT.name];
    if let Some(at) = parts.iter().position(|c| contacts.contains(&c.name)) {
        if at + 1 != parts.len() {
            return Err(ModelError::NotLast { model: model.to_string(), part: parts[at].name });
        }
    }
    Ok(parts)
}

/// Derive the model `model` (any name of components joined by `+`, in or out of the catalogue).
pub fn derive(model: &str) -> Result<ModelDescription, ModelError> {
    let parts = components(model)?;
    let mechanics = |source| ModelError::Mechanics { model: model.to_string(), source };
    let mut bike = Bicycle::new().map_err(mechanics)?;
    bike.system.qualify(&shared_parameters(&parts).map_err(mechanics)?);
    for part in &parts {
        bike.system.begin_component(part.name);
        (part.add)(&mut bike).map_err(mechanics)?;
    }
    let (doc, source) = if parts.is_empty() {
        (whipple::DOC.to_string(), "models/src/whipple.rs".to_string())
    } else {
        let summaries: Vec<&str> = parts.iter().map(|c| c.summary).collect();
        let sources: Vec<&str> = parts.iter().map(|c| c.source).collect();
        (
            format!("The Whipple bicycle with {} (Moore 2012).", summaries.join("; and ")),
            format!("models/src/whipple.rs, {}", sources.join(", ")),
        )
    };
    bike.system.describe(model, &doc, &source).map_err(mechanics)
}

/// The parameter names more than one of `parts` declares, found by adding each alone to a bicycle
/// (in a scratch arena, so the model's own symbols are untouched).
fn shared_parameters(parts: &[Component]) -> Result<Vec<String>, MechanicsError> {
    let mut seen: Vec<String> = Vec::new();
    let mut shared: Vec<String> = Vec::new();
    for part in parts {
        let names = kane::with_new_arena(|| -> Result<Vec<String>, MechanicsError> {
            let mut bike = Bicycle::new()?;
            bike.system.begin_component(part.name);
            (part.add)(&mut bike)?;
            Ok(bike.system.parameters_of(part.name))
        })?;
        for name in names {
            if seen.contains(&name) && !shared.contains(&name) {
                shared.push(name);
            } else {
                seen.push(name);
            }
        }
    }
    Ok(shared)
}

/// The generated Rust source of a model, derived in a fresh arena so the bytes depend only on the
/// model description and the engine.
pub fn generate(model: &str) -> Result<String, ModelError> {
    kane::with_new_arena(|| derive(model).map(|m| kane::emit_model(&m)))
}

/// Every generated file of the catalogue: (path under `generated/`, contents). The crate's
/// `Cargo.toml` is kept by hand; everything in `src/` is generated.
pub fn generate_all() -> Result<Vec<(String, String)>, ModelError> {
    let mut files = Vec::new();
    for name in CATALOGUE {
        files.push((format!("src/{}.rs", kane::module_name(name)), generate(name)?));
    }
    files.push(("src/lib.rs".to_string(), kane::emit_catalogue(&CATALOGUE)));
    Ok(files)
}
