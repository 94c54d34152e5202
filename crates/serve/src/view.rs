//! What the page asks for and what it is shown: a request names a model, a parameter set (built in
//! or uploaded), a rider, edits and the speeds; the view holds the parameters, the critical speeds,
//! the eigenvalues and every plot, computed by the same library and checks as the command line.

use bicycle::chart::ImageFormat;
use bicycle::commands;
use bicycle::modes::{self, Vectors};
use bicycle::params::{BicycleGeometry, ParameterSet, BUILTIN_NAMES};
use bicycle::plots::Plot;
use bicycle::rider::{Rider, RiderInertia, Seating, BUILTIN_BICYCLES, BUILTIN_RIDERS};
use bicycle::tyre::BUILTIN_TYRES;
use bicycle::System;
use kane_runtime::ModelInfo;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The largest upload (a parameter, measurement or rider file): 1 MiB, as the command line reads.
pub const MAX_UPLOAD: usize = 1 << 20;
/// Most speeds in the eigenvalue sweep.
pub const MAX_SPEEDS: usize = 2001;

/// A file the page uploaded: its name (for messages and the bicycle's name) and its text.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct Upload {
    /// The file's name.
    pub name: String,
    /// Its text.
    pub text: String,
}

/// What the page shows, as it asks for it.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(default)]
pub struct Request {
    /// The catalogue model.
    pub model: String,
    /// A built-in set, bicycle or `BICYCLE+RIDER` pair (never a file of the server's).
    pub params: String,
    /// An uploaded parameter or measurement file, used instead of `params`.
    pub bicycle_file: Option<Upload>,
    /// A built-in rider seated on the bicycle.
    pub rider: Option<String>,
    /// An uploaded Yeadon measurement file, seated on the bicycle (instead of `rider`).
    pub rider_file: Option<Upload>,
    /// A built-in tyre on both wheels of a model with tyres that slip (its own when `None`); no
    /// other model takes one.
    pub tyre: Option<String>,
    /// Parameter edits by name (the model's or the set's keys).
    pub set: BTreeMap<String, f64>,
    /// The eigenvalue sweep: first speed, last speed, how many [m/s].
    pub speeds: (f64, f64, usize),
    /// The speed of the mode shapes [m/s].
    pub speed: f64,
    /// The eigenvalue plot's vertical range, where fixed.
    pub y_range: Option<(f64, f64)>,
    /// `benchmark` to list and edit the bicycle in benchmark form (w, c, lam, rF, ...), as
    /// BicycleParameters' app does; the model's Moore parameters otherwise.
    pub form: String,
    /// The response drawn at the slider's speed: `impulse`, `step` or `frequency`.
    pub response: String,
    /// The input it responds to; the model's first reduced input when `None`.
    pub input: Option<String>,
    /// Whether the side view marks the mass centres.
    pub centres: bool,
    /// Whether the side view draws the ellipses of gyration.
    pub ellipses: bool,
    /// Whether the eigenvalue plot shades the speeds where every mode is stable.
    pub stable_band: bool,
    /// The rider in the loop's torque: `steer` or `roll`.
    pub control_input: String,
    /// The rule of its inner loops (`published`, `pole-placement`).
    pub control_rule: String,
}

impl Default for Request {
    fn default() -> Request {
        Request {
            model: "whipple".into(),
            params: "benchmark".into(),
            bicycle_file: None,
            rider: None,
            rider_file: None,
            tyre: None,
            set: BTreeMap::new(),
            speeds: (0.0, 10.0, 201),
            speed: 5.0,
            y_range: None,
            form: "moore".into(),
            response: "impulse".into(),
            input: None,
            centres: true,
            ellipses: true,
            stable_band: true,
            control_input: "steer".into(),
            control_rule: "published".into(),
        }
    }
}

/// A bad request: the sentence, and the field it is about (so the page shows it there).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Refusal {
    /// The one sentence, as the command line prints it.
    pub error: String,
    /// `model`, `params`, `bicycle_file`, `rider`, `rider_file`, `tyre`, `set.NAME`, `speeds`, `speed`,
    /// `response`, `input`, `control`, `control_input`, `control_rule`, `plot`.
    pub field: String,
}

pub(crate) fn refuse(field: &str, error: impl std::fmt::Display) -> Refusal {
    Refusal { error: error.to_string(), field: field.to_string() }
}

/// One parameter as the page edits it.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Parameter {
    /// The model's name (`rf`, `mg_gyro`).
    pub name: String,
    /// Its value, at full precision.
    pub value: f64,
    /// Its unit.
    pub unit: String,
    /// What it is.
    pub doc: String,
    /// The body it belongs to (its mass or inertia), or its component's geometry.
    pub group: String,
    /// Its standard deviation, where the set has one.
    pub std: Option<f64>,
}

/// Everything the page draws.
#[derive(Clone, Debug, Serialize)]
pub struct View {
    /// The model.
    pub model: String,
    /// The set's name.
    pub set: String,
    /// The parameters, grouped by body.
    pub parameters: Vec<Parameter>,
    /// The critical speeds (with their uncertainties where the set has them).
    pub critical: commands::CriticalSpeedsReport,
    /// The sweep's speeds.
    pub speeds: Vec<f64>,
    /// The modes' names.
    pub modes: Vec<String>,
    /// `eigenvalues[step][mode]` as `[re, im]`.
    pub eigenvalues: Vec<Vec<[f64; 2]>>,
    /// The plots as SVG, by kind ([`crate::plot::PLOTS`] but the [`crate::plot::DEFERRED`]; the
    /// rider in the loop's only where the rules give a controller).
    pub plots: BTreeMap<String, String>,
    /// The inputs a response may be to.
    pub inputs: Vec<String>,
    /// The rider in the loop at the slider's speed: gains, crossovers, the metric's peak and the
    /// closed loop's eigenvalues.
    pub control: Option<commands::ControlPoint>,
    /// Why there is no controller there, where there is none.
    pub control_failure: Option<String>,
    /// What is odd about the set, one sentence each.
    pub warnings: Vec<String>,
}

/// What a request loads: the system, and the rider seated on its bicycle where the request seats
/// one (the side view draws it whole, however the model splits it among its bodies).
pub struct Loaded {
    /// The system.
    pub system: System,
    /// The seated rider's mass, mass centre and inertia in the benchmark frame.
    pub rider: Option<RiderInertia>,
}

/// The system a request names, checked as the command line checks it; uploads never touch the file
/// system, and `params` may only name built-in sets, bicycles and riders.
pub fn load(r: &Request) -> Result<Loaded, Refusal> {
    let model = bicycle::system::lookup(&r.model).map_err(|e| refuse("model", e))?.info();
    for upload in [&r.bicycle_file, &r.rider_file].into_iter().flatten() {
        if upload.text.len() > MAX_UPLOAD {
            let field = if r.rider_file.as_ref() == Some(upload) { "rider_file" } else { "bicycle_file" };
            return Err(refuse(
                field,
                format!("file `{}` is larger than 1 MiB", bicycle::limits::clip(&upload.name)),
            ));
        }
    }
    let overrides: Vec<(String, f64)> = r.set.iter().map(|(k, v)| (k.clone(), *v)).collect();
    let rider = match (&r.rider_file, &r.rider) {
        (Some(file), _) => Some(RiderChoice::Uploaded(Box::new(
            Rider::from_measurement_text(&file.text, &file.name).map_err(|e| refuse("rider_file", e))?,
        ))),
        (None, Some(name)) if !name.is_empty() => {
            if !BUILTIN_RIDERS.contains(&name.as_str()) {
                let known = BUILTIN_RIDERS.join(", ");
                return Err(refuse(
                    "rider",
                    format!("`{}` is not a built-in rider ({known})", bicycle::limits::clip(name)),
                ));
            }
            Some(RiderChoice::Builtin(name.clone()))
        }
        _ => None,
    };
    let (set, seated) = match (&r.bicycle_file, rider) {
        (Some(file), rider) => uploaded_set(model, file, rider)?,
        (None, Some(rider)) => {
            let bicycle = r.params.as_str();
            if !BUILTIN_BICYCLES.contains(&bicycle) {
                return Err(refuse(
                    "rider",
                    format!(
                        "a rider sits on a bicycle: `{}` is not one of the built-in bicycles ({})",
                        bicycle::limits::clip(bicycle),
                        BUILTIN_BICYCLES.join(", ")
                    ),
                ));
            }
            let geometry = BicycleGeometry::builtin(bicycle).map_err(|e| refuse("params", e))?;
            let (set, rider) = seated(model, &geometry, rider)?;
            (set, Some(rider))
        }
        (None, None) => {
            check_builtin(&r.params)?;
            let set =
                bicycle::system::load_parameters(&r.params, Some(model)).map_err(|e| refuse("params", e))?;
            (set, None)
        }
    };
    let set = with_tyre(model, set, r.tyre.as_deref())?;
    // In benchmark form an edit changes that quantity with the other benchmark values held.
    let system = if r.form == "benchmark" {
        System::from_set(&r.model, set, &[]).and_then(|s| s.with_values(&overrides))
    } else {
        System::from_set(&r.model, set, &overrides)
    };
    let system = system.map_err(|e| {
        let text = e.to_string();
        // An edit's problem is shown beside that edit.
        let named = |k: &String| text.contains(&format!("`{k}`")) || text.contains(&format!("`{k} "));
        let field = r.set.keys().find(|k| named(k)).map_or("params".to_string(), |k| format!("set.{k}"));
        Refusal { error: text, field }
    })?;
    Ok(Loaded { system, rider: seated })
}

/// `set` with the tyre a model with tyres that slip stands on: `tyre`, or the model's own (the
/// set's, where it mounts one); a tyre for any other model is refused.
fn with_tyre(model: &ModelInfo, mut set: ParameterSet, tyre: Option<&str>) -> Result<ParameterSet, Refusal> {
    let contact = bicycle::components::contact(model);
    let name = match (contact, tyre.filter(|t| !t.is_empty())) {
        (None, None) => return Ok(set),
        (None, Some(_)) => {
            return Err(refuse(
                "tyre",
                format!("model `{}` rolls on knife edges: it takes no tyre", model.name),
            ))
        }
        (Some(_), Some(name)) => name,
        (Some(_), None) if set.tyres().is_some() => return Ok(set),
        (Some(c), None) => c.own_set().unwrap_or_default(),
    };
    let tyre = bicycle::tyre::Tyre::builtin(name).map_err(|e| refuse("tyre", e))?;
    set.merge(&ParameterSet::of_tyre(tyre));
    set.name = format!("{}+{name}", set.name);
    Ok(set)
}

/// The system a request names ([`load`] without the rider).
pub fn system(r: &Request) -> Result<System, Refusal> {
    load(r).map(|loaded| loaded.system)
}

/// A rider as the request gives it: built in (found with its configuration for the bicycle) or
/// uploaded.
enum RiderChoice {
    Builtin(String),
    Uploaded(Box<Rider>),
}

/// `params` must name built-in things only (a file name would read the server's files).
fn check_builtin(params: &str) -> Result<(), Refusal> {
    for part in params.split('+') {
        let name = part.split('@').next().unwrap_or_default();
        let known = BUILTIN_NAMES.contains(&name)
            || BUILTIN_BICYCLES.contains(&name)
            || BUILTIN_RIDERS.contains(&name)
            || BUILTIN_TYRES.contains(&bicycle::tyre::wheel_part(name).map_or(name, |(_, tyre)| tyre));
        if !known {
            return Err(refuse(
                "params",
                format!(
                    "`{}` is not a built-in set, bicycle, rider or tyre (upload a file instead): the sets are {}; the bicycles {}; the tyres {}",
                    bicycle::limits::clip(name),
                    BUILTIN_NAMES.join(", "),
                    BUILTIN_BICYCLES.join(", "),
                    BUILTIN_TYRES.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// The set of an uploaded file: a Moore TOML set as it is, else a bicycle (raw measurements, a
/// benchmark file, a TOML bicycle), with the rider seated on it where one is chosen.
fn uploaded_set(model: &ModelInfo, file: &Upload, rider: Option<RiderChoice>) -> Result<Seat, Refusal> {
    let toml = file.name.to_ascii_lowercase().ends_with(".toml");
    if toml && rider.is_none() {
        if let Ok(set) = ParameterSet::from_toml(&file.text, &file.name) {
            return Ok((set, None));
        }
    }
    let geometry =
        BicycleGeometry::from_text(&file.text, &file.name).map_err(|e| refuse("bicycle_file", e))?;
    match rider {
        Some(rider) => seated(model, &geometry, rider).map(|(set, rider)| (set, Some(rider))),
        None => Ok((geometry.moore_set(), None)),
    }
}

/// A parameter set, and the rider seated in it where there is one.
type Seat = (ParameterSet, Option<RiderInertia>);

/// `rider` seated on `geometry` for `model`: the set, and the rider alone.
fn seated(
    model: &ModelInfo,
    geometry: &BicycleGeometry,
    rider: RiderChoice,
) -> Result<(ParameterSet, RiderInertia), Refusal> {
    let (rider, field) = match rider {
        RiderChoice::Builtin(name) => {
            (Rider::builtin_for(&name, Some(&geometry.name)).map_err(|e| refuse("rider", e))?, "rider")
        }
        RiderChoice::Uploaded(rider) => (*rider, "rider_file"),
    };
    let name = format!("{}+{}", geometry.name, rider.name);
    let seated =
        bicycle::rider::seat_with(&rider, geometry, &Seating::default()).map_err(|e| refuse(field, e))?;
    let set = bicycle::components::seated_set_of(&seated, geometry, &rider, model.components, &name)
        .map_err(|e| refuse(field, e))?;
    Ok((set, seated.rider))
}

/// The view of a request: everything the page draws.
pub fn view(r: &Request) -> Result<View, Refusal> {
    let loaded = load(r)?;
    let system = &loaded.system;
    let speeds = sweep_speeds(r)?;
    // On every core: the sweep and critical speeds beside the controller, then the plots.
    let (swept, controlled) = rayon::join(
        || -> Result<_, Refusal> {
            let sweep =
                modes::speed_sweep(system, &speeds, Vectors::None).map_err(|e| refuse("speeds", e))?;
            let critical = commands::critical_speeds(system, top_speed(r), None, &bicycle::progress::Silent)
                .map_err(|e| refuse("params", e))?;
            Ok((sweep, critical))
        },
        || crate::plot::control_at(system, r),
    );
    let (sweep, critical) = swept?;
    let (control, control_failure) = match controlled {
        Ok(report) => (Some(report), None),
        Err(refusal) if refusal.field == "control" => (None, Some(refusal.error)),
        Err(refusal) => return Err(refusal),
    };
    let on_tyres = bicycle::components::contact(system.info()).is_some();
    let kinds: Vec<&str> = crate::plot::PLOTS
        .into_iter()
        .filter(|kind| !crate::plot::DEFERRED.contains(kind))
        .filter(|kind| control.is_some() || !crate::plot::CONTROL_PLOTS.contains(kind))
        .filter(|kind| on_tyres || !crate::plot::TYRE_PLOTS.contains(kind))
        .collect();
    let plots = kinds
        .into_par_iter()
        .map(|kind| {
            let svg = match (kind, &control) {
                ("control", Some(report)) => report.chart().to_svg(),
                _ => crate::plot::chart(&loaded, &sweep, r, kind)?.to_svg(),
            };
            Ok((kind.to_string(), svg))
        })
        .collect::<Result<BTreeMap<String, String>, Refusal>>()?;
    Ok(View {
        model: system.info().name.to_string(),
        set: system.set().name.clone(),
        parameters: if r.form == "benchmark" { benchmark_parameters(system) } else { parameters(system) },
        critical,
        speeds: sweep.values.clone(),
        modes: sweep.names.clone(),
        eigenvalues: sweep.eigenvalues.iter().map(|s| s.iter().map(|z| [z.re, z.im]).collect()).collect(),
        plots,
        inputs: inputs(system),
        control: control.and_then(|report| report.points.into_iter().next()),
        control_failure,
        warnings: system.warnings(),
    })
}

/// The fastest speed the critical speeds are looked for below: the sweep's (at least 10 m/s).
pub(crate) fn top_speed(r: &Request) -> f64 {
    let (a, b, _) = r.speeds;
    [a, b].iter().fold(10.0f64, |m, v| m.max(v.abs())).min(bicycle::limits::MAX_SPEED)
}

/// The inputs of the model's reduced linear model, by name: what a response may be to.
pub fn inputs(system: &System) -> Vec<String> {
    let info = system.info();
    info.roles.reduced_inputs.iter().map(|&i| info.inputs[i].name.to_string()).collect()
}

/// The sweep's speeds, within their limits.
pub(crate) fn sweep_speeds(r: &Request) -> Result<Vec<f64>, Refusal> {
    let (a, b, n) = r.speeds;
    if !(2..=MAX_SPEEDS).contains(&n) {
        return Err(refuse("speeds", format!("{n} speeds: a sweep has from 2 to {MAX_SPEEDS}")));
    }
    for v in [a, b] {
        bicycle::checks::check_speed(v).map_err(|e| refuse("speeds", e))?;
    }
    if a >= b {
        return Err(refuse("speeds", "the first speed must be below the last"));
    }
    Ok(modes::linspace(a, b, n))
}

/// One plot of a request as an image file's bytes.
pub fn image(r: &Request, kind: &str, format: ImageFormat) -> Result<Vec<u8>, Refusal> {
    let loaded = load(r)?;
    let sweep = modes::speed_sweep(&loaded.system, &sweep_speeds(r)?, Vectors::None)
        .map_err(|e| refuse("speeds", e))?;
    crate::plot::chart(&loaded, &sweep, r, kind)?.image(format).map_err(|e| refuse("plot", e.0))
}

/// One plot's numbers (or the critical speeds') as CSV or JSON.
pub fn data(r: &Request, kind: &str, format: bicycle::report::Format) -> Result<String, Refusal> {
    crate::plot::data(&load(r)?, r, kind, format)
}

/// The edited set as Moore-form TOML.
pub fn toml(r: &Request) -> Result<String, Refusal> {
    let system = system(r)?;
    let mut set = system.set().clone();
    let info = system.info();
    for k in 0..info.np() {
        set.set(&bicycle::params::key(info, k), system.p()[k]);
    }
    Ok(set.to_toml())
}

/// Each model parameter with its unit, doc and body.
fn parameters(system: &System) -> Vec<Parameter> {
    let info = system.info();
    let body = |k: usize| {
        info.physics
            .bodies
            .iter()
            .find(|b| b.mass == k || b.inertia.contains(&Some(k)))
            .map(|b| b.name.to_string())
    };
    (0..info.np())
        .map(|k| {
            let v = &info.parameters[k];
            let group = body(k).unwrap_or_else(|| {
                if v.component.is_empty() {
                    "geometry".to_string()
                } else {
                    format!("{} geometry", v.component)
                }
            });
            Parameter {
                name: v.name.to_string(),
                value: system.p()[k],
                unit: v.unit.to_string(),
                doc: v.doc.to_string(),
                group,
                std: system.set().uncertainty(&bicycle::params::key(info, k)).map(|u| u.std_dev()),
            }
        })
        .collect()
}

/// The bicycle's parameters in benchmark form (Meijaard et al. 2007), each with its deviation where
/// the set's Moore values carry uncertainties, and the model's others.
fn benchmark_parameters(system: &System) -> Vec<Parameter> {
    use bicycle::params::{
        benchmark_doc, benchmark_unit, moore_to_benchmark_uncertain, BENCHMARK_NAMES, MOORE_NAMES,
    };
    let Some(b) = moore_to_benchmark_uncertain(system.set()) else { return parameters(system) };
    let mut out: Vec<Parameter> = BENCHMARK_NAMES
        .iter()
        .zip(b)
        .map(|(name, u)| {
            let (doc, group) = benchmark_doc(name);
            Parameter {
                name: name.to_string(),
                value: u.value(),
                unit: benchmark_unit(name).into(),
                doc: doc.into(),
                group: group.into(),
                std: Some(u.std_dev()).filter(|_| !u.is_exact()),
            }
        })
        .collect();
    out.extend(parameters(system).into_iter().filter(|p| !MOORE_NAMES.contains(&p.name.as_str())));
    out
}
