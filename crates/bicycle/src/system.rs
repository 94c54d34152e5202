//! A model with its parameters: the object every analysis starts from.

use crate::error::BicycleError;
use crate::models;
use crate::params::{builtin, ParamError, ParameterSet, BUILTIN_NAMES};
use kane_runtime::{Model, ModelInfo};

/// A generated model together with a parameter set filled in its order.
#[derive(Clone)]
pub struct System {
    /// The model.
    pub model: &'static dyn Model,
    /// The parameter set (with any overrides applied).
    pub set: ParameterSet,
    /// The parameter vector in the model's order.
    pub p: Vec<f64>,
    /// Nominal speeds of the operating point besides the forward speed (a flywheel rate `u9`).
    pub nominal: Vec<(String, f64)>,
}

impl std::fmt::Debug for System {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("System").field("model", &self.info().name).field("set", &self.set.name).finish()
    }
}

impl System {
    /// The model called `model` with parameters from `params` (a built-in set or a file) and
    /// `overrides` (`name = value`, each a parameter of the model or of the set).
    pub fn new(model: &str, params: &str, overrides: &[(String, f64)]) -> Result<System, BicycleError> {
        let m = models::find(model).ok_or_else(|| BicycleError::UnknownModel {
            name: model.to_string(),
            known: models::catalogue().iter().map(|m| m.info().name).collect::<Vec<_>>().join(", "),
        })?;
        let mut set = ParameterSet::load(params)?;
        let names: Vec<&str> = m.info().parameters.iter().map(|v| v.name).collect();
        set.apply_overrides(overrides, &names)?;
        let p = set.model_vector(m.info()).map_err(|e| match e {
            ParamError::Missing { set, name } => {
                // Point at the built-in sets that do fit the model.
                let fits: Vec<&str> = BUILTIN_NAMES
                    .iter()
                    .copied()
                    .filter(|b| builtin(b).is_some_and(|s| s.model_vector(m.info()).is_ok()))
                    .collect();
                BicycleError::MissingParameter { set, name, model: model.to_string(), fits: fits.join(", ") }
            }
            other => other.into(),
        })?;
        Ok(System { model: m, set, p, nominal: Vec::new() })
    }

    /// The same system with these nominal speeds in the operating point (`u9 = -100`, ...); each
    /// must be a speed of the model (checked when an operating point is built).
    pub fn with_nominal(mut self, nominal: &[(String, f64)]) -> System {
        self.nominal = nominal.to_vec();
        self
    }

    /// The model's metadata.
    pub fn info(&self) -> &'static ModelInfo {
        self.model.info()
    }

    /// A parameter's value by name.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.info().parameter(name).map(|i| self.p[i])
    }

    /// The rear wheel rate for forward speed `v` (`v = -rr u6`).
    pub fn rear_wheel_rate(&self, v: f64) -> Result<f64, BicycleError> {
        let rr = self.parameter("rr").ok_or(BicycleError::NotABicycle { missing: "rr" })?;
        Ok(-v / rr)
    }
}
