//! Statistics of sampled signals: the summary values the paper reports (mean, standard deviation,
//! RMS, extremes, percentiles) and the Welch power spectral density of its Fig. 8.

use rustfft::{num_complex::Complex, FftPlanner};
use std::f64::consts::PI;

/// Summary of one signal over the analysed window.
#[derive(Debug, Clone, Copy, PartialEq)]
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
