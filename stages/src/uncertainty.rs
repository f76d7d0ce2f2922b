//! The numerics of an uncertainty study: a parameter's distribution ([`ParameterDistribution`],
//! normal, log-normal or uniform, optionally truncated to bounds) and a Latin hypercube over
//! several of them ([`latin_hypercube`]), and what N outcomes say ([`percentile`]).

use crate::random::SplitMix64;
use statrs::distribution::{ContinuousCDF, Normal};

/// How one uncertain parameter is distributed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Normal with this mean and standard deviation.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation, above 0.
        std: f64,
    },
    /// Log-normal: ln x normal about ln `median` with standard deviation `sigma`.
    LogNormal {
        /// Median, above 0.
        median: f64,
        /// Standard deviation of ln x, above 0.
        sigma: f64,
    },
    /// Uniform between two values.
    Uniform {
        /// Lower end.
        low: f64,
        /// Upper end, above `low`.
        high: f64,
    },
}

/// A distribution truncated to `[low, high]` (either end open when `None`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterDistribution {
    /// The distribution.
    pub distribution: Distribution,
    /// Lower bound.
    pub low: Option<f64>,
    /// Upper bound.
    pub high: Option<f64>,
}

fn standard_normal() -> Normal {
    Normal::new(0.0, 1.0).expect("the standard normal")
}

impl ParameterDistribution {
    /// The value at probability `u` in (0, 1) of the truncated distribution: u is mapped into
    /// the bounds' probability range, then through the distribution's quantile function.
    pub fn quantile(&self, u: f64) -> f64 {
        // No spread: the one value (the bounds would divide by zero).
        match self.distribution {
            Distribution::Normal { mean: x, std: s }
            | Distribution::LogNormal {
                median: x,
                sigma: s,
            } if s == 0.0 => {
                return x;
            }
            Distribution::Uniform { low, high } if low == high => return low,
            _ => {}
        }
        let (p_low, p_high) = (
            self.low.map_or(0.0, |l| self.cdf(l)),
            self.high.map_or(1.0, |h| self.cdf(h)),
        );
        let p = p_low + u * (p_high - p_low);
        let z = || standard_normal().inverse_cdf(p.clamp(1e-15, 1.0 - 1e-15));
        let x = match self.distribution {
            Distribution::Normal { mean, std } => mean + std * z(),
            Distribution::LogNormal { median, sigma } => median * (sigma * z()).exp(),
            Distribution::Uniform { low, high } => low + p * (high - low),
        };
        x.clamp(
            self.low.unwrap_or(f64::NEG_INFINITY),
            self.high.unwrap_or(f64::INFINITY),
        )
    }

    fn cdf(&self, x: f64) -> f64 {
        match self.distribution {
            Distribution::Normal { mean, std } => standard_normal().cdf((x - mean) / std),
            Distribution::LogNormal { median, sigma } => {
                if x <= 0.0 {
                    0.0
                } else {
                    standard_normal().cdf((x / median).ln() / sigma)
                }
            }
            Distribution::Uniform { low, high } => ((x - low) / (high - low)).clamp(0.0, 1.0),
        }
    }
}

/// `samples` points of a Latin hypercube over `distributions`, from `seed`: each parameter's
/// probability range cut into `samples` equal strata, one point drawn uniformly in each, the
/// strata shuffled independently per parameter (Fisher–Yates). `result[i][j]` is parameter j's
/// value in sample i.
pub fn latin_hypercube(
    distributions: &[ParameterDistribution],
    samples: usize,
    seed: u64,
) -> Vec<Vec<f64>> {
    let mut stream = SplitMix64::new(seed);
    let mut unit = || (stream.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    let columns: Vec<Vec<f64>> = distributions
        .iter()
        .map(|d| {
            let mut strata: Vec<usize> = (0..samples).collect();
            for i in (1..samples).rev() {
                let j = (unit() * (i + 1) as f64) as usize;
                strata.swap(i, j.min(i));
            }
            strata
                .into_iter()
                .map(|k| d.quantile((k as f64 + unit()) / samples as f64))
                .collect()
        })
        .collect();
    (0..samples)
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect()
}

/// The `p`-quantile (0 to 1) of `values` by linear interpolation between order statistics;
/// `None` when there are none. Infinite values (a life with no damage) sort last.
pub fn percentile(values: &[f64], p: f64) -> Option<f64> {
    let mut sorted: Vec<f64> = values.iter().copied().filter(|v| !v.is_nan()).collect();
    if sorted.is_empty() {
        return None;
    }
    sorted.sort_by(f64::total_cmp);
    let position = p.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let i = position.floor() as usize;
    let w = position - i as f64;
    Some(match sorted.get(i + 1) {
        Some(&next) if w > 0.0 => sorted[i] + w * (next - sorted[i]),
        _ => sorted[i],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uniform(low: f64, high: f64) -> ParameterDistribution {
        ParameterDistribution {
            distribution: Distribution::Uniform { low, high },
            low: None,
            high: None,
        }
    }

    #[test]
    fn each_stratum_holds_one_sample_of_each_parameter() {
        let n = 50;
        let points = latin_hypercube(&[uniform(0.0, 1.0), uniform(10.0, 20.0)], n, 7);
        assert_eq!(points.len(), n);
        for (j, (low, width)) in [(0.0, 1.0), (10.0, 10.0)].into_iter().enumerate() {
            let mut strata: Vec<usize> = points
                .iter()
                .map(|p| ((p[j] - low) / width * n as f64) as usize)
                .collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..n).collect::<Vec<_>>(), "parameter {j}");
        }
        // The same seed, the same points; another seed, others.
        assert_eq!(
            points,
            latin_hypercube(&[uniform(0.0, 1.0), uniform(10.0, 20.0)], n, 7)
        );
        assert_ne!(
            points,
            latin_hypercube(&[uniform(0.0, 1.0), uniform(10.0, 20.0)], n, 8)
        );
    }

    #[test]
    fn quantiles_follow_each_distribution_within_its_bounds() {
        let normal = ParameterDistribution {
            distribution: Distribution::Normal {
                mean: 3.8,
                std: 0.5,
            },
            low: None,
            high: None,
        };
        assert!((normal.quantile(0.5) - 3.8).abs() < 1e-9);
        // Φ⁻¹(0.8413) ≈ 1.
        assert!((normal.quantile(0.841_344_746) - 4.3).abs() < 1e-6);
        let log = ParameterDistribution {
            distribution: Distribution::LogNormal {
                median: 2.5,
                sigma: 0.2,
            },
            low: None,
            high: None,
        };
        assert!((log.quantile(0.5) - 2.5).abs() < 1e-9);
        let bounded = ParameterDistribution {
            low: Some(3.5),
            high: Some(4.0),
            ..normal
        };
        for k in 0..=100 {
            let x = bounded.quantile(k as f64 / 100.0);
            assert!((3.5..=4.0).contains(&x), "{x}");
        }
        // A distribution without spread gives its value everywhere, bounds or not.
        assert_eq!(uniform(0.06, 0.06).quantile(0.3), 0.06);
        let still = ParameterDistribution {
            distribution: Distribution::Normal {
                mean: 3.8,
                std: 0.0,
            },
            low: Some(3.0),
            high: Some(4.0),
        };
        assert_eq!(still.quantile(0.9), 3.8);
    }

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        let v = [4.0, 1.0, 3.0, 2.0, f64::INFINITY];
        assert_eq!(percentile(&v, 0.0), Some(1.0));
        assert_eq!(percentile(&v, 0.5), Some(3.0));
        assert_eq!(percentile(&v, 0.125), Some(1.5));
        assert_eq!(percentile(&v, 1.0), Some(f64::INFINITY));
        assert_eq!(percentile(&[], 0.5), None);
    }
}
