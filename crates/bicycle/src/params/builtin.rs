//! The parameter sets that ship with the library: TOML files in `crates/bicycle/data/params/`, each
//! saying where its numbers come from. A set may start from another (`base`), and parts combine
//! with `+` (`browser-jason-lean+gyrobike-flywheel`).

use super::error::ParamError;
use super::moore_toml::{parse_moore_toml, TomlContext};
use super::set::{key, ParameterSet};
use super::spec::ParamSpec;
use kane_runtime::{Derivation, ModelInfo};
use std::sync::LazyLock;

/// The built-in sets: name and TOML text. Each component names the ones it is analysed with
/// (`crate::components`).
const BUILTINS: [(&str, &str); 11] = [
    ("benchmark", include_str!("../../data/params/benchmark.toml")),
    ("rigid-jason", include_str!("../../data/params/rigid-jason.toml")),
    ("gyrobike", include_str!("../../data/params/gyrobike.toml")),
    ("gyrobike-child", include_str!("../../data/params/gyrobike-child.toml")),
    ("browser-jason-lean", include_str!("../../data/params/browser-jason-lean.toml")),
    ("gyrobike-frame", include_str!("../../data/params/gyrobike-frame.toml")),
    ("gyrobike-flywheel", include_str!("../../data/params/gyrobike-flywheel.toml")),
    ("lateral-1m", include_str!("../../data/params/lateral-1m.toml")),
    ("delorenzo", include_str!("../../data/params/delorenzo.toml")),
    ("delorenzo-2007", include_str!("../../data/params/delorenzo-2007.toml")),
    (
        "kickplate-balanceassistv1-gabriele",
        include_str!("../../data/params/kickplate-balanceassistv1-gabriele.toml"),
    ),
];

/// Names of the built-in sets, as `--params` takes them.
pub const BUILTIN_NAMES: [&str; BUILTINS.len()] = {
    let mut names = [""; BUILTINS.len()];
    let mut i = 0;
    while i < BUILTINS.len() {
        names[i] = BUILTINS[i].0;
        i += 1;
    }
    names
};

/// Every key a set may hold: the parameters of every catalogue model (`rr`, `lean.k9`, see
/// [`key`]), and the keys a derived parameter may be given under instead (the lateral-force point
/// in the benchmark frame, `lateral.xcl`, `lateral.zcl`, see [`benchmark_point_keys`]).
pub fn known_keys() -> &'static [String] {
    static KEYS: LazyLock<Vec<String>> = LazyLock::new(|| {
        let mut keys: Vec<String> = Vec::new();
        for info in crate::models::catalogue().iter().map(|m| m.info()) {
            let derived = info.physics.derived.iter().filter_map(|d| point_keys(info, d.parameter));
            for k in (0..info.np()).map(|i| key(info, i)).chain(derived.flat_map(|(x, z, _)| [x, z])) {
                if !keys.contains(&k) {
                    keys.push(k);
                }
            }
        }
        keys
    });
    &KEYS
}

/// The set keys of the benchmark-frame point parameter `i` of `info` may be given as, and the
/// rear-frame axis it is the coordinate along, if it is such a parameter.
pub fn point_keys(info: &ModelInfo, i: usize) -> Option<(String, String, usize)> {
    let Some(Derivation::BenchmarkPoint { x, z, axis }) = info.physics.derivation(i) else { return None };
    let k = key(info, i);
    let prefix = k.rsplit_once('.').map_or(String::new(), |(c, _)| format!("{c}."));
    Some((format!("{prefix}{x}"), format!("{prefix}{z}"), axis))
}

/// The catalogue's parameter keys that a benchmark-frame point `(x, z)` (BicycleParameters' names,
/// `xcl`, `zcl`) gives, with the rear-frame axis of each: (`lateral.d4`, 1), (`lateral.d5`, 3).
pub fn benchmark_point_keys(x: &str, z: &str) -> Vec<(String, usize)> {
    let mut keys: Vec<(String, usize)> = Vec::new();
    for info in crate::models::catalogue().iter().map(|m| m.info()) {
        for i in 0..info.np() {
            let Some(Derivation::BenchmarkPoint { x: px, z: pz, axis }) = info.physics.derivation(i) else {
                continue;
            };
            let k = key(info, i);
            if px == x && pz == z && !keys.iter().any(|(have, _)| *have == k) {
                keys.push((k, axis));
            }
        }
    }
    keys
}

/// The built-in set called `name`, if there is one: a set of `data/params/`, or a built-in tyre
/// on both wheels or on one (`rear:schwalbe-500kpa`) for the `tyres` component
/// (`ParameterSet::of_tyre_on`).
pub fn builtin(name: &str) -> Option<ParameterSet> {
    let Some(&(_, text)) = BUILTINS.iter().find(|b| b.0 == name) else {
        let (wheel, tyre) = crate::tyre::wheel_part(name).map_or((None, name), |(w, t)| (Some(w), t));
        return crate::tyre::Tyre::builtin(tyre).ok().map(|t| ParameterSet::of_tyre_on(wheel, t));
    };
    let base = |base: &str| builtin_or_combination(base);
    let context = TomlContext { base: &base, keys: known_keys() };
    let file = format!("crates/bicycle/data/params/{name}.toml");
    Some(parse_moore_toml(text, &file, &context).unwrap_or_else(|e| panic!("built-in set {e}")))
}

/// A built-in set, or built-in parts joined by `+` (later parts win where they overlap): what a
/// built-in set's `base` may name.
fn builtin_or_combination(name: &str) -> Result<ParameterSet, ParamError> {
    let spec = ParamSpec::parse(name);
    let parts = match &spec {
        ParamSpec::Combination { parts, .. } => parts.iter().collect(),
        one => vec![one],
    };
    let sets: Vec<ParameterSet> = parts
        .iter()
        .map(|part| match part {
            ParamSpec::Builtin(name) => builtin(name).ok_or_else(|| not_found(name)),
            other => Err(not_found(&other.name())),
        })
        .collect::<Result<_, _>>()?;
    Ok(ParameterSet::combine(&spec.name(), &sets))
}

/// The error for a set that is neither built in nor a file, listing the built-in sets.
pub(super) fn not_found(name: &str) -> ParamError {
    let builtins = format!(
        "{}; the built-in tyres: {}",
        BUILTIN_NAMES.join(", "),
        crate::tyre::BUILTIN_TYRES.join(", ")
    );
    ParamError::NotFound { name: crate::limits::clip(name), builtins }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_exists_and_says_where_it_comes_from() {
        for name in BUILTIN_NAMES {
            let set = builtin(name).unwrap();
            assert_eq!(set.name, name);
            let cited = set.source.contains('@') || set.source.contains("records no commit");
            assert!(cited, "{name} names a repository and commit, or says none is recorded");
            assert!(set.iter().all(|(_, v)| v.is_finite()));
        }
        assert_eq!(builtin("Benchmark"), None);
    }

    #[test]
    fn benchmark_lam_is_exactly_pi_over_ten() {
        let text = include_str!("../../data/params/benchmark.toml");
        assert!(text.contains(&format!("lam = {:?}\n", std::f64::consts::PI / 10.0)));
    }

    #[test]
    fn rigid_jason_has_the_lateral_force_point() {
        // moore2012_parameter_sets.json, lateral_force_points.recomputed_RigidJason_moore.
        let set = builtin("rigid-jason").unwrap();
        assert!((set.get("lateral.d4").unwrap() - 0.37909067323015344).abs() < 1e-14);
        assert!((set.get("lateral.d5").unwrap() + 0.5179895845940161).abs() < 1e-14);
    }

    #[test]
    fn derived_sets_are_their_base_with_changes() {
        let (gyro, child) = (builtin("gyrobike").unwrap(), builtin("gyrobike-child").unwrap());
        assert_eq!(child.get("mc"), Some(21.99906888));
        assert_eq!(child.get("gyro.ig22"), gyro.get("gyro.ig22"));
        assert_eq!(child.get("rr"), gyro.get("rr"));
        let parts = builtin_or_combination("gyrobike-frame+gyrobike-flywheel").unwrap();
        assert_eq!(parts.iter().collect::<Vec<_>>(), gyro.iter().collect::<Vec<_>>());
    }
}
