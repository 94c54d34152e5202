//! `params`: a parameter set in Moore form, or the parameters one model takes from it.

use crate::error::BicycleError;
use crate::params::{self, ParameterSet};
use crate::report::{Key, Named, Report, Table};
use crate::system::{load_parameters, System};
use serde::Serialize;

/// `params`: a parameter set in Moore form.
#[derive(Clone, Debug, Serialize)]
pub struct ParamsReport {
    /// The set's name.
    pub name: String,
    /// Where its numbers come from.
    pub source: String,
    /// Its values (a model's parameters by the model's names, when a model is given).
    pub parameters: Named<f64>,
    /// The set as it is written to a file (a model's parameters only, when a model is given).
    #[serde(skip)]
    pub set: ParameterSet,
}

impl ParamsReport {
    /// The set as a Moore-form TOML file.
    pub fn toml(&self) -> String {
        self.set.to_toml()
    }
}

/// `params SET [--model M]`: a set, or the parameters of model `model` from it (by the model's
/// names, in its order).
pub fn params(source: &str, model: Option<&str>) -> Result<ParamsReport, BicycleError> {
    let Some(model) = model else {
        let set = load_parameters(source, None)?;
        let parameters = Named(set.iter().map(|(n, x)| (n.to_string(), x)).collect());
        return Ok(ParamsReport { name: set.name.clone(), source: set.source.clone(), parameters, set });
    };
    let system = System::new(model, source, &[])?;
    let info = system.info();
    let mut only = ParameterSet::new(system.set().name.clone(), system.set().source.clone());
    for (k, &x) in system.p().iter().enumerate() {
        only.set(&params::key(info, k), x);
    }
    let parameters =
        Named(info.parameters.iter().zip(system.p()).map(|(v, &x)| (v.name.to_string(), x)).collect());
    Ok(ParamsReport {
        name: system.set().name.clone(),
        source: system.set().source.clone(),
        parameters,
        set: only,
    })
}

impl Report for ParamsReport {
    fn command(&self) -> &'static str {
        "params"
    }
    fn table(&self) -> Table {
        let mut t = Table::new(&["name", "value"]);
        for (n, x) in &self.parameters.0 {
            t.row(vec![n.as_str().into(), (*x).into()]);
        }
        t
    }
    fn notes(&self) -> Vec<String> {
        vec![format!("{}: {}", self.name, self.source)]
    }
    fn describe(&self, path: &[Key]) -> Option<String> {
        match path {
            [Key::Field("parameters"), Key::Name(n)] => Some(format!("parameter `{n}`")),
            _ => None,
        }
    }
}
