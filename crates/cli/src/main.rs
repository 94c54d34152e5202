//! The `bicycle` command line: parses arguments into the `bicycle` library's typed requests, calls
//! one command, and prints its report with the library's renderer (the library writing its chart
//! or figures first). No physics, no labels and no printing code of its own live here.

mod output;

use anyhow::Result;
use bicycle::chart::ImageFormat;
use bicycle::commands::{self, FiguresRequest, ResponseKind, ResponseRequest, VectorRequest};
use bicycle::params::ParamSpec;
use bicycle::report::Format;
use bicycle::simulate::SimulationConfig;
use bicycle::{control, modes, params, parse_assignments, response, System};
use clap::{Args, Parser, Subcommand, ValueEnum};
use output::{emit, emit_figures, emit_plotted, Bar};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "bicycle",
    version,
    about = "Equations of motion of bicycle-rider systems: evaluate, linearise, analyse"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Output formats.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
enum OutputFormat {
    /// Aligned text tables.
    #[default]
    Text,
    /// One JSON object.
    Json,
    /// One comma-separated table (linearize: one row per matrix entry, `matrix,row,column,value`).
    Csv,
}

impl From<OutputFormat> for Format {
    fn from(f: OutputFormat) -> Format {
        match f {
            OutputFormat::Text => Format::Text,
            OutputFormat::Json => Format::Json,
            OutputFormat::Csv => Format::Csv,
        }
    }
}

/// Image formats of `figures`.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
enum Image {
    /// Scalable vector graphics.
    #[default]
    Svg,
    /// PNG, drawn with a bundled font (the same bytes on any machine).
    Png,
}

impl From<Image> for ImageFormat {
    fn from(f: Image) -> ImageFormat {
        match f {
            Image::Svg => ImageFormat::Svg,
            Image::Png => ImageFormat::Png,
        }
    }
}

#[derive(Args)]
struct Common {
    /// Model from the catalogue (`bicycle models`).
    #[arg(long, default_value = "whipple")]
    model: String,
    /// Built-in parameter set (`benchmark`), built-in bicycle (`fisher`), or a file (Moore TOML,
    /// BicycleParameters benchmark text or raw measurements); BICYCLE+RIDER seats a rider
    /// (`rigid+jason`, `bike.txt+me.txt+me-cfg.txt`); parts join with `+`, a built-in tyre or tyre
    /// file among them (`benchmark+schwalbe-400kpa`). Default: the set the chapter analyses the
    /// model with (`benchmark` for the Whipple bicycle; `bicycle models` lists each).
    #[arg(long)]
    params: Option<String>,
    /// Override a parameter, NAME=VALUE (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Nominal speeds of the operating point besides the forward speed, e.g. a flywheel rate
    /// u9=-104.7 (rad/s) (not for eval, which takes every speed in --u).
    #[arg(long, value_name = "NAME=VALUE,...", default_value = "", allow_hyphen_values = true)]
    nominal: String,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    format: OutputFormat,
}

/// Monte Carlo over the parameters' uncertainties, on request.
#[derive(Args)]
struct Sampling {
    /// Also sample the parameters' uncertainties this many times (Monte Carlo, all cores) and report
    /// each result's mean and standard deviation beside the first-order ones.
    #[arg(long, value_name = "N")]
    samples: Option<usize>,
    /// Seed of the samples (the same seed, the same samples on any number of cores).
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

impl Sampling {
    fn get(&self) -> Option<bicycle::sensitivity::Samples> {
        self.samples.map(|count| bicycle::sensitivity::Samples { count, seed: self.seed })
    }
}

impl Common {
    /// `--params`, or the model's chapter set.
    fn params(&self) -> Result<String> {
        match &self.params {
            Some(params) => Ok(params.clone()),
            None => Ok(bicycle::system::chapter_set(bicycle::system::lookup(&self.model)?.info().components)),
        }
    }

    /// The system the options name, built once; its warnings go to stderr.
    fn system(&self) -> Result<System> {
        let set = self.set.iter().map(|s| params::parse_override(s)).collect::<Result<Vec<_>, _>>()?;
        let nominal = parse_assignments(&self.nominal)?;
        let system =
            System::from_spec(&self.model, &ParamSpec::parse(&self.params()?), &set)?.with_nominal(&nominal);
        for warning in system.warnings() {
            eprintln!("warning: {warning}");
        }
        Ok(system)
    }
}

/// Yeadon's density sets.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
enum Densities {
    /// Dempster (1955).
    #[default]
    Dempster,
    /// Chandler et al. (1975).
    Chandler,
    /// Clauser et al. (1969).
    Clauser,
}

impl From<Densities> for yeadon::DensitySet {
    fn from(d: Densities) -> yeadon::DensitySet {
        match d {
            Densities::Dempster => yeadon::DensitySet::Dempster,
            Densities::Chandler => yeadon::DensitySet::Chandler,
            Densities::Clauser => yeadon::DensitySet::Clauser,
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Kind {
    /// Response to a unit impulse at t = 0.
    Impulse,
    /// Response to a unit step at t = 0.
    Step,
    /// Bode magnitude and phase of every state.
    Frequency,
}

impl From<Kind> for ResponseKind {
    fn from(k: Kind) -> ResponseKind {
        match k {
            Kind::Impulse => ResponseKind::Impulse,
            Kind::Step => ResponseKind::Step,
            Kind::Frequency => ResponseKind::Frequency,
        }
    }
}

#[derive(Args)]
struct VectorArgs {
    /// Also report the unit eigenvectors (components over the reduced states), in every format.
    #[arg(long)]
    vectors: bool,
    /// The state whose eigenvector component is made real and positive (default: the largest);
    /// implies --vectors.
    #[arg(long, value_name = "STATE")]
    phase: Option<String>,
}

impl VectorArgs {
    fn request(&self) -> VectorRequest {
        VectorRequest { vectors: self.vectors || self.phase.is_some(), phase: self.phase.clone() }
    }
}

#[derive(Subcommand)]
enum Command {
    /// List the models: coordinates, speeds, inputs, parameters.
    Models {
        /// Output format.
        #[arg(long, value_enum, default_value_t)]
        format: OutputFormat,
    },
    /// Show a parameter set in Moore form.
    Params {
        /// Built-in set name or file.
        set: String,
        /// Only the parameters of this model.
        #[arg(long)]
        model: Option<String>,
        /// Print the set as a Moore-form TOML file (edit it and pass it back with --params FILE.toml).
        #[arg(long)]
        toml: bool,
        /// Show the bicycle in the benchmark form (Meijaard et al. 2007), as BicycleParameters prints
        /// it: a measured bicycle with every value it computes and its uncertainty.
        #[arg(long, conflicts_with_all = ["toml", "model"])]
        benchmark: bool,
        /// Output format.
        #[arg(long, value_enum, default_value_t)]
        format: OutputFormat,
    },
    /// Evaluate the state derivative at a state.
    Eval {
        #[command(flatten)]
        common: Common,
        /// Coordinates, e.g. q4=0.1,q7=0.05 (dependent ones are only starting guesses).
        #[arg(long, default_value = "", allow_hyphen_values = true)]
        q: String,
        /// Speeds, e.g. u4=0.5,u6=-10 (dependent ones are solved).
        #[arg(long, default_value = "", allow_hyphen_values = true)]
        u: String,
        /// Inputs, e.g. T7=1.
        #[arg(long, default_value = "", allow_hyphen_values = true)]
        r: String,
    },
    /// Linearise about the upright, straight-ahead motion at a speed.
    Linearize {
        #[command(flatten)]
        common: Common,
        /// Forward speed (m/s).
        #[arg(long, allow_hyphen_values = true, required_unless_present = "canonical")]
        speed: Option<f64>,
        /// Keep every independent state (contact position, yaw, wheel angles, forward speed).
        #[arg(long, conflicts_with = "canonical")]
        full: bool,
        /// Print the benchmark canonical matrices M, C1, K0, K2 instead (two-degree-of-freedom models).
        #[arg(long)]
        canonical: bool,
        #[command(flatten)]
        samples: Sampling,
    },
    /// Eigenvalues of the linear model against speed, modes named.
    Eig {
        #[command(flatten)]
        common: Common,
        #[command(flatten)]
        samples: Sampling,
        /// Speeds START:STOP:COUNT (COUNT values, both ends included).
        #[arg(long, allow_hyphen_values = true)]
        speeds: String,
        #[command(flatten)]
        vectors: VectorArgs,
        /// Also draw the eigenvalues against speed into this file (.svg or .png).
        #[arg(long, value_name = "FILE.svg|FILE.png")]
        plot: Option<PathBuf>,
    },
    /// Eigenvalues at one speed against a parameter (or a nominal speed such as `u9`), modes named.
    Sweep {
        #[command(flatten)]
        common: Common,
        /// Forward speed (m/s).
        #[arg(long, allow_hyphen_values = true)]
        speed: f64,
        /// NAME=START:STOP:COUNT.
        #[arg(long, allow_hyphen_values = true)]
        vary: String,
        #[command(flatten)]
        vectors: VectorArgs,
        /// Also draw the eigenvalues against the varied quantity into this file (.svg or .png).
        #[arg(long, value_name = "FILE.svg|FILE.png")]
        plot: Option<PathBuf>,
    },
    /// Impulse, step or frequency response of the linear model to one input.
    Response {
        /// Which response.
        #[arg(value_enum)]
        kind: Kind,
        #[command(flatten)]
        common: Common,
        /// Forward speed (m/s).
        #[arg(long, allow_hyphen_values = true)]
        speed: f64,
        /// The input (`bicycle models` lists them), e.g. T4, T7, Fcl.
        #[arg(long)]
        input: String,
        /// Duration of an impulse or step response (s).
        #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
        t_end: f64,
        /// Number of output times of an impulse or step response.
        #[arg(long, default_value_t = 501, allow_hyphen_values = true, value_parser = count)]
        outputs: usize,
        /// Frequencies START:STOP:COUNT (rad/s), logarithmically spaced.
        #[arg(long, default_value = "0.1:100:200", allow_hyphen_values = true)]
        frequencies: String,
        /// Also draw the response into this file (.svg or .png; a Bode plot for `frequency`).
        #[arg(long, value_name = "FILE.svg|FILE.png")]
        plot: Option<PathBuf>,
    },
    /// Nonlinear simulation from the upright motion, with energy and constraint residuals.
    Simulate {
        #[command(flatten)]
        common: Common,
        /// Forward speed of the initial upright motion (m/s).
        #[arg(long, allow_hyphen_values = true)]
        speed: f64,
        /// Duration (s).
        #[arg(long, allow_hyphen_values = true)]
        t_end: f64,
        /// Changes to the initial state, e.g. u4=0.5 (a roll-rate kick); dependents are re-solved.
        #[arg(long, default_value = "", allow_hyphen_values = true)]
        init: String,
        /// Number of output times from 0 to T (and the fall, if the bicycle falls).
        #[arg(long, default_value_t = 101, allow_hyphen_values = true, value_parser = count)]
        outputs: usize,
        /// Stop when the roll angle reaches this magnitude (rad).
        #[arg(long, default_value_t = std::f64::consts::FRAC_PI_3, allow_hyphen_values = true)]
        fall_angle: f64,
        /// Hold an input at a value over an interval, INPUT=VALUE:START:END (repeatable): the kick
        /// plate's lateral push on the rear tyre is Fyr=50:0.5:0.6 (N, s).
        #[arg(long = "pulse", value_name = "INPUT=VALUE:START:END", allow_hyphen_values = true)]
        pulses: Vec<String>,
        /// With tyres named in the parameters, use the model's linear tyre law instead of each
        /// tyre's full law (the Magic Formula).
        #[arg(long)]
        linear_tyres: bool,
        /// Also draw the lateral coordinates against time into this file (.svg or .png).
        #[arg(long, value_name = "FILE.svg|FILE.png")]
        plot: Option<PathBuf>,
    },
    /// Every figure of the chapter the models can draw, with its data as CSV and an index.
    Figures {
        /// Directory to write into (created if needed). Files in it that `figures` did not write
        /// are never replaced without --force.
        #[arg(long)]
        out: String,
        /// Image format.
        #[arg(long, value_enum, default_value_t)]
        format: Image,
        /// Replace files in the directory that `figures` did not write.
        #[arg(long)]
        force: bool,
        /// Only these figures, e.g. --only 4.2,4.14.
        #[arg(long, value_name = "NUMBER,...", value_delimiter = ',')]
        only: Vec<String>,
    },
    /// A rider's body from Yeadon's inertia model: whole body and segments, or seated on a bicycle.
    Rider {
        /// A built-in rider (aurelia, charlie, child, chris, jason, luke, mont) or a Yeadon
        /// measurement file.
        rider: String,
        /// A Yeadon configuration file (joint angles; its somersault is the hunch when seated).
        #[arg(long, value_name = "FILE")]
        cfg: Option<String>,
        /// Segment densities.
        #[arg(long, value_enum, default_value_t)]
        densities: Densities,
        /// Seat the rider on this bicycle: a built-in one (balanceassistv1, browser, browserins,
        /// crescendo, gyro, rigid, rigidcl, silver, stratos, yellow, yellowrev) or a file (raw
        /// measurements, or a TOML bicycle with its seating measurements).
        #[arg(long, value_name = "BICYCLE|FILE")]
        seat_on: Option<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t)]
        format: OutputFormat,
    },
    /// The bicycle with a rider in the loop (Hess, Moore and Hubbard's manual control model):
    /// gains, crossovers, closed-loop eigenvalues and the handling quality metric; or, with
    /// `lane-change`, the tracking of a lane change.
    Control {
        /// `lane-change` to simulate the tracking task instead.
        #[arg(value_enum)]
        task: Option<ControlTask>,
        #[command(flatten)]
        common: Common,
        /// Forward speed (m/s).
        #[arg(long, allow_hyphen_values = true, required_unless_present = "speeds")]
        speed: Option<f64>,
        /// Speeds START:STOP:COUNT (COUNT values, both ends included).
        #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["speed", "vary"])]
        speeds: Option<String>,
        /// A parameter NAME=START:STOP:COUNT to vary at --speed.
        #[arg(long, allow_hyphen_values = true)]
        vary: Option<String>,
        /// The rider's torque.
        #[arg(long, value_enum, default_value_t)]
        input: ControlInput,
        /// The inner loops' gain rule.
        #[arg(long, value_enum, default_value_t)]
        rule: ControlRule,
        /// Give a loop's gain instead of its rule, NAME=VALUE (kDelta, kPhiDot, kPhi, kPsi, kY;
        /// repeatable).
        #[arg(long = "gain", value_name = "NAME=VALUE", allow_hyphen_values = true)]
        gains: Vec<String>,
        /// The lane change of `lane-change`.
        #[arg(long, value_enum, default_value_t)]
        lane: LaneKind,
        /// Also draw the loops and the metric (or the lane change) into this file (.svg or .png).
        #[arg(long, value_name = "FILE.svg|FILE.png")]
        plot: Option<PathBuf>,
    },
    /// The bicycle with the lowest handling quality metric at a speed: CMA-ES over chosen
    /// parameters within bounds (HumanControl's optimal_bicycle.m), printed and saved as a set.
    Optimise {
        #[command(flatten)]
        common: Common,
        /// Forward speed (m/s).
        #[arg(long, allow_hyphen_values = true)]
        speed: f64,
        /// A variable NAME=LOWER:UPPER: a model parameter (if22) or a benchmark quantity (w, c,
        /// lam, rF, ...), repeatable.
        #[arg(long, allow_hyphen_values = true, required = true)]
        vary: Vec<String>,
        /// The rider's torque.
        #[arg(long, value_enum, default_value_t)]
        input: ControlInput,
        /// The inner loops' gain rule.
        #[arg(long, value_enum, default_value_t)]
        rule: ControlRule,
        /// Most objective evaluations.
        #[arg(long, default_value_t = 600)]
        max_evaluations: usize,
        /// Random seed of the search (the same seed, the same result).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Save the optimal bicycle's parameter set to this TOML file.
        #[arg(long, value_name = "FILE.toml")]
        out: Option<PathBuf>,
    },
    /// The web explorer: every model, bicycle and rider in the browser (prints its address).
    Serve {
        /// The port.
        #[arg(long, default_value_t = 8000)]
        port: u16,
        /// The address to listen on (127.0.0.1, this machine only, unless told otherwise).
        #[arg(long, default_value = "127.0.0.1")]
        host: std::net::IpAddr,
    },
    /// Many parameter sets, each analysed the same way, into one table (CSV or Parquet), on all
    /// cores, resumable: a grid (--vary, repeatable), samples (--samples of the set's uncertainties,
    /// --sample NAME=normal:MEAN:STD|uniform:LOW:HIGH), or a list of sets (--sets).
    Study {
        #[command(flatten)]
        common: Common,
        /// NAME=START:STOP:COUNT, repeatable: every combination (the last varying fastest).
        #[arg(long, allow_hyphen_values = true)]
        vary: Vec<String>,
        /// Samples of the set's uncertainties (and of each --sample distribution).
        #[arg(long, value_name = "N")]
        samples: Option<usize>,
        /// Seed of the samples (row i draws from its own stream of it).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// NAME=normal:MEAN:STD or NAME=uniform:LOW:HIGH, drawn in each sample (repeatable).
        #[arg(long, allow_hyphen_values = true)]
        sample: Vec<String>,
        /// Parameter sets joined by commas (`rigid+jason,fisher+chris`), or `builtin-pairs`: every
        /// built-in rider on every built-in bicycle.
        #[arg(long)]
        sets: Option<String>,
        /// What each row computes: critical-speeds, eig@SPEED, hqm@SPEED, joined by commas.
        #[arg(long, default_value = "critical-speeds")]
        results: String,
        /// Highest speed searched for critical speeds (m/s).
        #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
        max_speed: f64,
        /// The table's file: .csv or .parquet.
        #[arg(long, value_name = "FILE.csv|FILE.parquet")]
        out: PathBuf,
        /// Carry on after the rows an earlier run of the same study wrote.
        #[arg(long)]
        resume: bool,
    },
    /// Derivatives and elasticities of the critical speeds (or of the eigenvalues at --speed) with
    /// respect to every parameter, ranked, with a tornado plot.
    Sensitivity {
        #[command(flatten)]
        common: Common,
        /// The eigenvalues at this speed (m/s) instead of the critical speeds.
        #[arg(long, allow_hyphen_values = true)]
        speed: Option<f64>,
        /// Highest speed searched for critical speeds (m/s).
        #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
        max_speed: f64,
        /// The bicycle's parameters in benchmark form (w, c, lam, rF, mB, ...), not Moore's.
        #[arg(long)]
        benchmark: bool,
        /// Also draw the elasticities as tornado plots into this file (.svg or .png).
        #[arg(long, value_name = "FILE.svg|FILE.png")]
        plot: Option<PathBuf>,
    },
    /// Bifurcation, weave and capsize speeds (with their uncertainties where the parameters have them).
    CriticalSpeeds {
        #[command(flatten)]
        common: Common,
        #[command(flatten)]
        samples: Sampling,
        /// Highest speed searched (m/s).
        #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
        max_speed: f64,
    },
}

/// What `control` does besides designing the controller.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ControlTask {
    /// Track a lane change.
    LaneChange,
}

/// The rider's torque.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
enum ControlInput {
    /// Steer torque (all five loops).
    #[default]
    Steer,
    /// Roll torque (the steer loop is not fed back).
    Roll,
}

/// The inner loops' gain rule.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
enum ControlRule {
    /// A 10 dB resonant peak of the steer and roll-rate closed loops (the 2012 paper, every
    /// HumanControl gains file).
    #[default]
    Published,
    /// Damping ratios 0.1289 and 0.0855 of their closed loops' resonant poles (HumanControl since 2016).
    PolePlacement,
}

/// The lane change.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
enum LaneKind {
    /// Into the next lane and back.
    #[default]
    Double,
    /// Into the next lane.
    Single,
}

/// The controller's options from the command line's.
fn control_options(input: ControlInput, rule: ControlRule, gains: &[String]) -> Result<control::Options> {
    let input = match input {
        ControlInput::Steer => control::Input::Steer,
        ControlInput::Roll => control::Input::Roll,
    };
    let rule = match rule {
        ControlRule::Published => control::Rule::Published,
        ControlRule::PolePlacement => control::Rule::PolePlacement,
    };
    let mut options = control::Options { input, rule, ..Default::default() };
    for (name, value) in gains.iter().map(|g| params::parse_override(g)).collect::<Result<Vec<_>, _>>()? {
        options.fixed[control::Loop::by_gain(&name)?.index()] = Some(value);
    }
    Ok(options)
}

/// A count of output times: a whole number of at least two (the library bounds it above).
fn count(text: &str) -> Result<usize, String> {
    match text.trim().parse::<i128>() {
        Ok(n) if n >= 2 => usize::try_from(n).map_err(|_| format!("{n} is too large")),
        Ok(n) => Err(format!("{n} is too few: it must be at least 2 (both ends of the time range)")),
        Err(_) => Err("it must be a whole number of at least 2".to_string()),
    }
}

/// clap's error text on one line: its lines up to the usage, joined, without the closing hint.
fn one_sentence(text: &str) -> String {
    text.lines()
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Each command: parse its arguments, call the library, print the report.
fn run(cli: Cli, bar: &Bar) -> Result<()> {
    match cli.command {
        Command::Models { format } => emit(&commands::models(), format.into()),
        Command::Params { set, model, toml: true, .. } => {
            output::write(&commands::params(&set, model.as_deref(), commands::Form::Moore)?.toml())
        }
        Command::Params { set, model, benchmark, format, .. } => {
            let form = if benchmark { commands::Form::Benchmark } else { commands::Form::Moore };
            emit(&commands::params(&set, model.as_deref(), form)?, format.into())
        }
        Command::Eval { common, q, u, r } => {
            let [q, u, r] = [q, u, r].map(|s| parse_assignments(&s));
            emit(&commands::eval(&common.system()?, &q?, &u?, &r?)?, common.format.into())
        }
        Command::Linearize { common, canonical: true, .. } => {
            emit(&commands::canonical(&common.system()?)?, common.format.into())
        }
        Command::Linearize { common, speed, full, samples, .. } => {
            let speed = speed.expect("clap requires --speed unless --canonical is given");
            emit(&commands::linearize(&common.system()?, speed, full, samples.get())?, common.format.into())
        }
        Command::Eig { common, speeds, vectors, plot, samples } => {
            let speeds = modes::parse_range(&speeds)?;
            let report = commands::eig(&common.system()?, &speeds, &vectors.request(), samples.get(), bar)?;
            emit_plotted(&report, plot.as_deref(), common.format.into())
        }
        Command::Sweep { common, speed, vary, vectors, plot } => {
            let (name, values) = modes::parse_vary(&vary)?;
            let report = commands::sweep(&common.system()?, speed, &name, &values, &vectors.request(), bar)?;
            emit_plotted(&report, plot.as_deref(), common.format.into())
        }
        Command::Response { kind, common, speed, input, t_end, outputs, frequencies, plot } => {
            let kind = ResponseKind::from(kind);
            let frequencies = if kind == ResponseKind::Frequency {
                response::parse_log_range(&frequencies)?
            } else {
                Vec::new()
            };
            let request = ResponseRequest { kind, speed, input, t_end, outputs, frequencies };
            let report = commands::response(&common.system()?, &request)?;
            emit_plotted(&report, plot.as_deref(), common.format.into())
        }
        Command::Simulate { common, speed, t_end, init, outputs, fall_angle, pulses, linear_tyres, plot } => {
            let initial = parse_assignments(&init)?;
            let pulses =
                pulses.iter().map(|p| bicycle::simulate::Pulse::parse(p)).collect::<Result<_, _>>()?;
            let config = SimulationConfig {
                speed,
                t_end,
                outputs,
                initial,
                fall_angle,
                pulses,
                linear_tyres,
                ..Default::default()
            };
            let report = commands::simulate(&common.system()?, &config, bar)?;
            emit_plotted(&report, plot.as_deref(), common.format.into())
        }
        Command::Figures { out, format, force, only } => {
            let request = FiguresRequest { out: PathBuf::from(out), format: format.into(), force, only };
            emit_figures(&commands::figures(&request, bar)?)
        }
        Command::Rider { rider, cfg, densities, seat_on, format } => {
            let report = commands::rider(&rider, cfg.as_deref(), densities.into(), seat_on.as_deref())?;
            emit(&report, format.into())
        }
        Command::Control { task, common, speed, speeds, vary, input, rule, gains, lane, plot } => {
            let options = control_options(input, rule, &gains)?;
            let system = common.system()?;
            if task == Some(ControlTask::LaneChange) {
                let speed = speed.ok_or_else(|| anyhow::anyhow!("control lane-change needs --speed"))?;
                let lane = match lane {
                    LaneKind::Double => control::Lane::Double,
                    LaneKind::Single => control::Lane::Single,
                };
                let report = commands::lane_change_run(&system, &options, speed, lane)?;
                return emit_plotted(&report, plot.as_deref(), common.format.into());
            }
            let at = match (speed, speeds, vary) {
                (_, Some(speeds), _) => commands::At::Speeds(modes::parse_range(&speeds)?),
                (Some(speed), None, Some(vary)) => {
                    let (name, values) = modes::parse_vary(&vary)?;
                    commands::At::Vary { name, values, speed }
                }
                (Some(speed), None, None) => commands::At::Speed(speed),
                (None, None, _) => unreachable!("clap requires --speed or --speeds"),
            };
            emit_plotted(&commands::control(&system, &options, &at)?, plot.as_deref(), common.format.into())
        }
        Command::Optimise { common, speed, vary, input, rule, max_evaluations, seed, out } => {
            let options = control_options(input, rule, &[])?;
            if let Some(out) = &out {
                bicycle::files::check_parameter_set_path(out)?;
            }
            let variables = vary.iter().map(|v| commands::parse_bounds(v)).collect::<Result<Vec<_>, _>>()?;
            let budget = control::optimise::Budget { evaluations: max_evaluations, seed };
            let report = commands::optimise(&common.system()?, speed, &options, &variables, budget)?;
            if let Some(out) = out {
                bicycle::files::write_parameter_set(&report.set, &out)?;
            }
            emit(&report, common.format.into())
        }
        Command::Serve { port, host } => {
            bicycle_serve::run(std::net::SocketAddr::new(host, port))
                .map_err(|e| anyhow::anyhow!("the explorer cannot serve on {host}:{port}: {e}"))?;
            Ok(())
        }
        Command::Study { common, vary, samples, seed, sample, sets, results, max_speed, out, resume } => {
            let design =
                bicycle::study::design_from(&vary, samples.map(|n| (n, seed)), &sample, sets.as_deref())?;
            let spec = bicycle::study::StudySpec {
                model: common.model.clone(),
                params: common.params()?,
                set: common.set.iter().map(|s| params::parse_override(s)).collect::<Result<Vec<_>, _>>()?,
                design,
                results: bicycle::study::parse_results(&results)?,
                max_speed,
            };
            let study = bicycle::study::Study::new(spec)?;
            emit(&bicycle::study::run(&study, &out, resume, bar)?, common.format.into())
        }
        Command::Sensitivity { common, speed, max_speed, benchmark, plot } => {
            let report = commands::sensitivity(&common.system()?, speed, max_speed, benchmark)?;
            emit_plotted(&report, plot.as_deref(), common.format.into())
        }
        Command::CriticalSpeeds { common, max_speed, samples } => emit(
            &commands::critical_speeds(&common.system()?, max_speed, samples.get(), bar)?,
            common.format.into(),
        ),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version: clap's own text on stdout.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("{} (see --help)", one_sentence(&e.render().to_string()));
            return ExitCode::from(2);
        }
    };
    let bar = Bar::new();
    let result = run(cli, &bar);
    bar.finish();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
