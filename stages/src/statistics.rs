//! Statistics of sampled signals: the summary values the paper reports (mean, standard deviation,
//! RMS, extremes, percentiles), percentiles of signals too long to keep
//! ([`StreamingPercentiles`]), and the Welch power spectral density of its Fig. 8.

use rustfft::{num_complex::Complex, FftPlanner};
use std::f64::consts::PI;

/// Summary of one signal over the analysed window.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SummaryStatistics {
    /// Arithmetic mean.
    pub mean: f64,
    /// Population standard deviation (divided by n, as Table 3's "Std").
    pub std: f64,
    /// Root mean square, sqrt(Σx²/n) (the paper's §3.2.2 formula).
    pub rms: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Largest absolute value (Table 3's "maximum amplitude").
    pub max_abs: f64,
    /// 5th percentile (linear interpolation between order statistics).
    pub p05: f64,
    /// 25th percentile.
    pub p25: f64,
    /// Median.
    pub median: f64,
    /// 75th percentile.
    pub p75: f64,
    /// 95th percentile.
    pub p95: f64,
}

impl SummaryStatistics {
    /// The statistics of `x` (exact: the samples are sorted once). `None` for an empty slice.
    pub fn of(x: &[f64]) -> Option<Self> {
        if x.is_empty() {
            return None;
        }
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let variance = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
        let rms = (x.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
        let mut sorted = x.to_vec();
        sorted.sort_by(f64::total_cmp);
        let quantile = |p: f64| {
            let pos = p * (sorted.len() - 1) as f64;
            let i = pos as usize;
            let j = (i + 1).min(sorted.len() - 1);
            sorted[i] + (pos - i as f64) * (sorted[j] - sorted[i])
        };
        let (min, max) = (sorted[0], sorted[sorted.len() - 1]);
        Some(Self {
            mean,
            std: variance.sqrt(),
            rms,
            min,
            max,
            max_abs: min.abs().max(max.abs()),
            p05: quantile(0.05),
            p25: quantile(0.25),
            median: quantile(0.5),
            p75: quantile(0.75),
            p95: quantile(0.95),
        })
    }
}

/// Bins of a [`StreamingPercentiles`] histogram (even, so that merging pairs keeps the edges).
const PERCENTILE_BINS: usize = 1 << 14;

/// Percentiles of a signal streamed sample by sample, in fixed memory: a histogram of
/// [`PERCENTILE_BINS`] equal bins whose width doubles (neighbouring bins merged) whenever a sample
/// falls outside its span. A percentile is interpolated between order statistics as
/// [`SummaryStatistics`] does, each order statistic placed evenly within its bin, so it is within
/// one bin width ([`StreamingPercentiles::error_bound`]) of the exact value. The span starts at
/// twice the spread of the first two distinct values and doubles as needed, so the width is a few
/// 16 384ths of the data's range once the first samples have covered a fair part of it (a mesh
/// force does within a mesh period). Any split of the signal into blocks gives the same histogram.
#[derive(Debug, Clone, PartialEq)]
pub struct StreamingPercentiles {
    /// Lower edge of the first bin.
    low: f64,
    /// Bin width; zero until the second distinct value.
    width: f64,
    counts: Vec<u64>,
    count: u64,
    min: f64,
    max: f64,
}

impl Default for StreamingPercentiles {
    fn default() -> Self {
        Self {
            low: 0.0,
            width: 0.0,
            counts: vec![0; PERCENTILE_BINS],
            count: 0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }
}

impl StreamingPercentiles {
    /// Add one finite sample.
    pub fn push(&mut self, x: f64) {
        self.count += 1;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        if self.width == 0.0 {
            if self.min == self.max {
                return;
            }
            // The second distinct value: the first span holds both with room, centred on them.
            let span = 2.0 * (self.max - self.min);
            self.width = span / PERCENTILE_BINS as f64;
            self.low = 0.5 * (self.min + self.max) - 0.5 * span;
            let (first, n) = (
                if x == self.min { self.max } else { self.min },
                self.count - 1,
            );
            let bin = self.bin(first);
            self.counts[bin] += n;
        }
        while x < self.low || x >= self.low + self.width * PERCENTILE_BINS as f64 {
            self.widen(x < self.low);
        }
        let bin = self.bin(x);
        self.counts[bin] += 1;
    }

    fn bin(&self, x: f64) -> usize {
        (((x - self.low) / self.width) as usize).min(PERCENTILE_BINS - 1)
    }

    /// Double the bin width, extending the span downwards or upwards.
    fn widen(&mut self, downwards: bool) {
        let mut merged = vec![0u64; PERCENTILE_BINS];
        for (k, &c) in self.counts.iter().enumerate() {
            let to = if downwards {
                (k + PERCENTILE_BINS) / 2
            } else {
                k / 2
            };
            merged[to] += c;
        }
        if downwards {
            self.low -= self.width * PERCENTILE_BINS as f64;
        }
        self.counts = merged;
        self.width *= 2.0;
    }

    /// Samples taken in.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The largest error of [`StreamingPercentiles::percentile`]: the bin width (zero while every
    /// sample has been the same value).
    pub fn error_bound(&self) -> f64 {
        self.width
    }

    /// The percentile `p` (0 to 1); `None` before the first sample.
    pub fn percentile(&self, p: f64) -> Option<f64> {
        if self.count == 0 {
            return None;
        }
        if self.width == 0.0 {
            return Some(self.min);
        }
        let position = p.clamp(0.0, 1.0) * (self.count - 1) as f64;
        let i = position as u64;
        let j = (i + 1).min(self.count - 1);
        let (a, b) = (self.order_statistic(i), self.order_statistic(j));
        Some(a + (position - i as f64) * (b - a))
    }

    /// The `rank`-th smallest sample (from 0), placed evenly within its bin and kept within the
    /// extremes, which are exact.
    fn order_statistic(&self, rank: u64) -> f64 {
        if rank == 0 {
            return self.min;
        }
        if rank == self.count - 1 {
            return self.max;
        }
        let mut below = 0u64;
        for (k, &c) in self.counts.iter().enumerate() {
            if rank < below + c {
                let within = (rank - below) as f64 + 0.5;
                let x = self.low + self.width * (k as f64 + within / c as f64);
                return x.clamp(self.min, self.max);
            }
            below += c;
        }
        self.max
    }
}

/// A one-sided power spectral density.
#[derive(Debug, Clone, PartialEq)]
pub struct PowerSpectrum {
    /// Frequency of each bin \[Hz\].
    pub frequency_hz: Vec<f64>,
    /// Power spectral density \[(unit of the signal)²/Hz\].
    pub density: Vec<f64>,
}

impl PowerSpectrum {
    /// Frequency of the largest density in `[low_hz, high_hz]`.
    pub fn peak_in(&self, low_hz: f64, high_hz: f64) -> Option<f64> {
        self.frequency_hz
            .iter()
            .zip(&self.density)
            .filter(|(f, _)| (low_hz..=high_hz).contains(*f))
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(f, _)| *f)
    }
}

/// Welch's method: Hann-windowed segments of `segment_len` samples with 50 % overlap, each
/// detrended by its mean, periodograms averaged, scaled to a one-sided density. `None` when the
/// signal is shorter than one segment.
pub fn welch_psd(x: &[f64], sample_rate_hz: f64, segment_len: usize) -> Option<PowerSpectrum> {
    if segment_len < 2 || x.len() < segment_len {
        return None;
    }
    let window: Vec<f64> = (0..segment_len)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / segment_len as f64).cos())
        .collect();
    let window_power: f64 = window.iter().map(|w| w * w).sum();
    let fft = FftPlanner::new().plan_fft_forward(segment_len);
    let bins = segment_len / 2 + 1;
    let mut density = vec![0.0; bins];
    let mut buffer = vec![Complex::new(0.0, 0.0); segment_len];
    let hop = segment_len / 2;
    let mut segments = 0;
    let mut start = 0;
    while start + segment_len <= x.len() {
        let seg = &x[start..start + segment_len];
        let mean = seg.iter().sum::<f64>() / segment_len as f64;
        for ((b, v), w) in buffer.iter_mut().zip(seg).zip(&window) {
            *b = Complex::new((v - mean) * w, 0.0);
        }
        fft.process(&mut buffer);
        for (d, b) in density.iter_mut().zip(&buffer) {
            *d += b.norm_sqr();
        }
        segments += 1;
        start += hop;
    }
    let scale = 1.0 / (sample_rate_hz * window_power * segments as f64);
    for (i, d) in density.iter_mut().enumerate() {
        // One-sided: double every bin but DC and (for even lengths) Nyquist.
        let one_sided = if i == 0 || (segment_len.is_multiple_of(2) && i == bins - 1) {
            1.0
        } else {
            2.0
        };
        *d *= scale * one_sided;
    }
    Some(PowerSpectrum {
        frequency_hz: (0..bins)
            .map(|i| i as f64 * sample_rate_hz / segment_len as f64)
            .collect(),
        density,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn noise(seed: u64, n: usize) -> Vec<f64> {
        let mut state = seed;
        (0..n)
            .map(|i| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                // A mesh-force-like signal: a mean, a mesh-frequency ripple and noise.
                12_000.0 + 2_000.0 * (i as f64 * 0.61).sin() + 1_500.0 * (u - 0.5)
            })
            .collect()
    }

    #[test]
    fn streaming_percentiles_are_within_their_stated_bound_of_the_exact_ones() {
        for seed in [1, 2, 3] {
            let x = noise(seed, 200_000);
            let exact = SummaryStatistics::of(&x).unwrap();
            let mut streamed = StreamingPercentiles::default();
            x.iter().for_each(|&v| streamed.push(v));
            let bound = streamed.error_bound();
            // A signal that covers its range early: bins of a few 16 384ths of it.
            assert!(bound <= 4.0 * (exact.max - exact.min) / 16_384.0, "{bound}");
            for (p, value) in [
                (0.05, exact.p05),
                (0.25, exact.p25),
                (0.5, exact.median),
                (0.75, exact.p75),
                (0.95, exact.p95),
                (0.0, exact.min),
                (1.0, exact.max),
            ] {
                let got = streamed.percentile(p).unwrap();
                assert!(
                    (got - value).abs() <= bound,
                    "p {p}: {got} vs {value} (bound {bound})"
                );
            }
        }
    }

    #[test]
    fn streaming_percentiles_hold_a_constant_and_grow_in_either_direction() {
        let mut s = StreamingPercentiles::default();
        assert_eq!(s.percentile(0.5), None);
        (0..10).for_each(|_| s.push(3.0));
        assert_eq!((s.percentile(0.5), s.error_bound()), (Some(3.0), 0.0));
        // A second value, then values far below and far above: every sample stays counted.
        s.push(4.0);
        s.push(-1e6);
        s.push(1e6);
        assert_eq!(s.count(), 13);
        assert_eq!(s.percentile(0.0), Some(-1e6));
        assert_eq!(s.percentile(1.0), Some(1e6));
        let median = s.percentile(0.5).unwrap();
        assert!((median - 3.0).abs() <= s.error_bound(), "{median}");
        assert_eq!(s.counts.iter().sum::<u64>(), 13);
    }
    use approx::assert_relative_eq;

    #[test]
    fn summary_of_a_known_sample() {
        let s = SummaryStatistics::of(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_relative_eq!(s.mean, 3.0);
        assert_relative_eq!(s.std, 2f64.sqrt());
        assert_relative_eq!(s.rms, 11f64.sqrt());
        assert_relative_eq!(s.median, 3.0);
        assert_relative_eq!(s.p25, 2.0);
        assert_relative_eq!(s.p05, 1.2);
        assert_relative_eq!(s.max_abs, 5.0);
        assert!(SummaryStatistics::of(&[]).is_none());
    }

    #[test]
    fn welch_psd_finds_a_sine_and_keeps_its_power() {
        let fs = 6000.0;
        let x: Vec<f64> = (0..60000)
            .map(|i| 3.0 * (2.0 * PI * 683.0 * i as f64 / fs).sin())
            .collect();
        let psd = welch_psd(&x, fs, 6000).unwrap();
        assert_relative_eq!(
            psd.peak_in(100.0, 2900.0).unwrap(),
            683.0,
            max_relative = 1e-9
        );
        // Parseval: the density integrates to the variance 3²/2 (Hann leakage stays in-band).
        let df = fs / 6000.0;
        let power: f64 = psd.density.iter().sum::<f64>() * df;
        assert_relative_eq!(power, 4.5, max_relative = 1e-3);
    }
}
