//! Issue 26 on the command line: results with their uncertainties, Monte Carlo, `sensitivity` and
//! `study`.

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

fn json(args: &[&str]) -> Value {
    let mut all = args.to_vec();
    all.extend(["--format", "json"]);
    let (code, out, err) = bicycle(&all);
    assert_eq!(code, 0, "bicycle {args:?}: {err}");
    serde_json::from_str(&out).unwrap()
}

/// BicycleParameters' Rigid benchmark file, with its `+/-` values.
fn rigid_txt() -> String {
    format!("{}/../bicycle/tests/data/bicycleparameters/RigidBenchmark.txt", env!("CARGO_MANIFEST_DIR"))
}

/// The "done when": `critical-speeds --params Rigid.txt` prints each speed with its
/// uncertainty; JSON keeps the nominal fields and adds `std`; Monte Carlo on request, the same
/// numbers for the same seed.
#[test]
fn critical_speeds_of_a_file_with_uncertainties() {
    let (code, out, err) = bicycle(&["critical-speeds", "--params", &rigid_txt()]);
    assert_eq!(code, 0, "{err}");
    for speed in ["bifurcation", "weave", "capsize"] {
        let line = out.lines().find(|l| l.starts_with(speed)).unwrap();
        assert!(line.contains(" +- "), "{line}");
    }
    let v = json(&["critical-speeds", "--params", &rigid_txt(), "--samples", "400", "--seed", "2"]);
    let (weave, std) = (v["weave"].as_f64().unwrap(), v["std"]["weave"].as_f64().unwrap());
    assert!((5.0..5.02).contains(&weave) && (0.02..0.06).contains(&std), "{weave} +- {std}");
    let mc = &v["monte_carlo"];
    assert_eq!(mc["samples"], 400);
    assert!((mc["mean"]["weave"].as_f64().unwrap() - weave).abs() < 4.0 * std / 20.0);
    assert_eq!(v, json(&["critical-speeds", "--params", &rigid_txt(), "--samples", "400", "--seed", "2"]));
    // An exact set has nothing to sample: one sentence, exit status 2.
    let (code, _, err) = bicycle(&["critical-speeds", "--samples", "10"]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: parameter set `benchmark` carries no uncertainties"), "{err}");
    assert_eq!(err.lines().count(), 1);
}

#[test]
fn eig_and_linearize_carry_uncertainties_and_samples() {
    let v = json(&["eig", "--params", "rigid", "--speeds", "2:6:3", "--samples", "60"]);
    let (std, mc) = (&v["std"]["eigenvalues"], &v["monte_carlo"]);
    assert_eq!(std.as_array().unwrap().len(), 3);
    assert_eq!(mc["mean"].as_array().unwrap().len(), 3);
    assert_eq!(mc["mean"][0].as_array().unwrap().len(), 4);
    let v = json(&["linearize", "--params", "rigid", "--speed", "5", "--samples", "60"]);
    assert_eq!(v["std"]["A"].as_array().unwrap().len(), 4);
    assert_eq!(v["monte_carlo"]["std"]["B"][2].as_array().unwrap().len(), 2);
    // The exact kinematic rows of A have no spread.
    assert_eq!(v["std"]["A"][0][2], 0.0);
    let (code, out, _) = bicycle(&["linearize", "--params", "rigid", "--speed", "5", "--format", "csv"]);
    assert_eq!(code, 0);
    assert!(out.starts_with("matrix,row,column,value,value_std"), "{out}");
}

#[test]
fn sensitivity_ranks_the_parameters_and_draws_a_tornado() {
    let dir = std::env::temp_dir().join(format!("bicycle-sensitivity-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plot = dir.join("tornado.svg");
    let v = json(&["sensitivity", "--plot", plot.to_str().unwrap()]);
    let names: Vec<&str> =
        v["quantities"].as_array().unwrap().iter().map(|q| q["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["weave speed", "capsize speed", "bifurcation speed"]);
    // The front wheel radius leads for the benchmark bicycle (elasticities 1.3, 1.7 and 2.6).
    assert_eq!(v["parameters"][0]["name"], "rf");
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.contains("elasticity") && svg.contains(">rf<"), "the tornado names its bars");
    let v = json(&["sensitivity", "--speed", "5"]);
    assert!(v["quantities"].as_array().unwrap().iter().any(|q| q["name"] == "im weave (3)"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn study_writes_its_table_and_resumes() {
    let dir = std::env::temp_dir().join(format!("bicycle-study-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("grid.csv");
    let args = ["study", "--vary", "c=0.04:0.1:4", "--vary", "rf=0.3:0.35:3", "--out", out.to_str().unwrap()];
    let v = json(&args);
    assert_eq!((v["rows"].as_u64(), v["failed"].as_u64()), (Some(12), Some(0)));
    let table = std::fs::read_to_string(&out).unwrap();
    assert_eq!(table.lines().count(), 13);
    assert!(table.starts_with("row,c,rf,weave,capsize,bifurcation,error\n"), "{table}");
    let mut again = args.to_vec();
    again.push("--resume");
    let v = json(&again);
    assert_eq!(v["resumed"].as_u64(), Some(12));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), table);
    // Two designs at once, an unknown result, a bad distribution: one sentence each.
    for (bad, says) in [
        (vec!["study", "--samples", "5", "--sets", "rigid", "--out", "x.csv"], "exactly one of --vary"),
        (vec!["study", "--vary", "g=9:10:3", "--results", "weave", "--out", "x.csv"], "--results takes"),
        (
            vec![
                "study",
                "--params",
                "rigid",
                "--samples",
                "5",
                "--sample",
                "g=normal:9.8:-1",
                "--out",
                "x.csv",
            ],
            "distribution of `g`",
        ),
        (vec!["study", "--vary", "g=9:10:3", "--out", "x.txt"], ".csv or .parquet"),
    ] {
        let (code, _, err) = bicycle(&bad);
        assert_eq!(code, 2, "{bad:?}: {err}");
        assert!(err.contains(says) && err.lines().count() == 1, "{bad:?}: {err}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}
