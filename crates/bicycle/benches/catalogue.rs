//! The numeric figures of every catalogue model, for `cargo xtask bench`, which runs this
//! (`cargo bench -p bicycle --bench catalogue -- [MODEL...]`) beside `models/benches/catalogue.rs` and
//! tabulates both: one state derivative (upright at 4 m/s), one linearisation with eigenvalues (at
//! 5 m/s), a 1,000-speed sweep (0 to 10 m/s, modes tracked and named), a 10 s simulation at rtol =
//! atol = 1e-8 (from the upright motion at 5 m/s, or at the model's most stable speed if it is
//! unstable there, with a roll rate of 0.5 rad/s), and the rider in the loop (a controller at 5 m/s,
//! at 100 speeds, and for the Whipple bicycle an optimisation), each model with a parameter set that
//! fits it.
//!
//! Timed with `Instant`; the output is one line per measurement, `time <TAB> model <TAB> what <TAB>
//! calls per sample <TAB> seconds per call of each sample`, plus `ops` and `note` lines. Each model's
//! samples are taken round-robin with a baseline's (a dense 13 x 13 LU solve, the size of the Whipple
//! saddle point), so figures can be compared as ratios on a noisy machine.

#[path = "../../../models/benches/common/sampling.rs"]
mod sampling;

use bicycle::linear::upright;
use bicycle::{commands, control};
// Each model is measured with the chapter's set for it; a model not listed, with the first
// built-in set that fits it.
use bicycle::modes::{
    critical_speeds, critical_speeds_scanned, eigenvalues_at, linspace, speed_sweep, Vectors,
};
use bicycle::sensitivity::{critical_speed_derivatives, linear_derivatives};
use bicycle::simulate::{simulate, SimulationConfig};
use bicycle::study::{Design, Quantity, Study, StudySpec};
use bicycle::system::CHAPTER_SETS as PARAMETERS;
use bicycle::System;
use kane_runtime::{state_derivative, DMatrix, DVector, Workspace};
use sampling::Run;
use std::hint::black_box;
use std::time::Duration;

/// How long one sample of a fast measurement lasts (calls are repeated to fill it).
const FILL: Duration = Duration::from_millis(2);

fn main() {
    let wanted: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    for model in bicycle::models::catalogue() {
        let name = model.info().name;
        if !wanted.is_empty() && !wanted.iter().any(|w| w == name) {
            continue;
        }
        let system = match system(name) {
            Ok(s) => s,
            Err(e) => {
                println!("note\t{name}\tno parameter set fits it: {e}");
                continue;
            }
        };
        measure_model(&system);
    }
}

/// The model `name` with its parameter set (see [`PARAMETERS`]).
fn system(name: &str) -> Result<System, bicycle::BicycleError> {
    if let Some((_, set)) = PARAMETERS.iter().find(|(m, _)| *m == name) {
        return System::new(name, set, &[]);
    }
    let fits = bicycle::params::BUILTIN_NAMES.iter().find_map(|set| System::new(name, set, &[]).ok());
    fits.map_or_else(|| System::new(name, "benchmark", &[]), Ok)
}

fn measure_model(s: &System) {
    let info = s.info();
    let name = info.name;
    println!("note\t{name}\tparameters {}", s.set().name);
    for (function, ops) in info.operation_counts {
        println!("ops\t{name}\t{function}\t{ops}");
    }

    let (q, u) = upright(s, 4.0).expect("the upright motion at 4 m/s");
    let x: Vec<f64> = q.iter().chain(&u).copied().collect();
    let r = vec![0.0; info.nr()];
    let mut dx = vec![0.0; x.len()];
    let mut ws = Workspace::new(s.model());
    let one = move || {
        state_derivative(s.model(), black_box(&x), &r, s.p(), &mut ws, &mut dx).expect("a state derivative");
    };
    let eig = || {
        black_box(eigenvalues_at(s, black_box(5.0)).expect("eigenvalues at 5 m/s"));
    };
    let speeds = linspace(0.0, 10.0, 1000);
    let sweep = speed_sweep(s, &speeds, Vectors::None).expect("a sweep from 0 to 10 m/s");
    let sweep_once = || {
        black_box(speed_sweep(s, black_box(&speeds), Vectors::None).expect("a sweep from 0 to 10 m/s"));
    };
    // The critical speeds up to 10 m/s: solved on the characteristic polynomial where the model
    // has four states, else scanned (then the two rows are the same work); and the scan itself.
    let critical = || {
        black_box(critical_speeds(s, black_box(10.0)).expect("critical speeds"));
    };
    let critical_scan = || {
        black_box(critical_speeds_scanned(s, black_box(10.0)).expect("critical speeds"));
    };
    // Issue 26: the derivatives of the reduced model along every parameter and the speed (through
    // the generated code over dual numbers), the critical speeds' derivatives, and one row of a
    // study (a set drawn, checked and built, then its critical speeds).
    let derivatives = || {
        black_box(linear_derivatives(s, black_box(5.0)).expect("derivatives at 5 m/s"));
    };
    let speeds_now = critical_speeds(s, 10.0).expect("critical speeds");
    let critical_derivatives = move || {
        black_box(critical_speed_derivatives(s, black_box(&speeds_now)).expect("their derivatives"));
    };
    let row = Study::new(StudySpec {
        model: name.to_string(),
        params: "rigid".into(),
        set: Vec::new(),
        design: Design::Samples { count: 1_000_000, seed: 1, distributions: Vec::new() },
        results: vec![Quantity::CriticalSpeeds],
        max_speed: 10.0,
    })
    .ok();
    let mut runs: Vec<Run> = vec![
        Run::new("baseline_lu_13", FILL, lu_13()),
        Run::new("parameter_derivatives", FILL, Box::new(derivatives)),
        Run::new("critical_speed_derivatives", Duration::ZERO, Box::new(critical_derivatives)),
        Run::new("state_derivative", FILL, Box::new(one)),
        Run::new("linearize_eigenvalues", FILL, Box::new(eig)),
        Run::new("sweep_1000", Duration::ZERO, Box::new(sweep_once)),
        Run::new("critical_speeds", FILL, Box::new(critical)),
        Run::new("critical_speeds_scan", Duration::ZERO, Box::new(critical_scan)),
    ];
    // A row of a million-sample study of the measured Rigid's uncertainties (where the model takes
    // the Rigid alone: the Whipple bicycle and its lateral-force extension).
    if let Some(study) = row {
        let mut i = 0usize;
        let one_row = move || {
            i = (i + 1) % study.len();
            black_box(study.row(black_box(i)));
        };
        runs.push(Run::new("study_row", FILL, Box::new(one_row)));
    }

    // 5 m/s, or where the model is most stable if it is unstable there (a fall ends the run early).
    let roll = s.role("roll").expect("a roll coordinate");
    let largest_real = |step: usize| sweep.eigenvalues[step].iter().map(|z| z.re).fold(f64::MIN, f64::max);
    let at_5 = speeds.iter().position(|&v| v >= 5.0).unwrap_or(0);
    let speed = if largest_real(at_5) < 0.0 {
        5.0
    } else {
        let most = (0..speeds.len()).min_by(|&i, &j| largest_real(i).total_cmp(&largest_real(j)));
        (speeds[most.unwrap_or(at_5)] * 100.0).round() / 100.0
    };
    let config = SimulationConfig {
        speed,
        t_end: 10.0,
        outputs: 2,
        initial: vec![(info.speeds[roll].name.to_string(), 0.5)],
        tolerance: (1e-8, 1e-8),
        ..SimulationConfig::default()
    };
    match simulate(s, &config) {
        Ok(run) => {
            let fell = run.fell.map_or(String::new(), |t| format!(", falls at {t:.2} s and stops there"));
            println!("note\t{name}\tsimulation at {speed} m/s from u4 = 0.5 rad/s{fell}");
            let sim = move || {
                black_box(simulate(s, black_box(&config)).expect("the simulation runs"));
            };
            runs.push(Run::new("simulate_10s", Duration::ZERO, Box::new(sim)));
        }
        Err(e) => println!("note\t{name}\tsimulation fails: {e}"),
    }
    // The rider in the loop (Hess, Moore and Hubbard's manual controller): the gains by the
    // published rules with every loop, the stability and the metric at 5 m/s; the metric at 100
    // speeds from 3 to 10 m/s; and, for the Whipple bicycle, HumanControl's optimisation of trail,
    // wheelbase, steer axis tilt and front wheel radius (600 evaluations).
    let options = control::Options::default();
    match control::design(s, 5.0, &options) {
        Ok(Ok(_)) => {
            let one = move || {
                black_box(control::design(s, black_box(5.0), &options).expect("a controller at 5 m/s").ok());
            };
            runs.push(Run::new("control_one_speed", FILL, Box::new(one)));
            let at = commands::At::Speeds(linspace(3.0, 10.0, 100));
            let hundred = move || {
                black_box(commands::control(s, &options, black_box(&at)).expect("controllers at 100 speeds"));
            };
            runs.push(Run::new("control_100_speeds", Duration::ZERO, Box::new(hundred)));
        }
        Ok(Err(f)) => println!("note\t{name}\tno controller at 5 m/s: {f}"),
        Err(e) => println!("note\t{name}\tcontrol fails: {e}"),
    }
    if name == "whipple" {
        let variables: Vec<_> = ["c=0:0.3", "w=0.5:2", "lam=0:1.2", "rF=0.1:0.6"]
            .iter()
            .map(|v| commands::parse_bounds(v).expect("bounds"))
            .collect();
        let optimise = move || {
            let budget = control::optimise::Budget::default();
            black_box(commands::optimise(s, 5.0, &options, &variables, budget).expect("an optimum"));
        };
        runs.push(Run::new("optimise", Duration::ZERO, Box::new(optimise)));
    }
    // Round-robin samples, so a change in the machine's speed affects every figure alike.
    for _ in 0..ROUNDS {
        for run in &mut runs {
            run.sample();
        }
    }
    for run in &runs {
        report(name, run.what, run.calls, &run.times);
    }
}

/// Rounds of samples of each model's figures.
const ROUNDS: usize = 11;

/// The baseline: a dense 13 x 13 LU solve with nalgebra.
fn lu_13() -> Box<dyn FnMut()> {
    let n = 13;
    let a = DMatrix::from_fn(n, n, |i, j| if i == j { 4.0 } else { 1.0 / (1.0 + (i + 2 * j) as f64) });
    let b = DVector::from_fn(n, |i, _| i as f64);
    Box::new(move || {
        black_box(black_box(a.clone()).lu().solve(&b));
    })
}

fn report(model: &str, what: &str, calls: usize, times: &[f64]) {
    let times: Vec<String> = times.iter().map(|t| format!("{t:e}")).collect();
    println!("time\t{model}\t{what}\t{calls}\t{}", times.join(" "));
}
