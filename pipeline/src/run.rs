//! Running a plan in two halves: the cases' results ([`simulate_cases`]: one task per drive mode
//! and realization, the costliest first, each a [`ModeChain`] of the plan's stages over sample
//! blocks ([`chain`]) with the mode's writers beside it ([`outputs`])), then the run's tables once
//! every case is done ([`results`], [`rating`], the report's input in [`report`]); a shard does
//! only the first half, a merge only the second ([`CaseSource`]). A progress bar
//! ([`progress`]); every output written into a staging folder ([`staging`]) that replaces the
//! output folder only when the whole run has succeeded, under a lock, and only when the folder
//! is ptolife's to replace ([`ownership`]) and its file system has room ([`free_space`]); the
//! recording's stream opened before and closed after ([`session`]).

pub mod chain;
pub mod free_space;
mod outputs;
pub mod ownership;
mod progress;
mod rating;
mod report;
mod rerate;
mod results;
mod schedule;
mod session;
mod staging;

pub(crate) use report::utc_date;
pub(crate) use rerate::rates_alike;
pub(crate) use session::check_recording_target;
pub(crate) use staging::Staging;
pub use staging::StagingPolicy;

pub use chain::{
    ModeChain, ModeOutcome, ModeOutput, OutputSignals, SignalCollector, StageTimer, Timed,
};

use crate::plan::{Plan, PlannedMode, SignalsPlan};
use crate::recording::{record_rainflow, ModeRecorder, RecordedRainflow, RecordingError};
use outputs::{write_cycles, write_spectra, SignalsOutput};
pub use ownership::OutputKind;
use progress::Progress;
use ptolife_reports::{
    natural_modes_frame, rating_frame, summary_frame, timings_frame, write_csv, write_parquet,
    DamageRow, ModeTraces, PositionModes, StageTimings, SummaryRow, TableError,
};
use ptolife_stages::dynamics::signal::{Quantity, Signal};
use ptolife_stages::dynamics::simulate::SimulationError;
use ptolife_stages::fatigue::damage::{GearDamage, GearDutyCycle};
use ptolife_stages::fatigue::from_to::FromToMatrix;
use ptolife_stages::fatigue::histories::StressHistory;
use report::{write_run_report, TraceRecorder, STRESS_CLASSES};
use rerun::RecordingStream;
use results::{
    record_run_summary, summary_row, write_damage, write_mesh_stiffness, MeshStiffnessTables,
};
use schedule::longest_first;
use session::RecordingSession;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How to run a plan.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Output folder instead of the plan's.
    pub output: Option<PathBuf>,
    /// Worker threads (default: one per core).
    pub threads: Option<usize>,
    /// Draw the progress bar (only when stderr is a terminal).
    pub progress: bool,
    /// What to do about other runs of the same output folder.
    pub staging: StagingPolicy,
}

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// A drive mode's simulation failed (it diverged).
    #[error("{0}")]
    Simulation(#[from] SimulationError),
    /// An output could not be written.
    #[error("writing the outputs: {0}")]
    Table(#[from] TableError),
    /// The report could not be drawn or written.
    #[error("writing the report: {0}")]
    Report(#[from] ptolife_reports::ReportError),
    /// A file or folder operation failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: String,
        /// What happened.
        source: std::io::Error,
    },
    /// The output folder cannot be written: bad input, found before anything is simulated.
    #[error("output folder {path}: {source}")]
    Output {
        /// The folder.
        path: String,
        /// What happened.
        source: std::io::Error,
    },
    /// The output folder (or the recording's file) is not ptolife's to replace: bad input,
    /// found before anything is written.
    #[error("{0}")]
    Foreign(ownership::Foreign),
    /// The run is complete, but the old output had come to hold what ptolife did not write:
    /// the old output stays, the new one is kept beside it.
    #[error("{reason}; the run's complete output is kept beside it in {kept}")]
    Unplaced {
        /// Why the old output could not be replaced.
        reason: Box<RunError>,
        /// Where the new output is.
        kept: String,
    },
    /// The output's file system has too little room for what the run will write: bad input,
    /// found before anything is written.
    #[error(
        "{output}: the run will write about {}, but its file system ({file_system}) has {} \
         free; free some space or give another --out (nothing was written)",
        free_space::shown(*.needed_bytes),
        free_space::shown(*.free_bytes)
    )]
    NoSpace {
        /// The output folder.
        output: String,
        /// The existing folder whose file system was asked.
        file_system: String,
        /// The plan's estimate of what it writes.
        needed_bytes: u64,
        /// What the file system has free.
        free_bytes: u64,
    },
    /// Another run holds the output folder's lock.
    #[error("{output} is being written by another ptolife run (pid {holder}); wait for it, or give --wait")]
    Busy {
        /// The output folder.
        output: String,
        /// The pid the lock file names.
        holder: String,
    },
    /// A shard cannot be run or merged as asked: bad input (a folder of another plan, a missing
    /// or corrupt shard), found before anything is written.
    #[error("{0}")]
    ShardInput(String),
    /// SIGINT or SIGTERM came: the run stopped and wrote nothing.
    #[error("interrupted by {}: stopped, the staged outputs removed, the output folder as it was", .0.name())]
    Interrupted(crate::interrupt::Interruption),
    /// SIGINT or SIGTERM stopped a shard, which kept the cases that had finished.
    #[error("interrupted by {}: {folder} keeps the {kept} of its {cases} case(s) that finished; `--resume` runs the others", .signal.name())]
    ShardStopped {
        /// The signal.
        signal: crate::interrupt::Interruption,
        /// The shard folder.
        folder: String,
        /// Cases in its manifest.
        kept: usize,
        /// Cases of the shard.
        cases: usize,
    },
    /// The thread pool could not be built.
    #[error("--threads: {0}")]
    Threads(String),
    /// The recording could not be sent.
    #[error("{0}")]
    Recording(#[from] RecordingError),
    /// The recording's file cannot be written or its viewer is not there: bad input, found
    /// before anything is simulated.
    #[error("rerun: {target}: {message}")]
    RecordingInput {
        /// The file or URL.
        target: String,
        /// What happened.
        message: String,
    },
}

/// What a finished run produced.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The output folder.
    pub output: PathBuf,
    /// One summary row per drive mode, in the plan's order.
    pub rows: Vec<SummaryRow>,
    /// Wall time of each stage per mode, in the plan's order.
    pub timings: Vec<StageTimings>,
    /// With the damage stage: each gear in each failure mode over the duty cycle.
    pub duty_cycle: Vec<GearDutyCycle>,
    /// With the damage stage: each gear in each failure mode and drive mode (`damage.*`).
    pub damage: Vec<DamageRow>,
    /// Wall time of the whole run.
    pub elapsed: Duration,
}

pub(crate) fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Run `plan`, writing its outputs (docs/results.md) into the output folder.
pub fn run(plan: &Plan, options: &RunOptions) -> Result<RunReport, RunError> {
    let output = options
        .output
        .clone()
        .unwrap_or_else(|| plan.output.clone());
    let mut reports = run_all(&[(plan, output)], options)?;
    Ok(reports.pop().expect("one plan, one report"))
}

/// One case of a run: a plan (by its index among the run's plans), one of its drive modes (by
/// index) and a realization.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) struct CaseRef {
    pub(crate) plan: usize,
    pub(crate) mode: usize,
    pub(crate) realization: u32,
}

/// Every case of `plans` in the order their results are laid out: plan by plan, in each every
/// mode of realization 0, then of 1, …
pub(crate) fn all_cases(plans: &[&Plan]) -> Vec<CaseRef> {
    plans
        .iter()
        .enumerate()
        .flat_map(|(plan, p)| {
            (0..p.realizations).flat_map(move |realization| {
                (0..p.modes.len()).map(move |mode| CaseRef {
                    plan,
                    mode,
                    realization,
                })
            })
        })
        .collect()
}

/// The folders of the files a drive mode writes in realization 0, each `<folder>/<mode_id>.parquet`.
pub(crate) const MODE_FOLDERS: [&str; 3] = ["signals", "cycles", "spectra"];

/// The file of `mode_id` in one of [`MODE_FOLDERS`], relative to the run's folder.
pub(crate) fn mode_file(folder: &str, mode_id: &str) -> PathBuf {
    Path::new(folder).join(format!("{mode_id}.parquet"))
}

/// The folder of the per-mode recordings a shard writes (`<folder>/<mode_id>.rrd`).
pub(crate) const MODE_RECORDINGS: &str = "recording";

/// What a plan's cases take of another plan's ([`run_all_from`]'s `rated_from`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reuse {
    /// Its stresses and counted cycles: only the damage stage runs again ([`rerate`]).
    Stresses,
    /// Its simulation: the stages after it run again on its blocks.
    Simulation,
}

/// Where the results of a run's cases come from.
pub(crate) enum CaseSource<'a> {
    /// Simulated here, on the run's pool.
    Simulate,
    /// Read back, as a merge of shards does: given a plan's index, the folder its per-mode files
    /// go to and its recording, that plan's results in case order ([`all_cases`]).
    Recorded(&'a RecordedCases<'a>),
}

/// What [`CaseSource::Recorded`] calls for each plan.
pub(crate) type RecordedCases<'a> =
    dyn Fn(usize, &Path, Option<&RecordingStream>) -> Result<Vec<ModeResult>, RunError> + 'a;

/// Where the cases of one plan write: its per-mode files, its recording.
pub(crate) struct CaseTarget<'a> {
    pub(crate) plan: &'a Plan,
    pub(crate) dir: &'a Path,
    pub(crate) recording: CaseRecording<'a>,
    /// The plans (by index among the run's) rated on its cases' stresses ([`rerate`]): each of
    /// its cases rates theirs as soon as it is done, and keeps nothing of it after.
    pub(crate) dependents: Vec<usize>,
    /// The plans (by index) whose stages its cases' simulation feeds besides its own
    /// ([`ModeChain::with_dependents`]).
    pub(crate) sharing: Vec<usize>,
}

/// Where a case's recorded series go.
#[derive(Clone, Copy)]
pub(crate) enum CaseRecording<'a> {
    /// Not recorded.
    Off,
    /// Into the run's one stream.
    Shared(&'a RecordingStream),
    /// Into a file of the mode's own, `<dir>/recording/<mode_id>.rrd` (a shard's, for the merge
    /// to put together).
    PerMode,
}

/// Run several plans, each into its output folder, as one set of cases on one thread pool: the
/// costliest case first over all of them, so that a study's variants, points and samples share
/// the cores to the end. Each plan's folder is staged and committed as `run` does; a failed case
/// commits none.
pub fn run_all(
    plans: &[(&Plan, PathBuf)],
    options: &RunOptions,
) -> Result<Vec<RunReport>, RunError> {
    run_all_from(
        plans,
        options,
        &CaseSource::Simulate,
        &vec![None; plans.len()],
    )
}

/// [`run_all`] with the cases' results from `source`. A plan whose `rated_from` names another
/// plan ([`rerate::rates_alike`]) is not simulated when the source simulates: its cases are
/// that plan's stresses and cycles rated again ([`Reuse::Stresses`]), or its own stages on that
/// plan's simulation ([`Reuse::Simulation`]).
pub(crate) fn run_all_from(
    plans: &[(&Plan, PathBuf)],
    options: &RunOptions,
    source: &CaseSource,
    rated_from: &[Option<(usize, Reuse)>],
) -> Result<Vec<RunReport>, RunError> {
    let started = Instant::now();
    // Every plan's recording outside its folder first, as the folders are checked first in
    // `Staging::new`: a refusal finds nothing made.
    for (plan, output) in plans {
        check_recording_target(plan, output, options.staging.force)?;
    }
    let mut prepared = Vec::new();
    for (plan, output) in plans {
        let staging = Staging::new(
            output,
            OutputKind::Run,
            || plan.estimated_bytes(),
            options.staging,
        )?;
        let recording =
            RecordingSession::open(plan, output, staging.path(), options.staging.force)?;
        let prologue = write_prologue(plan, staging.path())?;
        prepared.push((staging, recording, prologue));
    }
    let results = match source {
        CaseSource::Simulate => {
            let targets: Vec<CaseTarget> = plans
                .iter()
                .zip(&prepared)
                .enumerate()
                .map(|(p, ((plan, _), (staging, recording, _)))| CaseTarget {
                    plan,
                    dir: staging.path(),
                    recording: recording
                        .as_ref()
                        .map_or(CaseRecording::Off, |r| CaseRecording::Shared(r.stream())),
                    dependents: (0..rated_from.len())
                        .filter(|&d| rated_from[d] == Some((p, Reuse::Stresses)))
                        .collect(),
                    sharing: (0..rated_from.len())
                        .filter(|&d| rated_from[d] == Some((p, Reuse::Simulation)))
                        .collect(),
                })
                .collect();
            let plans: Vec<&Plan> = plans.iter().map(|(plan, _)| *plan).collect();
            let cases = all_cases(&plans);
            let simulated: Vec<CaseRef> = cases
                .iter()
                .copied()
                .filter(|c| rated_from[c.plan].is_none())
                .collect();
            let results = simulate_cases(&targets, &simulated, options)?;
            rerate::complete(&cases, simulated.into_iter().zip(results))?
        }
        CaseSource::Recorded(read) => {
            let mut all = Vec::new();
            for (p, (staging, recording, _)) in prepared.iter().enumerate() {
                let stream = recording.as_ref().map(RecordingSession::stream);
                all.extend(read(p, staging.path(), stream)?);
            }
            all
        }
    };
    let mut results = results.into_iter();
    let mut reports = Vec::new();
    for ((plan, output), (staging, recording, prologue)) in plans.iter().zip(prepared) {
        let own = results
            .by_ref()
            .take(plan.modes.len() * plan.realizations as usize)
            .collect();
        let tables = write_epilogue(
            plan,
            own,
            &prologue,
            staging.path(),
            recording.as_ref().map(RecordingSession::stream),
        )?;
        let recording = recording.map(RecordingSession::close).transpose()?;
        staging.commit()?;
        if let Some(recording) = recording {
            recording.commit()?;
        }
        reports.push(RunReport {
            output: output.clone(),
            rows: tables.rows,
            timings: tables.timings,
            duty_cycle: tables.duty_cycle,
            damage: tables.damage,
            elapsed: started.elapsed(),
        });
    }
    Ok(reports)
}

/// Simulate `cases` of `targets`' plans on one pool (`options.threads`), the costliest first,
/// with one progress bar over them; their results in the order of `cases`.
pub(crate) fn simulate_cases(
    targets: &[CaseTarget],
    cases: &[CaseRef],
    options: &RunOptions,
) -> Result<Vec<Result<ModeResult, RunError>>, RunError> {
    let progress = Progress::new(
        &cases
            .iter()
            .map(|c| {
                let settings = &targets[c.plan].plan.settings;
                settings.warmup_s + settings.duration_s
            })
            .collect::<Vec<_>>(),
        options.progress,
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads.unwrap_or(0))
        .build()
        .map_err(|e| RunError::Threads(e.to_string()))?;
    // A core no case needs runs a case's simulation beside its other stages.
    let beside = pool.current_num_threads() > cases.len();
    let cost = |c: &CaseRef| {
        let plan = targets[c.plan].plan;
        plan.modes[c.mode].estimated_steps(plan)
    };
    let results = longest_first(&pool, cases, cost, |c| {
        let target = &targets[c.plan];
        // A study's plans are named `<name>/<variant>` (or `<name>/sensitivity/<point>`, …):
        // their cases show as `<variant>/<mode>`.
        let case_prefix = target
            .plan
            .name
            .split_once('/')
            .map_or(String::new(), |(_, rest)| format!("{rest}/"));
        let sharing: Vec<(usize, &CaseTarget)> =
            target.sharing.iter().map(|&p| (p, &targets[p])).collect();
        let context = ModeContext {
            case: *c,
            sharing: &sharing,
            dir: target.dir,
            recording: target.recording,
            progress: &progress,
            case_prefix: &case_prefix,
            beside,
            keeps_stresses: !target.dependents.is_empty(),
        };
        run_mode(
            target.plan,
            &target.plan.modes[c.mode],
            c.realization,
            &context,
        )
        .and_then(|result| rerate::rate_dependents(targets, *c, result))
    });
    progress.finish();
    Ok(results)
}

/// The rows a run wrote, for its report.
struct RunTables {
    rows: Vec<SummaryRow>,
    timings: Vec<StageTimings>,
    duty_cycle: Vec<GearDutyCycle>,
    damage: Vec<DamageRow>,
}

/// What a run computes before its first mode and the report shows at its end.
struct Prologue {
    /// The k(φ) curves of Fig. 5.
    stiffness: MeshStiffnessTables,
    /// The natural modes of each gear position.
    natural_modes: Vec<PositionModes>,
}

/// What a run writes before its first mode: `resolved.yaml`, `mesh_stiffness.csv`, `modes.csv`
/// and the folders of the per-mode files.
fn write_prologue(plan: &Plan, dir: &Path) -> Result<Prologue, RunError> {
    let resolved = dir.join("resolved.yaml");
    std::fs::write(&resolved, plan.resolved_yaml()).map_err(io_error(&resolved))?;
    let stiffness = write_mesh_stiffness(plan, &dir.join("mesh_stiffness.csv"))?;
    let natural_modes = crate::modes::position_modes(plan);
    write_csv(
        &mut natural_modes_frame(&natural_modes)?,
        &dir.join("modes.csv"),
    )?;
    create_mode_folders(plan, dir)?;
    Ok(Prologue {
        stiffness,
        natural_modes,
    })
}

/// The folders in `dir` of the files `plan`'s modes write ([`MODE_FOLDERS`]).
pub(crate) fn create_mode_folders(plan: &Plan, dir: &Path) -> Result<(), RunError> {
    let wanted = [
        plan.signals != SignalsPlan::Off,
        plan.stages.rainflow && plan.cycles_file,
        plan.stages.mesh_force,
    ];
    for (wanted, folder) in wanted.into_iter().zip(MODE_FOLDERS) {
        if wanted {
            let path = dir.join(folder);
            std::fs::create_dir_all(&path).map_err(io_error(&path))?;
        }
    }
    Ok(())
}

/// What a run writes once its modes are done, `results` in case order (every mode of
/// realization 0, then of 1, …): the rating, damage and duty-cycle tables, the report, the
/// recording's summary, the summary and the timings.
fn write_epilogue(
    plan: &Plan,
    mut results: Vec<ModeResult>,
    prologue: &Prologue,
    dir: &Path,
    recording: Option<&RecordingStream>,
) -> Result<RunTables, RunError> {
    // results[r·modes + m] is mode m in realization r.
    let others = results.split_off(plan.modes.len());
    let realizations: Vec<Vec<&ModeResult>> = results
        .iter()
        .enumerate()
        .map(|(m, first)| {
            std::iter::once(first)
                .chain(others.iter().skip(m).step_by(plan.modes.len()))
                .collect()
        })
        .collect();
    let (rating, damage, duty_cycle) = if plan.stages.damage {
        let rating = rating::rating_rows(plan, &results);
        let mut frame = rating_frame(&rating)?;
        write_parquet(&mut frame, &dir.join("rating.parquet"))?;
        write_csv(&mut frame, &dir.join("rating.csv"))?;
        let (damage, duty_cycle) = write_damage(plan, &realizations, dir)?;
        (rating, damage, duty_cycle)
    } else {
        (Vec::new(), Vec::new(), Vec::new())
    };
    let report = if plan.stages.report {
        Some(write_run_report(
            plan,
            &results,
            &RunRating {
                rows: &rating,
                damage: &damage,
                duty_cycle: &duty_cycle,
            },
            &prologue.stiffness,
            &prologue.natural_modes,
            dir,
        )?)
    } else {
        None
    };
    if let Some(stream) = recording {
        record_run_summary(plan, stream, &damage, &duty_cycle, report.as_deref())?;
    }
    let (rows, timings): (Vec<_>, Vec<_>) = results.into_iter().map(|r| (r.row, r.timings)).unzip();
    let mut summary = summary_frame(&rows)?;
    write_parquet(&mut summary, &dir.join("summary.parquet"))?;
    write_csv(&mut summary, &dir.join("summary.csv"))?;
    write_csv(&mut timings_frame(&timings)?, &dir.join("timings.csv"))?;
    Ok(RunTables {
        rows,
        timings,
        duty_cycle,
        damage,
    })
}

/// The rating a run wrote: `rating.*`, `damage.*` and `duty_cycle.*`.
pub(super) struct RunRating<'a> {
    rows: &'a [ptolife_reports::RatingRow],
    damage: &'a [DamageRow],
    duty_cycle: &'a [GearDutyCycle],
}

/// What one drive mode produced in one realization: what the run's tables, report and recording
/// need of it once every mode is done (a shard's case record).
#[derive(serde::Serialize, serde::Deserialize)]
pub(crate) struct ModeResult {
    row: SummaryRow,
    /// Wall times, which no two runs share: a shard keeps them in its manifest, so that the
    /// record's bytes are the case's alone.
    #[serde(skip)]
    pub(crate) timings: StageTimings,
    /// With the tooth stresses: the largest stress of each history's teeth \[MPa\].
    stress_peaks_mpa: Option<Vec<f64>>,
    /// With the damage stage: each stress history's, in history order.
    damage: Vec<GearDamage>,
    /// With the report stage: the signals its figures show.
    traces: Option<ModeTraces>,
    /// With the report stage: the PTO torque's from-to matrix.
    torque_from_to: Option<FromToMatrix>,
    /// With the report stage and every cycle kept: each history's worst tooth's stress from-to
    /// matrix \[MPa\], by history.
    tooth_from_to: Vec<(usize, FromToMatrix)>,
    /// What the stages found, for the plans rated on this case ([`rerate`]), until they are.
    #[serde(skip)]
    stresses: Option<Box<ModeOutcome>>,
    /// The same mode and realization of each plan rated on this case, by plan index.
    #[serde(skip)]
    dependents: Vec<(usize, ModeResult)>,
}

/// Where a mode's task writes and reports, and how it runs.
#[derive(Clone, Copy)]
struct ModeContext<'a> {
    /// The case.
    case: CaseRef,
    /// The plans (index, target) whose stages the case's simulation feeds besides its own.
    sharing: &'a [(usize, &'a CaseTarget<'a>)],
    dir: &'a Path,
    recording: CaseRecording<'a>,
    progress: &'a Progress,
    /// What the progress bar shows before the mode's label: the plan's place in a study.
    case_prefix: &'a str,
    /// Whether the simulation runs on a thread of its own ([`ModeChain::with_simulation_beside`]).
    beside: bool,
    /// Whether the result keeps what the stages found, for plans rated on it.
    keeps_stresses: bool,
}

/// Simulate one mode in one realization through the plan's stages; in realization 0, write its
/// signals, cycles and spectra and record it.
fn run_mode(
    plan: &Plan,
    planned: &PlannedMode,
    realization: u32,
    context: &ModeContext,
) -> Result<ModeResult, RunError> {
    let ModeContext {
        case: this_case,
        sharing,
        dir,
        recording,
        progress,
        case_prefix,
        beside,
        keeps_stresses,
    } = *context;
    let case = |label: &str| format!("{case_prefix}{label}");
    let mode = &planned.mode;
    let label = if plan.realizations > 1 {
        format!("{} #{realization}", mode.id)
    } else {
        mode.id.clone()
    };
    let writes = realization == 0;
    let factor = chain::fine_grid_factor(plan);
    // The signals file and the recording take every signal; the stages and the report only
    // those of the loaded meshes.
    let records = match recording {
        CaseRecording::Off => false,
        CaseRecording::Shared(_) | CaseRecording::PerMode => plan.recording.is_some(),
    };
    let carried = if writes && (plan.signals.decimation().is_some() || records) {
        OutputSignals::Every
    } else {
        OutputSignals::Analysed
    };
    let mut chain = ModeChain::new(plan, planned, realization, &label, carried)?;
    if beside {
        chain = chain.with_simulation_beside();
    }
    if !sharing.is_empty() {
        let dependents: Vec<(&Plan, &PlannedMode)> = sharing
            .iter()
            .map(|(_, t)| (t.plan, &t.plan.modes[this_case.mode]))
            .collect();
        chain = chain.with_dependents(&dependents, realization, &label);
    }
    let pair = chain.pairs()[0].clone();
    let histories = &planned.histories.histories;
    let layout = chain.layout().clone();
    let mut signals = match plan.signals.decimation().filter(|_| writes) {
        Some(n) => Some(SignalsOutput::create(
            &dir.join(mode_file("signals", &mode.id)),
            layout.names(),
            n,
        )?),
        None => None,
    };
    // A recording of the mode's own, for a shard.
    let own_recording = match (recording, &plan.recording) {
        (CaseRecording::PerMode, Some(_)) if writes => Some(RecordingSession::per_mode(
            plan,
            &dir.join(MODE_RECORDINGS).join(format!("{}.rrd", mode.id)),
        )?),
        _ => None,
    };
    let recording = match recording {
        CaseRecording::Shared(stream) => Some(stream),
        CaseRecording::PerMode => own_recording.as_ref().map(RecordingSession::stream),
        CaseRecording::Off => None,
    };
    let mut recorder = match recording.filter(|_| writes).zip(plan.recording.as_ref()) {
        Some((stream, recording)) => Some(ModeRecorder::new(
            stream.clone(),
            &mode.id,
            &layout,
            plan.settings.sample_rate_hz,
            recording.decimation,
            plan.stages
                .tooth_stress
                .then_some((histories.as_slice(), factor)),
        )?),
        None => None,
    };
    let mut traces = (plan.stages.report && writes).then(|| {
        let column = |signal: Signal| {
            layout
                .index(&signal)
                .expect("the blocks carry the loaded pair's signals")
        };
        TraceRecorder::new(
            column(pair.force()),
            column(Signal::body(&pair.pinion, Quantity::LateralAcceleration)),
            column(Signal::body(&pair.pinion, Quantity::VerticalAcceleration)),
            plan.settings.sample_rate_hz,
        )
    });
    progress.started(
        &case(&label),
        plan.settings.warmup_s + plan.settings.duration_s,
    );
    let mut outputs: Vec<&mut dyn ModeOutput> = Vec::new();
    if let Some(traces) = &mut traces {
        outputs.push(traces);
    }
    if let Some(recorder) = &mut recorder {
        outputs.push(recorder);
    }
    if let Some(signals) = &mut signals {
        outputs.push(signals);
    }
    let key = case(&label);
    let mut outcome = chain.run(&mut outputs, &mut |s| progress.simulated(&key, s))?;
    let shared_outcomes = std::mem::take(&mut outcome.dependents);
    drop(outputs);
    if let Some(signals) = signals {
        signals.finish()?;
    }
    progress.mode_done(&key);
    let mut timer = std::mem::take(&mut outcome.timer);
    if let (Some(cycles), true) = (&outcome.cycles, writes && plan.cycles_file) {
        let path = dir.join(mode_file("cycles", &mode.id));
        timer.time(Timed::CyclesWrite, || {
            write_cycles(cycles, histories, factor, &path)
        })?;
    }
    // The worst teeth's from-to matrices, for the report and the recording.
    let tooth_from_to: Vec<(usize, FromToMatrix)> = match &outcome.cycles {
        Some(cycles) if (plan.stages.report || recorder.is_some()) && writes => outcome
            .damage
            .iter()
            .filter_map(|g| {
                let all = cycles.all(g.history, g.worst_tooth)?;
                let matrix = FromToMatrix::to_peak(all, 1e-6, STRESS_CLASSES);
                Some((g.history, matrix))
            })
            .collect(),
        _ => Vec::new(),
    };
    if let Some(recorder) = recorder {
        timer.time(Timed::Recording, || {
            record_mode_rainflow(recorder, &outcome, histories, &tooth_from_to, recording)
        })?;
    }
    let mut torque_from_to = None;
    if let Some(spectra) = &outcome.spectra {
        let path = dir.join(mode_file("spectra", &mode.id));
        let period_s = 1.0 / plan.settings.sample_rate_hz;
        write_spectra(
            outcome.cycles.as_ref(),
            &outcome.damage,
            spectra,
            &outcome.pairs[0].force(),
            histories,
            period_s,
            &path,
        )?;
        if plan.stages.report {
            torque_from_to = Some(spectra.torque_from_to.clone());
        }
    }
    if let Some(own) = own_recording {
        own.close()?;
    }
    let mut dependents = Vec::new();
    for (&(p, target), shared) in sharing.iter().zip(&shared_outcomes) {
        let case = CaseRef {
            plan: p,
            ..this_case
        };
        dependents.push((p, rerate::shared(target, case, shared)?));
    }
    Ok(ModeResult {
        row: summary_row(plan, planned, &outcome),
        timings: timer.timings().clone(),
        stress_peaks_mpa: stress_peaks_mpa(&outcome),
        damage: outcome.damage.clone(),
        traces: traces.map(|t| t.finish(&mode.id)),
        torque_from_to,
        tooth_from_to,
        stresses: keeps_stresses.then(|| Box::new(outcome)),
        dependents,
    })
}

/// The largest stress of each history's teeth \[MPa\], with the tooth stresses.
fn stress_peaks_mpa(outcome: &ModeOutcome) -> Option<Vec<f64>> {
    outcome
        .stress_peaks_pa
        .as_ref()
        .map(|p| p.iter().map(|s| s * 1e-6).collect())
}

/// Complete a mode's recording: its last points, and each gear's worst tooth's rainflow matrix
/// (the from-to matrix where every cycle was kept, else the range bins).
fn record_mode_rainflow(
    recorder: ModeRecorder,
    outcome: &ModeOutcome,
    histories: &[StressHistory],
    tooth_from_to: &[(usize, FromToMatrix)],
    stream: Option<&RecordingStream>,
) -> Result<(), RunError> {
    let mode_id = recorder.mode_id().to_string();
    recorder.finish(outcome.output_samples)?;
    let (Some(stream), Some(cycles)) = (stream, &outcome.cycles) else {
        return Ok(());
    };
    for g in &outcome.damage {
        let from_to = tooth_from_to.iter().find(|(h, _)| *h == g.history);
        let matrix = match (from_to, cycles.bins(g.history, g.worst_tooth)) {
            (Some((_, matrix)), _) => RecordedRainflow::FromTo(matrix),
            (None, Some(bins)) => RecordedRainflow::Ranges {
                bins: bins
                    .bins()
                    .map(|(lower, closed, residue)| (lower * 1e-6, closed + residue))
                    .collect(),
                width_mpa: bins.width_pa() * 1e-6,
            },
            (None, None) => continue,
        };
        record_rainflow(
            stream,
            &mode_id,
            &histories[g.history].signal,
            g.worst_tooth,
            &matrix,
        )?;
    }
    Ok(())
}

impl RunError {
    /// The signal that stopped the run, if one did.
    pub fn interruption(&self) -> Option<crate::interrupt::Interruption> {
        match self {
            RunError::Interrupted(signal) | RunError::ShardStopped { signal, .. } => Some(*signal),
            _ => None,
        }
    }

    /// Whether the error is the user's input (exit status 2) rather than a failed run.
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            RunError::Output { .. }
                | RunError::Threads(_)
                | RunError::RecordingInput { .. }
                | RunError::ShardInput(_)
                | RunError::Busy { .. }
                | RunError::Foreign(_)
                | RunError::NoSpace { .. }
        )
    }
}
