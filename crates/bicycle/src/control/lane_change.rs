//! The tracking task: a single or double lane change, as HumanControl's `lane_change.m` lays it out
//! and its Simulink model tracks it, with the rider previewing the path.
//!
//! The path is sampled along the ground every half metre for 250 m: straight for 35 m, then a
//! 2 m lane change at slope 0.2, and for the double lane change back 60 m after its start. The
//! rider's lateral command is the path as it will be `preview` seconds ahead (2.75 s for a steer
//! torque, 3.5 s for a roll torque) through the path filter `2.4^2 / (s^2 + 4.8 s + 2.4^2)`; the road
//! under the front wheel is the path delayed by the preview. The closed loop is the linear model,
//! its input linear between the samples (as Simulink's `FromWorkspace` interpolates), so each step is
//! exact: one matrix exponential for the whole run.

use kane_runtime::{DMatrix, DVector};
use serde::Serialize;

use super::design::Design;
use super::loops::PATH_FILTER;
use super::Loop;

/// Which manoeuvre.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Lane {
    /// Into the next lane and stay there.
    Single,
    /// Into the next lane and back 60 m after the start of the change.
    Double,
}

impl Lane {
    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Lane::Single => "single",
            Lane::Double => "double",
        }
    }
}

/// HumanControl's lane change: start (m), width (m), slope, path length (m), samples, lane length (m).
const START: f64 = 35.0;
const WIDTH: f64 = 2.0;
const SLOPE: f64 = 0.2;
const LENGTH: f64 = 250.0;
const STEPS: usize = 500;
const LANE: f64 = 60.0;

/// The path's lateral position (m) at distance `x` (m) along it.
pub fn path(lane: Lane, x: f64) -> f64 {
    let end_of_slope = WIDTH / SLOPE + START;
    if x > START && x <= end_of_slope {
        return SLOPE * (x - START);
    }
    match lane {
        Lane::Single => {
            if x > end_of_slope {
                WIDTH
            } else {
                0.0
            }
        }
        Lane::Double => {
            let start_back = START + LANE - WIDTH / SLOPE;
            if x > end_of_slope && x <= start_back {
                WIDTH
            } else if x > start_back && x <= START + LANE {
                SLOPE * (START + LANE - x)
            } else {
                0.0
            }
        }
    }
}

/// A simulated lane change, every series at `time`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LaneChange {
    /// Forward speed (m/s).
    pub speed: f64,
    /// The manoeuvre.
    pub lane: Lane,
    /// The preview time (s).
    pub preview: f64,
    /// Time (s).
    pub time: Vec<f64>,
    /// The front contact's distance along the path (m): the speed times the time, the front wheel
    /// starting at 0.
    pub distance: Vec<f64>,
    /// How far the front contact is ahead of the rear one (m): the rear contact is at `distance`
    /// less this.
    pub front_ahead: f64,
    /// The road under the front wheel: the path delayed by the preview (m).
    pub road: Vec<f64>,
    /// The rider's lateral command: the path `preview` seconds ahead, filtered (m).
    pub command: Vec<f64>,
    /// The front contact's lateral position (m).
    pub front: Vec<f64>,
    /// The rear contact's lateral position (m).
    pub rear: Vec<f64>,
    /// Heading (rad).
    pub yaw: Vec<f64>,
    /// Roll angle (rad).
    pub roll: Vec<f64>,
    /// Steer angle (rad).
    pub steer: Vec<f64>,
    /// The rider's torque (N m): steer torque, or roll torque for a roll-torque rider.
    pub torque: Vec<f64>,
}

/// The lane change `lane` tracked by the controlled bicycle `design`.
pub fn lane_change(design: &Design, lane: Lane) -> LaneChange {
    let (v, input) = (design.speed, design.operator.input);
    let preview = input.preview();
    let plant = &design.plant;
    let n = plant.len();
    let (a_loop, b_loop) = design.operator.state_space(plant, Loop::Y);
    // States: the closed loop's (plant, neuromuscular filter), then the path filter's two, whose
    // output `w^2 f1` is the lateral command.
    let m = n + 4;
    let (w, z) = PATH_FILTER;
    let mut a = DMatrix::zeros(m, m);
    a.view_mut((0, 0), (n + 2, n + 2)).copy_from(&a_loop);
    for i in 0..n + 2 {
        a[(i, n + 2)] = b_loop[i] * w * w;
    }
    a[(n + 2, n + 3)] = 1.0;
    a[(n + 3, n + 2)] = -w * w;
    a[(n + 3, n + 3)] = -2.0 * z * w;
    let mut b = DVector::zeros(m);
    b[n + 3] = 1.0;

    let dx = LENGTH / STEPS as f64;
    let h = dx / v;
    let (phi, gamma0, gamma1) = first_order_hold(&a, &b, h);
    let raw: Vec<f64> = (0..=STEPS).map(|k| path(lane, k as f64 * dx)).collect();
    let time: Vec<f64> = (0..=STEPS).map(|k| k as f64 * h).collect();
    let mut state = DVector::zeros(m);
    let row = |r: Loop| plant.signals.row(r.index()).transpose();
    let (front, yaw, roll, steer) = (row(Loop::Y), row(Loop::Psi), row(Loop::Phi), row(Loop::Delta));
    let mut out = LaneChange {
        speed: v,
        lane,
        preview,
        time: time.clone(),
        distance: time.iter().map(|t| v * t).collect(),
        front_ahead: plant.front_ahead,
        road: time.iter().map(|&t| path(lane, v * (t - preview))).collect(),
        command: Vec::new(),
        front: Vec::new(),
        rear: Vec::new(),
        yaw: Vec::new(),
        roll: Vec::new(),
        steer: Vec::new(),
        torque: Vec::new(),
    };
    let (wn, _) = design.operator.neuromuscular;
    for k in 0..=STEPS {
        let x = state.rows(0, n);
        out.command.push(w * w * state[n + 2]);
        out.front.push(front.dot(&x));
        out.rear.push(x[plant.rear_lateral]);
        out.yaw.push(yaw.dot(&x));
        out.roll.push(roll.dot(&x));
        out.steer.push(steer.dot(&x));
        out.torque.push(wn * wn * state[n]);
        if k < STEPS {
            state = &phi * &state + &gamma0 * raw[k] + &gamma1 * (raw[k + 1] - raw[k]);
        }
    }
    out
}

/// The exact propagators over a step `h` of `x' = A x + b r` with `r` linear over the step:
/// `x(h) = Phi x(0) + Gamma0 r(0) + Gamma1 (r(h) - r(0))`, from one exponential of
/// `[[A, b, 0], [0, 0, 1/h], [0, 0, 0]] h`.
fn first_order_hold(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    h: f64,
) -> (DMatrix<f64>, DVector<f64>, DVector<f64>) {
    let n = a.nrows();
    let mut e = DMatrix::zeros(n + 2, n + 2);
    e.view_mut((0, 0), (n, n)).copy_from(&(a * h));
    e.view_mut((0, n), (n, 1)).copy_from(&(b * h));
    e[(n, n + 1)] = 1.0;
    let e = e.exp();
    let phi = e.view((0, 0), (n, n)).into_owned();
    let gamma0 = e.view((0, n), (n, 1)).column(0).into_owned();
    let gamma1 = e.view((0, n + 1), (n, 1)).column(0).into_owned();
    (phi, gamma0, gamma1)
}
