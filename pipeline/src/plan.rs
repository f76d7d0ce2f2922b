//! The resolved plan: a pipeline file with its presets filled in, every parameter explicit and
//! checked, and the driveline models assembled, before any simulation starts. A plan writes
//! itself back as a pipeline file (`resolved.yaml`) that resolves to the same plan.

use crate::locate::{FieldLocations, Location};
use crate::recording::{
    budget_decimation, recorded_series, recording_bytes, RECORDING_BUDGET_BYTES,
    RECORDING_LIMIT_BYTES,
};
use crate::spec::{
    AntiAliasingSpec, CyclesOutput, DriveModeSpec, DriveModesSpec, DrivelineSpec, DutyCycleSpec,
    FatigueSpec, LoadKind, LoadSpec, LubricantSpec,
    PipelineFile, Positive, RecordingSpec, RerunSpec, SignalsOutput, SnCurveSpec, SoilSpec,
    StrengthSpec,
};
use crate::units;
use ptolife_load_spectra::{
    DriveMode, EngineTorque, FiringHarmonic, MeasuredRecord, Playback, RecordColumn, RotaryTiller,
    TillerField,
};
use ptolife_stages::dynamics::driveline::Support;
use ptolife_stages::dynamics::gear::{GearGeometry, GearMaterial};
use ptolife_stages::dynamics::mesh_stiffness::FrictionLaw;
use ptolife_stages::dynamics::model::{DrivelineModel, OperatingPoint};
use ptolife_stages::dynamics::output_sampler::{AntiAliasing, AntiAliasingFilter};
use ptolife_stages::dynamics::shao2022::Network;
use ptolife_stages::dynamics::shao2022::{GearParameters, Shao2022Parameters};
use ptolife_stages::dynamics::signal::SignalLayout;
use ptolife_stages::dynamics::simulate::{Governor, SimulationSettings};
use ptolife_stages::dynamics::speed::rad_per_s_to_rpm;
use ptolife_stages::dynamics::vocabulary::GearPosition;
use ptolife_stages::fatigue::rating::{
    FatigueRating, LongLife, PairRating, StrengthConditions, WorkHardening,
};
use ptolife_stages::fatigue::sn_curve::{DamageScatter, ScatterField, SnCurve, SnCurveField};
use ptolife_stages::fatigue::tooth_rainflow::CycleRecording;
use ptolife_stages::fatigue::tooth_stress::{LoadFactors, RimThickness};
use ptolife_stages::fatigue::vocabulary::{RainflowMethod, ResiduePolicy};
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

mod complete;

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

/// The stages of the chain, in order (DESIGN.md §2).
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
    /// ISO 6336 load factors.
    pub load_factors: LoadFactors,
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
    /// The model of its network and gear position at its operating point: the engaged mesh's
    /// loaded k(φ) and every mesh's friction at this mode's speed.
    pub model: Arc<DrivelineModel>,
    /// Engine speed \[rad/s\].
    pub engine_speed_rad_per_s: f64,
    /// Mean engine torque \[N·m\].
    pub engine_torque_nm: f64,
    /// Engaged mesh index in the model.
    pub engaged_mesh: usize,
    /// The engaged pair's ISO 6336 strength factors and permissible curves at this mode's speed.
    pub rating: PairRating,
}

impl PlannedMode {
    /// The engaged pair's mesh frequency at the mode's engine speed \[Hz\].
    pub fn mesh_frequency_hz(&self) -> f64 {
        self.model
            .mesh_frequency_hz(self.engaged_mesh, self.engine_speed_rad_per_s)
    }
}

/// A resolved, checked pipeline.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Name of the run.
    pub name: String,
    /// Output folder.
    pub output: PathBuf,
    /// The driveline parameters (SI).
    pub parameters: Shao2022Parameters,
    /// The network they build.
    pub network: Network,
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
    /// The acquisition's low-pass on the accelerations, unless off.
    pub anti_aliasing: Option<AntiAliasing>,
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
        let deserializer = serde_yaml::Deserializer::from_str(text);
        let spec: PipelineFile = serde_path_to_error::deserialize(deserializer).map_err(|e| {
            let location = e.inner().location().map(|l| Location {
                line: l.line(),
                column: l.column(),
            });
            let message = e.inner().to_string();
            // serde_yaml appends the location, which the error already carries.
            let mut message = match message.rfind(" at line ") {
                Some(i) => message[..i].to_string(),
                None => message,
            };
            let path = e.path().to_string().trim_start_matches('.').to_string();
            // It may also start with the path of the enclosing field.
            if let Some((prefix, rest)) = message.split_once(": ") {
                if !prefix.contains(' ') && path.starts_with(prefix) {
                    message = rest.to_string();
                }
            }
            PlanError {
                file: file.into(),
                path,
                location,
                message,
            }
        })?;
        let locations = FieldLocations::of(text);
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

    fn resolve(&self, spec: PipelineFile) -> Result<Plan, PlanError> {
        let spec = self.complete(spec)?;
        let stages = self.stages(&spec.stages)?;
        let parameters = self.parameters(&spec.driveline)?;
        let network = spec.driveline.network.expect("checked by `parameters`");
        let mut mode_specs = self.drive_modes(&spec.drive_modes)?;
        let harmonics = self.harmonics(&spec.excitation.engine)?;
        let sim = &spec.simulation;
        let (load, load_spec) = self.load(&spec.excitation.load, sim.duration_s.0)?;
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
        };
        let anti_aliasing = self.anti_aliasing(&sim.anti_aliasing, &spec.fatigue, &settings)?;
        let block_samples = (sim.block_s.0 * settings.sample_rate_hz).round().max(1.0) as usize;

        let cycles = match spec.outputs.cycles {
            Some(CyclesOutput::All) if settings.duration_s > ALL_CYCLES_MAX_S => {
                return Err(self.error(
                    "outputs.cycles",
                    format!(
                        "`all` keeps every cycle in memory, about 1.3 MB per simulated second and \
                         mode; expected `binned` for a run of more than {ALL_CYCLES_MAX_S} s \
                         (this one analyses {} s)",
                        settings.duration_s
                    ),
                ))
            }
            Some(CyclesOutput::All) => CyclesOutput::All,
            Some(CyclesOutput::Binned) => CyclesOutput::Binned,
            None if settings.duration_s <= ALL_CYCLES_DEFAULT_MAX_S => CyclesOutput::All,
            None => CyclesOutput::Binned,
        };
        let governor = Governor {
            proportional_nm_s_per_rad: sim.governor.proportional_nm_s_per_rad.0,
            integral_nm_per_rad: sim.governor.integral_nm_per_rad.0,
        };
        // The fine grid must fall on integration steps only when something reads it.
        let steps =
            (stages.tooth_stress || anti_aliasing.is_some()).then_some(sim.steps_per_sample);
        let (fatigue, fatigue_spec) = self.fatigue(&spec.fatigue, &mode_specs, steps)?;
        let modes = self.plan_modes(&mode_specs, &parameters, network, &settings, &fatigue)?;
        let signals = self.signals(&spec, &settings, &modes)?;
        let (recording, rerun_spec) = self.recording(&spec.rerun, &settings, &modes, stages)?;
        let mut resolved = spec.clone();
        resolved.rerun = rerun_spec;
        resolved.outputs.cycles = Some(cycles);
        resolved.excitation.load = load_spec;
        resolved.fatigue = fatigue_spec;
        resolved.drive_modes = DriveModesSpec::List(mode_specs);
        let output = PathBuf::from(spec.output.clone().expect("phase 1 names the output"));
        Ok(Plan {
            name: spec.name.clone(),
            output,
            parameters,
            network,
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
            recording,
            resolved,
        })
    }

    /// The recording: one sink, and a decimation that keeps it under
    /// [`RECORDING_BUDGET_BYTES`] unless given (and then under [`RECORDING_LIMIT_BYTES`]).
    fn recording(
        &self,
        spec: &RerunSpec,
        settings: &SimulationSettings,
        modes: &[PlannedMode],
        stages: Stages,
    ) -> Result<(Option<RecordingPlan>, RerunSpec), PlanError> {
        let RerunSpec::Record(spec) = spec else {
            return Ok((None, spec.clone()));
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
            let file = spec.save.as_deref().unwrap_or(DEFAULT_RECORDING_FILE);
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
                recorded_series(&layout, stages.tooth_stress)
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
        let resolved = RecordingSpec {
            save: match &sink {
                RecordingSink::Save(path) => Some(path.display().to_string()),
                _ => None,
            },
            spawn: spawn.then_some(true),
            connect: spec.connect.clone().filter(|_| !spawn),
            decimation: Some(decimation),
        };
        Ok((
            Some(RecordingPlan { sink, decimation }),
            RerunSpec::Record(resolved),
        ))
    }

    /// Which signal samples are written; `full` is refused above [`FULL_SIGNALS_LIMIT_BYTES`].
    fn signals(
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

    /// The load model, its fields checked against its kind, and the load section as resolved.
    fn load(&self, spec: &LoadSpec, duration_s: f64) -> Result<(LoadPlan, LoadSpec), PlanError> {
        let given = |name: &str, present: bool| present.then(|| name.to_string());
        let tiller_fields = [
            given("gearbox_ratio", spec.gearbox_ratio.is_some()),
            given("flanges", spec.flanges.is_some()),
            given("blades_per_flange", spec.blades_per_flange.is_some()),
            given("impact_ratio", spec.impact_ratio.is_some()),
            given("impact_decay", spec.impact_decay.is_some()),
            given("soil", spec.soil.is_some()),
        ];
        let measured_fields = [
            given("file", spec.file.is_some()),
            given("time", spec.time.is_some()),
            given("torque", spec.torque.is_some()),
            given("speed", spec.speed.is_some()),
            given("length", spec.length.is_some()),
        ];
        let refuse_foreign = |fields: &[Option<String>]| -> Result<(), PlanError> {
            match fields.iter().flatten().next() {
                Some(field) => Err(self.error(
                    format!("excitation.load.{field}"),
                    format!("`{field}` does not belong to a `{}` load", spec.kind.name()),
                )),
                None => Ok(()),
            }
        };
        match spec.kind {
            LoadKind::Constant => {
                refuse_foreign(&tiller_fields)?;
                refuse_foreign(&measured_fields)?;
                Ok((LoadPlan::Constant, spec.clone()))
            }
            LoadKind::RotaryTiller => {
                refuse_foreign(&measured_fields)?;
                let d = RotaryTiller::default();
                let tiller = RotaryTiller {
                    gearbox_ratio: spec.gearbox_ratio.map_or(d.gearbox_ratio, |v| v.0),
                    flanges: spec.flanges.unwrap_or(d.flanges),
                    blades_per_flange: spec.blades_per_flange.unwrap_or(d.blades_per_flange),
                    impact_ratio: spec.impact_ratio.map_or(d.impact_ratio, |v| v.0),
                    impact_decay: spec.impact_decay.map_or(d.impact_decay, |v| v.0),
                    soil_std_ratio: spec.soil.map_or(d.soil_std_ratio, |s| s.std_ratio.0),
                    soil_corner_hz: spec.soil.map_or(d.soil_corner_hz, |s| s.corner_hz.0),
                };
                tiller
                    .validate()
                    .map_err(|e| self.error(tiller_field_path(e.field), e.reason))?;
                let resolved = LoadSpec {
                    kind: LoadKind::RotaryTiller,
                    gearbox_ratio: Some(Positive(tiller.gearbox_ratio)),
                    flanges: Some(tiller.flanges),
                    blades_per_flange: Some(tiller.blades_per_flange),
                    impact_ratio: Some(crate::spec::NonNegative(tiller.impact_ratio)),
                    impact_decay: Some(Positive(tiller.impact_decay)),
                    soil: Some(SoilSpec {
                        std_ratio: crate::spec::NonNegative(tiller.soil_std_ratio),
                        corner_hz: Positive(tiller.soil_corner_hz),
                    }),
                    ..LoadSpec::default()
                };
                Ok((LoadPlan::RotaryTiller(tiller), resolved))
            }
            LoadKind::Measured => {
                refuse_foreign(&tiller_fields)?;
                self.measured(spec, duration_s)
            }
        }
    }

    /// Read and check a measured record; its path in the resolved plan is absolute.
    fn measured(
        &self,
        spec: &LoadSpec,
        duration_s: f64,
    ) -> Result<(LoadPlan, LoadSpec), PlanError> {
        let field = "excitation.load";
        let missing = |name: &str, what: &str| {
            self.error(
                format!("{field}.{name}"),
                format!("a `measured` load needs `{name}`: {what}"),
            )
        };
        let file = spec
            .file
            .as_ref()
            .ok_or_else(|| missing("file", "the CSV or Parquet record"))?;
        let time = spec
            .time
            .as_ref()
            .ok_or_else(|| missing("time", "{column: NAME, unit: s}"))?;
        let torque = spec
            .torque
            .as_ref()
            .ok_or_else(|| missing("torque", "{column: NAME, unit: N·m}"))?;
        let unit = |column: &str| {
            let path = format!("{field}.{column}.unit");
            move |e: units::UnknownUnit| self.error(path, e.to_string())
        };
        let time_scale = units::time_s(&time.unit).map_err(unit("time"))?;
        let torque_scale = units::torque_nm(&torque.unit).map_err(unit("torque"))?;
        let speed_scale = match &spec.speed {
            Some(s) => Some(units::speed_rad_per_s(&s.unit).map_err(unit("speed"))?),
            None => None,
        };
        let path = self.base.join(file);
        let path = path
            .canonicalize()
            .map_err(|e| self.error(format!("{field}.file"), format!("{}: {e}", path.display())))?;
        let mut names = vec![time.column.as_str(), torque.column.as_str()];
        names.extend(spec.speed.as_ref().map(|s| s.column.as_str()));
        let columns = ptolife_reports::read_columns(&path, &names)
            .map_err(|e| self.error(format!("{field}.file"), e.to_string()))?;
        let scaled = |i: usize, scale: f64| columns[i].iter().map(|x| x * scale).collect();
        let record = MeasuredRecord::new(
            scaled(0, time_scale),
            scaled(1, torque_scale),
            speed_scale.map(|s| scaled(2, s)),
        )
        .map_err(|e| {
            let name = match e.column {
                RecordColumn::Time => &time.column,
                RecordColumn::Torque => &torque.column,
                RecordColumn::Speed => {
                    &spec
                        .speed
                        .as_ref()
                        .expect("a speed error needs a speed")
                        .column
                }
            };
            self.error(
                format!("{field}.file"),
                format!(
                    "{}: column `{name}`, row {}: {}",
                    path.display(),
                    e.row + 1,
                    e.message
                ),
            )
        })?;
        if record.mean_torque_nm() <= 0.0 {
            return Err(self.error(
                format!("{field}.torque"),
                format!(
                    "the record's mean torque is {:.1} N·m; the PTO must deliver a positive mean torque",
                    record.mean_torque_nm()
                ),
            ));
        }
        if record.mean_speed_rad_per_s().is_some_and(|s| s <= 0.0) {
            return Err(self.error(format!("{field}.speed"), "the record's mean speed is zero"));
        }
        let playback = spec.length.unwrap_or(Playback::Repeat);
        if playback == Playback::Truncate && record.span_s() < duration_s {
            return Err(self.error(
                format!("{field}.length"),
                format!(
                    "`truncate` plays the record once, but it spans {:.3} s and the run analyses \
                     {duration_s} s; shorten `simulation.duration_s` or use `repeat`",
                    record.span_s()
                ),
            ));
        }
        let mut resolved = spec.clone();
        resolved.file = Some(path.display().to_string());
        resolved.length = Some(playback);
        Ok((
            LoadPlan::Measured {
                record: Arc::new(record),
                playback,
            },
            resolved,
        ))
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
                return Err(self.error(
                    path,
                    format!(
                        "expected `{}` here: the stages are a prefix of the chain {}",
                        STAGE_CHAIN[i],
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

    /// The anti-aliasing filter, checked against the fine grid it reads and the warm-up its
    /// lead-in comes out of.
    fn anti_aliasing(
        &self,
        spec: &AntiAliasingSpec,
        fatigue: &FatigueSpec,
        settings: &SimulationSettings,
    ) -> Result<Option<AntiAliasing>, PlanError> {
        let AntiAliasingSpec::Filter(f) = spec else {
            return Ok(None);
        };
        let path = "simulation.anti_aliasing";
        let filter = AntiAliasing {
            pass_band: f.pass_band.0,
            stop_band: f.stop_band.0,
            attenuation_db: f.attenuation_db.0,
        };
        if filter.pass_band >= filter.stop_band {
            return Err(self.error(
                format!("{path}.stop_band"),
                format!(
                    "expected more than the pass band's {}, got {}",
                    filter.pass_band, filter.stop_band
                ),
            ));
        }
        if filter.stop_band >= 1.0 {
            return Err(self.error(
                format!("{path}.stop_band"),
                format!(
                    "expected less than 1 (a fraction of the output rate), got {}",
                    filter.stop_band
                ),
            ));
        }
        if !(20.0..=200.0).contains(&filter.attenuation_db) {
            return Err(self.error(
                format!("{path}.attenuation_db"),
                format!("expected 20 to 200 dB, got {}", filter.attenuation_db),
            ));
        }
        let factor = fatigue.oversampling;
        if factor < 2 {
            return Err(self.error(
                "fatigue.oversampling",
                format!(
                    "expected at least 2: the anti-aliasing filter reads a grid finer than the \
                     output samples (or set {path}: off), got {factor}"
                ),
            ));
        }
        let delay_samples = AntiAliasingFilter::design(&filter, factor as usize).delay();
        let fine_rate = settings.sample_rate_hz * f64::from(factor);
        let lead_in_s = delay_samples as f64 / fine_rate;
        if settings.warmup_s < lead_in_s {
            return Err(self.error(
                "simulation.warmup_s",
                format!(
                    "expected at least the anti-aliasing filter's lead-in of {:.2} ms (or set \
                     {path}: off), got {} s",
                    1e3 * lead_in_s,
                    settings.warmup_s
                ),
            ));
        }
        Ok(Some(filter))
    }

    /// The fatigue section resolved: the plan's part and the section with every value written
    /// out.
    fn fatigue(
        &self,
        spec: &FatigueSpec,
        modes: &[DriveModeSpec],
        steps_per_sample: Option<u32>,
    ) -> Result<(FatiguePlan, FatigueSpec), PlanError> {
        if let Some(steps_per_sample) = steps_per_sample
            .filter(|&steps| spec.oversampling == 0 || steps % spec.oversampling != 0)
        {
            return Err(self.error(
                "fatigue.oversampling",
                format!(
                    "expected a divisor of simulation.steps_per_sample ({steps_per_sample}), so \
                     that the stress grid falls on integration steps; got {}",
                    spec.oversampling
                ),
            ));
        }
        let material = &spec.material;
        let curve = |name: &str, c: &Option<SnCurveSpec>| {
            let path = format!("fatigue.material.{name}");
            let c = c.as_ref().ok_or_else(|| {
                self.error(&path, "missing: give the curve, or a `preset` that does")
            })?;
            self.sn_curve(&path, c)
        };
        let (conditions, strength) = self.strength(&spec.strength, spec.long_life)?;
        let scatter =
            spec.scatter
                .map(|s| {
                    DamageScatter::new(s.life_ratio_n10_n90.0, s.curve_failure_probability.0)
                        .map_err(|e| {
                            let field = match e.field {
                                ScatterField::LifeScatterRatio => "life_ratio_n10_n90",
                                ScatterField::CurveProbability => "curve_failure_probability",
                            };
                            self.error(format!("fatigue.scatter.{field}"), e.reason)
                        })
                })
                .transpose()?;
        let rating = FatigueRating {
            bending: curve("bending", &material.bending)?,
            contact: curve("contact", &material.contact)?,
            conditions,
            rule: spec.miner,
            required_life_h: spec.required_life_h.0,
            scatter,
        };
        let f = &spec.load_factors;
        for (name, value) in [
            ("kf_beta", f.kf_beta),
            ("kf_alpha", f.kf_alpha),
            ("kh_beta", f.kh_beta),
            ("kh_alpha", f.kh_alpha),
        ] {
            if value.0 < 1.0 {
                return Err(self.error(
                    format!("fatigue.load_factors.{name}"),
                    format!(
                        "expected 1 or more (a load factor raises the load), got {}",
                        value.0
                    ),
                ));
            }
        }
        let (duty_cycle, duty_hours, duty_total_h) =
            self.duty_cycle(&spec.duty_cycle, modes, spec.required_life_h.0)?;

        let plan = FatiguePlan {
            rating,
            method: spec.rainflow.method,
            hysteresis_pa: spec.rainflow.hysteresis_mpa.0 * 1e6,
            residue: spec.residue,
            load_factors: LoadFactors {
                face_bending: f.kf_beta.0,
                transverse_bending: f.kf_alpha.0,
                face_contact: f.kh_beta.0,
                transverse_contact: f.kh_alpha.0,
            },
            duty_hours,
            duty_total_h,
            oversampling: spec.oversampling,
        };
        let resolved = FatigueSpec {
            duty_cycle,
            strength,
            ..spec.clone()
        };
        Ok((plan, resolved))
    }

    /// The conditions of the strength factors, and the section with the lubricant as a viscosity.
    fn strength(
        &self,
        spec: &StrengthSpec,
        long_life: LongLife,
    ) -> Result<(StrengthConditions, StrengthSpec), PlanError> {
        let path = "fatigue.strength";
        let viscosity = match (
            spec.lubricant.viscosity_40c_mm2_per_s,
            spec.lubricant.iso_vg,
        ) {
            (Some(v), None) | (None, Some(v)) => v.0,
            _ => {
                return Err(self.error(
                    format!("{path}.lubricant"),
                    "expected exactly one of `viscosity_40c_mm2_per_s` and `iso_vg`",
                ))
            }
        };
        let work_hardening = spec.work_hardening;
        if let WorkHardening::ThroughHardenedWheel { wheel_brinell_hb } = work_hardening {
            if !(wheel_brinell_hb.is_finite() && wheel_brinell_hb > 0.0) {
                return Err(self.error(
                    format!("{path}.work_hardening.wheel_brinell_hb"),
                    format!("expected a finite number greater than zero, got {wheel_brinell_hb}"),
                ));
            }
        }
        let conditions = StrengthConditions {
            viscosity_40c_mm2_per_s: viscosity,
            flank_roughness_rz_um: spec.flank_roughness_rz_um.0,
            root_roughness_rz_um: spec.root_roughness_rz_um.0,
            work_hardening,
            long_life,
        };
        let resolved = StrengthSpec {
            lubricant: LubricantSpec {
                viscosity_40c_mm2_per_s: Some(Positive(viscosity)),
                iso_vg: None,
            },
            ..spec.clone()
        };
        Ok((conditions, resolved))
    }

    /// The curve through the points of `spec`, each given by its stress or by the slope that
    /// leads to it.
    fn sn_curve(&self, path: &str, spec: &SnCurveSpec) -> Result<SnCurve, PlanError> {
        let mut points: Vec<(f64, f64)> = Vec::with_capacity(spec.points.len());
        for (i, p) in spec.points.iter().enumerate() {
            let at = format!("{path}.points[{i}]");
            let stress_pa = match (p.stress_mpa, p.slope, points.last()) {
                (Some(s), None, _) => s.0 * 1e6,
                (None, Some(k), Some(&(n0, s0))) => {
                    if p.cycles.0 <= n0 {
                        return Err(self.error(
                            format!("{at}.cycles"),
                            format!(
                                "cycles must rise from point to point: {} after {n0}",
                                p.cycles.0
                            ),
                        ));
                    }
                    s0 * (n0 / p.cycles.0).powf(1.0 / k.0)
                }
                (None, Some(_), None) => {
                    return Err(self.error(
                        format!("{at}.slope"),
                        "the first point needs `stress_mpa`: a slope leads from a previous point",
                    ))
                }
                (Some(_), Some(_), _) | (None, None, _) => {
                    return Err(self.error(at, "expected exactly one of `stress_mpa` and `slope`"))
                }
            };
            points.push((p.cycles.0, stress_pa));
        }
        SnCurve::new(points).map_err(|e| {
            let at = match e.field {
                SnCurveField::Points => format!("{path}.points"),
                SnCurveField::Cycles(i) => format!("{path}.points[{i}].cycles"),
                SnCurveField::Stress(i) => format!("{path}.points[{i}].stress_mpa"),
            };
            self.error(at, e.reason)
        })
    }

    /// Hours per mode and in all of the duty cycle, and the section written out as shares or
    /// hours of every mode.
    fn duty_cycle(
        &self,
        spec: &DutyCycleSpec,
        modes: &[DriveModeSpec],
        required_life_h: f64,
    ) -> Result<(DutyCycleSpec, Vec<f64>, f64), PlanError> {
        let path = "fatigue.duty_cycle";
        let (map, kind) = match (&spec.preset, &spec.hours, &spec.shares) {
            (Some(name), None, None) => {
                if name != "uniform" {
                    return Err(self.error(
                        format!("{path}.preset"),
                        format!("unknown duty-cycle preset `{name}`; expected uniform"),
                    ));
                }
                let all = modes
                    .iter()
                    .map(|m| (m.id.clone(), crate::spec::NonNegative(1.0)))
                    .collect();
                (all, "shares")
            }
            (None, Some(hours), None) => (hours.clone(), "hours"),
            (None, None, Some(shares)) => (shares.clone(), "shares"),
            _ => {
                return Err(self.error(
                    path,
                    "expected exactly one of `preset`, `hours` and `shares`",
                ))
            }
        };
        for id in map.keys() {
            if !modes.iter().any(|m| &m.id == id) {
                return Err(self.error(
                    format!("{path}.{kind}.{id}"),
                    format!(
                        "no drive mode `{id}` in this run; expected one of the drive_modes ids"
                    ),
                ));
            }
        }
        let sum: f64 = map.values().map(|v| v.0).sum();
        if sum <= 0.0 {
            return Err(self.error(
                format!("{path}.{kind}"),
                format!("expected some drive mode to get {kind} greater than zero"),
            ));
        }
        let of = |id: &str| map.get(id).map_or(0.0, |v| v.0);
        let (hours, total): (Vec<f64>, f64) = if kind == "hours" {
            (modes.iter().map(|m| of(&m.id)).collect(), sum)
        } else {
            (
                modes
                    .iter()
                    .map(|m| of(&m.id) / sum * required_life_h)
                    .collect(),
                required_life_h,
            )
        };
        let resolved = DutyCycleSpec {
            preset: None,
            hours: (kind == "hours").then(|| map.clone()),
            shares: (kind == "shares").then_some(map),
        };
        Ok((resolved, hours, total))
    }

    /// The preset (if any) with the file's fields laid over it.
    fn parameters(&self, d: &DrivelineSpec) -> Result<Shao2022Parameters, PlanError> {
        let need = |path: &str| {
            self.error(
                format!("driveline.{path}"),
                "missing: give it, or a `preset` that does",
            )
        };
        // The value of `$owner.$field`, a missing one reported at `$prefix` + the field's name.
        macro_rules! get {
            ($owner:expr, $prefix:literal, $field:ident) => {
                $owner
                    .$field
                    .ok_or_else(|| need(concat!($prefix, stringify!($field))))?
                    .0
            };
        }
        if d.network.is_none() {
            return Err(need("network"));
        }
        let m = d.material.as_ref().ok_or_else(|| need("material"))?;
        let material = GearMaterial {
            youngs_modulus_pa: get!(m, "material.", youngs_modulus_gpa) * 1e9,
            poisson_ratio: get!(m, "material.", poisson_ratio),
            density_kg_per_m3: get!(m, "material.", density_kg_per_m3),
        };
        if material.poisson_ratio >= 0.5 {
            return Err(self.error(
                "driveline.material.poisson_ratio",
                format!("expected less than 0.5, got {}", material.poisson_ratio),
            ));
        }
        let gears = d.gears.as_ref().ok_or_else(|| need("gears"))?;
        if gears.len() != 5 {
            return Err(self.error(
                "driveline.gears",
                format!("expected gears 1 to 5, got {} gears", gears.len()),
            ));
        }
        let gear = |i: usize| -> Result<GearParameters, PlanError> {
            let g = &gears[i];
            let at = |f: &str| format!("gears[{i}].{f}");
            let teeth = g.teeth.ok_or_else(|| need(&at("teeth")))?;
            if teeth < 8 {
                return Err(self.error(
                    format!("driveline.{}", at("teeth")),
                    format!(
                        "expected at least 8 teeth (a standard rack undercuts below), got {teeth}"
                    ),
                ));
            }
            let module_mm = g.module_mm.ok_or_else(|| need(&at("module_mm")))?.0;
            let bore_mm = g.bore_mm.ok_or_else(|| need(&at("bore_mm")))?.0;
            let geometry = GearGeometry::standard(
                teeth,
                module_mm * 1e-3,
                g.face_width_mm.ok_or_else(|| need(&at("face_width_mm")))?.0 * 1e-3,
                g.pressure_angle_deg
                    .ok_or_else(|| need(&at("pressure_angle_deg")))?
                    .0
                    .to_radians(),
                bore_mm * 0.5e-3,
            );
            if geometry.bore_radius_m >= geometry.root_radius_m() {
                return Err(self.error(
                    format!("driveline.{}", at("bore_mm")),
                    format!(
                        "expected less than the root diameter {:.1} mm, got {bore_mm}",
                        2e3 * geometry.root_radius_m()
                    ),
                ));
            }
            if let Err(rim) = RimThickness::of(&geometry) {
                return Err(self.error(
                    format!("driveline.{}", at("bore_mm")),
                    format!("gear {}: {rim}", i + 1),
                ));
            }
            Ok(GearParameters {
                geometry,
                lumped_mass_kg: g
                    .lumped_mass_kg
                    .ok_or_else(|| need(&at("lumped_mass_kg")))?
                    .0,
                lumped_inertia_kg_m2: g
                    .lumped_inertia_kg_m2
                    .ok_or_else(|| need(&at("lumped_inertia_kg_m2")))?
                    .0,
            })
        };
        let s = d.support.as_ref().ok_or_else(|| need("support"))?;
        Ok(Shao2022Parameters {
            material,
            gear1: gear(0)?,
            gear2: gear(1)?,
            gear3: gear(2)?,
            gear4: gear(3)?,
            gear5: gear(4)?,
            support: Support {
                lateral_stiffness_n_per_m: get!(s, "support.", lateral_stiffness_n_per_m),
                vertical_stiffness_n_per_m: get!(s, "support.", vertical_stiffness_n_per_m),
                lateral_damping_n_s_per_m: get!(s, "support.", lateral_damping_n_s_per_m),
                vertical_damping_n_s_per_m: get!(s, "support.", vertical_damping_n_s_per_m),
            },
            engine_inertia_kg_m2: get!(d, "", engine_inertia_kg_m2),
            load_inertia_kg_m2: get!(d, "", load_inertia_kg_m2),
            clutch_stiffness_nm_per_rad: get!(d, "", clutch_stiffness_nm_per_rad),
            clutch_damping_nm_s_per_rad: get!(d, "", clutch_damping_nm_s_per_rad),
            coupling_stiffness_nm_per_rad: get!(d, "", coupling_stiffness_nm_per_rad),
            coupling_damping_nm_s_per_rad: get!(d, "", coupling_damping_nm_s_per_rad),
            shaft_stiffness_nm_per_rad: get!(d, "", shaft_stiffness_nm_per_rad),
            shaft_damping_nm_s_per_rad: get!(d, "", shaft_damping_nm_s_per_rad),
            spline_stiffness_nm_per_rad: get!(d, "", spline_stiffness_nm_per_rad),
            spline_damping_nm_s_per_rad: get!(d, "", spline_damping_nm_s_per_rad),
            spline_radial_stiffness_n_per_m: get!(d, "", spline_radial_stiffness_n_per_m),
            spline_radial_damping_n_s_per_m: get!(d, "", spline_radial_damping_n_s_per_m),
            mesh_damping_ratio: get!(d, "", mesh_damping_ratio),
            friction_coefficient: get!(d, "", friction_coefficient),
            idle_drag_torque_nm: get!(d, "", idle_drag_torque_nm),
            mesh_damping_mass: d
                .mesh_damping_mass
                .ok_or_else(|| need("mesh_damping_mass"))?,
            mesh_contact: d.mesh_contact.ok_or_else(|| need("mesh_contact"))?,
            friction_law: match get!(d, "", friction_regularisation_m_per_s) {
                0.0 => FrictionLaw::Switch,
                velocity_m_per_s => FrictionLaw::Regularised { velocity_m_per_s },
            },
            engine_rated_speed_rpm: get!(d, "", engine_rated_speed_rpm),
        })
    }

    /// The drive modes of the complete file, their ids checked.
    fn drive_modes(&self, spec: &DriveModesSpec) -> Result<Vec<DriveModeSpec>, PlanError> {
        let DriveModesSpec::List(modes) = spec else {
            unreachable!("phase 1 expands the drive-mode preset")
        };
        let modes = modes.clone();
        if modes.is_empty() {
            return Err(self.error("drive_modes", "expected at least one drive mode"));
        }
        let mut seen = BTreeMap::new();
        for (i, m) in modes.iter().enumerate() {
            let valid = !m.id.is_empty()
                && m.id
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
            if !valid {
                return Err(self.error(
                    format!("drive_modes[{i}].id"),
                    format!(
                        "expected letters, digits, `-` and `_` (it names files), got `{}`",
                        m.id
                    ),
                ));
            }
            if let Some(first) = seen.insert(m.id.clone(), i) {
                return Err(self.error(
                    format!("drive_modes[{i}].id"),
                    format!("`{}` is already the id of drive_modes[{first}]", m.id),
                ));
            }
        }
        Ok(modes)
    }

    fn harmonics(&self, spec: &crate::spec::EngineSpec) -> Result<Vec<FiringHarmonic>, PlanError> {
        let list = spec
            .harmonics
            .as_deref()
            .expect("phase 1 expands the engine preset");
        let harmonics: Vec<FiringHarmonic> = list
            .iter()
            .map(|h| FiringHarmonic {
                order: h.order.0,
                amplitude_ratio: h.amplitude_ratio.0,
                phase_rad: h.phase_rad,
            })
            .collect();
        let engine = EngineTorque {
            mean_nm: 1.0,
            harmonics,
        };
        engine
            .validate()
            .map_err(|e| self.error(format!("excitation.engine.{}", e.field), e.reason))?;
        Ok(engine.harmonics)
    }

    /// Assemble one model per gear position in use and derive each mode's operating point;
    /// checks the sample rate against every mode's mesh frequencies.
    fn plan_modes(
        &self,
        specs: &[DriveModeSpec],
        parameters: &Shao2022Parameters,
        network: Network,
        settings: &SimulationSettings,
        fatigue: &FatiguePlan,
    ) -> Result<Vec<PlannedMode>, PlanError> {
        type ModelKey = (Network, GearPosition);
        let mut models: BTreeMap<ModelKey, (Arc<DrivelineModel>, f64)> = BTreeMap::new();
        specs
            .iter()
            .enumerate()
            .map(|(i, spec)| {
                let position = spec.gear_position;
                let network = spec.network.unwrap_or(network);
                let (model, ratio) = match models.get(&(network, position)) {
                    Some(m) => m.clone(),
                    None => {
                        let driveline = network.driveline(parameters, position).ok_or_else(|| {
                            self.error(
                                format!("drive_modes[{i}].gear_position"),
                                "the shao2022-reduced network models the 1000 position only (paper Eq. 12); use shao2022 for pto540 modes",
                            )
                        })?;
                        let wrap = |e: ptolife_stages::dynamics::driveline::ParameterError| {
                            self.error("driveline", format!("{}: {}", e.parameter, e.reason))
                        };
                        let ratio = driveline.transmission_ratio().map_err(wrap)?;
                        let model = Arc::new(DrivelineModel::new(driveline).map_err(wrap)?);
                        models.insert((network, position), (model.clone(), ratio));
                        (model, ratio)
                    }
                };
                let mode = DriveMode {
                    id: spec.id.clone(),
                    gear_position: position,
                    group: spec.group,
                    pto_speed_rpm: spec.pto_speed_rpm.0,
                    pto_torque_nm: spec.pto_torque_nm.0,
                };
                let engine_speed = mode.engine_speed_rad_per_s(ratio);
                let model = Arc::new(
                    model
                        .at_operating_point(&OperatingPoint {
                            engine_speed_rad_per_s: engine_speed,
                            engine_torque_nm: mode.engine_torque_nm(ratio),
                            load_torque_nm: mode.pto_torque_nm,
                        })
                        .map_err(|e| {
                            self.error(
                                format!("drive_modes[{i}]"),
                                format!("{}: {}", e.parameter, e.reason),
                            )
                        })?,
                );
                for (m, mesh) in model.driveline().meshes.iter().enumerate() {
                    let fm = model.mesh_frequency_hz(m, engine_speed);
                    if settings.sample_rate_hz <= 2.0 * fm {
                        return Err(self.error(
                            "simulation.sample_rate_hz",
                            format!(
                                "expected more than twice the mesh frequency of pair {} in mode {} ({fm:.1} Hz), got {}",
                                mesh.name, mode.id, settings.sample_rate_hz
                            ),
                        ));
                    }
                }
                let driveline = model.driveline();
                let engaged_mesh = driveline.engaged_mesh;
                let pinion = driveline.meshes[engaged_mesh].pinion;
                let pinion_speed = engine_speed
                    * driveline.nominal_speed_ratios().expect("validated")[pinion]
                        .expect("validated");
                let pair = driveline.gear_pair(engaged_mesh).expect("validated");
                let rating = fatigue
                    .rating
                    .for_pair(&pair, pinion_speed)
                    .map_err(|e| self.error("fatigue.material", e.to_string()))?;
                Ok(PlannedMode {
                    engine_torque_nm: mode.engine_torque_nm(ratio),
                    engaged_mesh,
                    engine_speed_rad_per_s: engine_speed,
                    rating,
                    model,
                    mode,
                })
            })
            .collect()
    }
}

/// Where a rotary tiller's field is written in the pipeline file.
fn tiller_field_path(field: TillerField) -> String {
    let within = match field {
        TillerField::SoilStdRatio => "soil.std_ratio",
        TillerField::SoilCornerHz => "soil.corner_hz",
        other => other.name(),
    };
    format!("excitation.load.{within}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use ptolife_stages::fatigue::vocabulary::MinerRule;

    fn plan(text: &str) -> Result<Plan, PlanError> {
        Plan::from_yaml("test.yaml", text)
    }

    /// The preset is written in mm, GPa and degrees and read back into SI, which can change the
    /// last bit of a value: equal to 1e-14.
    fn assert_gear_close(a: &GearParameters, b: &GearParameters) {
        let (ga, gb) = (&a.geometry, &b.geometry);
        assert_eq!(ga.teeth, gb.teeth);
        for (x, y) in [
            (ga.module_m, gb.module_m),
            (ga.face_width_m, gb.face_width_m),
            (ga.pressure_angle_rad, gb.pressure_angle_rad),
            (ga.bore_radius_m, gb.bore_radius_m),
            (a.lumped_mass_kg, b.lumped_mass_kg),
            (a.lumped_inertia_kg_m2, b.lumped_inertia_kg_m2),
        ] {
            assert!((x - y).abs() <= 1e-14 * y.abs(), "{x} vs {y}");
        }
    }

    const MINIMAL: &str = "name: t\ndriveline: {preset: shao2022}\ndrive_modes: {preset: table5, only: [pto1000-g06]}\nstages: [simulate, mesh_force]\n";

    #[test]
    fn a_preset_pipeline_resolves_and_its_resolved_file_resolves_to_the_same_plan() {
        let first = plan(MINIMAL).unwrap();
        assert_eq!(first.modes.len(), 1);
        assert!(first.stages.mesh_force);
        let preset = Shao2022Parameters::default();
        assert_gear_close(&first.parameters.gear2, &preset.gear2);
        assert!((first.parameters.material.youngs_modulus_pa / 206.8e9 - 1.0).abs() < 1e-14);
        assert_eq!(
            first.parameters.clutch_stiffness_nm_per_rad,
            preset.clutch_stiffness_nm_per_rad
        );
        let again = plan(&first.resolved_yaml()).unwrap();
        assert_eq!(again.resolved, first.resolved);
        assert_eq!(again.parameters, first.parameters);
        assert_eq!(again.harmonics, first.harmonics);
    }

    /// The numbers of a `Debug` rendering, and the rendering with each number replaced by `#`.
    fn numbers(debug: &str) -> (String, Vec<f64>) {
        let (mut shape, mut values) = (String::new(), Vec::new());
        let chars: Vec<char> = debug.chars().collect();
        let mut i = 0;
        while i < chars.len() {
            let starts = chars[i].is_ascii_digit()
                && (i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_'));
            if !starts {
                shape.push(chars[i]);
                i += 1;
                continue;
            }
            let start = i;
            while i < chars.len()
                && (chars[i].is_ascii_digit()
                    || chars[i] == '.'
                    || chars[i] == 'e'
                    || (chars[i] == '-' && chars[i - 1] == 'e'))
            {
                i += 1;
            }
            values.push(chars[start..i].iter().collect::<String>().parse().unwrap());
            shape.push('#');
        }
        (shape, values)
    }

    /// Equal in structure, and every number to 1e-14 relative: the files write lengths in mm,
    /// moduli in GPa and angles in degrees, whose conversion to SI can change the last bit.
    fn assert_same_values(file: impl fmt::Debug, library: impl fmt::Debug) {
        let (file, library) = (format!("{file:?}"), format!("{library:?}"));
        let ((fs, fv), (ls, lv)) = (numbers(&file), numbers(&library));
        assert_eq!(fs, ls);
        for (x, y) in fv.iter().zip(&lv) {
            assert!((x - y).abs() <= 1e-14 * y.abs(), "{x} vs {y} in {library}");
        }
    }

    #[test]
    fn the_preset_files_hold_the_libraries_documented_values() {
        let default = plan(crate::presets::pipeline_text("paper-table5").unwrap()).unwrap();
        assert_same_values(&default.parameters, Shao2022Parameters::default());
        let modes: Vec<_> = default.modes.iter().map(|m| &m.mode).collect();
        assert_same_values(modes, ptolife_load_spectra::table5());
        assert_same_values(
            &default.harmonics,
            EngineTorque::diesel_6cyl(1.0).harmonics,
        );
        let rating = &default.fatigue.rating;
        assert_same_values(
            rating.bending.points(),
            SnCurve::bending_18crnimo7_6().points(),
        );
        assert_same_values(
            rating.contact.points(),
            SnCurve::contact_18crnimo7_6().points(),
        );
        let reduced = plan(&MINIMAL.replace("shao2022}", "shao2022-reduced}")).unwrap();
        assert_eq!(reduced.network, Network::Shao2022Reduced);
        assert_same_values(&reduced.parameters, Shao2022Parameters::default());
        let constant = plan(&format!(
            "{MINIMAL}excitation: {{engine: {{preset: constant}}}}\n"
        ))
        .unwrap();
        assert!(constant.harmonics.is_empty());
    }

    #[test]
    fn an_override_changes_one_gear_and_keeps_the_rest() {
        let text = MINIMAL.replace(
            "{preset: shao2022}",
            "\n  preset: shao2022\n  gears:\n    - {}\n    - {face_width_mm: 30}\n",
        );
        let p = plan(&text).unwrap();
        assert!((p.parameters.gear2.geometry.face_width_m - 0.030).abs() < 1e-15);
        assert_gear_close(&p.parameters.gear1, &Shao2022Parameters::default().gear1);
        assert_gear_close(&p.parameters.gear4, &Shao2022Parameters::default().gear4);
    }

    #[test]
    fn errors_name_the_field_the_line_and_what_was_expected() {
        let text = "name: t\ndriveline:\n  preset: shao2022\n  gears:\n    - {}\n    - {}\n    - {module_mm: -4}\ndrive_modes: {preset: table5}\nstages: [simulate]\n";
        let e = plan(text).unwrap_err();
        assert_eq!(e.path, "driveline.gears[2].module_mm");
        assert_eq!(e.location.map(|l| l.line), Some(7));
        assert!(e.message.contains("greater than zero"), "{e}");

        let e = plan(&MINIMAL.replace("name: t", "name: t\nnmae: u")).unwrap_err();
        assert_eq!(e.location.map(|l| l.line), Some(2));
        assert!(e.message.contains("unknown field `nmae`"), "{e}");
    }

    #[test]
    fn stages_out_of_order_or_unknown_are_refused() {
        let e = plan(&MINIMAL.replace("mesh_force]", "mesh_force, rainflow]")).unwrap_err();
        assert_eq!(e.path, "stages[2]");
        assert!(e.message.contains("expected `tooth_stress`"), "{e}");
        let e = plan(&MINIMAL.replace("[simulate, mesh_force]", "[mesh_force]")).unwrap_err();
        assert!(e.message.contains("expected `simulate`"), "{e}");
        let e = plan(&MINIMAL.replace("mesh_force]", "mesh_farce]")).unwrap_err();
        assert!(e.message.contains("unknown stage"), "{e}");
    }

    #[test]
    fn the_fatigue_section_resolves_presets_and_user_curves() {
        let p =
            plan(&MINIMAL.replace("mesh_force]", "mesh_force, tooth_stress, rainflow, damage]"))
                .unwrap();
        assert!(p.stages.damage);
        assert_eq!(p.fatigue.rating.bending, SnCurve::bending_18crnimo7_6());
        assert_eq!(p.fatigue.rating.rule, MinerRule::Elementary);
        // Uniform duty cycle of one mode: all of the required life.
        assert_eq!(p.fatigue.duty_hours, vec![2000.0]);
        // A curve by stress and slope: 2150 MPa at 1e3, slope 8.74 to 3e6.
        let text = MINIMAL.replace(
            "stages:",
            "fatigue:\n  material:\n    preset: 18CrNiMo7-6-case-carburized\n    bending:\n      points:\n        - { cycles: 1.0e3, stress_mpa: 2150 }\n        - { cycles: 3.0e6, slope: 8.74 }\n  duty_cycle: { hours: { pto1000-g06: 500 } }\nstages:",
        );
        let p = plan(&text).unwrap();
        let (n, s) = p.fatigue.rating.bending.knee();
        assert_eq!(n, 3e6);
        // 2150·(1e3/3e6)^(1/8.74) = 859.9 MPa.
        assert!((s / 859.9e6 - 1.0).abs() < 1e-3, "{s}");
        assert_eq!(p.fatigue.duty_total_h, 500.0);
        let again = plan(&p.resolved_yaml()).unwrap();
        assert_eq!(again.fatigue.rating, p.fatigue.rating);
    }

    #[test]
    fn bad_fatigue_input_names_the_field() {
        let curve = |points: &str| {
            MINIMAL.replace(
                "stages:",
                &format!("fatigue:\n  material:\n    bending:\n      points: {points}\n    contact:\n      points: [{{cycles: 1.0e5, stress_mpa: 2400}}, {{cycles: 5.0e7, stress_mpa: 1500}}]\nstages:"),
            )
        };
        for (points, path, message) in [
            (
                "[{cycles: 1.0e3, stress_mpa: 2150}, {cycles: 3.0e6, slope: -8}]",
                "fatigue.material.bending.points[1].slope",
                "greater than zero",
            ),
            (
                "[{cycles: 1.0e3, stress_mpa: 0}, {cycles: 3.0e6, stress_mpa: 860}]",
                "fatigue.material.bending.points[0].stress_mpa",
                "greater than zero",
            ),
            (
                "[{cycles: 3.0e6, stress_mpa: 2150}, {cycles: 1.0e3, stress_mpa: 860}]",
                "fatigue.material.bending.points[1].cycles",
                "cycles must rise",
            ),
            (
                "[{cycles: 1.0e3, stress_mpa: 800}, {cycles: 3.0e6, stress_mpa: 860}]",
                "fatigue.material.bending.points[1].stress_mpa",
                "stress must fall",
            ),
        ] {
            let e = plan(&curve(points)).unwrap_err();
            assert_eq!(e.path, path, "{e}");
            assert!(e.message.contains(message), "{e}");
            assert_eq!(e.location.map(|l| l.line), Some(7), "{e}");
        }
        let duty = |map: &str| {
            MINIMAL.replace(
                "stages:",
                &format!("fatigue:\n  duty_cycle: {map}\nstages:"),
            )
        };
        let e = plan(&duty("{ shares: { pto1000-g07: 1 } }")).unwrap_err();
        assert_eq!(e.path, "fatigue.duty_cycle.shares.pto1000-g07");
        assert!(e.message.contains("no drive mode `pto1000-g07`"), "{e}");
        let e = plan(&duty("{ shares: { pto1000-g06: -0.5 } }")).unwrap_err();
        assert!(e.message.contains("zero or more"), "{e}");
        assert_eq!(e.location.map(|l| l.line), Some(5));
        let e = plan(&duty("{ preset: uniform, hours: {} }")).unwrap_err();
        assert!(e.message.contains("exactly one of"), "{e}");
    }

    #[test]
    fn cross_field_checks_point_at_the_field() {
        let text = MINIMAL.replace("stages:", "simulation: {sample_rate_hz: 1000}\nstages:");
        let e = plan(&text).unwrap_err();
        assert_eq!(e.path, "simulation.sample_rate_hz");
        assert_eq!(e.location.map(|l| l.line), Some(4));
        let text = MINIMAL
            .replace("preset: shao2022}", "preset: shao2022-reduced}")
            .replace("only: [pto1000-g06]", "only: [pto540-g06]");
        let e = plan(&text).unwrap_err();
        assert!(e.message.contains("1000 position only"), "{e}");
    }

    #[test]
    fn the_recording_resolves_its_sink_and_decimation() {
        // The default run's recording: in the output folder, decimated to the budget.
        let default = crate::presets::pipeline_text("paper-table5").unwrap();
        let recording = plan(default).unwrap().recording.unwrap();
        assert_eq!(recording.sink, RecordingSink::Save("recording.rrd".into()));
        assert_eq!(recording.decimation, 17);
        let off = plan(&format!("{MINIMAL}rerun: off\n")).unwrap();
        assert!(off.recording.is_none());
        let spawn = plan(&format!("{MINIMAL}rerun: {{spawn: true, decimation: 2}}\n")).unwrap();
        assert_eq!(
            spawn.recording,
            Some(RecordingPlan {
                sink: RecordingSink::Spawn,
                decimation: 2
            })
        );
        // Every sample of a 24-mode, 600 s sweep would be tens of GB: refused, with the
        // smallest decimation that fits the limit.
        let long = default.replace("duration_s: 10", "duration_s: 600")
            + "\n"
            + "outputs: { signals: off }\n";
        let long = long.replace(
            "rerun: { save: recording.rrd }",
            "rerun: { save: recording.rrd, decimation: 1 }",
        );
        let e = plan(&long).unwrap_err();
        assert_eq!(e.path, "rerun.decimation");
        assert!(e.message.contains("above the limit of 2 GB"), "{e}");
    }

    #[test]
    fn the_libraries_rules_are_reported_at_the_files_own_paths() {
        let with = |section: &str| MINIMAL.replace("stages:", &format!("{section}stages:"));
        for (section, path, line, message) in [
            (
                "excitation:\n  load: { kind: rotary_tiller, flanges: 0 }\n",
                "excitation.load.flanges",
                5,
                "at least 1",
            ),
            (
                "excitation:\n  load:\n    kind: rotary_tiller\n    blades_per_flange: 0\n",
                "excitation.load.blades_per_flange",
                7,
                "at least 1",
            ),
            (
                "excitation:\n  engine:\n    harmonics: [{order: 3, amplitude_ratio: 0.8}, {order: 50, amplitude_ratio: 0.1}]\n",
                "excitation.engine.harmonics[1].order",
                6,
                "multiple of 0.5 between 0.5 and 48",
            ),
            (
                "fatigue: { scatter: { life_ratio_n10_n90: 3, curve_failure_probability: 1.5 } }\n",
                "fatigue.scatter.curve_failure_probability",
                4,
                "between 0 and 1",
            ),
            (
                "fatigue:\n  material:\n    bending: { points: [{cycles: 1.0e3, stress_mpa: 2150}] }\n",
                "fatigue.material.bending.points",
                6,
                "at least two points",
            ),
            (
                "fatigue:\n  strength:\n    work_hardening: { pairing: through_hardened_wheel, wheel_brinell_hb: -200 }\n",
                "fatigue.strength.work_hardening.wheel_brinell_hb",
                6,
                "greater than zero",
            ),
        ] {
            let e = plan(&with(section)).unwrap_err();
            assert_eq!(e.path, path, "{e}");
            assert_eq!(e.location.map(|l| l.line), Some(line), "{e}");
            assert!(e.message.contains(message), "{e}");
        }
        // Every field of a tiller has its place in the file, the soil's in its own section.
        let paths: Vec<String> = TillerField::ALL
            .into_iter()
            .map(tiller_field_path)
            .collect();
        assert_eq!(
            paths,
            [
                "excitation.load.gearbox_ratio",
                "excitation.load.flanges",
                "excitation.load.blades_per_flange",
                "excitation.load.impact_ratio",
                "excitation.load.impact_decay",
                "excitation.load.soil.std_ratio",
                "excitation.load.soil.corner_hz",
            ]
        );
    }
}
