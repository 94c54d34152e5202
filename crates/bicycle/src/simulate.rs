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
    /// Inputs held at a value over an interval (the kick plate's push on the rear tyre: `Fyr`);
    /// every other input is zero.
    pub pulses: Vec<Pulse>,
    /// On a model with tyres whose set names them (`benchmark+schwalbe-400kpa`), use the linear
    /// law the model carries instead of each tyre's full law (the Magic Formula).
    pub linear_tyres: bool,
}

/// An input held at `value` from `start` to `end` \[s\].
#[derive(Clone, Debug, PartialEq)]
pub struct Pulse {
    /// The input's name (`Fyr`, `T7`).
    pub input: String,
    /// Its value while on.
    pub value: f64,
    /// When it starts \[s\].
    pub start: f64,
    /// When it ends \[s\].
    pub end: f64,
}

impl Pulse {
    /// A pulse from its text, `INPUT=VALUE:START:END` (`Fyr=50:0.5:0.6`).
    pub fn parse(text: &str) -> Result<Pulse, BicycleError> {
        let bad =
            |why: &str| BicycleError::BadPulse { text: crate::limits::clip(text), why: why.to_string() };
        let (input, rest) = text.split_once('=').ok_or_else(|| bad("write it as INPUT=VALUE:START:END"))?;
        let numbers: Vec<f64> = rest
            .split(':')
            .map(|x| x.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect::<Option<_>>()
            .ok_or_else(|| bad("the value, start and end must be finite numbers"))?;
        let [value, start, end] = numbers[..] else { return Err(bad("write it as INPUT=VALUE:START:END")) };
        if !(start >= 0.0 && end > start) {
            return Err(bad("it must start at 0 s or later and end after it starts"));
        }
        Ok(Pulse { input: input.trim().to_string(), value, start, end })
    }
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
            pulses: Vec::new(),
            linear_tyres: false,
        }
    }
}

/// The inputs of a simulation at each time and state: its pulses, and where the set mounts tyres
/// with full laws (and the linear law is not asked for), each law's force and moment less the
/// linear law's the model carries, given to the contact's inputs (`components::tyre_wheels`).
struct Inputs<'a> {
    system: &'a System,
    pulses: Vec<(usize, &'a Pulse)>,
    tyres: Vec<crate::components::Wheel<'a>>,
}

impl<'a> Inputs<'a> {
    fn new(system: &'a System, config: &'a SimulationConfig) -> Result<Inputs<'a>, BicycleError> {
        let info = system.info();
        let mut pulses = Vec::new();
        for pulse in &config.pulses {
            let i = info.inputs.iter().position(|v| v.name == pulse.input).ok_or_else(|| {
                BicycleError::UnknownVariable {
                    model: info.name.to_string(),
                    kind: "input",
                    name: crate::limits::clip(&pulse.input),
                    known: info.inputs.iter().map(|v| v.name).collect::<Vec<_>>().join(", "),
                }
            })?;
            pulses.push((i, pulse));
        }
        let tyres =
            if config.linear_tyres { Vec::new() } else { crate::components::tyre_wheels(info, system.set()) };
        Ok(Inputs { system, pulses, tyres })
    }

    /// The inputs `r` at time `t` and state `x` (`out` is scratch for the outputs).
    fn at(&self, t: f64, x: &[f64], r: &mut [f64], out: &mut [f64]) {
        r.fill(0.0);
        for (i, pulse) in &self.pulses {
            if t >= pulse.start && t < pulse.end {
                r[*i] += pulse.value;
            }
        }
        if self.tyres.is_empty() {
            return;
        }
        let nq = self.system.info().nq();
        self.system.model().outputs(&x[..nq], &x[nq..], self.system.p(), out);
        for tyre in &self.tyres {
            let [camber, load, force, moment] = tyre.outputs.map(|k| out[k]);
            // The relaxed slip is the tangent of the slip angle in steady running.
            let full = tyre.law.forces(x[tyre.slip].atan(), camber, load);
            r[tyre.inputs[0]] += full.fy - force;
            r[tyre.inputs[1]] += full.mz - moment;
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
    let inputs = Inputs::new(system, config)?;
    let mut r = vec![0.0; info.nr()];
    let mut out = vec![0.0; info.outputs.len()];
    let times = linspace(0.0, config.t_end, config.outputs.max(2));
    let options = OdeOptions { rtol: config.tolerance.0, atol: config.tolerance.1, ..OdeOptions::default() };
    let reported = std::cell::Cell::new(0);
    let rhs = |t: f64, x: &[f64], dx: &mut [f64]| {
        let done = ((t / config.t_end).clamp(0.0, 1.0) * 1000.0) as u64;
        if done > reported.get() {
            reported.set(done);
            progress.update("simulation", done, 1000);
        }
        inputs.at(t, x, &mut r, &mut out);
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
