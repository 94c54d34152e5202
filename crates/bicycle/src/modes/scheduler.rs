//! The scheduler of a sweep's steps: spread over the cores in runs of [`STATE_RUN`] steps, each
//! run from a fresh state, so every step's result is the same whatever the number of cores.

use crate::error::BicycleError;
use crate::progress::Progress;

/// Fewest steps per thread worth a thread of its own.
const STEPS_PER_THREAD: usize = 32;

/// Steps one state from `init` serves (a warm-started solver): every block of this many steps
/// starts afresh, so each step's result is the same whatever the number of cores.
const STATE_RUN: usize = 32;

/// `f` of every value, in order, spread over the available cores: the values go in blocks of
/// [`STATE_RUN`] steps, each with a fresh state from `init`, to whichever thread is free next (a
/// pool thread wakes tens of microseconds late and may run slower, so a fixed split left one core
/// idle for a fifth of a sweep). The first error in the order of the values is returned.
/// `progress` hears from this thread how many steps all threads have finished.
pub(super) fn parallel_map<T: Send + Sync, S>(
    values: &[f64],
    progress: &dyn Progress,
    init: impl Fn() -> S + Sync,
    f: impl Fn(&mut S, f64) -> Result<T, BicycleError> + Sync,
) -> Result<Vec<T>, BicycleError> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::OnceLock;
    let total = values.len();
    // Asked once: the standard library reads the cgroup limits from files on every call.
    static CORES: OnceLock<usize> = OnceLock::new();
    let cores = *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, usize::from));
    let threads = cores.min(total / STEPS_PER_THREAD).max(1);
    let blocks: Vec<&[f64]> = values.chunks(STATE_RUN).collect();
    let slots: Vec<OnceLock<Result<Vec<T>, BicycleError>>> = blocks.iter().map(|_| OnceLock::new()).collect();
    let (next, finished) = (AtomicUsize::new(0), AtomicUsize::new(0));
    /// Counts a block's steps as finished when dropped, so a panicking block still ends the wait.
    struct Finished<'a>(&'a AtomicUsize, usize);
    impl Drop for Finished<'_> {
        fn drop(&mut self) {
            self.0.fetch_add(self.1, Ordering::AcqRel);
        }
    }
    let work = |progress: Option<&dyn Progress>| loop {
        let b = next.fetch_add(1, Ordering::Relaxed);
        let Some(block) = blocks.get(b) else { break };
        let counted = Finished(&finished, block.len());
        let mut state = init();
        let _ = slots[b].set(block.iter().map(|&x| f(&mut state, x)).collect());
        drop(counted);
        if let Some(progress) = progress {
            progress.update("eigenvalues", finished.load(Ordering::Acquire) as u64, total as u64);
        }
    };
    rayon::in_place_scope(|scope| {
        for _ in 1..threads {
            scope.spawn(|_| work(None));
        }
        work(Some(progress));
        // The other threads' last blocks: waited for spinning (a block takes microseconds, while a
        // thread put to sleep takes about a hundred to wake).
        while finished.load(Ordering::Acquire) < total {
            std::hint::spin_loop();
        }
    });
    progress.update("eigenvalues", total as u64, total as u64);
    let mut out = Vec::with_capacity(total);
    for slot in slots {
        out.extend(slot.into_inner().expect("every block ran")?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::linspace;
    use crate::progress::Silent;

    #[test]
    fn each_step_state_starts_at_the_same_steps_whatever_the_chunks() {
        // A state that counts the steps it has served: with chunks at multiples of STATE_RUN and a
        // fresh state every STATE_RUN steps, step i is served as number i % STATE_RUN + 1.
        for n in [0, 1, 31, 32, 33, 100, 1000, 1001] {
            let values = linspace(0.0, 1.0, n);
            let counts = parallel_map(
                &values,
                &Silent,
                || 0usize,
                |count: &mut usize, _| {
                    *count += 1;
                    Ok(*count)
                },
            )
            .unwrap();
            let expected: Vec<usize> = (0..n).map(|i| i % STATE_RUN + 1).collect();
            assert_eq!(counts, expected, "{n} steps");
        }
    }
}
