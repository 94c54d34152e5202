//! Hostile input, class by class (issue 12): every class of bad input that was observed to abort,
//! allocate without bound, print a non-finite number or answer silently wrong is refused with one
//! sentence naming the culprit and exit status 2, or handled correctly.

use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;

fn bicycle(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_bicycle")).args(args).output().expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// Fails with status 2, nothing on stdout, one line on stderr naming each of `culprits`, no panic,
/// no internal wording and no unbounded echo.
fn refused(args: &[&str], culprits: &[&str]) -> String {
    let (code, out, err) = bicycle(args);
    assert_eq!(code, 2, "bicycle {args:?} should fail with status 2; stderr: {err}");
    assert!(out.is_empty(), "bicycle {args:?}: nothing on stdout for an error, got {out}");
    assert_eq!(err.trim().lines().count(), 1, "bicycle {args:?}: one sentence: {err}");
    assert!(err.starts_with("error: "), "{err}");
    for culprit in culprits {
        assert!(err.contains(culprit), "bicycle {args:?}: the message should name `{culprit}`: {err}");
    }
    for internal in
        ["panicked", "NaN", "non-finite entry", "eigenvalues but step", "available: \n", "RUST_BACKTRACE"]
    {
        assert!(!err.contains(internal), "bicycle {args:?}: internal wording `{internal}`: {err}");
    }
    assert!(err.len() < 600, "bicycle {args:?}: the message echoes too much ({} bytes)", err.len());
    err
}

fn json(args: &[&str]) -> Value {
    let (code, out, err) = bicycle(args);
    assert_eq!(code, 0, "bicycle {args:?} failed: {err}");
    serde_json::from_str(&out).expect("valid JSON")
}

/// A scratch directory of this test, empty.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("hostile").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The benchmark bicycle (Meijaard et al. 2007) as a BicycleParameters text file.
const BENCHMARK_TXT: &str = include_str!("../../bicycle/tests/data/bicycleparameters/BenchmarkBenchmark.txt");

/// The benchmark bicycle as a text file in `dir`, with `edit` applied to each line.
fn benchmark_file(dir: &std::path::Path, name: &str, edit: impl Fn(&str) -> String) -> String {
    let text: String = BENCHMARK_TXT.lines().map(|l| edit(l) + "\n").collect();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

// ---- 1. Resource limits

#[test]
fn counts_durations_and_ranges_have_documented_limits() {
    refused(&["eig", "--speeds", "0:10:1000000000"], &["COUNT", "100000"]);
    refused(&["sweep", "--speed", "5", "--vary", "rr=0.1:0.5:1000000000"], &["COUNT", "100000"]);
    refused(
        &["response", "impulse", "--speed", "5", "--input", "T7", "--outputs", "100000000000"],
        &["1000000"],
    );
    refused(&["simulate", "--speed", "5", "--t-end", "1", "--outputs", "18446744073709551615"], &["1000000"]);
    refused(
        &["response", "frequency", "--speed", "5", "--input", "T7", "--frequencies", "0.1:10:1000000000"],
        &["100000"],
    );
    refused(
        &["response", "frequency", "--speed", "5", "--input", "T7", "--frequencies", "1e-300:1e300:10"],
        &["decades"],
    );
    refused(&["critical-speeds", "--max-speed", "1e9"], &["1000 m/s"]);
    refused(&["simulate", "--speed", "5", "--t-end", "1e12"], &["duration", "at most"]);
}

#[test]
fn a_file_that_never_ends_is_refused() {
    if !std::path::Path::new("/dev/zero").exists() {
        return;
    }
    refused(&["eig", "--speeds", "1:2:2", "--params", "/dev/zero"], &["/dev/zero", "larger than"]);
    refused(&["rider", "/dev/zero"], &["/dev/zero", "larger than"]);
    refused(&["params", "/dev/zero"], &["/dev/zero"]);
}

// ---- 2. No non-finite result

#[test]
fn no_speed_or_duration_leads_to_a_non_finite_number() {
    refused(&["linearize", "--speed", "1e200"], &["1e200", "at most"]);
    refused(&["eig", "--speeds", "0:1e300:3"], &["5e299 m/s", "at most 1000 m/s"]);
    // An unstable response overflows: refused with where and why, not printed as inf.
    let err = refused(
        &["response", "impulse", "--speed", "0.5", "--input", "T7", "--t-end", "1000"],
        &["overflows", "unstable", "--t-end"],
    );
    assert!(err.contains("t = "), "{err}");
}

// ---- 3. Shapes do not depend on values

/// The number of reduced states and of eigenvalues at each speed, from `eig --format json`.
fn eig_shape(args: &[&str]) -> (usize, Vec<usize>) {
    let mut all = vec!["eig", "--speeds", "1:6:3", "--format", "json"];
    all.extend_from_slice(args);
    let v = json(&all);
    let eigenvalues =
        v["eigenvalues"].as_array().unwrap().iter().map(|e| e.as_array().unwrap().len()).collect();
    (v["modes"].as_array().unwrap().len(), eigenvalues)
}

#[test]
fn the_reduced_model_is_the_same_shape_for_any_values() {
    assert_eq!(eig_shape(&[]), (4, vec![4, 4, 4]));
    assert_eq!(eig_shape(&["--set", "g=0"]), (4, vec![4, 4, 4]), "no gravity keeps roll");
    assert_eq!(
        eig_shape(&["--set", "ic22=1e6", "--set", "ic11=1e6", "--set", "ic33=1e6"]),
        (4, vec![4, 4, 4])
    );
    let lean = ["--model", "lean", "--params", "browser-jason-lean"];
    assert_eq!(eig_shape(&lean), (6, vec![6, 6, 6]));
    let stiff = [&lean[..], &["--set", "k9=1e12"]].concat();
    assert_eq!(eig_shape(&stiff), (6, vec![6, 6, 6]), "a stiff lean spring keeps the lean states");
    let linear = json(&[&["linearize", "--speed", "3", "--format", "json"][..], &stiff[..]].concat());
    assert_eq!(linear["states"].as_array().unwrap().len(), 6);
}

// ---- 4. Physical validation in one place

#[test]
fn unphysical_values_are_refused_on_every_path() {
    refused(&["eig", "--speeds", "1:2:2", "--set", "rr=0"], &["rr", "must be positive"]);
    refused(&["eig", "--speeds", "1:2:2", "--set", "mc=-1"], &["mc"]);
    refused(&["eig", "--speeds", "1:2:2", "--set", "mc=1e308"], &["mc", "1e308"]);
    refused(&["eig", "--speeds", "1:2:2", "--set", "g=-9.81"], &["g", "gravity"]);
    refused(&["eig", "--speeds", "1:2:2", "--set", "ic22=1e20"], &["rear frame", "ic22", "triangle"]);
    refused(&["eig", "--speeds", "1:2:2", "--set", "if22=0.5"], &["front wheel", "if22", "triangle"]);
    refused(&["eig", "--speeds", "1:2:2", "--set", "ie11=-0.01"], &["front frame", "positive"]);
    refused(&["eig", "--speeds", "1:2:2", "--set", "d1=-2"], &["wheelbase"]);
    refused(&["eig", "--speeds", "1:2:2", "--set", "l2=1"], &["rear frame's mass centre", "ground"]);
    // Each step of a sweep is checked the same way, and the step is named.
    refused(&["sweep", "--speed", "5", "--vary", "rr=-0.1:0.5:3"], &["rr = -0.1", "must be positive"]);
    // An extension's inertia and mass.
    refused(
        &["eig", "--model", "gyro", "--params", "gyrobike", "--speeds", "1:2:2", "--set", "ig22=5"],
        &["flywheel", "triangle"],
    );
    refused(
        &["eig", "--model", "lean", "--params", "browser-jason-lean", "--speeds", "1:2:2", "--set", "mg=-3"],
        &["mg"],
    );
    // A switch between two models takes 0 or 1 only.
    refused(
        &[
            "eig",
            "--model",
            "flexible_rider",
            "--params",
            "delorenzo",
            "--speeds",
            "1:2:2",
            "--set",
            "bfr01=0.5",
        ],
        &["bfr01", "0 (exact kinematics) or 1"],
    );
    // The leaning rider's lam must agree with the bicycle's nominal pitch.
    refused(
        &[
            "eig",
            "--model",
            "lean",
            "--params",
            "browser-jason-lean",
            "--speeds",
            "1:2:2",
            "--set",
            "lam=0.3",
        ],
        &["lam", "nominal pitch"],
    );
}

#[test]
fn text_files_are_checked_with_the_line_named() {
    let dir = scratch("text");
    let degrees =
        benchmark_file(
            &dir,
            "degrees.txt",
            |l| if l.starts_with("lam ") { "lam = 18".into() } else { l.into() },
        );
    refused(
        &["eig", "--speeds", "1:2:2", "--params", &degrees],
        &["degrees.txt line", "lam", "degrees", "0.314159"],
    );
    let wheelbase =
        benchmark_file(&dir, "w.txt", |l| if l.starts_with("w ") { "w = -0.5".into() } else { l.into() });
    refused(&["eig", "--speeds", "1:2:2", "--params", &wheelbase], &["wheelbase"]);
    let underground =
        benchmark_file(&dir, "z.txt", |l| if l.starts_with("zB ") { "zB = 0.5".into() } else { l.into() });
    refused(&["eig", "--speeds", "1:2:2", "--params", &underground], &["rear frame's mass centre"]);
    let nothing =
        benchmark_file(&dir, "u1.txt", |l| if l.starts_with("mB ") { "mB = 85+/-".into() } else { l.into() });
    refused(&["eig", "--speeds", "1:2:2", "--params", &nothing], &["u1.txt line", "mB", "uncertainty"]);
    let letters =
        benchmark_file(
            &dir,
            "u2.txt",
            |l| if l.starts_with("mB ") { "mB = +/-abc".into() } else { l.into() },
        );
    refused(&["eig", "--speeds", "1:2:2", "--params", &letters], &["u2.txt line", "mB"]);
    let negative =
        benchmark_file(
            &dir,
            "u3.txt",
            |l| if l.starts_with("mB ") { "mB = 85+/--1".into() } else { l.into() },
        );
    refused(&["eig", "--speeds", "1:2:2", "--params", &negative], &["u3.txt line", "mB", "negative"]);
    // A byte-order mark is accepted.
    let plain = benchmark_file(&dir, "plain.txt", str::to_string);
    let bom = dir.join("bom.txt");
    std::fs::write(&bom, [&[0xef, 0xbb, 0xbf][..], &std::fs::read(&plain).unwrap()].concat()).unwrap();
    let a = json(&["eig", "--speeds", "1:2:2", "--params", &plain, "--format", "json"]);
    let b = json(&["eig", "--speeds", "1:2:2", "--params", bom.to_str().unwrap(), "--format", "json"]);
    assert_eq!(a["eigenvalues"], b["eigenvalues"]);
}

#[test]
fn toml_files_refuse_unknown_and_missing_keys_with_the_file_named() {
    let dir = scratch("toml");
    let (_, toml, _) = bicycle(&["params", "benchmark", "--toml"]);
    let write = |name: &str, text: String| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let typo = write("typo.toml", toml.replace("\nrr = ", "\nrrr = "));
    refused(
        &["eig", "--speeds", "1:2:2", "--params", &typo],
        &["typo.toml line", "rrr", "did you mean `rr`"],
    );
    let table = write("table.toml", format!("{toml}\n[lean]\nkk9 = 1.0\n"));
    refused(&["eig", "--speeds", "1:2:2", "--params", &table], &["table.toml line", "kk9", "[lean]"]);
    let missing =
        write("missing.toml", toml.lines().filter(|l| !l.starts_with("rr ")).collect::<Vec<_>>().join("\n"));
    refused(&["eig", "--speeds", "1:2:2", "--params", &missing], &["missing", "rr"]);
    let bom = write("bom.toml", format!("\u{feff}{toml}"));
    json(&["eig", "--speeds", "1:2:2", "--params", &bom, "--format", "json"]);
}

#[test]
fn unused_parameters_are_named_on_stderr() {
    let (code, out, err) = bicycle(&["critical-speeds", "--params", "gyrobike"]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.is_empty());
    assert!(err.starts_with("warning: ") && err.contains("gyro.mg") && err.contains("whipple"), "{err}");
    let (_, _, quiet) = bicycle(&["critical-speeds", "--model", "gyro", "--params", "gyrobike"]);
    assert!(quiet.is_empty(), "{quiet}");
}

// ---- 5. Operating points

#[test]
fn operating_points_must_be_steady_motions_of_the_model() {
    refused(&["linearize", "--speed", "5", "--nominal", "u4=1"], &["u4", "nominal rates"]);
    refused(&["eig", "--speeds", "1:2:2", "--nominal", "u6=3"], &["u6", "forward speed"]);
    refused(&["linearize", "--speed", "5", "--nominal", "u99=1"], &["u99", "no such speed"]);
    refused(
        &["linearize", "--model", "gyro", "--params", "gyrobike", "--speed", "5", "--nominal", "u9=-10,u6=3"],
        &["u6"],
    );
    json(&[
        "linearize",
        "--model",
        "gyro",
        "--params",
        "gyrobike",
        "--speed",
        "5",
        "--nominal",
        "u9=-10",
        "--format",
        "json",
    ]);
}

#[test]
fn configurations_off_the_model_branch_are_reported() {
    refused(&["eval", "--q", "q4=2"], &["q4 = 2", "roll", "pi/2"]);
    refused(&["eval", "--q", "q4=-1.5707963267948966"], &["q4", "pi/2"]);
    refused(&["eval", "--q", "q5=3.5"], &["q5", "flipped"]);
    refused(&["simulate", "--speed", "5", "--t-end", "1", "--init", "q4=2"], &["q4 = 2", "pi/2"]);
    refused(&["simulate", "--speed", "5", "--t-end", "1", "--fall-angle", "2"], &["fall angle", "pi/2"]);
}

// ---- 6. Messages

#[test]
fn messages_give_the_right_reason_and_accept_negative_values() {
    refused(&["simulate", "--speed", "5", "--t-end", "0"], &["duration 0 s", "must be positive"]);
    refused(&["simulate", "--speed", "5", "--t-end", "-5"], &["duration -5 s", "must be positive"]);
    refused(&["response", "step", "--speed", "5", "--input", "T7", "--t-end", "-5"], &["must be positive"]);
    refused(
        &["response", "step", "--speed", "5", "--input", "T7", "--outputs", "-5"],
        &["--outputs", "at least 2"],
    );
    refused(&["critical-speeds", "--max-speed", "-5"], &["-5 m/s", "must be positive"]);
    refused(&["linearize"], &["--speed"]);
    refused(&["response", "impulse", "--speed", "5", "--input", "Fcl"], &["Fcl", "T4, T7"]);
    refused(&["eig", "--speeds", "1:2:2", "--phase", "zz"], &["zz", "q4, q7, u4, u7"]);
    refused(&["eig", "--speeds", "1:2:2", "--format", "xml"], &["xml"]);
    // A negative speed is a speed: backwards.
    json(&["linearize", "--speed", "-5", "--format", "json"]);
}

#[test]
fn long_input_is_cut_in_messages() {
    let long = "x".repeat(5000);
    for args in [
        vec!["eig", "--speeds", "1:2:2", "--params", long.as_str()],
        vec!["eig", "--speeds", "1:2:2", "--model", long.as_str()],
        vec!["eig", "--speeds", long.as_str()],
        vec!["eval", "--q", long.as_str()],
        vec!["rider", long.as_str()],
    ] {
        let err = refused(&args, &["xxx..."]);
        assert!(!err.contains(&"x".repeat(100)), "{err}");
    }
    let set = format!("{long}=1");
    refused(&["eig", "--speeds", "1:2:2", "--set", &set], &["xxx..."]);
}

// ---- 7. A second look (issue 22)

#[test]
fn a_chain_of_base_files_that_closes_on_itself_is_one_sentence() {
    let dir = scratch("base-cycle");
    let own = dir.join("own.toml");
    std::fs::write(&own, format!("base = {:?}\n", own.to_str().unwrap())).unwrap();
    let own = own.to_str().unwrap();
    refused(&["eig", "--speeds", "1:2:2", "--params", own], &["in a circle", &format!("{own} -> {own}")]);
    let (a, b) = (dir.join("a.toml"), dir.join("b.toml"));
    std::fs::write(&a, format!("base = {:?}\n", b.to_str().unwrap())).unwrap();
    std::fs::write(&b, format!("base = {:?}\nrr = 0.31\n", a.to_str().unwrap())).unwrap();
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    refused(&["params", a], &[&format!("{a} -> {b} -> {a}")]);
}

#[test]
fn a_benchmark_file_is_checked_in_its_own_terms() {
    let dir = scratch("benchmark-geometry");
    let zero =
        benchmark_file(&dir, "zero.txt", |l| if l.starts_with("w ") { "w = 0.0".into() } else { l.into() });
    refused(&["eig", "--speeds", "1:2:2", "--params", &zero], &[&zero, "line 1", "`w = 0`", "wheelbase"]);
    let sunk =
        benchmark_file(&dir, "sunk.txt", |l| if l.starts_with("zB ") { "zB = 0.1".into() } else { l.into() });
    refused(&["eig", "--speeds", "1:2:2", "--params", &sunk], &[&sunk, "`zB = 0.1`", "above the ground"]);
}

#[test]
fn a_set_without_a_models_values_says_which_and_what_fits() {
    // The Gyro's measurements give no lateral-force point, which the arms model (with the lateral
    // force) needs; the pairs that have one are listed.
    let err = refused(
        &["eig", "--model", "arms", "--params", "gyro+child", "--speeds", "1:2:2"],
        &["`d4` and `d5`", "lateral-force point", "rigid+jason", "--set d4=VALUE --set d5=VALUE"],
    );
    assert!(!err.contains(": ;"), "{err}");
    let err =
        refused(&["eig", "--model", "gyro", "--params", "rigid", "--speeds", "1:2:2"], &["`mg`", "gyrobike"]);
    assert!(!err.contains("rigid+"), "no bicycle+rider pair has a flywheel: {err}");
}

#[test]
fn a_model_is_a_set_of_components() {
    let params =
        ["--params", "browser-jason-lean+gyrobike-flywheel", "--speeds", "1:3:3", "--format", "json"];
    let named = |model: &str| {
        let mut args = vec!["eig", "--model", model];
        args.extend(params);
        json(&args)
    };
    let gyro_lean = named("gyro+lean");
    assert_eq!(named("lean+gyro"), gyro_lean);
    assert_eq!(named("whipple+lean+gyro"), gyro_lean);
    refused(
        &["eig", "--model", "gyro+arms", "--speeds", "1:2:2"],
        &["gyro+arms", "CATALOGUE", "cargo xtask generate"],
    );
    refused(&["eig", "--model", "gyro+wings", "--speeds", "1:2:2"], &["no model `gyro+wings`"]);
}

#[test]
fn measured_bicycles_slightly_outside_the_triangle_inequality_load_with_a_warning() {
    let browser =
        concat!(env!("CARGO_MANIFEST_DIR"), "/../bicycle/tests/data/bicycleparameters/BrowserBenchmark.txt");
    let (code, out, err) = bicycle(&["eig", "--params", browser, "--speeds", "1:2:2", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str::<Value>(&out).expect("valid JSON");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("warning: the inertia of the rear frame"), "{err}");
    assert!(err.contains("by 2.3%"), "{err}");
}

// ---- The rider in the loop

#[test]
fn the_controller_refuses_bad_options_and_reports_where_the_rules_fail() {
    refused(&["control", "--speed", "5", "--gain", "kTheta=1"], &["no gain `kTheta`", "kDelta, kPhiDot"]);
    refused(&["control", "--speed", "1e200"], &["1e200", "at most"]);
    refused(
        &["control", "lane-change", "--speed", "2"],
        &["no rider controls the bicycle at 2 m/s", "kPhiDot"],
    );
    refused(&["optimise", "--speed", "5", "--vary", "c=0.2:0.1"], &["c=0.2:0.1", "lower below the upper"]);
    refused(&["optimise", "--speed", "5", "--vary", "c=0.1:0.3"], &["0.08"]);
    refused(&["optimise", "--speed", "5", "--vary", "trail=0:1"], &["`trail`", "w, c, lam"]);
    refused(&["optimise", "--speed", "5", "--vary", "c=0:0.3", "--out", "x.txt"], &["x.txt", ".toml"]);
    // A speed where the rules give no controller is a result, not an error: said, with no numbers.
    let v = json(&["control", "--speed", "2", "--format", "json"]);
    assert!(v["points"][0]["gains"].is_null(), "{v}");
    assert!(v["points"][0]["failure"].as_str().unwrap().contains("10 dB"), "{v}");
}
