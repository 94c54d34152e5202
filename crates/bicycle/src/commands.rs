//! The command line's commands as library functions: each takes typed arguments and returns a
//! typed, serialisable [`Report`] that [`crate::report::render`] draws as text, CSV or JSON. The
//! command line only parses arguments and calls one of these; a new command is one function here
//! and one report type, with no printing code.

use crate::error::BicycleError;
use crate::modes::{self, Sweep, Vectors};
use crate::params::{self, ParameterSet};
use crate::plot::{self, Axis, ImageFormat};
use crate::progress::Progress;
use crate::report::{number, Block, Cell, Key, Named, Report, Table};
use crate::response::{self, FrequencyResponse, TimeResponse};
use crate::simulate::{self, Simulation, SimulationConfig};
use crate::system::{load_parameters, System};
use kane_runtime::{Complex, DMatrix, Var};
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Which model with which parameters, as the command line names them.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SystemSpec {
    /// A catalogue model (`whipple`, `gyro+lean`).
    pub model: String,
    /// A parameter set or file (`benchmark`, `rigid+jason`).
    pub params: String,
    /// Overrides `name = value`.
    pub set: Vec<(String, f64)>,
    /// Nominal speeds of the operating point besides the forward speed (`u9 = -104.7`).
    pub nominal: Vec<(String, f64)>,
}

impl SystemSpec {
    /// The system it names.
    pub fn system(&self) -> Result<System, BicycleError> {
        Ok(System::new(&self.model, &self.params, &self.set)?.with_nominal(&self.nominal))
    }

    /// What the user should know but that does not stop the analysis (see [`System::warnings`]).
    /// Empty if the system cannot be built (the command itself then says why).
    pub fn warnings(&self) -> Vec<String> {
        self.system().map(|system| system.warnings()).unwrap_or_default()
    }
}

fn pairs(z: &[Complex<f64>]) -> Vec<[f64; 2]> {
    z.iter().map(|z| [z.re, z.im]).collect()
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

fn named(values: &[(String, f64)]) -> Named<f64> {
    Named(values.to_vec())
}

// ---------------------------------------------------------------------------------------------
// models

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

// ---------------------------------------------------------------------------------------------
// params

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
    let mut only = ParameterSet::new(system.set.name.clone(), system.set.source.clone());
    for (k, &x) in system.p.iter().enumerate() {
        only.set(&params::key(info, k), x);
    }
    let parameters =
        Named(info.parameters.iter().zip(&system.p).map(|(v, &x)| (v.name.to_string(), x)).collect());
    Ok(ParamsReport {
        name: system.set.name.clone(),
        source: system.set.source.clone(),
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

// ---------------------------------------------------------------------------------------------
// eval

/// `eval`: a solved state and its accelerations.
#[derive(Clone, Debug, Serialize)]
pub struct EvalReport {
    /// Every coordinate (dependent ones solved).
    pub q: Named<f64>,
    /// Every speed (dependent ones solved).
    pub u: Named<f64>,
    /// Every acceleration.
    pub udot: Named<f64>,
    /// Largest holonomic residual after the solve.
    pub residual: f64,
}

/// `eval`: the state derivative at a state. Every speed is given in `u` (a flywheel's rate too),
/// so the nominal speeds of an operating point do not apply and are refused.
pub fn eval(
    spec: &SystemSpec,
    q: &[(String, f64)],
    u: &[(String, f64)],
    r: &[(String, f64)],
) -> Result<EvalReport, BicycleError> {
    if !spec.nominal.is_empty() {
        return Err(BicycleError::Unsupported {
            command: "eval",
            option: "--nominal",
            why:
                "it evaluates the state it is given, so give every speed with --u (for example --u u9=-104.7)",
        });
    }
    let e = crate::evaluate(&spec.system()?, q, u, r)?;
    Ok(EvalReport { q: named(&e.q), u: named(&e.u), udot: named(&e.udot), residual: e.residual })
}

impl Report for EvalReport {
    fn command(&self) -> &'static str {
        "eval"
    }
    fn table(&self) -> Table {
        let mut t = Table::new(&["name", "value"]);
        for (n, x) in self.q.0.iter().chain(&self.u.0) {
            t.row(vec![n.as_str().into(), (*x).into()]);
        }
        for (n, x) in &self.udot.0 {
            t.row(vec![format!("{n}'").into(), (*x).into()]);
        }
        t
    }
    fn describe(&self, path: &[Key]) -> Option<String> {
        match path {
            [Key::Field("udot"), Key::Name(n)] => Some(format!("the acceleration {n}'")),
            [Key::Field(f), Key::Name(n)] => Some(format!("{f} `{n}`")),
            _ => None,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// linearize

/// `linearize`: `x' = A x + B r` over the reduced (or full) states.
#[derive(Clone, Debug, Serialize)]
pub struct LinearizeReport {
    /// The states, in order.
    pub states: Vec<String>,
    /// The inputs, in order.
    pub inputs: Vec<String>,
    /// State matrix, row-major.
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    /// Input matrix, row-major.
    #[serde(rename = "B")]
    pub b: Vec<Vec<f64>>,
    /// The speed of the operating point.
    pub speed: f64,
}

/// `linearize`: the linear model at speed `speed`, reduced or with every independent state.
pub fn linearize(spec: &SystemSpec, speed: f64, full: bool) -> Result<LinearizeReport, BicycleError> {
    let system = spec.system()?;
    let lin = if full {
        crate::linear::linearize_full(&system, speed)?
    } else {
        crate::linear::linearize_reduced(&system, speed)?
    };
    Ok(LinearizeReport { a: rows(&lin.a), b: rows(&lin.b), states: lin.states, inputs: lin.inputs, speed })
}

impl Report for LinearizeReport {
    fn command(&self) -> &'static str {
        "linearize"
    }

    /// Both matrices in one table, an entry a row: `matrix,row,column,value`.
    fn table(&self) -> Table {
        let mut t = Table::new(&["matrix", "row", "column", "value"]);
        for (name, m, columns) in [("A", &self.a, &self.states), ("B", &self.b, &self.inputs)] {
            for (i, row) in m.iter().enumerate() {
                for (j, x) in row.iter().enumerate() {
                    t.row(vec![
                        name.into(),
                        self.states[i].as_str().into(),
                        columns[j].as_str().into(),
                        (*x).into(),
                    ]);
                }
            }
        }
        t
    }

    /// A table per matrix, rows by state and columns by state or input.
    fn text(&self) -> Vec<Block> {
        let mut blocks = Vec::new();
        for (name, m, columns) in [("A", &self.a, &self.states), ("B", &self.b, &self.inputs)] {
            let mut header = vec![name.to_string()];
            header.extend(columns.iter().cloned());
            let mut t = Table::new(&header);
            t.title = Some(format!("{name}:"));
            for (i, row) in m.iter().enumerate() {
                let mut cells = vec![Cell::from(self.states[i].as_str())];
                cells.extend(row.iter().map(|&x| Cell::Number(x)));
                t.row(cells);
            }
            blocks.push(Block::Table(t));
        }
        blocks
    }

    fn describe(&self, path: &[Key]) -> Option<String> {
        match path {
            [Key::Field(m), Key::Index(i), Key::Index(j)] => {
                let columns = if *m == "A" { &self.states } else { &self.inputs };
                Some(format!(
                    "{m}[{}, {}] at speed {} m/s",
                    self.states.get(*i)?,
                    columns.get(*j)?,
                    number(self.speed)
                ))
            }
            _ => None,
        }
    }
}

/// `linearize --canonical`: the benchmark matrices.
#[derive(Clone, Debug, Serialize)]
#[allow(non_snake_case)]
pub struct CanonicalReport {
    /// Mass matrix.
    pub M: Vec<Vec<f64>>,
    /// Velocity damping.
    pub C1: Vec<Vec<f64>>,
    /// Gravity stiffness.
    pub K0: Vec<Vec<f64>>,
    /// Velocity-squared stiffness.
    pub K2: Vec<Vec<f64>>,
    /// The inputs, in the order of the columns of `H`.
    pub inputs: Vec<String>,
    /// Generalised forces on roll and steer per unit input (`M q'' + ... = H r`).
    pub H: Vec<Vec<f64>>,
}

/// `linearize --canonical`: `M, C1, K0, K2` and the input matrix `H` of a two-degree-of-freedom
/// model.
pub fn canonical(spec: &SystemSpec) -> Result<CanonicalReport, BicycleError> {
    let c = crate::linear::canonical(&spec.system()?)?;
    Ok(CanonicalReport {
        M: rows(&c.m),
        C1: rows(&c.c1),
        K0: rows(&c.k0),
        K2: rows(&c.k2),
        inputs: c.inputs,
        H: rows(&c.h),
    })
}

impl Report for CanonicalReport {
    fn command(&self) -> &'static str {
        "linearize"
    }
    fn table(&self) -> Table {
        let mut t = Table::new(&["matrix", "row", "roll", "steer"]);
        for (name, m) in [("M", &self.M), ("C1", &self.C1), ("K0", &self.K0), ("K2", &self.K2)] {
            for (i, row) in ["roll", "steer"].iter().enumerate() {
                t.row(vec![name.into(), (*row).into(), m[i][0].into(), m[i][1].into()]);
            }
        }
        // H by input: the generalised force of one unit of it on roll and on steer.
        for (j, input) in self.inputs.iter().enumerate() {
            t.row(vec!["H".into(), input.as_str().into(), self.H[0][j].into(), self.H[1][j].into()]);
        }
        t
    }
}

// ---------------------------------------------------------------------------------------------
// eig, sweep

/// Whether eigenvectors are reported, and whose component fixes their phase.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct VectorRequest {
    /// Report the eigenvectors.
    pub vectors: bool,
    /// Make this state's component real and positive (implies `vectors`); the largest when `None`.
    pub phase: Option<String>,
}

impl VectorRequest {
    fn choice(&self, system: &System, v: f64) -> Result<Vectors, BicycleError> {
        if !self.vectors && self.phase.is_none() {
            return Ok(Vectors::None);
        }
        let k = self.phase.as_deref().map(|s| modes::state_index(system, v, s)).transpose()?;
        Ok(Vectors::Phase(k))
    }
}

/// `eig` and `sweep`: eigenvalues (and eigenvectors) against speed or a parameter, modes named.
#[derive(Clone, Debug)]
pub struct SweepReport {
    /// `eig` or `sweep`.
    pub command: &'static str,
    /// The model.
    pub model: String,
    /// What was varied (`speed`, `u9`, `k9`).
    pub variable: String,
    /// Its unit.
    pub unit: String,
    /// Its values.
    pub values: Vec<f64>,
    /// The name of each tracked mode.
    pub modes: Vec<String>,
    /// `[step][mode]` as `[re, im]`.
    pub eigenvalues: Vec<Vec<[f64; 2]>>,
    /// The reduced model's states (the eigenvector components).
    pub states: Vec<String>,
    /// `[step][mode][state]` as `[re, im]`, when asked for.
    pub eigenvectors: Option<Vec<Vec<Vec<[f64; 2]>>>>,
}

impl SweepReport {
    fn new(command: &'static str, system: &System, sweep: &Sweep, unit: &str) -> SweepReport {
        let eigenvectors = (!sweep.eigenvectors.is_empty()).then(|| {
            sweep.eigenvectors.iter().map(|step| step.iter().map(|v| pairs(v.as_slice())).collect()).collect()
        });
        SweepReport {
            command,
            model: system.info().name.to_string(),
            variable: sweep.variable.clone(),
            unit: unit.to_string(),
            values: sweep.values.clone(),
            modes: sweep.names.clone(),
            eigenvalues: sweep.eigenvalues.iter().map(|e| pairs(e)).collect(),
            states: sweep.states.clone(),
            eigenvectors,
        }
    }

    fn at(&self, step: usize) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        self.values
            .get(step)
            .map_or_else(String::new, |x| format!(" at {} {}{unit}", self.variable, number(*x)))
    }
}

/// The contract's shapes: `eig` `{"model", "speeds", "modes", "eigenvalues"}`, `sweep` `{"model",
/// "variable", "values", "modes", "eigenvalues"}`, with `"states", "eigenvectors"` when asked for.
impl Serialize for SweepReport {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(None)?;
        map.serialize_entry("model", &self.model)?;
        if self.command == "eig" {
            map.serialize_entry("speeds", &self.values)?;
        } else {
            map.serialize_entry("variable", &self.variable)?;
            map.serialize_entry("values", &self.values)?;
        }
        map.serialize_entry("modes", &self.modes)?;
        map.serialize_entry("eigenvalues", &self.eigenvalues)?;
        if let Some(vectors) = &self.eigenvectors {
            map.serialize_entry("states", &self.states)?;
            map.serialize_entry("eigenvectors", vectors)?;
        }
        map.end()
    }
}

impl Report for SweepReport {
    fn command(&self) -> &'static str {
        self.command
    }

    /// A row per step (`re1 weave`, `im1 weave`, ...), or with eigenvectors a row per step and
    /// mode, with the eigenvalue and each state's component.
    fn table(&self) -> Table {
        let Some(vectors) = &self.eigenvectors else {
            let mut header = vec![self.variable.clone()];
            for (k, name) in self.modes.iter().enumerate() {
                header.push(format!("re{} {name}", k + 1));
                header.push(format!("im{} {name}", k + 1));
            }
            let mut t = Table::new(&header);
            for (x, step) in self.values.iter().zip(&self.eigenvalues) {
                let mut row = vec![Cell::Number(*x)];
                row.extend(step.iter().flat_map(|z| [Cell::Number(z[0]), Cell::Number(z[1])]));
                t.row(row);
            }
            return t;
        };
        let mut header = vec![self.variable.clone(), "mode".into(), "name".into(), "re".into(), "im".into()];
        for s in &self.states {
            header.push(format!("{s} re"));
            header.push(format!("{s} im"));
        }
        let mut t = Table::new(&header);
        for (step, x) in self.values.iter().enumerate() {
            for (k, z) in self.eigenvalues[step].iter().enumerate() {
                let mut row = vec![
                    Cell::Number(*x),
                    Cell::Number((k + 1) as f64),
                    self.modes[k].as_str().into(),
                    z[0].into(),
                    z[1].into(),
                ];
                row.extend(vectors[step][k].iter().flat_map(|c| [Cell::Number(c[0]), Cell::Number(c[1])]));
                t.row(row);
            }
        }
        t
    }

    fn describe(&self, path: &[Key]) -> Option<String> {
        let mode = |k: usize| {
            format!("mode {}{}", k + 1, self.modes.get(k).map_or(String::new(), |n| format!(" ({n})")))
        };
        match path {
            [Key::Name(n), Key::Index(step)] if n == "speeds" || n == "values" => {
                Some(format!("{} number {}", self.variable, step + 1))
            }
            [Key::Name(n), Key::Index(step), Key::Index(k), ..] if n == "eigenvalues" => {
                Some(format!("the eigenvalue of {}{}", mode(*k), self.at(*step)))
            }
            [Key::Name(n), Key::Index(step), Key::Index(k), Key::Index(i), ..] if n == "eigenvectors" => {
                Some(format!(
                    "the {} component of the eigenvector of {}{}",
                    self.states.get(*i)?,
                    mode(*k),
                    self.at(*step)
                ))
            }
            _ => None,
        }
    }
}

/// `eig`: eigenvalues against speed, modes named and tracked; drawn into `plot` when given.
pub fn eig(
    spec: &SystemSpec,
    speeds: &[f64],
    vectors: &VectorRequest,
    plot: Option<&Path>,
    progress: &dyn Progress,
) -> Result<SweepReport, BicycleError> {
    let system = spec.system()?;
    let choice = vectors.choice(&system, speeds.first().copied().unwrap_or(0.0))?;
    let sweep = modes::speed_sweep_with(&system, speeds, choice, progress)?;
    if let Some(file) = plot {
        let title = format!("{} eigenvalues ({})", system.info().name, system.set.name);
        plot::sweep_chart(&sweep, &sweep.names, &title, Axis::new("speed [m/s]"), None, "m/s").write(file)?;
    }
    Ok(SweepReport::new("eig", &system, &sweep, "m/s"))
}

/// The unit of a parameter or speed of the model.
fn unit_of(system: &System, name: &str) -> String {
    let info = system.info();
    let var = info.parameters.iter().chain(info.speeds).find(|v| v.name == name);
    var.map_or(String::new(), |v| v.unit.to_string())
}

/// `sweep`: eigenvalues at speed `speed` against `vary` (`NAME=START:STOP:COUNT`, a parameter or
/// a nominal speed); drawn into `plot` when given.
pub fn sweep(
    spec: &SystemSpec,
    speed: f64,
    vary: &str,
    vectors: &VectorRequest,
    plot: Option<&Path>,
    progress: &dyn Progress,
) -> Result<SweepReport, BicycleError> {
    let (name, range) = vary.split_once('=').ok_or_else(|| BicycleError::BadRange {
        input: vary.to_string(),
        reason: "--vary takes NAME=START:STOP:COUNT, for example k9=0:200:21".into(),
    })?;
    let values = modes::parse_range(range)?;
    let system = spec.system()?;
    let choice = vectors.choice(&system, speed)?;
    let sweep = modes::parameter_sweep_with(&system, speed, name, &values, choice, progress)?;
    let unit = unit_of(&system, name);
    if let Some(file) = plot {
        let title = format!("{} eigenvalues at {speed} m/s ({})", system.info().name, system.set.name);
        let label = if unit.is_empty() { name.to_string() } else { format!("{name} [{unit}]") };
        plot::sweep_chart(&sweep, &sweep.names, &title, Axis::new(label), None, &unit).write(file)?;
    }
    Ok(SweepReport::new("sweep", &system, &sweep, &unit))
}

// ---------------------------------------------------------------------------------------------
// critical-speeds

/// `critical-speeds`: `null` (JSON) or `none` (tables) where a speed does not exist.
#[derive(Clone, Debug, Serialize)]
pub struct CriticalSpeedsReport {
    /// Where the weave becomes stable.
    pub weave: Option<f64>,
    /// Where the capsize becomes unstable.
    pub capsize: Option<f64>,
    /// Where the weave's real roots meet.
    pub bifurcation: Option<f64>,
}

/// `critical-speeds`: bifurcation, weave and capsize speeds up to `max_speed`.
pub fn critical_speeds(
    spec: &SystemSpec,
    max_speed: f64,
    progress: &dyn Progress,
) -> Result<CriticalSpeedsReport, BicycleError> {
    let c = modes::critical_speeds_with(&spec.system()?, max_speed, progress)?;
    Ok(CriticalSpeedsReport { weave: c.weave, capsize: c.capsize, bifurcation: c.bifurcation })
}

impl Report for CriticalSpeedsReport {
    fn command(&self) -> &'static str {
        "critical-speeds"
    }
    fn table(&self) -> Table {
        let mut t = Table::new(&["critical speed", "m/s"]);
        t.row(vec!["bifurcation".into(), self.bifurcation.into()]);
        t.row(vec!["weave".into(), self.weave.into()]);
        t.row(vec!["capsize".into(), self.capsize.into()]);
        t
    }
    fn describe(&self, path: &[Key]) -> Option<String> {
        match path {
            [Key::Field(f)] => Some(format!("the {f} speed")),
            _ => None,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// response

/// Which response of the linear model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ResponseKind {
    /// To a unit impulse at t = 0.
    Impulse,
    /// To a unit step at t = 0.
    Step,
    /// Bode magnitude and phase.
    Frequency,
}

/// What `response` computes.
#[derive(Clone, Debug, PartialEq)]
pub struct ResponseRequest {
    /// Which response.
    pub kind: ResponseKind,
    /// Forward speed [m/s].
    pub speed: f64,
    /// The input (`T4`, `Fcl`).
    pub input: String,
    /// Duration of an impulse or step response [s].
    pub t_end: f64,
    /// Output times of an impulse or step response.
    pub outputs: usize,
    /// Frequencies of a frequency response [rad/s].
    pub frequencies: Vec<f64>,
}

/// `response impulse|step`: every state against time.
#[derive(Clone, Debug, Serialize)]
pub struct TimeResponseReport {
    /// Output times [s].
    pub t: Vec<f64>,
    /// The states.
    pub states: Vec<String>,
    /// Each state's values.
    pub response: Named<Vec<f64>>,
}

/// `response frequency`: Bode magnitude and phase of every state.
#[derive(Clone, Debug, Serialize)]
pub struct FrequencyResponseReport {
    /// Frequencies [rad/s].
    pub frequencies: Vec<f64>,
    /// The states.
    pub states: Vec<String>,
    /// Each state's magnitude [dB].
    pub magnitude_db: Named<Vec<f64>>,
    /// Each state's phase [deg], unwrapped.
    pub phase_deg: Named<Vec<f64>>,
}

/// The report of `response`: in time or in frequency.
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
pub enum ResponseReport {
    /// Impulse or step.
    Time(TimeResponseReport),
    /// Frequency.
    Frequency(FrequencyResponseReport),
}

fn columns(states: &[String], rows: &[Vec<f64>]) -> Named<Vec<f64>> {
    Named(states.iter().enumerate().map(|(i, s)| (s.clone(), rows.iter().map(|r| r[i]).collect())).collect())
}

/// `response`: the linear model's response to one input; drawn into `plot` when given.
pub fn response(
    spec: &SystemSpec,
    request: &ResponseRequest,
    plot: Option<&Path>,
) -> Result<ResponseReport, BicycleError> {
    let system = spec.system()?;
    let r = request;
    let title = format!("{} {} at {} m/s ({})", system.info().name, r.input, r.speed, system.set.name);
    if r.kind == ResponseKind::Frequency {
        let f: FrequencyResponse = response::bode(&system, r.speed, &r.input, &r.frequencies)?;
        if let Some(file) = plot {
            plot::bode_chart(&f, &title).write(file)?;
        }
        return Ok(ResponseReport::Frequency(FrequencyResponseReport {
            magnitude_db: columns(&f.states, &f.magnitude_db),
            phase_deg: columns(&f.states, &f.phase_deg),
            frequencies: f.frequencies,
            states: f.states,
        }));
    }
    let step = r.kind == ResponseKind::Step;
    let t: TimeResponse = response::time_response(&system, r.speed, &r.input, step, r.t_end, r.outputs)?;
    if let Some(file) = plot {
        plot::time_response_chart(&t, &title).write(file)?;
    }
    Ok(ResponseReport::Time(TimeResponseReport {
        response: columns(&t.states, &t.x),
        t: t.t,
        states: t.states,
    }))
}

impl Report for ResponseReport {
    fn command(&self) -> &'static str {
        "response"
    }
    fn table(&self) -> Table {
        match self {
            ResponseReport::Time(r) => {
                let mut header = vec!["t".to_string()];
                header.extend(r.states.iter().cloned());
                let mut t = Table::new(&header);
                for (k, time) in r.t.iter().enumerate() {
                    let mut row = vec![Cell::Number(*time)];
                    row.extend(r.response.0.iter().map(|(_, x)| Cell::Number(x[k])));
                    t.row(row);
                }
                t
            }
            ResponseReport::Frequency(f) => {
                let mut header = vec!["rad/s".to_string()];
                for s in &f.states {
                    header.push(format!("{s} dB"));
                    header.push(format!("{s} deg"));
                }
                let mut t = Table::new(&header);
                for (k, w) in f.frequencies.iter().enumerate() {
                    let mut row = vec![Cell::Number(*w)];
                    for ((_, m), (_, p)) in f.magnitude_db.0.iter().zip(&f.phase_deg.0) {
                        row.push(m[k].into());
                        row.push(p[k].into());
                    }
                    t.row(row);
                }
                t
            }
        }
    }
    fn describe(&self, path: &[Key]) -> Option<String> {
        let (what, state, k) = match path {
            [Key::Field(f), Key::Name(s), Key::Index(k)] => (*f, s, *k),
            _ => return None,
        };
        let at = match self {
            ResponseReport::Time(r) => format!("t = {} s", number(*r.t.get(k)?)),
            ResponseReport::Frequency(f) => format!("{} rad/s", number(*f.frequencies.get(k)?)),
        };
        Some(format!("the {} of {state} at {at}", what.replace('_', " ")))
    }
}

// ---------------------------------------------------------------------------------------------
// simulate

/// `simulate`: a nonlinear trajectory.
#[derive(Clone, Debug, Serialize)]
pub struct SimulationReport {
    /// The model.
    pub model: String,
    /// Output times [s], ending at the fall if the bicycle fell.
    pub t: Vec<f64>,
    /// Every coordinate's values.
    pub q: Named<Vec<f64>>,
    /// Every speed's values.
    pub u: Named<Vec<f64>>,
    /// Total energy [J].
    pub energy: Vec<f64>,
    /// Largest constraint residual.
    pub residual: Vec<f64>,
    /// When the bicycle fell, if it did.
    pub fell: Option<f64>,
}

/// `simulate`: the nonlinear model from its upright motion; drawn into `plot` when given.
pub fn simulate(
    spec: &SystemSpec,
    config: &SimulationConfig,
    plot: Option<&Path>,
    progress: &dyn Progress,
) -> Result<SimulationReport, BicycleError> {
    let system = spec.system()?;
    let sim: Simulation = simulate::simulate_with(&system, config, progress)?;
    let info = system.info();
    if let Some(file) = plot {
        let title = format!("{} at {} m/s ({})", info.name, config.speed, system.set.name);
        plot::simulation_chart(&sim, info, &title).write(file)?;
    }
    let names = |v: &[Var]| v.iter().map(|v| v.name.to_string()).collect::<Vec<_>>();
    Ok(SimulationReport {
        model: info.name.to_string(),
        q: columns(&names(info.coordinates), &sim.q),
        u: columns(&names(info.speeds), &sim.u),
        t: sim.t,
        energy: sim.energy,
        residual: sim.residual,
        fell: sim.fell,
    })
}

impl Report for SimulationReport {
    fn command(&self) -> &'static str {
        "simulate"
    }
    fn table(&self) -> Table {
        let mut header = vec!["t".to_string()];
        header.extend(self.q.0.iter().chain(&self.u.0).map(|(n, _)| n.clone()));
        header.extend(["energy".to_string(), "residual".to_string()]);
        let mut t = Table::new(&header);
        for k in 0..self.t.len() {
            let mut row = vec![Cell::Number(self.t[k])];
            row.extend(self.q.0.iter().chain(&self.u.0).map(|(_, x)| Cell::Number(x[k])));
            row.push(self.energy[k].into());
            row.push(self.residual[k].into());
            t.row(row);
        }
        t
    }
    fn notes(&self) -> Vec<String> {
        match self.fell {
            Some(at) => {
                vec![format!("the bicycle fell over (roll reached the fall angle) at t = {} s", number(at))]
            }
            None => Vec::new(),
        }
    }
    fn text(&self) -> Vec<Block> {
        // The fall is said after the trajectory, where a reader reaches the end of it.
        let mut blocks = vec![Block::Table(self.table())];
        blocks.extend(self.notes().into_iter().map(Block::Note));
        blocks
    }
    fn describe(&self, path: &[Key]) -> Option<String> {
        let at = |k: &usize| self.t.get(*k).map_or(String::new(), |t| format!(" at t = {} s", number(*t)));
        match path {
            [Key::Field(f), Key::Name(n), Key::Index(k)] => Some(format!("{f} `{n}`{}", at(k))),
            [Key::Field(f), Key::Index(k)] => Some(format!("the {f}{}", at(k))),
            _ => None,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// figures

/// `figures`: the files written.
#[derive(Clone, Debug, Serialize)]
pub struct FiguresReport {
    /// The directory written into.
    pub directory: String,
    /// Every file written, the index last.
    pub files: Vec<String>,
}

/// What `figures` draws and where.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct FiguresRequest {
    /// The directory (created if needed; never empty).
    pub out: PathBuf,
    /// SVG or PNG.
    pub format: ImageFormat,
    /// Replace files this command did not write.
    pub force: bool,
    /// Only these figures (`4.14`); every figure when empty.
    pub only: Vec<String>,
}

/// `figures`: draw the chapter's figures into a directory.
pub fn figures(request: &FiguresRequest, progress: &dyn Progress) -> Result<FiguresReport, BicycleError> {
    let files = crate::figures::write_figures_with(request, progress)?;
    Ok(FiguresReport { directory: request.out.display().to_string(), files })
}

impl Report for FiguresReport {
    fn command(&self) -> &'static str {
        "figures"
    }
    fn table(&self) -> Table {
        let mut t = Table::new(&["file"]);
        for f in &self.files {
            t.row(vec![f.as_str().into()]);
        }
        t
    }
    fn text(&self) -> Vec<Block> {
        self.files.iter().cloned().map(Block::Line).collect()
    }
}

// ---------------------------------------------------------------------------------------------
// rider

/// Mass properties of a body or segment in the Yeadon frame.
#[derive(Clone, Debug, Serialize)]
pub struct MassReport {
    /// Mass [kg].
    pub mass: f64,
    /// Mass centre [m].
    pub com: [f64; 3],
    /// Inertia about the mass centre [kg m^2].
    pub inertia: [[f64; 3]; 3],
}

fn mass(p: &yeadon::MassProperties) -> MassReport {
    let i = &p.inertia;
    MassReport {
        mass: p.mass,
        com: [p.center.x, p.center.y, p.center.z],
        inertia: [0, 1, 2].map(|r| [0, 1, 2].map(|c| i[(r, c)])),
    }
}

/// `rider`: a body, or a body seated on a bicycle.
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
pub enum RiderReport {
    /// The body alone: `{"mass", "com", "inertia", "segments"}`.
    Body {
        /// The rider's name.
        #[serde(skip)]
        name: String,
        /// The whole body.
        #[serde(flatten)]
        whole: MassReport,
        /// Each segment.
        segments: Named<MassReport>,
        /// Warnings about the measurements.
        #[serde(skip)]
        warnings: Vec<String>,
    },
    /// Seated: `{"configuration", "rider", "combined", "arms"}`.
    Seated {
        /// The rider's and bicycle's names.
        #[serde(skip)]
        name: String,
        /// The seated joint angles [rad].
        configuration: Named<f64>,
        /// The rider in the benchmark form.
        rider: Named<f64>,
        /// Bicycle and rider combined, benchmark form.
        combined: Named<f64>,
        /// The arms by the arms model's names.
        arms: Named<f64>,
        /// Warnings about the seating and measurements.
        #[serde(skip)]
        warnings: Vec<String>,
    },
}

/// `rider`: a rider's body from Yeadon's model (with `density`), alone or seated on `seat_on`.
pub fn rider(
    rider: &str,
    cfg: Option<&str>,
    density: yeadon::DensitySet,
    seat_on: Option<&str>,
) -> Result<RiderReport, BicycleError> {
    let rider = crate::rider::Rider::load(rider, cfg, seat_on)?;
    let options = yeadon::Options { density, ..rider.options };
    let rider = rider.with_options(options);
    let Some(bicycle) = seat_on else {
        let human = yeadon::Human::new(&rider.measurements, &rider.configuration, &rider.options)
            .map_err(crate::rider::RiderError::from)?;
        let segments =
            Named(human.segments().iter().map(|s| (s.id.name().to_string(), mass(&s.global))).collect());
        return Ok(RiderReport::Body {
            name: rider.name.clone(),
            whole: mass(human.mass_properties()),
            segments,
            warnings: human.warnings().iter().map(|w| w.to_string()).collect(),
        });
    };
    let geometry = crate::rider::BicycleGeometry::builtin(bicycle)?;
    let seated = crate::rider::seat(&rider, &geometry)?;
    let mut warnings: Vec<String> = seated.warnings.iter().map(|w| w.to_string()).collect();
    warnings.extend(seated.human.warnings().iter().map(|w| w.to_string()));
    let object =
        |pairs: Vec<(&str, f64)>| Named(pairs.into_iter().map(|(n, x)| (n.to_string(), x)).collect());
    Ok(RiderReport::Seated {
        name: format!("{} seated on {bicycle}", rider.name),
        configuration: object(seated.configuration.iter().collect()),
        rider: object(seated.rider.named().to_vec()),
        combined: object(params::BENCHMARK_NAMES.iter().copied().zip(seated.combined.values()).collect()),
        arms: object(
            crate::components::arms_parameters(&seated.arms, &geometry.benchmark)
                .into_iter()
                .map(|(n, x, _)| (n, x))
                .collect(),
        ),
        warnings,
    })
}

impl Report for RiderReport {
    fn command(&self) -> &'static str {
        "rider"
    }
    fn table(&self) -> Table {
        match self {
            RiderReport::Body { whole, segments, .. } => {
                let mut t =
                    Table::new(&["segment", "mass", "x", "y", "z", "Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Izx"]);
                let row = |name: &str, p: &MassReport| {
                    let i = p.inertia;
                    let mut r = vec![Cell::from(name)];
                    r.extend(
                        [
                            p.mass, p.com[0], p.com[1], p.com[2], i[0][0], i[1][1], i[2][2], i[0][1],
                            i[1][2], i[2][0],
                        ]
                        .map(Cell::Number),
                    );
                    r
                };
                for (n, s) in &segments.0 {
                    t.row(row(n, s));
                }
                t.row(row("whole body", whole));
                t
            }
            RiderReport::Seated { configuration, rider, combined, arms, .. } => {
                let mut t = Table::new(&["group", "name", "value"]);
                for (group, values) in [
                    ("configuration", configuration),
                    ("rider", rider),
                    ("combined", combined),
                    ("arms", arms),
                ] {
                    for (n, x) in &values.0 {
                        t.row(vec![group.into(), n.as_str().into(), (*x).into()]);
                    }
                }
                t
            }
        }
    }
    fn notes(&self) -> Vec<String> {
        match self {
            RiderReport::Body { name, .. } => vec![format!("{name} in the Yeadon frame [kg, m, kg m^2]")],
            RiderReport::Seated { name, .. } => vec![format!(
                "{name} (benchmark frame: x forward, z down, from the rear contact) [kg, m, kg m^2, rad]"
            )],
        }
    }
    fn warnings(&self) -> Vec<String> {
        match self {
            RiderReport::Body { warnings, .. } | RiderReport::Seated { warnings, .. } => warnings.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::{render, Format};

    #[test]
    fn a_non_finite_eigenvalue_is_an_error_naming_the_mode_and_speed() {
        let report = SweepReport {
            command: "eig",
            model: "whipple".into(),
            variable: "speed".into(),
            unit: "m/s".into(),
            values: vec![1e200],
            modes: vec!["weave".into(), "weave".into(), "capsize".into(), "caster".into()],
            eigenvalues: vec![vec![[1.0, 2.0], [1.0, -2.0], [f64::NAN, 0.0], [-3.0, 0.0]]],
            states: vec!["q4".into(), "q7".into(), "u4".into(), "u7".into()],
            eigenvectors: None,
        };
        for format in [Format::Text, Format::Csv, Format::Json] {
            assert_eq!(
                render(&report, format).unwrap_err().to_string(),
                "eig: the eigenvalue of mode 3 (capsize) at speed 1e200 m/s is not finite"
            );
        }
    }

    #[test]
    fn a_missing_critical_speed_is_none_not_a_non_finite_number() {
        let report = CriticalSpeedsReport { weave: Some(4.3), capsize: None, bifurcation: None };
        assert!(render(&report, Format::Json).unwrap().contains("\"capsize\": null"));
        let report = CriticalSpeedsReport { weave: Some(f64::INFINITY), capsize: None, bifurcation: None };
        assert_eq!(
            render(&report, Format::Json).unwrap_err().to_string(),
            "critical-speeds: the weave speed is not finite"
        );
    }
}
