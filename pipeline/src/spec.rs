//! The pipeline file (DESIGN.md §5) as serde types: what a user writes, with every section that a
//! preset can fill given as optional fields. Numbers are checked as they are read, so a bad value
//! is reported with the line and column of the value itself.

use ptolife_load_spectra::Playback;
use ptolife_stages::dynamics::driveline::{ContactModel, DampingMass};
use ptolife_stages::dynamics::shao2022::Network;
use ptolife_stages::dynamics::vocabulary::GearPosition;
use ptolife_stages::fatigue::rating::{LongLife, WorkHardening};
use ptolife_stages::fatigue::vocabulary::{MinerRule, RainflowMethod, ResiduePolicy};
use schemars::JsonSchema;
use serde::{Deserialize, Deserializer, Serialize};
use std::collections::BTreeMap;

/// A finite number greater than zero.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Serialize, JsonSchema)]
#[serde(transparent)]
pub struct Positive(pub f64);

/// A finite number of zero or more.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Serialize, JsonSchema)]
#[serde(transparent)]
pub struct NonNegative(pub f64);

impl<'de> Deserialize<'de> for Positive {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = f64::deserialize(d)?;
        if v.is_finite() && v > 0.0 {
            Ok(Self(v))
        } else {
            Err(serde::de::Error::custom(format!(
                "expected a finite number greater than zero, got {v}"
            )))
        }
    }
}

impl<'de> Deserialize<'de> for NonNegative {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = f64::deserialize(d)?;
        if v.is_finite() && v >= 0.0 {
            Ok(Self(v))
        } else {
            Err(serde::de::Error::custom(format!(
                "expected a finite number of zero or more, got {v}"
            )))
        }
    }
}

/// The whole pipeline file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PipelineFile {
    /// Name of the run; the default output folder is `out/<name>`.
    pub name: String,
    /// Output folder, relative to the working directory (`--out` overrides).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output: Option<String>,
    /// The driveline: `{preset: shao2022}`, a preset with overrides, or every field.
    pub driveline: DrivelineSpec,
    /// The drive modes: `{preset: table5}` (optionally `only: [ids]`) or a list of modes.
    pub drive_modes: DriveModesSpec,
    /// Engine and load.
    #[serde(default)]
    pub excitation: ExcitationSpec,
    /// Integration and sampling.
    #[serde(default)]
    pub simulation: SimulationSpec,
    /// The fatigue rating of the `tooth_stress`, `rainflow` and `damage` stages.
    #[serde(default)]
    pub fatigue: FatigueSpec,
    /// Which optional outputs to write.
    #[serde(default)]
    pub outputs: OutputsSpec,
    /// The stages to run, a prefix of `simulate, mesh_force, tooth_stress, rainflow, damage,
    /// report`.
    pub stages: Vec<String>,
    /// The Rerun recording: `{save: recording.rrd}` (default, relative to the output folder),
    /// `{spawn: true}`, `{connect: URL}` or `off`.
    #[serde(default)]
    pub rerun: RerunSpec,
}

/// The driveline. With `preset`, every field left out comes from the preset; without, every field
/// must be given.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DrivelineSpec {
    /// `shao2022` or `shao2022-reduced`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// The network the parameters build.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub network: Option<Network>,
    /// Gear material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialSpec>,
    /// Gears 1 to 5, in order: gear 1 and 3 the 540 pair, 2 and 4 the 1000 pair, 5 the sliding
    /// sleeve. An override list replaces gears by position; fields left out keep their values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gears: Option<Vec<GearSpec>>,
    /// Bearing supports of every gear (paper Table 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub support: Option<SupportSpec>,
    /// Engine inertia Je \[kg·m²\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine_inertia_kg_m2: Option<Positive>,
    /// Load inertia JL \[kg·m²\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_inertia_kg_m2: Option<Positive>,
    /// Clutch torsional stiffness \[N·m/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clutch_stiffness_nm_per_rad: Option<Positive>,
    /// Clutch damping \[N·m·s/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clutch_damping_nm_s_per_rad: Option<NonNegative>,
    /// Coupling torsional stiffness \[N·m/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coupling_stiffness_nm_per_rad: Option<Positive>,
    /// Coupling damping \[N·m·s/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coupling_damping_nm_s_per_rad: Option<NonNegative>,
    /// Driving-shaft stiffness between gears 1 and 2 \[N·m/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shaft_stiffness_nm_per_rad: Option<Positive>,
    /// Its damping \[N·m·s/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shaft_damping_nm_s_per_rad: Option<NonNegative>,
    /// Spline torsional stiffness of gear 5 in the engaged gear \[N·m/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spline_stiffness_nm_per_rad: Option<Positive>,
    /// Its damping \[N·m·s/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spline_damping_nm_s_per_rad: Option<NonNegative>,
    /// Spline radial stiffness \[N/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spline_radial_stiffness_n_per_m: Option<Positive>,
    /// Its damping \[N·s/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spline_radial_damping_n_s_per_m: Option<NonNegative>,
    /// Mesh damping ratio ξ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh_damping_ratio: Option<NonNegative>,
    /// Tooth friction coefficient.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_coefficient: Option<NonNegative>,
    /// Drag on the idle driven gear \[N·m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub idle_drag_torque_nm: Option<NonNegative>,
    /// Masses of the mesh damping's equivalent mass: `translational` (the gear masses, as the
    /// paper's formula writes them) or `torsional` (J1·J2/(J1·rb2² + J2·rb1²)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh_damping_mass: Option<DampingMass>,
    /// Stiffness of the pair in power flow: `loaded` (extended tooth contact under the mode's
    /// mean mesh force) or `unloaded` (the theoretical involutes, jumps at the contact changes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh_contact: Option<ContactModel>,
    /// Regularisation velocity of the tooth friction \[m/s\]: the friction direction is the
    /// sliding velocity over it, clamped to ±1; 0 is Coulomb's switch at the pitch point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_regularisation_m_per_s: Option<NonNegative>,
    /// The engine's rated speed \[r/min\]; modes above it are flagged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine_rated_speed_rpm: Option<Positive>,
}

/// Gear material.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Young's modulus \[GPa\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_gpa: Option<Positive>,
    /// Poisson's ratio.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson_ratio: Option<Positive>,
    /// Density \[kg/m³\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_per_m3: Option<Positive>,
}

/// One standard spur gear (full-depth basic rack) and what is lumped onto it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GearSpec {
    /// Number of teeth.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub teeth: Option<u32>,
    /// Module \[mm\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub module_mm: Option<Positive>,
    /// Face width \[mm\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub face_width_mm: Option<Positive>,
    /// Pressure angle \[degrees\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_angle_deg: Option<Positive>,
    /// Bore diameter \[mm\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bore_mm: Option<Positive>,
    /// Shaft and bearing mass lumped onto the gear's translation \[kg\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lumped_mass_kg: Option<NonNegative>,
    /// Shaft inertia turning with the gear \[kg·m²\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lumped_inertia_kg_m2: Option<NonNegative>,
}

/// Bearing support of a gear, lateral (along the line of action) and vertical.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SupportSpec {
    /// \[N/m\]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral_stiffness_n_per_m: Option<Positive>,
    /// \[N/m\]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_stiffness_n_per_m: Option<Positive>,
    /// \[N·s/m\]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral_damping_n_s_per_m: Option<NonNegative>,
    /// \[N·s/m\]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_damping_n_s_per_m: Option<NonNegative>,
}

/// The drive modes: a preset (`table5`) with an optional selection, or an explicit list.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum DriveModesSpec {
    /// `{preset: table5, only: [pto1000-g06]}`.
    Preset(DriveModesPreset),
    /// `[{id, gear_position, pto_speed_rpm, pto_torque_nm}, …]`.
    List(Vec<DriveModeSpec>),
}

/// A drive-mode preset and which of its modes to run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DriveModesPreset {
    /// `table5`: the 24 modes of the paper's Table 5.
    pub preset: String,
    /// Mode ids to keep, in the preset's order; all when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub only: Option<Vec<String>>,
}

// By hand rather than `untagged`, whose error says only that no variant matched: a mapping is a
// preset, a sequence a list, and each reports its own errors with their locations.
impl<'de> Deserialize<'de> for DriveModesSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = DriveModesSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a mapping {preset: table5} or a list of drive modes")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<Self::Value, A::Error> {
                DriveModesPreset::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(DriveModesSpec::Preset)
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                seq: A,
            ) -> Result<Self::Value, A::Error> {
                Vec::deserialize(serde::de::value::SeqAccessDeserializer::new(seq))
                    .map(DriveModesSpec::List)
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// One drive mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DriveModeSpec {
    /// Identifier, used in file names: letters, digits, `-` and `_`.
    pub id: String,
    /// Gear position.
    pub gear_position: GearPosition,
    /// Table 5 group, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub group: Option<u32>,
    /// PTO speed \[r/min\].
    pub pto_speed_rpm: Positive,
    /// PTO torque \[N·m\].
    pub pto_torque_nm: Positive,
    /// The network for this mode, when it differs from the driveline's (to compare the full and
    /// reduced models at one operating point).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub network: Option<Network>,
}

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

/// Integration and sampling; every field has a default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// Analysed duration \[s\] (default 10).
    pub duration_s: Positive,
    /// Discarded warm-up \[s\] (default 3: the slowest start-up transient has settled).
    pub warmup_s: NonNegative,
    /// Output sample rate \[Hz\] (default 6000).
    pub sample_rate_hz: Positive,
    /// RK4 steps per output sample (default 10).
    pub steps_per_sample: u32,
    /// Samples streamed through the stages at a time, as a duration \[s\] (default 0.1: the
    /// simulator's block on the 30 kHz fine grid, 3000 samples of 42 signals or 1 MB, stays in
    /// the processor's L2 cache while the output sampler and the stages read it; 1 s blocks run
    /// the default pipeline about 5 % slower and with a third more memory).
    pub block_s: Positive,
    /// Seed of the random loads (default 1); each mode and realization derives its own.
    pub seed: u64,
    /// Monte Carlo: how many times each mode is run with a random load, each with its own
    /// seed (default 1).
    pub realizations: u32,
    /// Engine speed governor.
    pub governor: GovernorSpec,
    /// The acquisition's low-pass before the output samples of the accelerations:
    /// `{pass_band: 0.46, stop_band: 0.54, attenuation_db: 100}` (default, fractions of the
    /// output rate, as a sigma-delta acquisition) or `off` (instantaneous samples). The filter
    /// reads the fine grid (`fatigue.oversampling` times the output rate).
    pub anti_aliasing: AntiAliasingSpec,
}

/// `off`, or the anti-aliasing filter's band edges and attenuation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum AntiAliasingSpec {
    /// Instantaneous samples.
    Off(Off),
    /// A low-pass before sampling.
    Filter(AntiAliasingFilterSpec),
}

/// The band edges (fractions of the output rate) and the stop-band attenuation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AntiAliasingFilterSpec {
    /// Upper edge of the pass band over the output rate.
    pub pass_band: Positive,
    /// Lower edge of the stop band over the output rate.
    pub stop_band: Positive,
    /// Stop-band attenuation \[dB\].
    pub attenuation_db: Positive,
}

impl Default for AntiAliasingSpec {
    fn default() -> Self {
        let a = ptolife_stages::dynamics::output_sampler::AntiAliasing::default();
        AntiAliasingSpec::Filter(AntiAliasingFilterSpec {
            pass_band: Positive(a.pass_band),
            stop_band: Positive(a.stop_band),
            attenuation_db: Positive(a.attenuation_db),
        })
    }
}

impl<'de> Deserialize<'de> for AntiAliasingSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(off_or_map(
            d,
            "`off`, or a map with `pass_band`, `stop_band` and `attenuation_db`",
            "{pass_band: 0.46, stop_band: 0.54, attenuation_db: 100}",
        )?
        .map_or(AntiAliasingSpec::Off(Off::Off), AntiAliasingSpec::Filter))
    }
}

impl Default for SimulationSpec {
    fn default() -> Self {
        let s = ptolife_stages::dynamics::simulate::SimulationSettings::default();
        Self {
            duration_s: Positive(s.duration_s),
            warmup_s: NonNegative(s.warmup_s),
            sample_rate_hz: Positive(s.sample_rate_hz),
            steps_per_sample: s.steps_per_sample,
            block_s: Positive(0.1),
            seed: 1,
            realizations: 1,
            governor: GovernorSpec::default(),
            anti_aliasing: AntiAliasingSpec::default(),
        }
    }
}

/// PI governor on engine speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct GovernorSpec {
    /// Proportional gain \[N·m·s/rad\] (default 20).
    pub proportional_nm_s_per_rad: NonNegative,
    /// Integral gain \[N·m/rad\] (default 40).
    pub integral_nm_per_rad: Positive,
}

impl Default for GovernorSpec {
    fn default() -> Self {
        let g = ptolife_stages::dynamics::simulate::Governor::default();
        Self {
            proportional_nm_s_per_rad: NonNegative(g.proportional_nm_s_per_rad),
            integral_nm_per_rad: Positive(g.integral_nm_per_rad),
        }
    }
}

/// Optional outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct OutputsSpec {
    /// `full` (default): `signals/<mode_id>.parquet` with every sample, refused above
    /// 2 GB of signals per run; `decimated`: every `decimation`-th sample; `off`: none.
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
            signals: SignalsOutput::Full,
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

/// The fatigue rating; every field has a default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct FatigueSpec {
    /// S-N curves: `{preset: 18CrNiMo7-6-case-carburized}` (default) or `bending` and `contact`
    /// curves.
    pub material: FatigueMaterialSpec,
    /// Stresses below the knee: `original` (no damage), `elementary` (slope k, default) or
    /// `haibach` (slope 2k − 1).
    pub miner: MinerRule,
    /// What the unclosed reversals count as: `discard`, `half` (default, ASTM), `full` or
    /// `repeated` (ISO 12110-2).
    pub residue: ResiduePolicy,
    /// Rainflow counting of the tooth stresses.
    pub rainflow: RainflowSpec,
    /// Required life for the safety factors \[h\] (default 2000).
    pub required_life_h: Positive,
    /// Hours per drive mode: `{preset: uniform}` (default: the required life shared equally),
    /// `{hours: {mode_id: h, …}}` or `{shares: {mode_id: s, …}}` (of the required life).
    pub duty_cycle: DutyCycleSpec,
    /// ISO 6336 load factors the simulation does not resolve (default 1).
    pub load_factors: LoadFactorsSpec,
    /// Scatter of the life for a probability of failure at the required life; none by default
    /// (ISO 6336 gives none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scatter: Option<ScatterSpec>,
    /// The tooth stresses are evaluated on a grid this many times finer than the output samples
    /// (default 5: 30 kHz, which resolves the ringing of the mesh mode near 3 kHz); a divisor of
    /// `simulation.steps_per_sample`.
    pub oversampling: u32,
    /// The conditions ISO 6336's strength factors depend on: lubricant, roughness, hardening.
    pub strength: StrengthSpec,
    /// The life-factor line beyond the knee: `miner_rule` (default: none, the Miner rule alone
    /// rates the stresses below the knee), `falling` (YNT, ZNT fall to 0.85 at 1e10 cycles) or
    /// `optimum` (they stay 1 to 1e10: optimum material, lubrication and manufacturing; the knee
    /// is then an endurance limit).
    pub long_life: LongLife,
}

impl Default for FatigueSpec {
    fn default() -> Self {
        Self {
            material: FatigueMaterialSpec::default(),
            miner: MinerRule::Elementary,
            residue: ResiduePolicy::Half,
            rainflow: RainflowSpec::default(),
            required_life_h: Positive(2000.0),
            duty_cycle: DutyCycleSpec::default(),
            load_factors: LoadFactorsSpec::default(),
            scatter: None,
            oversampling: 5,
            strength: StrengthSpec::default(),
            long_life: LongLife::MinerRule,
        }
    }
}

/// The conditions of the ISO 6336 strength factors (ZL, ZV, ZR, ZW of ISO 6336-2; YRrelT of
/// ISO 6336-3); every field has a default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct StrengthSpec {
    /// The oil: `{viscosity_40c_mm2_per_s: 60}` (default: a universal tractor transmission oil)
    /// or `{iso_vg: 68}` (the grade's nominal viscosity).
    pub lubricant: LubricantSpec,
    /// Rz of the flanks, both gears \[µm\] (default 4: ground flanks).
    pub flank_roughness_rz_um: Positive,
    /// Rz of the root fillets \[µm\] (default 10: hobbed, unground roots).
    pub root_roughness_rz_um: Positive,
    /// How the flanks harden each other: `{pairing: both_surface_hardened}` (default, ZW = 1)
    /// or `{pairing: through_hardened_wheel, wheel_brinell_hb: HB}`.
    pub work_hardening: WorkHardening,
}

impl Default for StrengthSpec {
    fn default() -> Self {
        let c = ptolife_stages::fatigue::rating::StrengthConditions::default();
        Self {
            lubricant: LubricantSpec {
                viscosity_40c_mm2_per_s: Some(Positive(c.viscosity_40c_mm2_per_s)),
                iso_vg: None,
            },
            flank_roughness_rz_um: Positive(c.flank_roughness_rz_um),
            root_roughness_rz_um: Positive(c.root_roughness_rz_um),
            work_hardening: c.work_hardening,
        }
    }
}

/// The lubricant's viscosity: exactly one of the two fields.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LubricantSpec {
    /// Kinematic viscosity at 40 °C \[mm²/s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscosity_40c_mm2_per_s: Option<Positive>,
    /// ISO 3448 viscosity grade: its nominal viscosity at 40 °C is the number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub iso_vg: Option<Positive>,
}

/// The S-N curves of the gear material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FatigueMaterialSpec {
    /// `18CrNiMo7-6-case-carburized`; curves given beside it replace the preset's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// Tooth-root bending: stress ranges of the root stress.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bending: Option<SnCurveSpec>,
    /// Flank contact.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<SnCurveSpec>,
}

impl Default for FatigueMaterialSpec {
    fn default() -> Self {
        Self {
            preset: Some("18CrNiMo7-6-case-carburized".into()),
            bending: None,
            contact: None,
        }
    }
}

/// A piecewise power-law S-N curve through its knees, cycles rising: the first point is the
/// static end, the last the knee below which the Miner rule decides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SnCurveSpec {
    /// The points, at least two.
    pub points: Vec<SnPointSpec>,
}

/// One point of an S-N curve: its cycles and either its stress or, after the first point, the
/// slope k (N ∝ S^−k) of the segment that leads to it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SnPointSpec {
    /// Cycles N.
    pub cycles: Positive,
    /// Stress range S \[MPa\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stress_mpa: Option<Positive>,
    /// Slope k of the segment from the previous point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slope: Option<Positive>,
}

/// Rainflow counting method and turning-point gate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RainflowSpec {
    /// `four-point` (default) or `astm` (three-point).
    pub method: RainflowMethod,
    /// Reversals smaller than this are not turning points \[MPa\] (default 0: every reversal).
    pub hysteresis_mpa: NonNegative,
}

impl Default for RainflowSpec {
    fn default() -> Self {
        Self {
            method: RainflowMethod::FourPoint,
            hysteresis_mpa: NonNegative(0.0),
        }
    }
}

/// Hours per drive mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DutyCycleSpec {
    /// `uniform`: every drive mode an equal share of the required life.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// Hours in each drive mode; modes left out get none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hours: Option<BTreeMap<String, NonNegative>>,
    /// Shares of the required life in each drive mode (normalised to sum 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shares: Option<BTreeMap<String, NonNegative>>,
}

impl Default for DutyCycleSpec {
    fn default() -> Self {
        Self {
            preset: Some("uniform".into()),
            hours: None,
            shares: None,
        }
    }
}

/// Log-normal scatter of the life about the S-N curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ScatterSpec {
    /// Life scatter T_N = N(10 % failed)/N(90 % failed), greater than 1.
    pub life_ratio_n10_n90: Positive,
    /// Failure probability the S-N curve stands for (default 0.01, as ISO 6336-5's material
    /// values).
    #[serde(default = "one_percent")]
    pub curve_failure_probability: Positive,
}

fn one_percent() -> Positive {
    Positive(0.01)
}

/// ISO 6336 load factors, each at least 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct LoadFactorsSpec {
    /// Face load factor for root stress KFβ.
    pub kf_beta: Positive,
    /// Transverse load factor for root stress KFα.
    pub kf_alpha: Positive,
    /// Face load factor for contact stress KHβ.
    pub kh_beta: Positive,
    /// Transverse load factor for contact stress KHα.
    pub kh_alpha: Positive,
}

impl Default for LoadFactorsSpec {
    fn default() -> Self {
        Self {
            kf_beta: Positive(1.0),
            kf_alpha: Positive(1.0),
            kh_beta: Positive(1.0),
            kh_alpha: Positive(1.0),
        }
    }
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

/// The word `off`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
pub enum Off {
    /// Nothing of the section.
    #[serde(rename = "off")]
    Off,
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

/// The word `off` (`None`), or the map of a `T`: the form of the `rerun` and
/// `simulation.anti_aliasing` sections. By hand rather than `untagged`, whose error says only that
/// no variant matched: a map reports its own errors with their locations, and anything else is
/// told what was expected (`example` shows the map).
fn off_or_map<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
    expecting: &'static str,
    example: &'static str,
) -> Result<Option<T>, D::Error> {
    struct Visitor<T> {
        expecting: &'static str,
        example: &'static str,
        map: std::marker::PhantomData<T>,
    }
    impl<'de, T: Deserialize<'de>> serde::de::Visitor<'de> for Visitor<T> {
        type Value = Option<T>;

        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str(self.expecting)
        }

        fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Option<T>, E> {
            match v {
                "off" => Ok(None),
                other => Err(E::custom(format!(
                    "expected `off` or a map such as `{}`, got `{other}`",
                    self.example
                ))),
            }
        }

        fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<Option<T>, E> {
            Err(E::custom(format!(
                "expected `off` or a map such as `{}`, got `{v}`",
                self.example
            )))
        }

        fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<Option<T>, A::Error> {
            T::deserialize(serde::de::value::MapAccessDeserializer::new(map)).map(Some)
        }
    }
    d.deserialize_any(Visitor {
        expecting,
        example,
        map: std::marker::PhantomData,
    })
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
