//! Samples of a measured function, shared by the catalogue benchmarks of `models` and `bicycle`
//! (`crates/bicycle/benches/catalogue.rs` includes this file by path).

use std::time::{Duration, Instant};

/// One measured function and its samples.
pub struct Run<'a> {
    pub what: &'static str,
    /// Calls per sample: as many as fill the sample's duration, at least one.
    pub calls: usize,
    f: Box<dyn FnMut() + 'a>,
    /// Seconds per call, one per sample.
    pub times: Vec<f64>,
}

impl<'a> Run<'a> {
    /// Calibrated by one warm-up call.
    pub fn new(what: &'static str, fill: Duration, mut f: Box<dyn FnMut() + 'a>) -> Run<'a> {
        let start = Instant::now();
        f();
        let once = start.elapsed().as_secs_f64().max(1e-9);
        let calls = ((fill.as_secs_f64() / once).ceil() as usize).max(1);
        Run { what, calls, f, times: Vec::new() }
    }

    /// One sample: `calls` calls, timed together.
    pub fn sample(&mut self) {
        let start = Instant::now();
        for _ in 0..self.calls {
            (self.f)();
        }
        self.times.push(start.elapsed().as_secs_f64() / self.calls as f64);
    }
}
