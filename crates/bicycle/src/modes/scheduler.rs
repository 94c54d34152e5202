//! The scheduler of a sweep's steps: rayon's `par_chunks` over runs of [`STATE_RUN`] steps, each
//! run from a fresh state, so every step's result is the same whatever the number of cores.

use crate::error::BicycleError;
use crate::progress::Progress;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Steps one state from `init` serves (a warm-started solver): every run of this many steps
/// starts afresh, so each step's result is the same whatever the number of cores.
const STATE_RUN: usize = 32;

/// `f` of every value, in order, spread over rayon's pool in runs of [`STATE_RUN`] steps, each with
/// a fresh state from `init`. The first error in the order of the values is returned; `progress`
/// hears after each run how many steps have finished.
pub(super) fn parallel_map<T: Send, S>(
    values: &[f64],
    progress: &dyn Progress,
    init: impl Fn() -> S + Sync,
    f: impl Fn(&mut S, f64) -> Result<T, BicycleError> + Sync,
) -> Result<Vec<T>, BicycleError> {
    let total = values.len() as u64;
    let finished = AtomicUsize::new(0);
    let runs: Vec<Result<Vec<T>, BicycleError>> = values
        .par_chunks(STATE_RUN)
        .map(|run| {
            let mut state = init();
            let results = run.iter().map(|&x| f(&mut state, x)).collect();
            let done = finished.fetch_add(run.len(), Ordering::Relaxed) + run.len();
            progress.update("eigenvalues", done as u64, total);
            results
        })
        .collect();
    progress.update("eigenvalues", total, total);
    let mut out = Vec::with_capacity(values.len());
    for run in runs {
        out.extend(run?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::linspace;
    use crate::progress::Silent;

    /// For each step, how many steps its state has served by then (itself included).
    fn served(values: &[f64]) -> Vec<usize> {
        let count = |count: &mut usize, _| {
            *count += 1;
            Ok(*count)
        };
        parallel_map(values, &Silent, || 0usize, count).unwrap()
    }

    #[test]
    fn each_step_state_starts_at_the_same_steps_whatever_the_chunks() {
        // A state that counts the steps it has served: with chunks at multiples of STATE_RUN and a
        // fresh state every STATE_RUN steps, step i is served as number i % STATE_RUN + 1.
        for n in [0, 1, 31, 32, 33, 100, 1000, 1001] {
            let expected: Vec<usize> = (0..n).map(|i| i % STATE_RUN + 1).collect();
            assert_eq!(served(&linspace(0.0, 1.0, n)), expected, "{n} steps");
        }
    }

    #[test]
    fn the_results_do_not_depend_on_the_number_of_threads() {
        let values = linspace(0.0, 1.0, 1001);
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| served(&values))
        };
        let one = on(1);
        for threads in [2, 3, 8] {
            assert_eq!(on(threads), one, "{threads} threads");
        }
    }

    #[test]
    fn the_first_error_in_the_order_of_the_values_is_returned() {
        let values = linspace(0.0, 1.0, 200);
        let fail = |_: &mut (), x: f64| {
            if x > 0.5 {
                Err(BicycleError::NotFinite { name: if x > 0.9 { "late" } else { "early" } })
            } else {
                Ok(x)
            }
        };
        let e = parallel_map(&values, &Silent, || (), fail).unwrap_err();
        assert!(e.to_string().contains("early"), "{e}");
    }
}
