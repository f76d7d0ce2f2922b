//! The plan, in two phases before any simulation starts. Phase 1 ([`complete`]) expands the
//! presets and writes out every default: the complete file. Phase 2 (here, one file per section:
//! `driveline`, `excitation`, `fatigue`, `sampling`, `outputs`) checks it, converts it to SI and
//! assembles the driveline models into a [`Plan`] with nothing optional left. A plan writes
//! itself back as the complete file plus what phase 2 derived (`resolved.yaml`), which resolves
//! to the same plan.

use crate::locate::{FieldLocations, Location};
use crate::spec::{CyclesOutput, DriveModesSpec, NonNegative, PipelineFile, Positive, RerunSpec};
use ptolife_load_spectra::{DriveMode, FiringHarmonic, MeasuredRecord, Playback, RotaryTiller};
use ptolife_stages::dynamics::gear::GearQuality;
use ptolife_stages::dynamics::model::DrivelineModel;
use ptolife_stages::dynamics::network::DrivelineNetwork;
use ptolife_stages::dynamics::output_sampler::AntiAliasingFilter;
use ptolife_stages::dynamics::simulate::{Governor, SimulationSettings};
use ptolife_stages::dynamics::speed::rad_per_s_to_rpm;
use ptolife_stages::dynamics::transmission_error::TransmissionErrorSummary;
use ptolife_stages::fatigue::histories::StressHistories;
use ptolife_stages::fatigue::load_factors::{GivenLoadFactors, PairLoadFactors};
use ptolife_stages::fatigue::rating::{FatigueRating, ModeRating};
use ptolife_stages::fatigue::tooth_rainflow::CycleRecording;
use ptolife_stages::fatigue::vocabulary::{RainflowMethod, ResiduePolicy};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

mod complete;
mod driveline;
pub use driveline::FILE_NETWORK;
mod excitation;
mod fatigue;
mod file_names;
mod footprint;
mod gears;
mod outputs;
mod sampling;

pub(crate) use complete::{lay_over, Lists};
pub(crate) use file_names::{is_folder_name, is_id};
pub(crate) use footprint::{CASE_RECORD_BYTES, REPORT_BYTES};
pub use sampling::FILTERED_ACCELERATIONS;

/// A pipeline that cannot be run as written: which file, which field, where, and what was
/// expected.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlanError {
    /// The file (or preset) the pipeline came from.
    pub file: String,
    /// Field path, `driveline.gears[2].module_mm`; empty for the file as a whole.
    pub path: String,
    /// Where the field is in the file, when it is written there.
    pub location: Option<Location>,
    /// What is wrong and what was expected.
    pub message: String,
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.location {
            write!(f, ":{}:{}", l.line, l.column)?;
        }
        if !self.path.is_empty() {
            write!(f, ": {}", self.path)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for PlanError {}

impl PlanError {
    /// serde_yaml's error `e` reading `file`, at field `path` when it is known. serde_yaml puts
    /// the location at the end of its message, which the error carries apart, and may start it
    /// with the field's path: `path` when that is known, else the path is taken from there.
    pub(crate) fn of_yaml(file: &str, path: Option<String>, e: &serde_yaml::Error) -> Self {
        let message = e.to_string();
        let message = message
            .rfind(" at line ")
            .map_or(message.as_str(), |i| &message[..i]);
        let (path, message) = match (path, message.split_once(": ")) {
            (Some(path), Some((prefix, rest)))
                if !prefix.contains(' ') && path.starts_with(prefix) =>
            {
                (path, rest)
            }
            (Some(path), _) => (path, message),
            (None, Some((prefix, rest))) if !prefix.contains(' ') => (prefix.to_string(), rest),
            (None, _) => (String::new(), message),
        };
        PlanError {
            file: file.into(),
            path,
            location: e.location().map(|l| Location {
                line: l.line(),
                column: l.column(),
            }),
            message: message.to_string(),
        }
    }
}

/// The stages of the chain, in order (docs/architecture.md).
pub const STAGE_CHAIN: [&str; 6] = [
    "simulate",
    "mesh_force",
    "tooth_stress",
    "rainflow",
    "damage",
    "report",
];

/// The stages a plan runs after `simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stages {
    /// `mesh_force`: the engaged pair's force and vibration.
    pub mesh_force: bool,
    /// `tooth_stress`: the stress of every tooth.
    pub tooth_stress: bool,
    /// `rainflow`: the cycles of every tooth.
    pub rainflow: bool,
    /// `damage`: Miner damage, life and safety factors.
    pub damage: bool,
    /// `report`: `report.html` and `report.md`.
    pub report: bool,
}

/// The fatigue chain's parameters, resolved.
#[derive(Debug, Clone)]
pub struct FatiguePlan {
    /// S-N curves, Miner rule and required life.
    pub rating: FatigueRating,
    /// Rainflow method.
    pub method: RainflowMethod,
    /// Turning-point gate \[Pa\].
    pub hysteresis_pa: f64,
    /// Residue policy.
    pub residue: ResiduePolicy,
    /// The load factors the user gives; the others each pair's ISO 6336-1 values.
    pub load_factors: GivenLoadFactors,
    /// Hours of the duty cycle in each drive mode, in the plan's order \[h\].
    pub duty_hours: Vec<f64>,
    /// Hours of the whole duty cycle \[h\].
    pub duty_total_h: f64,
    /// Grid of the tooth stresses, as a multiple of the output sample rate.
    pub oversampling: u32,
}

/// The PTO load of every mode.
#[derive(Debug, Clone, PartialEq)]
pub enum LoadPlan {
    /// The mode's torque, constant.
    Constant,
    /// A rotary tiller at the mode's mean torque.
    RotaryTiller(RotaryTiller),
    /// A measured record, checked and in SI units; the modes carry its mean torque and speed.
    Measured {
        /// The record.
        record: Arc<MeasuredRecord>,
        /// Repeated or played once.
        playback: Playback,
    },
}

impl LoadPlan {
    /// Whether each run draws a random process (and realizations differ).
    pub fn is_random(&self) -> bool {
        matches!(self, LoadPlan::RotaryTiller(t) if t.soil_std_ratio > 0.0)
    }
}

/// Which signal samples are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SignalsPlan {
    /// Every output sample.
    Full,
    /// Every n-th output sample.
    Decimated(u32),
    /// None.
    Off,
}

impl SignalsPlan {
    /// Keep one output sample in this many; `None` when no signal is written.
    pub fn decimation(self) -> Option<usize> {
        match self {
            SignalsPlan::Full => Some(1),
            SignalsPlan::Decimated(n) => Some(n as usize),
            SignalsPlan::Off => None,
        }
    }
}

/// Where the Rerun recording goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RecordingSink {
    /// An `.rrd` file: relative paths are in the output folder.
    Save(PathBuf),
    /// A viewer started from `PATH`; without one, the default file.
    Spawn,
    /// A running viewer at this URL.
    Connect(String),
}

/// The Rerun recording, resolved.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordingPlan {
    /// Where it goes.
    pub sink: RecordingSink,
    /// Each series keeps the smallest and largest of every this many output samples (1: all).
    pub decimation: u32,
}

/// The default recording file, in the output folder.
pub const DEFAULT_RECORDING_FILE: &str = "recording.rrd";

/// `outputs.signals: full` is refused above this many bytes of signal values (8 bytes each) per
/// run: the signals stream to disk, but a file this size is of no use to a reader and fills a
/// disk. 10 s of the 24 Table 5 modes are 0.55 GB.
pub const FULL_SIGNALS_LIMIT_BYTES: f64 = 2e9;

/// Bin width of `outputs.cycles: binned` \[Pa\]: 0.1 MPa moves no range by more than 0.05 MPa,
/// which changes a cycle's damage by k·0.05/σ, under 0.3 % at the 100 MPa and more where gear
/// damage arises.
pub const CYCLE_BIN_WIDTH_PA: f64 = 1e5;

/// Analysed durations up to this keep every cycle by default \[s\].
pub const ALL_CYCLES_DEFAULT_MAX_S: f64 = 60.0;

/// `outputs.cycles: all` is refused above this analysed duration \[s\]: about 1.3 MB of cycles per
/// simulated second and mode stay in memory until the mode ends.
pub const ALL_CYCLES_MAX_S: f64 = 600.0;

/// A drive mode with what the plan derived for it.
#[derive(Debug, Clone)]
pub struct PlannedMode {
    /// The mode.
    pub mode: DriveMode,
    /// The network it runs on: [`FILE_NETWORK`] or the driveline preset the mode names.
    pub network: String,
    /// The model of its network and gear position at its operating point: the loaded meshes'
    /// loaded k(φ) and every mesh's friction at this mode's speed.
    pub model: Arc<DrivelineModel>,
    /// Engine speed \[rad/s\].
    pub engine_speed_rad_per_s: f64,
    /// Mean engine torque \[N·m\].
    pub engine_torque_nm: f64,
    /// What the mode rates: each loaded gear's root and flanks, and which loaded mesh stresses
    /// which.
    pub histories: StressHistories,
    /// The loaded pairs' ISO 6336 strength factors and each history's permissible curve at this
    /// mode's speed.
    pub rating: ModeRating,
    /// The load factors of each loaded pair at this mode's load and speed, in the order of
    /// [`Self::loaded_meshes`].
    pub load_factors: Vec<PairLoadFactors>,
}

impl PlannedMode {
    /// Integration steps the mode takes in `plan` (on its fine grid when the tooth stresses or
    /// the anti-aliasing filter read one): its cost, to schedule the costliest modes first.
    pub fn estimated_steps(&self, plan: &Plan) -> f64 {
        plan.settings
            .estimated_steps(self.model.mesh_jumps_per_s(self.engine_speed_rad_per_s))
    }

    /// The model's indices of the meshes that carry the power, from the engine to the load.
    pub fn loaded_meshes(&self) -> &[usize] {
        &self.model.driveline().loaded_meshes
    }

    /// The mesh frequency of the `k`-th loaded mesh at the mode's engine speed \[Hz\].
    pub fn mesh_frequency_hz(&self, k: usize) -> f64 {
        self.model
            .mesh_frequency_hz(self.loaded_meshes()[k], self.engine_speed_rad_per_s)
    }

    /// The speed of the `k`-th loaded mesh's pinion over the engine's.
    pub fn pinion_speed_ratio(&self, k: usize) -> f64 {
        let driveline = self.model.driveline();
        let pinion = driveline.meshes[self.loaded_meshes()[k]].pinion;
        driveline.nominal_speed_ratios().expect("validated")[pinion].expect("validated")
    }

    /// The mode's torque on the `k`-th loaded mesh's pinion, which turns with its shaft: the
    /// engine's over the pinion's speed ratio \[N·m\].
    pub fn pinion_torque_nm(&self, k: usize) -> f64 {
        self.engine_torque_nm / self.pinion_speed_ratio(k)
    }

    /// The nominal force of the `k`-th loaded mesh along its line of action: the mode's pinion
    /// torque over the pinion's base radius \[N\].
    pub fn nominal_mesh_force_n(&self, k: usize) -> f64 {
        let driveline = self.model.driveline();
        let pinion = driveline.meshes[self.loaded_meshes()[k]].pinion;
        let base_radius = driveline
            .gear(pinion, "")
            .expect("validated")
            .geometry
            .base_radius_m();
        self.pinion_torque_nm(k) / base_radius
    }

    /// The static transmission error of the `k`-th loaded mesh under the mode's mean torques:
    /// its peak-to-peak and mesh harmonics over one mesh period.
    pub fn static_transmission_error(&self, k: usize) -> TransmissionErrorSummary {
        let period = self
            .model
            .static_transmission_error_m(self.loaded_meshes()[k], STATIC_TE_POINTS);
        TransmissionErrorSummary::of_period(&period).expect("a period has points")
    }
}

/// Phases of a mesh period the static transmission error is evaluated at: 1024 resolve the
/// loaded contact's ramps, each some 10 % of a period, by about 100 points.
const STATIC_TE_POINTS: usize = 1024;

/// CPU time of the whole chain per integration step \[s\]: on the 2-core VM of
/// docs/performance.md, the default sweep's 18.2–23.2 s of CPU over its 24 modes' 1.87e7
/// estimated steps (0.97–1.24 µs), 2026-12-21 to 12-25, with the instantaneous contact. A
/// study's points record only what their stages read and write no cycles or recording: on
/// 2026-12-25, when the default sweep took 0.94 µs a step, the design review took 335–343 s
/// over the 4.5e8 steps it simulates (0.75 µs), and the estimate errs high for them. Another
/// machine differs; the estimate says what a run will cost relative to another.
pub const CPU_S_PER_STEP: f64 = 1.0e-6;

/// The size of a run before it starts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlanCost {
    /// Modes × realizations.
    pub cases: usize,
    /// Driveline time they simulate, warm-up included \[s\].
    pub simulated_s: f64,
    /// Estimated CPU time \[s\].
    pub cpu_s: f64,
    /// Estimated bytes written ([`Plan::estimated_bytes`]).
    pub written_bytes: u64,
}

impl std::ops::Add for PlanCost {
    type Output = PlanCost;
    fn add(self, other: PlanCost) -> PlanCost {
        PlanCost {
            cases: self.cases + other.cases,
            simulated_s: self.simulated_s + other.simulated_s,
            cpu_s: self.cpu_s + other.cpu_s,
            written_bytes: self.written_bytes + other.written_bytes,
        }
    }
}

impl fmt::Display for PlanCost {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let seconds = |s: f64| {
            if s < 10.0 {
                format!("{s:.1}")
            } else {
                format!("{s:.0}")
            }
        };
        write!(
            f,
            "{} case{} ({} s of driveline time), about {} s of CPU, writing about {}",
            self.cases,
            if self.cases == 1 { "" } else { "s" },
            seconds(self.simulated_s),
            seconds(self.cpu_s),
            crate::run::free_space::shown(self.written_bytes)
        )
    }
}

/// A resolved, checked pipeline.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Name of the run.
    pub name: String,
    /// Output folder.
    pub output: PathBuf,
    /// The driveline's network and gear positions (SI).
    pub network: Arc<DrivelineNetwork>,
    /// The engine's rated speed \[r/min\]; modes above it are flagged.
    pub engine_rated_speed_rpm: f64,
    /// The drive modes, in the file's order.
    pub modes: Vec<PlannedMode>,
    /// Firing harmonics of the engine torque (empty: constant).
    pub harmonics: Vec<FiringHarmonic>,
    /// The load.
    pub load: LoadPlan,
    /// Seed of the random loads.
    pub seed: u64,
    /// Runs of each mode with a random load, each with a seed of its own.
    pub realizations: u32,
    /// Integration and sampling.
    pub settings: SimulationSettings,
    /// The acquisition's low-pass on the accelerations, unless off: designed for the fine grid,
    /// fed the mean accelerations over two of its periods.
    pub anti_aliasing: Option<AntiAliasingFilter>,
    /// Governor gains.
    pub governor: Governor,
    /// Samples per streamed block.
    pub block_samples: usize,
    /// Stages after `simulate`.
    pub stages: Stages,
    /// The fatigue rating.
    pub fatigue: FatiguePlan,
    /// Whether and how `signals/<mode_id>.parquet` are written.
    pub signals: SignalsPlan,
    /// What the rainflow stage keeps of the tooth stress cycles.
    pub cycles: CycleRecording,
    /// Whether `cycles/<mode_id>.parquet` is written (with `rainflow`): always from a file; not
    /// for a study's sensitivity points and uncertainty samples, whose tables are all the study
    /// reads of them.
    pub cycles_file: bool,
    /// The Rerun recording, unless `rerun: off`.
    pub recording: Option<RecordingPlan>,
    /// The pipeline file with every parameter written out.
    pub resolved: PipelineFile,
}

impl Plan {
    /// Parse and resolve the pipeline `text` read from `file`.
    pub fn from_yaml(file: &str, text: &str) -> Result<Self, PlanError> {
        if text.trim().is_empty() {
            return Err(PlanError {
                file: file.into(),
                path: String::new(),
                location: Some(Location { line: 1, column: 1 }),
                message: "the file is empty; expected a pipeline: name, driveline, drive_modes, \
                          stages (`ptolife presets show paper-table5` prints one)"
                    .into(),
            });
        }
        let locations = FieldLocations::of(text);
        retired_driveline_fields(file, text, &locations)?;
        let deserializer = serde_yaml::Deserializer::from_str(text);
        let spec: PipelineFile = serde_path_to_error::deserialize(deserializer).map_err(|e| {
            let path = e.path().to_string().trim_start_matches('.').to_string();
            PlanError::of_yaml(file, Some(path), e.inner())
        })?;
        // A key given twice is ambiguous, and the typed reading above keeps the last silently.
        if let Err(e) = serde_yaml::from_str::<serde_yaml::Value>(text) {
            return Err(PlanError::of_yaml(file, None, &e));
        }
        let base = Path::new(file)
            .parent()
            .filter(|p| !p.as_os_str().is_empty() && p.is_dir())
            .unwrap_or(Path::new("."));
        Resolver {
            file,
            locations: &locations,
            base,
        }
        .resolve(spec)
    }

    /// What the plan will cost: its cases (modes × realizations), the driveline seconds they
    /// simulate (warm-up included), the CPU time that takes at [`CPU_S_PER_STEP`] and the bytes
    /// it writes.
    pub fn cost(&self) -> PlanCost {
        let cases = self.modes.len() * self.realizations as usize;
        let steps: f64 = self
            .modes
            .iter()
            .map(|m| m.estimated_steps(self))
            .sum::<f64>()
            * f64::from(self.realizations);
        PlanCost {
            cases,
            simulated_s: cases as f64 * (self.settings.warmup_s + self.settings.duration_s),
            cpu_s: steps * CPU_S_PER_STEP,
            written_bytes: self.estimated_bytes(),
        }
    }

    /// The plan as a pipeline file, every parameter explicit.
    pub fn resolved_yaml(&self) -> String {
        format!(
            "# Resolved by ptolife {}: every parameter explicit. `ptolife run` on this file\n\
             # reproduces the run.\n{}",
            env!("CARGO_PKG_VERSION"),
            serde_yaml::to_string(&self.resolved).expect("the resolved plan serialises")
        )
    }
}

/// Refuse a `driveline` section written in the fields it had before it was a network, at the
/// field's line, saying how to write it now.
fn retired_driveline_fields(
    file: &str,
    text: &str,
    locations: &FieldLocations,
) -> Result<(), PlanError> {
    let Ok(doc) = serde_yaml::from_str::<serde_yaml::Value>(text) else {
        return Ok(());
    };
    let error = |path: String, message: String| PlanError {
        file: file.into(),
        location: locations.find(&path),
        path,
        message,
    };
    // A drive mode's own network is now a driveline preset.
    for (i, mode) in doc
        .get("drive_modes")
        .and_then(serde_yaml::Value::as_sequence)
        .into_iter()
        .flatten()
        .enumerate()
    {
        if mode.get("network").is_some() {
            return Err(error(
                format!("drive_modes[{i}].network"),
                "`network` is how earlier versions named a mode's own network; write the \
                 driveline preset it runs on: `driveline: shao2022-reduced`"
                    .into(),
            ));
        }
    }
    // The file's driveline, and each study variant's.
    let mut sections: Vec<(String, &serde_yaml::Mapping)> = Vec::new();
    if let Some(d) = doc.get("driveline").and_then(serde_yaml::Value::as_mapping) {
        sections.push(("driveline".into(), d));
    }
    for (name, variant) in doc
        .get("variants")
        .and_then(serde_yaml::Value::as_mapping)
        .into_iter()
        .flatten()
    {
        if let (Some(name), Some(d)) = (
            name.as_str(),
            variant
                .get("driveline")
                .and_then(serde_yaml::Value::as_mapping),
        ) {
            sections.push((format!("variants.{name}.driveline"), d));
        }
    }
    for (at, driveline) in sections {
        retired_fields_of(&at, driveline).map_err(|(path, message)| error(path, message))?;
    }
    Ok(())
}

/// The first field of the `driveline` section `driveline` at `at` that earlier versions had, as
/// (path, message saying how to write it now).
fn retired_fields_of(at: &str, driveline: &serde_yaml::Mapping) -> Result<(), (String, String)> {
    for (field, now) in crate::spec::RETIRED_DRIVELINE_FIELDS {
        if driveline.contains_key(field) {
            return Err((
                format!("{at}.{field}"),
                format!(
                    "`{field}` is how earlier versions wrote the paper's driveline; the \
                     driveline is now a network of bodies, gears, meshes, couplings and \
                     positions: write {now} (`ptolife presets show shao2022` prints the network)"
                ),
            ));
        }
    }
    Ok(())
}

struct Resolver<'a> {
    file: &'a str,
    locations: &'a FieldLocations,
    /// The pipeline file's folder, which relative data paths start from.
    base: &'a Path,
}

impl Resolver<'_> {
    fn error(&self, path: impl Into<String>, message: impl Into<String>) -> PlanError {
        let path = path.into();
        PlanError {
            file: self.file.into(),
            location: self.locations.find(&path),
            path,
            message: message.into(),
        }
    }

    /// A face whose load the simulation distributes (a lead modification or a misalignment on
    /// some mesh) takes no face load factor besides: it would count the distribution twice.
    fn check_face_load(
        &self,
        network: &DrivelineNetwork,
        fatigue: &FatiguePlan,
    ) -> Result<(), PlanError> {
        let lead = |b: usize| {
            network.bodies[b].gear.as_ref().is_some_and(|g| {
                let lead = &g.geometry.lead;
                lead.crowning_m > 0.0 || lead.end_relief_m > 0.0
            })
        };
        let simulated = network
            .meshes
            .iter()
            .find(|m| m.misalignment_m > 0.0 || lead(m.pinion) || lead(m.wheel));
        let factors = &fatigue.load_factors;
        let given = |f: Option<f64>| f.is_some_and(|v| v != 1.0);
        match simulated {
            Some(mesh) if given(factors.face_bending) || given(factors.face_contact) => {
                let field = if given(factors.face_contact) {
                    "kh_beta"
                } else {
                    "kf_beta"
                };
                Err(self.error(
                    format!("fatigue.load_factors.{field}"),
                    format!(
                        "mesh {} has a lead modification or a misalignment, so the simulation \
                         distributes the load across the face itself; leave the face load \
                         factors out",
                        mesh.name
                    ),
                ))
            }
            _ => Ok(()),
        }
    }

    fn resolve(&self, spec: PipelineFile) -> Result<Plan, PlanError> {
        let file_driveline = spec.driveline.clone();
        let spec = self.complete(spec)?;
        let stages = self.stages(&spec.stages)?;
        let driveline = self.network(
            driveline::FILE_NETWORK,
            &spec.driveline,
            Some(&file_driveline),
            "driveline",
        )?;
        let mut mode_specs = self.drive_modes(&spec.drive_modes)?;
        let harmonics = self.harmonics(&spec.excitation.engine)?;
        let sim = &spec.simulation;
        let load = self.load(&spec.excitation.load, sim.duration_s.0)?;
        if let LoadPlan::Measured { record, .. } = &load {
            for m in &mut mode_specs {
                m.pto_torque_nm = Positive(record.mean_torque_nm());
                if let Some(speed) = record.mean_speed_rad_per_s() {
                    m.pto_speed_rpm = Positive(rad_per_s_to_rpm(speed));
                }
            }
        }
        if sim.realizations == 0 {
            return Err(self.error("simulation.realizations", "expected at least 1"));
        }
        if sim.realizations > 1 && !load.is_random() {
            return Err(self.error(
                "simulation.realizations",
                format!(
                    "expected 1: a `{}` load is the same in every realization; Monte Carlo needs \
                     a random load (`rotary_tiller` with soil)",
                    spec.excitation.load.kind.name()
                ),
            ));
        }
        if sim.steps_per_sample == 0 {
            return Err(self.error("simulation.steps_per_sample", "expected at least 1"));
        }
        if sim.warmup_s.0 > sim.duration_s.0 {
            return Err(self.error(
                "simulation.warmup_s",
                format!(
                    "expected a warm-up no longer than the analysed duration ({} s), got {} s: \
                     the discarded part would be most of the run",
                    sim.duration_s.0, sim.warmup_s.0
                ),
            ));
        }
        let settings = SimulationSettings {
            duration_s: sim.duration_s.0,
            warmup_s: sim.warmup_s.0,
            sample_rate_hz: sim.sample_rate_hz.0,
            steps_per_sample: sim.steps_per_sample,
            margin_samples: 0,
            ..Default::default()
        };
        let anti_aliasing = self.anti_aliasing(&sim.anti_aliasing, &spec.fatigue, &settings)?;
        let block_samples = (sim.block_s.0 * settings.sample_rate_hz).round().max(1.0) as usize;

        let cycles = spec.outputs.cycles.expect("phase 1 states the cycles kept");
        if cycles == CyclesOutput::All && settings.duration_s > ALL_CYCLES_MAX_S {
            return Err(self.error(
                "outputs.cycles",
                format!(
                    "`all` keeps every cycle in memory, about 1.3 MB per simulated second and \
                     mode; expected `binned` for a run of more than {ALL_CYCLES_MAX_S} s \
                     (this one analyses {} s)",
                    settings.duration_s
                ),
            ));
        }
        let governor = Governor {
            proportional_nm_s_per_rad: sim.governor.proportional_nm_s_per_rad.0,
            integral_nm_per_rad: sim.governor.integral_nm_per_rad.0,
        };
        // The fine grid must fall on integration steps only when something reads it.
        let steps =
            (stages.tooth_stress || anti_aliasing.is_some()).then_some(sim.steps_per_sample);
        let fatigue = self.fatigue(&spec.fatigue, &mode_specs, steps)?;
        self.check_face_load(&driveline.network, &fatigue)?;
        let modes = self.plan_modes(&mode_specs, &driveline, &settings, &fatigue)?;
        let signals = self.signals(&spec, &settings, &modes)?;
        let recording = self.recording(&spec.rerun, &settings, &modes, stages)?;
        let output = PathBuf::from(spec.output.clone().expect("phase 1 names the output"));
        // The complete file and what this phase derived from the record and the models, so that
        // `resolved.yaml` reproduces the run alone.
        let mut resolved = spec.clone();
        resolved.drive_modes = DriveModesSpec::List(mode_specs);
        // A plan is one design: a study keeps its variants (`crate::study`).
        resolved.variants = None;
        resolved.sensitivity = None;
        resolved.uncertainty = None;
        resolved.calibration = None;
        if let (RerunSpec::Record(file), Some(plan)) = (&mut resolved.rerun, &recording) {
            file.decimation = Some(plan.decimation);
        }
        for (mesh, mm) in resolved
            .driveline
            .meshes
            .iter_mut()
            .flatten()
            .zip(&driveline.default_backlash_mm)
        {
            if let Some(mm) = mm {
                mesh.backlash_mm = Some(NonNegative(*mm));
            }
        }
        for gear in resolved.driveline.gears.iter_mut().flatten() {
            gear.accuracy_grade
                .get_or_insert(u32::from(GearQuality::DEFAULT_ACCURACY_GRADE));
        }
        Ok(Plan {
            name: spec.name.clone(),
            output,
            network: driveline.network,
            engine_rated_speed_rpm: driveline.engine_rated_speed_rpm,
            modes,
            harmonics,
            load,
            seed: sim.seed,
            realizations: sim.realizations,
            settings,
            anti_aliasing,
            governor,
            block_samples,
            stages,
            fatigue,
            signals,
            cycles: match cycles {
                CyclesOutput::All => CycleRecording::All,
                CyclesOutput::Binned => CycleRecording::Binned {
                    width_pa: CYCLE_BIN_WIDTH_PA,
                },
            },
            cycles_file: true,
            recording,
            resolved,
        })
    }

    fn stages(&self, names: &[String]) -> Result<Stages, PlanError> {
        for (i, name) in names.iter().enumerate() {
            let path = format!("stages[{i}]");
            let Some(position) = STAGE_CHAIN.iter().position(|s| s == name) else {
                return Err(self.error(
                    path,
                    format!(
                        "unknown stage `{name}`; the stages are {}",
                        STAGE_CHAIN.join(", ")
                    ),
                ));
            };
            if position != i {
                let expected = STAGE_CHAIN.get(i).map_or_else(
                    || "nothing after `report`".to_string(),
                    |s| format!("`{s}` here"),
                );
                return Err(self.error(
                    path,
                    format!(
                        "expected {expected}: the stages are a prefix of the chain {}",
                        STAGE_CHAIN.join(", ")
                    ),
                ));
            }
        }
        if names.is_empty() {
            return Err(self.error("stages", "expected at least `simulate`"));
        }
        Ok(Stages {
            mesh_force: names.len() >= 2,
            tooth_stress: names.len() >= 3,
            rainflow: names.len() >= 4,
            damage: names.len() >= 5,
            report: names.len() >= 6,
        })
    }
}

#[cfg(test)]
mod tests;
