//! Nonlinear simulation from the upright motion: adaptive Dormand-Prince on the projected state
//! derivative (dependent coordinates and speeds re-solved at every evaluation, so constraint drift
//! cannot build up), with energy and constraint residuals reported and a stop when the bicycle falls.

use crate::error::BicycleError;
use crate::evaluate::assign;
use crate::linear::upright;
use crate::modes::linspace;
use crate::progress::{Progress, Silent};
use crate::system::System;
use kane_runtime::{integrate, project, projected_state_derivative, OdeOptions, Workspace};

/// What to simulate.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationConfig {
    /// Forward speed of the initial upright motion \[m/s\].
    pub speed: f64,
    /// Duration \[s\].
    pub t_end: f64,
    /// Number of output times, evenly spaced from 0 to `t_end`.
    pub outputs: usize,
    /// Changes to the initial upright state by name (`u4 = 0.5` is a roll-rate kick); dependent
    /// coordinates and speeds are then re-solved.
    pub initial: Vec<(String, f64)>,
    /// Relative and absolute error tolerances of the integrator.
    pub tolerance: (f64, f64),
    /// The bicycle has fallen when the roll angle `q4` reaches this magnitude \[rad\] (default 60
    /// degrees; near 90 degrees the knife-edge contact geometry degenerates).
    pub fall_angle: f64,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        SimulationConfig {
            speed: 5.0,
            t_end: 5.0,
            outputs: 501,
            initial: Vec::new(),
            tolerance: (1e-10, 1e-12),
            fall_angle: std::f64::consts::FRAC_PI_3,
        }
    }
}

/// A simulated trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    /// Output times, ending at the fall if the bicycle fell.
    pub t: Vec<f64>,
    /// Every coordinate at each time (`q[step][coordinate]`), dependent ones solved.
    pub q: Vec<Vec<f64>>,
    /// Every speed at each time, dependent ones solved.
    pub u: Vec<Vec<f64>>,
    /// Total energy (the model's energy outputs summed) at each time \[J\].
    pub energy: Vec<f64>,
    /// Largest constraint residual of the integrated state (holonomic and velocity) at each time.
    pub residual: Vec<f64>,
    /// When the roll angle reached the fall angle, if it did.
    pub fell: Option<f64>,
    /// The coordinates that take part in the lateral dynamics (for plots): roll, steer and any
    /// rider coordinates, without position, heading and wheel angles.
    pub lateral: Vec<String>,
}

/// Simulate the unforced system from its upright motion with the configured changes.
pub fn simulate(system: &System, config: &SimulationConfig) -> Result<Simulation, BicycleError> {
    simulate_with(system, config, &Silent)
}

/// [`simulate`], telling `progress` how far in time it has got (in thousandths of the duration).
pub fn simulate_with(
    system: &System,
    config: &SimulationConfig,
    progress: &dyn Progress,
) -> Result<Simulation, BicycleError> {
    crate::checks::check_duration(config.t_end)?;
    crate::checks::check_outputs(config.outputs)?;
    let fall = config.fall_angle;
    if !(fall > 0.0 && fall < std::f64::consts::FRAC_PI_2) {
        return Err(BicycleError::Limit {
            what: format!("the fall angle {} rad", crate::report::number(fall)),
            limit: "must be positive and below pi/2 (where the wheel's contact leaves its branch)".into(),
        });
    }
    let (model, p, info) = (system.model(), system.p(), system.info());
    let (nq, nu) = (info.nq(), info.nu());
    let (mut q, mut u) = upright(system, config.speed)?;
    let (initial_q, initial_u): (Vec<_>, Vec<_>) =
        config.initial.iter().cloned().partition(|(name, _)| info.coordinate(name).is_some());
    assign(system, info.coordinates, "coordinate", &initial_q, &mut q)?;
    assign(system, info.speeds, "speed", &initial_u, &mut u)?;
    let mut x0: Vec<f64> = q.iter().chain(&u).copied().collect();
    let mut ws = Workspace::new(model);
    crate::evaluate::check_roll(system, &x0[..nq])?;
    project(model, &mut x0, p, &mut ws)?;
    crate::evaluate::check_branch(system, &x0[..nq])?;

    let roll = system.role("roll")?;
    let r = vec![0.0; info.nr()];
    let times = linspace(0.0, config.t_end, config.outputs.max(2));
    let options = OdeOptions { rtol: config.tolerance.0, atol: config.tolerance.1, ..OdeOptions::default() };
    let reported = std::cell::Cell::new(0);
    let rhs = |t: f64, x: &[f64], dx: &mut [f64]| {
        let done = ((t / config.t_end).clamp(0.0, 1.0) * 1000.0) as u64;
        if done > reported.get() {
            reported.set(done);
            progress.update("simulation", done, 1000);
        }
        projected_state_derivative(model, x, &r, p, &mut ws, dx)
    };
    let mut fall = |_t: f64, x: &[f64]| x[roll].abs() - config.fall_angle;
    let mut solution = integrate(rhs, &x0, &times, &options, Some(&mut fall))?;
    progress.update("simulation", 1000, 1000);
    // A fall ends the time series at the fall itself.
    if let Some(event) = &solution.event {
        if solution.t.last().is_none_or(|&t| event.t > t) {
            solution.t.push(event.t);
            solution.x.push(event.x.clone());
        }
    }

    let mut ws = Workspace::new(model);
    let (mut fh, mut b, mut out) =
        (vec![0.0; info.nh()], vec![0.0; info.nc() * nu], vec![0.0; info.outputs.len()]);
    let mut sim = Simulation {
        t: solution.t.clone(),
        q: Vec::new(),
        u: Vec::new(),
        energy: Vec::new(),
        residual: Vec::new(),
        fell: solution.event.as_ref().map(|e| e.t),
        lateral: Vec::new(),
    };
    for x in &solution.x {
        // Drift of the integrated state itself, before re-solving it.
        model.holonomic(&x[..nq], p, &mut fh);
        model.constraint_matrix(&x[..nq], p, &mut b);
        let velocity = b
            .chunks(nu.max(1))
            .map(|row| row.iter().zip(&x[nq..]).map(|(bi, ui)| bi * ui).sum::<f64>().abs());
        sim.residual.push(fh.iter().map(|f| f.abs()).chain(velocity).fold(0.0, f64::max));
        let mut y = x.clone();
        project(model, &mut y, p, &mut ws)?;
        model.outputs(&y[..nq], &y[nq..], p, &mut out);
        sim.energy.push(model.info().energy(&out));
        sim.q.push(y[..nq].to_vec());
        sim.u.push(y[nq..].to_vec());
    }
    sim.lateral =
        info.roles.reduced_coordinates.iter().map(|&i| info.coordinates[i].name.to_string()).collect();
    Ok(sim)
}
