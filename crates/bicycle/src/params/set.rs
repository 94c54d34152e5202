//! [`ParameterSet`]: named numbers in Moore form, and the `--set NAME=VALUE` overrides applied to them.

use kane_runtime::ModelInfo;

use super::error::{did_you_mean, ParamError};

/// An ordered list of `(name, value)` pairs in Moore (2012) form, SI units, with the set's name and
/// where its numbers come from.
///
/// Names are unique; the order is the order of insertion (for converted sets, Moore's canonical order;
/// for files, the file's order), so printing a set is deterministic.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterSet {
    /// Short name (`benchmark`, or a file's stem).
    pub name: String,
    /// Where the numbers come from: paper, repository@commit:path, or the file read.
    pub source: String,
    values: Vec<(String, f64)>,
}

impl ParameterSet {
    /// An empty set.
    pub fn new(name: impl Into<String>, source: impl Into<String>) -> Self {
        ParameterSet { name: name.into(), source: source.into(), values: Vec::new() }
    }

    /// The value of `name`, if the set has it.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.values.iter().find(|(n, _)| n == name).map(|&(_, v)| v)
    }

    /// Sets `name` to `value`: replaced in place if present, appended otherwise.
    pub fn set(&mut self, name: &str, value: f64) {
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

    /// The values of `names`, in that order: a model's parameter vector. Parameters of the set that
    /// the model does not use are ignored; one the model needs and the set lacks is an error naming it.
    pub fn to_vector(&self, names: &[&str]) -> Result<Vec<f64>, ParamError> {
        names
            .iter()
            .map(|&name| {
                self.get(name)
                    .ok_or_else(|| ParamError::Missing { set: self.name.clone(), name: name.to_string() })
            })
            .collect()
    }

    /// [`to_vector`](Self::to_vector) in the order of `info.parameters`.
    pub fn model_vector(&self, info: &ModelInfo) -> Result<Vec<f64>, ParamError> {
        let names: Vec<&str> = info.parameters.iter().map(|v| v.name).collect();
        self.to_vector(&names)
    }

    /// Applies `NAME=VALUE` overrides in order (a later one wins).
    ///
    /// A name is known if it is in `allowed` (the model's parameters, which may add one the set lacks,
    /// like `k9`) or already in the set (so a set can be edited without a model: pass `&[]`). An unknown
    /// name or a non-finite value is an error, and then nothing is changed.
    pub fn apply_overrides(
        &mut self,
        overrides: &[(String, f64)],
        allowed: &[&str],
    ) -> Result<(), ParamError> {
        for (name, value) in overrides {
            if !allowed.contains(&name.as_str()) && !self.contains(name) {
                let hint = did_you_mean(name, allowed.iter().copied().chain(self.names()));
                return Err(ParamError::UnknownOverride { name: name.clone(), set: self.name.clone(), hint });
            }
            if !value.is_finite() {
                return Err(ParamError::BadOverride {
                    input: format!("{name}={value}"),
                    reason: "the value must be a finite number",
                });
            }
        }
        for (name, value) in overrides {
            self.set(name, *value);
        }
        Ok(())
    }
}

/// Parses one `--set NAME=VALUE` argument (`k9=128`, `rf = 0.35`, `g=-9.81e0`).
pub fn parse_override(input: &str) -> Result<(String, f64), ParamError> {
    let bad = |reason| ParamError::BadOverride { input: input.to_string(), reason };
    let (name, value) = input.split_once('=').ok_or_else(|| bad("write it as NAME=VALUE"))?;
    let (name, value) = (name.trim(), value.trim());
    if name.is_empty() {
        return Err(bad("the name before `=` is empty"));
    }
    if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(bad("a parameter name has only letters, digits and `_`"));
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

    #[test]
    fn model_vector_uses_model_info() {
        use kane_runtime::Var;
        static PARAMETERS: [Var; 2] =
            [Var { name: "rr", doc: "rear wheel radius [m]" }, Var { name: "g", doc: "gravity [m/s^2]" }];
        let info = ModelInfo {
            name: "test",
            doc: "",
            coordinates: &[],
            speeds: &[],
            inputs: &[],
            parameters: &PARAMETERS,
            dependent_coordinates: &[],
            dependent_speeds: &[],
            outputs: &[],
            operation_counts: &[],
        };
        assert_eq!(sample().model_vector(&info), Ok(vec![0.3, 9.81]));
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
            Err("override `k 9=1` is not valid: a parameter name has only letters, digits and `_`"),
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
        let overrides = [("rr".to_string(), 0.33), ("k9".to_string(), 128.0), ("rr".to_string(), 0.34)];
        set.apply_overrides(&overrides, &["rf", "rr", "g", "k9", "c9"]).unwrap();
        assert_eq!(set.get("rr"), Some(0.34));
        assert_eq!(set.get("k9"), Some(128.0));
        assert_eq!(set.get("c9"), None);
        // Without a model, the set's own names are the known ones.
        set.apply_overrides(&[("g".to_string(), 3.71)], &[]).unwrap();
        assert_eq!(set.get("g"), Some(3.71));
    }

    #[test]
    fn overrides_reject_unknown_names_and_change_nothing() {
        let mut set = sample();
        let overrides = [("rr".to_string(), 0.5), ("kk9".to_string(), 1.0)];
        let err = set.apply_overrides(&overrides, &["rf", "rr", "g", "k9"]).unwrap_err();
        assert_eq!(
            err.to_string(),
            "cannot set `kk9`: it is neither a parameter of the model nor in parameter set `sample` \
             (did you mean `k9`?)"
        );
        assert_eq!(set, sample());
        let err = set.apply_overrides(&[("rr".to_string(), f64::NAN)], &[]).unwrap_err();
        assert_eq!(err.to_string(), "override `rr=NaN` is not valid: the value must be a finite number");
        assert_eq!(set, sample());
    }
}
