//! Measured bicycles on the command line: raw measurement files and built-in bicycles in every
//! command, their uncertainties in `params`, riders seated on them, and bad measurements as one
//! sentence.

use serde_json::Value;
use std::process::Command;

fn bicycle(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_bicycle")).args(args).output().expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// A file of the bicycle crate's data (`bicycles/FisherMeasured.txt`).
fn data(name: &str) -> String {
    format!("{}/../bicycle/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn eig_takes_a_raw_measurement_file_with_a_rider() {
    // The "done when": Fisher from its raw file alone, with Chris seated on it.
    let params = format!("{}+chris", data("bicycles/FisherMeasured.txt"));
    let (code, out, err) = bicycle(&["eig", "--params", &params, "--speeds", "0:10:11", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["speeds"].as_array().unwrap().len(), 11);
    // Fisher has no seating measurements: the rider sits on the default ones, and says so.
    assert!(err.contains("`Fisher` has no seating measurements"), "{err}");
    // The same bicycle built in.
    let (code, builtin, _) =
        bicycle(&["eig", "--params", "fisher+chris", "--speeds", "0:10:11", "--format", "json"]);
    assert_eq!(code, 0);
    let w: Value = serde_json::from_str(&builtin).unwrap();
    assert_eq!(v["eigenvalues"], w["eigenvalues"]);
}

#[test]
fn params_shows_the_uncertainties() {
    let (code, out, _) = bicycle(&["params", "browser"]);
    assert_eq!(code, 0);
    // BicycleParameters 1.5.2: rR = 0.340958858855+/-0.000122426879301 (BrowserBenchmark.txt).
    let rr = out.lines().find(|l| l.starts_with("rr ")).unwrap();
    assert!(rr.contains(" +- 0.000122426879"), "{rr}");
    let (_, json, _) = bicycle(&["params", "browser", "--format", "json"]);
    let v: Value = serde_json::from_str(&json).unwrap();
    assert!(v["parameters"]["rr"].is_number() && v["std"]["rr"].as_f64().unwrap() > 1e-4, "{v}");
    let (_, csv, _) = bicycle(&["params", "browser", "--format", "csv"]);
    assert_eq!(csv.lines().next(), Some("name,value,value_std"));
    // A set without uncertainties has no `std`.
    let (_, json, _) = bicycle(&["params", "benchmark", "--format", "json"]);
    assert!(serde_json::from_str::<Value>(&json).unwrap().get("std").is_none());
}

#[test]
fn params_benchmark_form_is_what_bicycleparameters_computes() {
    let (code, out, err) = bicycle(&["params", "rigid", "--benchmark", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    // The Rigid's fork S and handlebar G, measured apart (RigidBenchmark.txt: mS = 2.05+/-0.01).
    assert_eq!(v["parameters"]["mS"], 2.05);
    assert_eq!(v["std"]["mS"], 0.01);
    assert!((v["parameters"]["lam"].as_f64().unwrap() - 0.317489078499).abs() < 1e-11);
}

#[test]
fn a_rider_seats_on_a_bicycle_file() {
    let (code, out, err) = bicycle(&[
        "rider",
        "jason",
        "--seat-on",
        &data("bicycles/CrescendoMeasured.txt"),
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert!((v["rider"]["mB"].as_f64().unwrap() - 83.5).abs() < 1e-12, "{}", v["rider"]);
    let elbow = -v["configuration"]["A1A2extension"].as_f64().unwrap();
    assert!(
        (elbow - std::f64::consts::PI / 9.0).abs() < 1e-9,
        "the default hunch bends the elbow 20 degrees: {elbow}"
    );
}

#[test]
fn bad_measurements_are_one_sentence() {
    let dir = std::env::temp_dir().join(format!("bicycle-measured-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(data("bicycles/BrowserMeasured.txt")).unwrap();
    let file = dir.join("BadMeasured.txt");
    std::fs::write(&file, text.replace("TtB2 = 2.37671750273", "TtB2 = -2.37671750273")).unwrap();
    let (code, out, err) = bicycle(&["eig", "--params", file.to_str().unwrap(), "--speeds", "0:1:2"]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("BadMeasured.txt line 43: `TtB2 = -2.37671750273` is not physical: a pendulum's period"),
        "{err}"
    );
    // The flexible rider's bodies are not Yeadon's: the refusal says why.
    let (code, _, err) =
        bicycle(&["eig", "--model", "flexible_rider", "--params", "rigid+jason", "--speeds", "1:2:2"]);
    assert_eq!(code, 2);
    assert!(err.contains("do not map onto Yeadon's segments"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
