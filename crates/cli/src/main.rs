//! The `bicycle` command line: a thin shell over the `bicycle` library (parsing and printing only).

mod output;

use anyhow::Result;
use bicycle::{linear, modes, params, parse_assignments, response, simulate, System};
use clap::{Args, Parser, Subcommand, ValueEnum};
use output::{print_json, Table};
use serde_json::{json, Map, Value};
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

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
enum Format {
    /// Aligned text tables.
    #[default]
    Text,
    /// One JSON object.
    Json,
    /// Comma-separated values.
    Csv,
}

#[derive(Args)]
struct Common {
    /// Model from the catalogue (`bicycle models`).
    #[arg(long, default_value = "whipple")]
    model: String,
    /// Built-in parameter set (`benchmark`) or a file (Moore TOML, or BicycleParameters text).
    #[arg(long, default_value = "benchmark")]
    params: String,
    /// Override a parameter, NAME=VALUE (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Nominal speeds of the operating point besides the forward speed, e.g. a flywheel rate
    /// u9=-104.7 (rad/s) (linearize, eig, sweep, critical-speeds).
    #[arg(long, value_name = "NAME=VALUE,...", default_value = "", allow_hyphen_values = true)]
    nominal: String,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
}

impl Common {
    fn system(&self) -> Result<System> {
        let overrides = self.set.iter().map(|s| params::parse_override(s)).collect::<Result<Vec<_>, _>>()?;
        let nominal = parse_assignments(&self.nominal)?;
        Ok(System::new(&self.model, &self.params, &overrides)?.with_nominal(&nominal))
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

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ResponseKind {
    /// Response to a unit impulse at t = 0.
    Impulse,
    /// Response to a unit step at t = 0.
    Step,
    /// Bode magnitude and phase of every state.
    Frequency,
}

#[derive(Args)]
struct VectorArgs {
    /// Also report the unit eigenvectors (components over the reduced states).
    #[arg(long)]
    vectors: bool,
    /// The state whose eigenvector component is made real and positive (default: the largest).
    #[arg(long, value_name = "STATE", requires = "vectors")]
    phase: Option<String>,
}

impl VectorArgs {
    fn choice(&self, system: &System, v: f64) -> Result<modes::Vectors> {
        if !self.vectors {
            return Ok(modes::Vectors::None);
        }
        let k = self.phase.as_deref().map(|s| modes::state_index(system, v, s)).transpose()?;
        Ok(modes::Vectors::Phase(k))
    }
}

#[derive(Subcommand)]
enum Command {
    /// List the models: coordinates, speeds, inputs, parameters.
    Models {
        /// Output format.
        #[arg(long, value_enum, default_value_t)]
        format: Format,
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
        /// Output format.
        #[arg(long, value_enum, default_value_t)]
        format: Format,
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
    },
    /// Eigenvalues of the linear model against speed.
    Eig {
        #[command(flatten)]
        common: Common,
        /// Speeds START:STOP:COUNT (COUNT values, both ends included).
        #[arg(long, allow_hyphen_values = true)]
        speeds: String,
        #[command(flatten)]
        vectors: VectorArgs,
        /// Also draw the eigenvalues against speed into this SVG file.
        #[arg(long, value_name = "FILE.svg")]
        plot: Option<String>,
    },
    /// Eigenvalues at one speed against a parameter (or a nominal speed such as `u9`).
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
        /// Also draw the eigenvalues against the varied quantity into this SVG file.
        #[arg(long, value_name = "FILE.svg")]
        plot: Option<String>,
    },
    /// Impulse, step or frequency response of the linear model to one input.
    Response {
        /// Which response.
        #[arg(value_enum)]
        kind: ResponseKind,
        #[command(flatten)]
        common: Common,
        /// Forward speed (m/s).
        #[arg(long, allow_hyphen_values = true)]
        speed: f64,
        /// The input (`bicycle models` lists them), e.g. T4, T7, Fcl.
        #[arg(long)]
        input: String,
        /// Duration of an impulse or step response (s).
        #[arg(long, default_value_t = 5.0)]
        t_end: f64,
        /// Number of output times of an impulse or step response.
        #[arg(long, default_value_t = 501)]
        outputs: usize,
        /// Frequencies START:STOP:COUNT (rad/s), logarithmically spaced.
        #[arg(long, default_value = "0.1:100:200")]
        frequencies: String,
        /// Also draw the response into this SVG file (magnitude against log10 frequency for `frequency`).
        #[arg(long, value_name = "FILE.svg")]
        plot: Option<String>,
    },
    /// Nonlinear simulation from the upright motion, with energy and constraint residuals.
    Simulate {
        #[command(flatten)]
        common: Common,
        /// Forward speed of the initial upright motion (m/s).
        #[arg(long, allow_hyphen_values = true)]
        speed: f64,
        /// Duration (s).
        #[arg(long)]
        t_end: f64,
        /// Changes to the initial state, e.g. u4=0.5 (a roll-rate kick); dependents are re-solved.
        #[arg(long, default_value = "", allow_hyphen_values = true)]
        init: String,
        /// Number of output times from 0 to T.
        #[arg(long, default_value_t = 101)]
        outputs: usize,
        /// Stop when the roll angle reaches this magnitude (rad).
        #[arg(long, default_value_t = std::f64::consts::FRAC_PI_3)]
        fall_angle: f64,
        /// Also draw the lateral coordinates against time into this SVG file.
        #[arg(long, value_name = "FILE.svg")]
        plot: Option<String>,
    },
    /// Every figure of the chapter the models can draw, as SVG with its data as CSV.
    Figures {
        /// Directory to write into (created if needed).
        #[arg(long)]
        out: String,
    },
    /// A rider's body from Yeadon's inertia model: whole body and segments, or seated on a bicycle.
    Rider {
        /// A built-in rider (jason, charlie, child) or a Yeadon measurement file.
        rider: String,
        /// A Yeadon configuration file (joint angles; its somersault is the hunch when seated).
        #[arg(long, value_name = "FILE")]
        cfg: Option<String>,
        /// Segment densities.
        #[arg(long, value_enum, default_value_t)]
        densities: Densities,
        /// Seat the rider on this built-in bicycle (rigid, rigidcl, gyro, browser).
        #[arg(long, value_name = "BICYCLE")]
        seat_on: Option<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t)]
        format: Format,
    },
    /// Bifurcation, weave and capsize speeds.
    CriticalSpeeds {
        #[command(flatten)]
        common: Common,
        /// Highest speed searched (m/s).
        #[arg(long, default_value_t = 10.0)]
        max_speed: f64,
    },
}

fn vars_json(vars: &[kane_runtime::Var]) -> Value {
    Value::Array(
        vars.iter()
            .map(|v| json!({"name": v.name, "doc": v.doc, "unit": v.unit, "component": v.component, "local": v.local}))
            .collect(),
    )
}

fn named_json(values: &[(String, f64)]) -> Value {
    Value::Object(values.iter().map(|(n, x)| (n.clone(), json!(x))).collect::<Map<_, _>>())
}

fn matrix_json(m: &kane_runtime::DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows()).map(|i| Value::Array((0..m.ncols()).map(|j| json!(m[(i, j)])).collect())).collect(),
    )
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Models { format } => {
            let models = bicycle::models::catalogue();
            if format == Format::Json {
                let list: Vec<Value> = models
                    .iter()
                    .map(|m| {
                        let i = m.info();
                        json!({
                            "name": i.name, "doc": i.doc, "components": i.components,
                            "coordinates": vars_json(i.coordinates), "speeds": vars_json(i.speeds),
                            "inputs": vars_json(i.inputs), "parameters": vars_json(i.parameters),
                            "outputs": vars_json(i.outputs),
                            "dependent_coordinates": i.dependent_coordinates.iter().map(|&k| i.coordinates[k].name).collect::<Vec<_>>(),
                            "dependent_speeds": i.dependent_speeds.iter().map(|&k| i.speeds[k].name).collect::<Vec<_>>(),
                            "operation_counts": Value::Object(i.operation_counts.iter().map(|(n, c)| (n.to_string(), json!(c))).collect()),
                        })
                    })
                    .collect();
                print_json(&json!({ "models": list }));
                return Ok(());
            }
            if format == Format::Text {
                output::line(
                    "# A parameter two components of a model both declare carries its component's name \
                     (mg_gyro, mg_lean); parameter sets key it by component (gyro.mg, lean.mg).",
                );
            }
            // Text: a table per model under its description; CSV: one table of every model.
            let header = ["model", "kind", "name", "unit", "component", "set key", "meaning"];
            let mut all = Table::new(&header);
            for m in models {
                let i = m.info();
                if format == Format::Text {
                    output::line(&format!("{}: {}", i.name, i.doc));
                }
                let mut t = Table::new(&header);
                for (kind, vars, dep) in [
                    ("coordinate", i.coordinates, i.dependent_coordinates),
                    ("speed", i.speeds, i.dependent_speeds),
                    ("input", i.inputs, &[][..]),
                    ("parameter", i.parameters, &[][..]),
                ] {
                    for (k, v) in vars.iter().enumerate() {
                        let kind =
                            if dep.contains(&k) { format!("{kind} (dependent)") } else { kind.to_string() };
                        let set_key = if kind == "parameter" { params::key(i, k) } else { String::new() };
                        let row = vec![
                            i.name.to_string(),
                            kind,
                            v.name.to_string(),
                            v.unit.to_string(),
                            v.component.to_string(),
                            set_key,
                            v.doc.to_string(),
                        ];
                        t.row(row.clone());
                        all.row(row);
                    }
                }
                if format == Format::Text {
                    t.print(false);
                }
            }
            if format == Format::Csv {
                all.print(true);
            }
        }
        Command::Params { set: source, model, toml, format } => {
            let set = match &model {
                Some(name) => System::new(name, &source, &[])?.set,
                None => bicycle::system::load_parameters(&source, None)?,
            };
            if toml {
                let mut set = set;
                if let Some(name) = &model {
                    // Keep the model's parameters only, in its order.
                    let system = System::new(name, &source, &[])?;
                    let mut only = params::ParameterSet::new(set.name.clone(), set.source.clone());
                    for (k, &x) in system.p.iter().enumerate() {
                        only.set(&params::key(system.info(), k), x);
                    }
                    set = only;
                }
                for l in set.to_toml().lines() {
                    output::line(l);
                }
                return Ok(());
            }
            let values: Vec<(String, f64)> = match &model {
                Some(name) => {
                    let system = System::new(name, &source, &[])?;
                    system
                        .info()
                        .parameters
                        .iter()
                        .zip(&system.p)
                        .map(|(v, &x)| (v.name.to_string(), x))
                        .collect()
                }
                None => set.iter().map(|(n, x)| (n.to_string(), x)).collect(),
            };
            match format {
                Format::Json => print_json(
                    &json!({"name": set.name, "source": set.source, "parameters": named_json(&values)}),
                ),
                _ => {
                    if format == Format::Text {
                        output::line(&format!("# {}: {}", set.name, set.source));
                    }
                    let mut t = Table::new(&["name", "value"]);
                    for (n, x) in values {
                        t.row(vec![n, format!("{x:?}")]);
                    }
                    t.print(format == Format::Csv);
                }
            }
        }
        Command::Eval { common, q, u, r } => {
            let system = common.system()?;
            let e = bicycle::evaluate(
                &system,
                &parse_assignments(&q)?,
                &parse_assignments(&u)?,
                &parse_assignments(&r)?,
            )?;
            if common.format == Format::Json {
                print_json(
                    &json!({"q": named_json(&e.q), "u": named_json(&e.u), "udot": named_json(&e.udot)}),
                );
            } else {
                let mut t = Table::new(&["name", "value"]);
                for (n, x) in e.q.iter().chain(&e.u) {
                    t.row(vec![n.clone(), format!("{x:?}")]);
                }
                for (n, x) in &e.udot {
                    t.row(vec![format!("{n}'"), format!("{x:?}")]);
                }
                t.print(common.format == Format::Csv);
            }
        }
        Command::Linearize { common, canonical: true, .. } => {
            let system = common.system()?;
            let c = linear::canonical(&system)?;
            let mats = [("M", &c.m), ("C1", &c.c1), ("K0", &c.k0), ("K2", &c.k2)];
            if common.format == Format::Json {
                print_json(&Value::Object(
                    mats.iter().map(|(n, m)| (n.to_string(), matrix_json(m))).collect(),
                ));
            } else {
                let names = ["roll", "steer"];
                let mut t = Table::new(&["matrix", "row", "roll", "steer"]);
                for (n, m) in mats {
                    for (i, row) in names.iter().enumerate() {
                        t.row(vec![n.into(), row.to_string(), number(m[(i, 0)]), number(m[(i, 1)])]);
                    }
                }
                t.print(common.format == Format::Csv);
            }
        }
        Command::Linearize { common, speed, full, .. } => {
            let system = common.system()?;
            let speed = speed.expect("clap requires --speed unless --canonical is given");
            let lin = if full {
                linear::linearize_full(&system, speed)?
            } else {
                linear::linearize_reduced(&system, speed)?
            };
            if common.format == Format::Json {
                print_json(
                    &json!({"states": lin.states, "inputs": lin.inputs, "A": matrix_json(&lin.a), "B": matrix_json(&lin.b)}),
                );
            } else {
                let csv = common.format == Format::Csv;
                for (title, m, cols) in [("A", &lin.a, &lin.states), ("B", &lin.b, &lin.inputs)] {
                    if !csv {
                        output::line(&format!("{title}:"));
                    }
                    let mut header = vec![title.to_string()];
                    header.extend(cols.iter().cloned());
                    let mut t = Table::owned(header);
                    for (i, s) in lin.states.iter().enumerate() {
                        let mut row = vec![s.clone()];
                        row.extend((0..m.ncols()).map(|j| number(m[(i, j)])));
                        t.row(row);
                    }
                    t.print(csv);
                }
            }
        }
        Command::Eig { common, speeds, vectors, plot } => {
            let system = common.system()?;
            let speeds = modes::parse_range(&speeds)?;
            let choice = vectors.choice(&system, speeds.first().copied().unwrap_or(0.0))?;
            let sweep = modes::speed_sweep(&system, &speeds, choice)?;
            if let Some(file) = plot {
                let title = format!("{} eigenvalues ({})", system.info().name, system.set.name);
                write_plot(&file, &bicycle::plot::sweep_chart(&sweep, &title, "speed [m/s]"))?;
            }
            print_sweep(&system, &sweep, "speeds", common.format);
        }
        Command::Sweep { common, speed, vary, vectors, plot } => {
            let system = common.system()?;
            let (name, range) = vary.split_once('=').ok_or_else(|| {
                anyhow::anyhow!("`--vary {vary}` must be NAME=START:STOP:COUNT, for example k9=0:200:21")
            })?;
            let choice = vectors.choice(&system, speed)?;
            let sweep = modes::parameter_sweep(&system, speed, name, &modes::parse_range(range)?, choice)?;
            if let Some(file) = plot {
                let title =
                    format!("{} eigenvalues at {speed} m/s ({})", system.info().name, system.set.name);
                write_plot(&file, &bicycle::plot::sweep_chart(&sweep, &title, name))?;
            }
            print_sweep(&system, &sweep, "values", common.format);
        }
        Command::Response { kind, common, speed, input, t_end, outputs, frequencies, plot } => {
            let system = common.system()?;
            let title = format!("{} {input} at {speed} m/s ({})", system.info().name, system.set.name);
            if kind == ResponseKind::Frequency {
                let f = response::bode(&system, speed, &input, &response::parse_log_range(&frequencies)?)?;
                if let Some(file) = plot {
                    write_plot(&file, &bicycle::plot::bode_chart(&f, &title))?;
                }
                print_frequency_response(&f, common.format);
            } else {
                let step = kind == ResponseKind::Step;
                let r = response::time_response(&system, speed, &input, step, t_end, outputs)?;
                if let Some(file) = plot {
                    write_plot(&file, &bicycle::plot::time_response_chart(&r, &title))?;
                }
                print_time_response(&r, common.format);
            }
        }
        Command::Simulate { common, speed, t_end, init, outputs, fall_angle, plot } => {
            let system = common.system()?;
            let config = simulate::SimulationConfig {
                speed,
                t_end,
                outputs,
                initial: parse_assignments(&init)?,
                fall_angle,
                ..Default::default()
            };
            let sim = simulate::simulate(&system, &config)?;
            if let Some(file) = plot {
                let title = format!("{} at {speed} m/s ({})", system.info().name, system.set.name);
                write_plot(&file, &bicycle::plot::simulation_chart(&sim, system.info(), &title))?;
            }
            print_simulation(&system, &sim, common.format);
        }
        Command::Figures { out } => {
            for file in bicycle::figures::write_figures(std::path::Path::new(&out))? {
                output::line(&file);
            }
        }
        Command::Rider { rider, cfg, densities, seat_on, format } => {
            let density = match densities {
                Densities::Dempster => yeadon::DensitySet::Dempster,
                Densities::Chandler => yeadon::DensitySet::Chandler,
                Densities::Clauser => yeadon::DensitySet::Clauser,
            };
            let rider = bicycle::rider::Rider::load(&rider, cfg.as_deref(), seat_on.as_deref())?;
            let options = yeadon::Options { density, ..rider.options };
            let rider = rider.with_options(options);
            match seat_on {
                None => print_body(&rider, format)?,
                Some(bicycle) => print_seated(&rider, &bicycle, format)?,
            }
        }
        Command::CriticalSpeeds { common, max_speed } => {
            let system = common.system()?;
            let c = modes::critical_speeds(&system, max_speed)?;
            if common.format == Format::Json {
                print_json(&json!({"weave": c.weave, "capsize": c.capsize, "bifurcation": c.bifurcation}));
            } else {
                let mut t = Table::new(&["critical speed", "m/s"]);
                let show = |x: Option<f64>| x.map_or("none".to_string(), |v| format!("{v:.12}"));
                t.row(vec!["bifurcation".into(), show(c.bifurcation)]);
                t.row(vec!["weave".into(), show(c.weave)]);
                t.row(vec!["capsize".into(), show(c.capsize)]);
                t.print(common.format == Format::Csv);
            }
        }
    }
    Ok(())
}

fn vector_json(v: &nalgebra::Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

fn matrix3_json(m: &nalgebra::Matrix3<f64>) -> Value {
    json!((0..3).map(|i| (0..3).map(|j| m[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>())
}

fn mass_json(p: &yeadon::MassProperties) -> Value {
    json!({"mass": p.mass, "com": vector_json(&p.center), "inertia": matrix3_json(&p.inertia)})
}

/// Print a rider's body in its configuration: JSON `{"mass", "com", "inertia", "segments": {"P":
/// {"mass", "com", "inertia"}, ...}}` in the Yeadon frame, or a table.
fn print_body(rider: &bicycle::rider::Rider, format: Format) -> Result<()> {
    let human = yeadon::Human::new(&rider.measurements, &rider.configuration, &rider.options)?;
    for w in human.warnings() {
        eprintln!("warning: {w}");
    }
    let whole = human.mass_properties();
    if format == Format::Json {
        let mut obj = match mass_json(whole) {
            Value::Object(map) => map,
            _ => unreachable!("mass_json builds an object"),
        };
        let segments: Map<String, Value> =
            human.segments().iter().map(|s| (s.id.name().to_string(), mass_json(&s.global))).collect();
        obj.insert("segments".into(), Value::Object(segments));
        print_json(&Value::Object(obj));
        return Ok(());
    }
    let mut t = Table::new(&["segment", "mass", "x", "y", "z", "Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Izx"]);
    let row = |name: &str, p: &yeadon::MassProperties| {
        let i = p.inertia;
        let mut r = vec![name.to_string()];
        r.extend(
            [
                p.mass,
                p.center.x,
                p.center.y,
                p.center.z,
                i[(0, 0)],
                i[(1, 1)],
                i[(2, 2)],
                i[(0, 1)],
                i[(1, 2)],
                i[(2, 0)],
            ]
            .map(number),
        );
        r
    };
    for s in human.segments() {
        t.row(row(s.id.name(), &s.global));
    }
    t.row(row("whole body", whole));
    if format == Format::Text {
        output::line(&format!("# {} in the Yeadon frame [kg, m, kg m^2]", rider.name));
    }
    t.print(format == Format::Csv);
    Ok(())
}

/// Print a rider seated on a bicycle: JSON `{"configuration", "rider", "combined", "arms"}` (the
/// rider and the combined bicycle in the benchmark form, the arms by the arms model's names), or a
/// table of the same.
fn print_seated(rider: &bicycle::rider::Rider, bicycle: &str, format: Format) -> Result<()> {
    let geometry = bicycle::rider::BicycleGeometry::builtin(bicycle)?;
    let seated = bicycle::rider::seat(rider, &geometry)?;
    for w in &seated.warnings {
        eprintln!("warning: {w}");
    }
    for w in seated.human.warnings() {
        eprintln!("warning: {w}");
    }
    let r = &seated.rider;
    let rider_values = [
        ("mB", r.mB),
        ("xB", r.xB),
        ("yB", r.yB),
        ("zB", r.zB),
        ("IBxx", r.IBxx),
        ("IByy", r.IByy),
        ("IBzz", r.IBzz),
        ("IBxz", r.IBxz),
    ];
    let combined: Vec<(&str, f64)> =
        params::BENCHMARK_NAMES.iter().copied().zip(seated.combined.values()).collect();
    let arms: Vec<(&str, f64)> =
        seated.arms.moore(&geometry.benchmark).into_iter().map(|(n, x, _)| (n, x)).collect();
    let configuration: Vec<(&str, f64)> = seated.configuration.iter().collect();
    let object =
        |pairs: &[(&str, f64)]| Value::Object(pairs.iter().map(|(n, x)| (n.to_string(), json!(x))).collect());
    if format == Format::Json {
        print_json(&json!({
            "configuration": object(&configuration),
            "rider": object(&rider_values),
            "combined": object(&combined),
            "arms": object(&arms),
        }));
        return Ok(());
    }
    let mut t = Table::new(&["group", "name", "value"]);
    for (group, pairs) in [
        ("configuration", &configuration),
        ("rider", &rider_values.to_vec()),
        ("combined", &combined),
        ("arms", &arms),
    ] {
        for (n, x) in pairs.iter() {
            t.row(vec![group.to_string(), n.to_string(), number(*x)]);
        }
    }
    if format == Format::Text {
        output::line(&format!(
            "# {} seated on {} (benchmark frame: x forward, z down, from the rear contact) [kg, m, kg m^2, rad]",
            rider.name, bicycle
        ));
    }
    t.print(format == Format::Csv);
    Ok(())
}

/// Print a time response: JSON `{"t", "states", "response": {state: [...]}}` or a table.
fn print_time_response(r: &response::TimeResponse, format: Format) {
    if format == Format::Json {
        let columns: Map<String, Value> = r
            .states
            .iter()
            .enumerate()
            .map(|(i, s)| (s.clone(), json!(r.x.iter().map(|x| x[i]).collect::<Vec<_>>())))
            .collect();
        print_json(&json!({"t": r.t, "states": r.states, "response": columns}));
        return;
    }
    let mut header = vec!["t".to_string()];
    header.extend(r.states.iter().cloned());
    let mut t = Table::owned(header);
    for (time, x) in r.t.iter().zip(&r.x) {
        let mut row = vec![format!("{time}")];
        row.extend(x.iter().map(|v| number(*v)));
        t.row(row);
    }
    t.print(format == Format::Csv);
}

/// Print a frequency response: JSON `{"frequencies", "states", "magnitude_db": {state: [...]},
/// "phase_deg": {...}}` or a table.
fn print_frequency_response(f: &response::FrequencyResponse, format: Format) {
    let column = |rows: &[Vec<f64>], i: usize| json!(rows.iter().map(|r| r[i]).collect::<Vec<_>>());
    if format == Format::Json {
        let mag: Map<String, Value> =
            f.states.iter().enumerate().map(|(i, s)| (s.clone(), column(&f.magnitude_db, i))).collect();
        let phase: Map<String, Value> =
            f.states.iter().enumerate().map(|(i, s)| (s.clone(), column(&f.phase_deg, i))).collect();
        print_json(
            &json!({"frequencies": f.frequencies, "states": f.states, "magnitude_db": mag, "phase_deg": phase}),
        );
        return;
    }
    let mut header = vec!["rad/s".to_string()];
    for s in &f.states {
        header.push(format!("{s} dB"));
        header.push(format!("{s} deg"));
    }
    let mut t = Table::owned(header);
    for (k, w) in f.frequencies.iter().enumerate() {
        let mut row = vec![format!("{w:.6}")];
        for i in 0..f.states.len() {
            row.push(format!("{:.6}", f.magnitude_db[k][i]));
            row.push(format!("{:.4}", f.phase_deg[k][i]));
        }
        t.row(row);
    }
    t.print(format == Format::Csv);
}

/// Print a simulation: JSON `{"model", "t", "q": {name: [...]}, "u": {...}, "energy", "residual",
/// "fell"}` or a table of time, coordinates, speeds, energy and residual.
fn print_simulation(system: &System, sim: &simulate::Simulation, format: Format) {
    let info = system.info();
    let series = |vars: &[kane_runtime::Var], rows: &[Vec<f64>]| -> Value {
        Value::Object(
            vars.iter()
                .enumerate()
                .map(|(i, v)| (v.name.to_string(), json!(rows.iter().map(|r| r[i]).collect::<Vec<_>>())))
                .collect(),
        )
    };
    if format == Format::Json {
        print_json(&json!({
            "model": info.name, "t": sim.t,
            "q": series(info.coordinates, &sim.q), "u": series(info.speeds, &sim.u),
            "energy": sim.energy, "residual": sim.residual, "fell": sim.fell,
        }));
        return;
    }
    let mut header = vec!["t".to_string()];
    header.extend(info.coordinates.iter().chain(info.speeds).map(|v| v.name.to_string()));
    header.extend(["energy".to_string(), "residual".to_string()]);
    let mut t = Table::owned(header);
    for k in 0..sim.t.len() {
        let mut row = vec![format!("{}", sim.t[k])];
        row.extend(sim.q[k].iter().chain(&sim.u[k]).map(|x| format!("{x:.9}")));
        row.push(format!("{:.9}", sim.energy[k]));
        row.push(format!("{:.1e}", sim.residual[k]));
        t.row(row);
    }
    t.print(format == Format::Csv);
    if format == Format::Text {
        if let Some(at) = sim.fell {
            output::line(&format!("# the bicycle fell over (roll reached the fall angle) at t = {at:.6} s"));
        }
    }
}

/// Write a chart to `file`, which must be an `.svg` file.
fn write_plot(file: &str, chart: &bicycle::plot::Chart) -> Result<()> {
    let is_svg = std::path::Path::new(file).extension().is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if !is_svg {
        anyhow::bail!(
            "cannot plot to `{file}`: plots are written as SVG, so give a file name ending in .svg"
        );
    }
    std::fs::write(file, chart.to_svg()).map_err(|e| anyhow::anyhow!("cannot write the plot `{file}`: {e}"))
}

/// A number for a table: every digit that matters, zero as `0`.
fn number(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else {
        format!("{x:.15e}")
    }
}

/// Print a sweep: JSON `{"model", key: [...], "eigenvalues": [[[re, im], ...], ...]}` or a table.
fn print_sweep(system: &System, sweep: &modes::Sweep, key: &str, format: Format) {
    if format == Format::Json {
        let eigs: Vec<Value> = sweep
            .eigenvalues
            .iter()
            .map(|step| Value::Array(step.iter().map(|z| json!([z.re, z.im])).collect()))
            .collect();
        let mut obj = Map::new();
        obj.insert("model".into(), json!(system.info().name));
        if key == "values" {
            obj.insert("variable".into(), json!(sweep.variable));
        }
        obj.insert(key.into(), json!(sweep.values));
        obj.insert("eigenvalues".into(), Value::Array(eigs));
        if !sweep.eigenvectors.is_empty() {
            let pair = |z: &kane_runtime::Complex<f64>| json!([z.re, z.im]);
            let vectors: Vec<Value> = sweep
                .eigenvectors
                .iter()
                .map(|step| {
                    json!(step.iter().map(|v| v.iter().map(pair).collect::<Vec<_>>()).collect::<Vec<_>>())
                })
                .collect();
            obj.insert("states".into(), json!(sweep.states));
            obj.insert("eigenvectors".into(), Value::Array(vectors));
        }
        print_json(&Value::Object(obj));
        return;
    }
    let n = sweep.eigenvalues.first().map_or(0, Vec::len);
    let mut header = vec![sweep.variable.clone()];
    for k in 0..n {
        header.push(format!("re{}", k + 1));
        header.push(format!("im{}", k + 1));
    }
    let mut t = Table::owned(header);
    for (x, step) in sweep.values.iter().zip(&sweep.eigenvalues) {
        let mut row = vec![format!("{x}")];
        for z in step {
            row.push(format!("{:.10}", z.re));
            row.push(format!("{:.10}", z.im));
        }
        t.row(row);
    }
    t.print(format == Format::Csv);
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
