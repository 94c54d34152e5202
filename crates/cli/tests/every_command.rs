//! Every command on every catalogue model with every shipped parameter set that fits it (built-in
//! sets, and built-in bicycles with a built-in rider seated on them): the output parses, holds no
//! non-finite number (JSON `null` only where the contract says "none"), and has the documented shape
//! (the report types of `bicycle::commands`, rendered as README.md describes): as many eigenvalues as
//! reduced states at every speed, square `A`, every coordinate and speed in `eval`.

use bicycle::params::BUILTIN_NAMES;
use bicycle::System;
use serde_json::Value;
use std::process::Command;

fn run(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_bicycle")).args(args).output().expect("the binary runs");
    let (out, err) = (String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap());
    assert!(err.is_empty() || err.starts_with("warning: "), "bicycle {args:?}: {err}");
    assert!(!out.is_empty(), "bicycle {args:?} printed nothing; stderr: {err}");
    for bad in ["NaN", "nan", "inf"] {
        let words = out.split(|c: char| !c.is_ascii_alphanumeric());
        assert!(!words.clone().any(|w| w == bad || w == "-inf"), "bicycle {args:?} printed `{bad}`:\n{out}");
    }
    out
}

fn json(args: &[&str]) -> Value {
    let mut all = args.to_vec();
    all.extend(["--format", "json"]);
    let out = run(&all);
    let v: Value =
        serde_json::from_str(&out).unwrap_or_else(|e| panic!("bicycle {args:?}: not JSON ({e}):\n{out}"));
    v
}

/// Every number in `v` (JSON has no NaN or infinity, so this checks that none became `null` except
/// at the paths `nulls_allowed` names).
fn check_no_null(v: &Value, path: &str, nulls_allowed: &[&str]) {
    match v {
        Value::Null => assert!(nulls_allowed.contains(&path), "`null` at {path}"),
        Value::Array(items) => {
            items.iter().for_each(|x| check_no_null(x, &format!("{path}[]"), nulls_allowed))
        }
        Value::Object(map) => {
            map.iter().for_each(|(k, x)| check_no_null(x, &format!("{path}.{k}"), nulls_allowed))
        }
        _ => {}
    }
}

fn len(v: &Value) -> usize {
    v.as_array().unwrap_or_else(|| panic!("an array: {v}")).len()
}

/// A CSV table: a header and rows of the same number of fields.
fn check_csv(args: &[&str]) {
    let mut all = args.to_vec();
    all.extend(["--format", "csv"]);
    let out = run(&all);
    let fields = |line: &str| line.split(',').count();
    let mut lines = out.lines();
    let header = fields(lines.next().expect("a header"));
    for line in lines {
        assert_eq!(fields(line), header, "bicycle {args:?}: ragged CSV row {line}");
    }
}

/// Every built-in bicycle with a rider and every built-in rider on a bicycle (bicycle `i` with rider
/// `i`, the riders taken round again), and every pair with a configuration file.
fn seated_sets() -> Vec<String> {
    let (riders, bicycles) = (bicycle::rider::BUILTIN_RIDERS, bicycle::rider::BUILTIN_BICYCLES);
    let mut sets: Vec<String> =
        bicycles.iter().zip(riders.iter().cycle()).map(|(b, r)| format!("{b}+{r}")).collect();
    for rider in riders {
        for bicycle in bicycle::rider::Rider::configured_bicycles(rider) {
            let set = format!("{bicycle}+{rider}");
            if !sets.contains(&set) {
                sets.push(set);
            }
        }
    }
    sets
}

/// The (model, parameter set) pairs to run: each catalogue model with each shipped set it accepts
/// (every built-in set and bicycle, and the seated sets of [`seated_sets`]).
fn pairs() -> Vec<(String, String)> {
    let models = json(&["models"]);
    let mut sets: Vec<String> = BUILTIN_NAMES.iter().map(|s| s.to_string()).collect();
    sets.extend(bicycle::rider::BUILTIN_BICYCLES.iter().map(|b| b.to_string()));
    sets.extend(seated_sets());
    // Two built-in sets joined, for a model that no one set fits (`gyro+lean`).
    let joined: Vec<String> = BUILTIN_NAMES
        .iter()
        .flat_map(|a| BUILTIN_NAMES.iter().filter(move |b| *b != a).map(move |b| format!("{a}+{b}")))
        .collect();
    let mut pairs = Vec::new();
    for model in models["models"].as_array().unwrap() {
        let name = model["name"].as_str().unwrap();
        let fits = |set: &&String| System::new(name, set, &[]).is_ok();
        let mut found: Vec<&String> = sets.iter().filter(fits).collect();
        if found.is_empty() {
            found.extend(joined.iter().filter(fits).take(1));
        }
        // A model on tyres: its default, a bicycle's set with a built-in tyre.
        let chapter = bicycle::system::chapter_set(bicycle::system::lookup(name).unwrap().info().components);
        if found.is_empty() && fits(&&chapter) {
            found.push(sets.iter().find(|s| **s == chapter).unwrap_or(&chapter));
        }
        pairs.extend(found.into_iter().map(|set| (name.to_string(), set.clone())));
    }
    pairs
}

#[test]
fn every_command_on_every_model_and_set() {
    let pairs = pairs();
    let models: Vec<&str> = pairs.iter().map(|(m, _)| m.as_str()).collect();
    for model in bicycle::models::catalogue() {
        assert!(models.contains(&model.info().name), "no shipped set fits {}", model.info().name);
    }
    for (model, set) in &pairs {
        let common = ["--model", model.as_str(), "--params", set.as_str()];
        fn with<'a>(args: &[&'a str], common: &[&'a str]) -> Vec<&'a str> {
            [args, common].concat()
        }
        let system = System::new(model, set, &[]).unwrap();
        let info = system.info();

        let eval = json(&with(&["eval"], &common));
        check_no_null(&eval, "eval", &[]);
        assert_eq!(eval["q"].as_object().unwrap().len(), info.nq(), "{model} {set}");
        assert_eq!(eval["u"].as_object().unwrap().len(), info.nu(), "{model} {set}");
        assert_eq!(eval["udot"].as_object().unwrap().len(), info.nu(), "{model} {set}");

        let lin = json(&with(&["linearize", "--speed", "4"], &common));
        check_no_null(&lin, "linearize", &[]);
        let n = len(&lin["states"]);
        assert_eq!(n, bicycle::linear::reduced_variables(&system).0.len(), "{model} {set}");
        assert_eq!(len(&lin["A"]), n);
        assert!(lin["A"].as_array().unwrap().iter().all(|row| len(row) == n));
        assert!(lin["B"].as_array().unwrap().iter().all(|row| len(row) == len(&lin["inputs"])));
        if n == 4 {
            let canonical = json(&with(&["linearize", "--canonical"], &common));
            check_no_null(&canonical, "canonical", &[]);
        }

        let eig = json(&with(&["eig", "--speeds", "0:8:5"], &common));
        check_no_null(&eig, "eig", &[]);
        assert_eq!(len(&eig["speeds"]), 5);
        assert_eq!(len(&eig["modes"]), n, "{model} {set}");
        assert!(eig["eigenvalues"].as_array().unwrap().iter().all(|e| len(e) == n), "{model} {set}");
        check_csv(&with(&["eig", "--speeds", "0:8:5"], &common));
        run(&with(&["eig", "--speeds", "0:8:5"], &common));

        let first = info.parameters.iter().position(|v| v.name == "rf").unwrap_or(0);
        let (name, x) = (info.parameters[first].name, system.p()[first]);
        let vary = format!("{name}={}:{}:3", x, x * 1.1);
        let sweep = json(&with(&["sweep", "--speed", "4", "--vary", &vary], &common));
        check_no_null(&sweep, "sweep", &[]);
        assert_eq!(len(&sweep["values"]), 3);
        assert!(sweep["eigenvalues"].as_array().unwrap().iter().all(|e| len(e) == n));

        let critical = json(&with(&["critical-speeds"], &common));
        let speeds = ["weave", "capsize", "bifurcation"];
        let nulls: Vec<String> =
            speeds.iter().flat_map(|s| [format!("critical.{s}"), format!("critical.std.{s}")]).collect();
        check_no_null(&critical, "critical", &nulls.iter().map(String::as_str).collect::<Vec<_>>());
        // A speed has a deviation exactly where it exists (the set's uncertainties: a measured bicycle's).
        if let Some(std) = critical.get("std") {
            for s in speeds {
                assert_eq!(critical[s].is_null(), std[s].is_null(), "{common:?}: {s} and its std");
            }
        }

        // Every eigenvalue's sensitivities at a speed: each free parameter once, ranked.
        let sensitivity = json(&with(&["sensitivity", "--speed", "4"], &common));
        check_no_null(&sensitivity, "sensitivity", &["sensitivity.parameters[].elasticity[]"]);
        assert!(len(&sensitivity["quantities"]) >= n / 2, "{model} {set}");
        assert!(len(&sensitivity["parameters"]) <= info.np(), "{model} {set}");

        let input = lin["inputs"][0].as_str().unwrap().to_string();
        for kind in ["impulse", "step"] {
            let args = with(
                &["response", kind, "--speed", "6", "--input", &input, "--t-end", "1", "--outputs", "11"],
                &common,
            );
            let r = json(&args);
            check_no_null(&r, kind, &[]);
            check_csv(&args);
        }
        let args = with(
            &["response", "frequency", "--speed", "6", "--input", &input, "--frequencies", "0.1:10:5"],
            &common,
        );
        check_no_null(&json(&args), "frequency", &[]);
        check_csv(&args);

        let args = with(&["simulate", "--speed", "5", "--t-end", "0.2", "--outputs", "3"], &common);
        let sim = json(&args);
        check_no_null(&sim, "simulate", &["simulate.fell"]);
        check_csv(&args);

        // The rider in the loop: gains or the reason there are none, never a non-finite number.
        let control = json(&with(&["control", "--speed", "5"], &common));
        let point = &control["points"][0];
        if point["failure"].is_null() {
            check_no_null(
                &control,
                "control",
                &["control.points[].failure", "control.points[].crossovers.PhiDot"],
            );
            assert_eq!(point["gains"].as_object().unwrap().len(), 5, "{model} {set}");
            let lane = json(&with(&["control", "lane-change", "--speed", "5"], &common));
            check_no_null(&lane, "lane-change", &[]);
            assert_eq!(len(&lane["time"]), len(&lane["front"]));
        } else {
            assert!(point["gains"].is_null() && point["hqm_peak"].is_null(), "{model} {set}: {point}");
        }

        if BUILTIN_NAMES.contains(&set.as_str()) {
            let params = json(&["params", set, "--model", model]);
            check_no_null(&params, "params", &[]);
        }
    }
}

#[test]
fn the_commands_without_a_model() {
    check_no_null(&json(&["models"]), "models", &[]);
    for rider in bicycle::rider::BUILTIN_RIDERS {
        check_no_null(&json(&["rider", rider]), "rider", &[]);
    }
    for set in seated_sets() {
        let (bicycle, rider) = set.split_once('+').unwrap();
        // A rider that cannot reach a bicycle's grips is refused (and so is the set).
        if System::new("whipple", &set, &[]).is_ok() {
            check_no_null(&json(&["rider", rider, "--seat-on", bicycle]), "seated", &[]);
        }
    }
    for set in BUILTIN_NAMES {
        check_no_null(&json(&["params", set]), "params", &[]);
    }
}
