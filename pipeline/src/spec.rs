//! The pipeline file (docs/pipeline.md) as serde types: what a user writes, with every section that a
//! preset can fill given as optional fields. Numbers are checked as they are read, so a bad value
//! is reported with the line and column of the value itself. One file per section
//! (`driveline`, `excitation`, `simulation`, `fatigue`, `outputs`); here the whole file and the
//! checked numbers every section uses.

use schemars::JsonSchema;
use serde::{Deserialize, Deserializer, Serialize};

mod driveline;
mod excitation;
mod fatigue;
mod outputs;
mod simulation;

pub use driveline::*;
pub use excitation::*;
pub use fatigue::*;
pub use outputs::*;
pub use simulation::*;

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
    /// The driveline: `{preset: shao2022}` (the default), a preset with overrides, or every
    /// field.
    #[serde(default = "DrivelineSpec::paper")]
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
    /// report` (default: all of them).
    #[serde(default = "every_stage")]
    pub stages: Vec<String>,
    /// The Rerun recording: `{save: recording.rrd}` (default, relative to the output folder),
    /// `{spawn: true}`, `{connect: URL}` or `off`.
    #[serde(default)]
    pub rerun: RerunSpec,
    /// Designs compared in one run: `{name: overrides}`, the first the reference. Each variant is
    /// the complete file with its overrides laid over it (mappings field by field,
    /// `driveline.gears` item by item, every other list whole), run over the same drive modes and
    /// duty cycle into `<output>/<name>/`; `comparison.csv` and the report compare them. A variant
    /// may not change `name`, `output`, `drive_modes`, `stages` or `fatigue.duty_cycle`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Option<std::collections::BTreeMap<String, serde_json::Value>>")]
    pub variants: Option<serde_yaml::Mapping>,
    /// One parameter at a time around the baseline (the first variant): each run at a low and a
    /// high value; `sensitivity.csv` and the report's tornado chart show what moves the limiting
    /// gear's life and safety factor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensitivity: Option<SensitivitySpec>,
    /// Uncertain parameters sampled by Latin hypercube about the baseline (the first variant):
    /// `uncertainty.csv` gives each gear's life percentiles and the probability of failing the
    /// required life, the S-N scatter of `fatigue.scatter` included.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<UncertaintySpec>,
    /// The unknowns `ptolife calibrate` fits to a bench's statistics.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibration: Option<CalibrationSpec>,
}

/// Every stage of the chain, the default `stages`.
fn every_stage() -> Vec<String> {
    crate::plan::STAGE_CHAIN.map(String::from).to_vec()
}

/// The `calibration` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CalibrationSpec {
    /// The unknowns, at most four: Nelder–Mead needs a few evaluations per unknown and
    /// iteration, each a run of the targets' drive modes.
    pub unknowns: Vec<UnknownSpec>,
    /// Nelder–Mead iterations at most (default 60).
    #[serde(default = "default_calibration_iterations")]
    pub max_iterations: u32,
    /// A target is met when the fit is within this fraction of it (default 0.05).
    #[serde(default = "default_calibration_tolerance")]
    pub tolerance: Positive,
}

fn default_calibration_iterations() -> u32 {
    60
}

fn default_calibration_tolerance() -> Positive {
    Positive(0.05)
}

/// One unknown of a calibration: a field path of the complete file holding a number, and the
/// bounds the fit keeps it in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UnknownSpec {
    /// Field path, `driveline.mesh_damping_ratio`.
    pub path: String,
    /// Lower bound.
    pub low: f64,
    /// Upper bound.
    pub high: f64,
}

/// The `uncertainty` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// Samples through the whole chain (default 32).
    #[serde(default = "default_uncertainty_samples")]
    pub samples: u32,
    /// Seed of the Latin hypercube (default 1).
    #[serde(default = "default_uncertainty_seed")]
    pub seed: u64,
    /// The uncertain parameters.
    pub parameters: Vec<UncertainParameterSpec>,
}

fn default_uncertainty_samples() -> u32 {
    32
}

fn default_uncertainty_seed() -> u64 {
    1
}

/// How an uncertain parameter is distributed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DistributionKind {
    /// `mean` (default: the baseline's value) and `std`.
    Normal,
    /// `median` (default: the baseline's value) and `sigma`, the standard deviation of ln x.
    LogNormal,
    /// Between `low` and `high`.
    Uniform,
}

/// One uncertain parameter: a field path of the complete file holding a number, its distribution,
/// and optional bounds (`low`, `high`) it is truncated to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UncertainParameterSpec {
    /// Field path, `driveline.friction_coefficient`.
    pub path: String,
    /// The distribution.
    pub distribution: DistributionKind,
    /// Mean of a normal distribution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean: Option<f64>,
    /// Standard deviation of a normal distribution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub std: Option<NonNegative>,
    /// Median of a log-normal distribution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub median: Option<Positive>,
    /// Standard deviation of ln x of a log-normal distribution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<NonNegative>,
    /// Lower bound (the uniform distribution's lower end).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub low: Option<f64>,
    /// Upper bound (the uniform distribution's upper end).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub high: Option<f64>,
}

/// The `sensitivity` section.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SensitivitySpec {
    /// The parameters; default: every assumed parameter of `docs/parameters.md` with its
    /// plausible range (`ptolife validate` lists them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameters: Option<Vec<SensitivityParameterSpec>>,
}

/// One parameter of a sensitivity study: a field path of the complete file holding a number, and
/// either its `low` and `high` values, or a `relative` (0.3: ±30 %) or `absolute` step about its
/// value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SensitivityParameterSpec {
    /// Field path, `driveline.friction_coefficient`, `driveline.gears[0].lumped_mass_kg`; one
    /// naming an S-N curve (`fatigue.material.contact`) stands for its knee stress, and the
    /// curve is scaled with it.
    pub path: String,
    /// What it is, in words, for the tornado chart (the path when not given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// The low value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub low: Option<f64>,
    /// The high value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub high: Option<f64>,
    /// ± this fraction of the value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relative: Option<Positive>,
    /// ± this much, in the field's unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub absolute: Option<Positive>,
    /// Why this range (the defaults say where it comes from).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// The word `off`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
pub enum Off {
    /// Nothing of the section.
    #[serde(rename = "off")]
    Off,
}

/// The word `off` (`None`), or the map of a `T`: the form of the `rerun` and
/// `simulation.anti_aliasing` sections. By hand rather than `untagged`, whose error says only that
/// no variant matched: a map reports its own errors with their locations, and anything else is
/// told what was expected (`example` shows the map).
pub(crate) fn off_or_map<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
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
