//! k(φ) and the friction direction over one mesh period as tables for the integrator's inner loop:
//! the [`PhaseGrid`] their nodes sit on, cut at the jumps, and the secant curve's
//! [`MeshPhaseTable`].

use crate::dynamics::mesh_stiffness::{fractional_part, MeshConditions, MeshState, MeshStiffness};

/// Table intervals per mesh period of a [`MeshPhaseTable`]: 768, shared by its segments. A
/// segment spans at most one period, about 500 of the 513-point path table's intervals; 256
/// intervals per third of a period keep the second interpolation's error below 1e-5 of k, and
/// resolve the regularised friction's passage through the pitch point over some 30 intervals.
const PHASE_TABLE_INTERVALS: usize = 768;

/// Where the nodes of a table over one mesh period sit: the period cut at the jumps of what it
/// tabulates into up to three segments, each sampled uniformly, so a lookup is two comparisons
/// and one interpolation and every jump stays sharp.
#[derive(Debug, Clone)]
pub(crate) struct PhaseGrid {
    /// Start phase of each segment, ascending from 0; unused segments start at +∞.
    start: [f64; 3],
    /// Table intervals per unit phase in each segment.
    scale: [f64; 3],
    /// Index of each segment's first node.
    first_node: [usize; 3],
    /// Intervals of each segment.
    intervals: [usize; 3],
    jumps: Vec<f64>,
}

impl PhaseGrid {
    /// The grid for a table that jumps at `jumps`, and the phase of each of its nodes. The end
    /// nodes sit a billionth of the segment inside it, so that each takes the one-sided limit of
    /// its own segment at a jump.
    pub(crate) fn new(jumps: Vec<f64>) -> (Self, Vec<f64>) {
        let mut breaks: Vec<f64> = vec![0.0];
        breaks.extend(&jumps);
        breaks.push(1.0);
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        let mut grid = Self {
            start: [f64::INFINITY; 3],
            scale: [0.0; 3],
            first_node: [0; 3],
            intervals: [1; 3],
            jumps,
        };
        let mut phases = Vec::new();
        for (i, w) in breaks.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            let n = ((PHASE_TABLE_INTERVALS as f64 * (b - a)).round() as usize).max(16);
            grid.start[i] = a;
            grid.scale[i] = n as f64 / (b - a);
            grid.first_node[i] = phases.len();
            grid.intervals[i] = n;
            let inset = 1e-9 * (b - a);
            phases.extend(
                (0..=n).map(|j| (a + (b - a) * j as f64 / n as f64).clamp(a + inset, b - inset)),
            );
        }
        (grid, phases)
    }

    /// The node at or before mesh phase `phase` (any real number; its fractional part is used)
    /// and the weight of the node after it.
    #[inline(always)]
    pub(crate) fn locate(&self, phase: f64) -> (usize, f64) {
        let f = fractional_part(phase);
        let segment = usize::from(f >= self.start[1]) + usize::from(f >= self.start[2]);
        let u = (f - self.start[segment]) * self.scale[segment];
        let i = (u as usize).min(self.intervals[segment] - 1);
        (self.first_node[segment] + i, u - i as f64)
    }

    /// The phases where the table jumps.
    pub(crate) fn jump_phases(&self) -> &[f64] {
        &self.jumps
    }
}

/// k(φ) and the friction direction over one mesh period, for the integrator's inner loop, where
/// [`MeshStiffness::state_at`] is too slow: sampled from `state_at` on a [`PhaseGrid`] and
/// interpolated linearly.
#[derive(Debug, Clone)]
pub struct MeshPhaseTable {
    grid: PhaseGrid,
    /// (stiffness, friction direction, friction arm) at each node: one lookup reads its two
    /// nodes' values from one or two cache lines.
    nodes: Vec<[f64; 3]>,
}

impl MeshPhaseTable {
    /// Sample `mesh` under `conditions`, segment by segment between its jumps.
    pub fn new(mesh: &MeshStiffness, conditions: &MeshConditions) -> Self {
        let (grid, phases) = PhaseGrid::new(mesh.jump_phases(conditions));
        let nodes = phases
            .iter()
            .map(|&phase| {
                let state = mesh.state_at(phase, conditions);
                [
                    state.stiffness_n_per_m,
                    state.friction_direction,
                    state.friction_arm_m,
                ]
            })
            .collect();
        Self { grid, nodes }
    }

    /// The state at mesh phase `phase` (any real number; its fractional part is used).
    #[inline]
    pub fn state_at(&self, phase: f64) -> MeshState {
        let (node, w) = self.grid.locate(phase);
        let (a, b) = (&self.nodes[node], &self.nodes[node + 1]);
        let lerp = |i: usize| a[i] + w * (b[i] - a[i]);
        MeshState {
            stiffness_n_per_m: lerp(0),
            friction_direction: lerp(1),
            friction_arm_m: lerp(2),
        }
    }

    /// The phases where the table jumps (none for a loaded mesh with regularised friction).
    pub fn jump_phases(&self) -> &[f64] {
        self.grid.jump_phases()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::gear::{pair_22_41, GearMaterial};
    use approx::assert_relative_eq;

    #[test]
    fn phase_table_matches_the_exact_sum_and_keeps_the_jumps_sharp() {
        let mesh = MeshStiffness::new(&pair_22_41(), &GearMaterial::default());
        let table = MeshPhaseTable::new(&mesh, &MeshConditions::UNLOADED);
        // Away from the jumps the two agree to the second interpolation's error, 1e-5 of k.
        let mut worst: f64 = 0.0;
        for i in 0..997 {
            let phase = (i as f64 + 0.5) / 997.0;
            let (a, b) = (
                table.state_at(phase),
                mesh.state_at(phase, &MeshConditions::UNLOADED),
            );
            worst = worst.max((a.stiffness_n_per_m / b.stiffness_n_per_m - 1.0).abs());
            assert!(
                (a.friction_direction - b.friction_direction).abs() < 1e-4,
                "{phase}"
            );
            // The arm is the direction's sum weighted by positions up to T1T2: the same 1e-4.
            let length = mesh.line_of_action_length_m();
            assert!(
                (a.friction_arm_m - b.friction_arm_m).abs() < 1e-4 * length,
                "{phase}"
            );
        }
        assert!(worst < 1e-5, "{worst}");
        // A millionth of a period either side of each jump, each side has its own value.
        for &jump in &mesh.jump_phases(&MeshConditions::UNLOADED) {
            for side in [-1e-6, 1e-6] {
                let phase = jump + side;
                let (a, b) = (
                    table.state_at(phase),
                    mesh.state_at(phase, &MeshConditions::UNLOADED),
                );
                assert_relative_eq!(
                    a.stiffness_n_per_m,
                    b.stiffness_n_per_m,
                    max_relative = 1e-4
                );
                assert!((a.friction_direction - b.friction_direction).abs() < 1e-3);
            }
        }
    }
}
