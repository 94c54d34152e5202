//! Linear models of a bicycle about its upright, straight-ahead motion at constant speed.

use crate::error::BicycleError;
use crate::system::System;
use kane_runtime::{
    dependent_speeds, linearize, solve_configuration, LinearSystem, SecondOrderSystem, Workspace,
};

/// The upright operating point at forward speed `v`, with the system's other nominal speeds (for
/// example a spinning flywheel `u9`): returns the solved `(q, u)`.
pub fn upright(system: &System, v: f64) -> Result<(Vec<f64>, Vec<f64>), BicycleError> {
    crate::limits::check_speed(v)?;
    let info = system.info();
    let mut q = vec![0.0; info.nq()];
    for &(i, x) in info.roles.guesses {
        q[i] = x;
    }
    let mut u = vec![0.0; info.nu()];
    let (speed, rate) = system.forward_rate(v)?;
    u[speed] = rate;
    check_nominal(system, speed)?;
    crate::evaluate::assign(system, info.speeds, "speed", &system.nominal, &mut u)?;
    let mut ws = Workspace::new(system.model);
    solve_configuration(system.model, &mut q, &system.p, &mut ws)?;
    dependent_speeds(system.model, &q, &mut u, &system.p, &mut ws)?;
    Ok((q, u))
}

/// Nominal speeds must be the model's nominal rates (a flywheel's): any other speed nonzero is not
/// a steady motion, and the forward speed is given by the speed itself.
fn check_nominal(system: &System, forward: usize) -> Result<(), BicycleError> {
    let info = system.info();
    let rates: Vec<&str> = info.roles.nominal_rates.iter().map(|&i| info.speeds[i].name).collect();
    for (name, _) in &system.nominal {
        if rates.contains(&name.as_str()) {
            continue;
        }
        let why = if info.speed(name) == Some(forward) {
            "it is the forward speed's, which the speed itself sets".to_string()
        } else if info.speed(name).is_some() {
            let allowed = if rates.is_empty() { "none".to_string() } else { rates.join(", ") };
            format!("only the model's nominal rates ({allowed}) may be nonzero in a steady upright motion")
        } else {
            let known = if rates.is_empty() { "none".to_string() } else { rates.join(", ") };
            format!("the model has no such speed (its nominal rates: {known})")
        };
        return Err(BicycleError::BadNominal {
            name: crate::limits::clip(name),
            model: info.name.to_string(),
            why,
        });
    }
    Ok(())
}

/// The full linear model over the independent states at speed `v`.
pub fn linearize_full(system: &System, v: f64) -> Result<LinearSystem, BicycleError> {
    let (q, u) = upright(system, v)?;
    let r = vec![0.0; system.info().nr()];
    let lin = linearize(system.model, &q, &u, &r, &system.p)?;
    check_finite(system, v, &lin)?;
    Ok(lin)
}

/// An error naming the first non-finite entry of the linear model, and the parameter of largest
/// magnitude, the likely culprit (the entries are finite for any physical, moderate parameters).
fn check_finite(system: &System, v: f64, lin: &LinearSystem) -> Result<(), BicycleError> {
    let entry = |m: &kane_runtime::DMatrix<f64>, columns: &[String]| {
        (0..m.nrows())
            .flat_map(|i| (0..m.ncols()).map(move |j| (i, j)))
            .find(|&(i, j)| !m[(i, j)].is_finite())
            .map(|(i, j)| format!("d({}')/d({})", lin.states[i], columns[j]))
    };
    let Some(where_) = entry(&lin.a, &lin.states).or_else(|| entry(&lin.b, &lin.inputs)) else {
        return Ok(());
    };
    let info = system.info();
    let largest = (0..info.np()).max_by(|&i, &j| system.p[i].abs().total_cmp(&system.p[j].abs()));
    let culprit = largest
        .map(|i| format!(" (the largest parameter is {} = {:e})", info.parameters[i].name, system.p[i]))
        .unwrap_or_default();
    Err(BicycleError::NotFiniteResult {
        command: "linearize",
        quantity: format!("the linear model's entry {where_} at {v} m/s{culprit}"),
    })
}

/// The reduced linear model over the states and inputs the model declares (its roles): for the
/// Whipple bicycle roll, steer and their rates with `T4`, `T7` (the contact position, yaw, wheel
/// angles and forward speed decouple at the upright motion and drop out), and each extension's own.
/// The shape is the model's, whatever the parameter values; a dropped state that does feed a kept
/// one is an error (see [`LinearSystem::select`]).
pub fn linearize_reduced(system: &System, v: f64) -> Result<LinearSystem, BicycleError> {
    let (states, inputs) = reduced_variables(system);
    let states: Vec<&str> = states.iter().map(String::as_str).collect();
    let inputs: Vec<&str> = inputs.iter().map(String::as_str).collect();
    Ok(linearize_full(system, v)?.select(&states, &inputs)?)
}

/// The names of the reduced linear model's states (coordinates, then their speeds) and inputs.
pub fn reduced_variables(system: &System) -> (Vec<String>, Vec<String>) {
    let info = system.info();
    let roles = &info.roles;
    let coordinates = roles.reduced_coordinates.iter().map(|&i| info.coordinates[i].name);
    let speeds = roles.reduced_coordinates.iter().map(|&i| info.speeds[i].name);
    let inputs = roles.reduced_inputs.iter().map(|&i| info.inputs[i].name.to_string());
    (coordinates.chain(speeds).map(str::to_string).collect(), inputs.collect())
}

/// The benchmark canonical matrices `M q'' + v C1 q' + (g K0 + v^2 K2) q = H r` of a model whose
/// reduced linear form has two coordinates (roll and steer). The base bicycle's roll and steer
/// torques (the first two reduced inputs) are the coordinates' generalised forces, so their columns
/// of `H` are the identity; an extension's input (the lateral force `Fcl`) has its own column.
#[derive(Clone, Debug, PartialEq)]
pub struct Canonical {
    /// Mass matrix.
    pub m: kane_runtime::DMatrix<f64>,
    /// Velocity-proportional damping-like matrix.
    pub c1: kane_runtime::DMatrix<f64>,
    /// Gravity stiffness.
    pub k0: kane_runtime::DMatrix<f64>,
    /// Velocity-squared stiffness.
    pub k2: kane_runtime::DMatrix<f64>,
    /// The reduced inputs, in the order of the columns of `h`.
    pub inputs: Vec<String>,
    /// Generalised force on each coordinate per unit of each input.
    pub h: kane_runtime::DMatrix<f64>,
}

/// The reduced linear model at `v` and its second-order form with the first input per coordinate.
fn second_order(system: &System, v: f64) -> Result<(LinearSystem, SecondOrderSystem), BicycleError> {
    let lin = linearize_reduced(system, v)?;
    let n = lin.states.len() / 2;
    let states: Vec<&str> = lin.states.iter().map(String::as_str).collect();
    let own: Vec<&str> = lin.inputs.iter().take(n).map(String::as_str).collect();
    let second = lin.select(&states, &own)?.canonical_second_order()?;
    Ok((lin, second))
}

/// Extract `M, C1, K0, K2` from the exact linearisations at `v = 0` and `v = 1` (the Whipple model's
/// linear form is exactly quadratic in `v`, so two speeds determine it), and `H = M B_u` from the
/// input matrix's speed rows.
pub fn canonical(system: &System) -> Result<Canonical, BicycleError> {
    let g = system.parameter("g").ok_or(BicycleError::NoRole { role: "gravity parameter `g`" })?;
    let (lin, at0) = second_order(system, 0.0)?;
    let (_, at1) = second_order(system, 1.0)?;
    let n = at0.m.nrows();
    let h = &at0.m * lin.b.rows(n, n);
    Ok(Canonical { m: at0.m, c1: at1.c, k0: &at0.k / g, k2: at1.k - at0.k, inputs: lin.inputs, h })
}
