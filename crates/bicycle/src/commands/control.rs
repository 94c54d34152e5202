//! `control`: the bicycle with Hess, Moore and Hubbard's rider in the loop: gains, crossovers,
//! closed-loop eigenvalues and the handling quality metric at a speed, against speed or against a
//! parameter; and `control lane-change`, the tracking task.

use kane_runtime::Complex;
use rayon::prelude::*;
use serde::Serialize;

use crate::chart::{Axis, Chart, Panel, Series};
use crate::control::design::{design, Options};
use crate::control::{lane_change, Design, Input, Lane, LaneChange, Loop, Rule};
use crate::error::BicycleError;
use crate::plots::Plot;
use crate::report::{Block, Cell, Key, Named, Report, Table};
use crate::response::unwrap_degrees;
use crate::system::System;

/// Where `control` designs the controller.
#[derive(Clone, Debug, PartialEq)]
pub enum At {
    /// At one speed (m/s), with the loops' transfer functions.
    Speed(f64),
    /// At each speed (m/s).
    Speeds(Vec<f64>),
    /// At one speed (m/s) for each value of a parameter or a benchmark quantity (`c`, `w`, ...).
    Vary {
        /// The parameter or benchmark quantity.
        name: String,
        /// Its values.
        values: Vec<f64>,
        /// The speed (m/s).
        speed: f64,
    },
}

/// The controller at one point of a `control` run; the numbers are `None` where the rules failed,
/// and `failure` says why.
#[derive(Clone, Debug, Serialize)]
pub struct ControlPoint {
    /// Forward speed (m/s).
    pub speed: f64,
    /// The varied parameter's value.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// kDelta, kPhiDot, kPhi, kPsi, kY.
    pub gains: Option<Named<f64>>,
    /// Each loop's open-loop crossover frequency (rad/s), `None` where its magnitude never falls
    /// through 1 on 0.01-100 rad/s.
    pub crossovers: Option<Named<Option<f64>>>,
    /// The handling quality metric's peak magnitude.
    pub hqm_peak: Option<f64>,
    /// Where it peaks (rad/s).
    pub hqm_frequency: Option<f64>,
    /// The whole closed loop's eigenvalues, `[re, im]`.
    pub eigenvalues: Option<Vec<[f64; 2]>>,
    /// Why the rules give no stable controller here.
    pub failure: Option<String>,
}

/// A transfer function on a frequency grid.
#[derive(Clone, Debug, Serialize)]
pub struct Curve {
    /// Magnitude (dB).
    pub magnitude_db: Vec<f64>,
    /// Phase (deg), unwrapped.
    pub phase_deg: Vec<f64>,
}

/// The loops' transfer functions and the metric at one speed.
#[derive(Clone, Debug, Serialize)]
pub struct LoopCurves {
    /// Frequencies (rad/s).
    pub frequencies: Vec<f64>,
    /// Each loop's open loop (its gain included), by loop name.
    pub open: Named<Curve>,
    /// Each loop's closed loop, from its command to its signal.
    pub closed: Named<Curve>,
    /// The handling quality metric's magnitude.
    pub hqm: Vec<f64>,
}

/// `control`.
#[derive(Clone, Debug, Serialize)]
pub struct ControlReport {
    /// The model.
    pub model: String,
    /// The rider's torque.
    pub input: Input,
    /// The inner loops' rule.
    pub rule: Rule,
    /// The varied parameter, for `--vary`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub variable: Option<String>,
    /// A controller per speed (or per value of the parameter).
    pub points: Vec<ControlPoint>,
    /// At one speed: the loops' transfer functions and the metric against frequency.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub curves: Option<LoopCurves>,
    /// The run, as a chart's title names it.
    #[serde(skip)]
    pub title: String,
}

/// The frequencies (rad/s) the loops' curves are drawn on: 0.1 to 100 rad/s, as HumanControl's
/// Bode plots.
fn curve_frequencies() -> Vec<f64> {
    crate::control::rules::logspace(-1.0, 2.0, 301)
}

/// `control`: the controller of `system` with `options` at `at`.
pub fn control(system: &System, options: &Options, at: &At) -> Result<ControlReport, BicycleError> {
    let info = system.info();
    let title = format!("{} with a {} rider ({})", info.name, options.input.torque(), system.set().name);
    let (points, variable, curves) = match at {
        At::Speed(v) => {
            let outcome = design(system, *v, options)?;
            let curves = outcome.as_ref().ok().map(curves);
            (vec![point(*v, None, &outcome)], None, curves)
        }
        At::Speeds(speeds) => {
            let points = speeds
                .par_iter()
                .map(|&v| Ok(point(v, None, &design(system, v, options)?)))
                .collect::<Result<Vec<_>, BicycleError>>()?;
            (points, None, None)
        }
        At::Vary { name, values, speed } => {
            let points = values
                .par_iter()
                .map(|&x| {
                    let varied = system.with_values(&[(name.clone(), x)])?;
                    Ok(point(*speed, Some(x), &design(&varied, *speed, options)?))
                })
                .collect::<Result<Vec<_>, BicycleError>>()?;
            (points, Some(name.clone()), None)
        }
    };
    Ok(ControlReport {
        model: info.name.to_string(),
        input: options.input,
        rule: options.rule,
        variable,
        points,
        curves,
        title,
    })
}

/// One point of the report from a design or its failure.
fn point(speed: f64, value: Option<f64>, outcome: &Result<Design, crate::control::Failure>) -> ControlPoint {
    match outcome {
        Ok(d) => ControlPoint {
            speed,
            value,
            gains: Some(Named(
                Loop::ALL.iter().map(|l| (l.gain().to_string(), d.operator.gains[l.index()])).collect(),
            )),
            crossovers: Some(Named(d.loops.iter().map(|l| (l.lp.name().to_string(), l.crossover)).collect())),
            hqm_peak: Some(d.hqm_peak.0),
            hqm_frequency: Some(d.hqm_peak.1),
            eigenvalues: Some(d.eigenvalues.iter().map(|z| [z.re, z.im]).collect()),
            failure: None,
        },
        Err(f) => ControlPoint {
            speed,
            value,
            gains: None,
            crossovers: None,
            hqm_peak: None,
            hqm_frequency: None,
            eigenvalues: None,
            failure: Some(f.to_string()),
        },
    }
}

/// A transfer function's values as magnitude (dB) and unwrapped phase (deg).
fn curve(values: &[Complex<f64>]) -> Curve {
    let mut phase_deg: Vec<f64> = values.iter().map(|z| z.arg().to_degrees()).collect();
    unwrap_degrees(&mut phase_deg);
    Curve { magnitude_db: values.iter().map(|z| 20.0 * z.norm().log10()).collect(), phase_deg }
}

/// The loops' open and closed loops and the metric of `d` on [`curve_frequencies`].
fn curves(d: &Design) -> LoopCurves {
    let frequencies = curve_frequencies();
    let r = d.responses(&frequencies);
    let named = |loops: &[(Loop, Vec<Complex<f64>>)]| {
        Named(loops.iter().map(|(l, h)| (l.name().to_string(), curve(h))).collect())
    };
    LoopCurves {
        open: named(&r.open),
        closed: named(&r.closed),
        hqm: r.hqm.iter().map(|z| z.norm()).collect(),
        frequencies,
    }
}

impl ControlReport {
    /// The x of each point: the speed, or the varied parameter's value.
    fn x(&self, p: &ControlPoint) -> f64 {
        p.value.unwrap_or(p.speed)
    }

    /// The points' table: the speed (or value), the gains, the metric's peak, and failures.
    fn points_table(&self) -> Table {
        let x = self.variable.clone().unwrap_or_else(|| "speed".into());
        let mut header = vec![x];
        header.extend(Loop::ALL.iter().map(|l| l.gain().to_string()));
        header.extend(["HQM peak", "HQM rad/s", "failure"].map(String::from));
        let mut t = Table::new(&header);
        for p in &self.points {
            let mut row = vec![Cell::Number(self.x(p))];
            match &p.gains {
                Some(g) => row.extend(g.0.iter().map(|(_, k)| Cell::Number(*k))),
                None => row.extend((0..5).map(|_| Cell::None)),
            }
            row.push(p.hqm_peak.into());
            row.push(p.hqm_frequency.into());
            row.push(p.failure.clone().map_or(Cell::None, Cell::Text));
            t.row(row);
        }
        t
    }
}

impl Report for ControlReport {
    fn command(&self) -> &'static str {
        "control"
    }

    fn table(&self) -> Table {
        self.points_table()
    }

    fn text(&self) -> Vec<Block> {
        let [p] = &self.points[..] else { return vec![Block::Table(self.points_table())] };
        if self.variable.is_some() {
            return vec![Block::Table(self.points_table())];
        }
        let mut blocks = vec![Block::Note(format!(
            "{} at {} m/s, {} rule",
            self.title,
            crate::number::number(p.speed),
            self.rule.name()
        ))];
        if let Some(why) = &p.failure {
            blocks.push(Block::Line(format!("no controller: {why}")));
            return blocks;
        }
        let mut t = Table::new(&["loop", "feeds back", "gain", "value", "crossover rad/s"]);
        let gains = p.gains.as_ref().map(|g| g.0.clone()).unwrap_or_default();
        for (name, crossover) in p.crossovers.iter().flat_map(|c| c.0.iter()) {
            let lp = Loop::ALL.iter().find(|l| l.name() == name).expect("a loop");
            let gain = gains.iter().find(|(g, _)| g == lp.gain()).map(|g| g.1);
            t.row(vec![
                name.as_str().into(),
                lp.signal().into(),
                lp.gain().into(),
                gain.into(),
                (*crossover).into(),
            ]);
        }
        blocks.push(Block::Table(t));
        if let (Some(peak), Some(w)) = (p.hqm_peak, p.hqm_frequency) {
            blocks.push(Block::Line(format!(
                "handling quality metric: peak {} at {} rad/s",
                crate::number::number(peak),
                crate::number::number(w)
            )));
        }
        let mut e = Table::new(&["closed-loop eigenvalue", "re", "im"]);
        for (k, z) in p.eigenvalues.iter().flatten().enumerate() {
            e.row(vec![Cell::Number((k + 1) as f64), z[0].into(), z[1].into()]);
        }
        blocks.push(Block::Table(e));
        blocks
    }

    fn describe(&self, path: &[Key]) -> Option<String> {
        match path {
            [Key::Field("points"), Key::Index(i), Key::Field(f), ..] => {
                Some(format!("the {f} at point {} ({} m/s)", i + 1, self.points.get(*i)?.speed))
            }
            _ => None,
        }
    }
}

/// At one speed: the open loops' Bode plot, the closed loops' magnitudes and the metric against
/// frequency; against speed or a parameter: the metric's peak and the gains.
impl Plot for ControlReport {
    fn chart(&self) -> Chart {
        let log_w = || Axis { label: "frequency [rad/s]".into(), log: true, range: None };
        if let Some(c) = &self.curves {
            let lines = |curves: &Named<Curve>, phase: bool| -> Vec<Series> {
                curves
                    .0
                    .iter()
                    .enumerate()
                    .map(|(k, (name, curve))| {
                        let y = if phase { &curve.phase_deg } else { &curve.magnitude_db };
                        Series {
                            label: name.clone(),
                            points: c.frequencies.iter().copied().zip(y.iter().copied()).collect(),
                            color: k,
                            ..Series::default()
                        }
                    })
                    .collect()
            };
            let panel = |title: &str, y: &str, series: Vec<Series>| Panel {
                title: title.into(),
                x: log_w(),
                y: Axis::new(y),
                series,
                ..Panel::default()
            };
            let hqm = Series {
                label: "HQM".into(),
                points: c.frequencies.iter().copied().zip(c.hqm.iter().copied()).collect(),
                ..Series::default()
            };
            let speed = self.points.first().map_or(0.0, |p| p.speed);
            return Chart {
                title: format!("{} at {} m/s", self.title, crate::number::number(speed)),
                panels: vec![
                    panel("open loops", "magnitude [dB]", lines(&c.open, false)),
                    panel("open loops", "phase [deg]", lines(&c.open, true)),
                    panel("closed loops", "magnitude [dB]", lines(&c.closed, false)),
                    panel("handling quality metric", "magnitude", vec![hqm]),
                ],
                columns: 2,
            };
        }
        let x_label = match &self.variable {
            Some(name) => name.clone(),
            None => "speed [m/s]".into(),
        };
        let along = |f: &dyn Fn(&ControlPoint) -> Option<f64>| -> Vec<(f64, f64)> {
            self.points.iter().map(|p| (self.x(p), f(p).unwrap_or(f64::NAN))).collect()
        };
        let hqm = Series { label: "HQM peak".into(), points: along(&|p| p.hqm_peak), ..Series::default() };
        let gains: Vec<Series> = Loop::ALL
            .iter()
            .enumerate()
            .map(|(k, l)| Series {
                label: l.gain().into(),
                points: along(&|p| p.gains.as_ref().map(|g| g.0[l.index()].1.abs())),
                color: k,
                ..Series::default()
            })
            .collect();
        Chart {
            title: self.title.clone(),
            panels: vec![
                Panel {
                    x: Axis::new(&x_label),
                    y: Axis::new("HQM peak"),
                    series: vec![hqm],
                    ..Panel::default()
                },
                Panel {
                    x: Axis::new(&x_label),
                    y: Axis { label: "gain magnitude".into(), log: true, range: None },
                    series: gains,
                    ..Panel::default()
                },
            ],
            columns: 0,
        }
    }
}

/// `control lane-change`.
#[derive(Clone, Debug, Serialize)]
pub struct LaneChangeReport {
    /// The model.
    pub model: String,
    /// The rider's torque.
    pub input: Input,
    /// The inner loops' rule.
    pub rule: Rule,
    /// The gains, by name.
    pub gains: Named<f64>,
    /// The run.
    #[serde(flatten)]
    pub run: LaneChange,
    /// The run, as a chart's title names it.
    #[serde(skip)]
    pub title: String,
}

/// `control lane-change`: the lane change `lane` at speed `v` tracked by `system` with the rider of
/// `options`; an error where the rules give no stable controller there.
pub fn lane_change_run(
    system: &System,
    options: &Options,
    v: f64,
    lane: Lane,
) -> Result<LaneChangeReport, BicycleError> {
    let d = design(system, v, options)?
        .map_err(|f| BicycleError::NoController { speed: v, why: f.to_string() })?;
    let info = system.info();
    Ok(LaneChangeReport {
        model: info.name.to_string(),
        input: options.input,
        rule: options.rule,
        gains: Named(Loop::ALL.iter().map(|l| (l.gain().to_string(), d.operator.gains[l.index()])).collect()),
        run: lane_change(&d, lane),
        title: format!(
            "{} {} lane change at {} m/s ({})",
            info.name,
            lane.name(),
            crate::number::number(v),
            system.set().name
        ),
    })
}

impl Report for LaneChangeReport {
    fn command(&self) -> &'static str {
        "control lane-change"
    }

    fn table(&self) -> Table {
        let r = &self.run;
        let mut t = Table::new(&[
            "t", "distance", "road", "command", "front", "rear", "yaw", "roll", "steer", "torque",
        ]);
        for k in 0..r.time.len() {
            t.row(
                [
                    r.time[k],
                    r.distance[k],
                    r.road[k],
                    r.command[k],
                    r.front[k],
                    r.rear[k],
                    r.yaw[k],
                    r.roll[k],
                    r.steer[k],
                    r.torque[k],
                ]
                .map(Cell::Number)
                .to_vec(),
            );
        }
        t
    }

    fn notes(&self) -> Vec<String> {
        let gains: Vec<String> =
            self.gains.0.iter().map(|(n, k)| format!("{n} {}", crate::number::number(*k))).collect();
        vec![self.title.clone(), format!("gains: {}", gains.join(", "))]
    }
}

/// The path and both contacts against distance, then roll and steer, then the rider's torque,
/// against time.
impl Plot for LaneChangeReport {
    fn chart(&self) -> Chart {
        let r = &self.run;
        let series = |label: &str, x: &[f64], y: &[f64], color: usize, dashed: bool| Series {
            label: label.into(),
            points: x.iter().copied().zip(y.iter().copied()).collect(),
            color,
            dashed,
            ..Series::default()
        };
        let rear: Vec<f64> = r.distance.iter().map(|x| x - r.front_ahead).collect();
        let path = Panel {
            title: "path".into(),
            x: Axis::new("distance [m]"),
            y: Axis::new("lateral position [m]"),
            series: vec![
                series("road", &r.distance, &r.road, 0, true),
                series("front contact", &r.distance, &r.front, 1, false),
                series("rear contact", &rear, &r.rear, 2, false),
            ],
            ..Panel::default()
        };
        let angles = Panel {
            title: "roll and steer".into(),
            x: Axis::new("time [s]"),
            y: Axis::new("angle [rad]"),
            series: vec![
                series("roll", &r.time, &r.roll, 0, false),
                series("steer", &r.time, &r.steer, 1, false),
            ],
            ..Panel::default()
        };
        let torque = Panel {
            title: self.input.torque().into(),
            x: Axis::new("time [s]"),
            y: Axis::new("torque [N m]"),
            series: vec![series(self.input.torque(), &r.time, &r.torque, 0, false)],
            ..Panel::default()
        };
        Chart { title: self.title.clone(), panels: vec![path, angles, torque], columns: 0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::{render, Format};

    #[test]
    fn where_the_rules_fail_the_report_has_the_reason_and_no_numbers() {
        let system = System::new("whipple", "benchmark", &[]).unwrap();
        let report = control(&system, &Options::default(), &At::Speed(2.0)).unwrap();
        let json = render(&report, Format::Json).unwrap();
        assert!(json.contains("\"gains\": null") && json.contains("\"hqm_peak\": null"), "{json}");
        assert!(json.contains("\"failure\": \"no kPhiDot gain"), "{json}");
        let text = render(&report, Format::Text).unwrap();
        assert!(text.contains("no controller: no kPhiDot gain of magnitude 1e-4 to 1e5"), "{text}");
    }
}
