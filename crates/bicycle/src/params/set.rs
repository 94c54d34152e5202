//! [`ParameterSet`]: named numbers in Moore form, and the `--set NAME=VALUE` overrides applied to them.

use kane_runtime::ModelInfo;

use super::error::{did_you_mean, ParamError};
use super::measured::Uncertain;

/// An ordered list of `(name, value)` pairs in Moore (2012) form, SI units, with the set's name and
/// where its numbers come from.
///
/// Names are unique; the order is the order of insertion (for converted sets, Moore's canonical order;
/// for files, the file's order), so printing a set is deterministic. A value computed from
/// measurements with uncertainties keeps its [`Uncertain`] (its nominal value is the set's value, its
/// gradient over the measured inputs keeps the correlations); setting a value plainly drops it.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterSet {
    /// Short name (`benchmark`, or a file's stem).
    pub name: String,
    /// Where the numbers come from: paper, repository@commit:path, or the file read.
    pub source: String,
    values: Vec<(String, f64)>,
    uncertain: Vec<(String, Uncertain)>,
    warnings: Vec<String>,
    tyres: Option<Box<crate::tyre::Mounted>>,
}

impl ParameterSet {
    /// An empty set.
    pub fn new(name: impl Into<String>, source: impl Into<String>) -> Self {
        ParameterSet {
            name: name.into(),
            source: source.into(),
            values: Vec::new(),
            uncertain: Vec::new(),
            warnings: Vec::new(),
            tyres: None,
        }
    }

    /// The tyres the set's tyre parameters come from, if it names them (a built-in tyre or a tyre
    /// file as a part: `benchmark+schwalbe-400kpa`).
    pub fn tyres(&self) -> Option<&crate::tyre::Mounted> {
        self.tyres.as_deref()
    }

    /// Mount `tyres` (see [`ParameterSet::tyres`]).
    pub fn set_tyres(&mut self, tyres: crate::tyre::Mounted) {
        self.tyres = Some(Box::new(tyres));
    }

    /// A set of `tyre` on both wheels: its values are the model's tyre parameters, the tyre's slopes
    /// at the bicycle's static loads, set when a system is built from it (`System::from_set`).
    pub fn of_tyre(tyre: crate::tyre::Tyre) -> ParameterSet {
        ParameterSet::of_tyre_on(None, tyre)
    }

    /// [`ParameterSet::of_tyre`] on one wheel (`rear`, `front`), or on both for `None`.
    pub fn of_tyre_on(wheel: Option<&str>, tyre: crate::tyre::Tyre) -> ParameterSet {
        let on = wheel.map_or("both wheels".to_string(), |w| format!("the {w} wheel"));
        let source = format!(
            "{}; on {on}, its slopes at zero slip and camber at the static loads of the bicycle it is on",
            tyre.source
        );
        let name = wheel.map_or(tyre.name.clone(), |w| format!("{w}:{}", tyre.name));
        let mut set = ParameterSet::new(name, source);
        let mounted = match wheel {
            Some(w) => crate::tyre::Mounted::on(w, tyre),
            None => crate::tyre::Mounted::both(tyre),
        };
        set.set_tyres(mounted);
        set
    }

    /// Adds a warning about where the set's numbers come from (one sentence; shown with the
    /// analyses' warnings, see `System::warnings`).
    pub fn warn(&mut self, warning: impl Into<String>) {
        let warning = warning.into();
        if !self.warnings.contains(&warning) {
            self.warnings.push(warning);
        }
    }

    /// The warnings about where the set's numbers come from.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Sets `name` to the nominal value of `value` and keeps its uncertainty.
    pub fn set_uncertain(&mut self, name: &str, value: Uncertain) {
        self.set(name, value.value());
        self.uncertain.push((name.to_string(), value));
    }

    /// The uncertainty of `name`'s value, where it has one.
    pub fn uncertainty(&self, name: &str) -> Option<&Uncertain> {
        self.uncertain.iter().find(|(n, _)| n == name).map(|(_, u)| u)
    }

    /// The standard deviations of the values that have one, in the set's order.
    pub fn std_devs(&self) -> impl Iterator<Item = (&str, f64)> + '_ {
        self.names().filter_map(|n| Some((n, self.uncertainty(n)?.std_dev())))
    }

    /// The value of `name`, if the set has it.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.values.iter().find(|(n, _)| n == name).map(|&(_, v)| v)
    }

    /// Sets `name` to `value`, an exact number: replaced in place if present (its uncertainty, if
    /// it had one, dropped), appended otherwise.
    pub fn set(&mut self, name: &str, value: f64) {
        self.uncertain.retain(|(n, _)| n != name);
        match self.values.iter_mut().find(|(n, _)| n == name) {
            Some(entry) => entry.1 = value,
            None => self.values.push((name.to_string(), value)),
        }
    }

    /// Whether the set has a value for `name`.
    pub fn contains(&self, name: &str) -> bool {
        self.get(name).is_some()
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether the set has no parameters.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// The `(name, value)` pairs in order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, f64)> + '_ {
        self.values.iter().map(|(n, v)| (n.as_str(), *v))
    }

    /// The names in order.
    pub fn names(&self) -> impl Iterator<Item = &str> + '_ {
        self.values.iter().map(|(n, _)| n.as_str())
    }

    /// The values of `names`, in that order. One that the set lacks is an error naming it.
    pub fn to_vector(&self, names: &[&str]) -> Result<Vec<f64>, ParamError> {
        names
            .iter()
            .map(|&name| {
                self.get(name)
                    .ok_or_else(|| ParamError::Missing { set: self.name.clone(), name: name.to_string() })
            })
            .collect()
    }

    /// A model's parameter vector, in the order of `info.parameters`: each parameter is looked up by
    /// its key (see [`key`]). Parameters of the set that the model does not use are ignored; one the
    /// model needs and the set lacks is an error naming it.
    pub fn model_vector(&self, info: &ModelInfo) -> Result<Vec<f64>, ParamError> {
        let keys: Vec<String> = (0..info.np()).map(|i| key(info, i)).collect();
        keys.iter()
            .enumerate()
            .map(|(i, k)| {
                self.get(k).ok_or_else(|| ParamError::Missing {
                    set: self.name.clone(),
                    name: info.parameters[i].name.to_string(),
                })
            })
            .collect()
    }

    /// Rewrites the keys written with a model's parameter names (`mg_lean`, or `k9` in a flat file
    /// for the `lean` model) as the set's keys for them (`lean.mg`, `lean.k9`), so files written for
    /// one model read the same as component-scoped sets.
    pub fn normalize(&mut self, info: &ModelInfo) {
        for i in 0..info.np() {
            let (name, k) = (info.parameters[i].name, key(info, i));
            if name == k {
                continue;
            }
            let Some(at) = self.values.iter().position(|(n, _)| n == name) else { continue };
            let (_, value) = self.values.remove(at);
            let uncertain =
                self.uncertain.iter().position(|(n, _)| n == name).map(|i| self.uncertain.remove(i).1);
            match uncertain {
                Some(u) => self.set_uncertain(&k, u),
                None => self.set(&k, value),
            }
        }
    }

    /// Adds `other`'s values (and warnings) to this set; where both have a value, `other`'s wins.
    pub fn merge(&mut self, other: &ParameterSet) {
        if let Some(later) = &other.tyres {
            let joined = self.tyres.as_ref().map_or_else(|| (**later).clone(), |t| t.joined(later));
            self.tyres = Some(Box::new(joined));
        }
        for warning in &other.warnings {
            self.warn(warning.clone());
        }
        for (name, value) in other.iter() {
            match other.uncertainty(name) {
                Some(u) => self.set_uncertain(name, u.clone()),
                None => self.set(name, value),
            }
        }
    }

    /// Applies `NAME=VALUE` overrides in order (a later one wins).
    ///
    /// With a model, a name is one of its parameters (which may add one the set lacks, like `k9`)
    /// and sets that parameter's key; a name already in the set is known too (so a set can be edited
    /// without a model: pass `None`). An unknown name or a non-finite value is an error, and then
    /// nothing is changed.
    pub fn apply_overrides(
        &mut self,
        overrides: &[(String, f64)],
        model: Option<&ModelInfo>,
    ) -> Result<(), ParamError> {
        // A model's parameter by its name (`mg_gyro`) or its key (`gyro.mg`), or a key of the set.
        let resolve = |name: &str| -> Option<String> {
            let of_model = model.and_then(|info| {
                let i = info.parameter(name).or_else(|| (0..info.np()).find(|&i| key(info, i) == name))?;
                Some(key(info, i))
            });
            of_model.or_else(|| self.contains(name).then(|| name.to_string()))
        };
        let mut keys = Vec::with_capacity(overrides.len());
        for (name, value) in overrides {
            let Some(k) = resolve(name) else {
                let model_names = model.map(|i| i.parameters.iter().map(|v| v.name)).into_iter().flatten();
                let hint = did_you_mean(name, model_names.chain(self.names()));
                return Err(ParamError::UnknownOverride {
                    name: crate::limits::clip(name),
                    set: self.name.clone(),
                    hint,
                });
            };
            if !value.is_finite() {
                return Err(ParamError::BadOverride {
                    input: format!("{name}={value}"),
                    reason: "the value must be a finite number",
                });
            }
            keys.push(k);
        }
        for (k, (_, value)) in keys.iter().zip(overrides) {
            self.set(k, *value);
        }
        Ok(())
    }
}

/// The key of a model's parameter `index` in a parameter set: its name for the model's base
/// component (`rr`), `component.local` for an extension's (`lean.mg`, whatever the model calls it).
pub fn key(info: &ModelInfo, index: usize) -> String {
    let v = &info.parameters[index];
    if info.components.first().is_none_or(|base| *base == v.component) || v.component.is_empty() {
        v.local.to_string()
    } else {
        format!("{}.{}", v.component, v.local)
    }
}

/// Parses one `--set NAME=VALUE` argument (`k9=128`, `rf = 0.35`, `g=-9.81e0`).
pub fn parse_override(input: &str) -> Result<(String, f64), ParamError> {
    let bad = |reason| ParamError::BadOverride { input: crate::limits::clip(input), reason };
    let (name, value) = input.split_once('=').ok_or_else(|| bad("write it as NAME=VALUE"))?;
    let (name, value) = (name.trim(), value.trim());
    if name.is_empty() {
        return Err(bad("the name before `=` is empty"));
    }
    if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.') {
        return Err(bad("a parameter name has only letters, digits, `_` and `.` (as in `lean.k9`)"));
    }
    if value.is_empty() {
        return Err(bad("the value after `=` is empty"));
    }
    let value: f64 = value.parse().map_err(|_| bad("the value is not a number"))?;
    if !value.is_finite() {
        return Err(bad("the value must be a finite number"));
    }
    Ok((name.to_string(), value))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> ParameterSet {
        let mut set = ParameterSet::new("sample", "a test");
        set.set("rf", 0.35);
        set.set("rr", 0.3);
        set.set("g", 9.81);
        set
    }

    #[test]
    fn get_set_keep_order() {
        let mut set = sample();
        assert_eq!(set.get("rr"), Some(0.3));
        assert_eq!(set.get("k9"), None);
        set.set("rr", 0.4);
        set.set("k9", 128.0);
        let pairs: Vec<(&str, f64)> = set.iter().collect();
        assert_eq!(pairs, [("rf", 0.35), ("rr", 0.4), ("g", 9.81), ("k9", 128.0)]);
        assert_eq!(set.len(), 4);
        assert!(!set.is_empty() && set.contains("k9"));
    }

    #[test]
    fn to_vector_follows_the_model_order() {
        let set = sample();
        assert_eq!(set.to_vector(&["g", "rf"]), Ok(vec![9.81, 0.35]));
        assert_eq!(set.to_vector(&[]), Ok(vec![]));
    }

    #[test]
    fn to_vector_names_the_missing_parameter() {
        let err = sample().to_vector(&["rf", "k9", "c9"]).unwrap_err();
        assert_eq!(err.to_string(), "parameter set `sample` has no value for `k9`, which the model needs");
    }

    /// A model of `whipple` parameters `rr`, `g` and a `lean` extension whose `k9`, `mg` it calls
    /// `k9`, `mg_lean`.
    fn model() -> ModelInfo {
        use kane_runtime::{Physics, Roles, Var};
        static PARAMETERS: [Var; 4] = [
            Var { name: "rr", doc: "rear wheel radius", unit: "m", component: "whipple", local: "rr" },
            Var { name: "g", doc: "gravity", unit: "m/s^2", component: "whipple", local: "g" },
            Var { name: "k9", doc: "lean stiffness", unit: "N m/rad", component: "lean", local: "k9" },
            Var { name: "mg_lean", doc: "upper body mass", unit: "kg", component: "lean", local: "mg" },
        ];
        ModelInfo {
            name: "test",
            doc: "",
            coordinates: &[],
            speeds: &[],
            inputs: &[],
            parameters: &PARAMETERS,
            dependent_coordinates: &[],
            dependent_speeds: &[],
            outputs: &[],
            linear_outputs: &[],
            operation_counts: &[],
            components: &["whipple", "lean"],
            roles: Roles::NONE,
            physics: Physics::NONE,
        }
    }

    #[test]
    fn keys_name_extension_parameters_by_component() {
        let info = model();
        let keys: Vec<String> = (0..4).map(|i| key(&info, i)).collect();
        assert_eq!(keys, ["rr", "g", "lean.k9", "lean.mg"]);
    }

    #[test]
    fn model_vector_uses_the_keys() {
        let mut set = sample();
        set.set("lean.k9", 128.0);
        set.set("lean.mg", 48.8);
        assert_eq!(set.model_vector(&model()), Ok(vec![0.3, 9.81, 128.0, 48.8]));
        let err = sample().model_vector(&model()).unwrap_err();
        assert_eq!(err.to_string(), "parameter set `sample` has no value for `k9`, which the model needs");
    }

    #[test]
    fn normalize_reads_model_names_as_keys() {
        let mut set = sample();
        set.set("k9", 128.0);
        set.set("mg_lean", 48.8);
        set.set("mg", 1.0);
        set.normalize(&model());
        let pairs: Vec<(&str, f64)> = set.iter().collect();
        assert_eq!(
            pairs,
            [("rf", 0.35), ("rr", 0.3), ("g", 9.81), ("mg", 1.0), ("lean.k9", 128.0), ("lean.mg", 48.8)]
        );
    }

    #[test]
    fn merge_lets_the_later_set_win() {
        let mut a = sample();
        let mut b = ParameterSet::new("b", "");
        b.set("rr", 0.5);
        b.set("lean.k9", 1.0);
        a.merge(&b);
        assert_eq!(a.iter().collect::<Vec<_>>(), [("rf", 0.35), ("rr", 0.5), ("g", 9.81), ("lean.k9", 1.0)]);
    }

    fn check_override(input: &str, expected: Result<(&str, f64), &str>) {
        let got = parse_override(input).map_err(|e| e.to_string());
        let expected = expected.map(|(n, v)| (n.to_string(), v)).map_err(str::to_string);
        assert_eq!(got, expected, "input {input:?}");
    }

    #[test]
    fn overrides_parse() {
        check_override("k9=128", Ok(("k9", 128.0)));
        check_override(" rf = 0.35 ", Ok(("rf", 0.35)));
        check_override("g=-9.81e0", Ok(("g", -9.81)));
        check_override("k9", Err("override `k9` is not valid: write it as NAME=VALUE"));
        check_override("=1", Err("override `=1` is not valid: the name before `=` is empty"));
        check_override("k9=", Err("override `k9=` is not valid: the value after `=` is empty"));
        check_override("k9=abc", Err("override `k9=abc` is not valid: the value is not a number"));
        check_override("k9=1=2", Err("override `k9=1=2` is not valid: the value is not a number"));
        check_override(
            "k 9=1",
            Err("override `k 9=1` is not valid: a parameter name has only letters, digits, `_` and `.` (as in `lean.k9`)"),
        );
        check_override("k9=NaN", Err("override `k9=NaN` is not valid: the value must be a finite number"));
        check_override("k9=inf", Err("override `k9=inf` is not valid: the value must be a finite number"));
        check_override(
            "k9=-infinity",
            Err("override `k9=-infinity` is not valid: the value must be a finite number"),
        );
    }

    #[test]
    fn overrides_apply_and_add_model_parameters() {
        let mut set = sample();
        let overrides = [
            ("rr".to_string(), 0.33),
            ("k9".to_string(), 128.0),
            ("rr".to_string(), 0.34),
            ("mg_lean".to_string(), 50.0),
        ];
        set.apply_overrides(&overrides, Some(&model())).unwrap();
        assert_eq!(set.get("rr"), Some(0.34));
        assert_eq!(set.get("lean.k9"), Some(128.0));
        assert_eq!(set.get("lean.mg"), Some(50.0));
        assert_eq!(set.get("k9"), None);
        // Without a model, the set's own names are the known ones.
        set.apply_overrides(&[("g".to_string(), 3.71)], None).unwrap();
        assert_eq!(set.get("g"), Some(3.71));
    }

    #[test]
    fn overrides_reject_unknown_names_and_change_nothing() {
        let mut set = sample();
        let overrides = [("rr".to_string(), 0.5), ("kk9".to_string(), 1.0)];
        let err = set.apply_overrides(&overrides, Some(&model())).unwrap_err();
        assert_eq!(
            err.to_string(),
            "cannot set `kk9`: it is neither a parameter of the model nor in parameter set `sample` \
             (did you mean `k9`?)"
        );
        assert_eq!(set, sample());
        let err = set.apply_overrides(&[("rr".to_string(), f64::NAN)], None).unwrap_err();
        assert_eq!(err.to_string(), "override `rr=NaN` is not valid: the value must be a finite number");
        assert_eq!(set, sample());
    }
}
