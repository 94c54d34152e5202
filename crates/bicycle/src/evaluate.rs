//! State evaluation: from the independent coordinates and speeds to every coordinate, speed and `u'`.

use crate::error::BicycleError;
use crate::system::System;
use kane_runtime::{accelerations, dependent_speeds, solve_configuration, Var, Workspace};

/// A fully solved state and its accelerations, every variable by name in model order.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Every coordinate (dependent ones solved).
    pub q: Vec<(String, f64)>,
    /// Every speed (dependent ones solved).
    pub u: Vec<(String, f64)>,
    /// Every acceleration `u'`.
    pub udot: Vec<(String, f64)>,
    /// Largest holonomic residual after the solve.
    pub residual: f64,
}

/// Parse `a=1,b=-2.5` into pairs; errors name the offending text.
pub fn parse_assignments(input: &str) -> Result<Vec<(String, f64)>, BicycleError> {
    let bad = |reason: &str| BicycleError::BadAssignment {
        input: crate::limits::clip(input),
        reason: reason.to_string(),
    };
    if input.trim().is_empty() {
        return Ok(Vec::new());
    }
    input
        .split(',')
        .map(|item| {
            let clip = crate::limits::clip;
            let (name, value) =
                item.split_once('=').ok_or_else(|| bad(&format!("`{}` has no `=`", clip(item))))?;
            let name = name.trim();
            if name.is_empty() {
                return Err(bad(&format!("`{}` has no name", clip(item))));
            }
            let value: f64 = value
                .trim()
                .parse()
                .map_err(|_| bad(&format!("`{}` is not a number", clip(value.trim()))))?;
            if !value.is_finite() {
                return Err(bad(&format!("the value of `{}` is not finite", clip(name))));
            }
            Ok((name.to_string(), value))
        })
        .collect()
}

/// Put each named value into `target` at its variable's index; unknown names are an error.
pub(crate) fn assign(
    system: &System,
    vars: &[Var],
    kind: &'static str,
    values: &[(String, f64)],
    target: &mut [f64],
) -> Result<(), BicycleError> {
    for (name, value) in values {
        let i = vars.iter().position(|v| v.name == name).ok_or_else(|| BicycleError::UnknownVariable {
            model: system.info().name.to_string(),
            kind,
            name: crate::limits::clip(name),
            known: vars.iter().map(|v| v.name).collect::<Vec<_>>().join(", "),
        })?;
        target[i] = *value;
    }
    Ok(())
}

fn named(vars: &[Var], values: &[f64]) -> Vec<(String, f64)> {
    vars.iter().zip(values).map(|(v, &x)| (v.name.to_string(), x)).collect()
}

/// Evaluate the state derivative: `q` and `u` give the independent (and any ignorable) coordinates
/// and speeds; values given for dependent ones are only starting guesses, unspecified ones start from the
/// model's guesses (zero unless it declares one).
pub fn evaluate(
    system: &System,
    q: &[(String, f64)],
    u: &[(String, f64)],
    r: &[(String, f64)],
) -> Result<Evaluation, BicycleError> {
    let info = system.info();
    let (mut qv, mut uv, mut rv) = (vec![0.0; info.nq()], vec![0.0; info.nu()], vec![0.0; info.nr()]);
    for &(i, x) in info.roles.guesses {
        qv[i] = x;
    }
    assign(system, info.coordinates, "coordinate", q, &mut qv)?;
    assign(system, info.speeds, "speed", u, &mut uv)?;
    assign(system, info.inputs, "input", r, &mut rv)?;
    let mut ws = Workspace::new(system.model());
    check_roll(system, &qv)?;
    let report = solve_configuration(system.model(), &mut qv, system.p(), &mut ws)?;
    check_branch(system, &qv)?;
    dependent_speeds(system.model(), &qv, &mut uv, system.p(), &mut ws)?;
    let (a, _) = accelerations(system.model(), &qv, &uv, &rv, system.p(), &mut ws)?;
    Ok(Evaluation {
        q: named(info.coordinates, &qv),
        u: named(info.speeds, &uv),
        udot: named(info.speeds, a),
        residual: report.residual,
    })
}

/// An error unless the roll angle of `q` is strictly between -pi/2 and pi/2, where the wheels'
/// contact points are their lowest points (checked before solving, where the solve would divide by
/// `cos q4`).
pub(crate) fn check_roll(system: &System, q: &[f64]) -> Result<(), BicycleError> {
    let info = system.info();
    let Some(roll) = info.roles.coordinate("roll") else { return Ok(()) };
    if q[roll].is_nan() || q[roll].abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(BicycleError::Branch {
            name: info.coordinates[roll].name.to_string(),
            value: q[roll],
            why: "a roll angle must be strictly between -pi/2 and pi/2 (beyond it the wheel touches the \
                  ground with its top, and the contact model no longer holds)"
                .into(),
        });
    }
    Ok(())
}

/// An error unless the configuration `q` (holonomic constraints solved) is one the model describes:
/// a roll angle within (-pi/2, pi/2), where the wheel's contact point is its lowest point, and the
/// pitch on the upright bicycle's branch, not the constraint's other root, a bicycle flipped over
/// its front wheel (a pitch a quarter turn or more from the nominal one).
pub(crate) fn check_branch(system: &System, q: &[f64]) -> Result<(), BicycleError> {
    check_roll(system, q)?;
    let info = system.info();
    let name = |i: usize| info.coordinates[i].name.to_string();
    if let Some(pitch) = info.roles.coordinate("pitch") {
        let mut nominal = vec![0.0; info.nq()];
        for &(i, x) in info.roles.guesses {
            nominal[i] = x;
        }
        solve_configuration(system.model(), &mut nominal, system.p(), &mut Workspace::new(system.model()))?;
        let turn = std::f64::consts::TAU;
        let off = (q[pitch] - nominal[pitch]).rem_euclid(turn);
        let off = off.min(turn - off);
        if off >= std::f64::consts::FRAC_PI_2 {
            return Err(BicycleError::Branch {
                name: name(pitch),
                value: q[pitch],
                why: format!(
                    "the constraints were solved on the branch of a bicycle flipped over, {off:.3} rad from \
                     the nominal pitch {:.6} rad (start from a guess nearer it)",
                    nominal[pitch]
                ),
            });
        }
    }
    Ok(())
}
