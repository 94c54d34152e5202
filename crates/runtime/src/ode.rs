//! Adaptive Dormand-Prince 5(4) integration with output at requested times and a stop event.
//!
//! The embedded pair of Dormand and Prince (1980) advances with the fifth-order solution and controls
//! the step with the difference to the fourth-order one, in the weighted RMS norm of Hairer, Norsett
//! and Wanner (`atol + rtol * |x|` per component). The last stage is the first of the next step (FSAL),
//! so an accepted step costs six evaluations. Steps are shortened to land exactly on each output time,
//! so outputs carry the full fifth-order accuracy without interpolation. An event function `g(t, x)`
//! stops the integration where it changes sign; the crossing is located by the Illinois variant of
//! regula falsi, each trial point being a fresh Dormand-Prince step from the start of the step.

use crate::error::first_non_finite;
use crate::RuntimeError;

/// Nodes `c_i` of the Dormand-Prince tableau.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
/// Coupling coefficients `a_ij` (row `i`, columns `0..i`); the last row is the fifth-order solution.
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// Fifth- minus fourth-order weights: the local error estimate is `h * sum_i E_i k_i`.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
/// Safety factor and bounds of the step-size change per step.
const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 5.0;
/// Iterations of the event location before taking the bracket as is.
const MAX_EVENT_ITERATIONS: usize = 100;

/// Settings of the integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OdeOptions {
    /// Relative error tolerance per step.
    pub rtol: f64,
    /// Absolute error tolerance per step.
    pub atol: f64,
    /// First step size; chosen automatically when `None`.
    pub initial_step: Option<f64>,
    /// Largest step size.
    pub max_step: f64,
    /// Accepted plus rejected steps before giving up.
    pub max_steps: usize,
}

impl Default for OdeOptions {
    fn default() -> Self {
        OdeOptions {
            rtol: 1e-8,
            atol: 1e-10,
            initial_step: None,
            max_step: f64::INFINITY,
            max_steps: 1_000_000,
        }
    }
}

/// Where an event function crossed zero.
#[derive(Clone, Debug, PartialEq)]
pub struct OdeEvent {
    /// Time of the crossing (the first point found on or past it).
    pub t: f64,
    /// State at `t`.
    pub x: Vec<f64>,
}

/// Work done by the integrator.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OdeStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Evaluations of the derivative.
    pub evaluations: usize,
}

/// The result of [`integrate`].
#[derive(Clone, Debug, PartialEq)]
pub struct OdeSolution {
    /// Output times reached (a prefix of the requested ones if an event stopped the integration).
    pub t: Vec<f64>,
    /// State at each output time.
    pub x: Vec<Vec<f64>>,
    /// The event that stopped the integration, if any.
    pub event: Option<OdeEvent>,
    /// Work done.
    pub stats: OdeStats,
}

/// An event function `g(t, x)`: integration stops where it changes sign.
pub type EventFn<'a> = &'a mut dyn FnMut(f64, &[f64]) -> f64;

/// Integrates `x' = f(t, x)` from `x0` at `times[0]` and returns the state at every time in `times`
/// (strictly increasing), stopping early where `event` changes sign.
///
/// `f(t, x, dxdt)` writes the derivative; an error it returns stops the integration and is passed on.
/// A derivative that is not finite makes the step fail and be retried shorter.
pub fn integrate<F>(
    mut f: F,
    x0: &[f64],
    times: &[f64],
    options: &OdeOptions,
    mut event: Option<EventFn<'_>>,
) -> Result<OdeSolution, RuntimeError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), RuntimeError>,
{
    check_arguments(x0, times, options)?;
    let n = x0.len();
    let mut stepper = Stepper::new(n, options);
    let mut t = times[0];
    let t_end = times[times.len() - 1];
    let mut x = x0.to_vec();
    let mut x_new = vec![0.0; n];
    let mut solution =
        OdeSolution { t: vec![t], x: vec![x.clone()], event: None, stats: OdeStats::default() };
    if times.len() == 1 {
        return Ok(solution);
    }
    stepper.evaluate(&mut f, t, &x, 0)?;
    let mut g_prev = event.as_mut().map(|g| g(t, &x));
    let mut h = match options.initial_step {
        Some(h) => h,
        None => stepper.initial_step(&mut f, t, &x)?,
    }
    .min(options.max_step)
    .min(t_end - t);
    let mut steps = 0;

    for &t_out in &times[1..] {
        while t < t_out {
            if steps >= options.max_steps {
                return Err(RuntimeError::TooManySteps { steps, t, t_end });
            }
            steps += 1;
            // Land on the output time, stretching a step slightly rather than leaving a sliver.
            let to_output = t_out - t;
            let landing = h >= to_output * (1.0 - 1e-3);
            let h_try = if landing { to_output } else { h };
            let err = stepper.step(&mut f, t, h_try, &x, &mut x_new)?;
            if err.is_nan() || err > 1.0 {
                solution.stats.rejected += 1;
                let factor =
                    if err.is_finite() { (SAFETY * err.powf(-0.2)).max(MIN_FACTOR) } else { MIN_FACTOR };
                h = h_try * factor.min(1.0);
                if h <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
                    return Err(RuntimeError::StepSizeTooSmall { t, h });
                }
                continue;
            }
            solution.stats.accepted += 1;
            let t_new = if landing { t_out } else { t + h_try };
            if let (Some(g), Some(g0)) = (event.as_mut(), g_prev) {
                let g1 = g(t_new, &x_new);
                if g0 != 0.0 && (g1 == 0.0 || g1.signum() != g0.signum()) {
                    let located = stepper.locate(&mut f, &mut **g, t, h_try, &x, g0, g1)?;
                    solution.event = Some(located);
                    solution.stats.evaluations = stepper.evaluations;
                    return Ok(solution);
                }
                g_prev = Some(g1);
            }
            let grow =
                if err > 0.0 { (SAFETY * err.powf(-0.2)).clamp(MIN_FACTOR, MAX_FACTOR) } else { MAX_FACTOR };
            let proposal = (h_try * grow).min(options.max_step);
            // A step shortened to land on an output says nothing against the longer step proposed before.
            h = if landing && h > h_try { proposal.max(h.min(options.max_step)) } else { proposal };
            t = t_new;
            std::mem::swap(&mut x, &mut x_new);
            stepper.k.swap(0, 6);
        }
        solution.t.push(t_out);
        solution.x.push(x.clone());
    }
    solution.stats.evaluations = stepper.evaluations;
    Ok(solution)
}

/// Stage buffers of one Dormand-Prince step; `k[0]` holds `f(t, x)` at the start of the step.
struct Stepper {
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    trial: Vec<f64>,
    rtol: f64,
    atol: f64,
    evaluations: usize,
}

impl Stepper {
    fn new(n: usize, options: &OdeOptions) -> Self {
        Stepper {
            k: std::array::from_fn(|_| vec![0.0; n]),
            stage: vec![0.0; n],
            trial: vec![0.0; n],
            rtol: options.rtol,
            atol: options.atol,
            evaluations: 0,
        }
    }

    /// `k[i] = f(t, x)`.
    fn evaluate<F>(&mut self, f: &mut F, t: f64, x: &[f64], i: usize) -> Result<(), RuntimeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), RuntimeError>,
    {
        self.evaluations += 1;
        f(t, x, &mut self.k[i])
    }

    /// One step of size `h` from `(t, x)` into `x_new` (and `k[6] = f(t + h, x_new)`); returns the
    /// weighted RMS error estimate (infinite if a stage is not finite).
    fn step<F>(
        &mut self,
        f: &mut F,
        t: f64,
        h: f64,
        x: &[f64],
        x_new: &mut [f64],
    ) -> Result<f64, RuntimeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), RuntimeError>,
    {
        for i in 1..7 {
            let mut stage = std::mem::take(&mut self.stage);
            for (m, s) in stage.iter_mut().enumerate() {
                let sum: f64 = A[i][..i].iter().zip(&self.k).map(|(a, k)| a * k[m]).sum();
                *s = x[m] + h * sum;
            }
            if i == 6 {
                x_new.copy_from_slice(&stage);
            }
            let result = self.evaluate(f, t + C[i] * h, &stage, i);
            self.stage = stage;
            result?;
            if first_non_finite(&self.k[i]).is_some() {
                return Ok(f64::INFINITY);
            }
        }
        let mut sum = 0.0;
        for (m, (xm, ym)) in x.iter().zip(x_new.iter()).enumerate() {
            let e: f64 = h * (0..7).map(|j| E[j] * self.k[j][m]).sum::<f64>();
            let sc = self.atol + self.rtol * xm.abs().max(ym.abs());
            sum += (e / sc).powi(2);
        }
        let n = x.len().max(1) as f64;
        Ok((sum / n).sqrt())
    }

    /// Starting step size from the size of `x`, `f` and an estimate of `f'` (Hairer, Norsett, Wanner).
    fn initial_step<F>(&mut self, f: &mut F, t: f64, x: &[f64]) -> Result<f64, RuntimeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), RuntimeError>,
    {
        let n = x.len().max(1) as f64;
        let (atol, rtol) = (self.atol, self.rtol);
        let sc = |xm: f64| atol + rtol * xm.abs();
        let rms = |v: &mut dyn Iterator<Item = f64>| (v.map(|e| e * e).sum::<f64>() / n).sqrt();
        let d0 = rms(&mut x.iter().map(|&xm| xm / sc(xm)));
        let d1 = rms(&mut x.iter().zip(&self.k[0]).map(|(&xm, &fm)| fm / sc(xm)));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        for (m, s) in self.trial.iter_mut().enumerate() {
            *s = x[m] + h0 * self.k[0][m];
        }
        let trial = std::mem::take(&mut self.trial);
        let result = self.evaluate(f, t + h0, &trial, 1);
        self.trial = trial;
        result?;
        let d2 = rms(&mut x
            .iter()
            .zip(self.k[1].iter().zip(&self.k[0]))
            .map(|(&xm, (&f1, &f0))| (f1 - f0) / sc(xm)))
            / h0;
        let d = d1.max(d2);
        let h1 = if d.is_finite() && d > 1e-15 { (0.01 / d).powf(0.2) } else { (h0 * 1e-3).max(1e-6) };
        Ok((100.0 * h0).min(h1))
    }

    /// Locates the sign change of `g` within the accepted step `(t, x) -> t + h`, with `g0`, `g1` at its
    /// ends, by the Illinois method on the step fraction.
    #[allow(clippy::too_many_arguments)]
    fn locate<F>(
        &mut self,
        f: &mut F,
        g: &mut dyn FnMut(f64, &[f64]) -> f64,
        t: f64,
        h: f64,
        x: &[f64],
        g0: f64,
        g1: f64,
    ) -> Result<OdeEvent, RuntimeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), RuntimeError>,
    {
        let (mut lo, mut g_lo, mut hi, mut g_hi) = (0.0, g0, 1.0, g1);
        let mut side = 0;
        let mut x_mid = vec![0.0; x.len()];
        let tol = 4.0 * f64::EPSILON * (t.abs() + h.abs()) / h.abs();
        for _ in 0..MAX_EVENT_ITERATIONS {
            if g_hi == 0.0 || hi - lo <= tol {
                break;
            }
            let mut theta = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
            if !(theta > lo && theta < hi) {
                theta = 0.5 * (lo + hi);
            }
            self.step(f, t, theta * h, x, &mut x_mid)?;
            let g_mid = g(t + theta * h, &x_mid);
            if g_mid == 0.0 || g_mid.signum() == g_hi.signum() {
                hi = theta;
                g_hi = g_mid;
                if side == -1 {
                    g_lo *= 0.5;
                }
                side = -1;
            } else {
                lo = theta;
                g_lo = g_mid;
                if side == 1 {
                    g_hi *= 0.5;
                }
                side = 1;
            }
        }
        self.step(f, t, hi * h, x, &mut x_mid)?;
        Ok(OdeEvent { t: t + hi * h, x: x_mid })
    }
}

/// Rejects inputs the integrator cannot work with, naming the offending one.
fn check_arguments(x0: &[f64], times: &[f64], options: &OdeOptions) -> Result<(), RuntimeError> {
    let bad = |reason: String| Err(RuntimeError::InvalidArgument(reason));
    if times.is_empty() {
        return bad("no output times given".into());
    }
    if let Some(i) = first_non_finite(times) {
        return bad(format!("output time {i} is not finite"));
    }
    if let Some(i) = times.windows(2).position(|w| w[1] <= w[0]) {
        return bad(format!(
            "output times must increase, but times[{}] = {} follows {}",
            i + 1,
            times[i + 1],
            times[i]
        ));
    }
    if let Some(i) = first_non_finite(x0) {
        return bad(format!("initial state component {i} is not finite"));
    }
    if !(options.rtol > 0.0 || options.atol > 0.0) || options.rtol < 0.0 || options.atol < 0.0 {
        return bad(format!(
            "tolerances rtol = {}, atol = {} must be non-negative, one positive",
            options.rtol, options.atol
        ));
    }
    if options.max_step.is_nan() || options.max_step <= 0.0 {
        return bad(format!("max_step = {} must be positive", options.max_step));
    }
    if let Some(h) = options.initial_step {
        if !(h > 0.0 && h.is_finite()) {
            return bad(format!("initial_step = {h} must be positive and finite"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tight() -> OdeOptions {
        OdeOptions { rtol: 1e-10, atol: 1e-12, ..OdeOptions::default() }
    }

    fn check<F>(f: F, x0: &[f64], times: &[f64], exact: impl Fn(f64) -> Vec<f64>, tolerance: f64)
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), RuntimeError>,
    {
        let solution = integrate(f, x0, times, &tight(), None).unwrap();
        assert_eq!(solution.t, times);
        for (t, x) in solution.t.iter().zip(&solution.x) {
            for (xi, ei) in x.iter().zip(exact(*t)) {
                assert!((xi - ei).abs() <= tolerance * (1.0 + ei.abs()), "t = {t}: {x:?} vs {:?}", exact(*t));
            }
        }
    }

    #[test]
    fn exponential_decay() {
        let times: Vec<f64> = (0..=20).map(|i| i as f64 * 0.5).collect();
        let f = |_t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = -1.3 * x[0];
            Ok(())
        };
        check(f, &[2.0], &times, |t| vec![2.0 * (-1.3 * t).exp()], 1e-9);
    }

    #[test]
    fn harmonic_oscillator() {
        let w = 3.0;
        let times: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
        let f = |_t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = -w * w * x[0];
            Ok(())
        };
        check(f, &[1.0, 0.0], &times, |t| vec![(w * t).cos(), -w * (w * t).sin()], 1e-8);
    }

    #[test]
    fn time_dependent_right_hand_side() {
        // x' = cos t, x(0) = 0: x = sin t, integrated over a single long output interval.
        let f = |t: f64, _x: &[f64], dx: &mut [f64]| {
            dx[0] = t.cos();
            Ok(())
        };
        check(f, &[0.0], &[0.0, 10.0], |t| vec![t.sin()], 1e-9);
    }

    #[test]
    fn event_stops_at_the_crossing() {
        // Free fall from 10 m: height reaches 2 m at t = sqrt(2 * 8 / g).
        let g = 9.81;
        let times: Vec<f64> = (0..=30).map(|i| i as f64 * 0.1).collect();
        let f = |_t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = -g;
            Ok(())
        };
        let mut below = |_t: f64, x: &[f64]| x[0] - 2.0;
        let solution = integrate(f, &[10.0, 0.0], &times, &tight(), Some(&mut below)).unwrap();
        let event = solution.event.unwrap();
        let t_hit = (16.0 / g).sqrt();
        assert!((event.t - t_hit).abs() < 1e-12, "{} vs {t_hit}", event.t);
        assert!((event.x[0] - 2.0).abs() < 1e-11);
        assert!(solution.t.last().unwrap() < &t_hit);
        assert_eq!(solution.t.len(), 13);
    }

    #[test]
    fn errors_are_reported_not_panicked() {
        let f = |_t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[0];
            Ok(())
        };
        let err = integrate(f, &[1.0], &[0.0, 1.0, 0.5], &tight(), None).unwrap_err();
        assert!(err.to_string().contains("output times must increase"), "{err}");
        let err = integrate(f, &[f64::NAN], &[0.0, 1.0], &tight(), None).unwrap_err();
        assert!(err.to_string().contains("initial state component 0"), "{err}");
        // x' = x^2 from x = 1 blows up at t = 1.
        let blow_up = |_t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[0] * x[0];
            Ok(())
        };
        let err = integrate(blow_up, &[1.0], &[0.0, 2.0], &tight(), None).unwrap_err();
        assert!(matches!(err, RuntimeError::StepSizeTooSmall { t, .. } if (t - 1.0).abs() < 1e-3), "{err}");
        let failing = |t: f64, _x: &[f64], _dx: &mut [f64]| {
            if t > 0.5 {
                Err(RuntimeError::InvalidArgument("boom".into()))
            } else {
                Ok(())
            }
        };
        let err = integrate(failing, &[1.0], &[0.0, 1.0], &tight(), None).unwrap_err();
        assert_eq!(err, RuntimeError::InvalidArgument("boom".into()));
        let short = OdeOptions { max_steps: 3, ..tight() };
        let err = integrate(f, &[1.0], &[0.0, 10.0], &short, None).unwrap_err();
        assert!(matches!(err, RuntimeError::TooManySteps { steps: 3, .. }), "{err}");
    }

    #[test]
    fn coefficients_are_consistent() {
        for i in 1..7 {
            let row: f64 = A[i].iter().sum();
            assert!((row - C[i]).abs() < 1e-15, "row {i}");
        }
        assert!(E.iter().sum::<f64>().abs() < 1e-16);
    }
}
