//! Deterministic random numbers for the random loads: normal deviates by the Box–Muller transform
//! over `ptolife_stages`' SplitMix64 stream, and the seeds derived for each drive mode and
//! realization.

pub use ptolife_stages::random::SplitMix64;

/// Standard normal deviates, two per Box–Muller transform.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalStream {
    bits: SplitMix64,
    spare: Option<f64>,
}

impl NormalStream {
    /// A stream started at `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            bits: SplitMix64::new(seed),
            spare: None,
        }
    }

    /// The next deviate of N(0, 1).
    pub fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let radius = (-2.0 * self.bits.next_open_unit().ln()).sqrt();
        let angle = std::f64::consts::TAU * self.bits.next_open_unit();
        self.spare = Some(radius * angle.sin());
        radius * angle.cos()
    }
}

/// The seed of the random load of one drive mode in one realization: the run's seed, the mode's
/// id and the realization number mixed, so that modes and realizations draw independent
/// processes and adding a mode does not change the others.
pub fn derive_seed(seed: u64, mode_id: &str, realization: u32) -> u64 {
    // FNV-1a over the id, then SplitMix64 finalisation of the three parts.
    let id = mode_id.bytes().fold(0xCBF2_9CE4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3)
    });
    let mut mix = SplitMix64::new(seed ^ id.rotate_left(17) ^ u64::from(realization) << 40);
    mix.next_u64();
    mix.next_u64()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_deviates_have_zero_mean_and_unit_variance() {
        let mut z = NormalStream::new(7);
        let n = 200_000;
        let x: Vec<f64> = (0..n).map(|_| z.sample()).collect();
        let mean = x.iter().sum::<f64>() / n as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
        // Standard errors: 1/sqrt(n) = 0.0022 for the mean, sqrt(2/n) = 0.0032 for the variance;
        // the bounds are four of them.
        assert!(mean.abs() < 0.009, "{mean}");
        assert!((var - 1.0).abs() < 0.013, "{var}");
        let tail = x.iter().filter(|v| v.abs() > 1.96).count() as f64 / n as f64;
        assert!((tail - 0.05).abs() < 0.002, "{tail}");
    }

    #[test]
    fn seeds_differ_by_mode_and_realization_and_repeat_exactly() {
        let a = derive_seed(1, "pto540-g01", 0);
        assert_eq!(a, derive_seed(1, "pto540-g01", 0));
        assert_ne!(a, derive_seed(1, "pto540-g02", 0));
        assert_ne!(a, derive_seed(1, "pto540-g01", 1));
        assert_ne!(a, derive_seed(2, "pto540-g01", 0));
    }
}
