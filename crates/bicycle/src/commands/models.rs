//! `models`: the catalogue, every model with its variables, their units, components and the keys
//! parameter sets give them.

use crate::params;
use crate::report::{Block, Cell, Named, Report, Table};
use kane_runtime::Var;
use serde::Serialize;

/// A variable of a model, as `models` lists it.
#[derive(Clone, Debug, Serialize)]
pub struct VarEntry {
    /// Name.
    pub name: &'static str,
    /// What it is.
    pub doc: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// The component that declared it.
    pub component: &'static str,
    /// Its name within the component.
    pub local: &'static str,
}

fn vars(v: &[Var]) -> Vec<VarEntry> {
    v.iter()
        .map(|v| VarEntry { name: v.name, doc: v.doc, unit: v.unit, component: v.component, local: v.local })
        .collect()
}

/// One model of the catalogue.
#[derive(Clone, Debug, Serialize)]
pub struct ModelEntry {
    /// Catalogue name.
    pub name: &'static str,
    /// What it is.
    pub doc: &'static str,
    /// Its components, the bicycle first.
    pub components: &'static [&'static str],
    /// Every coordinate.
    pub coordinates: Vec<VarEntry>,
    /// Every speed.
    pub speeds: Vec<VarEntry>,
    /// Every input.
    pub inputs: Vec<VarEntry>,
    /// Every parameter.
    pub parameters: Vec<VarEntry>,
    /// The named outputs (energies).
    pub outputs: Vec<VarEntry>,
    /// Coordinates solved from the holonomic constraints.
    pub dependent_coordinates: Vec<&'static str>,
    /// Speeds solved from the velocity constraints.
    pub dependent_speeds: Vec<&'static str>,
    /// Operations of each generated function.
    pub operation_counts: Named<usize>,
    /// Each parameter's key in a parameter set (`lean.mg`).
    #[serde(skip)]
    pub set_keys: Vec<String>,
}

/// `models`: the catalogue.
#[derive(Clone, Debug, Serialize)]
pub struct ModelsReport {
    /// Every model, in catalogue order.
    pub models: Vec<ModelEntry>,
}

/// `models`: every model of the catalogue with its variables.
pub fn models() -> ModelsReport {
    let models = crate::models::catalogue()
        .iter()
        .map(|m| {
            let i = m.info();
            ModelEntry {
                name: i.name,
                doc: i.doc,
                components: i.components,
                coordinates: vars(i.coordinates),
                speeds: vars(i.speeds),
                inputs: vars(i.inputs),
                parameters: vars(i.parameters),
                outputs: vars(i.outputs),
                dependent_coordinates: i
                    .dependent_coordinates
                    .iter()
                    .map(|&k| i.coordinates[k].name)
                    .collect(),
                dependent_speeds: i.dependent_speeds.iter().map(|&k| i.speeds[k].name).collect(),
                operation_counts: Named(
                    i.operation_counts.iter().map(|(n, c)| (n.to_string(), *c)).collect(),
                ),
                set_keys: (0..i.np()).map(|k| params::key(i, k)).collect(),
            }
        })
        .collect();
    ModelsReport { models }
}

const MODELS_HEADER: [&str; 7] = ["model", "kind", "name", "unit", "component", "set key", "meaning"];

impl ModelsReport {
    fn model_rows(m: &ModelEntry) -> Vec<Vec<Cell>> {
        let mut rows = Vec::new();
        for (kind, list, dependent) in [
            ("coordinate", &m.coordinates, &m.dependent_coordinates),
            ("speed", &m.speeds, &m.dependent_speeds),
            ("input", &m.inputs, &Vec::new()),
            ("parameter", &m.parameters, &Vec::new()),
        ] {
            for (k, v) in list.iter().enumerate() {
                let kind =
                    if dependent.contains(&v.name) { format!("{kind} (dependent)") } else { kind.into() };
                let key = if kind == "parameter" { m.set_keys[k].clone() } else { String::new() };
                rows.push(vec![
                    m.name.into(),
                    kind.into(),
                    v.name.into(),
                    v.unit.into(),
                    v.component.into(),
                    key.into(),
                    v.doc.into(),
                ]);
            }
        }
        rows
    }
}

impl Report for ModelsReport {
    fn command(&self) -> &'static str {
        "models"
    }

    /// Every variable of every model in one table.
    fn table(&self) -> Table {
        let mut t = Table::new(&MODELS_HEADER);
        t.rows = self.models.iter().flat_map(ModelsReport::model_rows).collect();
        t
    }

    /// A table per model under its description.
    fn text(&self) -> Vec<Block> {
        let mut blocks = vec![Block::Note(
            "A parameter two components of a model both declare carries its component's name \
             (mg_gyro, mg_lean); parameter sets key it by component (gyro.mg, lean.mg)."
                .into(),
        )];
        for m in &self.models {
            blocks.push(Block::Line(format!("{}: {}", m.name, m.doc)));
            let mut t = Table::new(&MODELS_HEADER);
            t.rows = ModelsReport::model_rows(m);
            blocks.push(Block::Table(t));
        }
        blocks
    }
}
