//! A model with its parameters: the object every analysis starts from.

use crate::components;
use crate::error::BicycleError;
use crate::models;
use crate::params::{
    self, benchmark_to_moore, check_physical, key, moore_to_benchmark, moore_to_benchmark_uncertain,
    Benchmark, ParamError, ParamSpec, ParameterSet, Uncertain, BENCHMARK_NAMES, BUILTIN_NAMES, MOORE_NAMES,
};
use crate::rider;
use kane_runtime::{solve_configuration, Derivation, Model, ModelInfo, Workspace};
use std::sync::LazyLock;

/// A generated model together with a parameter set filled in its order. Its fields are private:
/// every parameter vector comes through [`System::from_set`] (or a constructor built on it) and is
/// derived and checked there.
#[derive(Clone)]
pub struct System {
    model: &'static dyn Model,
    set: ParameterSet,
    p: Vec<f64>,
    nominal: Vec<(String, f64)>,
}

impl std::fmt::Debug for System {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("System").field("model", &self.info().name).field("set", &self.set.name).finish()
    }
}

/// The Moore values' uncertainties after `edits` of benchmark quantities: the benchmark values'
/// (carried back from the set's Moore values), each edited one exact, turned into Moore form again
/// in `Uncertain` arithmetic; none where the set carries none.
fn edited_uncertainties(set: &ParameterSet, edits: &[(String, f64)]) -> Vec<(&'static str, Uncertain)> {
    let uncertain = MOORE_NAMES.iter().any(|name| set.uncertainty(name).is_some());
    let Some(mut b) = moore_to_benchmark_uncertain(set).filter(|_| uncertain) else { return Vec::new() };
    for (name, x) in edits {
        if let Some(i) = BENCHMARK_NAMES.iter().position(|n| n == name) {
            b[i] = Uncertain::exact(*x);
        }
    }
    let mut moore = Vec::new();
    crate::params::convert(
        |name| BENCHMARK_NAMES.iter().position(|n| *n == name).map(|i| b[i].clone()),
        |name, u| moore.extend(MOORE_NAMES.iter().find(|n| **n == name).map(|n| (*n, u))),
    );
    moore
}

impl System {
    /// The model called `model` with parameters from `params` (a built-in set, a file, or parts
    /// joined by `+`) and `overrides` (`name = value`, each a parameter of the model or of the set).
    pub fn new(model: &str, params: &str, overrides: &[(String, f64)]) -> Result<System, BicycleError> {
        System::from_spec(model, &ParamSpec::parse(params), overrides)
    }

    /// [`System::new`] with the parameters already parsed.
    pub fn from_spec(
        model: &str,
        params: &ParamSpec,
        overrides: &[(String, f64)],
    ) -> Result<System, BicycleError> {
        let set = load_spec(params, Some(lookup(model)?.info()))?;
        System::from_set(model, set, overrides).map_err(|mut e| {
            // A file is named as the user named it, not by the set name written inside it.
            if let (BicycleError::MissingParameter { origin, .. }, ParamSpec::File(file)) = (&mut e, params) {
                *origin = format!(" (file `{}`)", crate::limits::clip(file));
            }
            e
        })
    }

    /// The model called `model` with a parameter set already in memory (one built by a program, as
    /// the Python bindings build one from a dict) and `overrides`; [`System::new`] is this after
    /// loading `params`. Parameters the bicycle determines are derived as there.
    pub fn from_set(
        model: &str,
        mut set: ParameterSet,
        overrides: &[(String, f64)],
    ) -> Result<System, BicycleError> {
        let m = lookup(model)?;
        set.normalize(m.info());
        fit_tyres(&mut set, m)?;
        set.apply_overrides(overrides, Some(m.info()))?;
        let p = parameter_vector(&set, m.info()).map_err(|e| match e {
            BicycleError::Params(ParamError::Missing { set: name, .. }) => missing(&set, name, m.info()),
            other => other,
        })?;
        Ok(System { model: m, set, p, nominal: Vec::new() })
    }

    /// A parameter's value, or a benchmark quantity of the bicycle (`w`, `c`, `lam`, `rF`, any of
    /// the benchmark names), from its Whipple parameters in benchmark form.
    pub fn value(&self, name: &str) -> Result<f64, BicycleError> {
        if let Some(i) = BENCHMARK_NAMES.iter().position(|n| *n == name) {
            let b =
                moore_to_benchmark(&self.set).ok_or(BicycleError::NoRole { role: "benchmark bicycle" })?;
            return Ok(b.values()[i]);
        }
        let info = self.info();
        let i = info.parameter(name).ok_or_else(|| BicycleError::UnknownVariable {
            model: info.name.to_string(),
            kind: "parameter or benchmark quantity",
            name: crate::limits::clip(name),
            known: format!(
                "{}, {}",
                info.parameters.iter().map(|v| v.name).collect::<Vec<_>>().join(", "),
                BENCHMARK_NAMES.join(", ")
            ),
        })?;
        Ok(self.p[i])
    }

    /// The same system with `values` set, checked as a loaded set is: a model parameter directly,
    /// a benchmark quantity (`w`, `c`, `lam`, ...) by turning the set's Whipple parameters into the
    /// benchmark form, changing it there with every other benchmark value held (the mass centres
    /// stay where they are on the ground), and turning them back.
    pub fn with_values(&self, values: &[(String, f64)]) -> Result<System, BicycleError> {
        let mut set = self.set.clone();
        let (benchmark, parameters): (Vec<_>, Vec<_>) =
            values.iter().cloned().partition(|(name, _)| BENCHMARK_NAMES.contains(&name.as_str()));
        if !benchmark.is_empty() {
            let b = moore_to_benchmark(&set).ok_or(BicycleError::NoRole { role: "benchmark bicycle" })?;
            let mut all = b.values();
            for (name, x) in &benchmark {
                all[BENCHMARK_NAMES.iter().position(|n| n == name).expect("a benchmark name")] = *x;
            }
            let changed = Benchmark { xcl: b.xcl, zcl: b.zcl, ..Benchmark::from_values(all) };
            let moore = benchmark_to_moore(&changed);
            let carried = edited_uncertainties(&self.set, &benchmark);
            for name in MOORE_NAMES {
                let x = moore.get(name).expect("a Moore parameter");
                match carried.iter().find(|(n, u)| *n == name && !u.is_exact()) {
                    Some((_, u)) => set.set_uncertain(name, u.at(x)),
                    None => set.set(name, x),
                }
            }
        }
        Ok(System::from_set(self.info().name, set, &parameters)?.with_nominal(&self.nominal))
    }

    /// The same system with model parameters (by name, `mg_gyro`, or key, `gyro.mg`) set to
    /// `values`, checked as a loaded set is; unlike [`System::with_values`], a name is never a
    /// benchmark quantity (the lean model's own `lam` is its parameter).
    pub fn with_parameters(&self, values: &[(String, f64)]) -> Result<System, BicycleError> {
        Ok(System::from_set(self.info().name, self.set.clone(), values)?.with_nominal(&self.nominal))
    }

    /// The same bicycle on knife edges: the model's knife-edge model (its components without the
    /// contact, `whipple` for `whipple+tyres`) with these parameters and nominal speeds; `None` for
    /// a model on knife edges.
    pub fn on_knife_edges(&self) -> Result<Option<System>, BicycleError> {
        let Some(model) = components::knife_edge(self.info()) else { return Ok(None) };
        let knife = System::from_set(model.info().name, self.set.clone(), &[])?;
        Ok(Some(knife.with_nominal(&self.nominal)))
    }

    /// The same system with these nominal speeds in the operating point (`u9 = -100`, ...); each
    /// must be a speed of the model (checked when an operating point is built).
    pub fn with_nominal(mut self, nominal: &[(String, f64)]) -> System {
        self.nominal = nominal.to_vec();
        self
    }

    /// The same system with the model's parameter `name` set to `value`, re-derived and checked as
    /// a loaded set is (each step of a parameter sweep goes through here).
    pub fn with_parameter(&self, name: &str, value: f64) -> Result<System, BicycleError> {
        let info = self.info();
        let i = info.parameter(name).ok_or_else(|| BicycleError::UnknownVariable {
            model: info.name.to_string(),
            kind: "parameter",
            name: crate::limits::clip(name),
            known: info.parameters.iter().map(|v| v.name).collect::<Vec<_>>().join(", "),
        })?;
        let mut set = self.set.clone();
        set.set(&key(info, i), value);
        let p = parameter_vector(&set, info)?;
        Ok(System { set, p, ..self.clone() })
    }

    /// The same system with each parameter value `x` of index `i` replaced by `f(i, x)`, without the
    /// derivations and checks: for tests of identities that hold for any numbers (a perturbed `lam`
    /// that no longer is the nominal pitch).
    #[cfg(test)]
    pub(crate) fn with_unchecked_values(&self, mut f: impl FnMut(usize, f64) -> f64) -> System {
        let p = self.p.iter().enumerate().map(|(i, &x)| f(i, x)).collect();
        System { p, ..self.clone() }
    }

    /// The keys of the set's values that the model does not use (the flywheel's in a Whipple model
    /// given the `gyrobike` set), in the set's order; values the model derives its own from (a
    /// benchmark-frame point, see `ModelInfo::physics`) count as used.
    pub fn unused_parameters(&self) -> Vec<String> {
        let info = self.info();
        let mut keys: Vec<String> = (0..info.np()).map(|i| key(info, i)).collect();
        keys.extend((0..info.np()).filter_map(|i| params::point_keys(info, i)).flat_map(|(x, z, _)| [x, z]));
        self.set.iter().map(|(k, _)| k).filter(|k| !keys.iter().any(|x| x == k)).map(String::from).collect()
    }

    /// What the user should know that does not stop an analysis, one sentence each: the set's own
    /// (a rider seated on default seating measurements), an inertia
    /// outside the triangle inequality by as much as a measurement can be (see
    /// [`params::physical_warnings`]), and values of the set that the model does not use (they are
    /// ignored).
    pub fn warnings(&self) -> Vec<String> {
        let mut warnings = self.set.warnings().to_vec();
        warnings.extend(params::physical_warnings(self.info(), &self.p));
        let unused = self.unused_parameters();
        if !unused.is_empty() {
            let shown: Vec<&str> = unused.iter().take(12).map(String::as_str).collect();
            let more = match unused.len() - shown.len() {
                0 => String::new(),
                n => format!(" and {n} more"),
            };
            warnings.push(format!(
                "parameter set `{}` has values that model `{}` does not use, and they are ignored: {}{more}",
                crate::limits::clip(&self.set.name),
                self.info().name,
                shown.join(", ")
            ));
        }
        warnings
    }

    /// The model's metadata.
    pub fn info(&self) -> &'static ModelInfo {
        self.model.info()
    }

    /// The generated model.
    pub fn model(&self) -> &'static dyn Model {
        self.model
    }

    /// The parameter set (with any overrides applied).
    pub fn set(&self) -> &ParameterSet {
        &self.set
    }

    /// The parameter vector in the model's order, derived and checked.
    pub fn p(&self) -> &[f64] {
        &self.p
    }

    /// Nominal speeds of the operating point besides the forward speed (a flywheel rate `u9`).
    pub fn nominal(&self) -> &[(String, f64)] {
        &self.nominal
    }

    /// A parameter's value by name.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.info().parameter(name).map(|i| self.p[i])
    }

    /// The speed that sets the forward motion and its value for forward speed `v`, from the model's
    /// role (the bicycle: `u6 = -v / rr`).
    pub fn forward_rate(&self, v: f64) -> Result<(usize, f64), BicycleError> {
        let f = self.info().roles.forward_speed.ok_or(BicycleError::NoRole { role: "forward speed" })?;
        let scale = f.coefficient * self.p[f.parameter];
        if !(scale.is_finite() && scale != 0.0) {
            let name = self.info().parameters[f.parameter].name.to_string();
            return Err(BicycleError::ZeroParameter { name, role: "forward speed" });
        }
        Ok((f.speed, v / scale))
    }

    /// The index of the coordinate with role `role` (`roll`, `steer`).
    pub fn role(&self, role: &'static str) -> Result<usize, BicycleError> {
        self.info().roles.coordinate(role).ok_or(BicycleError::NoRole { role })
    }
}

/// The error for a set that lacks some of the model's parameters: all of them, what the first is,
/// and which shipped sets (built-in sets, built-in bicycles with built-in riders) would fit.
fn missing(set: &ParameterSet, name: String, info: &'static ModelInfo) -> BicycleError {
    let mut derived = set.clone();
    derived.normalize(info);
    // What `parameter_vector` would have derived, so a derived parameter is not called missing.
    if let Ok(pitch) = nominal_pitch(&derived, info) {
        let _ = derive_missing(&mut derived, info, pitch);
    }
    let absent: Vec<usize> = (0..info.np()).filter(|&i| !derived.contains(&key(info, i))).collect();
    let quoted: Vec<String> = absent.iter().map(|&i| format!("`{}`", info.parameters[i].name)).collect();
    let names = match quoted.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [first @ .., last] => format!("{} and {last}", first.join(", ")),
    };
    let what = absent.first().map_or(String::new(), |&i| {
        let v = &info.parameters[i];
        format!("{}: {}", v.name, v.doc)
    });
    let fits_model =
        |s: &str| load_parameters(s, Some(info)).is_ok_and(|set| parameter_vector(&set, info).is_ok());
    let mut fitting: Vec<String> =
        BUILTIN_NAMES.iter().filter(|s| fits_model(s)).map(|s| s.to_string()).collect();
    // A rider seats on every built-in bicycle the same way: one pair stands for all of them.
    if fits_model("rigid+jason") {
        fitting.push("BICYCLE+RIDER (any built-in bicycle and rider, e.g. rigid+jason)".to_string());
    }
    // A model on tyres takes a tyre as a part of its set: its default names one.
    if components::contact(info).is_some() {
        fitting.push(format!(
            "SET+TYRE (a built-in tyre, {}, or a tyre file; e.g. {})",
            crate::tyre::BUILTIN_TYRES.join(", "),
            chapter_set(info.components)
        ));
    }
    let fits = match fitting.as_slice() {
        [] => "none of the built-in sets and bicycle+rider pairs has them all".to_string(),
        many => format!("the built-in sets and bicycle+rider pairs that have them all: {}", many.join(", ")),
    };
    let sets = match absent.as_slice() {
        few @ ([_] | [_, _] | [_, _, _]) => few
            .iter()
            .map(|&i| format!("--set {}=VALUE", info.parameters[i].name))
            .collect::<Vec<_>>()
            .join(" "),
        _ => "--set NAME=VALUE for each".to_string(),
    };
    let them = if absent.len() == 1 { "it" } else { "them" };
    BicycleError::MissingParameter {
        set: name,
        origin: String::new(),
        names,
        model: info.name.to_string(),
        advice: format!("({what}); {fits}; or add {them} with {sets}"),
    }
}

/// The model called `name` (see [`models::find`]), or one sentence saying why there is none: a name that
/// is not a model, or components that the catalogue does not combine, with how to add them.
pub fn lookup(name: &str) -> Result<&'static dyn Model, BicycleError> {
    models::find(name).ok_or_else(|| {
        let known = models::catalogue().iter().map(|m| m.info().name).collect::<Vec<_>>().join(", ");
        let components: Vec<&str> =
            models::catalogue().iter().flat_map(|m| m.info().components.iter().copied()).collect();
        let parts: Vec<&str> = name.split('+').map(str::trim).collect();
        let distinct = parts.iter().enumerate().all(|(i, p)| !parts[..i].contains(p));
        if parts.len() > 1 && distinct && parts.iter().all(|p| components.contains(p)) {
            BicycleError::UncataloguedModel { name: crate::limits::clip(name), known }
        } else {
            BicycleError::UnknownModel { name: crate::limits::clip(name), known }
        }
    })
}

/// The parameter set `spec` names for a model (any model's Whipple bicycle when `None`), parsed
/// by [`ParamSpec::parse`] and loaded by [`load_spec`].
pub fn load_parameters(spec: &str, model: Option<&ModelInfo>) -> Result<ParameterSet, BicycleError> {
    load_spec(&ParamSpec::parse(spec), model)
}

/// The parameter set `spec` names for a model (any model's Whipple bicycle when `None`): built-in
/// sets, files and sets in memory as `params` loads them; a bicycle's parameters (`rigid`, with
/// their uncertainties where measured); a rider seated on a bicycle as the model's components take
/// a rider (see [`components::seated_set_with`]); parts combined in order.
pub fn load_spec(spec: &ParamSpec, model: Option<&ModelInfo>) -> Result<ParameterSet, BicycleError> {
    let components: Vec<&str> = model.map_or_else(|| vec!["whipple"], |m| m.components.to_vec());
    match spec {
        ParamSpec::Seated { bicycle, rider, cfg, rules } => {
            let geometry = params::BicycleGeometry::load(bicycle)?;
            let mut rider = rider::Rider::load(rider, cfg.as_deref(), Some(&geometry.name))?;
            let seating = match rules.as_deref() {
                Some("2011") => rider::Seating::bicycleparameters_2011(),
                _ => rider::Seating::bicycleparameters(),
            };
            if rules.as_deref() == Some("bicycleparameters") {
                // Today's BicycleParameters seats riders built by yeadon 2.0.1, with its slips.
                let options =
                    yeadon::Options { emulation: yeadon::Emulation::Yeadon11To201, ..rider.options };
                rider = rider.with_options(options);
            }
            Ok(components::seated_set_with(&geometry, &rider, &components, &seating, &spec.name())?)
        }
        ParamSpec::Bicycle(name) => Ok(params::BicycleGeometry::builtin(name)?.moore_set()),
        ParamSpec::Rider(name) => Err(BicycleError::RiderWithoutBicycle {
            rider: name.to_string(),
            bicycles: rider::BUILTIN_BICYCLES.join(", "),
        }),
        ParamSpec::Configuration(name) => {
            Err(BicycleError::ConfigurationWithoutRider { file: name.to_string() })
        }
        ParamSpec::Combination { name, parts } => {
            let sets: Vec<ParameterSet> =
                parts.iter().map(|p| load_spec(p, model)).collect::<Result<_, _>>()?;
            Ok(ParameterSet::combine(name, &sets))
        }
        ParamSpec::Builtin(_) | ParamSpec::File(_) | ParamSpec::Set(_) => Ok(ParameterSet::from_spec(spec)?),
    }
}

/// The load \[N\] the tyres' slopes are taken at to solve the configuration for the static loads
/// (which do not depend on them).
const PROVISIONAL_LOAD: f64 = 500.0;

/// The slopes of the set's tyres at the model's static loads, the first time a system is built
/// from it (see [`crate::tyre::Mounted`]): the loads are the model's own outputs at the upright
/// configuration, which do not depend on the tyre parameters.
fn fit_tyres(set: &mut ParameterSet, model: &'static dyn Model) -> Result<(), BicycleError> {
    let info = model.info();
    let Some(mounted) = set.tyres().filter(|t| t.loads.is_none()).cloned() else { return Ok(()) };
    if components::contact(info).is_none() {
        return Ok(()); // a model on knife edges: the tyres are not its
    }
    let tyres = mounted.pair().map_err(|wheel| BicycleError::NoTyre { wheel })?;
    let slopes_at = |set: &mut ParameterSet, loads: [f64; 2]| {
        for (name, value) in components::tyre_parameters(tyres, loads, info) {
            set.set(&name, value);
        }
        set.normalize(info);
    };
    // Every tyre parameter of the model at the provisional load, to solve the configuration with.
    slopes_at(set, [PROVISIONAL_LOAD; 2]);
    let p = parameter_vector(set, info)?;
    // The upright configuration, as `linear::upright_configuration` solves it.
    let mut q = vec![0.0; info.nq()];
    for &(i, x) in info.roles.guesses {
        q[i] = x;
    }
    solve_configuration(model, &mut q, &p, &mut Workspace::new(model))?;
    let mut out = vec![0.0; info.outputs.len()];
    model.outputs(&q, &vec![0.0; info.nu()], &p, &mut out);
    let loads =
        components::tyre_static_loads(info, &out).ok_or(BicycleError::NoRole { role: "static loads" })?;
    if !loads.iter().all(|l| l.is_finite() && *l > 0.0) {
        let [rear, front] = loads.map(crate::number::number);
        return Err(BicycleError::NoTyreLoad { rear, front });
    }
    slopes_at(set, loads);
    set.source = format!("{} (here {:.1} N rear and {:.1} N front)", set.source, loads[0], loads[1]);
    set.set_tyres(crate::tyre::Mounted { loads: Some(loads), ..mounted.clone() });
    Ok(())
}

/// The model's parameter vector from `set`, with the parameters the set may leave out derived from
/// the others (see [`derive_missing`]), checked against the physical rules and each component's
/// geometry.
fn parameter_vector(set: &ParameterSet, info: &ModelInfo) -> Result<Vec<f64>, BicycleError> {
    let mut set = set.clone();
    set.normalize(info);
    let parts = components::of(info.components);
    // The nominal pitch, solved at most once: before the derivations that need it, else after the
    // physical checks (whose sentence names the culprit better than a failed solve would).
    let mut pitch = None;
    if needs_pitch(&set, info) {
        let solved = nominal_pitch(&set, info)?;
        derive_missing(&mut set, info, solved)?;
        pitch = Some(solved);
    }
    let p = set.model_vector(info)?;
    check_physical(info, &p)?;
    for (c, check) in parts.iter().filter_map(|c| Some((c, c.geometry_check()?))) {
        let value = |local: &str| {
            let wanted = (0..info.np()).find(|&i| {
                let v = &info.parameters[i];
                v.local == local && (v.component == c.name() || v.component.is_empty())
            });
            wanted.map_or(f64::NAN, |i| p[i])
        };
        let pitch = match pitch {
            Some(pitch) => pitch,
            None => *pitch.insert(nominal_pitch(&set, info)?),
        };
        check(&value, pitch)?;
    }
    Ok(p)
}

/// Whether a parameter of `info` is derived from the nominal pitch and must be computed or checked.
fn needs_pitch(set: &ParameterSet, info: &ModelInfo) -> bool {
    info.physics.derived.iter().any(|d| match d.derivation {
        Derivation::NominalPitch => true,
        Derivation::BenchmarkPoint { .. } => !set.contains(&key(info, d.parameter)),
    })
}

/// Largest difference [rad] accepted between a given `lam` and the nominal pitch it stands for.
const PITCH_TOLERANCE: f64 = 1e-9;

/// Parameters a set may leave out because the bicycle determines them (the model declares them,
/// `ModelInfo::physics`), computed where missing: a nominal pitch (a rider's hinge tilt `lam`; where
/// given, it must equal the bicycle's), and a rear-frame point given in the benchmark frame (the
/// lateral force's `xcl`, `zcl` give its `d4`, `d5`).
fn derive_missing(set: &mut ParameterSet, info: &ModelInfo, pitch: f64) -> Result<(), BicycleError> {
    for d in info.physics.derived {
        let (i, k) = (d.parameter, key(info, d.parameter));
        match (d.derivation, set.get(&k)) {
            (Derivation::NominalPitch, None) => set.set(&k, pitch),
            (Derivation::NominalPitch, Some(lam)) if (lam - pitch).abs() > PITCH_TOLERANCE => {
                return Err(BicycleError::Inconsistent {
                    name: info.parameters[i].name.to_string(),
                    value: lam,
                    expected: pitch,
                    why: "a rider's lam is the bicycle's nominal pitch (leave it out to have it computed)",
                });
            }
            (Derivation::BenchmarkPoint { .. }, None) => {
                let Some((kx, kz, axis)) = params::point_keys(info, i) else { continue };
                if let (Some(x), Some(z)) = (set.get(&kx), set.get(&kz)) {
                    let point = components::set_rear_frame_point(set, pitch, x, z)?;
                    set.set(&k, if axis == 1 { point[0] } else { point[1] });
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// The nominal (upright, straight-ahead) pitch of the bicycle that `info`'s model is built on,
/// solved from the base model's holonomic constraint with the set's values.
fn nominal_pitch(set: &ParameterSet, info: &ModelInfo) -> Result<f64, BicycleError> {
    let base = info
        .components
        .first()
        .and_then(|b| models::find(b))
        .ok_or(BicycleError::NoRole { role: "pitch" })?;
    let pitch = base.info().roles.coordinate("pitch").ok_or(BicycleError::NoRole { role: "pitch" })?;
    let p = set.model_vector(base.info())?;
    let mut q = vec![0.0; base.info().nq()];
    solve_configuration(base, &mut q, &p, &mut Workspace::new(base))?;
    Ok(q[pitch])
}

/// The parameter set the chapter analyses a model of `components` with: the last component's
/// chapter set, joined with the own set of each other component whose values that set lacks
/// (`gyro+lean`: the leaning rider's set and the flywheel's).
pub fn chapter_set(components: &[&str]) -> String {
    // A contact component (tyres) joins its own set to the set of the rest.
    let (contacts, parts): (Vec<_>, Vec<_>) =
        components::of(components).into_iter().partition(|c| c.contact());
    if let ([_base], [contact]) = (parts.as_slice(), contacts.as_slice()) {
        // On the bare bicycle, the contact's own choice (the kick-plate model's bicycle).
        return contact.chapter_set().to_string();
    }
    let spec = chapter_set_of(&parts);
    contacts.iter().filter_map(|c| c.own_set()).fold(spec, |spec, own| format!("{spec}+{own}"))
}

/// [`chapter_set`] of components without a contact.
fn chapter_set_of(parts: &[&'static dyn components::Component]) -> String {
    let Some(last) = parts.last() else { return String::new() };
    let mut spec = last.chapter_set().to_string();
    for part in &parts[..parts.len() - 1] {
        if let Some(own) = part.own_set() {
            let lacks = load_parameters(&spec, None)
                .is_ok_and(|set| !set.iter().any(|(k, _)| k.starts_with(&format!("{}.", part.name()))));
            if lacks {
                spec = format!("{spec}+{own}");
            }
        }
    }
    spec
}

/// The parameter set the chapter analyses each catalogue model with (see [`chapter_set`]), for
/// benchmarks and tests that go through the whole catalogue.
pub static CHAPTER_SETS: LazyLock<Vec<(&'static str, String)>> = LazyLock::new(|| {
    models::catalogue().iter().map(|m| (m.info().name, chapter_set(m.info().components))).collect()
});

#[cfg(test)]
mod catalogue_tests {
    use super::*;

    #[test]
    fn a_benchmark_quantity_changes_alone_through_the_benchmark_form() {
        let system = System::new("whipple", "benchmark", &[]).unwrap();
        let before = moore_to_benchmark(system.set()).unwrap().values();
        let trail = system.with_values(&[("c".to_string(), 0.1), ("if22".to_string(), 0.3)]).unwrap();
        assert_eq!(trail.value("if22").unwrap(), 0.3);
        let after = moore_to_benchmark(trail.set()).unwrap().values();
        for ((name, x), y) in BENCHMARK_NAMES.iter().zip(before).zip(after) {
            let expected = match *name {
                "c" => 0.1,
                "IFyy" => 0.3,
                _ => x,
            };
            assert!((y - expected).abs() <= 1e-12 * expected.abs().max(1.0), "{name}: {y}, not {expected}");
        }
        let err = system.value("trail").unwrap_err().to_string();
        assert!(err.contains("no parameter or benchmark quantity `trail`"), "{err}");
    }

    #[test]
    fn a_combination_the_catalogue_lacks_says_how_to_add_it() {
        let err = lookup("gyro+arms").map(|_| ()).unwrap_err().to_string();
        assert!(err
            .starts_with("model `gyro+arms` combines known components, but the catalogue has no such model"));
        assert!(
            err.ends_with("put its name in `CATALOGUE` in models/src/lib.rs and run `cargo xtask generate`")
        );
        let err = lookup("tricycle").map(|_| ()).unwrap_err().to_string();
        assert!(err.starts_with("there is no model `tricycle` (the models are: whipple, lateral,"), "{err}");
    }

    #[test]
    fn the_chapter_sets_are_those_of_the_chapter() {
        let want = [
            ("whipple", "benchmark"),
            ("lateral", "benchmark+lateral-1m"),
            ("gyro", "gyrobike"),
            ("lean", "browser-jason-lean"),
            ("flexible_rider", "delorenzo"),
            ("gyro+lean", "browser-jason-lean+gyrobike-flywheel"),
            ("lateral+lean", "browser-jason-lean+lateral-1m"),
            ("lateral+gyro", "gyrobike+lateral-1m"),
            ("lateral+flexible_rider", "delorenzo+lateral-1m"),
            ("lateral+arms", "rigid+jason"),
            ("whipple+tyres", "benchmark+schwalbe-400kpa"),
            ("lean+tyres", "browser-jason-lean+schwalbe-400kpa"),
            ("flexible_rider+tyres", "delorenzo+schwalbe-400kpa"),
            ("lateral+arms+tyres", "rigid+jason+schwalbe-400kpa"),
            ("whipple+kickplate_tyres", "kickplate-balanceassistv1-gabriele+kickplate-as-published"),
        ];
        let got: Vec<(&str, &str)> = CHAPTER_SETS.iter().map(|(m, s)| (*m, s.as_str())).collect();
        assert_eq!(got, want);
    }
}
