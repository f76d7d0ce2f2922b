//! What a plan will write, in bytes, estimated before it runs from what it asks for — the
//! signals, the cycles, the recording, the tables and the report — so that a run whose output
//! cannot fit on its file system is refused at its start, not after its last case.
//!
//! The signals and the recording are counted (values × their size on disk); the cycles depend on
//! the dynamics (how many small cycles ride on each tooth's engagement), so they are counted per
//! engagement at a rate measured on the paper's sweep and its rotary-tiller record, taken at the
//! top of what was measured: the estimate errs high, by about a tenth on the default sweep and
//! by about half on the 540 position alone, whose engagements carry fewer small cycles.

use super::{CycleRecording, Plan, RecordingSink};
use crate::recording::{recorded_points, recorded_series, BYTES_PER_POINT};
use ptolife_stages::dynamics::signal::SignalLayout;

/// `cycles/` with every cycle kept, per engagement of a tooth, per gear and failure mode: the
/// paper's 24 modes give 82–133 bytes (4.2–6.6 cycles of 15–20 bytes each in zstd Parquet), the
/// rotary-tiller record's mode 120.
const CYCLE_BYTES_PER_ENGAGEMENT: f64 = 135.0;

/// `cycles/` with the cycles binned: occupied 0.1 MPa range bins per tooth and failure mode. The
/// paper's modes occupy at most 259 after 600 s, and few more after 10 s: the load repeats. A
/// random load spreads wider; this is a spread of 100 MPa.
const BINNED_ROWS_PER_TOOTH: f64 = 1000.0;

/// Bytes of a binned row in zstd Parquet: 2.6–3.2 measured.
const BINNED_BYTES_PER_ROW: f64 = 4.0;

/// `spectra/<mode>.parquet`: 5.9–6.7 kB for the paper's modes, 14.6 kB for the rotary tiller.
const SPECTRA_BYTES: f64 = 16e3;

/// The tables' rows of one mode (summary, damage, rating, mesh stiffness, timings, CSV and
/// Parquet): 39–42 kB a mode on the paper's sweep.
const TABLE_BYTES_PER_MODE: f64 = 48e3;

/// The tables' fixed part (headers, Parquet footers): a sensitivity point's tables of 12 modes
/// are 0.50 MB.
const TABLE_BYTES: f64 = 64e3;

/// The report with its figures: 0.35 MB for one mode, 0.49 MB for the paper's 24.
pub(crate) const REPORT_BYTES: f64 = 512e3;

/// A shard's record of one case (`cases/<id>.cbor`), the report's traces most of it: 145–167 kB
/// on the paper's modes.
pub(crate) const CASE_RECORD_BYTES: f64 = 256e3;

impl Plan {
    /// The bytes the whole run writes: every mode's files and its part of the recording (unless
    /// streamed to a viewer; a spawned one may fall back to the file), the tables, the report
    /// and `resolved.yaml`.
    pub fn estimated_bytes(&self) -> u64 {
        let to_file = self
            .recording
            .as_ref()
            .is_some_and(|r| !matches!(r.sink, RecordingSink::Connect(_)));
        let modes: f64 = (0..self.modes.len())
            .map(|m| {
                let recording = if to_file {
                    self.estimated_recording_bytes(m)
                } else {
                    0.0
                };
                TABLE_BYTES_PER_MODE + self.estimated_mode_bytes(m) + recording
            })
            .sum();
        let report = if self.stages.report {
            REPORT_BYTES
        } else {
            0.0
        };
        let resolved = self.resolved_yaml().len() as f64;
        (TABLE_BYTES + report + resolved + modes).ceil() as u64
    }

    /// The bytes of the files mode `mode` writes in realization 0 (the other realizations write
    /// none of their own): its signals, cycles and spectra.
    pub fn estimated_mode_bytes(&self, mode: usize) -> f64 {
        let planned = &self.modes[mode];
        let layout = SignalLayout::of(&planned.model);
        let samples = self.settings.sample_count() as f64;
        let signals = self.signals.decimation().map_or(0.0, |n| {
            // Every column, `time_s` with them, as f64: LZ4 gains about 1 % on them.
            let rows = (samples / n as f64).ceil();
            (layout.len() + 1) as f64 * rows * 8.0
        });
        let cycles = if self.stages.rainflow && self.cycles_file {
            let histories = &planned.histories.histories;
            let teeth: f64 = histories.iter().map(|h| f64::from(h.teeth)).sum();
            // Each history has fm engagements per second over its teeth, fm of the mesh that
            // stresses it (an idler's root, of both).
            let engagements: f64 = histories
                .iter()
                .flat_map(|h| &h.meshes)
                .map(|&k| planned.mesh_frequency_hz(k))
                .sum::<f64>()
                * self.settings.duration_s;
            let all = engagements * CYCLE_BYTES_PER_ENGAGEMENT;
            match self.cycles {
                CycleRecording::All => all,
                CycleRecording::Binned { .. } => {
                    all.min(teeth * BINNED_ROWS_PER_TOOTH * BINNED_BYTES_PER_ROW)
                }
            }
        } else {
            0.0
        };
        let spectra = if self.stages.mesh_force {
            SPECTRA_BYTES
        } else {
            0.0
        };
        signals + cycles + spectra
    }

    /// The bytes of mode `mode`'s series in the recording, when there is one: in the run's file,
    /// or in the mode's own for a shard.
    pub fn estimated_recording_bytes(&self, mode: usize) -> f64 {
        self.recording.as_ref().map_or(0.0, |plan| {
            let layout = SignalLayout::of(&self.modes[mode].model);
            let histories = &self.modes[mode].histories.histories;
            let series = recorded_series(
                &layout,
                self.stages.tooth_stress.then_some(histories.as_slice()),
            );
            let points = recorded_points(self.settings.sample_count(), plan.decimation) as f64;
            series as f64 * points * BYTES_PER_POINT
        })
    }
}
