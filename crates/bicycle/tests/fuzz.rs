//! Fuzzing, bounded in time (a few hundred cases each): the parameter-file parsers (benchmark text,
//! Moore TOML, raw measurements), the measurement and configuration parsers (Yeadon), the value parsers the command
//! line uses, and the whole analysis on random parameter perturbations. Nothing may panic; whatever
//! parses must hold only finite numbers, and whatever analysis succeeds must give finite results of
//! the model's shape. Errors must be one line.

use bicycle::modes::{eigenvalues_at, parse_range};
use bicycle::params::{parse_benchmark_text, parse_override, BicycleGeometry, ParameterSet};
use bicycle::response::parse_log_range;
use bicycle::{parse_assignments, System};
use proptest::prelude::*;

const BENCHMARK_TXT: &str = include_str!("data/bicycleparameters/BenchmarkBenchmark.txt");

const RAW: &str = include_str!("../data/bicycles/RigidMeasured.txt");

const MEASUREMENTS: &str = include_str!("../data/riders/JasonYeadonMeas.txt");
const CONFIGURATION: &str = include_str!("../data/riders/JasonBrowserYeadonCFG.txt");

/// Tokens a hostile or careless user writes where a number belongs.
const TOKENS: [&str; 24] = [
    "", " ", "0", "-0", "1", "-1", "1e308", "-1e308", "1e-320", "1e400", "nan", "NaN", "inf", "-inf", "+/-",
    "1+/-", "+/-1", "1+/-abc", "abc", "=", "#", "\u{feff}", "0x10", "１",
];

fn config() -> ProptestConfig {
    ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() }
}

/// A line-wise mutation of `text`: each chosen line replaced, cut, doubled or given a hostile value.
fn mutate(text: &str, edits: &[(usize, usize, usize, f64)]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for &(line, kind, token, x) in edits {
        if lines.is_empty() {
            break;
        }
        let i = line % lines.len();
        let token = TOKENS[token % TOKENS.len()];
        match kind % 6 {
            0 => lines[i] = token.to_string(),
            1 => {
                let name = lines[i].split('=').next().unwrap_or("").to_string();
                lines[i] = format!("{name}= {token}");
            }
            2 => {
                let name = lines[i].split('=').next().unwrap_or("").to_string();
                lines[i] = format!("{name}= {x:e}");
            }
            3 => {
                let copy = lines[i].clone();
                lines.insert(i, copy);
            }
            4 => {
                lines.remove(i);
            }
            _ => {
                let cut = lines[i].char_indices().nth(x.abs() as usize % 8).map_or(0, |(k, _)| k);
                lines[i].truncate(cut);
            }
        }
    }
    lines.join("\n")
}

/// An error message is one line of reasonable length.
fn one_line(message: &str) {
    assert!(!message.contains('\n'), "one line: {message}");
    assert!(message.len() < 1000, "bounded: {message}");
}

fn edits() -> impl Strategy<Value = Vec<(usize, usize, usize, f64)>> {
    prop::collection::vec((0usize..64, 0usize..6, 0usize..TOKENS.len(), -1e6f64..1e6), 1..4)
}

/// The Whipple analysis of a set: a parameter vector and eigenvalues at two speeds, all finite and
/// four of them, or one error line.
fn analyse(set: ParameterSet) {
    match System::from_set("whipple", set, &[]) {
        Ok(system) => {
            assert!(system.p().iter().all(|x| x.is_finite()));
            for v in [0.5, 5.0] {
                match eigenvalues_at(&system, v) {
                    Ok(values) => {
                        assert_eq!(values.len(), 4);
                        assert!(values.iter().all(|z| z.re.is_finite() && z.im.is_finite()), "{values:?}");
                    }
                    Err(e) => one_line(&e.to_string()),
                }
            }
        }
        Err(e) => one_line(&e.to_string()),
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn benchmark_text_parser(text in "[ -~\n\t]{0,200}", edits in edits()) {
        for input in [text, mutate(BENCHMARK_TXT, &edits)] {
            match parse_benchmark_text(&input, "fuzz.txt") {
                Ok(_) => {
                    let set = ParameterSet::from_benchmark_text(&input, "fuzz.txt").unwrap();
                    prop_assert!(set.iter().all(|(_, v)| v.is_finite()));
                    analyse(set);
                }
                Err(e) => one_line(&e.to_string()),
            }
        }
    }

    #[test]
    fn moore_toml_parser(text in "[ -~\n]{0,200}", edits in edits()) {
        let benchmark = ParameterSet::load("benchmark").unwrap().to_toml();
        for input in [text, mutate(&benchmark, &edits)] {
            match ParameterSet::from_toml(&input, "fuzz.toml") {
                Ok(set) => {
                    prop_assert!(set.iter().all(|(_, v)| v.is_finite()));
                    analyse(set);
                }
                Err(e) => one_line(&e.to_string()),
            }
        }
    }

    #[test]
    fn raw_measurement_parser(text in "[ -~\n]{0,200}", edits in edits()) {
        for input in [text, mutate(RAW, &edits)] {
            match BicycleGeometry::from_measured_text(&input, "fuzz.txt", "fuzz", "fuzz") {
                Ok(bicycle) => {
                    let set = bicycle.moore_set();
                    prop_assert!(set.iter().all(|(_, v)| v.is_finite()));
                    prop_assert!(set.std_devs().all(|(_, s)| s.is_finite() && s >= 0.0));
                    analyse(set);
                }
                Err(e) => one_line(&e.to_string()),
            }
        }
    }

    #[test]
    fn yeadon_parsers(text in "[ -~\n]{0,200}", edits in edits()) {
        for input in [text.clone(), mutate(MEASUREMENTS, &edits)] {
            if let Err(e) = yeadon::Measurements::parse(&input, "fuzz.txt") {
                one_line(&e.to_string());
            }
        }
        for input in [text, mutate(CONFIGURATION, &edits)] {
            if let Err(e) = yeadon::Configuration::parse(&input, "fuzz.txt") {
                one_line(&e.to_string());
            }
        }
    }

    #[test]
    fn command_line_value_parsers(text in "[ -~]{0,40}", token in 0usize..TOKENS.len(), a in any::<f64>(), n in any::<u64>()) {
        let inputs = [
            text.clone(),
            format!("{a}:{}:{n}", TOKENS[token]),
            format!("{}:{a}:{n}", TOKENS[token]),
            format!("{a}:{a}:{}", n % 1000),
            format!("k9={}", TOKENS[token]),
            format!("{text}={a}"),
            format!("u4={a},q7={}", TOKENS[token]),
        ];
        for input in &inputs {
            if let Ok(values) = parse_range(input) {
                prop_assert!(values.len() <= bicycle::limits::MAX_POINTS);
                prop_assert!(values.iter().all(|x| x.is_finite()));
            }
            if let Ok(values) = parse_log_range(input) {
                prop_assert!(values.len() <= bicycle::limits::MAX_POINTS);
                prop_assert!(values.iter().all(|x| x.is_finite() && *x > 0.0));
            }
            match parse_override(input) {
                Ok((_, value)) => prop_assert!(value.is_finite()),
                Err(e) => one_line(&e.to_string()),
            }
            match parse_assignments(input) {
                Ok(pairs) => prop_assert!(pairs.iter().all(|(_, v)| v.is_finite())),
                Err(e) => one_line(&e.to_string()),
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    /// Random perturbations of every catalogue model's parameters: each analysis is finite, of the
    /// model's shape, or one error line.
    #[test]
    fn perturbed_parameters(model in 0usize..6, changes in prop::collection::vec((0usize..200, 0usize..9), 1..4), v in -20.0f64..20.0) {
        let (name, params) = [
            ("whipple", "benchmark"),
            ("lean", "browser-jason-lean"),
            ("gyro", "gyrobike"),
            ("lateral", "benchmark+lateral-1m"),
            ("flexible_rider", "delorenzo"),
            ("arms", "rigid+jason"),
        ][model];
        let base = System::new(name, params, &[]).unwrap();
        let factors = [-1.0, 0.0, 1e-9, 0.5, 1.0001, 2.0, 1e3, 1e9, 1e300];
        let overrides: Vec<(String, f64)> = changes
            .iter()
            .map(|&(i, f)| {
                let i = i % base.p().len();
                (base.info().parameters[i].name.to_string(), base.p()[i] * factors[f])
            })
            .collect();
        let n = bicycle::linear::reduced_variables(&base).0.len();
        match System::new(name, params, &overrides) {
            Ok(system) => match bicycle::linear::linearize_reduced(&system, v) {
                Ok(lin) => {
                    prop_assert_eq!(lin.a.nrows(), n);
                    prop_assert!(lin.a.iter().chain(lin.b.iter()).all(|x| x.is_finite()));
                    match kane_runtime::eigenvalues(&lin.a) {
                        Ok(values) => {
                            prop_assert_eq!(values.len(), n);
                            prop_assert!(values.iter().all(|z| z.re.is_finite() && z.im.is_finite()));
                        }
                        Err(e) => one_line(&e.to_string()),
                    }
                }
                Err(e) => one_line(&e.to_string()),
            },
            Err(e) => one_line(&e.to_string()),
        }
    }
}
