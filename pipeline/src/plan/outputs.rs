//! What a plan writes beside its tables: the signal files and the Rerun recording, each checked
//! against its size limit before anything runs.

use super::PlanError;
use super::PlannedMode;
use super::RecordingPlan;
use super::RecordingSink;
use super::Resolver;
use super::SignalsPlan;
use super::Stages;
use super::FULL_SIGNALS_LIMIT_BYTES;
use crate::recording::budget_decimation;
use crate::recording::recorded_series;
use crate::recording::recording_bytes;
use crate::recording::RECORDING_BUDGET_BYTES;
use crate::recording::RECORDING_LIMIT_BYTES;
use crate::spec::PipelineFile;
use crate::spec::RerunSpec;
use crate::spec::SignalsOutput;
use ptolife_stages::dynamics::signal::SignalLayout;
use ptolife_stages::dynamics::simulate::SimulationSettings;
use std::path::PathBuf;

impl Resolver<'_> {
    /// The recording: one sink, and a decimation that keeps it under
    /// [`RECORDING_BUDGET_BYTES`] unless given (and then under [`RECORDING_LIMIT_BYTES`]).
    pub(super) fn recording(
        &self,
        spec: &RerunSpec,
        settings: &SimulationSettings,
        modes: &[PlannedMode],
        stages: Stages,
    ) -> Result<Option<RecordingPlan>, PlanError> {
        let RerunSpec::Record(spec) = spec else {
            return Ok(None);
        };
        let spawn = spec.spawn == Some(true);
        let given: Vec<&str> = [
            (spec.save.is_some(), "save"),
            (spawn, "spawn"),
            (spec.connect.is_some(), "connect"),
        ]
        .into_iter()
        .filter_map(|(g, name)| g.then_some(name))
        .collect();
        if given.len() > 1 {
            return Err(self.error(
                "rerun",
                format!(
                    "expected one of `save`, `spawn` and `connect`, got {}",
                    given.join(" and ")
                ),
            ));
        }
        let sink = if spawn {
            RecordingSink::Spawn
        } else if let Some(url) = &spec.connect {
            if !url.contains("://") || url.parse::<rerun::external::re_uri::RedapUri>().is_err() {
                return Err(self.error(
                    "rerun.connect",
                    format!(
                        "expected a viewer's URL such as rerun+http://127.0.0.1:9876/proxy, \
                         got `{url}`"
                    ),
                ));
            }
            RecordingSink::Connect(url.clone())
        } else {
            let file = spec.save.as_deref().expect("phase 1 names the file");
            if file.trim().is_empty() || file.ends_with('/') {
                return Err(self.error(
                    "rerun.save",
                    format!("expected a file name such as recording.rrd, got `{file}`"),
                ));
            }
            RecordingSink::Save(PathBuf::from(file))
        };
        // Points of every series of every mode at decimation `n`, in bytes.
        let samples = settings.sample_count();
        let series: usize = modes
            .iter()
            .map(|m| {
                let layout = SignalLayout::of(&m.model);
                recorded_series(
                    &layout,
                    stages
                        .tooth_stress
                        .then_some(m.histories.histories.as_slice()),
                )
            })
            .sum();
        let bytes = |n: u32| recording_bytes(series, samples, n);
        let decimation = match spec.decimation {
            Some(0) => return Err(self.error("rerun.decimation", "expected at least 1")),
            Some(n) if bytes(n) > RECORDING_LIMIT_BYTES => {
                return Err(self.error(
                    "rerun.decimation",
                    format!(
                        "{n} would record {:.1} GB, above the limit of {:.0} GB that a viewer \
                         loads; expected {} or more, or leave it out for a recording of at most \
                         {:.0} MB",
                        bytes(n) * 1e-9,
                        RECORDING_LIMIT_BYTES * 1e-9,
                        (n..)
                            .find(|&m| bytes(m) <= RECORDING_LIMIT_BYTES)
                            .unwrap_or(u32::MAX),
                        RECORDING_BUDGET_BYTES * 1e-6
                    ),
                ))
            }
            Some(n) => n,
            None => budget_decimation(series, samples),
        };
        Ok(Some(RecordingPlan { sink, decimation }))
    }

    /// Which signal samples are written; `full` is refused above [`FULL_SIGNALS_LIMIT_BYTES`].
    pub(super) fn signals(
        &self,
        spec: &PipelineFile,
        settings: &SimulationSettings,
        modes: &[PlannedMode],
    ) -> Result<SignalsPlan, PlanError> {
        let outputs = &spec.outputs;
        match outputs.signals {
            SignalsOutput::Off => Ok(SignalsPlan::Off),
            SignalsOutput::Decimated if outputs.decimation == 0 => {
                Err(self.error("outputs.decimation", "expected at least 1"))
            }
            SignalsOutput::Decimated => Ok(SignalsPlan::Decimated(outputs.decimation)),
            SignalsOutput::Full => {
                // Every signal of each mode's model, and the time.
                let columns: usize = modes
                    .iter()
                    .map(|m| SignalLayout::of(&m.model).len() + 1)
                    .sum();
                let bytes = columns as f64 * settings.sample_count() as f64 * 8.0;
                if bytes > FULL_SIGNALS_LIMIT_BYTES {
                    return Err(self.error(
                        "outputs.signals",
                        format!(
                            "`full` would write {:.1} GB of signals, above the limit of {:.0} GB; \
                             use `decimated` (with `decimation: N`) or `off` for a run this long",
                            bytes * 1e-9,
                            FULL_SIGNALS_LIMIT_BYTES * 1e-9
                        ),
                    ));
                }
                Ok(SignalsPlan::Full)
            }
        }
    }
}
