//! The `ptolife` command line: a thin layer over `ptolife-pipeline` (docs/command-line.md). Exit status 0
//! on success, 1 when a run fails, 2 for bad input.

use clap::{Parser, Subcommand};
use ptolife_pipeline::modes::{modes_text, position_modes};
use ptolife_pipeline::presets::{self, PresetKind, PRESETS};
use ptolife_pipeline::{
    calibrate, run, run_study, shard, Pipeline, Reuse, RunError, RunOptions, StagingPolicy,
};
use ptolife_reports::{
    duty_cycle_text, summary_text, variant_verdicts, verdict_headline, VariantsReport,
};
use ptolife_stages::fatigue::rainflow::{RainflowCounter, RainflowCycle};
use ptolife_stages::fatigue::vocabulary::{RainflowMethod, ResiduePolicy};
use std::path::PathBuf;
use std::process::ExitCode;

/// Fatigue life of the gears of a tractor's PTO driveline, from simulated mesh forces.
#[derive(Parser)]
#[command(name = "ptolife", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a pipeline; without a file, the embedded `paper-table5` (the paper's Table 5 sweep).
    Run {
        /// The pipeline file (YAML).
        pipeline: Option<PathBuf>,
        /// Output folder, instead of the pipeline's `output`.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (default: one per core). Results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Run only shard K of N (K from 0) into a shard folder (`--out`, default
        /// `<output>-shards/shard-<K>`), for `ptolife merge`.
        #[arg(long, value_name = "K/N", conflicts_with = "shard_from_env")]
        shard: Option<shard::ShardIndex>,
        /// Run the shard a scheduler's array task is: SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX
        /// or AWS_BATCH_JOB_ARRAY_INDEX, the count from PTOLIFE_SHARD_COUNT or the array's size.
        #[arg(long)]
        shard_from_env: bool,
        /// With a shard: keep the cases the shard folder's manifest already vouches for.
        #[arg(long)]
        resume: bool,
        #[command(flatten)]
        staging: StagingFlags,
    },
    /// Merge the shard folders of one plan into what a single run writes: the tables, the
    /// report and the recording. Refused (exit 2, nothing written) unless they cover the plan
    /// exactly once, with one hash and version and every file intact.
    Merge {
        /// The shard folders.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output folder, instead of the plan's `output`.
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        staging: StagingFlags,
    },
    /// Fit the pipeline's `calibration.unknowns` to a bench's statistics; writes the calibrated
    /// pipeline (`calibrated.yaml`) and every target before and after (`calibration.csv`).
    Calibrate {
        /// The pipeline file (YAML) with a `calibration` section.
        pipeline: PathBuf,
        /// The targets: CSV `mode_id,statistic,value[,weight]`, a statistic a column of
        /// `summary.csv`.
        #[arg(long)]
        targets: PathBuf,
        /// Output folder (default: `<output>-calibration`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (default: one per core).
        #[arg(long)]
        threads: Option<usize>,
        #[command(flatten)]
        staging: StagingFlags,
    },
    /// The cases of a pipeline with their ids and estimated cost, the plan's hash, and with
    /// `--shards N` a balanced assignment to N shards (the array size to submit).
    Plan {
        /// The pipeline file (YAML).
        pipeline: PathBuf,
        /// Print JSON, for scripts.
        #[arg(long)]
        json: bool,
        /// Assign the cases to this many shards.
        #[arg(long, default_value_t = 1)]
        shards: usize,
    },
    /// Write a commented starter pipeline (the sections a user is likely to change, with their
    /// units and a preset's values); never over an existing file.
    Init {
        /// The file to write; its name (before `.yaml`) names the run.
        #[arg(default_value = "pipeline.yaml")]
        file: PathBuf,
        /// The pipeline preset to start from.
        #[arg(long, default_value = "paper-table5")]
        from: String,
    },
    /// Resolve and check a pipeline without running it; print the resolved plan.
    Validate {
        /// The pipeline file (YAML).
        pipeline: PathBuf,
    },
    /// Print the natural modes of each gear position the pipeline's drive modes run in (the
    /// network linearised about rest, each mesh at its mean stiffness under the static load), and
    /// where the firing and mesh orders cross them up to 1.1 times the rated engine speed (or
    /// just beyond the fastest drive mode).
    Modes {
        /// The pipeline file (YAML); each variant of a study in turn.
        pipeline: PathBuf,
    },
    /// Print the JSON Schema of the pipeline file, for editor completion.
    Schema,
    /// List the embedded presets, or print one.
    Presets {
        #[command(subcommand)]
        action: Option<PresetsAction>,
    },
    /// Rainflow-count one column of a CSV (with a header) or Parquet file; the cycles go to stdout
    /// as CSV `range,mean,count,start,end` (start and end are row indices from 0).
    Rainflow {
        /// The data file; `.parquet` is read as Parquet, anything else as CSV.
        file: PathBuf,
        /// The column to count.
        #[arg(long)]
        column: String,
        /// Cycle detection: ASTM E1049 three-point, or four-point.
        #[arg(long, default_value_t = RainflowMethod::ThreePoint, value_parser = vocabulary::<RainflowMethod>(&RainflowMethod::NAMES))]
        method: RainflowMethod,
        /// What to do with the residue: dropped, half cycles (ASTM), full cycles, or the residue
        /// repeated once and counted again.
        #[arg(long, default_value_t = ResiduePolicy::Half, value_parser = vocabulary::<ResiduePolicy>(&ResiduePolicy::NAMES))]
        residue: ResiduePolicy,
        /// Reversals smaller than this are ignored (in the column's unit).
        #[arg(long, default_value_t = 0.0)]
        hysteresis: f64,
    },
}

/// What a run does about its output folder and other runs of it.
#[derive(clap::Args, Clone, Copy)]
struct StagingFlags {
    /// Remove what runs that were killed left beside the output folder (otherwise it is named).
    #[arg(long)]
    clean: bool,
    /// Wait for another run writing the same output folder (otherwise refuse, naming its pid).
    #[arg(long)]
    wait: bool,
    /// Replace the output folder even if ptolife did not write it (or it holds files ptolife
    /// did not write), deleting what it holds; otherwise such a folder is refused.
    #[arg(long)]
    force: bool,
}

impl From<StagingFlags> for StagingPolicy {
    fn from(flags: StagingFlags) -> Self {
        StagingPolicy {
            clean_stale: flags.clean,
            wait_for_lock: flags.wait,
            force: flags.force,
        }
    }
}

/// A parser of one of a vocabulary's `names`, which `--help` lists.
fn vocabulary<T>(names: &'static [&'static str]) -> impl clap::builder::TypedValueParser<Value = T>
where
    T: std::str::FromStr + Clone + Send + Sync + 'static,
    T::Err: std::fmt::Debug,
{
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(names)
        .map(|name| name.parse::<T>().expect("a name of the vocabulary"))
}

#[derive(Subcommand)]
enum PresetsAction {
    /// Print preset NAME as the YAML it stands for.
    Show {
        /// The preset's name.
        name: String,
    },
}

/// A failure and the exit status it maps to.
enum Failure {
    /// Bad input: usage, pipeline, data file (2).
    Input(String),
    /// The run failed (1).
    Run(String),
    /// SIGINT (130) or SIGTERM (143) stopped it.
    Interrupted(u8, String),
}

fn load(pipeline: Option<&PathBuf>) -> Result<Pipeline, Failure> {
    let (label, text) = match pipeline {
        Some(path) => (
            path.display().to_string(),
            std::fs::read_to_string(path)
                .map_err(|e| Failure::Input(format!("{}: {e}", path.display())))?,
        ),
        None => (
            "preset paper-table5".to_string(),
            presets::pipeline_text("paper-table5")
                .expect("the default pipeline is embedded")
                .to_string(),
        ),
    };
    Pipeline::from_yaml(&label, &text).map_err(|e| Failure::Input(e.to_string()))
}

/// Run shard `index` of `pipeline` into `out` (default `<output>-shards/shard-<K>`).
fn run_shard(
    pipeline: &Pipeline,
    index: shard::ShardIndex,
    out: Option<PathBuf>,
    threads: Option<usize>,
    resume: bool,
    staging: StagingPolicy,
) -> Result<(), Failure> {
    let output = match pipeline {
        Pipeline::Plan(plan) => &plan.output,
        Pipeline::Study(study) => &study.output,
    };
    let out = out.unwrap_or_else(|| {
        let mut name = output.clone().into_os_string();
        name.push("-shards");
        PathBuf::from(name).join(format!("shard-{}", index.index))
    });
    let options = shard::ShardOptions {
        out,
        threads,
        progress: true,
        resume,
        staging,
    };
    let report = shard::run_shard(pipeline, index, &options).map_err(failure)?;
    let cases = &report.manifest.cases;
    println!(
        "shard {index}: {} case(s) ({} run, {} kept from before) in {:.1} s\nplan {}\nwrote {}",
        cases.len(),
        report.ran,
        cases.len() - report.ran,
        report.elapsed.as_secs_f64(),
        report.manifest.plan_hash,
        report.out.display()
    );
    Ok(())
}

/// What `run` prints of a plan's run: the summary, the duty cycle, the times, then the verdict in
/// one line and the report's path.
fn print_run(report: &ptolife_pipeline::RunReport) {
    print!("{}", summary_text(&report.rows));
    print!("{}", duty_cycle_text(&report.duty_cycle));
    let total =
        |f: fn(&ptolife_reports::StageTimings) -> f64| report.timings.iter().map(f).sum::<f64>();
    println!(
        "\n{} drive modes in {:.1} s (stage time summed over modes: simulate {:.1} s, output sampling {:.2} s, mesh_force {:.2} s, tooth_stress + rainflow {:.1} s, damage {:.1} s, writing signals {:.1} s and cycles {:.1} s, recording {:.1} s)\nwrote {}",
        report.rows.len(),
        report.elapsed.as_secs_f64(),
        total(|t| t.simulate_s),
        total(|t| t.output_sampling_s),
        total(|t| t.mesh_force_s),
        total(|t| t.tooth_stress_rainflow_s),
        total(|t| t.damage_s),
        total(|t| t.signals_write_s),
        total(|t| t.cycles_write_s),
        total(|t| t.recording_s),
        report.output.display()
    );
    if let Some(required) = report.damage.first().map(|d| d.required_life_h) {
        println!("{}", verdict_headline(&report.duty_cycle, required));
        let page = report.output.join("report.html");
        if page.is_file() {
            println!("report: {}", page.display());
        }
    }
}

/// What `run` prints of a study: each variant's verdict, the uncertainty and the flipping
/// sensitivities.
fn print_study(report: &ptolife_pipeline::StudyReport) {
    for line in variant_verdicts(&VariantsReport {
        name: &report.name,
        version: env!("CARGO_PKG_VERSION"),
        date: "",
        variants: &report.outcomes,
        rows: &report.rows,
        sensitivity: &report.sensitivity,
        uncertainty: None,
    }) {
        println!("{line}");
    }
    for row in &report.uncertainty {
        let n = row.lives_h.len();
        let life = |p| row.life_percentile(p, n).unwrap_or(f64::NAN);
        println!(
            "uncertainty: {} {} life P10 {:.0} h, P50 {:.0} h, P90 {:.0} h; P(fail {} h) {:.3}",
            row.gear,
            row.failure_mode,
            life(0.1),
            life(0.5),
            life(0.9),
            row.required_life_h,
            row.failure_probability(n)
        );
    }
    for row in report.sensitivity.iter().filter(|r| r.flips_verdict()) {
        println!(
            "sensitivity: {} from {} to {} flips the verdict on {} {}",
            row.parameter, row.low, row.high, row.gear, row.failure_mode
        );
    }
    println!(
        "\n{} variant(s) and {} sensitivity run(s) in {:.1} s\nwrote {}",
        report.variants.len(),
        2 * report.sensitivity.len(),
        report.elapsed.as_secs_f64(),
        report.output.display()
    );
}

/// A run's error as the exit status says it: bad input (2) or a failed run (1).
fn failure(e: RunError) -> Failure {
    if let Some(signal) = e.interruption() {
        return Failure::Interrupted(signal.exit_status(), e.to_string());
    }
    if e.is_input() {
        Failure::Input(e.to_string())
    } else {
        Failure::Run(e.to_string())
    }
}

fn execute(command: Command) -> Result<(), Failure> {
    match command {
        Command::Run {
            pipeline,
            out,
            threads,
            shard,
            shard_from_env,
            resume,
            staging,
        } => {
            if threads == Some(0) {
                return Err(Failure::Input("--threads: expected at least 1".into()));
            }
            let shard = match (shard, shard_from_env) {
                (Some(k), _) => Some(k),
                (None, true) => Some(
                    shard::ShardIndex::from_env(|name| std::env::var(name).ok())
                        .map_err(|e| Failure::Input(e.to_string()))?,
                ),
                (None, false) => None,
            };
            if resume && shard.is_none() {
                return Err(Failure::Input(
                    "--resume: only a shard resumes (give --shard K/N or --shard-from-env)".into(),
                ));
            }
            let loaded = load(pipeline.as_ref())?;
            if let Some(index) = shard {
                return run_shard(&loaded, index, out, threads, resume, staging.into());
            }
            let options = RunOptions {
                output: out,
                threads,
                progress: true,
                staging: staging.into(),
            };
            match loaded {
                Pipeline::Plan(plan) => {
                    eprintln!("{}", plan.cost());
                    print_run(&run(&plan, &options).map_err(failure)?);
                }
                Pipeline::Study(study) => {
                    let reuse = study.rated_from();
                    let reused = |kind: Reuse| {
                        reuse
                            .iter()
                            .filter(|r| r.is_some_and(|(_, k)| k == kind))
                            .count()
                    };
                    eprintln!(
                        "{} variant(s), {} sensitivity run(s), {} uncertainty sample(s), {} of \
                         them rated on the baseline's stresses and {} on its simulation: {}",
                        study.variants.len(),
                        2 * study.sensitivity.len(),
                        study.uncertainty.as_ref().map_or(0, |u| u.samples.len()),
                        reused(Reuse::Stresses),
                        reused(Reuse::Simulation),
                        study.cost()
                    );
                    print_study(&run_study(&study, &options).map_err(failure)?);
                }
            }
            Ok(())
        }
        Command::Merge {
            shards,
            out,
            staging,
        } => {
            let options = RunOptions {
                output: out,
                threads: None,
                progress: false,
                staging: staging.into(),
            };
            match shard::merge(&shards, &options).map_err(failure)? {
                shard::Merged::Plan(report) => print_run(&report),
                shard::Merged::Study(report) => print_study(&report),
            }
            Ok(())
        }
        Command::Calibrate {
            pipeline,
            targets,
            out,
            threads,
            staging,
        } => {
            let read = |path: &PathBuf| {
                std::fs::read_to_string(path)
                    .map_err(|e| Failure::Input(format!("{}: {e}", path.display())))
            };
            let (text, targets_text) = (read(&pipeline)?, read(&targets)?);
            let label = pipeline.display().to_string();
            let targets = calibrate::read_targets(&targets.display().to_string(), &targets_text)
                .map_err(|e| Failure::Input(e.to_string()))?;
            let plan = ptolife_pipeline::Plan::from_yaml(&label, &text)
                .map_err(|e| Failure::Input(e.to_string()))?;
            let out = out.unwrap_or_else(|| {
                let mut name = plan.output.clone().into_os_string();
                name.push("-calibration");
                PathBuf::from(name)
            });
            let options = calibrate::CalibrateOptions {
                threads,
                staging: staging.into(),
            };
            let report = calibrate::calibrate(&label, &text, &targets, &out, &options).map_err(
                |e| match e {
                    calibrate::CalibrationError::Input(e) => Failure::Input(e.to_string()),
                    calibrate::CalibrationError::Run(e) => failure(e),
                    other => Failure::Run(other.to_string()),
                },
            )?;
            for u in &report.unknowns {
                println!(
                    "{} = {} (was {}, bounds {} … {}){}",
                    u.path,
                    u.values[1],
                    u.values[0],
                    u.bounds[0],
                    u.bounds[1],
                    if u.at_bound() { ": at a bound" } else { "" }
                );
            }
            print!("{}", report.targets_csv());
            for t in report.unmet() {
                println!(
                    "cannot meet {} {} within {:.0} %: measured {}, best {} ({:+.1} %)",
                    t.target.mode_id,
                    t.target.statistic,
                    100.0 * report.tolerance,
                    t.target.value,
                    t.simulated[1],
                    100.0 * t.error()
                );
            }
            println!(
                "objective {:.4e} → {:.4e} in {} runs\nwrote {}",
                report.objective[0],
                report.objective[1],
                report.evaluations,
                out.display()
            );
            Ok(())
        }
        Command::Plan {
            pipeline,
            json,
            shards,
        } => {
            if shards == 0 {
                return Err(Failure::Input("--shards: expected at least 1".into()));
            }
            let loaded = load(Some(&pipeline))?;
            let hash = shard::plan_hash(&loaded.resolved_yaml());
            let cases = shard::cases(&loaded);
            let assigned = shard::assign(&cases, shards);
            let mut shard_of = vec![0; cases.len()];
            for (k, members) in assigned.iter().enumerate() {
                for &i in members {
                    shard_of[i] = k;
                }
            }
            let load: Vec<f64> = assigned
                .iter()
                .map(|m| m.iter().map(|&i| cases[i].cost_s).sum())
                .collect();
            let cost = loaded.cost();
            if json {
                let value = serde_json::json!({
                    "version": env!("CARGO_PKG_VERSION"),
                    "hash": hash,
                    "written_bytes": cost.written_bytes,
                    "shards": shards,
                    "shard_cost_s": load,
                    "cases": cases.iter().zip(&shard_of).map(|(c, k)| serde_json::json!({
                        "id": c.id, "cost_s": c.cost_s, "shard": k,
                    })).collect::<Vec<_>>(),
                });
                println!(
                    "{}",
                    serde_json::to_string_pretty(&value).expect("JSON serialises")
                );
            } else {
                println!("plan {hash} (ptolife {})", env!("CARGO_PKG_VERSION"));
                for (c, k) in cases.iter().zip(&shard_of) {
                    println!("{:<60} {:>9.1} s  shard {k}", c.id, c.cost_s);
                }
                println!(
                    "{cost}; {shards} shard(s) (an array of {shards}, indices 0–{}), the largest about {:.0} s",
                    shards - 1,
                    load.iter().copied().fold(0.0, f64::max)
                );
            }
            Ok(())
        }
        Command::Init { file, from } => {
            ptolife_pipeline::starter::write_starter(&file, &from)
                .map_err(|e| Failure::Input(e.to_string()))?;
            println!(
                "wrote {}: `ptolife validate {0}` checks it, `ptolife run {0}` runs it",
                file.display()
            );
            Ok(())
        }
        Command::Validate { pipeline } => {
            print!("{}", load(Some(&pipeline))?.resolved_yaml());
            Ok(())
        }
        Command::Modes { pipeline } => {
            match load(Some(&pipeline))? {
                Pipeline::Plan(plan) => print!("{}", modes_text(&position_modes(&plan))),
                Pipeline::Study(study) => {
                    for v in &study.variants {
                        println!("variant {}:", v.name);
                        print!("{}", modes_text(&position_modes(&v.plan)));
                    }
                }
            }
            Ok(())
        }
        Command::Schema => {
            let schema = schemars::schema_for!(ptolife_pipeline::spec::PipelineFile);
            println!(
                "{}",
                serde_json::to_string_pretty(&schema).expect("the schema serialises")
            );
            Ok(())
        }
        Command::Rainflow {
            file,
            column,
            method,
            residue,
            hysteresis,
        } => {
            if !(hysteresis.is_finite() && hysteresis >= 0.0) {
                return Err(Failure::Input(format!(
                    "--hysteresis: expected a finite number of zero or more, got {hysteresis}"
                )));
            }
            let values = ptolife_reports::read_column(&file, &column)
                .map_err(|e| Failure::Input(e.to_string()))?;
            let policy = residue;
            let mut out = String::from("range,mean,count,start,end\n");
            let mut record = |c: RainflowCycle| {
                out.push_str(&format!(
                    "{},{},{},{},{}\n",
                    c.range, c.mean, c.count, c.from.index, c.to.index
                ));
            };
            let mut counter = RainflowCounter::new(method, hysteresis);
            counter.push(&values, &mut record);
            counter.finish(policy, &mut record);
            print!("{out}");
            Ok(())
        }
        Command::Presets { action: None } => {
            for kind in [
                PresetKind::Pipeline,
                PresetKind::Driveline,
                PresetKind::DriveModes,
                PresetKind::Engine,
                PresetKind::Material,
                PresetKind::DutyCycle,
            ] {
                for p in PRESETS.iter().filter(|p| p.kind == kind) {
                    println!(
                        "{:<28} {:<12} {}",
                        p.name,
                        format!("{kind:?}").to_lowercase(),
                        p.description
                    );
                }
            }
            Ok(())
        }
        Command::Presets {
            action: Some(PresetsAction::Show { name }),
        } => match presets::show(&name) {
            Some(text) => {
                print!("{text}");
                Ok(())
            }
            None => Err(Failure::Input(format!(
                "no preset `{name}`; `ptolife presets` lists them"
            ))),
        },
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Err(e) = ptolife_pipeline::interrupt::install() {
        eprintln!("warning: Ctrl-C and SIGTERM are not handled ({e}): a stopped run may leave its staging folder");
    }
    match execute(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Run(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(1)
        }
        Err(Failure::Interrupted(status, message)) => {
            eprintln!("{message}");
            ExitCode::from(status)
        }
    }
}
