//! The writers of one drive mode's outputs, apart from the stages: `signals/<mode_id>.parquet`
//! streamed block by block ([`SignalsOutput`]), the recording and the report's traces as
//! [`ModeOutput`]s, and, once the mode is done, `cycles/<mode_id>.parquet` and
//! `spectra/<mode_id>.parquet`.

use super::chain::{ModeOutput, Timed};
use super::report::TraceRecorder;
use super::RunError;
use crate::recording::ModeRecorder;
use ptolife_load_spectra::load_spectrum::LoadSpectra;
use ptolife_reports::{
    cycles_frame, spectra_frame, write_parquet, CycleColumns, ParquetStream, SignalsWriter,
    SpectraColumns,
};
use ptolife_stages::dynamics::signal::{Quantity, Signal, SignalBlock};
use ptolife_stages::fatigue::damage::GearDamage;
use ptolife_stages::fatigue::histories::StressHistory;
use ptolife_stages::fatigue::spectrum::cumulative_levels_mpa;
use ptolife_stages::fatigue::tooth_rainflow::ToothCycles;
use ptolife_stages::fatigue::tooth_stress::{ToothSample, INDEX_STEPS_PER_SAMPLE};
use std::path::Path;

/// `signals/<mode_id>.parquet`: every `decimation`-th output sample, streamed as it comes.
pub(super) struct SignalsOutput {
    writer: SignalsWriter,
    decimation: usize,
    /// Output samples so far.
    samples: usize,
}

impl SignalsOutput {
    /// A file at `path` of the columns `names`, keeping one sample in `decimation`.
    pub(super) fn create(
        path: &Path,
        names: &[String],
        decimation: usize,
    ) -> Result<Self, RunError> {
        Ok(Self {
            writer: SignalsWriter::create(path, names)?,
            decimation,
            samples: 0,
        })
    }

    /// Complete the file.
    pub(super) fn finish(self) -> Result<(), RunError> {
        Ok(self.writer.finish()?)
    }
}

impl ModeOutput for SignalsOutput {
    fn timed(&self) -> Timed {
        Timed::SignalsWrite
    }

    fn block(&mut self, block: &SignalBlock) -> Result<(), RunError> {
        let n = self.decimation;
        let kept = (n > 1).then(|| every_nth(block, n, self.samples));
        let kept = kept.as_ref().unwrap_or(block);
        let columns: Vec<&[f64]> = kept.columns.iter().map(Vec::as_slice).collect();
        self.samples += block.len();
        Ok(self.writer.write(&kept.time_s, &columns)?)
    }
}

impl ModeOutput for ModeRecorder {
    fn timed(&self) -> Timed {
        Timed::Recording
    }

    fn block(&mut self, block: &SignalBlock) -> Result<(), RunError> {
        Ok(self.push(block)?)
    }

    fn tooth_samples(&mut self, samples: &[ToothSample]) {
        samples.iter().for_each(|s| self.stress(s));
    }
}

impl ModeOutput for TraceRecorder {
    fn timed(&self) -> Timed {
        Timed::MeshForce
    }

    fn block(&mut self, block: &SignalBlock) -> Result<(), RunError> {
        self.push(block);
        Ok(())
    }
}

/// Rows of `cycles/<mode_id>.parquet` gathered before a row group is written: about 6 MB held,
/// and few enough row groups that their overhead stays small (a row group per tooth cost more
/// than the cycles themselves).
const CYCLE_ROWS_PER_GROUP: usize = 1 << 16;

/// `cycles/<mode_id>.parquet`: every cycle, or every occupied range bin, of every tooth, written
/// in row groups of [`CYCLE_ROWS_PER_GROUP`] so that the table is never held whole. The stress
/// grid is `factor` times finer than the output samples the indices are given in.
pub(super) fn write_cycles(
    cycles: &ToothCycles,
    histories: &[StressHistory],
    factor: u32,
    path: &Path,
) -> Result<(), RunError> {
    let steps = INDEX_STEPS_PER_SAMPLE * u64::from(factor);
    let schema = cycles_frame(CycleColumns::default())?
        .schema()
        .as_ref()
        .clone();
    let mut stream = ParquetStream::create(path, &schema)?;
    let mut c = CycleColumns::default();
    for (h, history) in histories.iter().enumerate() {
        let signal = history.signal.column_name();
        for tooth in 0..cycles.teeth(h) {
            let mut row = |range_pa: f64,
                           mean_pa: Option<f64>,
                           count,
                           samples: Option<(u64, u64)>,
                           residue,
                           width| {
                c.signal.push(signal.clone());
                c.tooth.push(tooth);
                c.range_mpa.push(range_pa * 1e-6);
                c.mean_mpa.push(mean_pa.map(|m| m * 1e-6));
                c.count.push(count);
                c.start_sample.push(samples.map(|(start, _)| start));
                c.end_sample.push(samples.map(|(_, end)| end));
                c.from_residue.push(residue);
                c.bin_width_mpa.push(width * 1e-6);
            };
            if let Some(all) = cycles.all(h, tooth) {
                for cycle in all {
                    row(
                        cycle.range,
                        Some(cycle.mean),
                        cycle.count,
                        Some((cycle.from.index / steps, cycle.to.index / steps)),
                        cycle.from_residue,
                        0.0,
                    );
                }
            } else if let Some(bins) = cycles.bins(h, tooth) {
                let w = bins.width_pa();
                for (lower, closed, residue) in bins.bins() {
                    for (count, from_residue) in [(closed, false), (residue, true)] {
                        if count > 0.0 {
                            row(lower + 0.5 * w, None, count, None, from_residue, w);
                        }
                    }
                }
            }
            if c.signal.len() >= CYCLE_ROWS_PER_GROUP {
                stream.write(&cycles_frame(std::mem::take(&mut c))?)?;
            }
        }
    }
    stream.write(&cycles_frame(c)?)?;
    stream.finish()?;
    Ok(())
}

/// A gear's worst tooth in one failure mode, with its (stress range \[Pa\], count) spectrum.
struct WorstTooth {
    /// `gear1.contact`, …
    signal: String,
    tooth: u32,
    spectrum: Vec<(f64, f64)>,
}

/// The columns of `spectra/<mode_id>.parquet`: the load spectra, and with the rainflow stage the
/// cumulative stress spectrum of each gear's worst tooth in both failure modes.
fn spectra_columns(
    spectra: &LoadSpectra,
    force: &Signal,
    sample_period_s: f64,
    worst: &[WorstTooth],
) -> SpectraColumns {
    let mut c = SpectraColumns::default();
    let push = |c: &mut SpectraColumns,
                spectrum,
                signal: &str,
                tooth,
                (lower, upper),
                to: Option<(f64, f64)>,
                value| {
        c.spectrum.push(spectrum);
        c.signal.push(signal.into());
        c.tooth.push(tooth);
        c.lower.push(lower);
        c.upper.push(upper);
        c.to_lower.push(to.map(|t| t.0));
        c.to_upper.push(to.map(|t| t.1));
        c.value.push(value);
    };
    let torque = Signal::excitation(Quantity::LoadTorque).column_name();
    let force = force.column_name();
    for (signal, levels) in [
        (torque.as_str(), &spectra.torque_levels),
        (force.as_str(), &spectra.force_levels),
    ] {
        for (lower, upper, n) in levels.bins() {
            push(
                &mut c,
                "time_at_level",
                signal,
                None,
                (lower, upper),
                None,
                n as f64 * sample_period_s,
            );
        }
    }
    for cell in spectra.torque_from_to.cells() {
        push(
            &mut c,
            "rainflow_from_to",
            &torque,
            None,
            (cell.from_lower, cell.from_lower + cell.width),
            Some((cell.to_lower, cell.to_lower + cell.width)),
            cell.count,
        );
    }
    for WorstTooth {
        signal,
        tooth,
        spectrum,
    } in worst
    {
        let levels = cumulative_levels_mpa(spectrum, 1.0);
        for (i, &(level, count)) in levels.iter().enumerate() {
            let upper = levels.get(i + 1).map_or(level, |next| next.0);
            push(
                &mut c,
                "cumulative_stress",
                signal,
                Some(*tooth),
                (level, upper),
                None,
                count,
            );
        }
    }
    c
}

/// `spectra/<mode_id>.parquet` of a finished mode whose stress histories are `histories`, its
/// output samples `sample_period_s` apart and `force` its first loaded mesh's force signal. The
/// worst tooth of each history, whose stress spectrum it holds, is the one the damage rated on
/// the counted cycles picked: a mode rated again on another curve may pick another.
pub(super) fn write_spectra(
    cycles: Option<&ToothCycles>,
    damage: &[GearDamage],
    spectra: &LoadSpectra,
    force: &Signal,
    histories: &[StressHistory],
    sample_period_s: f64,
    path: &Path,
) -> Result<(), RunError> {
    let worst: Vec<WorstTooth> = match cycles {
        Some(cycles) => histories
            .iter()
            .enumerate()
            .map(|(h, history)| {
                let tooth = damage
                    .iter()
                    .find(|g| g.history == h)
                    .map_or(0, |g| g.worst_tooth);
                WorstTooth {
                    signal: history.signal.column_name(),
                    tooth,
                    spectrum: cycles.spectrum(h, tooth, false),
                }
            })
            .collect(),
        None => Vec::new(),
    };
    let columns = spectra_columns(spectra, force, sample_period_s, &worst);
    Ok(write_parquet(&mut spectra_frame(columns)?, path)?)
}

/// The samples 0, n, 2n, … of a stream that fall in `block`, whose first sample is the stream's
/// sample `offset`.
fn every_nth(block: &SignalBlock, n: usize, offset: usize) -> SignalBlock {
    let start = (n - offset % n) % n;
    SignalBlock {
        layout: block.layout.clone(),
        time_s: block
            .time_s
            .iter()
            .skip(start)
            .step_by(n)
            .copied()
            .collect(),
        columns: block
            .columns
            .iter()
            .map(|c| c.iter().skip(start).step_by(n).copied().collect())
            .collect(),
    }
}
