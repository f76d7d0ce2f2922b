//! The rainflow matrix: cycles counted as from-to pairs in classes of one width anchored at zero
//! ([`FromToMatrix`]), kept sparse so that its memory is bounded by the range of the signal, not
//! its length. The one binning of from-to counts: the load spectra's, the report's and the
//! recording's matrices are all made here.

use crate::fatigue::rainflow::RainflowCycle;
use std::collections::BTreeMap;

/// One occupied cell of a [`FromToMatrix`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FromToCell {
    /// Lower edge of the class the cycles start in.
    pub from_lower: f64,
    /// Lower edge of the class they turn in.
    pub to_lower: f64,
    /// The classes' width.
    pub width: f64,
    /// Cycles in the cell (full cycles count 1, half cycles 0.5).
    pub count: f64,
}

/// Cycle counts by the class `[i·w, (i+1)·w)` of their start and of their turning point, in the
/// unit of the values added; with a class limit, values at or above the top fall in the last
/// class (the peak of a matrix scaled to its peak lies on the top edge).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FromToMatrix {
    width: f64,
    /// Classes from zero, when the matrix is scaled to a peak.
    classes: Option<i64>,
    counts: BTreeMap<(i64, i64), f64>,
}

impl FromToMatrix {
    /// An empty matrix of classes of `width`, unbounded.
    pub fn new(width: f64) -> Self {
        Self {
            width,
            classes: None,
            counts: BTreeMap::new(),
        }
    }

    /// The matrix of `cycles` (their values times `scale`) in `classes` classes from zero to the
    /// largest value; empty when no value is above zero.
    pub fn to_peak(cycles: &[RainflowCycle], scale: f64, classes: u32) -> Self {
        let peak = cycles
            .iter()
            .map(|c| c.from.value.max(c.to.value))
            .fold(0.0, f64::max)
            * scale;
        let mut m = Self {
            width: peak / f64::from(classes),
            classes: Some(i64::from(classes)),
            counts: BTreeMap::new(),
        };
        if peak > 0.0 {
            for c in cycles {
                m.add(c.from.value * scale, c.to.value * scale, c.count);
            }
        }
        m
    }

    /// Count `count` cycles from `from` to `to`.
    pub fn add(&mut self, from: f64, to: f64, count: f64) {
        let class = |x: f64| {
            let i = (x / self.width).floor() as i64;
            self.classes.map_or(i, |n| i.min(n - 1))
        };
        *self.counts.entry((class(from), class(to))).or_insert(0.0) += count;
    }

    /// The classes' width.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Whether no cycle is counted.
    pub fn is_empty(&self) -> bool {
        self.counts.is_empty()
    }

    /// Every occupied cell, by rising from class, then to class.
    pub fn cells(&self) -> impl Iterator<Item = FromToCell> + '_ {
        self.counts.iter().map(|(&(f, t), &count)| FromToCell {
            from_lower: f as f64 * self.width,
            to_lower: t as f64 * self.width,
            width: self.width,
            count,
        })
    }

    /// The counts as a dense square array from class 0 to the highest occupied class,
    /// `[from][to]`; classes below zero are not in it.
    pub fn dense(&self) -> Vec<Vec<f64>> {
        let size = self
            .counts
            .keys()
            .map(|&(f, t)| f.max(t) + 1)
            .max()
            .unwrap_or(0)
            .max(0) as usize;
        let mut out = vec![vec![0.0; size]; size];
        for (&(f, t), &n) in &self.counts {
            if f >= 0 && t >= 0 {
                out[f as usize][t as usize] += n;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fatigue::rainflow::count_cycles;
    use crate::fatigue::vocabulary::{RainflowMethod, ResiduePolicy};

    #[test]
    fn cycles_fall_in_the_classes_of_their_start_and_turning_point() {
        let mut m = FromToMatrix::new(10.0);
        m.add(5.0, 25.0, 1.0);
        m.add(9.9, 20.0, 0.5);
        m.add(-3.0, 0.0, 1.0);
        let cells: Vec<FromToCell> = m.cells().collect();
        assert_eq!(cells.len(), 2);
        assert_eq!(
            (cells[0].from_lower, cells[0].to_lower, cells[0].count),
            (-10.0, 0.0, 1.0)
        );
        assert_eq!(
            (cells[1].from_lower, cells[1].to_lower, cells[1].count),
            (0.0, 20.0, 1.5)
        );
        let dense = m.dense();
        assert_eq!(dense.len(), 3);
        assert_eq!(dense[0][2], 1.5);
    }

    #[test]
    fn a_matrix_to_its_peak_has_the_peak_in_its_last_class() {
        let signal = [0.0, 40e6, 10e6, 30e6, 0.0];
        let count = count_cycles(&signal, RainflowMethod::FourPoint, 0.0, ResiduePolicy::Half);
        let m = FromToMatrix::to_peak(&count.cycles, 1e-6, 40);
        assert_eq!(m.width(), 1.0);
        assert!(m.cells().all(|c| c.from_lower < 40.0 && c.to_lower < 40.0));
        let total: f64 = m.cells().map(|c| c.count).sum();
        let counted: f64 = count.cycles.iter().map(|c| c.count).sum();
        assert_eq!(total, counted);
        assert!(m
            .cells()
            .any(|c| c.to_lower == 39.0 || c.from_lower == 39.0));
        assert!(FromToMatrix::to_peak(&[], 1e-6, 40).is_empty());
    }
}
