//! The load spectra a design review reads, in memory bounded by the signals' range, not their
//! length: the time-at-level distribution of a signal ([`LevelDistribution`]), the from-to
//! rainflow matrix of a signal ([`FromToCounts`]), the cumulative stress spectrum of a tooth
//! ([`cumulative_spectrum`]), and the stage that keeps them for PTO torque and mesh force
//! ([`LoadSpectrumStage`]).

use ptolife_stages::dynamics::signal::{
    MissingSignal, Quantity, Signal, SignalBlock, SignalLayout,
};
use ptolife_stages::fatigue::rainflow::{RainflowCounter, RainflowCycle};
use ptolife_stages::fatigue::vocabulary::{RainflowMethod, ResiduePolicy};
use std::collections::BTreeMap;

/// Samples per level bin `[i·w, (i+1)·w)`, bins anchored at zero so that any split of the signal
/// gives the same bins.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelDistribution {
    width: f64,
    counts: BTreeMap<i64, u64>,
}

impl LevelDistribution {
    /// Bins of `width` (in the signal's unit).
    pub fn new(width: f64) -> Self {
        Self {
            width,
            counts: BTreeMap::new(),
        }
    }

    /// Take in samples.
    pub fn push(&mut self, samples: &[f64]) {
        for &x in samples {
            *self
                .counts
                .entry((x / self.width).floor() as i64)
                .or_insert(0) += 1;
        }
    }

    /// (lower edge, upper edge, samples) of every bin that holds a sample, by rising level.
    pub fn bins(&self) -> impl Iterator<Item = (f64, f64, u64)> + '_ {
        self.counts.iter().map(|(&i, &n)| {
            let lower = i as f64 * self.width;
            (lower, lower + self.width, n)
        })
    }
}

/// Rainflow cycles of a signal counted as they close and kept as from-to counts in bins of one
/// width, anchored at zero: the residue stack and the occupied bins are all it holds.
#[derive(Debug, Clone)]
pub struct FromToCounts {
    width: f64,
    counter: RainflowCounter,
    counts: BTreeMap<(i64, i64), f64>,
}

impl FromToCounts {
    /// Cycles by `method`, binned at `width`; reversals smaller than `width`/2 are not turning
    /// points (they could not move a cycle by a bin).
    pub fn new(method: RainflowMethod, width: f64) -> Self {
        Self {
            width,
            counter: RainflowCounter::new(method, 0.5 * width),
            counts: BTreeMap::new(),
        }
    }

    fn add(counts: &mut BTreeMap<(i64, i64), f64>, width: f64, c: RainflowCycle) {
        let bin = |x: f64| (x / width).floor() as i64;
        *counts
            .entry((bin(c.from.value), bin(c.to.value)))
            .or_insert(0.0) += c.count;
    }

    /// Take in samples.
    pub fn push(&mut self, samples: &[f64]) {
        let (counts, width) = (&mut self.counts, self.width);
        self.counter
            .push(samples, &mut |c| Self::add(counts, width, c));
    }

    /// Close the residue by `policy`; (from lower edge, to lower edge, width, count) of every
    /// occupied bin.
    pub fn finish(mut self, policy: ResiduePolicy) -> Vec<(f64, f64, f64, f64)> {
        let (counts, width) = (&mut self.counts, self.width);
        self.counter
            .finish(policy, &mut |c| Self::add(counts, width, c));
        self.counts
            .iter()
            .map(|(&(f, t), &n)| (f as f64 * width, t as f64 * width, width, n))
            .collect()
    }
}

/// Cumulative stress spectrum: at each of `levels` rising stress ranges, the cycles with a range
/// of at least that level (the ISO 6336-6 / FKM presentation, counts falling with the level).
pub fn cumulative_spectrum(spectrum: &[(f64, f64)], levels: &[f64]) -> Vec<f64> {
    let mut sorted: Vec<(f64, f64)> = spectrum.to_vec();
    sorted.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out = vec![0.0; levels.len()];
    let mut above = 0.0;
    let mut next = 0;
    for (i, &level) in levels.iter().enumerate().rev() {
        while next < sorted.len() && sorted[next].0 >= level {
            above += sorted[next].1;
            next += 1;
        }
        out[i] = above;
    }
    out
}

/// Classes of the cumulative stress spectra the tables and the report show: levels in equal steps
/// from zero to the largest range, one more level than classes.
pub const CUMULATIVE_CLASSES: u32 = 64;

/// The cumulative spectrum of `spectrum` ((stress range \[Pa\], count) pairs), each count times
/// `scale`, at the [`CUMULATIVE_CLASSES`] + 1 levels from zero to its largest range: (level
/// \[MPa\], cycles with at least that range).
pub fn cumulative_levels_mpa(spectrum: &[(f64, f64)], scale: f64) -> Vec<(f64, f64)> {
    let top = spectrum.iter().map(|s| s.0).fold(0.0, f64::max) * 1e-6;
    let levels: Vec<f64> = (0..=CUMULATIVE_CLASSES)
        .map(|i| top * f64::from(i) / f64::from(CUMULATIVE_CLASSES))
        .collect();
    let mpa: Vec<(f64, f64)> = spectrum
        .iter()
        .map(|&(s, n)| (s * 1e-6, n * scale))
        .collect();
    let counts = cumulative_spectrum(&mpa, &levels);
    levels.into_iter().zip(counts).collect()
}

/// Bin width of the load spectra as a fraction of the signal's nominal value: 2 %, fine enough
/// for the 20–40 classes a rainflow matrix is read in, coarse enough to keep a from-to matrix of
/// a ±100 % load within 10⁴ cells.
pub const SPECTRUM_BIN_SHARE: f64 = 0.02;

/// The spectra of one drive mode: time at level of the PTO torque and of the engaged pair's mesh
/// force, and the from-to rainflow matrix of the PTO torque.
#[derive(Debug, Clone)]
pub struct LoadSpectrumStage {
    torque_column: usize,
    force_column: usize,
    /// The PTO torque's time at level.
    pub torque_levels: LevelDistribution,
    /// The mesh force's time at level.
    pub force_levels: LevelDistribution,
    torque_cycles: FromToCounts,
}

impl LoadSpectrumStage {
    /// The stage over the load torque and the mesh force `force` of `layout`, binned at
    /// [`SPECTRUM_BIN_SHARE`] of `torque_nm` and `force_n`.
    pub fn new(
        layout: &SignalLayout,
        force: &Signal,
        torque_nm: f64,
        force_n: f64,
        method: RainflowMethod,
    ) -> Result<Self, MissingSignal> {
        let torque_width = SPECTRUM_BIN_SHARE * torque_nm.abs().max(1.0);
        let force_width = SPECTRUM_BIN_SHARE * force_n.abs().max(1.0);
        Ok(Self {
            torque_column: layout.index(&Signal::excitation(Quantity::LoadTorque))?,
            force_column: layout.index(force)?,
            torque_levels: LevelDistribution::new(torque_width),
            force_levels: LevelDistribution::new(force_width),
            torque_cycles: FromToCounts::new(method, torque_width),
        })
    }

    /// Take in one block of output samples.
    pub fn push(&mut self, block: &SignalBlock) {
        let torque = &block.columns[self.torque_column];
        self.torque_levels.push(torque);
        self.torque_cycles.push(torque);
        self.force_levels.push(&block.columns[self.force_column]);
    }

    /// The PTO torque's from-to matrix, its residue closed by `policy`.
    pub fn finish(self, policy: ResiduePolicy) -> LoadSpectra {
        LoadSpectra {
            torque_levels: self.torque_levels,
            force_levels: self.force_levels,
            torque_from_to: self.torque_cycles.finish(policy),
        }
    }
}

/// What [`LoadSpectrumStage`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadSpectra {
    /// PTO torque, samples per level \[N·m\].
    pub torque_levels: LevelDistribution,
    /// Mesh force, samples per level \[N\].
    pub force_levels: LevelDistribution,
    /// PTO torque cycles: (from lower edge, to lower edge, bin width, count) \[N·m\].
    pub torque_from_to: Vec<(f64, f64, f64, f64)>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use ptolife_stages::fatigue::rainflow::count_cycles;

    #[test]
    fn levels_count_every_sample_once_in_its_bin() {
        let mut d = LevelDistribution::new(10.0);
        d.push(&[-5.0, 0.0, 9.99, 10.0, 25.0]);
        d.push(&[25.0]);
        let bins: Vec<_> = d.bins().collect();
        assert_eq!(
            bins,
            vec![
                (-10.0, 0.0, 1),
                (0.0, 10.0, 2),
                (10.0, 20.0, 1),
                (20.0, 30.0, 2)
            ]
        );
    }

    #[test]
    fn from_to_counts_are_the_binned_cycles_whatever_the_blocks() {
        let signal: Vec<f64> = (0..20_000)
            .map(|i| {
                let t = i as f64 * 1e-3;
                100.0 * (7.0 * t).sin() + 37.0 * (53.0 * t).sin() + 11.0 * (211.0 * t).cos()
            })
            .collect();
        let width = 5.0;
        let mut one = FromToCounts::new(RainflowMethod::FourPoint, width);
        one.push(&signal);
        let one = one.finish(ResiduePolicy::Half);
        let mut many = FromToCounts::new(RainflowMethod::FourPoint, width);
        for part in signal.chunks(733) {
            many.push(part);
        }
        assert_eq!(many.finish(ResiduePolicy::Half), one);
        // The same cycles as the whole-signal count with the same gate, binned.
        let all = count_cycles(
            &signal,
            RainflowMethod::FourPoint,
            0.5 * width,
            ResiduePolicy::Half,
        );
        let total: f64 = one.iter().map(|b| b.3).sum();
        let expected: f64 = all.cycles.iter().map(|c| c.count).sum();
        assert_eq!(total, expected);
    }

    #[test]
    fn the_cumulative_spectrum_counts_ranges_at_or_above_each_level() {
        let spectrum = [(100.0, 1.0), (50.0, 2.0), (50.0, 0.5), (10.0, 4.0)];
        let levels = [0.0, 10.0, 50.0, 75.0, 100.0, 150.0];
        assert_eq!(
            cumulative_spectrum(&spectrum, &levels),
            vec![7.5, 7.5, 3.5, 1.0, 1.0, 0.0]
        );
    }
}
