//! The load spectra a design review reads, in memory bounded by the signals' range, not their
//! length: the time-at-level distribution of a signal ([`LevelDistribution`]), the from-to
//! rainflow matrix of a signal ([`FromToCounts`]), and the stage that keeps them for the PTO
//! torque and the engaged pair's mesh force ([`LoadSpectrumStage`]).

use ptolife_stages::dynamics::signal::{
    MissingSignal, Quantity, Signal, SignalBlock, SignalLayout,
};
use ptolife_stages::fatigue::from_to::FromToMatrix;
use ptolife_stages::fatigue::rainflow::RainflowCounter;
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

/// Rainflow cycles of a signal counted as they close and kept as a from-to matrix with classes of
/// one width, anchored at zero: the residue stack and the occupied cells are all it holds.
#[derive(Debug, Clone)]
pub struct FromToCounts {
    counter: RainflowCounter,
    matrix: FromToMatrix,
}

impl FromToCounts {
    /// Cycles by `method`, binned at `width`; reversals smaller than `width`/2 are not turning
    /// points (they could not move a cycle by a bin).
    pub fn new(method: RainflowMethod, width: f64) -> Self {
        Self {
            counter: RainflowCounter::new(method, 0.5 * width),
            matrix: FromToMatrix::new(width),
        }
    }

    /// Take in samples.
    pub fn push(&mut self, samples: &[f64]) {
        let matrix = &mut self.matrix;
        self.counter.push(samples, &mut |c| {
            matrix.add(c.from.value, c.to.value, c.count)
        });
    }

    /// Close the residue by `policy`: the matrix.
    pub fn finish(mut self, policy: ResiduePolicy) -> FromToMatrix {
        let matrix = &mut self.matrix;
        self.counter.finish(policy, &mut |c| {
            matrix.add(c.from.value, c.to.value, c.count)
        });
        self.matrix
    }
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
    /// PTO torque cycles \[N·m\].
    pub torque_from_to: FromToMatrix,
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
        let total: f64 = one.cells().map(|c| c.count).sum();
        let expected: f64 = all.cycles.iter().map(|c| c.count).sum();
        assert_eq!(total, expected);
    }
}
