//! Deterministic random numbers for sampling studies: sample `i` of seed `s` draws from its own
//! stream, so a study gives the same numbers whatever the number of cores or the order of work.

/// SplitMix64 (Steele, Lea and Flood 2014): a small, fast generator with good statistics, enough
/// for Monte Carlo over measurement errors.
#[derive(Clone, Debug)]
pub struct Stream(u64);

impl Stream {
    /// The stream of sample `index` under `seed`.
    pub fn new(seed: u64, index: u64) -> Stream {
        let mut s = Stream(seed ^ 0x6a09_e667_f3bc_c909);
        let mixed = s.next_u64() ^ index.wrapping_mul(0x9e37_79b9_7f4a_7c15);
        Stream(mixed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform on the open interval (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal deviate (Box-Muller; the second of each pair is not kept, so every draw
    /// depends only on its position in the stream).
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_normal() {
        let draw = |index| {
            let mut s = Stream::new(7, index);
            (0..3).map(|_| s.normal()).collect::<Vec<f64>>()
        };
        assert_eq!(draw(3), draw(3));
        assert_ne!(draw(3), draw(4));
        let n = 200_000;
        let mut s = Stream::new(1, 0);
        let x: Vec<f64> = (0..n).map(|_| s.normal()).collect();
        let mean = x.iter().sum::<f64>() / n as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // Four standard errors of the mean and of the variance.
        assert!(mean.abs() < 4.0 / (n as f64).sqrt(), "{mean}");
        assert!((var - 1.0).abs() < 4.0 * (2.0 / n as f64).sqrt(), "{var}");
    }
}
