//! The output sampling of a simulation, as a data acquisition system does it: the simulator's
//! fine grid taken down to the output rate, the chosen signals (the accelerations) through a
//! linear-phase anti-aliasing low-pass first ([`AntiAliasingFilter`]), the others sampled as they
//! are ([`OutputSampler`]). The filter's delay is compensated, so every output column stays on one
//! time base; the simulator supplies the fine samples the filter needs either side of the window
//! ([`crate::simulate::SimulationSettings::margin_samples`]).

use crate::simulate::{SignalBlock, SignalLayout};
use std::f64::consts::PI;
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
/// (Kaiser's formulas), unit gain at zero frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct AntiAliasingFilter {
    /// The 2D + 1 taps, symmetric about tap D.
    taps: Vec<f64>,
}

impl AntiAliasingFilter {
    /// The filter of `spec` for an output rate `decimation` times slower than its input.
    pub fn design(spec: &AntiAliasing, decimation: usize) -> Self {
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
                let sinc = if x == 0.0 {
                    2.0 * cutoff
                } else {
                    (2.0 * PI * cutoff * x).sin() / (PI * x)
                };
                let r = x / half as f64;
                sinc * bessel_i0(beta * (1.0 - r * r).max(0.0).sqrt()) / i0_beta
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

/// Σ h_i·(a_i + b_i) in eight interleaved partial sums, which the compiler keeps in vector
/// registers: the filter's inner loop.
#[inline]
fn symmetric_dot(h: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let mut lanes = [0.0f64; 8];
    let (h8, a8, b8) = (h.chunks_exact(8), a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = h8
        .remainder()
        .iter()
        .zip(a8.remainder().iter().zip(b8.remainder()))
        .map(|(h, (x, y))| h * (x + y))
        .sum();
    for (h, (x, y)) in h8.zip(a8.zip(b8)) {
        for l in 0..8 {
            lanes[l] += h[l] * (x[l] + y[l]);
        }
    }
    lanes.iter().sum::<f64>() + tail
}

/// The columns the filter replaces: the accelerations, when there is a filter.
fn filtered_columns(filter: &Option<AntiAliasingFilter>, layout: &SignalLayout) -> Vec<usize> {
    match filter {
        Some(_) => layout
            .names()
            .iter()
            .enumerate()
            .filter(|(_, n)| n.ends_with(".accel_lateral_g") || n.ends_with(".accel_vertical_g"))
            .map(|(i, _)| i)
            .collect(),
        None => Vec::new(),
    }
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
#[derive(Debug, Clone)]
pub struct OutputSampler {
    layout: Arc<SignalLayout>,
    decimation: usize,
    /// Output samples of the window.
    outputs: usize,
    filter: Option<AntiAliasingFilter>,
    /// Columns the filter replaces.
    filtered: Vec<usize>,
    /// The last N = 2D + 1 fine samples of each filtered column, column after column, each in
    /// two rings of 2N, oldest first and newest first, every sample written twice (at i and
    /// i + N) so that a window is one contiguous slice: the symmetric taps pair sample t of the
    /// one with sample t of the other.
    history: Vec<f64>,
    /// Where the next fine sample goes in the oldest-first rings.
    cursor: usize,
    /// Where the newest sample is in the newest-first rings.
    reverse_cursor: usize,
    /// Index of the next fine sample relative to the window's start (negative in the lead-in).
    next_index: i64,
    /// Output samples whose unfiltered columns are in, waiting for the filter: rows of the time
    /// then each column, in a ring of as many rows as can wait (D/decimation + 1).
    pending: Vec<f64>,
    /// The oldest waiting row, and how many wait.
    pending_head: usize,
    pending_count: usize,
    /// The filter's sums, one per filtered column.
    sums: Vec<f64>,
    emitted: usize,
}

impl OutputSampler {
    /// A sampler of blocks of `layout` keeping every `decimation`-th fine sample, `outputs` of
    /// them, with `filter` on the columns named `*.accel_lateral_g` and `*.accel_vertical_g`.
    pub fn new(
        layout: &Arc<SignalLayout>,
        decimation: usize,
        outputs: usize,
        filter: Option<AntiAliasingFilter>,
    ) -> Self {
        let filtered = filtered_columns(&filter, layout);
        let channels = filtered.len();
        let length = filter.as_ref().map_or(1, |f| f.taps.len());
        let delay = filter.as_ref().map_or(0, AntiAliasingFilter::delay);
        Self {
            layout: layout.clone(),
            decimation: decimation.max(1),
            outputs,
            history: vec![0.0; 4 * length * filtered.len()],
            filtered,
            filter,
            cursor: 0,
            reverse_cursor: 0,
            next_index: -(delay as i64),
            pending: vec![0.0; (delay / decimation.max(1) + 2) * (layout.names().len() + 1)],
            pending_head: 0,
            pending_count: 0,
            sums: vec![0.0; channels],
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
        let columns = self.layout.names().len();
        let expected = block.len() / self.decimation + 1;
        let mut out = SignalBlock {
            layout: self.layout.clone(),
            time_s: Vec::with_capacity(expected),
            columns: (0..columns).map(|_| Vec::with_capacity(expected)).collect(),
        };
        let delay = self.margin_samples() as i64;
        let r = self.decimation as i64;
        let channels = self.filtered.len();
        let length = self.history.len() / (4 * channels.max(1));
        let outputs = self.outputs;
        let is_output =
            |index: i64| index >= 0 && index % r == 0 && ((index / r) as usize) < outputs;
        for k in 0..block.len() {
            let i = self.next_index;
            self.next_index += 1;
            self.reverse_cursor = (self.reverse_cursor + length - 1) % length;
            for (c, &col) in self.filtered.iter().enumerate() {
                let x = block.columns[col][k];
                let rings = &mut self.history[4 * length * c..4 * length * (c + 1)];
                let (oldest_first, newest_first) = rings.split_at_mut(2 * length);
                oldest_first[self.cursor] = x;
                oldest_first[self.cursor + length] = x;
                newest_first[self.reverse_cursor] = x;
                newest_first[self.reverse_cursor + length] = x;
            }
            self.cursor = (self.cursor + 1) % length;
            let stride = columns + 1;
            let rows = self.pending.len() / stride;
            if is_output(i) {
                let at = (self.pending_head + self.pending_count) % rows * stride;
                let row = &mut self.pending[at..at + stride];
                row[0] = block.time_s[k];
                for (slot, column) in row[1..].iter_mut().zip(&block.columns) {
                    *slot = column[k];
                }
                self.pending_count += 1;
            }
            if !is_output(i - delay) {
                continue;
            }
            if let Some(filter) = &self.filter {
                // Each column's windows hold samples i − 2D … i: oldest first from the cursor on,
                // newest first from the reverse cursor on.
                let d = filter.delay();
                for (c, sum) in self.sums.iter_mut().enumerate() {
                    let rings = &self.history[4 * length * c..4 * length * (c + 1)];
                    let (oldest_first, newest_first) = rings.split_at(2 * length);
                    let early = &oldest_first[self.cursor..self.cursor + length];
                    let late = &newest_first[self.reverse_cursor..self.reverse_cursor + length];
                    *sum = filter.taps[d] * early[d]
                        + symmetric_dot(&filter.taps[..d], &early[..d], &late[..d]);
                }
            }
            assert!(
                self.pending_count > 0,
                "an output row is queued at its own index"
            );
            let at = self.pending_head * stride;
            let row = &mut self.pending[at..at + stride];
            for (&col, &sum) in self.filtered.iter().zip(&self.sums) {
                row[1 + col] = sum;
            }
            out.time_s.push(row[0]);
            for (column, &value) in out.columns.iter_mut().zip(&row[1..]) {
                column.push(value);
            }
            self.pending_head = (self.pending_head + 1) % rows;
            self.pending_count -= 1;
            self.emitted += 1;
        }
        out
    }

    /// Without a filter: every `decimation`-th sample of the window, with no lag.
    fn sample_as_is(&mut self, block: &SignalBlock) -> SignalBlock {
        let start = self.next_index;
        self.next_index += block.len() as i64;
        let r = self.decimation as i64;
        // The first sample of the block whose index is a multiple of the decimation.
        let first = (r - start.rem_euclid(r)) % r;
        let limit = (self.outputs - self.emitted) as i64;
        let picks: Vec<usize> = (first..block.len() as i64)
            .step_by(self.decimation)
            .filter(|&k| start + k >= 0)
            .take(limit.max(0) as usize)
            .map(|k| k as usize)
            .collect();
        self.emitted += picks.len();
        if self.decimation == 1 && picks.len() == block.len() {
            return block.clone();
        }
        SignalBlock {
            layout: self.layout.clone(),
            time_s: picks.iter().map(|&k| block.time_s[k]).collect(),
            columns: block
                .columns
                .iter()
                .map(|c| picks.iter().map(|&k| c[k]).collect())
                .collect(),
        }
    }

    /// Output samples emitted so far.
    pub fn emitted(&self) -> usize {
        self.emitted
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_filter_passes_to_0_46_and_stops_from_0_54_of_the_output_rate() {
        // At 5× oversampling (30 kHz in, 6 kHz out): 100 dB is a gain of 1e-5. Kaiser's design
        // gives ripple and attenuation of the same size, so the pass band is flat to 1e-5.
        let f = AntiAliasingFilter::design(&AntiAliasing::default(), 5);
        let (pass, stop) = (0.46 / 5.0, 0.54 / 5.0);
        for i in 0..=400 {
            let x = pass * i as f64 / 400.0;
            assert!(
                (f.gain(x) - 1.0).abs() < 2e-5,
                "pass band {x}: {}",
                f.gain(x)
            );
        }
        for i in 0..=2000 {
            let x = stop + (0.5 - stop) * i as f64 / 2000.0;
            assert!(f.gain(x) < 2e-5, "stop band {x}: {}", f.gain(x));
        }
        // Kaiser's length for 100 dB over a 0.016-cycle transition: about 400 taps.
        assert!((380..420).contains(&f.taps.len()), "{}", f.taps.len());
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
            "gear2.accel_lateral_g".into(),
            "mesh2-4.force_n".into(),
        ]));
        let rate = 30_000.0;
        let filter = AntiAliasingFilter::design(&AntiAliasing::default(), 5);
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
    fn without_a_filter_the_sampler_keeps_every_nth_sample() {
        let layout = Arc::new(SignalLayout::new(vec!["gear2.accel_lateral_g".into()]));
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
