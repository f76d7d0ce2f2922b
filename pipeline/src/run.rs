//! Running a plan: one rayon task per drive mode, each streaming its blocks through the stages,
//! with a progress bar ([`progress`]), per-stage timings, and every output written into a staging
//! folder ([`staging`]) that replaces the output folder only when the whole run has succeeded.
//! The report's input is assembled in [`report`], the recording's stream opened in [`session`].

use ptolife_stages::dynamics::speed::{rad_per_s_to_rpm, rpm_to_rad_per_s};
mod progress;
mod rating;
mod report;
mod session;
mod staging;

use crate::mode::stream_blocks;
use crate::plan::{LoadPlan, Plan, PlannedMode, SignalsPlan};
use crate::recording::{
    record_rainflow, record_summary, LimitingDamage, ModeRecorder, RecordedRainflow, RecordingError,
};
use progress::Progress;
use ptolife_load_spectra::load_spectrum::{LoadSpectra, LoadSpectrumStage};
use ptolife_load_spectra::{
    derive_seed, DriveExcitation, EngineTorque, LoadTorque, MeasuredLoad, RotaryTillerLoad,
};
use ptolife_reports::{
    cycles_frame, damage_frame, duty_cycle_frame, mesh_stiffness_frame, rating_frame,
    spectra_frame, summary_frame, timings_frame, write_csv, write_parquet, CycleColumns,
    DamageColumns, DamageRow, MeshColumns, MeshStiffnessCurve, ModeTraces, ParquetStream,
    SignalsWriter, SpectraColumns, StageTimings, StressColumns, SummaryRow, TableError,
    VibrationColumns,
};
use ptolife_stages::dynamics::mesh_force::{EngagedPair, GearVibration, MeshForceStage};
use ptolife_stages::dynamics::mesh_stiffness::MeshContact;
use ptolife_stages::dynamics::output_sampler::{AntiAliasingFilter, OutputSampler};
use ptolife_stages::dynamics::signal::{Quantity, Signal, SignalBlock, SignalLayout};
use ptolife_stages::dynamics::simulate::{SimulationError, SimulationSettings, Simulator};
use ptolife_stages::fatigue::damage::{
    limiting_duty_cycle, rate_duty_cycle, rate_gears, DutyCycleEntry, GearDamage, GearDutyCycle,
};
use ptolife_stages::fatigue::from_to::FromToMatrix;
use ptolife_stages::fatigue::spectrum::cumulative_levels_mpa;
use ptolife_stages::fatigue::tooth_rainflow::{ToothCycles, ToothRainflow};

use ptolife_stages::fatigue::tooth_stress::{
    stress_signal, ToothStressModel, ToothStressStage, INDEX_STEPS_PER_SAMPLE,
};
use ptolife_stages::fatigue::vocabulary::{FailureMode, GearRole};
use ptolife_stages::statistics::SummaryStatistics;
use rayon::prelude::*;
use report::{write_run_report, TraceRecorder, STRESS_CLASSES};
use rerun::RecordingStream;
use session::RecordingSession;
use staging::Staging;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Points per mesh period in `mesh_stiffness.csv` (DESIGN.md §7 asks for at least 200).
const MESH_STIFFNESS_POINTS: usize = 256;

/// How to run a plan.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Output folder instead of the plan's.
    pub output: Option<PathBuf>,
    /// Worker threads (default: one per core).
    pub threads: Option<usize>,
    /// Draw the progress bar (only when stderr is a terminal).
    pub progress: bool,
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
    /// Wall time of the whole run.
    pub elapsed: Duration,
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Run `plan`, writing its outputs (DESIGN.md §7) into the output folder.
pub fn run(plan: &Plan, options: &RunOptions) -> Result<RunReport, RunError> {
    let started = Instant::now();
    let output = options
        .output
        .clone()
        .unwrap_or_else(|| plan.output.clone());
    let staging = Staging::new(&output)?;
    let recording = RecordingSession::open(plan, &output, staging.path())?;
    let tables = write_everything(
        plan,
        options,
        staging.path(),
        recording.as_ref().map(RecordingSession::stream),
    )?;
    let recording = recording.map(RecordingSession::close).transpose()?;
    staging.commit()?;
    if let Some(recording) = recording {
        recording.commit()?;
    }
    Ok(RunReport {
        output,
        rows: tables.rows,
        timings: tables.timings,
        duty_cycle: tables.duty_cycle,
        elapsed: started.elapsed(),
    })
}

/// The rows a run wrote, for its report.
struct RunTables {
    rows: Vec<SummaryRow>,
    timings: Vec<StageTimings>,
    duty_cycle: Vec<GearDutyCycle>,
}

fn write_everything(
    plan: &Plan,
    options: &RunOptions,
    dir: &Path,
    recording: Option<&RecordingStream>,
) -> Result<RunTables, RunError> {
    let resolved = dir.join("resolved.yaml");
    std::fs::write(&resolved, plan.resolved_yaml()).map_err(io_error(&resolved))?;
    let stiffness = write_mesh_stiffness(plan, &dir.join("mesh_stiffness.csv"))?;
    for (wanted, folder) in [
        (plan.signals != SignalsPlan::Off, "signals"),
        (plan.stages.rainflow, "cycles"),
        (plan.stages.mesh_force, "spectra"),
    ] {
        if wanted {
            let path = dir.join(folder);
            std::fs::create_dir_all(&path).map_err(io_error(&path))?;
        }
    }
    let progress = Progress::new(plan, options.progress);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads.unwrap_or(0))
        .build()
        .map_err(|e| RunError::Threads(e.to_string()))?;
    // Realization 0 of every mode first, so that the modes' outputs come early.
    let tasks: Vec<(usize, u32)> = (0..plan.realizations)
        .flat_map(|r| (0..plan.modes.len()).map(move |m| (m, r)))
        .collect();
    let results: Vec<Result<ModeResult, RunError>> = pool.install(|| {
        tasks
            .par_iter()
            .map(|&(m, r)| run_mode(plan, &plan.modes[m], r, dir, recording, &progress))
            .collect()
    });
    progress.finish();
    let mut results = results.into_iter().collect::<Result<Vec<_>, _>>()?;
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
            &stiffness,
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
    })
}

/// `mesh_stiffness.csv`: every pair's unloaded k(φ), and the engaged pair's loaded k(φ) of every
/// mode whose contact is loaded. Returns the curves the report's Fig. 5 shows: the unloaded ones
/// and the loaded ones of group 6 (or each position's first mode).
fn write_mesh_stiffness(plan: &Plan, path: &Path) -> Result<MeshStiffnessTables, RunError> {
    let mut curves: Vec<MeshStiffnessCurve> = Vec::new();
    for m in &plan.modes {
        let model = &m.model;
        for (i, mesh) in model.driveline().meshes.iter().enumerate() {
            if !curves
                .iter()
                .any(|c| c.pair == mesh.name && c.mode_id.is_none())
            {
                curves.push(MeshStiffnessCurve {
                    pair: mesh.name.clone(),
                    curve: "unloaded",
                    mode_id: None,
                    mesh_force_n: 0.0,
                    points: model.mesh_stiffness(i).tabulate(MESH_STIFFNESS_POINTS),
                });
            }
        }
    }
    for m in &plan.modes {
        let i = m.engaged_mesh;
        if let MeshContact::Loaded { force_n } = m.model.mesh_conditions(i).contact {
            curves.push(MeshStiffnessCurve {
                pair: m.model.driveline().meshes[i].name.clone(),
                curve: "loaded",
                mode_id: Some(m.mode.id.clone()),
                mesh_force_n: force_n,
                points: m
                    .model
                    .mesh_stiffness(i)
                    .tabulate_for(MESH_STIFFNESS_POINTS, MeshContact::Loaded { force_n }),
            });
        }
    }
    write_csv(&mut mesh_stiffness_frame(&curves)?, path)?;
    let shown_mode = |pair: &str| {
        let of_pair = plan
            .modes
            .iter()
            .filter(|m| m.model.driveline().meshes[m.engaged_mesh].name == pair);
        of_pair
            .clone()
            .find(|m| m.mode.group == Some(6))
            .or_else(|| of_pair.clone().next())
            .map(|m| m.mode.id.clone())
    };
    Ok(curves
        .into_iter()
        .filter(|c| c.mode_id.is_none() || c.mode_id == shown_mode(&c.pair))
        .collect())
}

/// The k(φ) curves of the report's Fig. 5.
type MeshStiffnessTables = Vec<MeshStiffnessCurve>;

/// The rating a run wrote: `rating.*`, `damage.*` and `duty_cycle.*`.
struct RunRating<'a> {
    rows: &'a [ptolife_reports::RatingRow],
    damage: &'a [DamageRow],
    duty_cycle: &'a [GearDutyCycle],
}

/// What one drive mode produced in one realization.
struct ModeResult {
    row: SummaryRow,
    timings: StageTimings,
    /// The engaged pinion's and wheel's names.
    gears: [String; 2],
    /// With the damage stage: each gear in each failure mode, pinion bending first.
    damage: Vec<GearDamage>,
    /// With the report stage: the signals its figures show.
    traces: Option<ModeTraces>,
    /// With the report stage: the PTO torque's from-to matrix.
    torque_from_to: Option<FromToMatrix>,
    /// With the report stage and every cycle kept: each gear's worst tooth's stress from-to
    /// matrix \[MPa\], by gear role and failure mode.
    tooth_from_to: Vec<(GearRole, FailureMode, FromToMatrix)>,
}

/// The recording's summary: the limiting gear's damage per hour in each mode, and the report's
/// Markdown.
fn record_run_summary(
    plan: &Plan,
    stream: &RecordingStream,
    damage: &[DamageRow],
    duty_cycle: &[GearDutyCycle],
    report: Option<&str>,
) -> Result<(), RunError> {
    let limiting = limiting_duty_cycle(duty_cycle).map(|limit| {
        let per_mode = plan
            .modes
            .iter()
            .map(|m| {
                let per_hour = damage
                    .iter()
                    .find(|d| {
                        d.mode_id == m.mode.id
                            && d.gear == limit.gear
                            && d.failure_mode == limit.failure
                    })
                    .map_or(0.0, |d| d.damage_per_hour);
                (m.mode.id.clone(), per_hour)
            })
            .collect();
        LimitingDamage {
            gear: &limit.gear,
            failure: limit.failure,
            per_mode,
        }
    });
    record_summary(stream, limiting, report)?;
    Ok(())
}

/// `damage.*` for every mode (realization 0's damage, and the spread of the damage per hour over
/// every realization), and `duty_cycle.*` for every gear that carries load in some mode.
fn write_damage(
    plan: &Plan,
    modes: &[Vec<&ModeResult>],
    dir: &Path,
) -> Result<(Vec<DamageRow>, Vec<GearDutyCycle>), RunError> {
    let fatigue = &plan.fatigue;
    let mut rows: Vec<DamageRow> = Vec::new();
    for realizations in modes {
        let first = realizations[0];
        for (j, g) in first.damage.iter().enumerate() {
            let per_hour: Vec<f64> = realizations
                .iter()
                .map(|r| r.damage[j].damage_per_hour)
                .collect();
            let spread = SummaryStatistics::of(&per_hour).expect("realization 0 is there");
            rows.push(DamageRow {
                mode_id: first.row.mode_id.clone(),
                gear: first.gears[g.role as usize].clone(),
                role: g.role,
                failure_mode: g.failure,
                worst_tooth: g.worst_tooth,
                cycles: g.cycles,
                max_range_mpa: g.max_range_pa * 1e-6,
                damage: g.damage,
                damage_per_hour: g.damage_per_hour,
                life_hours: g.life_hours,
                safety_factor: g.safety_factor,
                required_life_h: fatigue.rating.required_life_h,
                residue_policy: fatigue.residue,
                residue_damage_share: g.residue_damage_share,
                below_knee_damage_share: g.below_reference_damage_share,
                exceeds_static: g.exceeds_static,
                failure_probability: fatigue.rating.failure_probability(g.damage_per_hour),
                realizations: per_hour.len() as u32,
                damage_per_hour_mean: spread.mean,
                damage_per_hour_p05: spread.p05,
                damage_per_hour_p95: spread.p95,
            });
        }
    }
    let mut frame = damage_frame(&rows)?;
    write_parquet(&mut frame, &dir.join("damage.parquet"))?;
    write_csv(&mut frame, &dir.join("damage.csv"))?;
    let results: Vec<(&ModeResult, &PlannedMode)> =
        modes.iter().map(|r| r[0]).zip(&plan.modes).collect();
    let mut gears: Vec<&str> = results
        .iter()
        .flat_map(|(r, _)| r.gears.iter().map(String::as_str))
        .collect();
    gears.sort_unstable();
    gears.dedup();
    let mut duty = Vec::new();
    for gear in gears {
        for failure in FailureMode::ALL {
            let entries: Vec<DutyCycleEntry> = results
                .iter()
                .zip(&fatigue.duty_hours)
                .filter(|(_, &hours)| hours > 0.0)
                .flat_map(|((r, planned), &hours)| {
                    r.damage
                        .iter()
                        .filter(move |g| r.gears[g.role as usize] == gear && g.failure == failure)
                        .map(move |g| DutyCycleEntry {
                            hours,
                            damage: g,
                            curve: planned.rating.curve(g.role, g.failure),
                        })
                })
                .collect();
            duty.push(GearDutyCycle {
                gear: gear.into(),
                failure,
                damage: rate_duty_cycle(&entries, fatigue.duty_total_h, &fatigue.rating),
            });
        }
    }
    let mut frame = duty_cycle_frame(&duty)?;
    write_parquet(&mut frame, &dir.join("duty_cycle.parquet"))?;
    write_csv(&mut frame, &dir.join("duty_cycle.csv"))?;
    Ok((rows, duty))
}

/// Rows of `cycles/<mode_id>.parquet` gathered before a row group is written: about 6 MB held,
/// and few enough row groups that their overhead stays small (a row group per tooth cost more
/// than the cycles themselves).
const CYCLE_ROWS_PER_GROUP: usize = 1 << 16;

/// `cycles/<mode_id>.parquet`: every cycle, or every occupied range bin, of every tooth, written
/// in row groups of [`CYCLE_ROWS_PER_GROUP`] so that the table is never held whole. The stress grid is `factor` times finer
/// than the output samples the indices are given in.
fn write_cycles(
    cycles: &ToothCycles,
    gears: &[String; 2],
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
    for role in GearRole::ALL {
        for failure in FailureMode::ALL {
            let signal = stress_signal(&gears[role as usize], failure).column_name();
            for tooth in 0..cycles.teeth(role) {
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
                if let Some(all) = cycles.all(role, failure, tooth) {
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
                } else if let Some(bins) = cycles.bins(role, failure, tooth) {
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

/// `spectra/<mode_id>.parquet`: the load spectra, and with the rainflow stage the cumulative
/// stress spectrum of each gear's worst tooth in both failure modes.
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

/// The load of `mode` in `realization`, simulated with `settings`.
fn load_of(
    plan: &Plan,
    planned: &PlannedMode,
    realization: u32,
    settings: &SimulationSettings,
) -> LoadTorque {
    let mode = &planned.mode;
    match &plan.load {
        LoadPlan::Constant => LoadTorque::Constant {
            torque_nm: mode.pto_torque_nm,
        },
        LoadPlan::RotaryTiller(tiller) => LoadTorque::RotaryTiller(RotaryTillerLoad::new(
            *tiller,
            mode.pto_torque_nm,
            derive_seed(plan.seed, &mode.id, realization),
        )),
        LoadPlan::Measured { record, playback } => LoadTorque::Measured(MeasuredLoad::new(
            record.clone(),
            *playback,
            settings.analysis_start_s(),
            rpm_to_rad_per_s(mode.pto_speed_rpm),
        )),
    }
}

/// Simulate one mode in one realization and stream it through the stages of the plan; in
/// realization 0, write its signals, cycles and spectra.
fn run_mode(
    plan: &Plan,
    planned: &PlannedMode,
    realization: u32,
    dir: &Path,
    recording: Option<&RecordingStream>,
    progress: &Progress,
) -> Result<ModeResult, RunError> {
    let mode = &planned.mode;
    let label = if plan.realizations > 1 {
        format!("{} #{realization}", mode.id)
    } else {
        mode.id.clone()
    };
    let writes = realization == 0;
    let model = &planned.model;
    let driveline = model.driveline();
    let engaged = &driveline.meshes[planned.engaged_mesh];
    let pair = EngagedPair {
        mesh: engaged.name.clone(),
        pinion: driveline.bodies[engaged.pinion].name.clone(),
        wheel: driveline.bodies[engaged.wheel].name.clone(),
    };
    let mesh_frequency_hz =
        model.mesh_frequency_hz(planned.engaged_mesh, planned.engine_speed_rad_per_s);
    // With the tooth stresses or the anti-aliasing filter, the simulator samples the finer grid;
    // the output sampler takes it down to the output grid the other stages and the signals read.
    let factor = if plan.stages.tooth_stress || plan.anti_aliasing.is_some() {
        plan.fatigue.oversampling
    } else {
        1
    };
    let mut sampler = OutputSampler::new(
        &Arc::new(SignalLayout::of(model)),
        factor as usize,
        plan.settings.sample_count(),
        plan.anti_aliasing
            .map(|a| AntiAliasingFilter::design(&a, factor as usize)),
    );
    let fine = SimulationSettings {
        sample_rate_hz: plan.settings.sample_rate_hz * f64::from(factor),
        steps_per_sample: plan.settings.steps_per_sample / factor,
        margin_samples: sampler.margin_samples(),
        ..plan.settings
    };
    // The analysed window of the fine grid, which the tooth stresses read, without the margins
    // the filter needs: sample times from 0 to the duration, half a fine sample of tolerance.
    let half_sample_s = 0.5 / fine.sample_rate_hz;
    let window_s = (-half_sample_s, plan.settings.duration_s - half_sample_s);
    let engine = EngineTorque {
        mean_nm: planned.engine_torque_nm,
        harmonics: plan.harmonics.clone(),
    };
    let excitation = DriveExcitation::new(engine, load_of(plan, planned, realization, &fine))
        .expect("the plan checked the harmonic orders");
    let simulator = Simulator::new(
        label.clone(),
        model.clone(),
        excitation,
        plan.governor,
        planned.engine_speed_rad_per_s,
        fine,
    )?;
    let geometry = driveline
        .gear_pair(planned.engaged_mesh)
        .expect("the plan built the model from gears");
    let mut stage = plan.stages.mesh_force.then(|| {
        MeshForceStage::new(simulator.layout(), &pair).expect("simulate names the pair's signals")
    });
    let mut spectra = (plan.stages.mesh_force && writes).then(|| {
        let nominal_force_n = planned.engine_torque_nm / geometry.pinion.base_radius_m();
        LoadSpectrumStage::new(
            simulator.layout(),
            &pair.force(),
            mode.pto_torque_nm,
            nominal_force_n,
            plan.fatigue.method,
        )
        .expect("simulate names the load and the pair")
    });
    let fatigue = &plan.fatigue;
    let mut tooth_stress = plan.stages.tooth_stress.then(|| {
        let teeth = ToothStressModel::new(
            &geometry,
            &driveline.material,
            model.mesh_stiffness(planned.engaged_mesh).clone(),
            model.mesh_conditions(planned.engaged_mesh).contact,
            fatigue.load_factors,
        )
        .expect("the plan checked the rims");
        ToothStressStage::new(simulator.layout(), &pair.mesh, &pair.pinion, teeth)
            .expect("simulate names the pair's signals")
    });
    let mut tooth_rainflow = tooth_stress
        .as_ref()
        .filter(|_| plan.stages.rainflow)
        .map(|s| {
            let teeth = GearRole::ALL.map(|r| s.model().teeth(r));
            ToothRainflow::new(
                teeth,
                fatigue.method,
                [fatigue.hysteresis_pa; 2],
                plan.cycles,
            )
        });
    let decimation = plan.signals.decimation().filter(|_| writes);
    let mut signals = match decimation {
        Some(_) => Some(SignalsWriter::create(
            &dir.join("signals").join(format!("{}.parquet", mode.id)),
            simulator.layout().names(),
        )?),
        None => None,
    };
    let mut timings = StageTimings {
        mode_id: label.clone(),
        ..StageTimings::default()
    };
    let gears = [pair.pinion.clone(), pair.wheel.clone()];
    let recording = recording.filter(|_| writes).zip(plan.recording.as_ref());
    let mut recorder = match recording {
        Some((stream, recording)) => Some(ModeRecorder::new(
            stream.clone(),
            &mode.id,
            simulator.layout(),
            plan.settings.sample_rate_hz,
            recording.decimation,
            plan.stages.tooth_stress.then_some((&gears, factor)),
        )?),
        None => None,
    };
    let mut traces = (plan.stages.report && writes).then(|| {
        let layout = simulator.layout();
        let column = |signal: Signal| layout.index(&signal).expect("simulate writes every signal");
        TraceRecorder::new(
            column(pair.force()),
            column(Signal::body(&pair.pinion, Quantity::LateralAcceleration)),
            column(Signal::body(&pair.pinion, Quantity::VerticalAcceleration)),
        )
    });
    let total_s = plan.settings.warmup_s + plan.settings.duration_s;
    progress.started(&label, total_s);
    let mut warmed_up = false;
    let mut output_samples = 0usize;
    let mut block_started = Instant::now();
    let mut write_error = None;
    let mut record_error = None;
    stream_blocks(
        simulator,
        plan.block_samples * factor as usize,
        |fine_block| {
            timings.simulate_s += block_started.elapsed().as_secs_f64();
            let t = Instant::now();
            let block = &sampler.push(fine_block);
            let window = fine_block.within(window_s.0, window_s.1);
            timings.output_sampling_s += t.elapsed().as_secs_f64();
            let t = Instant::now();
            if let Some(stage) = &mut stage {
                stage.push(block);
            }
            if let Some(spectra) = &mut spectra {
                spectra.push(block);
            }
            if let Some(traces) = &mut traces {
                traces.push(block, plan.settings.sample_rate_hz);
            }
            timings.mesh_force_s += t.elapsed().as_secs_f64();
            let t = Instant::now();
            if let Some(stage) = &mut tooth_stress {
                stage.push(&window, &mut |s| {
                    if let Some(counters) = &mut tooth_rainflow {
                        counters.push(s);
                    }
                    if let Some(recorder) = &mut recorder {
                        recorder.stress(&s);
                    }
                });
            }
            timings.tooth_stress_rainflow_s += t.elapsed().as_secs_f64();
            if let Some(recorder) = &mut recorder {
                let t = Instant::now();
                if let Err(e) = recorder.push(block) {
                    record_error.get_or_insert(e);
                }
                timings.recording_s += t.elapsed().as_secs_f64();
            }
            if let (Some(writer), Some(n)) = (&mut signals, decimation) {
                let t = Instant::now();
                let kept = if n == 1 {
                    None
                } else {
                    Some(every_nth(block, n, output_samples))
                };
                let kept = kept.as_ref().unwrap_or(block);
                let columns: Vec<&[f64]> = kept.columns.iter().map(Vec::as_slice).collect();
                if let Err(e) = writer.write(&kept.time_s, &columns) {
                    write_error.get_or_insert(e);
                }
                timings.signals_write_s += t.elapsed().as_secs_f64();
            }
            output_samples += block.len();
            let warmup = if warmed_up {
                0.0
            } else {
                plan.settings.warmup_s
            };
            warmed_up = true;
            progress.simulated(&label, warmup + window.len() as f64 / fine.sample_rate_hz);
            block_started = Instant::now();
        },
    )?;
    if let Some(e) = write_error {
        return Err(e.into());
    }
    if let Some(e) = record_error {
        return Err(RunError::Recording(e));
    }
    if let Some(writer) = signals {
        writer.finish()?;
    }
    progress.mode_done(&label);
    let vibration = |v: &GearVibration| {
        [&v.lateral_g, &v.vertical_g].map(|m| VibrationColumns {
            rms: m.rms(),
            std: m.std(),
            max: m.max_abs(),
        })
    };
    let mesh = stage.and_then(MeshForceStage::finish).map(|s| {
        let f = s.force_n;
        MeshColumns {
            force_n: f,
            percentile_bound_n: s.percentile_bound_n,
            pinion: vibration(&s.pinion),
            wheel: vibration(&s.wheel),
        }
    });
    let stress = tooth_stress.as_ref().map(|s| {
        let peak = |failure| GearRole::ALL.map(|r| s.peak_pa(r, failure) * 1e-6);
        StressColumns {
            bending_max_mpa: peak(FailureMode::Bending),
            contact_max_mpa: peak(FailureMode::Contact),
        }
    });
    let t = Instant::now();
    if let Some(stage) = &mut tooth_stress {
        stage.finish(&mut |s| {
            if let Some(counters) = &mut tooth_rainflow {
                counters.push(s);
            }
            if let Some(recorder) = &mut recorder {
                recorder.stress(&s);
            }
        });
    }
    let cycles = tooth_rainflow.map(|counters| counters.finish(fatigue.residue));
    timings.tooth_stress_rainflow_s += t.elapsed().as_secs_f64();
    if let (Some(cycles), true) = (&cycles, writes) {
        let t = Instant::now();
        let path = dir.join("cycles").join(format!("{}.parquet", mode.id));
        write_cycles(cycles, &gears, factor, &path)?;
        timings.cycles_write_s = t.elapsed().as_secs_f64();
    }
    let t = Instant::now();
    let damage = match (&cycles, plan.stages.damage) {
        (Some(cycles), true) => rate_gears(
            cycles,
            &fatigue.rating,
            |role, failure| planned.rating.curve(role, failure),
            plan.settings.duration_s,
        ),
        _ => Vec::new(),
    };
    timings.damage_s = t.elapsed().as_secs_f64();
    // The worst teeth's from-to matrices, for the report and the recording.
    let tooth_from_to = match (
        &cycles,
        (plan.stages.report || recorder.is_some()) && writes,
    ) {
        (Some(cycles), true) => damage
            .iter()
            .filter_map(|g| {
                cycles.all(g.role, g.failure, g.worst_tooth).map(|all| {
                    let matrix = FromToMatrix::to_peak(all, 1e-6, STRESS_CLASSES);
                    (g.role, g.failure, matrix)
                })
            })
            .collect(),
        _ => Vec::new(),
    };
    if let Some(recorder) = recorder {
        let t = Instant::now();
        recorder.finish(output_samples)?;
        if let (Some((stream, _)), Some(cycles)) = (recording, &cycles) {
            for g in &damage {
                let from_to = tooth_from_to
                    .iter()
                    .find(|(role, failure, _)| *role == g.role && *failure == g.failure);
                let matrix = match (from_to, cycles.bins(g.role, g.failure, g.worst_tooth)) {
                    (Some((_, _, matrix)), _) => RecordedRainflow::FromTo(matrix),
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
                    &mode.id,
                    &stress_signal(&gears[g.role as usize], g.failure),
                    g.worst_tooth,
                    &matrix,
                )?;
            }
        }
        timings.recording_s += t.elapsed().as_secs_f64();
    }
    let mut torque_from_to = None;
    if let Some(spectra) = spectra {
        let worst: Vec<WorstTooth> = match &cycles {
            Some(cycles) => GearRole::ALL
                .into_iter()
                .flat_map(|role| FailureMode::ALL.map(|failure| (role, failure)))
                .map(|(role, failure)| {
                    let tooth = damage
                        .iter()
                        .find(|g| g.role == role && g.failure == failure)
                        .map_or(0, |g| g.worst_tooth);
                    WorstTooth {
                        signal: stress_signal(&gears[role as usize], failure).column_name(),
                        tooth,
                        spectrum: cycles.spectrum(role, failure, tooth, false),
                    }
                })
                .collect(),
            None => Vec::new(),
        };
        let spectra = spectra.finish(fatigue.residue);
        let columns = spectra_columns(
            &spectra,
            &pair.force(),
            1.0 / plan.settings.sample_rate_hz,
            &worst,
        );
        if plan.stages.report {
            torque_from_to = Some(spectra.torque_from_to);
        }
        let path = dir.join("spectra").join(format!("{}.parquet", mode.id));
        write_parquet(&mut spectra_frame(columns)?, &path)?;
    }
    let damage_columns = (!damage.is_empty()).then(|| {
        let per_hour = |role: GearRole, failure: FailureMode| {
            damage
                .iter()
                .find(|g| g.role == role && g.failure == failure)
                .map_or(0.0, |g| g.damage_per_hour)
        };
        let of = |failure| GearRole::ALL.map(|r| per_hour(r, failure));
        let bending = of(FailureMode::Bending);
        let contact = of(FailureMode::Contact);
        DamageColumns {
            bending_damage_per_hour: bending,
            contact_damage_per_hour: contact,
            life_hours: [0, 1].map(|g| 1.0 / (bending[g].max(contact[g]))),
        }
    });
    let row = SummaryRow {
        mode_id: mode.id.clone(),
        gear_position: mode.gear_position,
        group: mode.group,
        pto_speed_rpm: mode.pto_speed_rpm,
        pto_torque_nm: mode.pto_torque_nm,
        engine_speed_rpm: rad_per_s_to_rpm(planned.engine_speed_rad_per_s),
        engine_torque_nm: planned.engine_torque_nm,
        engine_above_rated_speed: rad_per_s_to_rpm(planned.engine_speed_rad_per_s)
            > plan.parameters.engine_rated_speed_rpm,
        pair: pair.mesh,
        mesh_frequency_hz,
        mesh,
        stress,
        damage: damage_columns,
    };
    Ok(ModeResult {
        tooth_from_to,
        traces: traces.map(|t| t.finish(&mode.id, plan.settings.sample_rate_hz)),
        torque_from_to,
        row,
        timings,
        gears,
        damage,
    })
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

impl RunError {
    /// Whether the error is the user's input (exit status 2) rather than a failed run.
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            RunError::Output { .. } | RunError::Threads(_) | RunError::RecordingInput { .. }
        )
    }
}
