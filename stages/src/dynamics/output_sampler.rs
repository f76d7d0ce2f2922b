//! The output sampling of a simulation, as a data acquisition system does it: the simulator's
//! fine grid taken down to the output rate, the chosen signals (the accelerations) through a
//! linear-phase anti-aliasing low-pass first ([`AntiAliasingFilter`]), the others sampled as they
//! are ([`OutputSampler`]). The filter's delay is compensated, so every output column stays on one
//! time base; the simulator supplies the fine samples the filter needs either side of the window
//! ([`crate::dynamics::simulate::SimulationSettings::margin_samples`]).

use crate::dynamics::signal::{SignalBlock, SignalLayout};
use crate::dynamics::simulate::AccelerationSampling;
use crate::dynamics::tooth_compliance::simpson;
use std::f64::consts::PI;
use std::iter::StepBy;
use std::ops::Range;
use std::sync::Arc;

/// The low-pass of a sigma-delta acquisition, relative to the output rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AntiAliasing {
    /// Upper edge of the pass band over the output rate (default 0.46: 2760 Hz at 6 kHz, so
    /// 4fm = 2733 Hz of the paper's Table 4 is passed).
    pub pass_band: f64,
    /// Lower edge of the stop band over the output rate (default 0.54: nothing that would fold
    /// onto the pass band survives).
    pub stop_band: f64,
    /// Attenuation in the stop band, and ripple in the pass band (default 100 dB: the alias
    /// rejection of 24-bit sigma-delta acquisition modules) \[dB\].
    pub attenuation_db: f64,
}

impl Default for AntiAliasing {
    fn default() -> Self {
        Self {
            pass_band: 0.46,
            stop_band: 0.54,
            attenuation_db: 100.0,
        }
    }
}

/// A symmetric FIR low-pass at the fine rate, designed by the Kaiser window method: cut-off
/// midway between the band edges, length and window from the transition width and attenuation
/// (Kaiser's formulas), unit gain at zero frequency. Fed the mean accelerations over two fine
/// periods ([`AccelerationSampling::MeanOverTwoPeriods`]), its pass band is the inverse of that
/// mean's response, so that the two together pass the band flat.
#[derive(Debug, Clone, PartialEq)]
pub struct AntiAliasingFilter {
    /// The 2D + 1 taps, symmetric about tap D.
    taps: Vec<f64>,
}

impl AntiAliasingFilter {
    /// The filter of `spec` for an output rate `decimation` times slower than its input, fed
    /// the accelerations as `input` samples them.
    pub fn design(spec: &AntiAliasing, decimation: usize, input: AccelerationSampling) -> Self {
        let rate = decimation as f64;
        // Band edges in cycles per input sample.
        let (pass, stop) = (spec.pass_band / rate, spec.stop_band / rate);
        let cutoff = 0.5 * (pass + stop);
        let a = spec.attenuation_db;
        let beta = if a > 50.0 {
            0.1102 * (a - 8.7)
        } else if a > 21.0 {
            0.5842 * (a - 21.0).powf(0.4) + 0.07886 * (a - 21.0)
        } else {
            0.0
        };
        let length = ((a - 7.95) / (2.285 * 2.0 * PI * (stop - pass))).ceil() as usize + 1;
        let half = length / 2;
        let i0_beta = bessel_i0(beta);
        let mut taps: Vec<f64> = (0..=2 * half)
            .map(|n| {
                let x = n as f64 - half as f64;
                let ideal = match input {
                    AccelerationSampling::Instantaneous => {
                        if x == 0.0 {
                            2.0 * cutoff
                        } else {
                            (2.0 * PI * cutoff * x).sin() / (PI * x)
                        }
                    }
                    AccelerationSampling::MeanOverTwoPeriods => equalised_low_pass(cutoff, x),
                };
                let r = x / half as f64;
                ideal * bessel_i0(beta * (1.0 - r * r).max(0.0).sqrt()) / i0_beta
            })
            .collect();
        let sum: f64 = taps.iter().sum();
        taps.iter_mut().for_each(|t| *t /= sum);
        Self { taps }
    }

    /// Its delay D in input samples: the output at input sample i is centred on i − D.
    pub fn delay(&self) -> usize {
        self.taps.len() / 2
    }

    /// |H(f)| at `cycles_per_sample` (f over the input rate).
    pub fn gain(&self, cycles_per_sample: f64) -> f64 {
        let d = self.delay() as f64;
        // Symmetric taps: H(f) = e^(−i2πfD)·Σ h_n cos(2πf(n − D)).
        self.taps
            .iter()
            .enumerate()
            .map(|(n, h)| h * (2.0 * PI * cycles_per_sample * (n as f64 - d)).cos())
            .sum::<f64>()
            .abs()
    }
}

/// The response of the mean over two sample periods either side, (v(t + h) − v(t − h))/2h, at
/// `cycles_per_sample`: sin(2πf)/(2πf).
fn mean_over_two_periods_gain(cycles_per_sample: f64) -> f64 {
    let w = 2.0 * PI * cycles_per_sample;
    if w == 0.0 {
        1.0
    } else {
        w.sin() / w
    }
}

/// Intervals of the Simpson rule for [`equalised_low_pass`]: at the outermost taps of the
/// default filter (|x| ≈ 200) the integrand turns some 20 times over the band; 1024 intervals
/// keep every tap within 2e-10 of a 8192-interval reference, far below the stop band's 1e-5.
const EQUALISER_INTERVALS: usize = 1024;

/// The ideal impulse response at tap offset `x` of a low-pass to `cutoff` (cycles per sample)
/// whose band is the inverse of [`mean_over_two_periods_gain`]: 2·∫₀^fc cos(2πfx)/H(f) df.
fn equalised_low_pass(cutoff: f64, x: f64) -> f64 {
    let [integral] = simpson(0.0, cutoff, EQUALISER_INTERVALS, |f| {
        [(2.0 * PI * f * x).cos() / mean_over_two_periods_gain(f)]
    });
    2.0 * integral
}

/// Σ h_t·(x_t + x_{2D−t}) + h_D·x_D over a window of 2D + 1 samples, in eight interleaved
/// partial sums, which the compiler keeps in vector registers: the filter's inner loop.
#[inline]
fn symmetric_dot(h: &[f64], window: &[f64]) -> f64 {
    let d = h.len() / 2;
    let (early, rest) = window.split_at(d);
    let (centre, late) = rest.split_at(1);
    let mut lanes = [0.0f64; 8];
    let (h8, a8) = (h[..d].chunks_exact(8), early.chunks_exact(8));
    let b8 = late.rchunks_exact(8);
    let tail: f64 = h8
        .remainder()
        .iter()
        .zip(a8.remainder())
        .zip(b8.remainder().iter().rev())
        .map(|((h, x), y)| h * (x + y))
        .sum();
    for ((h, x), y) in h8.zip(a8).zip(b8) {
        for l in 0..8 {
            lanes[l] += h[l] * (x[l] + y[7 - l]);
        }
    }
    lanes.iter().sum::<f64>() + tail + h[d] * centre[0]
}

/// Whether the filter replaces each column: the accelerations, when there is a filter.
fn filtered_columns(filter: &Option<AntiAliasingFilter>, layout: &SignalLayout) -> Vec<bool> {
    layout
        .signals()
        .iter()
        .map(|s| filter.is_some() && s.quantity.is_acceleration())
        .collect()
}

/// The modified Bessel function of the first kind, order 0, by its power series (converges fast
/// for the arguments of a Kaiser window, below 15).
fn bessel_i0(x: f64) -> f64 {
    let (mut sum, mut term) = (1.0, 1.0);
    for k in 1..64 {
        term *= (0.5 * x / k as f64).powi(2);
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

/// The output sampling stage: fine blocks in, output blocks out, the same columns. Every
/// `decimation`-th fine sample from index 0 is an output sample; with a filter, the chosen
/// columns are replaced by the filter's output centred on that sample. The fine stream must then
/// start D samples before index 0 and run D past the last output (the simulator's margin), and
/// the output lags the input by D fine samples.
///
/// A block is worked column by column: each filtered column's fine samples are carried from the
/// first one the next output's window needs, so that every window is one contiguous slice; the
/// other columns keep only their values at the output samples still waiting for the filter.
#[derive(Debug, Clone)]
pub struct OutputSampler {
    layout: Arc<SignalLayout>,
    decimation: usize,
    /// Output samples of the window.
    outputs: usize,
    filter: Option<AntiAliasingFilter>,
    /// Whether the filter replaces each column.
    filtered: Vec<bool>,
    /// Index, relative to the window's start, of the first sample in `carry` (negative in the
    /// lead-in); the next fine sample in is `carry_start + carry length`.
    carry_start: i64,
    /// Per column: a filtered column's fine samples from `carry_start` on; another column's
    /// values, and (in `waiting_time_s`) the times, at the output samples not yet emitted.
    carry: Vec<Vec<f64>>,
    waiting_time_s: Vec<f64>,
    /// Fine samples taken in, relative to the window's start.
    next_index: i64,
    emitted: usize,
}

impl OutputSampler {
    /// A sampler of blocks of `layout` keeping every `decimation`-th fine sample, `outputs` of
    /// them, with `filter` on the accelerations.
    pub fn new(
        layout: &Arc<SignalLayout>,
        decimation: usize,
        outputs: usize,
        filter: Option<AntiAliasingFilter>,
    ) -> Self {
        let filtered = filtered_columns(&filter, layout);
        let delay = filter.as_ref().map_or(0, AntiAliasingFilter::delay) as i64;
        Self {
            layout: layout.clone(),
            decimation: decimation.max(1),
            outputs,
            carry: vec![Vec::new(); filtered.len()],
            filtered,
            filter,
            carry_start: -delay,
            waiting_time_s: Vec::new(),
            next_index: -delay,
            emitted: 0,
        }
    }

    /// Fine samples the input must start before the window, and run past its last output.
    pub fn margin_samples(&self) -> usize {
        self.filter.as_ref().map_or(0, AntiAliasingFilter::delay)
    }

    /// Take in one fine block; returns the output samples it completes.
    pub fn push(&mut self, block: &SignalBlock) -> SignalBlock {
        if self.filter.is_none() {
            return self.sample_as_is(block);
        }
        let picks = self.take_in(block.len());
        let filter = self.filter.as_ref().expect("checked above");
        let r = self.decimation as i64;
        let d = filter.delay() as i64;
        self.waiting_time_s
            .extend(picks.clone().map(|k| block.time_s[k]));
        for ((carried, &filtered), column) in self
            .carry
            .iter_mut()
            .zip(&self.filtered)
            .zip(&block.columns)
        {
            if filtered {
                carried.extend_from_slice(column);
            } else {
                carried.extend(picks.clone().map(|k| column[k]));
            }
        }
        // Outputs whose window, D samples either side, is complete.
        let complete = ((self.next_index - 1 - d).div_euclid(r) + 1).clamp(0, self.outputs as i64);
        let count = (complete - self.emitted as i64).max(0) as usize;
        let taps = &filter.taps;
        let emitted = self.emitted;
        let carry_start = self.carry_start;
        let out = SignalBlock {
            layout: self.layout.clone(),
            time_s: self.waiting_time_s.drain(..count).collect(),
            columns: self
                .carry
                .iter_mut()
                .zip(&self.filtered)
                .map(|(carried, &filtered)| {
                    if !filtered {
                        return carried.drain(..count).collect();
                    }
                    (emitted..emitted + count)
                        .map(|o| {
                            let from = (o as i64 * r - d - carry_start) as usize;
                            symmetric_dot(taps, &carried[from..from + taps.len()])
                        })
                        .collect()
                })
                .collect(),
        };
        self.emitted += count;
        // Drop the fine samples no later window reads.
        let keep_from = (self.emitted as i64 * r - d).min(self.next_index);
        let dropped = (keep_from - self.carry_start).max(0) as usize;
        for (carried, &filtered) in self.carry.iter_mut().zip(&self.filtered) {
            if filtered {
                carried.drain(..dropped.min(carried.len()));
            }
        }
        self.carry_start += dropped as i64;
        out
    }

    /// Without a filter: every `decimation`-th sample of the window, with no lag.
    fn sample_as_is(&mut self, block: &SignalBlock) -> SignalBlock {
        let picks = self.take_in(block.len());
        self.emitted += picks.len();
        if self.decimation == 1 && picks.len() == block.len() {
            return block.clone();
        }
        SignalBlock {
            layout: self.layout.clone(),
            time_s: picks.clone().map(|k| block.time_s[k]).collect(),
            columns: block
                .columns
                .iter()
                .map(|c| picks.clone().map(|k| c[k]).collect())
                .collect(),
        }
    }

    /// Count in a block of `len` fine samples; returns the positions in it of the window's output
    /// samples.
    fn take_in(&mut self, len: usize) -> StepBy<Range<usize>> {
        let r = self.decimation as i64;
        let start = self.next_index;
        self.next_index += len as i64;
        let first = (start.max(0) + r - 1) / r;
        let end = ((self.next_index - 1).div_euclid(r) + 1)
            .min(self.outputs as i64)
            .max(first);
        ((first * r - start) as usize..(end * r - start) as usize).step_by(self.decimation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::signal::{Quantity, Signal};

    #[test]
    fn the_default_filter_passes_to_0_46_and_stops_from_0_54_of_the_output_rate() {
        // At 5× oversampling (30 kHz in, 6 kHz out): 100 dB is a gain of 1e-5. Kaiser's design
        // gives ripple and attenuation of the same size, so the pass band is flat to 1e-5. Fed
        // the mean over two fine periods, whose own response falls to 0.945 at the band's
        // edge, the filter and that mean together are as flat.
        for input in [
            AccelerationSampling::Instantaneous,
            AccelerationSampling::MeanOverTwoPeriods,
        ] {
            let f = AntiAliasingFilter::design(&AntiAliasing::default(), 5, input);
            let gain = |x: f64| match input {
                AccelerationSampling::Instantaneous => f.gain(x),
                AccelerationSampling::MeanOverTwoPeriods => {
                    f.gain(x) * mean_over_two_periods_gain(x)
                }
            };
            let (pass, stop) = (0.46 / 5.0, 0.54 / 5.0);
            for i in 0..=400 {
                let x = pass * i as f64 / 400.0;
                assert!(
                    (gain(x) - 1.0).abs() < 2e-5,
                    "{input:?}, pass band {x}: {}",
                    gain(x)
                );
            }
            for i in 0..=2000 {
                let x = stop + (0.5 - stop) * i as f64 / 2000.0;
                assert!(gain(x) < 2e-5, "{input:?}, stop band {x}: {}", gain(x));
            }
            // Kaiser's length for 100 dB over a 0.016-cycle transition: about 400 taps.
            assert!((380..420).contains(&f.taps.len()), "{}", f.taps.len());
        }
        let droop = mean_over_two_periods_gain(0.46 / 5.0);
        assert!((droop - 0.9455).abs() < 1e-3, "{droop}");
    }

    fn block(layout: &Arc<SignalLayout>, range: std::ops::Range<i64>, rate: f64) -> SignalBlock {
        let time_s: Vec<f64> = range.clone().map(|i| i as f64 / rate).collect();
        let tone = |t: f64, f: f64| (2.0 * PI * f * t).sin();
        SignalBlock {
            layout: layout.clone(),
            columns: vec![
                // A 1 kHz tone and a 13 kHz one, which at 6 kHz would fold to 1 kHz as well.
                time_s
                    .iter()
                    .map(|&t| tone(t, 1000.0) + tone(t, 13_000.0))
                    .collect(),
                time_s
                    .iter()
                    .map(|&t| tone(t, 1000.0) + tone(t, 13_000.0))
                    .collect(),
            ],
            time_s,
        }
    }

    #[test]
    fn the_sampler_removes_what_would_alias_keeps_the_band_in_phase_and_ignores_block_splits() {
        let layout = Arc::new(SignalLayout::new(vec![
            Signal::body("gear2", Quantity::LateralAcceleration),
            Signal::mesh("2-4", Quantity::MeshForce),
        ]));
        let rate = 30_000.0;
        let filter = AntiAliasingFilter::design(
            &AntiAliasing::default(),
            5,
            AccelerationSampling::Instantaneous,
        );
        let margin = filter.delay() as i64;
        let outputs = 600;
        let fine = block(&layout, -margin..5 * outputs as i64 + margin, rate);
        let mut whole = OutputSampler::new(&layout, 5, outputs, Some(filter.clone()));
        let all = whole.push(&fine);
        assert_eq!(all.len(), outputs);
        for (k, &t) in all.time_s.iter().enumerate() {
            assert!((t - k as f64 / 6000.0).abs() < 1e-12);
            // The filtered column is the 1 kHz tone alone, in phase (the delay compensated):
            // within the pass band's 2e-5 and the 13 kHz tone's stop-band 1e-5.
            let expected = (2.0 * PI * 1000.0 * t).sin();
            assert!((all.columns[0][k] - expected).abs() < 5e-5, "{k}");
            // The unfiltered column is sampled as it is, the alias included.
            assert_eq!(all.columns[1][k], fine.columns[1][5 * k + margin as usize]);
        }
        // The same stream in blocks of 7 and 1000 samples gives the same output.
        for size in [7, 1000] {
            let mut pieces = OutputSampler::new(&layout, 5, outputs, Some(filter.clone()));
            let mut out: Option<SignalBlock> = None;
            let mut start = -margin;
            while start < 5 * outputs as i64 + margin {
                let end = (start + size).min(5 * outputs as i64 + margin);
                let part = pieces.push(&block(&layout, start..end, rate));
                match &mut out {
                    Some(o) => o.append(&part),
                    None => out = Some(part),
                }
                start = end;
            }
            assert_eq!(out.unwrap(), all, "blocks of {size}");
        }
    }

    #[test]
    fn the_inner_loop_is_the_filter_sum() {
        let h = AntiAliasingFilter::design(
            &AntiAliasing::default(),
            5,
            AccelerationSampling::Instantaneous,
        )
        .taps;
        // An irregular window, so that a pairing error or a lost remainder shows.
        let window: Vec<f64> = (0..h.len())
            .map(|i| (0.37 * i as f64).sin() + 1e-3 * i as f64)
            .collect();
        let direct: f64 = h.iter().zip(&window).map(|(h, x)| h * x).sum();
        // Two summation orders of 403 terms of order 1: a few ulps of 1 apart.
        assert!((symmetric_dot(&h, &window) - direct).abs() < 1e-13);
    }

    #[test]
    fn without_a_filter_the_sampler_keeps_every_nth_sample() {
        let layout = Arc::new(SignalLayout::new(vec![Signal::body(
            "gear2",
            Quantity::LateralAcceleration,
        )]));
        let fine = SignalBlock {
            layout: layout.clone(),
            time_s: (0..20).map(f64::from).collect(),
            columns: vec![(0..20).map(f64::from).collect()],
        };
        let mut s = OutputSampler::new(&layout, 5, 4, None);
        assert_eq!(s.margin_samples(), 0);
        let out = s.push(&fine);
        assert_eq!(out.columns[0], vec![0.0, 5.0, 10.0, 15.0]);
    }
}
