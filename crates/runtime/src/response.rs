//! Responses of a linear model `x' = A x + B r` with every state as an output: impulse and step
//! responses (exact, through matrix exponentials) and frequency responses `(jw I - A)^-1 B`.

use crate::linearize::LinearSystem;
use crate::RuntimeError;
use nalgebra::{Complex, DMatrix, DVector};

/// The state at each time of a response, `states[step][state]`.
pub type Trajectory = Vec<DVector<f64>>;

fn input_index(system: &LinearSystem, input: &str) -> Result<usize, RuntimeError> {
    system.inputs.iter().position(|i| i == input).ok_or_else(|| RuntimeError::UnknownName {
        kind: "input",
        name: input.to_string(),
        available: system.inputs.clone(),
    })
}

fn check_times(times: &[f64]) -> Result<f64, RuntimeError> {
    let step = match times {
        [t0, t1, ..] => t1 - t0,
        _ => return Err(RuntimeError::InvalidArgument("a response needs at least two output times".into())),
    };
    let even = times.windows(2).all(|w| ((w[1] - w[0]) - step).abs() <= 1e-9 * step.abs().max(1e-300));
    if !(step > 0.0 && step.is_finite() && even && times[0] == 0.0) {
        return Err(RuntimeError::InvalidArgument(
            "response times must start at 0 and be evenly spaced".into(),
        ));
    }
    Ok(step)
}

/// `exp([[A, B], [0, 0]] h) = [[Phi, Gamma], [0, I]]`: the exact one-step propagators of the state and
/// of a constant input over a step `h` (no inverse of `A` needed, so singular `A` is fine).
fn propagators(a: &DMatrix<f64>, b: &DVector<f64>, h: f64) -> (DMatrix<f64>, DVector<f64>) {
    let n = a.nrows();
    let mut m = DMatrix::zeros(n + 1, n + 1);
    m.view_mut((0, 0), (n, n)).copy_from(&(a * h));
    m.view_mut((0, n), (n, 1)).copy_from(&(b * h));
    let e = m.exp();
    (e.view((0, 0), (n, n)).into_owned(), e.view((0, n), (n, 1)).column(0).into_owned())
}

/// The response to a unit impulse of `input` at `t = 0` (`x(t) = exp(A t) b`), at evenly spaced
/// `times` starting at 0.
pub fn impulse_response(
    system: &LinearSystem,
    input: &str,
    times: &[f64],
) -> Result<Trajectory, RuntimeError> {
    let k = input_index(system, input)?;
    let h = check_times(times)?;
    let b = system.b.column(k).into_owned();
    let (phi, _) = propagators(&system.a, &b, h);
    let mut x = b;
    let mut out = Vec::with_capacity(times.len());
    for _ in times {
        out.push(x.clone());
        x = &phi * x;
    }
    Ok(out)
}

/// The response to a unit step of `input` at `t = 0` from rest, at evenly spaced `times` from 0.
pub fn step_response(system: &LinearSystem, input: &str, times: &[f64]) -> Result<Trajectory, RuntimeError> {
    let k = input_index(system, input)?;
    let h = check_times(times)?;
    let b = system.b.column(k).into_owned();
    let (phi, gamma) = propagators(&system.a, &b, h);
    let mut x = DVector::zeros(system.a.nrows());
    let mut out = Vec::with_capacity(times.len());
    for _ in times {
        out.push(x.clone());
        x = &phi * x + &gamma;
    }
    Ok(out)
}

/// The frequency response `(jw I - A)^-1 b` of every state to `input` at each angular frequency
/// `w` [rad/s].
pub fn frequency_response(
    system: &LinearSystem,
    input: &str,
    frequencies: &[f64],
) -> Result<Vec<DVector<Complex<f64>>>, RuntimeError> {
    let k = input_index(system, input)?;
    let n = system.a.nrows();
    let a = system.a.map(|x| Complex::new(x, 0.0));
    let b = system.b.column(k).map(|x| Complex::new(x, 0.0));
    frequencies
        .iter()
        .map(|&w| {
            if !w.is_finite() {
                return Err(RuntimeError::InvalidArgument(format!("frequency {w} is not finite")));
            }
            let m = DMatrix::from_diagonal_element(n, n, Complex::new(0.0, w)) - &a;
            m.lu().solve(&b).ok_or_else(|| {
                RuntimeError::InvalidArgument(format!(
                    "the model has an eigenvalue at j{w}: no frequency response there"
                ))
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped oscillator x'' + 2 z w x' + w^2 x = f as states [x, v].
    fn oscillator(w: f64, z: f64) -> LinearSystem {
        LinearSystem {
            states: vec!["x".into(), "v".into()],
            inputs: vec!["f".into()],
            a: DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, -2.0 * z * w]),
            b: DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        }
    }

    #[test]
    fn impulse_and_step_match_the_damped_oscillator_in_closed_form() {
        let (w, z) = (3.0f64, 0.1f64);
        let wd = w * (1.0 - z * z).sqrt();
        let times: Vec<f64> = (0..201).map(|i| i as f64 * 0.02).collect();
        let imp = impulse_response(&oscillator(w, z), "f", &times).unwrap();
        let stp = step_response(&oscillator(w, z), "f", &times).unwrap();
        for (i, &t) in times.iter().enumerate() {
            let decay = (-z * w * t).exp();
            let x_imp = decay * (wd * t).sin() / wd;
            let x_step = (1.0 - decay * ((wd * t).cos() + z * w / wd * (wd * t).sin())) / (w * w);
            assert!((imp[i][0] - x_imp).abs() < 1e-12, "impulse at {t}: {} vs {x_imp}", imp[i][0]);
            assert!((stp[i][0] - x_step).abs() < 1e-12, "step at {t}: {} vs {x_step}", stp[i][0]);
        }
    }

    #[test]
    fn frequency_response_matches_the_transfer_function() {
        let (w, z) = (3.0, 0.1);
        let h = frequency_response(&oscillator(w, z), "f", &[0.0, 1.0, 3.0, 10.0]).unwrap();
        for (k, &om) in [0.0f64, 1.0, 3.0, 10.0].iter().enumerate() {
            let expected = Complex::new(1.0, 0.0) / Complex::new(w * w - om * om, 2.0 * z * w * om);
            assert!((h[k][0] - expected).norm() < 1e-14, "at {om} rad/s");
        }
    }

    #[test]
    fn bad_arguments_are_errors() {
        let s = oscillator(1.0, 0.1);
        assert!(matches!(impulse_response(&s, "g", &[0.0, 1.0]), Err(RuntimeError::UnknownName { .. })));
        assert!(impulse_response(&s, "f", &[0.0]).is_err());
        assert!(step_response(&s, "f", &[0.0, 1.0, 3.0]).is_err());
        let undamped = oscillator(1.0, 0.0);
        assert!(frequency_response(&undamped, "f", &[1.0]).is_err());
    }
}
