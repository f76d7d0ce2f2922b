//! The `outputs` and `rerun` sections: which optional files are written and where the recording
//! goes.

use super::off_or_map;
use super::Off;
use schemars::JsonSchema;
use serde::Deserialize;
use serde::Deserializer;
use serde::Serialize;

/// Optional outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct OutputsSpec {
    /// `off` (default): no signal files, the recording and the report show the signals;
    /// `full`: `signals/<mode_id>.parquet` with every sample, refused above 2 GB of signals
    /// per run (the default sweep's are 392 MB); `decimated`: every `decimation`-th sample.
    pub signals: SignalsOutput,
    /// Keep every this-many-th sample with `signals: decimated` (default 10).
    pub decimation: u32,
    /// `cycles/<mode_id>.parquet`: `all` (every cycle with its samples; the default up to 60 s
    /// analysed, refused above 600 s) or `binned` (counts per 0.1 MPa of stress range; the
    /// default above 60 s, memory independent of the run's length).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cycles: Option<CyclesOutput>,
}

impl Default for OutputsSpec {
    fn default() -> Self {
        Self {
            signals: SignalsOutput::Off,
            decimation: 10,
            cycles: None,
        }
    }
}

/// What is kept of the tooth stress cycles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CyclesOutput {
    /// Every cycle.
    All,
    /// Counts per stress-range bin.
    Binned,
}

/// Whether and how the sampled signals are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SignalsOutput {
    /// Every sample of every signal.
    Full,
    /// Every n-th sample (`outputs.decimation`): for trends over long runs, not for spectra.
    Decimated,
    /// No signal files.
    Off,
}

/// The Rerun recording: `off`, or where it goes and how densely it is sampled.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum RerunSpec {
    /// No recording.
    Off(Off),
    /// A recording.
    Record(RecordingSpec),
}

impl Default for RerunSpec {
    fn default() -> Self {
        RerunSpec::Record(RecordingSpec::default())
    }
}

impl<'de> Deserialize<'de> for RerunSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(off_or_map(
            d,
            "`off`, or a map with one of `save`, `spawn`, `connect` and optionally `decimation`",
            "{save: recording.rrd}",
        )?
        .map_or(RerunSpec::Off(Off::Off), RerunSpec::Record))
    }
}

/// Where the recording goes (one of `save`, `spawn`, `connect`; none means `save`) and how
/// densely its series are sampled.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RecordingSpec {
    /// The `.rrd` file, relative to the output folder unless absolute (default `recording.rrd`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub save: Option<String>,
    /// Start the `rerun` viewer found on `PATH` and stream to it; without one, save instead.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spawn: Option<bool>,
    /// Stream to a running viewer, e.g. `rerun+http://127.0.0.1:9876/proxy`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub connect: Option<String>,
    /// Each series keeps the smallest and the largest of every this many output samples (1:
    /// every sample). By default the smallest that keeps the recording under 150 MB.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decimation: Option<u32>,
}
