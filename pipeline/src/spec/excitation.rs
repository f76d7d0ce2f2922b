//! The `excitation` section: the engine's firing harmonics and the PTO load (constant, rotary
//! tiller, or a measured record's columns and units).

use super::NonNegative;
use super::Positive;
use ptolife_load_spectra::Playback;
use schemars::JsonSchema;
use serde::Deserialize;
use serde::Serialize;

/// Engine and load.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExcitationSpec {
    /// Engine torque (default `{preset: diesel-6cyl}`).
    #[serde(default)]
    pub engine: EngineSpec,
    /// PTO load (default constant at the mode's torque).
    #[serde(default)]
    pub load: LoadSpec,
}

/// Engine torque T = T_mean·(1 + Σ a·sin(order·θ + φ)), T_mean = PTO torque / ratio.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EngineSpec {
    /// `diesel-6cyl` (orders 3, 6, 9 at 0.8, 0.25, 0.08) or `constant` (no harmonics).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// Firing harmonics; replaces the preset's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub harmonics: Option<Vec<HarmonicSpec>>,
}

impl Default for EngineSpec {
    fn default() -> Self {
        Self {
            preset: Some("diesel-6cyl".into()),
            harmonics: None,
        }
    }
}

/// One firing harmonic.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HarmonicSpec {
    /// Engine order, a multiple of 0.5.
    pub order: Positive,
    /// Amplitude as a fraction of the mean torque.
    pub amplitude_ratio: NonNegative,
    /// Phase at crank angle zero \[rad\].
    #[serde(default)]
    pub phase_rad: f64,
}

/// The PTO load. `kind` selects the model; the other fields belong to one kind each and are
/// refused with another.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// `constant` (default: the mode's PTO torque, as the paper's test bench), `rotary_tiller`
    /// or `measured`.
    pub kind: LoadKind,
    /// rotary_tiller: PTO speed over rotor speed (default 2.45).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gearbox_ratio: Option<Positive>,
    /// rotary_tiller: blade flanges on the rotor (default 8).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flanges: Option<u32>,
    /// rotary_tiller: blades per flange (default 6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blades_per_flange: Option<u32>,
    /// rotary_tiller: peak of the blade impact torque above the mean, a fraction of the mean
    /// torque (default 0.3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impact_ratio: Option<NonNegative>,
    /// rotary_tiller: decay of an impact as a fraction of the blade passing period (default 0.2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impact_decay: Option<Positive>,
    /// rotary_tiller: the random soil component.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub soil: Option<SoilSpec>,
    /// measured: the record, CSV (header line, `#` comments) or Parquet; relative to the
    /// pipeline file's folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// measured: the time column (unit `s`, `ms` or `min`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<ColumnSpec>,
    /// measured: the PTO torque column (unit `N·m`, `Nm`, `kN·m` or `lbf·ft`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque: Option<ColumnSpec>,
    /// measured: the PTO speed column, optional (unit `rpm`, `r/min`, `rad/s` or `Hz`); it
    /// becomes the governor's target.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<ColumnSpec>,
    /// measured: `repeat` (default: the record starts again after its end) or `truncate` (the
    /// record plays once; a longer run is refused).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<Playback>,
}

/// Kinds of PTO load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum LoadKind {
    /// The mode's PTO torque, constant.
    #[default]
    Constant,
    /// A rotary tiller at the mode's mean torque: blade impacts and random soil.
    RotaryTiller,
    /// A measured record; the modes take its mean torque and speed.
    Measured,
}

impl LoadKind {
    /// The name in the pipeline file.
    pub fn name(self) -> &'static str {
        match self {
            LoadKind::Constant => "constant",
            LoadKind::RotaryTiller => "rotary_tiller",
            LoadKind::Measured => "measured",
        }
    }
}

/// The soil component of a rotary tiller's load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SoilSpec {
    /// Standard deviation as a fraction of the mean torque (default 0.15).
    pub std_ratio: NonNegative,
    /// Corner frequency of the first-order low-pass spectrum \[Hz\] (default 5).
    pub corner_hz: Positive,
}

/// A column of a measured record and its unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ColumnSpec {
    /// Column name in the file.
    pub column: String,
    /// Unit of its values.
    pub unit: String,
}
