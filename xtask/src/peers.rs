//! `cargo xtask bench --peers`: our divan benches beside PyDy's generated C and Cython and SymPy on
//! the same Whipple bicycle, measured in one run on this machine and printed as ratios.
//!
//! Runs `cargo bench -p bicycle --bench analysis` (its output shown as it comes and kept), then
//! `xtask/scripts/peers/peers.py`, which writes `target/peers.json`, then prints one table, then
//! alternates PyDy's C timing loop with ours for the ratios of one state derivative.

use anyhow::{bail, Context, Result};
use serde_json::Value;
use std::collections::BTreeMap;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

use crate::bench::{human, Stats};

/// The peers script's exit status when this machine cannot provide the peers (no venv, no PyPI).
const SCRIPT_CANNOT_RUN: i32 = 3;

/// Run our benches and the peers, then print the comparison. `args` go to the divan bench.
pub fn bench(root: &Path, args: &[String]) -> Result<()> {
    let start = Instant::now();
    let (stdout, stderr) = run_divan(root, args)?;
    let ours = Ours::parse(&stdout, &stderr);
    let missing: Vec<&str> = ["python3", "gcc"].into_iter().filter(|tool| !runs(tool)).collect();
    if !missing.is_empty() {
        eprintln!(
            "(peers skipped: {} not found; `--peers` needs python3 and gcc to build and time PyDy's code)",
            missing.join(" and ")
        );
        return Ok(());
    }
    // The peers script checks SymPy's models against `bicycle eval`.
    let status = Command::new(env!("CARGO"))
        .args(["build", "--quiet", "--release", "-p", "bicycle-cli"])
        .current_dir(root)
        .status()?;
    if !status.success() {
        bail!("building the bicycle command failed");
    }
    let script = root.join("xtask/scripts/peers/peers.py");
    let status = Command::new("python3").arg(&script).current_dir(root).status()?;
    if status.code() == Some(SCRIPT_CANNOT_RUN) {
        eprintln!("(peers skipped: see the line above)");
        return Ok(());
    }
    if !status.success() {
        bail!("{} failed", script.display());
    }
    let json = root.join("target/peers.json");
    let text = std::fs::read_to_string(&json).with_context(|| format!("reading {}", json.display()))?;
    let peers: Value = serde_json::from_str(&text).with_context(|| format!("parsing {}", json.display()))?;
    print!("{}", table(&ours, &Peers(&peers), &ops_of_state_terms(root)));
    eprintln!("cargo xtask bench --peers: our derivations (cargo bench -p models --bench catalogue)");
    print!("{}", derivations(&crate::bench::derivations(root)?, &peers));
    print!("{}", interleaved(root)?);
    println!("(whole --peers run: {:.0} s)", start.elapsed().as_secs_f64());
    Ok(())
}

/// Rounds of the interleaved comparison, and repetitions of each side per round.
const ROUNDS: usize = 9;
const REPETITIONS_PER_ROUND: &str = "3";

/// The ratios that decide "faster than PyDy's C", taken round by round: each round runs PyDy's C
/// timing loop (`target/peers/c_cramer/time_mf`) and then ours (`examples/time_state_derivative.rs`),
/// each a few 20 ms repetitions, and takes the ratio of their medians; printed are the median, the
/// smallest and the largest ratio over the rounds. Sequential phases (the table above) see the
/// machine in different moods; alternating the two cancels most of that.
fn interleaved(root: &Path) -> Result<String> {
    let status = Command::new(env!("CARGO"))
        .args(["build", "--quiet", "--release", "-p", "bicycle", "--example", "time_state_derivative"])
        .current_dir(root)
        .status()?;
    if !status.success() {
        bail!("building examples/time_state_derivative.rs failed");
    }
    let ours = root.join("target/release/examples/time_state_derivative");
    let peer = root.join("target/peers/c_cramer/time_mf");
    let run = |program: &Path| -> Result<Value> {
        let out = Command::new(program).arg(REPETITIONS_PER_ROUND).stderr(Stdio::inherit()).output()?;
        if !out.status.success() {
            bail!("{} failed", program.display());
        }
        serde_json::from_slice(&out.stdout)
            .with_context(|| format!("parsing the output of {}", program.display()))
    };
    let median_of = |v: &Value, path: &str| -> Option<f64> {
        let x: Vec<f64> = v.pointer(path)?.as_array()?.iter().filter_map(Value::as_f64).collect();
        Some(Stats::of(&x)?.median)
    };
    let pairs = [("/state_terms", "/mf/ns_per_call"), ("/state_derivative", "/mf_lu/ns_per_call")];
    let mut ratios = [Vec::new(), Vec::new()];
    for _ in 0..ROUNDS {
        let theirs = run(&peer)?;
        let mine = run(&ours)?;
        for (k, (o, p)) in pairs.iter().enumerate() {
            if let (Some(o), Some(p)) = (median_of(&mine, o), median_of(&theirs, p)) {
                ratios[k].push(o / p);
            }
        }
    }
    let mut out = format!("interleaved, {ROUNDS} rounds of PyDy's C then ours: ratio median [min .. max]\n");
    for ((what, peer), r) in
        [("M, F (and B, b)", "PyDy C M+F"), ("state derivative", "PyDy C M+F+LU")].into_iter().zip(ratios)
    {
        if let Some(s) = Stats::of(&r) {
            out += &format!("  {what:<42} / {peer:<16} {:.2} [{:.2} .. {:.2}]\n", s.median, s.min, s.max);
        }
    }
    Ok(out)
}

/// Every catalogue model's derivation: ours (Kane's method, and with the code emitted) beside
/// SymPy's KanesMethod (CRAMER) on the same model, and the ratio of SymPy's to ours.
fn derivations(ours: &[(String, Stats, Stats)], peers: &Value) -> String {
    let sympy = peers.pointer("/sympy_catalogue").and_then(Value::as_array).cloned().unwrap_or_default();
    let mut out = format!(
        "{:<26}{:>12}{:>14}{:>22}{:>12}{:>12}{:>14}\n",
        "derivation", "ours", "ours + emit", "SymPy KanesMethod", "SymPy/ours", "/ (+ emit)", "same u'"
    );
    for (model, derive, generate) in ours {
        let theirs = sympy.iter().find(|m| m["model"] == model.as_str());
        let (time, bound) = match theirs {
            Some(m) if m["derivation_s"].is_f64() => (m["derivation_s"].as_f64(), ""),
            Some(m) => (m["stopped_after_s"].as_f64(), "> "),
            None => (None, ""),
        };
        let (cell, ratio, ratio_emit) = match time {
            Some(t) => (
                format!("{bound}{}", human(t)),
                format!("{bound}{:.0}", t / derive.median),
                format!("{bound}{:.0}", t / generate.median),
            ),
            None => ("n/a".to_string(), "n/a".to_string(), "n/a".to_string()),
        };
        let same = theirs
            .and_then(|m| m["udot_difference"].as_f64())
            .map_or_else(|| "n/a".to_string(), |e| format!("{e:.0e}"));
        out += &format!(
            "{model:<26}{:>12}{:>14}{cell:>22}{ratio:>12}{ratio_emit:>12}{same:>14}\n",
            human(derive.median),
            human(generate.median)
        );
    }
    out + "(medians of ours; SymPy once per model in its own process, stopped at the limit shown with >; \
           SymPy eliminates the dependent speeds symbolically, ours keeps the constraints and emits their \
           elimination as code; same u': largest difference of SymPy's accelerations from `bicycle eval`'s \
           at a state with every coordinate, speed and input nonzero, relative to the largest)\n"
}

/// Whether `tool --version` runs.
fn runs(tool: &str) -> bool {
    Command::new(tool).arg("--version").stdout(Stdio::null()).stderr(Stdio::null()).status().is_ok()
}

/// `cargo bench -p bicycle --bench analysis -- args`, echoing its output as it comes; returns it.
fn run_divan(root: &Path, args: &[String]) -> Result<(String, String)> {
    let mut child = Command::new(env!("CARGO"))
        .args(["bench", "-p", "bicycle", "--bench", "analysis", "--"])
        .args(args)
        .current_dir(root)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()?;
    let err = child.stderr.take().expect("piped");
    let err = std::thread::spawn(move || tee(err, std::io::stderr()));
    let out = tee(child.stdout.take().expect("piped"), std::io::stdout());
    let err = err.join().expect("stderr reader");
    if !child.wait()?.success() {
        bail!("cargo bench -p bicycle --bench analysis failed");
    }
    Ok((out, err))
}

fn tee(from: impl std::io::Read, mut to: impl Write) -> String {
    let mut kept = String::new();
    for line in BufReader::new(from).lines().map_while(Result::ok) {
        let _ = writeln!(to, "{line}");
        kept.push_str(&line);
        kept.push('\n');
    }
    kept
}

/// Our figures: divan's fastest, median and slowest sample by bench name [s], and the work of
/// `simulate_10_s`.
#[derive(Default)]
struct Ours {
    time: BTreeMap<String, Timing>,
    sim_evaluations: Option<f64>,
    sim_q4_end: Option<f64>,
}

impl Ours {
    fn parse(stdout: &str, stderr: &str) -> Ours {
        let mut ours = Ours::default();
        // Rows look like `├─ state_terms   211.4 ns │ 356.9 ns │ 215.1 ns │ 242.3 ns │ 100 │ 800`.
        for line in stdout.lines() {
            let Some(at) = line.find("─ ") else { continue };
            let columns: Vec<&str> = line[at + "─ ".len()..].split('│').collect();
            let mut first = columns[0].split_whitespace();
            let Some(name) = first.next() else { continue };
            let fastest = first.collect::<Vec<_>>().join(" ");
            let column = |i: usize| columns.get(i).and_then(|c| seconds(c));
            if let (Some(min), Some(max), Some(median)) = (seconds(&fastest), column(1), column(2)) {
                ours.time.insert(name.to_string(), Timing { median, min, max });
            }
        }
        // `simulate_10_s: 1142 derivative evaluations, 190 steps, q4(10 s) = 1.37e-3`
        if let Some(line) = stderr.lines().find(|l| l.starts_with("simulate_10_s:")) {
            let words: Vec<&str> = line.split_whitespace().collect();
            ours.sim_evaluations = words.get(1).and_then(|w| w.parse().ok());
            ours.sim_q4_end = words.last().and_then(|w| w.parse().ok());
        }
        ours
    }
}

/// `1.167 µs` as seconds.
fn seconds(text: &str) -> Option<f64> {
    let mut words = text.split_whitespace();
    let value: f64 = words.next()?.parse().ok()?;
    let scale = match words.next()? {
        "ps" => 1e-12,
        "ns" => 1e-9,
        "µs" | "us" => 1e-6,
        "ms" => 1e-3,
        "s" => 1.0,
        _ => return None,
    };
    Some(value * scale)
}

/// The operation count our generated code documents for `state_terms`.
fn ops_of_state_terms(root: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(root.join("generated/src/whipple.rs")).ok()?;
    let line = text.lines().find(|l| l.starts_with("/// Everything one state derivative needs"))?;
    line.trim_end_matches(" operations.").rsplit(' ').next()?.parse().ok()
}

/// `target/peers.json`.
struct Peers<'a>(&'a Value);

impl Peers<'_> {
    fn num(&self, path: &str) -> Option<f64> {
        path.split('.').try_fold(self.0, |v, key| v.get(key))?.as_f64()
    }
    fn text(&self, path: &str) -> String {
        let v = path.split('.').try_fold(self.0, |v, key| v.get(key));
        v.and_then(Value::as_str).unwrap_or("?").to_string()
    }
    /// A timing's median and spread, `{median, min, max}` in `unit` seconds.
    fn time(&self, path: &str, unit: f64) -> Option<Timing> {
        let get = |k: &str| self.num(&format!("{path}.{k}")).map(|x| x * unit);
        Some(Timing { median: get("median")?, min: get("min")?, max: get("max")? })
    }
}

/// A median and the spread around it [s]: divan's fastest and slowest samples for ours, the fastest
/// and slowest repetitions for a peer.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Timing {
    median: f64,
    min: f64,
    max: f64,
}

impl Timing {
    fn scaled(self, factor: f64) -> Timing {
        Timing { median: self.median * factor, min: self.min * factor, max: self.max * factor }
    }
}

fn table(ours: &Ours, peers: &Peers, our_ops: &Option<u64>) -> String {
    let na = || "n/a".to_string();
    let mut out = format!(
        "{:<44} {:>9} {:>10}  {:<29} {:>9} {:<22} {:>6} {:>7}\n",
        "", "ours", "(fastest)", "peer", "median", "[min .. max]", "ratio", "fastest"
    );
    let row = |what: &str, our: Option<Timing>, peer_name: &str, peer: Option<Timing>| {
        let ratio = |f: fn(&Timing) -> f64| match (our, peer) {
            (Some(o), Some(p)) => format!("{:.2}", f(&o) / f(&p)),
            _ => na(),
        };
        format!(
            "{what:<44} {:>9} {:>10}  {peer_name:<29} {:>9} {:<22} {:>6} {:>7}\n",
            our.map_or_else(na, |t| human(t.median)),
            our.map_or_else(na, |t| format!("({})", human(t.min))),
            peer.map_or_else(na, |t| human(t.median)),
            peer.map_or_else(String::new, |t| format!("[{} .. {}]", human(t.min), human(t.max))),
            ratio(|t| t.median),
            ratio(|t| t.min),
        )
    };
    let ns = 1e-9;
    let m = |name: &str| ours.time.get(name).copied();
    let sci = |x: Option<f64>, digits: usize| x.map_or_else(na, |x| format!("{x:.digits$e}"));
    out += &row("M, F (and B, b) at one state", m("state_terms"), "PyDy C M+F", peers.time("c.mf_ns", ns));
    out += &row(
        "state derivative (constrained)",
        m("state_derivative_one_state"),
        "PyDy C M+F+LU",
        peers.time("c.mf_lu_ns", ns),
    );
    out += &row(
        "  with the multipliers (linearisation's path)",
        m("accelerations_one_state"),
        "PyDy C M+F+LU",
        peers.time("c.mf_lu_ns", ns),
    );
    out += &row(
        "  M, F: SymPy's default LU, nudged 1e-12",
        m("state_terms"),
        "PyDy C M+F",
        peers.time("c_lu_nudged.mf_ns", ns),
    );
    out += &row(
        "  state derivative: same",
        m("state_derivative_one_state"),
        "PyDy C M+F+LU",
        peers.time("c_lu_nudged.mf_lu_ns", ns),
    );
    let nudged = |solver: &str| peers.num(&format!("c_lu_nudged.max_abs_udot_nudged.{solver}"));
    out += &format!(
        "  (nudged, LU's u' is wrong: max |u'| {} where the motion is steady, CRAMER's {}: a cost, not a result)\n",
        sci(nudged("LU"), 2),
        sci(nudged("CRAMER"), 1)
    );
    out += &row(
        "integrator right-hand side, one call",
        m("projected_state_derivative_one_state"),
        "PyDy Cython rhs from Python",
        peers.time("cython_rhs_one_call_ns", ns),
    );
    let peer_sim = peers.time("simulation.wall_s", 1.0);
    out += &row("10 s simulation at 5 m/s", m("simulate_10_s"), "solve_ivp RK45 + Cython rhs", peer_sim);
    let peer_evals = peers.num("simulation.rhs_evaluations");
    let per_eval = |t: Option<Timing>, n: Option<f64>| Some(t?.scaled(1.0 / n?));
    out += &row(
        "  per right-hand side evaluation",
        per_eval(m("simulate_10_s"), ours.sim_evaluations),
        "solve_ivp RK45 + Cython rhs",
        per_eval(peer_sim, peer_evals),
    );
    let count = |x: Option<f64>| x.map_or_else(na, |x| format!("{x:.0}"));
    out.push_str(&format!(
        "  right-hand side evaluations in the 10 s: ours {}, solve_ivp {}; roll q4 at 10 s: ours {}, PyDy {} \
         (PyDy's holonomic drift {})\n",
        count(ours.sim_evaluations),
        count(peer_evals),
        sci(ours.sim_q4_end, 6),
        sci(peers.num("simulation.q4_end"), 6),
        sci(peers.num("simulation.holonomic_residual_end"), 1),
    ));
    for solver in ["CRAMER", "LU"] {
        out.push_str(&format!(
            "SymPy KanesMethod(constraint_solver={solver:?}): derivation {}, CSE of M and F {} count_ops\n",
            peers.num(&format!("sympy.{solver}.derivation_s")).map_or_else(na, human),
            count(peers.num(&format!("sympy.{solver}.cse_ops"))),
        ));
    }
    out.push_str(&format!(
        "ours: state_terms {} operations (our lowering's count, not count_ops). ratio = ours / peer, of the \
         medians and of the fastest; M is {}x{}; gcc {}, sympy {}, pydy {}, cython {}, numpy {}, scipy {}\n",
        our_ops.map_or_else(na, |n| n.to_string()),
        count(peers.0.pointer("/mass_matrix_shape/0").and_then(Value::as_f64)),
        count(peers.0.pointer("/mass_matrix_shape/1").and_then(Value::as_f64)),
        peers.text("gcc_flags"),
        peers.text("versions.sympy"),
        peers.text("versions.pydy"),
        peers.text("versions.cython"),
        peers.text("versions.numpy"),
        peers.text("versions.scipy"),
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_divan_rows_and_the_simulation_line() {
        let stdout = "Timer precision: 17 ns\n\
            analysis                fastest       │ slowest       │ median        │ mean          │ samples │ iters\n\
            ├─ accelerations_one_state  1.149 µs      │ 19.4 µs       │ 1.167 µs      │ 1.459 µs      │ 100     │ 100\n\
            ╰─ sweep_1000_speeds        19.3 ms       │ 34.26 ms      │ 27.99 ms      │ 27.45 ms      │ 10      │ 10\n";
        let stderr =
            "simulate_10_s: 1142 derivative evaluations, 190 steps, q4(10 s) = 1.3718305706324667e-3\n";
        let ours = Ours::parse(stdout, stderr);
        assert_eq!(ours.time.len(), 2);
        let t = ours.time["accelerations_one_state"];
        assert!((t.median - 1.167e-6).abs() < 1e-15 && (t.min - 1.149e-6).abs() < 1e-15);
        assert!((t.max - 19.4e-6).abs() < 1e-15);
        assert!((ours.time["sweep_1000_speeds"].median - 27.99e-3).abs() < 1e-12);
        assert_eq!(ours.sim_evaluations, Some(1142.0));
        assert_eq!(ours.sim_q4_end, Some(1.3718305706324667e-3));
    }

    #[test]
    fn tabulates_ours_over_the_peer() {
        let mut ours = Ours::default();
        ours.time.insert("state_terms".into(), Timing { median: 200e-9, min: 150e-9, max: 900e-9 });
        let json = serde_json::json!({"c": {"mf_ns": {"median": 100.0, "min": 75.0, "max": 120.0}}});
        let text = table(&ours, &Peers(&json), &Some(1832));
        let line = text.lines().find(|l| l.starts_with("M, F")).unwrap();
        assert!(line.contains("200ns") && line.contains("[75.0ns .. 120ns]"), "{line}");
        assert!(line.trim_end().ends_with("2.00    2.00"), "{line}");
        assert!(text.lines().find(|l| l.starts_with("state derivative")).unwrap().contains("n/a"));
    }
}
