//! The transmission error of a mesh, rb1·θ1 − rb2·θ2 along its line of action: what shaft
//! encoders on its two gears measure. Its peak-to-peak and its first three mesh harmonics
//! ([`TransmissionErrorSummary`]) of the static loaded error over one mesh period and of the
//! simulated one, the harmonics by order tracking on the mesh phase ([`MeshOrderTracker`]).

use std::f64::consts::TAU;

/// Mesh harmonics a summary gives: fm, 2fm and 3fm.
pub const MESH_HARMONICS: usize = 3;

/// Peak-to-peak and mesh harmonics of a transmission error \[m\].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TransmissionErrorSummary {
    /// Largest less smallest value.
    pub peak_to_peak_m: f64,
    /// Amplitude (zero to peak) of the 1st, 2nd and 3rd mesh harmonic.
    pub harmonics_m: [f64; MESH_HARMONICS],
}

/// A streaming order tracker: each sample comes with the mesh phase it was taken at (mesh
/// periods since any origin), and the k-th harmonic is the Fourier coefficient at k cycles per
/// mesh period, Σ (x − x̄)·e^(−i2πkφ) over the samples. Tracking the phase rather than a
/// frequency keeps each harmonic in its bin while the speed varies, and a harmonic above the
/// sample rate's Nyquist frequency is still measured, the sample and its reference aliasing
/// alike, unless another component of the signal aliases onto it. The mean is taken out: a
/// transmission error's mean (the static deflection, tens of µm) would otherwise leak into a
/// harmonic whose alias falls near zero frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshOrderTracker {
    count: u64,
    /// Σ x.
    sum: f64,
    /// Σ x·cos(2πkφ) and Σ x·sin(2πkφ), k = 1…3.
    sums: [[f64; 2]; MESH_HARMONICS],
    /// Σ cos(2πkφ) and Σ sin(2πkφ): the mean's share of each, taken out at the end.
    references: [[f64; 2]; MESH_HARMONICS],
    min: f64,
    max: f64,
}

impl Default for MeshOrderTracker {
    fn default() -> Self {
        Self {
            count: 0,
            sum: 0.0,
            sums: [[0.0; 2]; MESH_HARMONICS],
            references: [[0.0; 2]; MESH_HARMONICS],
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }
}

impl MeshOrderTracker {
    /// Take in value `x` at mesh phase `phase`.
    pub fn push(&mut self, x: f64, phase: f64) {
        self.count += 1;
        self.sum += x;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        let sums = self.sums.iter_mut().zip(&mut self.references);
        for (k, (sum, reference)) in sums.enumerate() {
            let (sin, cos) = (TAU * (k + 1) as f64 * phase).sin_cos();
            sum[0] += x * cos;
            sum[1] += x * sin;
            reference[0] += cos;
            reference[1] += sin;
        }
    }

    /// The summary; `None` if nothing was pushed. Exact for a whole number of mesh periods
    /// sampled uniformly in phase; over a long record the leakage of a part period is its share
    /// of the record.
    pub fn finish(&self) -> Option<TransmissionErrorSummary> {
        let n = self.count as f64;
        let mean = self.sum / n;
        let mut harmonics_m = [0.0; MESH_HARMONICS];
        let sums = self.sums.iter().zip(&self.references);
        for (h, ([c, s], [rc, rs])) in harmonics_m.iter_mut().zip(sums) {
            *h = 2.0 * (c - mean * rc).hypot(s - mean * rs) / n;
        }
        (self.count > 0).then_some(TransmissionErrorSummary {
            peak_to_peak_m: self.max - self.min,
            harmonics_m,
        })
    }
}

impl TransmissionErrorSummary {
    /// The summary of one mesh period of values at uniformly spaced phases from 0.
    pub fn of_period(values: &[f64]) -> Option<Self> {
        let mut tracker = MeshOrderTracker::default();
        let n = values.len() as f64;
        for (i, &x) in values.iter().enumerate() {
            tracker.push(x, i as f64 / n);
        }
        tracker.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_period_of_three_harmonics_gives_their_amplitudes_and_its_range() {
        let values: Vec<f64> = (0..1000)
            .map(|i| {
                let phi = i as f64 / 1000.0;
                5.0 + 2.0 * (TAU * phi).cos() + 0.5 * (2.0 * TAU * phi + 1.0).sin()
                    - 0.25 * (3.0 * TAU * phi).cos()
            })
            .collect();
        let s = TransmissionErrorSummary::of_period(&values).unwrap();
        for (got, expected) in s.harmonics_m.iter().zip([2.0, 0.5, 0.25]) {
            // A whole period sampled uniformly: the discrete Fourier sum is exact to rounding.
            assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
        }
        let (min, max) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        assert_eq!(s.peak_to_peak_m, max - min);
    }

    #[test]
    fn order_tracking_keeps_a_harmonic_in_its_bin_while_the_speed_varies_and_above_nyquist() {
        // 2000 mesh periods at a speed swinging by ±20 %, sampled 2.2 times per period: the
        // third harmonic, 1.36 cycles per sample, lies far above the sampling's Nyquist
        // frequency (0.5), yet is measured, since the sample and its reference alias alike.
        // 1e-2: the oscillating terms of the products average out only as the record grows.
        let mut tracker = MeshOrderTracker::default();
        let mut phase = 0.0;
        for n in 0..4400 {
            let speed = 1.0 + 0.2 * (TAU * n as f64 / 97.0).sin();
            phase += speed / 2.2;
            let x = 3.0 * (TAU * phase).cos() + 1.0 * (3.0 * TAU * phase + 0.3).cos();
            tracker.push(x, phase);
        }
        let s = tracker.finish().unwrap();
        assert!((s.harmonics_m[0] - 3.0).abs() < 1e-2, "{:?}", s.harmonics_m);
        assert!(s.harmonics_m[1] < 1e-2, "{:?}", s.harmonics_m);
        assert!((s.harmonics_m[2] - 1.0).abs() < 1e-2, "{:?}", s.harmonics_m);
    }

    #[test]
    fn a_large_mean_does_not_leak_into_a_harmonic_whose_alias_falls_near_zero() {
        // 50 µm of mean and a 7 µm first harmonic, sampled 2.999 times per mesh period: the
        // third harmonic's reference turns by 1e-3 of a cycle per sample, nearly constant over
        // the 1800 samples, so with the mean left in it would read about 2·50·|Σ e^(−i2π3φ)|/N,
        // tens of µm.
        let mut tracker = MeshOrderTracker::default();
        for n in 0..1800 {
            let phase = n as f64 / 2.999;
            tracker.push(50e-6 + 7e-6 * (TAU * phase).cos(), phase);
        }
        let s = tracker.finish().unwrap();
        // The first harmonic to 1e-3 of itself; the absent third below 1e-2 of the first, what
        // the cross terms of the record leave.
        assert!(
            (s.harmonics_m[0] / 7e-6 - 1.0).abs() < 1e-3,
            "{:?}",
            s.harmonics_m
        );
        assert!(s.harmonics_m[2] < 7e-8, "{:?}", s.harmonics_m);
    }
}
