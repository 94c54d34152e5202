//! The chapter's figures that the catalogue's models can draw, each a chart with its data as a table
//! and an entry in an index saying its caption, model, parameter set and the command that draws it
//! alone. The diagrams, the motion-capture data and the videos are listed as not drawn.
//!
//! The builders, by what they draw: `eigenvalues` (against speed or the flywheel's rate, root
//! loci), `phasors` (eigenvectors as polar plots), `lateral` (responses to a lateral force),
//! `gyro` (the GyroBike run), and beyond the chapter `control` (the leaning rider with a rider in the
//! loop). Nothing here writes a file: `files` writes a drawn set, replacing
//! only files this index says are its own (see [`may_replace`]).

mod control;
mod eigenvalues;
mod gyro;
mod lateral;
mod phasors;
mod tyres;

pub use phasors::mode_shapes;

use crate::chart::{Chart, ImageFormat};
use crate::error::BicycleError;
use crate::report::{Cell, Table};
use crate::system::System;
use control::leaning_rider_control;
use eigenvalues::{flywheel_figure, real_parts_figure, root_locus, speed_figure};
use gyro::gyro_simulation;
use lateral::{lateral_bode, lateral_impulse};
use phasors::{phasor_figure, weave_vectors_figure};
use std::fmt::Write;
use std::path::Path;
use tyres::{kick_plate, knife_edge_beside_tyres};

/// What a figure shows and where it comes from.
#[derive(Clone, Copy, Debug)]
pub struct FigureSpec {
    /// The chapter's figure number (`4.14`).
    pub number: &'static str,
    /// File stem (`fig-4-14-gyrobike-simulation`).
    pub name: &'static str,
    /// Caption.
    pub caption: &'static str,
    /// The model(s).
    pub model: &'static str,
    /// The parameter set(s) and operating point.
    pub params: &'static str,
    draw: fn() -> Result<Drawn, BicycleError>,
}

/// A figure's chart and data.
pub struct Drawn {
    /// The chart.
    pub chart: Chart,
    /// Its numbers, as a table.
    pub data: Table,
}

/// One drawn figure.
#[derive(Clone, Debug)]
pub struct Figure {
    /// What it shows.
    pub spec: FigureSpec,
    /// The chart.
    pub chart: Chart,
    /// The data, as a table (written as CSV).
    pub data: Table,
}

impl Figure {
    /// File stem.
    pub fn name(&self) -> &'static str {
        self.spec.name
    }
}

/// The chapter's figures that are not drawn, and why.
pub const NOT_DRAWN: [(&str, &str); 4] = [
    ("4.3", "diagram of the rider's arms"),
    ("4.17", "diagram of the de Lorenzo flexible rider"),
    ("4.22", "motion-capture data of no-hands riding"),
    ("videos", "the chapter's videos"),
];

/// The first line of the index, by which `figures` knows a directory it wrote.
const INDEX_TITLE: &str = "# Figures of Moore (2012), \"Extensions of the Whipple Model\"";
/// The index's file name.
pub const INDEX: &str = "README.md";

/// Eigenvalue axis of the GyroBike figures, as the chapter's.
const GYRO_RANGE: Option<(f64, f64)> = Some((-10.0, 10.0));

/// Every drawable figure, in the chapter's order, then those beyond it (numbered `R.1`, ...).
pub const FIGURES: [FigureSpec; 22] = [
    FigureSpec {
        number: "4.1",
        name: "fig-4-01-lateral-impulse",
        caption: "Figure 4.1: roll and steer after an impulse of roll torque and of lateral force at the seat, 7 m/s",
        model: "lateral",
        params: "rigid-jason (Rigid bicycle, rider Jason), 7 m/s",
        draw: lateral_impulse,
    },
    FigureSpec {
        number: "4.2",
        name: "fig-4-02-lateral-frequency",
        caption: "Figure 4.2: Bode plot of roll and steer for a roll torque and a lateral force at the seat, 7 m/s",
        model: "lateral",
        params: "rigid-jason (Rigid bicycle, rider Jason), 7 m/s",
        draw: lateral_bode,
    },
    FigureSpec {
        number: "4.4",
        name: "fig-4-04-arms-root-locus",
        caption: "Figure 4.4: rider arms, eigenvalues from 0 to 10 m/s",
        model: "arms (lateral+arms)",
        params: "rigid+jason@2011 (Jason on the Rigid bicycle, 2011 seating)",
        draw: || root_locus(&arms()?),
    },
    FigureSpec {
        number: "4.5",
        name: "fig-4-05-arms-speed",
        caption: "Figure 4.5: rider arms, eigenvalues against speed",
        model: "arms (lateral+arms)",
        params: "rigid+jason@2011 (Jason on the Rigid bicycle, 2011 seating)",
        draw: || speed_figure(&arms()?, None),
    },
    FigureSpec {
        number: "4.6",
        name: "fig-4-06-arms-phasors-0.5",
        caption: "Figure 4.6: rider arms, eigenvectors at 0.5 m/s",
        model: "arms (lateral+arms)",
        params: "rigid+jason@2011, 0.5 m/s",
        draw: || phasor_figure(&arms()?, 0.5),
    },
    FigureSpec {
        number: "4.7",
        name: "fig-4-07-arms-phasors-3",
        caption: "Figure 4.7: rider arms, eigenvectors at 3 m/s",
        model: "arms (lateral+arms)",
        params: "rigid+jason@2011, 3 m/s",
        draw: || phasor_figure(&arms()?, 3.0),
    },
    FigureSpec {
        number: "4.8",
        name: "fig-4-08-arms-phasors-5",
        caption: "Figure 4.8: rider arms, eigenvectors at 5 m/s",
        model: "arms (lateral+arms)",
        params: "rigid+jason@2011, 5 m/s",
        draw: || phasor_figure(&arms()?, 5.0),
    },
    FigureSpec {
        number: "4.9",
        name: "fig-4-09-arms-phasors-8",
        caption: "Figure 4.9: rider arms, eigenvectors at 8 m/s",
        model: "arms (lateral+arms)",
        params: "rigid+jason@2011, 8 m/s",
        draw: || phasor_figure(&arms()?, 8.0),
    },
    FigureSpec {
        number: "4.10",
        name: "fig-4-10-gyrobike-speed",
        caption: "Figure 4.10: GyroBike without rider, eigenvalues against speed, flywheel still",
        model: "gyro",
        params: "gyrobike, flywheel not spinning",
        draw: || speed_figure(&System::new("gyro", "gyrobike", &[])?, GYRO_RANGE),
    },
    FigureSpec {
        number: "4.11",
        name: "fig-4-11-gyrobike-flywheel",
        caption: "Figure 4.11: GyroBike without rider at 0.5 m/s, eigenvalues against flywheel speed",
        model: "gyro",
        params: "gyrobike, 0.5 m/s, flywheel 0 to 10000 rpm",
        draw: || flywheel_figure(&System::new("gyro", "gyrobike", &[])?),
    },
    FigureSpec {
        number: "4.12",
        name: "fig-4-12-gyrobike-child-speed",
        caption: "Figure 4.12: GyroBike with the child rider, eigenvalues against speed, flywheel still",
        model: "gyro",
        params: "gyrobike-child, flywheel not spinning",
        draw: || speed_figure(&System::new("gyro", "gyrobike-child", &[])?, GYRO_RANGE),
    },
    FigureSpec {
        number: "4.13",
        name: "fig-4-13-gyrobike-child-flywheel",
        caption: "Figure 4.13: GyroBike with the child rider at 0.5 m/s, eigenvalues against flywheel speed",
        model: "gyro",
        params: "gyrobike-child, 0.5 m/s, flywheel 0 to 10000 rpm",
        draw: || flywheel_figure(&System::new("gyro", "gyrobike-child", &[])?),
    },
    FigureSpec {
        number: "4.14",
        name: "fig-4-14-gyrobike-simulation",
        caption: "Figure 4.14: GyroBike with the child rider at 0.5 m/s, flywheel at -5000 rpm, after u4(0) = 0.5 rad/s",
        model: "gyro (nonlinear)",
        params: "gyrobike-child, v = 0.5 m/s, u9 = -5000 rpm, u4(0) = 0.5 rad/s, 5 s",
        draw: gyro_simulation,
    },
    FigureSpec {
        number: "4.15",
        name: "fig-4-15-leaning-rider",
        caption: "Figure 4.15: leaning rider, eigenvalues against speed, no passive stiffness or damping",
        model: "lean",
        params: "browser-jason-lean (Browser bicycle, rider Jason), k9 = c9 = 0",
        draw: || speed_figure(&System::new("lean", "browser-jason-lean", &[])?, None),
    },
    FigureSpec {
        number: "4.16",
        name: "fig-4-16-leaning-rider-passive",
        caption: "Figure 4.16: leaning rider, eigenvalues against speed, k9 = 128 N m/rad, c9 = 50 N m s/rad",
        model: "lean",
        params: "browser-jason-lean with --set k9=128 --set c9=50",
        draw: || speed_figure(&lean_passive()?, None),
    },
    FigureSpec {
        number: "4.18",
        name: "fig-4-18-flexible-rider-real-parts",
        caption: "Figure 4.18: flexible rider (2007 model), real parts of the eigenvalues against speed; the weave is unstable at every speed",
        model: "flexible_rider",
        params: "delorenzo-2007",
        draw: || real_parts_figure(&flexible_2007()?, None),
    },
    FigureSpec {
        number: "4.19",
        name: "fig-4-19-flexible-rider-root-locus",
        caption: "Figure 4.19: flexible rider (2007 model), eigenvalues from 0 to 10 m/s",
        model: "flexible_rider",
        params: "delorenzo-2007",
        draw: || root_locus(&flexible_2007()?),
    },
    FigureSpec {
        number: "4.20",
        name: "fig-4-20-flexible-rider-weave-vectors",
        caption: "Figure 4.20: weave eigenvectors at 5 m/s, Whipple (benchmark) beside the flexible rider",
        model: "whipple and flexible_rider",
        params: "benchmark and delorenzo-2007, 5 m/s",
        draw: || weave_vectors_figure(&flexible_2007()?),
    },
    FigureSpec {
        number: "4.21",
        name: "fig-4-21-flexible-rider-stiff",
        caption: "Figure 4.21: flexible rider, stiffness x1000 and damping x30, real parts of the eigenvalues against speed (the rider modes lie off the axis)",
        model: "flexible_rider",
        params: "delorenzo with --set stiffness_factor=1000 --set damping_factor=30",
        // The bicycle's modes, which the stiff rider brings back, within the Whipple range; the
        // stiff rider's own modes (to -900 1/s) lie off the axis.
        draw: || real_parts_figure(&stiff_rider()?, Some((-10.0, 10.0))),
    },
    FigureSpec {
        number: "R.1",
        name: "fig-r-1-leaning-rider-control",
        caption: "Figure R.1 (beyond the chapter): leaning rider under the manual controller, largest closed-loop real part and HQM peak against speed",
        model: "lean, `bicycle control`",
        params: "browser-jason-lean with k9 = c9 = 0 (the rider's lean root stays unstable) and with --set k9=128 --set c9=50 (stable from 2.25 m/s), 2-10 m/s, published gain rules",
        draw: leaning_rider_control,
    },
    FigureSpec {
        number: "T.1",
        name: "fig-t-1-tyres-beside-knife-edge",
        caption: "Figure T.1 (beyond the chapter): the benchmark bicycle's eigenvalues against speed on knife edges and on tyres that slip (Schwalbe 28 x 1.75 at 400 kPa, its Magic Formula's slopes at the static loads)",
        model: "whipple, whipple+tyres",
        params: "benchmark, benchmark+schwalbe-400kpa, 0-10 m/s",
        draw: knife_edge_beside_tyres,
    },
    FigureSpec {
        number: "T.2",
        name: "fig-t-2-kick-plate",
        caption: "Figure T.2 (beyond the chapter): the kick plate's push on the rear tyre (100 N for 0.1 s) at 4.3 m/s, with the tyre's Magic Formula and its linear law",
        model: "whipple+tyres",
        params: "benchmark+schwalbe-400kpa, --pulse Fyr=100:0.5:0.6, with and without --linear-tyres",
        draw: kick_plate,
    },
];

fn arms() -> Result<System, BicycleError> {
    // The dissertation's arm parameters came from the 2011 seating rules.
    System::new("arms", "rigid+jason@2011", &[])
}

fn lean_passive() -> Result<System, BicycleError> {
    System::new("lean", "browser-jason-lean", &[("k9".into(), 128.0), ("c9".into(), 50.0)])
}

/// The flexible rider with the 2007 model's kinematics and dampers, whose numbers the chapter shows
/// (see the `delorenzo-2007` set).
fn flexible_2007() -> Result<System, BicycleError> {
    System::new("flexible_rider", "delorenzo-2007", &[])
}

fn stiff_rider() -> Result<System, BicycleError> {
    let factors = [("stiffness_factor".to_string(), 1000.0), ("damping_factor".to_string(), 30.0)];
    System::new("flexible_rider", "delorenzo", &factors)
}

fn numbers_table(header: &[&str], rows: impl Iterator<Item = Vec<f64>>) -> Table {
    let mut t = Table::new(header);
    t.rows = rows.map(|r| r.into_iter().map(Cell::Number).collect()).collect();
    t
}

/// rad/s of the flywheel relative to the front wheel for `rpm` (spinning like the front wheel).
fn flywheel_rate(rpm: f64) -> f64 {
    -rpm * 2.0 * std::f64::consts::PI / 60.0
}

/// The flywheel's spin rate: the model's nominal rate.
fn flywheel(system: &System) -> Result<&'static str, BicycleError> {
    let info = system.info();
    let k = *info.roles.nominal_rates.first().ok_or(BicycleError::NoRole { role: "flywheel rate" })?;
    Ok(info.speeds[k].name)
}

impl FigureSpec {
    /// Draw the figure.
    pub fn draw(&self) -> Result<Figure, BicycleError> {
        let mut drawn =
            (self.draw)().map_err(|e| BicycleError::Figure { number: self.number, source: Box::new(e) })?;
        drawn.chart.title = self.caption.to_string();
        Ok(Figure { spec: *self, chart: drawn.chart, data: drawn.data })
    }

    /// Its files: the image in `format` (`NAME.svg`, `NAME.png`) and the data (`NAME.csv`).
    pub fn files(&self, format: ImageFormat) -> [String; 2] {
        [format!("{}.{}", self.name, format.extension()), format!("{}.csv", self.name)]
    }

    /// The command that draws this figure alone.
    pub fn command(&self, format: ImageFormat) -> String {
        format!("bicycle figures --out DIR --format {} --only {}", format.extension(), self.number)
    }
}

/// Every figure the catalogue can draw, in the chapter's order.
pub fn figures() -> Result<Vec<Figure>, BicycleError> {
    FIGURES.iter().map(FigureSpec::draw).collect()
}

/// The figure of number `number` (`4.14`, or `Figure 4.14`), if it is drawable.
pub fn find(number: &str) -> Option<&'static FigureSpec> {
    FIGURES.iter().find(|f| f.number == number.trim_start_matches("Figure ").trim())
}

/// The index: each figure's files, caption, model, parameters and the command that draws it alone,
/// and the figures not drawn.
pub fn index(format: ImageFormat) -> String {
    let mut index = format!(
        "{INDEX_TITLE}\n\nWritten by `bicycle figures`; each figure's data is the CSV file beside it.\n\n"
    );
    for f in &FIGURES {
        let _ = writeln!(
            index,
            "- {} `{}.{}` (data `{}.csv`): {}. Model `{}`, parameters {}. Alone: `{}`",
            f.number,
            f.name,
            format.extension(),
            f.name,
            f.caption.split_once(": ").map_or(f.caption, |c| c.1),
            f.model,
            f.params,
            f.command(format)
        );
    }
    index.push_str("\nNot drawn:\n");
    for (figure, why) in NOT_DRAWN {
        let _ = writeln!(index, "- {figure}: {why}");
    }
    index
}

/// Whether `dir` holds an index `bicycle figures` wrote.
fn has_our_index(dir: &Path) -> bool {
    std::fs::read_to_string(dir.join(INDEX)).is_ok_and(|text| text.lines().next() == Some(INDEX_TITLE))
}

/// Whether `file` (a name in `dir`) may be replaced: it does not exist, or it is the figures' own
/// (the index `bicycle figures` wrote, or a figure file named as ours beside that index), or
/// `force`.
pub fn may_replace(dir: &Path, file: &str, force: bool) -> bool {
    if force || !dir.join(file).exists() {
        return true;
    }
    let ours = file == INDEX
        || FIGURES.iter().any(|f| ["svg", "png", "csv"].iter().any(|e| file == format!("{}.{e}", f.name)));
    ours && has_our_index(dir)
}
