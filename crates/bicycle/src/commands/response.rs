//! `response`: the linear model's impulse, step or frequency response to one input, by state;
//! drawn as every state against time, or as a Bode plot.

use super::columns;
use crate::chart::Chart;
use crate::error::BicycleError;
use crate::plots::{self, Plot};
use crate::report::{number, Cell, Key, Named, Report, Table};
use crate::response::{self, FrequencyResponse, TimeResponse};
use crate::system::System;
use serde::Serialize;

/// Which response of the linear model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ResponseKind {
    /// To a unit impulse at t = 0.
    Impulse,
    /// To a unit step at t = 0.
    Step,
    /// Bode magnitude and phase.
    Frequency,
}

/// What `response` computes.
#[derive(Clone, Debug, PartialEq)]
pub struct ResponseRequest {
    /// Which response.
    pub kind: ResponseKind,
    /// Forward speed [m/s].
    pub speed: f64,
    /// The input (`T4`, `Fcl`).
    pub input: String,
    /// Duration of an impulse or step response [s].
    pub t_end: f64,
    /// Output times of an impulse or step response.
    pub outputs: usize,
    /// Frequencies of a frequency response [rad/s].
    pub frequencies: Vec<f64>,
}

/// `response impulse|step`: every state against time.
#[derive(Clone, Debug, Serialize)]
pub struct TimeResponseReport {
    /// Output times [s].
    pub t: Vec<f64>,
    /// The states.
    pub states: Vec<String>,
    /// Each state's values.
    pub response: Named<Vec<f64>>,
    /// The run, as a chart's title names it (`whipple T4 at 5 m/s (benchmark)`).
    #[serde(skip)]
    pub title: String,
}

/// `response frequency`: Bode magnitude and phase of every state.
#[derive(Clone, Debug, Serialize)]
pub struct FrequencyResponseReport {
    /// Frequencies [rad/s].
    pub frequencies: Vec<f64>,
    /// The states.
    pub states: Vec<String>,
    /// Each state's magnitude [dB].
    pub magnitude_db: Named<Vec<f64>>,
    /// Each state's phase [deg], unwrapped.
    pub phase_deg: Named<Vec<f64>>,
    /// The run, as a chart's title names it.
    #[serde(skip)]
    pub title: String,
}

/// The report of `response`: in time or in frequency.
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
pub enum ResponseReport {
    /// Impulse or step.
    Time(TimeResponseReport),
    /// Frequency.
    Frequency(FrequencyResponseReport),
}

/// `response`: the linear model's response to one input.
pub fn response(system: &System, request: &ResponseRequest) -> Result<ResponseReport, BicycleError> {
    let r = request;
    let title = format!("{} {} at {} m/s ({})", system.info().name, r.input, r.speed, system.set().name);
    if r.kind == ResponseKind::Frequency {
        let f: FrequencyResponse = response::bode(system, r.speed, &r.input, &r.frequencies)?;
        return Ok(ResponseReport::Frequency(FrequencyResponseReport {
            magnitude_db: columns(&f.states, &f.magnitude_db),
            phase_deg: columns(&f.states, &f.phase_deg),
            frequencies: f.frequencies,
            states: f.states,
            title,
        }));
    }
    let step = r.kind == ResponseKind::Step;
    let t: TimeResponse = response::time_response(system, r.speed, &r.input, step, r.t_end, r.outputs)?;
    Ok(ResponseReport::Time(TimeResponseReport {
        response: columns(&t.states, &t.x),
        t: t.t,
        states: t.states,
        title,
    }))
}

/// Every state against time, or the Bode plot of every state.
impl Plot for ResponseReport {
    fn chart(&self) -> Chart {
        match self {
            ResponseReport::Time(r) => plots::time_response(&r.t, &r.response.0, &r.title),
            ResponseReport::Frequency(f) => {
                plots::bode(&f.frequencies, &f.magnitude_db.0, &f.phase_deg.0, &f.title)
            }
        }
    }
}

impl Report for ResponseReport {
    fn command(&self) -> &'static str {
        "response"
    }
    fn table(&self) -> Table {
        match self {
            ResponseReport::Time(r) => {
                let mut header = vec!["t".to_string()];
                header.extend(r.states.iter().cloned());
                let mut t = Table::new(&header);
                for (k, time) in r.t.iter().enumerate() {
                    let mut row = vec![Cell::Number(*time)];
                    row.extend(r.response.0.iter().map(|(_, x)| Cell::Number(x[k])));
                    t.row(row);
                }
                t
            }
            ResponseReport::Frequency(f) => {
                let mut header = vec!["rad/s".to_string()];
                for s in &f.states {
                    header.push(format!("{s} dB"));
                    header.push(format!("{s} deg"));
                }
                let mut t = Table::new(&header);
                for (k, w) in f.frequencies.iter().enumerate() {
                    let mut row = vec![Cell::Number(*w)];
                    for ((_, m), (_, p)) in f.magnitude_db.0.iter().zip(&f.phase_deg.0) {
                        row.push(m[k].into());
                        row.push(p[k].into());
                    }
                    t.row(row);
                }
                t
            }
        }
    }
    fn describe(&self, path: &[Key]) -> Option<String> {
        let (what, state, k) = match path {
            [Key::Field(f), Key::Name(s), Key::Index(k)] => (*f, s, *k),
            _ => return None,
        };
        let at = match self {
            ResponseReport::Time(r) => format!("t = {} s", number(*r.t.get(k)?)),
            ResponseReport::Frequency(f) => format!("{} rad/s", number(*f.frequencies.get(k)?)),
        };
        Some(format!("the {} of {state} at {at}", what.replace('_', " ")))
    }
}
