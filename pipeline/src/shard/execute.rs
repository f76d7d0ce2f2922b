//! Running one shard: its cases on the node's cores, each case's record and files into a shard
//! folder laid out as the run's output folder is, the manifest last, the folder staged and put
//! in place whole; with `resume`, the cases a previous shard folder vouches for are kept.
//!
//! A shard folder holds `resolved.yaml`, `manifest.json`, `cases/<case id>.cbor` (the case's
//! record: its summary row, damage, timings and the report's traces, every number exactly), and
//! for realization 0 the mode's files where a run puts them (`[<folder>/]cycles/<mode>.parquet`,
//! `spectra/…`, `signals/…`, and with a recording `recording/<mode>.rrd`).

use super::manifest::{CaseEntry, FileEntry, Manifest, FORMAT, MANIFEST};
use super::{assign, cases, plan_hash, Case, ShardIndex};
use crate::plan::{Plan, CASE_RECORD_BYTES};
use crate::run::{
    create_mode_folders, io_error, mode_file, simulate_cases, CaseRecording, CaseRef, CaseTarget,
    ModeResult, OutputKind, RunError, RunOptions, Staging, StagingPolicy, MODE_FOLDERS,
    MODE_RECORDINGS,
};
use crate::study::Pipeline;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How to run a shard.
#[derive(Debug, Clone, Default)]
pub struct ShardOptions {
    /// The shard folder.
    pub out: PathBuf,
    /// Worker threads (default: one per core).
    pub threads: Option<usize>,
    /// Draw the progress bar (only when stderr is a terminal).
    pub progress: bool,
    /// Keep the cases that the shard folder's manifest already vouches for.
    pub resume: bool,
    /// What to do about other runs of the same shard folder.
    pub staging: StagingPolicy,
}

/// What a finished shard did.
#[derive(Debug, Clone)]
pub struct ShardReport {
    /// The shard folder.
    pub out: PathBuf,
    /// Its manifest.
    pub manifest: Manifest,
    /// How many of its cases it ran (the others a previous run of it had).
    pub ran: usize,
    /// Wall time.
    pub elapsed: Duration,
}

/// The bytes a shard writes for the cases `mine` of `all`: each case's record and, in
/// realization 0, its mode's files and its own recording (whatever the plan's sink). A resumed
/// shard links the cases it keeps, so this is at most what it needs.
fn estimated_bytes(plans: &[(&Plan, PathBuf)], all: &[Case], mine: &[usize]) -> u64 {
    let cases: f64 = mine
        .iter()
        .map(|&i| {
            let at = all[i].at;
            let plan = plans[at.plan].0;
            let files = if at.realization == 0 {
                plan.estimated_mode_bytes(at.mode) + plan.estimated_recording_bytes(at.mode)
            } else {
                0.0
            };
            CASE_RECORD_BYTES + files
        })
        .sum();
    cases.ceil() as u64
}

/// The name of a case's record in a shard folder.
pub(crate) fn record_path(case_id: &str) -> String {
    format!("cases/{case_id}.cbor")
}

/// Run shard `shard` of `pipeline` into `options.out`.
pub fn run_shard(
    pipeline: &Pipeline,
    shard: ShardIndex,
    options: &ShardOptions,
) -> Result<ShardReport, RunError> {
    let started = Instant::now();
    let resolved = pipeline.resolved_yaml();
    let hash = plan_hash(&resolved);
    let all = cases(pipeline);
    let mine = assign(&all, shard.count).swap_remove(shard.index);
    let previous = if options.resume && options.out.join(MANIFEST).exists() {
        Some(previous_manifest(&options.out, &hash, shard)?)
    } else {
        None
    };
    let plans = pipeline.plans();
    let bytes = estimated_bytes(&plans, &all, &mine) + resolved.len() as u64;
    let staging = Staging::new(&options.out, OutputKind::Shard, || bytes, options.staging)?;
    let root = staging.path();
    let resolved_path = root.join("resolved.yaml");
    std::fs::write(&resolved_path, &resolved).map_err(io_error(&resolved_path))?;
    // The cases a previous run of this shard finished, linked into the new folder.
    let mut kept: Vec<(usize, CaseEntry)> = Vec::new();
    let mut to_run: Vec<usize> = Vec::new();
    for &i in &mine {
        let vouched = previous
            .as_ref()
            .and_then(|m| m.case(&all[i].id))
            .filter(|entry| entry.files.iter().all(|f| f.check(&options.out).is_ok()));
        match vouched {
            Some(entry) => {
                for file in &entry.files {
                    link_or_copy(&options.out.join(&file.path), &root.join(&file.path))?;
                }
                kept.push((i, entry.clone()));
            }
            None => to_run.push(i),
        }
    }
    let dirs: Vec<PathBuf> = plans.iter().map(|(_, folder)| root.join(folder)).collect();
    for (p, ((plan, _), dir)) in plans.iter().zip(&dirs).enumerate() {
        if to_run.iter().any(|&i| all[i].at.plan == p) {
            create_mode_folders(plan, dir)?;
        }
    }
    let targets: Vec<CaseTarget> = plans
        .iter()
        .zip(&dirs)
        .map(|((plan, _), dir)| CaseTarget {
            plan,
            dir,
            recording: CaseRecording::PerMode,
            dependents: Vec::new(),
            sharing: Vec::new(),
        })
        .collect();
    let refs: Vec<CaseRef> = to_run.iter().map(|&i| all[i].at).collect();
    let run_options = RunOptions {
        output: None,
        threads: options.threads,
        progress: options.progress,
        staging: options.staging,
    };
    let results = simulate_cases(&targets, &refs, &run_options)?;
    let mut entries = kept;
    let mut stopped = None;
    for (&i, result) in to_run.iter().zip(results) {
        let (plan, folder) = &plans[all[i].at.plan];
        match result {
            Ok(result) => {
                let entry = write_case(root, plan, folder, &all[i].id, all[i].at, &result)?;
                entries.push((i, entry));
            }
            // A signal (a scheduler's time limit): the finished cases are kept, so that the
            // task resubmitted with `--resume` runs only the others; what the stopped case
            // had begun to write goes.
            Err(RunError::Interrupted(signal)) => {
                stopped = Some(signal);
                let mode_id = &plan.modes[all[i].at.mode].mode.id;
                for file in case_files(folder, mode_id) {
                    let path = root.join(file);
                    if path.exists() {
                        std::fs::remove_file(&path).map_err(io_error(&path))?;
                    }
                }
            }
            Err(e) => return Err(e),
        }
    }
    entries.sort_by_key(|(i, _)| *i);
    let manifest = Manifest {
        format: FORMAT.into(),
        ptolife_version: env!("CARGO_PKG_VERSION").into(),
        plan_hash: hash,
        shard,
        files: vec![FileEntry::of(root, "resolved.yaml").map_err(io_error(&resolved_path))?],
        cases: entries.into_iter().map(|(_, entry)| entry).collect(),
    };
    manifest
        .write(root)
        .map_err(io_error(&root.join(MANIFEST)))?;
    if let Some(signal) = stopped {
        staging.commit_despite_signal()?;
        return Err(RunError::ShardStopped {
            signal,
            folder: options.out.display().to_string(),
            kept: manifest.cases.len(),
            cases: mine.len(),
        });
    }
    staging.commit()?;
    Ok(ShardReport {
        out: options.out.clone(),
        manifest,
        ran: to_run.len(),
        elapsed: started.elapsed(),
    })
}

/// The manifest of the shard folder being resumed, which must be of the same plan and shard.
fn previous_manifest(out: &Path, hash: &str, shard: ShardIndex) -> Result<Manifest, RunError> {
    let refuse = |why: String| RunError::ShardInput(format!("--resume: {why}"));
    let manifest = Manifest::read(out).map_err(|e| refuse(e.to_string()))?;
    if manifest.plan_hash != hash {
        return Err(refuse(format!(
            "{} is a shard of another plan (hash {}, this plan's {hash}); give another --out",
            out.display(),
            manifest.plan_hash
        )));
    }
    if manifest.shard != shard {
        return Err(refuse(format!(
            "{} is shard {}, not {shard}",
            out.display(),
            manifest.shard
        )));
    }
    Ok(manifest)
}

/// Write case `id`'s record beside the files it wrote, and vouch for them all.
fn write_case(
    root: &Path,
    plan: &Plan,
    folder: &Path,
    id: &str,
    at: CaseRef,
    result: &ModeResult,
) -> Result<CaseEntry, RunError> {
    let record = record_path(id);
    let path = root.join(&record);
    std::fs::create_dir_all(path.parent().expect("under cases/")).map_err(io_error(&path))?;
    let file = std::fs::File::create(&path).map_err(io_error(&path))?;
    let mut writer = std::io::BufWriter::new(file);
    ciborium::into_writer(result, &mut writer).map_err(|e| RunError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    })?;
    std::io::Write::flush(&mut writer).map_err(io_error(&path))?;
    let mut relative = vec![record];
    if at.realization == 0 {
        for in_plan in case_files(folder, &plan.modes[at.mode].mode.id) {
            if root.join(&in_plan).exists() {
                relative.push(in_plan.to_string_lossy().into_owned());
            }
        }
    }
    let files = relative
        .iter()
        .map(|r| FileEntry::of(root, r).map_err(io_error(&root.join(r))))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(CaseEntry {
        id: id.to_string(),
        timings: result.timings.clone(),
        files,
    })
}

/// The files a mode may write in realization 0 into the plan's `folder` of a shard: its
/// signals, cycles, spectra and recording.
fn case_files(folder: &Path, mode_id: &str) -> Vec<PathBuf> {
    MODE_FOLDERS
        .iter()
        .map(|f| mode_file(f, mode_id))
        .chain([Path::new(MODE_RECORDINGS).join(format!("{mode_id}.rrd"))])
        .map(|file| folder.join(file))
        .collect()
}

/// Put `from` at `to`: a hard link where the filesystem allows one (the file is not written
/// again), else a copy.
pub(crate) fn link_or_copy(from: &Path, to: &Path) -> Result<(), RunError> {
    if let Some(parent) = to.parent() {
        std::fs::create_dir_all(parent).map_err(io_error(parent))?;
    }
    if std::fs::hard_link(from, to).is_err() {
        std::fs::copy(from, to).map_err(io_error(from))?;
    }
    Ok(())
}
