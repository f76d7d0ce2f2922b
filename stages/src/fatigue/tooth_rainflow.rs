//! The `rainflow` stage over the teeth of a mode's stress histories ([`ToothRainflow`]: one
//! streaming counter per tooth of each gear's root and flanks) and what it keeps of the cycles ([`CycleRecording`]:
//! every cycle, or counts in stress-range bins), as pyLife splits detection from recording.

use crate::fatigue::rainflow::{RainflowCounter, RainflowCycle};
use crate::fatigue::tooth_stress::ToothSample;
use crate::fatigue::vocabulary::{RainflowMethod, ResiduePolicy};

/// What the rainflow stage keeps of each tooth's cycles (pyLife's split: the counter finds
/// cycles, the recording decides what is kept of them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CycleRecording {
    /// Every cycle with its range, mean and sample indices: memory grows with the run.
    All,
    /// Counts in stress-range bins of `width_pa`, each cycle rated at its bin's centre: memory
    /// bounded by the largest range over the width, whatever the run's length.
    Binned {
        /// Bin width \[Pa\].
        width_pa: f64,
    },
}

/// Cycle counts of one tooth in stress-range bins `[i·w, (i+1)·w)`, closed cycles and the
/// residue's apart, as half-cycle counts in a dense array: 8 bytes per bin up to the largest
/// range seen (120 kB per tooth at 0.1 MPa bins up to 1500 MPa), whatever the run's length.
/// Counts are exact up to 2³¹ cycles per bin, beyond a thousand hours of any tooth.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RangeBins {
    width_pa: f64,
    /// Per bin: (closed, residue) half cycles.
    half_counts: Vec<(u32, u32)>,
    max_range_pa: f64,
}

impl RangeBins {
    fn new(width_pa: f64) -> Self {
        Self {
            width_pa,
            ..Self::default()
        }
    }

    fn add(&mut self, cycle: &RainflowCycle) {
        let bin = (cycle.range / self.width_pa) as usize;
        if bin >= self.half_counts.len() {
            self.half_counts.resize(bin + 1, (0, 0));
        }
        // A cycle counts 1 or ½ (the half policy's residue): an exact number of half cycles.
        let halves = (2.0 * cycle.count).round() as u32;
        let entry = &mut self.half_counts[bin];
        if cycle.from_residue {
            entry.1 += halves;
        } else {
            entry.0 += halves;
        }
        self.max_range_pa = self.max_range_pa.max(cycle.range);
    }

    /// Bin width \[Pa\].
    pub fn width_pa(&self) -> f64 {
        self.width_pa
    }

    /// (lower edge \[Pa\], closed count, residue count) of every bin that holds a cycle, by
    /// rising range.
    pub fn bins(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        self.half_counts
            .iter()
            .enumerate()
            .filter(|(_, &(closed, residue))| closed + residue > 0)
            .map(|(i, &(closed, residue))| {
                (
                    i as f64 * self.width_pa,
                    0.5 * f64::from(closed),
                    0.5 * f64::from(residue),
                )
            })
    }

    /// Bins allocated: the memory the tooth takes, 8 bytes each.
    pub fn len(&self) -> usize {
        self.half_counts.len()
    }

    /// Whether no bin is allocated (no cycle was recorded).
    pub fn is_empty(&self) -> bool {
        self.half_counts.is_empty()
    }
}

/// The cycles of one tooth as recorded.
#[derive(Debug, Clone, PartialEq)]
enum ToothRecord {
    All(Vec<RainflowCycle>),
    Binned(RangeBins),
}

impl ToothRecord {
    fn new(recording: CycleRecording) -> Self {
        match recording {
            CycleRecording::All => ToothRecord::All(Vec::new()),
            CycleRecording::Binned { width_pa } => ToothRecord::Binned(RangeBins::new(width_pa)),
        }
    }

    #[inline]
    fn add(&mut self, cycle: RainflowCycle) {
        match self {
            ToothRecord::All(cycles) => cycles.push(cycle),
            ToothRecord::Binned(bins) => bins.add(&cycle),
        }
    }
}

/// The rainflow stage of the teeth: every [`ToothSample`] goes to its tooth's counter, and each
/// cycle is recorded with its tooth.
#[derive(Debug, Clone)]
pub struct ToothRainflow {
    /// `[history][tooth]`.
    counters: Vec<Vec<RainflowCounter>>,
    records: Vec<Vec<ToothRecord>>,
}

impl ToothRainflow {
    /// Counters for the `teeth` of each history by `method`, with each history's turning-point
    /// gate `hysteresis_pa` \[Pa\], recording as `recording` says.
    pub fn new(
        teeth: &[u32],
        method: RainflowMethod,
        hysteresis_pa: &[f64],
        recording: CycleRecording,
    ) -> Self {
        Self {
            counters: teeth
                .iter()
                .zip(hysteresis_pa)
                .map(|(&z, &h)| (0..z).map(|_| RainflowCounter::new(method, h)).collect())
                .collect(),
            records: teeth
                .iter()
                .map(|&z| vec![ToothRecord::new(recording); z as usize])
                .collect(),
        }
    }

    /// Take in one tooth sample.
    #[inline]
    pub fn push(&mut self, sample: ToothSample) {
        let (h, t) = (sample.history as usize, sample.tooth as usize);
        let record = &mut self.records[h][t];
        self.counters[h][t].push_at(sample.index, sample.stress_pa, &mut |c| record.add(c));
    }

    /// Close every counter with the residue `policy`.
    pub fn finish(self, policy: ResiduePolicy) -> ToothCycles {
        let Self {
            counters,
            mut records,
        } = self;
        for (h, per_history) in counters.into_iter().enumerate() {
            for (t, counter) in per_history.into_iter().enumerate() {
                let record = &mut records[h][t];
                counter.finish(policy, &mut |c| record.add(c));
            }
        }
        ToothCycles { records, policy }
    }
}

/// The counted cycles of every tooth, as recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct ToothCycles {
    records: Vec<Vec<ToothRecord>>,
    /// The residue policy the cycles were closed with.
    pub policy: ResiduePolicy,
}

impl ToothCycles {
    /// Teeth of history `history`.
    pub fn teeth(&self, history: usize) -> u32 {
        self.records[history].len() as u32
    }

    fn record(&self, history: usize, tooth: u32) -> &ToothRecord {
        &self.records[history][tooth as usize]
    }

    /// Every cycle of one tooth, closed ones first, then the residue's; `None` when binned.
    pub fn all(&self, history: usize, tooth: u32) -> Option<&[RainflowCycle]> {
        match self.record(history, tooth) {
            ToothRecord::All(cycles) => Some(cycles),
            ToothRecord::Binned(_) => None,
        }
    }

    /// The bins of one tooth; `None` when every cycle is kept.
    pub fn bins(&self, history: usize, tooth: u32) -> Option<&RangeBins> {
        match self.record(history, tooth) {
            ToothRecord::All(_) => None,
            ToothRecord::Binned(bins) => Some(bins),
        }
    }

    /// (stress range \[Pa\], count) of one tooth, binned cycles at their bin's centre; with
    /// `residue_only`, of the residue's cycles alone.
    pub fn spectrum(&self, history: usize, tooth: u32, residue_only: bool) -> Vec<(f64, f64)> {
        match self.record(history, tooth) {
            ToothRecord::All(cycles) => cycles
                .iter()
                .filter(|c| !residue_only || c.from_residue)
                .map(|c| (c.range, c.count))
                .collect(),
            ToothRecord::Binned(bins) => bins
                .bins()
                .map(|(lower, closed, residue)| {
                    let count = if residue_only {
                        residue
                    } else {
                        closed + residue
                    };
                    (lower + 0.5 * bins.width_pa, count)
                })
                .filter(|&(_, n)| n > 0.0)
                .collect(),
        }
    }

    /// Cycles counted on one tooth (full cycles count 1, half cycles 0.5).
    pub fn count(&self, history: usize, tooth: u32) -> f64 {
        self.spectrum(history, tooth, false)
            .iter()
            .fold(0.0, |n, &(_, c)| n + c)
    }

    /// The largest stress range on one tooth, exact in both recordings \[Pa\].
    pub fn max_range_pa(&self, history: usize, tooth: u32) -> f64 {
        match self.record(history, tooth) {
            ToothRecord::All(cycles) => cycles.iter().map(|c| c.range).fold(0.0, f64::max),
            ToothRecord::Binned(bins) => bins.max_range_pa,
        }
    }
}
