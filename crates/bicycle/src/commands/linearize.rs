//! `linearize`: the linear model `x' = A x + B r` about the upright motion at a speed, reduced or
//! with every independent state, or the benchmark's canonical matrices.

use super::rows;
use crate::error::BicycleError;
use crate::report::{number, Block, Cell, Key, Report, Table};
use crate::system::System;
use serde::Serialize;

/// `linearize`: `x' = A x + B r` over the reduced (or full) states.
#[derive(Clone, Debug, Serialize)]
pub struct LinearizeReport {
    /// The states, in order.
    pub states: Vec<String>,
    /// The inputs, in order.
    pub inputs: Vec<String>,
    /// State matrix, row-major.
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    /// Input matrix, row-major.
    #[serde(rename = "B")]
    pub b: Vec<Vec<f64>>,
    /// The speed of the operating point.
    pub speed: f64,
    /// Each entry's standard deviation to first order, where the parameters carry uncertainties
    /// (the reduced model only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub std: Option<MatrixStd>,
    /// The entries over Monte Carlo samples of the parameters, on request (the reduced model).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<MonteCarloMatrices>,
}

/// The entries of `A` and `B` over samples of the parameters.
#[derive(Clone, Debug, Serialize)]
pub struct MonteCarloMatrices {
    /// Samples drawn.
    pub samples: usize,
    /// Their seed.
    pub seed: u64,
    /// Samples the model refused or whose linearisation failed.
    pub failed: usize,
    /// The entries' means.
    pub mean: MatrixStd,
    /// Their sample standard deviations.
    pub std: MatrixStd,
}

/// The standard deviations of `A` and `B`, row-major.
#[derive(Clone, Debug, Serialize)]
pub struct MatrixStd {
    /// Of `A`.
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    /// Of `B`.
    #[serde(rename = "B")]
    pub b: Vec<Vec<f64>>,
}

/// `linearize`: the linear model at speed `speed`, reduced or with every independent state; the
/// reduced one with its entries' first-order deviations where the parameters carry uncertainties.
pub fn linearize(
    system: &System,
    speed: f64,
    full: bool,
    samples: Option<crate::sensitivity::Samples>,
) -> Result<LinearizeReport, BicycleError> {
    let lin = if full {
        crate::linear::linearize_full(system, speed)?
    } else {
        crate::linear::linearize_reduced(system, speed)?
    };
    let uncertain = crate::sensitivity::uncertainties(system);
    let std = if !full && uncertain.iter().any(Option::is_some) {
        let d = crate::sensitivity::linear_derivatives(system, speed)?;
        let std = |m: &kane_runtime::DMatrix<f64>, dm: &[kane_runtime::DMatrix<f64>]| {
            (0..m.nrows())
                .map(|i| {
                    (0..m.ncols())
                        .map(|j| {
                            let gradient: Vec<f64> = dm.iter().map(|d| d[(i, j)]).collect();
                            crate::sensitivity::propagate(&uncertain, m[(i, j)], &gradient).std_dev()
                        })
                        .collect()
                })
                .collect()
        };
        Some(MatrixStd { a: std(&d.a, &d.da_dp), b: std(&d.b, &d.db_dp) })
    } else {
        None
    };
    let monte_carlo = match samples {
        Some(_) if full => {
            return Err(BicycleError::BadRange {
                input: "--samples with --full".into(),
                reason: "Monte Carlo runs over the reduced model only".into(),
            })
        }
        Some(s) => Some(matrix_monte_carlo(system, speed, s, (lin.a.shape(), lin.b.shape()))?),
        None => None,
    };
    Ok(LinearizeReport {
        a: rows(&lin.a),
        b: rows(&lin.b),
        states: lin.states,
        inputs: lin.inputs,
        speed,
        std,
        monte_carlo,
    })
}

/// The reduced model's entries over `samples` of the parameters.
fn matrix_monte_carlo(
    system: &System,
    speed: f64,
    samples: crate::sensitivity::Samples,
    (a, b): ((usize, usize), (usize, usize)),
) -> Result<MonteCarloMatrices, BicycleError> {
    crate::sensitivity::require_uncertainties(system)?;
    let run = crate::sensitivity::monte_carlo(system, samples, |s| {
        let lin = crate::linear::linearize_reduced(s, speed)?;
        let row_major =
            |m: &kane_runtime::DMatrix<f64>| rows(m).into_iter().flatten().map(Some).collect::<Vec<_>>();
        Ok([row_major(&lin.a), row_major(&lin.b)].concat())
    })?;
    let matrices = |f: fn(&crate::sensitivity::Statistic) -> f64| {
        let values: Vec<f64> = run.statistics.iter().map(f).collect();
        let (va, vb) = values.split_at((a.0 * a.1).min(values.len()));
        let shape = |v: &[f64], columns: usize| v.chunks(columns.max(1)).map(<[f64]>::to_vec).collect();
        MatrixStd { a: shape(va, a.1), b: shape(vb, b.1) }
    };
    Ok(MonteCarloMatrices {
        samples: samples.count,
        seed: samples.seed,
        failed: run.failed,
        mean: matrices(|s| s.mean),
        std: matrices(|s| s.std),
    })
}

impl LinearizeReport {
    /// Entry `(i, j)` of matrix `name` (`x`), with its deviation where it has one.
    fn cell(&self, name: &str, i: usize, j: usize, x: f64) -> Cell {
        let std = self.std.as_ref().map(|s| if name == "A" { &s.a } else { &s.b });
        match std.and_then(|m| m.get(i)?.get(j).copied()) {
            Some(s) => Cell::Uncertain(x, s),
            None => Cell::Number(x),
        }
    }
}

impl Report for LinearizeReport {
    fn command(&self) -> &'static str {
        "linearize"
    }

    /// Both matrices in one table, an entry a row: `matrix,row,column,value`.
    fn table(&self) -> Table {
        let mut header = vec!["matrix".to_string(), "row".into(), "column".into(), "value".into()];
        if let Some(mc) = &self.monte_carlo {
            header.push(format!("Monte Carlo ({} samples, seed {})", mc.samples, mc.seed));
        }
        let mut t = Table::new(&header);
        for (name, m, columns) in [("A", &self.a, &self.states), ("B", &self.b, &self.inputs)] {
            for (i, row) in m.iter().enumerate() {
                for (j, x) in row.iter().enumerate() {
                    let mut row = vec![
                        name.into(),
                        self.states[i].as_str().into(),
                        columns[j].as_str().into(),
                        self.cell(name, i, j, *x),
                    ];
                    if let Some(mc) = &self.monte_carlo {
                        let pick = |m: &MatrixStd| if name == "A" { m.a[i][j] } else { m.b[i][j] };
                        row.push(Cell::Uncertain(pick(&mc.mean), pick(&mc.std)));
                    }
                    t.row(row);
                }
            }
        }
        t
    }

    /// A table per matrix, rows by state and columns by state or input.
    fn text(&self) -> Vec<Block> {
        let mut blocks = Vec::new();
        for (name, m, columns) in [("A", &self.a, &self.states), ("B", &self.b, &self.inputs)] {
            let mut header = vec![name.to_string()];
            header.extend(columns.iter().cloned());
            let mut t = Table::new(&header);
            t.title = Some(format!("{name}:"));
            for (i, row) in m.iter().enumerate() {
                let mut cells = vec![Cell::from(self.states[i].as_str())];
                cells.extend(row.iter().enumerate().map(|(j, &x)| self.cell(name, i, j, x)));
                t.row(cells);
            }
            blocks.push(Block::Table(t));
        }
        if let Some(mc) = &self.monte_carlo {
            for (name, mean, std, columns) in
                [("A", &mc.mean.a, &mc.std.a, &self.states), ("B", &mc.mean.b, &mc.std.b, &self.inputs)]
            {
                let mut header = vec![name.to_string()];
                header.extend(columns.iter().cloned());
                let mut t = Table::new(&header);
                t.title = Some(format!("{name} over {} samples (seed {}):", mc.samples, mc.seed));
                for (i, (m, s)) in mean.iter().zip(std).enumerate() {
                    let mut cells = vec![Cell::from(self.states[i].as_str())];
                    cells.extend(m.iter().zip(s).map(|(m, s)| Cell::Uncertain(*m, *s)));
                    t.row(cells);
                }
                blocks.push(Block::Table(t));
            }
        }
        blocks
    }

    fn describe(&self, path: &[Key]) -> Option<String> {
        match path {
            [Key::Field(m), Key::Index(i), Key::Index(j)] => {
                let columns = if *m == "A" { &self.states } else { &self.inputs };
                Some(format!(
                    "{m}[{}, {}] at speed {} m/s",
                    self.states.get(*i)?,
                    columns.get(*j)?,
                    number(self.speed)
                ))
            }
            _ => None,
        }
    }
}

/// `linearize --canonical`: the benchmark matrices.
#[derive(Clone, Debug, Serialize)]
#[allow(non_snake_case)]
pub struct CanonicalReport {
    /// Mass matrix.
    pub M: Vec<Vec<f64>>,
    /// Velocity damping.
    pub C1: Vec<Vec<f64>>,
    /// Gravity stiffness.
    pub K0: Vec<Vec<f64>>,
    /// Velocity-squared stiffness.
    pub K2: Vec<Vec<f64>>,
    /// The inputs, in the order of the columns of `H`.
    pub inputs: Vec<String>,
    /// Generalised forces on roll and steer per unit input (`M q'' + ... = H r`).
    pub H: Vec<Vec<f64>>,
}

/// `linearize --canonical`: `M, C1, K0, K2` and the input matrix `H` of a two-degree-of-freedom
/// model.
pub fn canonical(system: &System) -> Result<CanonicalReport, BicycleError> {
    let c = crate::linear::canonical(system)?;
    Ok(CanonicalReport {
        M: rows(&c.m),
        C1: rows(&c.c1),
        K0: rows(&c.k0),
        K2: rows(&c.k2),
        inputs: c.inputs,
        H: rows(&c.h),
    })
}

impl Report for CanonicalReport {
    fn command(&self) -> &'static str {
        "linearize"
    }
    fn table(&self) -> Table {
        let mut t = Table::new(&["matrix", "row", "roll", "steer"]);
        for (name, m) in [("M", &self.M), ("C1", &self.C1), ("K0", &self.K0), ("K2", &self.K2)] {
            for (i, row) in ["roll", "steer"].iter().enumerate() {
                t.row(vec![name.into(), (*row).into(), m[i][0].into(), m[i][1].into()]);
            }
        }
        // H by input: the generalised force of one unit of it on roll and on steer.
        for (j, input) in self.inputs.iter().enumerate() {
            t.row(vec!["H".into(), input.as_str().into(), self.H[0][j].into(), self.H[1][j].into()]);
        }
        t
    }
}
