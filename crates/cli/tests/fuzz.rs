//! Whole commands on random arguments, bounded in time (a hundred or so runs of the binary): each
//! command with random models, parameter sets, overrides scaled by hostile factors, speeds, ranges
//! and counts. The binary must exit with status 0 or 2 only, never panic, print no non-finite
//! number, and say what is wrong in one line when it refuses.

use proptest::prelude::*;
use std::process::Command;

const MODELS: [&str; 4] = ["whipple", "lean", "gyro", "lateral"];
const SETS: [&str; 6] =
    ["benchmark", "browser-jason-lean", "gyrobike", "benchmark+lateral-1m", "rigid+jason", "nope"];
const PARAMETERS: [&str; 10] = ["rr", "rf", "mc", "ic22", "ie31", "d1", "l2", "g", "k9", "mg"];
const VALUES: [&str; 16] = [
    "0.31", "0.35", "2", "85", "0", "-1", "1e-9", "1e6", "1e30", "1e308", "-1e308", "nan", "inf", "x",
    "1e-320", "0.3",
];
const SPEEDS: [&str; 12] = ["4", "5", "7", "0", "-5", "0.001", "999", "1001", "1e200", "nan", "-0", "abc"];
const RANGES: [&str; 10] = [
    "0:10:11",
    "0.2:0.4:3",
    "1:2:1",
    "0:10:0",
    "10:0:5",
    "0:1e300:3",
    "1:2:100001",
    "-5:5:3",
    "a:b:c",
    "1e-3:1e3:7",
];

fn bicycle(args: &[String]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_bicycle")).args(args).output().expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// One random invocation: a command, its required options from the pools, and overrides.
fn invocation() -> impl Strategy<Value = Vec<String>> {
    (
        0usize..8,
        0usize..MODELS.len(),
        0usize..10,
        prop::collection::vec((0usize..PARAMETERS.len(), 0usize..VALUES.len()), 0..2),
        0usize..SPEEDS.len(),
        0usize..RANGES.len(),
        0usize..3,
    )
        .prop_map(|(command, model, set, overrides, speed, range, format)| {
            let speed = SPEEDS[speed].to_string();
            let range = RANGES[range].to_string();
            let mut args: Vec<String> = match command {
                0 => vec!["eval".into(), "--q".into(), format!("q4={speed}")],
                1 => vec!["linearize".into(), "--speed".into(), speed],
                2 => vec!["eig".into(), "--speeds".into(), range],
                3 => vec!["sweep".into(), "--speed".into(), speed, "--vary".into(), format!("rr={range}")],
                4 => vec!["critical-speeds".into(), "--max-speed".into(), speed],
                5 => vec![
                    "response".into(),
                    "impulse".into(),
                    "--speed".into(),
                    speed,
                    "--input".into(),
                    "T7".into(),
                ],
                6 => vec![
                    "response".into(),
                    "frequency".into(),
                    "--speed".into(),
                    "5".into(),
                    "--input".into(),
                    "T4".into(),
                    "--frequencies".into(),
                    range,
                ],
                _ => vec![
                    "simulate".into(),
                    "--speed".into(),
                    "5".into(),
                    "--t-end".into(),
                    speed,
                    "--outputs".into(),
                    "5".into(),
                ],
            };
            // Mostly the model's own set, so most runs get past the parameters.
            let set = if set < 7 { model } else { set - 3 };
            args.extend([
                "--model".into(),
                MODELS[model].into(),
                "--params".into(),
                SETS[set.min(SETS.len() - 1)].into(),
            ]);
            for (p, v) in overrides {
                args.extend(["--set".into(), format!("{}={}", PARAMETERS[p], VALUES[v])]);
            }
            args.extend(["--format".into(), ["text", "json", "csv"][format].into()]);
            args
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 120, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn commands_exit_0_or_2_and_never_print_a_non_finite_number(args in invocation()) {
        let (code, out, err) = bicycle(&args);
        prop_assert!(code == 0 || code == 2, "bicycle {args:?} exited {code}: {err}");
        prop_assert!(!err.contains("panicked") && !err.contains("RUST_BACKTRACE"), "bicycle {args:?}: {err}");
        let words: Vec<&str> = out.split(|c: char| !(c.is_ascii_alphanumeric() || c == '-')).collect();
        for bad in ["NaN", "nan", "inf", "-inf", "null"] {
            // `null` is JSON's "none" only for critical speeds and a bicycle that did not fall.
            let allowed = bad == "null" && (args[0] == "critical-speeds" || args[0] == "simulate");
            prop_assert!(allowed || !words.contains(&bad), "bicycle {args:?} printed `{bad}`:\n{out}");
        }
        if code == 2 {
            let errors: Vec<&str> = err.lines().filter(|l| !l.starts_with("warning: ")).collect();
            prop_assert_eq!(errors.len(), 1, "bicycle {:?}: one sentence: {}", args, err);
            prop_assert!(errors[0].starts_with("error: ") && errors[0].len() < 600, "bicycle {args:?}: {err}");
            prop_assert!(out.is_empty(), "bicycle {args:?}: output and an error:\n{out}");
        } else if args.iter().any(|a| a == "json") {
            prop_assert!(serde_json::from_str::<serde_json::Value>(&out).is_ok(), "bicycle {args:?}: not JSON:\n{out}");
        }
    }
}
