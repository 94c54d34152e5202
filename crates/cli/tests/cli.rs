//! The command-line contract (README.md, "Set up and run"; the report types of `bicycle::commands`):
//! outputs scripts rely on, and bad input reported as one sentence with exit status 2.

use approx::{abs_diff_eq, assert_abs_diff_eq, assert_relative_eq, relative_eq};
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
    let (code, out, err) = bicycle(args);
    assert_eq!(code, 0, "bicycle {args:?} failed: {err}");
    serde_json::from_str(&out).expect("valid JSON")
}

/// A bad invocation exits with status 2 and a one-line message mentioning `culprit`.
fn check_error(args: &[&str], culprit: &str) {
    let (code, out, err) = bicycle(args);
    assert_eq!(code, 2, "bicycle {args:?} should fail with status 2; stderr: {err}");
    assert!(out.is_empty(), "nothing on stdout for an error, got {out}");
    assert!(err.contains(culprit), "the message should name `{culprit}`: {err}");
    assert_eq!(err.trim().lines().count(), 1, "one sentence: {err}");
    assert!(!err.contains("panicked") && !err.to_lowercase().contains("nan"), "{err}");
}

#[test]
fn models_lists_the_whipple_coordinates() {
    let v = json(&["models", "--format", "json"]);
    let whipple = &v["models"][0];
    assert_eq!(whipple["name"], "whipple");
    let names: Vec<&str> =
        whipple["coordinates"].as_array().unwrap().iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8"]);
    assert_eq!(whipple["dependent_coordinates"], serde_json::json!(["q5"]));
    assert_eq!(whipple["dependent_speeds"], serde_json::json!(["u1", "u2", "u3", "u5", "u8"]));
}

#[test]
fn eval_reproduces_basu_mandal_from_the_independent_state() {
    let v = json(&[
        "eval",
        "--model",
        "whipple",
        "--params",
        "benchmark",
        "--q",
        "q4=0.6206670416476966,q7=-0.2311385135743",
        "--u",
        "u4=-0.6068425835418,u6=-8.912989661489,u7=-0.4859824687093",
        "--format",
        "json",
    ]);
    // Basu-Mandal et al. 2007 Table 1 in Moore's speeds (symbrim@47b954c); the input state has 13
    // significant figures and q5, u1, u2, u3, u5, u8 are re-solved from it: 1e-11 relative (measured 1e-14).
    let expected = [("u4", 7.855528112824374), ("u7", 4.6198904039391895), ("u3", -0.8353281706376822)];
    for (name, x) in expected {
        let got = v["udot"][name].as_f64().unwrap();
        assert!(relative_eq!(got, x, max_relative = 1e-11), "{name}' = {got}, expected {x}");
    }
    assert_abs_diff_eq!(v["q"]["q5"].as_f64().unwrap(), 0.3300446174593725, epsilon = 1e-12);
    assert_abs_diff_eq!(v["u"]["u3"].as_f64().unwrap(), -0.7830033527065, epsilon = 1e-12);
}

#[test]
fn linearize_json_has_the_benchmark_state_space() {
    let v = json(&["linearize", "--speed", "5.2", "--format", "json"]);
    assert_eq!(v["states"], serde_json::json!(["q4", "q7", "u4", "u7"]));
    assert_eq!(v["inputs"], serde_json::json!(["T4", "T7"]));
    assert_abs_diff_eq!(v["A"][2][0].as_f64().unwrap(), 9.48977445, epsilon = 5e-9);
    assert_abs_diff_eq!(v["B"][3][1].as_f64().unwrap(), 4.32384018, epsilon = 5e-9);
}

#[test]
fn eig_json_has_count_speeds_and_four_eigenvalues_each() {
    let v = json(&["eig", "--speeds", "0:10:11", "--format", "json"]);
    assert_eq!(v["model"], "whipple");
    assert_eq!(v["speeds"].as_array().unwrap().len(), 11);
    assert_eq!(v["speeds"][10], 10.0);
    assert_eq!(v["eigenvalues"][5].as_array().unwrap().len(), 4);
}

#[test]
fn sweep_varies_a_parameter() {
    let v = json(&["sweep", "--speed", "5", "--vary", "mc=60:90:4", "--format", "json"]);
    assert_eq!(v["values"], serde_json::json!([60.0, 70.0, 80.0, 90.0]));
    assert_eq!(v["eigenvalues"].as_array().unwrap().len(), 4);
}

#[test]
fn critical_speeds_json() {
    let v = json(&["critical-speeds", "--format", "json"]);
    assert_abs_diff_eq!(v["weave"].as_f64().unwrap(), 4.2923825363411, epsilon = 1e-10);
    assert_abs_diff_eq!(v["capsize"].as_f64().unwrap(), 6.0242620153884, epsilon = 1e-10);
}

#[test]
fn set_overrides_a_parameter() {
    let base = json(&["critical-speeds", "--format", "json"]);
    let heavier = json(&["critical-speeds", "--set", "if11=0.25", "--set", "if22=0.5", "--format", "json"]);
    // A heavier front wheel (larger spin and diametral inertia) lowers the weave speed.
    assert!(heavier["weave"].as_f64().unwrap() < base["weave"].as_f64().unwrap());
}

#[test]
fn bad_input_is_one_sentence_and_status_2() {
    check_error(&["eval", "--model", "tricycle"], "tricycle");
    check_error(&["eval", "--q", "q99=1"], "q99");
    check_error(&["eval", "--u", "u4=fast"], "fast");
    check_error(&["eval", "--params", "no/such/file.txt"], "no/such/file.txt");
    check_error(&["eval", "--set", "rf=abc"], "rf");
    check_error(&["eval", "--set", "wheelbase=1"], "wheelbase");
    check_error(&["eig", "--speeds", "0:10"], "0:10");
    check_error(&["eig", "--speeds", "0:10:0"], "COUNT");
    check_error(&["linearize", "--speed", "nan"], "speed");
    check_error(&["sweep", "--speed", "5", "--vary", "rr=0:1:3"], "rr = 0");
    check_error(&["sweep", "--speed", "5", "--vary", "mc"], "mc");
    // An impossible geometry: a front wheel far too large to touch the ground with the rear one.
    check_error(&["eval", "--set", "rf=50"], "q5");
    // A model whose parameters the set lacks: name the parameter and the sets that fit.
    check_error(&["eval", "--model", "gyro", "--params", "benchmark"], "gyrobike");
    check_error(
        &["eig", "--model", "whipple+tyres", "--params", "benchmark", "--speeds", "5:5:1"],
        "schwalbe-400kpa",
    );
    check_error(
        &["simulate", "--model", "whipple+tyres", "--speed", "5", "--t-end", "1", "--pulse", "Fyr=1:2"],
        "pulse `Fyr=1:2`",
    );
    check_error(
        &["simulate", "--model", "whipple+tyres", "--speed", "5", "--t-end", "1", "--pulse", "Fzz=1:0:1"],
        "Fzz",
    );
}

#[test]
fn params_shows_a_set_in_moore_form() {
    let v = json(&["params", "benchmark", "--format", "json"]);
    assert_eq!(v["parameters"]["rr"], 0.3);
    assert!(v["source"].as_str().unwrap().contains("Meijaard"));
}

#[test]
fn linearize_canonical_gives_the_benchmark_matrices() {
    let v = json(&["linearize", "--canonical", "--format", "json"]);
    // Meijaard et al. 2007, section 5.3.
    assert_abs_diff_eq!(v["M"][0][0].as_f64().unwrap(), 80.81722, epsilon = 1e-10);
    assert_abs_diff_eq!(v["C1"][0][1].as_f64().unwrap(), 33.86641391492494, epsilon = 1e-10);
    assert_abs_diff_eq!(v["K0"][1][1].as_f64().unwrap(), -0.80329488458618, epsilon = 1e-12);
    assert_abs_diff_eq!(v["K2"][0][1].as_f64().unwrap(), 76.59734589573222, epsilon = 1e-10);
}

#[test]
fn params_accepts_a_bicycleparameters_text_file() {
    // The benchmark bicycle in the BicycleParameters text form (BenchmarkBenchmark.txt, with the
    // uncertainty notation), which must give the same critical speeds as the built-in set.
    let text = "w = 1.02+/-0.01\nc = 0.08\nlam = 0.314159265358979323846\ng = 9.81\nrR = 0.3\nmR = 2.0\n\
                IRxx = 0.0603\nIRyy = 0.12\nxB = 0.3\nzB = -0.9\nmB = 85.0\nIBxx = 9.2\nIByy = 11.0\n\
                IBzz = 2.8\nIBxz = 2.4\nxH = 0.9\nzH = -0.7\nmH = 4.0\nIHxx = 0.05892\nIHyy = 0.06\n\
                IHzz = 0.00708\nIHxz = -0.00756\nrF = 0.35\nmF = 3.0\nIFxx = 0.1405\nIFyy = 0.28\n";
    let path = std::env::temp_dir().join(format!("bicycle-cli-test-{}.txt", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let file = path.to_str().unwrap();
    let from_file = json(&["critical-speeds", "--params", file, "--format", "json"]);
    let builtin = json(&["critical-speeds", "--format", "json"]);
    let (a, b) = (from_file["weave"].as_f64().unwrap(), builtin["weave"].as_f64().unwrap());
    assert!(abs_diff_eq!(a, b, epsilon = 1e-12), "weave speed from the file {a} vs built-in {b}");
    // A typo in the file is reported with the file and line.
    std::fs::write(&path, text.replace("mB = 85.0", "mB = 85.o")).unwrap();
    check_error(&["critical-speeds", "--params", file], "line 11");
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn eig_plot_writes_a_deterministic_svg_with_named_modes() {
    let dir = std::env::temp_dir();
    let (a, b) = (
        dir.join(format!("eig-a-{}.svg", std::process::id())),
        dir.join(format!("eig-b-{}.svg", std::process::id())),
    );
    for path in [&a, &b] {
        let (code, _, err) = bicycle(&["eig", "--speeds", "0:10:51", "--plot", path.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
    }
    let (sa, sb) = (std::fs::read_to_string(&a).unwrap(), std::fs::read_to_string(&b).unwrap());
    assert_eq!(sa, sb, "the same plot twice is the same bytes");
    for name in ["weave real", "weave imaginary", "capsize real", "caster real"] {
        assert!(sa.contains(name), "legend has `{name}`");
    }
    std::fs::remove_file(a).unwrap();
    std::fs::remove_file(b).unwrap();
    // PNG is drawn too (below); other extensions are refused.
    check_error(&["eig", "--speeds", "0:10:11", "--plot", "eig.pdf"], "eig.pdf");
}

#[test]
fn eig_plot_writes_a_png_that_is_the_same_bytes_every_run() {
    let dir = std::env::temp_dir();
    let paths: Vec<_> =
        ["a", "b"].iter().map(|k| dir.join(format!("eig-{k}-{}.png", std::process::id()))).collect();
    for path in &paths {
        let (code, _, err) = bicycle(&["eig", "--speeds", "0:10:21", "--plot", path.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
    }
    let (a, b) = (std::fs::read(&paths[0]).unwrap(), std::fs::read(&paths[1]).unwrap());
    assert_eq!(&a[..8], b"\x89PNG\r\n\x1a\n", "a PNG file");
    assert!(a == b, "the same plot twice is the same bytes");
    for path in paths {
        std::fs::remove_file(path).unwrap();
    }
}

/// Every line of a CSV output has as many fields as its header (fields may be quoted).
fn csv_fields(line: &str) -> usize {
    let (mut fields, mut quoted) = (1, false);
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => fields += 1,
            _ => {}
        }
    }
    fields
}

fn check_csv(args: &[&str]) -> Vec<String> {
    let (code, out, err) = bicycle(args);
    assert_eq!(code, 0, "bicycle {args:?} failed: {err}");
    let lines: Vec<String> = out.lines().map(String::from).collect();
    let n = csv_fields(&lines[0]);
    for l in &lines {
        assert_eq!(csv_fields(l), n, "bicycle {args:?}: `{l}` has another number of fields than the header");
        assert!(!l.starts_with('#') && !l.is_empty(), "one table, no comments: `{l}`");
    }
    lines
}

#[test]
fn csv_is_one_valid_table_everywhere() {
    let models = check_csv(&["models", "--format", "csv"]);
    assert_eq!(models[0], "model,kind,name,unit,component,set key,meaning");
    let linearize = check_csv(&["linearize", "--speed", "5", "--format", "csv"]);
    assert_eq!(linearize[0], "matrix,row,column,value");
    assert_eq!(linearize.len(), 1 + 16 + 8, "A (4 x 4) and B (4 x 2), an entry a row");
    check_csv(&["linearize", "--canonical", "--format", "csv"]);
    check_csv(&["critical-speeds", "--format", "csv"]);
    check_csv(&["eval", "--u", "u6=-10", "--format", "csv"]);
    check_csv(&["params", "benchmark", "--format", "csv"]);
    check_csv(&["simulate", "--speed", "5", "--t-end", "0.1", "--outputs", "3", "--format", "csv"]);
    check_csv(&["rider", "jason", "--seat-on", "rigid", "--format", "csv"]);
}

#[test]
fn eig_tables_name_the_modes_and_show_vectors_in_every_format() {
    let csv = check_csv(&["eig", "--speeds", "5:6:2", "--format", "csv"]);
    assert_eq!(
        csv[0],
        "speed,re1 caster,im1 caster,re2 weave,im2 weave,re3 weave,im3 weave,re4 capsize,im4 capsize"
    );
    let v = json(&["eig", "--speeds", "5:6:2", "--format", "json"]);
    assert_eq!(v["modes"], serde_json::json!(["caster", "weave", "weave", "capsize"]));
    // --vectors: a row per speed and mode with each state's component, in text and CSV too.
    let csv = check_csv(&["eig", "--speeds", "5:6:2", "--vectors", "--format", "csv"]);
    assert_eq!(csv[0], "speed,mode,name,re,im,q4 re,q4 im,q7 re,q7 im,u4 re,u4 im,u7 re,u7 im");
    assert_eq!(csv.len(), 1 + 2 * 4);
    let (code, text, _) = bicycle(&["eig", "--speeds", "5:6:2", "--vectors"]);
    assert_eq!(code, 0);
    assert!(text.lines().next().unwrap().contains("q7 re"), "{text}");
    // --phase implies --vectors.
    let v = json(&["eig", "--speeds", "5:5:1", "--phase", "q7", "--format", "json"]);
    let q7 = &v["eigenvectors"][0][0][1];
    assert!(q7[0].as_f64().unwrap() > 0.0 && q7[1] == 0.0, "q7's component is real and positive: {q7}");
}

#[test]
fn numbers_print_in_their_shortest_exact_form() {
    let (code, out, err) = bicycle(&["params", "benchmark"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().any(|l| l.split_whitespace().collect::<Vec<_>>() == ["rr", "0.3"]), "{out}");
    let (_, out, _) = bicycle(&["eig", "--speeds", "0:1:11", "--format", "csv"]);
    let speeds: Vec<&str> = out.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    assert_eq!(speeds[3], "0.3");
    let (_, out, _) = bicycle(&["linearize", "--canonical"]);
    assert!(!out.contains("e0") && out.contains("80.81722"), "{out}");
    let f = json(&[
        "response",
        "frequency",
        "--speed",
        "5",
        "--input",
        "T4",
        "--frequencies",
        "0.1:10:3",
        "--format",
        "json",
    ]);
    assert_eq!(f["frequencies"], serde_json::json!([0.1, 1.0, 10.0]));
}

#[test]
fn eval_refuses_nominal_speeds() {
    check_error(&["eval", "--model", "gyro", "--params", "gyrobike", "--nominal", "u9=-100"], "--nominal");
}

#[test]
fn a_simulation_that_falls_ends_at_the_fall() {
    let v = json(&[
        "simulate",
        "--speed",
        "1",
        "--t-end",
        "10",
        "--init",
        "u4=0.5",
        "--outputs",
        "11",
        "--format",
        "json",
    ]);
    let fell = v["fell"].as_f64().expect("the bicycle falls at 1 m/s");
    let t = v["t"].as_array().unwrap();
    assert_eq!(t.last().unwrap().as_f64().unwrap(), fell, "the series ends at the fall");
    let roll = v["q"]["q4"].as_array().unwrap().last().unwrap().as_f64().unwrap();
    assert!(
        abs_diff_eq!(roll.abs(), std::f64::consts::FRAC_PI_3, epsilon = 1e-6),
        "roll at the fall is the fall angle: {roll}"
    );
    assert_eq!(v["energy"].as_array().unwrap().len(), t.len());
}

#[test]
fn figures_refuse_an_empty_directory_and_files_they_did_not_write() {
    check_error(&["figures", "--out", ""], "empty");
    let dir = std::env::temp_dir().join(format!("bicycle-cli-figures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("README.md"), "# My project\n").unwrap();
    let out = dir.to_str().unwrap();
    check_error(&["figures", "--out", out, "--only", "4.1"], "README.md");
    assert_eq!(std::fs::read_to_string(dir.join("README.md")).unwrap(), "# My project\n", "left alone");
    let (code, _, err) = bicycle(&["figures", "--out", out, "--only", "4.1", "--force"]);
    assert_eq!(code, 0, "{err}");
    // Its own files it replaces.
    let (code, listed, err) = bicycle(&["figures", "--out", out, "--only", "4.1", "--format", "png"]);
    assert_eq!(code, 0, "{err}");
    assert!(listed.contains("fig-4-01-lateral-impulse.png") && listed.contains("README.md"), "{listed}");
    check_error(&["figures", "--out", out, "--only", "4.99"], "4.99");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn nominal_flywheel_rate_enters_the_operating_point() {
    let still = json(&["critical-speeds", "--model", "gyro", "--params", "gyrobike", "--format", "json"]);
    let spinning = json(&[
        "critical-speeds",
        "--model",
        "gyro",
        "--params",
        "gyrobike",
        "--nominal",
        "u9=-104.7",
        "--format",
        "json",
    ]);
    // A flywheel at 1000 rpm lowers the GyroBike's weave speed (Moore 2012, Figure 4.11).
    assert!(spinning["weave"].as_f64().unwrap() < still["weave"].as_f64().unwrap() - 1.0);
    check_error(
        &["linearize", "--model", "gyro", "--params", "gyrobike", "--speed", "1", "--nominal", "u10=1"],
        "u10",
    );
}

#[test]
fn simulate_reports_the_trajectory_energy_and_residual() {
    let v = json(&[
        "simulate",
        "--speed",
        "5",
        "--t-end",
        "1",
        "--init",
        "u4=0.5",
        "--outputs",
        "11",
        "--format",
        "json",
    ]);
    assert_eq!(v["t"].as_array().unwrap().len(), 11);
    assert_eq!(v["q"]["q4"].as_array().unwrap().len(), 11);
    assert!(v["fell"].is_null());
    let e: Vec<f64> = v["energy"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert_relative_eq!(e[10], e[0], max_relative = 1e-8);
    check_error(&["simulate", "--speed", "5", "--t-end", "0"], "duration");
}

#[test]
fn response_commands_report_by_state() {
    let v = json(&[
        "response",
        "impulse",
        "--speed",
        "5",
        "--input",
        "T7",
        "--t-end",
        "1",
        "--outputs",
        "11",
        "--format",
        "json",
    ]);
    assert_eq!(v["states"], serde_json::json!(["q4", "q7", "u4", "u7"]));
    assert_eq!(v["response"]["q4"].as_array().unwrap().len(), 11);
    // At t = 0 an impulse has moved only the rates, not the angles.
    assert_eq!(v["response"]["q4"][0], 0.0);
    let f = json(&[
        "response",
        "frequency",
        "--speed",
        "5",
        "--input",
        "T4",
        "--frequencies",
        "0.1:10:5",
        "--format",
        "json",
    ]);
    assert_eq!(f["frequencies"].as_array().unwrap().len(), 5);
    assert_eq!(f["magnitude_db"]["q7"].as_array().unwrap().len(), 5);
    check_error(&["response", "step", "--speed", "5", "--input", "T9"], "T9");
}

#[test]
fn a_set_written_as_toml_reads_back_to_the_same_bicycle() {
    let (code, toml, err) = bicycle(&["params", "gyrobike", "--model", "gyro", "--toml"]);
    assert_eq!(code, 0, "{err}");
    let path = std::env::temp_dir().join(format!("gyrobike-{}.toml", std::process::id()));
    std::fs::write(&path, toml).unwrap();
    let from_file =
        json(&["critical-speeds", "--model", "gyro", "--params", path.to_str().unwrap(), "--format", "json"]);
    let builtin = json(&["critical-speeds", "--model", "gyro", "--params", "gyrobike", "--format", "json"]);
    assert_eq!(from_file, builtin, "the TOML round trip keeps every digit");
    std::fs::remove_file(path).unwrap();
}

#[test]
fn rider_reports_the_body_and_its_segments_in_the_yeadon_frame() {
    let v = json(&["rider", "jason", "--format", "json"]);
    assert!(
        abs_diff_eq!(v["mass"].as_f64().unwrap(), 83.5, epsilon = 1e-9),
        "scaled to the file's totalmass"
    );
    assert_eq!(v["com"].as_array().unwrap().len(), 3);
    assert_eq!(v["inertia"].as_array().unwrap().len(), 3);
    let segments = v["segments"].as_object().unwrap();
    let names: Vec<&str> = segments.keys().map(String::as_str).collect();
    assert_eq!(names, ["P", "T", "C", "A1", "A2", "B1", "B2", "J1", "J2", "K1", "K2"]);
    let total: f64 = segments.values().map(|s| s["mass"].as_f64().unwrap()).sum();
    assert_abs_diff_eq!(total, 83.5, epsilon = 1e-9);
    // Another density set changes the body, and a measurement file works as a name does.
    let chandler = json(&["rider", "jason", "--densities", "chandler", "--format", "json"]);
    assert!(
        abs_diff_eq!(chandler["mass"].as_f64().unwrap(), 83.5, epsilon = 1e-9),
        "totalmass fixes the mass"
    );
    assert_ne!(chandler["com"], v["com"]);
}

#[test]
fn rider_seated_on_a_bicycle_gives_the_benchmark_rider_and_the_arms() {
    let v = json(&["rider", "jason", "--seat-on", "rigid", "--format", "json"]);
    assert_eq!(v["configuration"].as_object().unwrap().len(), 21);
    assert_abs_diff_eq!(v["rider"]["mB"].as_f64().unwrap(), 83.5, epsilon = 1e-9);
    assert_abs_diff_eq!(v["combined"]["mB"].as_f64().unwrap(), 106.4, epsilon = 1e-9);
    assert_eq!(v["configuration"]["somersault"], 0.284488668, "the hunch of Jason's Rigid file");
    for name in ["d6", "d7", "d8", "d9", "d10", "d11", "d12", "d13", "l5", "l6", "mg", "mh", "mi", "mj"] {
        assert!(v["arms"][name].is_number(), "arms parameter {name}");
    }
    check_error(&["rider", "nobody"], "`nobody`");
    check_error(&["rider", "jason", "--seat-on", "tandem"], "`tandem`");
}

#[test]
fn params_seat_a_rider_computed_from_measurements() {
    let seated = json(&["critical-speeds", "--params", "rigid+jason", "--format", "json"]);
    let published = json(&["critical-speeds", "--params", "rigid-jason", "--format", "json"]);
    // Today's seating rules against the 2011 ones behind the published set (see crates/bicycle/src/rider).
    let (a, b) = (seated["weave"].as_f64().unwrap(), published["weave"].as_f64().unwrap());
    assert!(abs_diff_eq!(a, b, epsilon = 0.1), "weave {a} from measurements, {b} published");
    check_error(&["eig", "--params", "jason", "--speeds", "0:1:2"], "`jason`");
}
