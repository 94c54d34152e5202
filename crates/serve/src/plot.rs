//! Each of the explorer's plots: its chart (SVG on the page, SVG or PNG on download) and its
//! numbers (CSV or JSON on download), each from the command line's own function, so a download
//! holds what `bicycle eig --format csv` (or `response`, `control`, ...) prints for the same view.

use crate::view::{refuse, Loaded, Refusal, Request};
use bicycle::chart::{Axis, Chart};
use bicycle::commands::{self, At, ControlReport, LaneChangeReport, ResponseKind, ResponseReport};
use bicycle::control::{Input, Lane, Options, Rule};
use bicycle::modes::{self, Sweep};
use bicycle::plots::Plot;
use bicycle::progress::Silent;
use bicycle::report::{self, Cell, Format, Report, Table};
use bicycle::System;
use serde::ser::{Serialize, SerializeMap, SerializeSeq, Serializer};

/// The plots, in the page's order: eigenvalues against speed, root locus, mode shapes, response,
/// side view, and the rider in the loop (loops and metric at the slider's speed, the metric and
/// gains against speed, the lane change).
pub const PLOTS: [&str; 9] = ["eig", "knife", "locus", "modes", "response", "side", "control", "hqm", "lane"];

/// The plots of a model on tyres that slip alone: the knife-edge model beside it.
pub const TYRE_PLOTS: [&str; 1] = ["knife"];

/// The plots of the rider in the loop: absent where the rules give no controller.
pub const CONTROL_PLOTS: [&str; 3] = ["control", "hqm", "lane"];

/// The plots a view leaves out, for the page to ask for on their own once the view is answered:
/// the metric against speed designs a controller at 41 speeds (22 ms on two cores, release), the
/// whole rest of the view 7 ms.
pub const DEFERRED: [&str; 1] = ["hqm"];

/// What may be downloaded as numbers: every plot's, and the critical speeds.
pub const DATA: [&str; 10] =
    ["eig", "knife", "locus", "modes", "response", "side", "control", "hqm", "lane", "critical"];

/// Speeds of the metric-against-speed plot.
const HQM_SPEEDS: usize = 41;

/// One plot of the view as a chart.
pub fn chart(loaded: &Loaded, sweep: &Sweep, r: &Request, kind: &str) -> Result<Chart, Refusal> {
    let (system, rider) = (&loaded.system, loaded.rider.as_ref());
    let title = format!("{} ({})", system.info().name, system.set().name);
    Ok(match kind {
        "eig" => {
            // The speed axis spans the sweep exactly, so the page maps a pointer to a speed.
            let range = sweep.values.first().zip(sweep.values.last()).map(|(a, b)| (*a, *b));
            let axis = Axis { range, ..Axis::new("speed [m/s]") };
            let mut chart = bicycle::plots::sweep(sweep, &title, axis, r.y_range, "m/s");
            if !r.stable_band {
                for panel in &mut chart.panels {
                    panel.bands.clear();
                }
            }
            chart
        }
        // The command line's chart of `eig` on a model with tyres: the knife edge beside.
        "knife" => {
            let knife = knife_edge(system)?;
            let knife_sweep = modes::speed_sweep(&knife, &sweep.values, modes::Vectors::None)
                .map_err(|e| refuse("speeds", e))?;
            let (x, info) = (Axis::new("speed [m/s]"), system.info());
            let title = format!("{} eigenvalues ({})", info.name, system.set().name);
            bicycle::plots::beside_knife_edge(
                (knife.info().name, &knife_sweep),
                (info.name, sweep),
                &title,
                x,
                "m/s",
            )
        }
        "locus" => crate::side::root_locus(sweep, &title),
        "modes" => bicycle::figures::mode_shapes(system, r.speed).map_err(|e| refuse("speed", e))?.chart,
        "side" => {
            crate::side::side_view(system, rider, r.centres, r.ellipses).map_err(|e| refuse("params", e))?
        }
        "response" => response(system, r)?.chart(),
        "control" => control_at(system, r)?.chart(),
        "hqm" => control_along(system, r)?.chart(),
        "lane" => lane_change(system, r)?.chart(),
        other => return Err(unknown(other, &PLOTS)),
    })
}

/// One plot's numbers (or the critical speeds') as CSV or JSON, as the command line prints them.
pub fn data(loaded: &Loaded, r: &Request, kind: &str, format: Format) -> Result<String, Refusal> {
    let (system, rider) = (&loaded.system, loaded.rider.as_ref());
    let rendered = match kind {
        "eig" | "locus" => report::render(&eig(system, r)?, format),
        // The knife-edge model's own eigenvalues (the tyres' are `eig`'s).
        "knife" => report::render(&eig(&knife_edge(system)?, r)?, format),
        "critical" => {
            let report = commands::critical_speeds(system, crate::view::top_speed(r), None, &Silent)
                .map_err(|e| refuse("params", e))?;
            report::render(&report, format)
        }
        "modes" => {
            let drawn = bicycle::figures::mode_shapes(system, r.speed).map_err(|e| refuse("speed", e))?;
            report::render(&TableReport { command: "modes", table: drawn.data }, format)
        }
        "side" => {
            let table = crate::side::bodies(system, rider).map_err(|e| refuse("params", e))?;
            report::render(&TableReport { command: "side", table }, format)
        }
        "response" => report::render(&response(system, r)?, format),
        "control" => report::render(&control_at(system, r)?, format),
        "hqm" => report::render(&control_along(system, r)?, format),
        "lane" => report::render(&lane_change(system, r)?, format),
        other => return Err(unknown(other, &DATA)),
    };
    rendered.map_err(|e| refuse("plot", e))
}

/// `eig` over the request's speeds, as the command line reports it.
fn eig(system: &System, r: &Request) -> Result<commands::SweepReport, Refusal> {
    let vectors = commands::VectorRequest { vectors: false, phase: None };
    commands::eig(system, &crate::view::sweep_speeds(r)?, &vectors, None, &Silent)
        .map_err(|e| refuse("speeds", e))
}

/// The knife-edge model of a model on tyres that slip, with the same parameters; refused for a
/// model on knife edges.
fn knife_edge(system: &System) -> Result<System, Refusal> {
    let none = || {
        let why = format!(
            "model `{}` rolls on knife edges: there is no knife edge to draw beside it",
            system.info().name
        );
        refuse("plot", why)
    };
    system.on_knife_edges().map_err(|e| refuse("params", e))?.ok_or_else(none)
}

fn unknown(kind: &str, known: &[&str]) -> Refusal {
    refuse(
        "plot",
        format!("there is no plot `{}` (plots: {})", bicycle::limits::clip(kind), known.join(", ")),
    )
}

/// The response the request asks for: impulse or step (every state over 5 s) or frequency (0.1 to
/// 100 rad/s), to its input (the model's first reduced input when it names none), at its speed.
pub fn response(system: &System, r: &Request) -> Result<ResponseReport, Refusal> {
    let kind = match r.response.as_str() {
        "impulse" => ResponseKind::Impulse,
        "step" => ResponseKind::Step,
        "frequency" => ResponseKind::Frequency,
        other => {
            return Err(refuse(
                "response",
                format!("there is no response `{}` (impulse, step, frequency)", bicycle::limits::clip(other)),
            ))
        }
    };
    let input = match &r.input {
        Some(input) if !input.is_empty() => input.clone(),
        _ => crate::view::inputs(system)
            .into_iter()
            .next()
            .ok_or_else(|| refuse("input", "the model has no input to respond to"))?,
    };
    let request = commands::ResponseRequest {
        kind,
        speed: r.speed,
        input,
        t_end: 5.0,
        outputs: 201,
        frequencies: bicycle::control::rules::logspace(-1.0, 2.0, 301),
    };
    commands::response(system, &request).map_err(|e| refuse("input", e))
}

/// The rider's torque and the inner loops' rule the request names.
fn options(r: &Request) -> Result<Options, Refusal> {
    let input = Input::parse(&r.control_input).ok_or_else(|| {
        let name = bicycle::limits::clip(&r.control_input);
        refuse("control_input", format!("there is no rider's torque `{name}` (steer, roll)"))
    })?;
    let rule = Rule::parse(&r.control_rule).ok_or_else(|| {
        let known: Vec<&str> = Rule::ALL.iter().map(|r| r.name()).collect();
        refuse(
            "control_rule",
            format!("there is no rule `{}` ({})", bicycle::limits::clip(&r.control_rule), known.join(", ")),
        )
    })?;
    Ok(Options { input, rule, ..Options::default() })
}

/// The controller at the request's speed, with its loops' curves; refused (field `control`) where
/// the rules give none there.
pub fn control_at(system: &System, r: &Request) -> Result<ControlReport, Refusal> {
    let report =
        commands::control(system, &options(r)?, &At::Speed(r.speed)).map_err(|e| refuse("control", e))?;
    match report.points.first().and_then(|p| p.failure.clone()) {
        Some(why) => Err(refuse("control", format!("no controller at {} m/s: {why}", r.speed))),
        None => Ok(report),
    }
}

/// The controller at 41 speeds across the sweep's positive speeds (failures kept as points).
fn control_along(system: &System, r: &Request) -> Result<ControlReport, Refusal> {
    let (a, b, _) = r.speeds;
    let low = a.max(0.5);
    if b <= low {
        return Err(refuse("control", "the rider in the loop needs speeds above 0.5 m/s in the sweep"));
    }
    let at = At::Speeds(modes::linspace(low, b, HQM_SPEEDS));
    let report = commands::control(system, &options(r)?, &at).map_err(|e| refuse("control", e))?;
    if report.points.iter().all(|p| p.failure.is_some()) {
        let n = bicycle::report::number;
        return Err(refuse(
            "control",
            format!(
                "the rules give no controller at any of {HQM_SPEEDS} speeds from {} to {} m/s",
                n(low),
                n(b)
            ),
        ));
    }
    Ok(report)
}

/// The double lane change tracked at the request's speed.
fn lane_change(system: &System, r: &Request) -> Result<LaneChangeReport, Refusal> {
    commands::lane_change_run(system, &options(r)?, r.speed, Lane::Double).map_err(|e| refuse("control", e))
}

/// A table as a report of its own: CSV as the table, JSON as an array of rows keyed by the header
/// (a number with its deviation as `{"value", "std"}`).
struct TableReport {
    command: &'static str,
    table: Table,
}

impl Serialize for TableReport {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut rows = s.serialize_seq(Some(self.table.rows.len()))?;
        for row in &self.table.rows {
            rows.serialize_element(&Row { header: &self.table.header, cells: row })?;
        }
        rows.end()
    }
}

struct Row<'a> {
    header: &'a [String],
    cells: &'a [Cell],
}

impl Serialize for Row<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.cells.len()))?;
        for (name, cell) in self.header.iter().zip(self.cells) {
            match cell {
                Cell::Text(t) => map.serialize_entry(name, t)?,
                Cell::Number(x) => map.serialize_entry(name, x)?,
                Cell::Uncertain(x, sd) => {
                    map.serialize_entry(name, &serde_json::json!({"value": x, "std": sd}))?
                }
                Cell::None => map.serialize_entry(name, &())?,
            }
        }
        map.end()
    }
}

impl Report for TableReport {
    fn command(&self) -> &'static str {
        self.command
    }

    fn table(&self) -> Table {
        self.table.clone()
    }
}
