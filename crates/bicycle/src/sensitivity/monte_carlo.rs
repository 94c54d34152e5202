//! Monte Carlo over the parameters' uncertainties: the independent errors behind them drawn as
//! standard normal deviates and carried to the parameters by their first-order terms (so the
//! correlations a measured bicycle's parameters share are kept), the model then evaluated exactly
//! at each sample. What it tests is the first-order propagation through the model, which is where
//! the nonlinearity lies (the eigenvalues and critical speeds in the parameters).

use super::uncertainties;
use crate::error::BicycleError;
use crate::random::Stream;
use crate::system::System;
use rayon::prelude::*;

/// How many samples, from which seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Samples {
    /// The number of samples.
    pub count: usize,
    /// The seed: the same seed gives the same samples on any number of cores.
    pub seed: u64,
}

/// One uncertain model parameter: its name, nominal value and loading on each error
/// (`(error, coefficient)`).
type Loaded = (String, f64, Vec<(usize, f64)>);

/// The parameters of a system as linear functions of independent standard normal errors.
#[derive(Clone, Debug)]
pub struct Sampler {
    /// The model parameters that carry an uncertainty.
    parameters: Vec<Loaded>,
    /// The number of independent errors.
    errors: usize,
}

impl Sampler {
    /// The sampler of `system`'s uncertain parameters (none: every sample is the nominal set).
    pub fn new(system: &System) -> Sampler {
        let info = system.info();
        let all = uncertainties(system);
        let mut ids: Vec<u64> = all.iter().flatten().flat_map(|u| u.terms().iter().map(|t| t.0)).collect();
        ids.sort_unstable();
        ids.dedup();
        let parameters = all
            .iter()
            .enumerate()
            .filter_map(|(k, u)| {
                let u = u.as_ref().filter(|u| !u.is_exact())?;
                let loadings = u
                    .terms()
                    .iter()
                    .map(|&(id, s)| (ids.binary_search(&id).expect("collected"), s))
                    .collect();
                Some((info.parameters[k].name.to_string(), u.value(), loadings))
            })
            .collect();
        Sampler { parameters, errors: ids.len() }
    }

    /// Whether any parameter is uncertain.
    pub fn is_empty(&self) -> bool {
        self.parameters.is_empty()
    }

    /// The parameter values of sample `index` under `seed`.
    pub fn draw(&self, seed: u64, index: u64) -> Vec<(String, f64)> {
        self.draw_from(&mut Stream::new(seed, index))
    }

    /// The names of the parameters it draws, in the order of each draw.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.parameters.iter().map(|p| p.0.as_str())
    }

    /// The parameter values of one sample, its errors the next deviates of `stream`.
    pub fn draw_from(&self, stream: &mut Stream) -> Vec<(String, f64)> {
        let z: Vec<f64> = (0..self.errors).map(|_| stream.normal()).collect();
        self.parameters
            .iter()
            .map(|(name, nominal, loadings)| {
                (name.clone(), nominal + loadings.iter().map(|&(e, s)| s * z[e]).sum::<f64>())
            })
            .collect()
    }
}

/// The sample mean and standard deviation of one quantity, over the samples that gave it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Statistic {
    /// The mean.
    pub mean: f64,
    /// The sample standard deviation (`n - 1`).
    pub std: f64,
    /// How many samples gave the quantity.
    pub count: usize,
}

/// The statistics of each quantity over the samples.
#[derive(Clone, Debug, PartialEq)]
pub struct MonteCarlo {
    /// The samples drawn.
    pub samples: Samples,
    /// Per quantity, in the order `f` returns them.
    pub statistics: Vec<Statistic>,
    /// Samples whose parameters the model refused or whose evaluation failed.
    pub failed: usize,
}

/// `f` (a fixed number of quantities, each possibly absent, as a critical speed that does not
/// exist) over `samples` of `system`'s uncertain parameters, on all cores, the statistics
/// accumulated in sample order (the same bits whatever the number of cores).
pub fn monte_carlo(
    system: &System,
    samples: Samples,
    f: impl Fn(&System) -> Result<Vec<Option<f64>>, BicycleError> + Sync,
) -> Result<MonteCarlo, BicycleError> {
    crate::checks::check_samples(samples.count)?;
    let sampler = Sampler::new(system);
    let results: Vec<Option<Vec<Option<f64>>>> = (0..samples.count as u64)
        .into_par_iter()
        .map(|i| system.with_parameters(&sampler.draw(samples.seed, i)).ok().and_then(|s| f(&s).ok()))
        .collect();
    let width = results.iter().flatten().map(Vec::len).max().unwrap_or(0);
    let statistics = (0..width)
        .map(|j| {
            let values = results.iter().flatten().filter_map(|r| r.get(j).copied().flatten());
            let (mut n, mut mean, mut m2) = (0usize, 0.0, 0.0);
            // Welford's update, in sample order.
            for x in values {
                n += 1;
                let delta = x - mean;
                mean += delta / n as f64;
                m2 += delta * (x - mean);
            }
            let std = if n > 1 { (m2 / (n - 1) as f64).sqrt() } else { f64::NAN };
            Statistic { mean, std, count: n }
        })
        .collect();
    let failed = results.iter().filter(|r| r.is_none()).count();
    Ok(MonteCarlo { samples, statistics, failed })
}
