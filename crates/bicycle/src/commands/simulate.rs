//! `simulate`: the nonlinear model from its upright motion, with energy and constraint residuals;
//! drawn as the lateral coordinates against time.

use super::columns;
use crate::chart::Chart;
use crate::error::BicycleError;
use crate::plots::{self, Plot};
use crate::progress::Progress;
use crate::report::{number, Block, Cell, Key, Named, Report, Table};
use crate::simulate::{self, Simulation, SimulationConfig};
use crate::system::System;
use kane_runtime::Var;
use serde::Serialize;

/// `simulate`: a nonlinear trajectory.
#[derive(Clone, Debug, Serialize)]
pub struct SimulationReport {
    /// The model.
    pub model: String,
    /// Output times [s], ending at the fall if the bicycle fell.
    pub t: Vec<f64>,
    /// Every coordinate's values.
    pub q: Named<Vec<f64>>,
    /// Every speed's values.
    pub u: Named<Vec<f64>>,
    /// Total energy [J].
    pub energy: Vec<f64>,
    /// Largest constraint residual.
    pub residual: Vec<f64>,
    /// When the bicycle fell, if it did.
    pub fell: Option<f64>,
    /// The coordinates of the lateral motion (roll, steer, a rider's).
    #[serde(skip)]
    pub lateral: Vec<String>,
    /// The run, as a chart's title names it (`whipple at 5 m/s (benchmark)`).
    #[serde(skip)]
    pub title: String,
}

/// `simulate`: the nonlinear model from its upright motion.
pub fn simulate(
    system: &System,
    config: &SimulationConfig,
    progress: &dyn Progress,
) -> Result<SimulationReport, BicycleError> {
    let sim: Simulation = simulate::simulate_with(system, config, progress)?;
    let info = system.info();
    let names = |v: &[Var]| v.iter().map(|v| v.name.to_string()).collect::<Vec<_>>();
    Ok(SimulationReport {
        model: info.name.to_string(),
        q: columns(&names(info.coordinates), &sim.q),
        u: columns(&names(info.speeds), &sim.u),
        t: sim.t,
        energy: sim.energy,
        residual: sim.residual,
        fell: sim.fell,
        lateral: sim.lateral,
        title: format!("{} at {} m/s ({})", info.name, config.speed, system.set().name),
    })
}

/// The lateral coordinates against time.
impl Plot for SimulationReport {
    fn chart(&self) -> Chart {
        plots::lateral_motion(&self.t, &self.q.0, &self.lateral, &self.title)
    }
}

impl Report for SimulationReport {
    fn command(&self) -> &'static str {
        "simulate"
    }
    fn table(&self) -> Table {
        let mut header = vec!["t".to_string()];
        header.extend(self.q.0.iter().chain(&self.u.0).map(|(n, _)| n.clone()));
        header.extend(["energy".to_string(), "residual".to_string()]);
        let mut t = Table::new(&header);
        for k in 0..self.t.len() {
            let mut row = vec![Cell::Number(self.t[k])];
            row.extend(self.q.0.iter().chain(&self.u.0).map(|(_, x)| Cell::Number(x[k])));
            row.push(self.energy[k].into());
            row.push(self.residual[k].into());
            t.row(row);
        }
        t
    }
    fn notes(&self) -> Vec<String> {
        match self.fell {
            Some(at) => {
                vec![format!("the bicycle fell over (roll reached the fall angle) at t = {} s", number(at))]
            }
            None => Vec::new(),
        }
    }
    fn text(&self) -> Vec<Block> {
        // The fall is said after the trajectory, where a reader reaches the end of it.
        let mut blocks = vec![Block::Table(self.table())];
        blocks.extend(self.notes().into_iter().map(Block::Note));
        blocks
    }
    fn describe(&self, path: &[Key]) -> Option<String> {
        let at = |k: &usize| self.t.get(*k).map_or(String::new(), |t| format!(" at t = {} s", number(*t)));
        match path {
            [Key::Field(f), Key::Name(n), Key::Index(k)] => Some(format!("{f} `{n}`{}", at(k))),
            [Key::Field(f), Key::Index(k)] => Some(format!("the {f}{}", at(k))),
            _ => None,
        }
    }
}
