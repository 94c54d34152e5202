//! `eig`: eigenvalues against speed, modes named and tracked (a [`SweepReport`] of the speed).

use super::sweep::{EigenvalueStd, MonteCarloEigenvalues};
use super::{SweepReport, VectorRequest};
use crate::error::BicycleError;
use crate::modes::{self, Sweep};
use crate::progress::Progress;
use crate::sensitivity;
use crate::system::System;
use kane_runtime::Complex;

/// `eig`: eigenvalues against speed, modes named and tracked; with their first-order deviations
/// where the parameters carry uncertainties, and over `samples` of them.
pub fn eig(
    system: &System,
    speeds: &[f64],
    vectors: &VectorRequest,
    samples: Option<sensitivity::Samples>,
    progress: &dyn Progress,
) -> Result<SweepReport, BicycleError> {
    let choice = vectors.choice(system, speeds.first().copied().unwrap_or(0.0))?;
    let sweep = modes::speed_sweep_with(system, speeds, choice, progress)?;
    let title = format!("{} eigenvalues ({})", system.info().name, system.set().name);
    let std = eigenvalue_std(system, &sweep)?;
    let monte_carlo = samples.map(|s| eigenvalue_monte_carlo(system, &sweep, s)).transpose()?;
    let knife_edge = knife_edge_sweep(system, speeds, progress)?;
    Ok(SweepReport { std, monte_carlo, knife_edge, ..SweepReport::new("eig", system, sweep, "m/s", title) })
}

/// For a model with tyres that slip, the eigenvalues of its knife-edge model at the same speeds
/// with the same parameters (what the tyres change); `None` for any other model.
fn knife_edge_sweep(
    system: &System,
    speeds: &[f64],
    progress: &dyn Progress,
) -> Result<Option<(String, Sweep)>, BicycleError> {
    let Some(knife_edge) = system.on_knife_edges()? else { return Ok(None) };
    let sweep = modes::speed_sweep_with(&knife_edge, speeds, modes::Vectors::None, progress)?;
    Ok(Some((knife_edge.info().name.to_string(), sweep)))
}

/// The eigenvalues at each speed over `samples` of the parameters, each sample's put in the
/// nominal modes' order (the assignment nearest them).
fn eigenvalue_monte_carlo(
    system: &System,
    sweep: &Sweep,
    samples: sensitivity::Samples,
) -> Result<MonteCarloEigenvalues, BicycleError> {
    sensitivity::require_uncertainties(system)?;
    let run = sensitivity::monte_carlo(system, samples, |s| {
        let mut out = Vec::new();
        for (&v, nominal) in sweep.values.iter().zip(&sweep.eigenvalues) {
            let tracked = kane_runtime::track_modes(&[nominal.clone(), modes::eigenvalues_at(s, v)?])?;
            out.extend(tracked[1].iter().flat_map(|z| [Some(z.re), Some(z.im)]));
        }
        Ok(out)
    })?;
    let n = sweep.eigenvalues.first().map_or(0, Vec::len);
    let pick = |f: fn(&sensitivity::Statistic) -> f64| -> Vec<Vec<[f64; 2]>> {
        run.statistics
            .chunks(2 * n.max(1))
            .map(|step| step.chunks(2).map(|z| [f(&z[0]), f(&z[1])]).collect())
            .collect()
    };
    Ok(MonteCarloEigenvalues {
        samples: samples.count,
        seed: samples.seed,
        failed: run.failed,
        mean: pick(|s| s.mean),
        std: pick(|s| s.std),
    })
}

/// Each tracked eigenvalue's first-order `[re, im]` deviations at each speed, where the parameters
/// carry uncertainties: the derivatives of the eigenvalue nearest it at that speed.
fn eigenvalue_std(system: &System, sweep: &Sweep) -> Result<Option<EigenvalueStd>, BicycleError> {
    let uncertain = sensitivity::uncertainties(system);
    if uncertain.iter().all(Option::is_none) {
        return Ok(None);
    }
    let mut out = Vec::with_capacity(sweep.values.len());
    for (&v, step) in sweep.values.iter().zip(&sweep.eigenvalues) {
        let d = sensitivity::eigenvalue_derivatives(&sensitivity::linear_derivatives(system, v)?)?;
        let row = step.iter().map(|z| {
            let nearest = (0..d.values.len())
                .min_by(|&i, &j| (d.values[i] - z).norm().total_cmp(&(d.values[j] - z).norm()))?;
            let gradient = d.d_dp[nearest].as_ref()?;
            let part = |f: fn(&Complex<f64>) -> f64| {
                let g: Vec<f64> = gradient.iter().map(f).collect();
                sensitivity::propagate(&uncertain, 0.0, &g).std_dev()
            };
            Some([part(|c| c.re), part(|c| c.im)])
        });
        out.push(row.collect());
    }
    Ok(Some(out))
}
