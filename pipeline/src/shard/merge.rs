//! Merging shard folders into what a single-machine run writes: every manifest checked first —
//! one plan hash, one version, one shard count, each case exactly once, every file its size and
//! sha256 — then the run's (or study's) epilogue over the cases' records, their per-mode files
//! linked in and their recordings put into one.

use super::execute::{link_or_copy, record_path};
use super::manifest::Manifest;
use super::{assign, cases, plan_hash, Case};
use crate::recording::RecordingError;
use crate::run::{
    run_all_from, CaseSource, ModeResult, RunError, RunOptions, RunReport, MODE_RECORDINGS,
};
use crate::study::{run_study_from, Pipeline, StudyReport};
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use rerun::RecordingStream;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// What a merge wrote: a plan's run or a study's.
#[derive(Debug)]
#[allow(clippy::large_enum_variant)]
pub enum Merged {
    /// One plan's outputs.
    Plan(RunReport),
    /// A study's outputs.
    Study(StudyReport),
}

/// At most this many cases are named in a message; the count says how many there are.
const NAMED: usize = 8;

/// Merge the shard folders `shards` into `options.output` (default: the plan's output folder).
/// A shard set that does not cover the plan exactly once, or a file that is not what its
/// manifest says, is [`RunError::ShardInput`] (exit 2) naming the cases and the array indices to
/// resubmit, and nothing is written.
pub fn merge(shards: &[PathBuf], options: &RunOptions) -> Result<Merged, RunError> {
    let (pipeline, owner, manifests) = check(shards)?;
    let all = cases(&pipeline);
    let plans = pipeline.plans();
    let read = |p: usize, dir: &Path, recording: Option<&RecordingStream>| {
        let folder = &plans[p].1;
        let mut results = Vec::new();
        for case in all.iter().filter(|c| c.at.plan == p) {
            let shard = &shards[owner[&case.id]];
            let manifest = &manifests[owner[&case.id]];
            let record = shard.join(record_path(&case.id));
            let file = std::fs::File::open(&record).map_err(crate::run::io_error(&record))?;
            let mut result: ModeResult = ciborium::from_reader(std::io::BufReader::new(file))
                .map_err(|e| RunError::ShardInput(format!("{}: {e}", record.display())))?;
            let entry = manifest.case(&case.id).expect("checked to be there");
            result.timings = entry.timings.clone();
            results.push(result);
            if case.at.realization != 0 {
                continue;
            }
            for file in &entry.files[1..] {
                let in_plan = Path::new(&file.path)
                    .strip_prefix(folder)
                    .expect("a case's files are in its plan's folder");
                if in_plan.starts_with(MODE_RECORDINGS) {
                    if let Some(stream) = recording {
                        forward_recording(&shard.join(&file.path), stream)?;
                    }
                } else {
                    link_or_copy(&shard.join(&file.path), &dir.join(in_plan))?;
                }
            }
        }
        Ok(results)
    };
    let source = CaseSource::Recorded(&read);
    Ok(match &pipeline {
        Pipeline::Plan(plan) => {
            let output = options
                .output
                .clone()
                .unwrap_or_else(|| plan.output.clone());
            let mut reports = run_all_from(&[(plan, output)], options, &source, &[None])?;
            Merged::Plan(reports.pop().expect("one plan, one report"))
        }
        Pipeline::Study(study) => Merged::Study(run_study_from(study, options, &source)?),
    })
}

/// What [`check`] found: the plan, for each case id the index in `shards` of the shard that has
/// it, and the shards' manifests.
type Checked = (Pipeline, BTreeMap<String, usize>, Vec<Manifest>);

/// Check `shards` against each other and the plan they name.
fn check(shards: &[PathBuf]) -> Result<Checked, RunError> {
    let refuse =
        |lines: Vec<String>| RunError::ShardInput(format!("merge: {}", lines.join("\n  ")));
    if shards.is_empty() {
        return Err(refuse(vec!["no shard folders given".into()]));
    }
    let mut manifests = Vec::new();
    let mut unreadable = Vec::new();
    for dir in shards {
        match Manifest::read(dir) {
            Ok(m) => manifests.push(m),
            Err(e) => unreadable.push(e.to_string()),
        }
    }
    if !unreadable.is_empty() {
        return Err(refuse(unreadable));
    }
    let name = |i: usize| shards[i].display().to_string();
    let version = env!("CARGO_PKG_VERSION");
    let other_versions: Vec<String> = manifests
        .iter()
        .enumerate()
        .filter(|(_, m)| m.ptolife_version != version)
        .map(|(i, m)| format!("{} was written by ptolife {}", name(i), m.ptolife_version))
        .collect();
    if !other_versions.is_empty() {
        let mut lines = vec![format!(
            "shards of another version (this is ptolife {version}); rerun them with this one:"
        )];
        lines.extend(other_versions);
        return Err(refuse(lines));
    }
    let mut by_hash: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
    for (i, m) in manifests.iter().enumerate() {
        by_hash.entry(&m.plan_hash).or_default().push(i);
    }
    if by_hash.len() > 1 {
        let mut lines = vec!["the shards are of different plans (hash of resolved.yaml):".into()];
        for (hash, members) in &by_hash {
            let names: Vec<String> = members.iter().map(|&i| name(i)).collect();
            lines.push(format!(
                "{}…: {}",
                &hash[..hash.len().min(12)],
                names.join(", ")
            ));
        }
        return Err(refuse(lines));
    }
    let count = manifests[0].shard.count;
    if let Some(i) = manifests.iter().position(|m| m.shard.count != count) {
        return Err(refuse(vec![format!(
            "{} is shard {} but {} is shard {}: merge the shards of one split",
            name(i),
            manifests[i].shard,
            name(0),
            manifests[0].shard
        )]));
    }
    let mut by_index: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (i, m) in manifests.iter().enumerate() {
        by_index.entry(m.shard.index).or_default().push(i);
    }
    let twice: Vec<String> = by_index
        .iter()
        .filter(|(_, members)| members.len() > 1)
        .map(|(k, members)| {
            let names: Vec<String> = members.iter().map(|&i| name(i)).collect();
            format!("shard {k}/{count} is given twice: {}", names.join(", "))
        })
        .collect();
    if !twice.is_empty() {
        return Err(refuse(twice));
    }
    // The plan, from the first shard's resolved.yaml, which its manifest vouches for.
    let first = &shards[0];
    let resolved = manifests[0]
        .files
        .iter()
        .find(|f| f.path == "resolved.yaml")
        .ok_or_else(|| {
            refuse(vec![format!(
                "{}: the manifest lists no resolved.yaml",
                name(0)
            )])
        })?;
    resolved
        .check(first)
        .map_err(|e| refuse(vec![format!("{}: {e}", name(0))]))?;
    let path = first.join("resolved.yaml");
    let text = std::fs::read_to_string(&path).map_err(crate::run::io_error(&path))?;
    if plan_hash(&text) != manifests[0].plan_hash {
        return Err(refuse(vec![format!(
            "{}: resolved.yaml is not the plan the manifest names",
            path.display()
        )]));
    }
    let pipeline = Pipeline::from_yaml(&path.display().to_string(), &text)
        .map_err(|e| refuse(vec![e.to_string()]))?;
    let all = cases(&pipeline);
    let owner = coverage(&all, &manifests, count).map_err(&refuse)?;
    // Every file of every case.
    let mut corrupt = Vec::new();
    let mut resubmit = BTreeSet::new();
    for (i, m) in manifests.iter().enumerate() {
        for case in &m.cases {
            for file in &case.files {
                if let Err(e) = file.check(&shards[i]) {
                    corrupt.push(format!("{}: case {}: {e}", name(i), case.id));
                    resubmit.insert(m.shard.index);
                }
            }
        }
    }
    if !corrupt.is_empty() {
        let mut lines = vec![format!(
            "{} file(s) are not what their manifest says; resubmit array {} {}:",
            corrupt.len(),
            if resubmit.len() == 1 {
                "index"
            } else {
                "indices"
            },
            joined(&resubmit)
        )];
        lines.extend(corrupt);
        return Err(refuse(lines));
    }
    let owner = owner
        .into_iter()
        .map(|(id, i)| (id.to_string(), i))
        .collect();
    Ok((pipeline, owner, manifests))
}

/// Which manifest has each case of `all`; every case must be in exactly one, and no manifest
/// may name a case the plan does not have. Otherwise what is wrong, with the array indices that
/// `count` shards give the missing cases.
fn coverage<'a>(
    all: &'a [Case],
    manifests: &'a [Manifest],
    count: usize,
) -> Result<BTreeMap<&'a str, usize>, Vec<String>> {
    let known: BTreeSet<&str> = all.iter().map(|c| c.id.as_str()).collect();
    let mut owners: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
    let mut unknown = Vec::new();
    for (i, m) in manifests.iter().enumerate() {
        for case in &m.cases {
            if known.contains(case.id.as_str()) {
                owners.entry(case.id.as_str()).or_default().push(i);
            } else {
                unknown.push(format!(
                    "shard {} has case {}, which the plan has not",
                    m.shard, case.id
                ));
            }
        }
    }
    if !unknown.is_empty() {
        return Err(unknown);
    }
    let duplicated: Vec<String> = owners
        .iter()
        .filter(|(_, o)| o.len() > 1)
        .map(|(id, o)| {
            let shards: Vec<String> = o.iter().map(|&i| manifests[i].shard.to_string()).collect();
            format!("case {id} is in shards {}", shards.join(" and "))
        })
        .collect();
    if !duplicated.is_empty() {
        let mut lines = vec![format!(
            "{} case(s) are in more than one shard:",
            duplicated.len()
        )];
        lines.extend(duplicated.into_iter().take(NAMED));
        return Err(lines);
    }
    let shard_of: BTreeMap<usize, usize> = assign(all, count)
        .into_iter()
        .enumerate()
        .flat_map(|(k, members)| members.into_iter().map(move |i| (i, k)))
        .collect();
    let missing: Vec<usize> = (0..all.len())
        .filter(|i| !owners.contains_key(all[*i].id.as_str()))
        .collect();
    if !missing.is_empty() {
        let indices: BTreeSet<usize> = missing.iter().map(|i| shard_of[i]).collect();
        let mut named: Vec<String> = missing
            .iter()
            .take(NAMED)
            .map(|&i| format!("{} (shard {}/{count})", all[i].id, shard_of[&i]))
            .collect();
        if missing.len() > NAMED {
            named.push(format!("and {} more", missing.len() - NAMED));
        }
        let mut lines = vec![format!(
            "{} of the plan's {} cases are in no shard; resubmit array {} {}:",
            missing.len(),
            all.len(),
            if indices.len() == 1 {
                "index"
            } else {
                "indices"
            },
            joined(&indices)
        )];
        lines.extend(named);
        return Err(lines);
    }
    Ok(owners.into_iter().map(|(id, o)| (id, o[0])).collect())
}

/// `1,4,5`, as `sbatch --array` takes them.
fn joined(indices: &BTreeSet<usize>) -> String {
    indices
        .iter()
        .map(usize::to_string)
        .collect::<Vec<_>>()
        .join(",")
}

/// Send the series of the per-mode recording at `path` to `stream` (its layout is the merge's
/// own).
fn forward_recording(path: &Path, stream: &RecordingStream) -> Result<(), RunError> {
    let fail = |e: &dyn std::fmt::Display| {
        RunError::Recording(RecordingError::of(format!("{}: {e}", path.display())))
    };
    let file = std::fs::File::open(path).map_err(crate::run::io_error(path))?;
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let msg = msg.map_err(|e| fail(&e))?;
        if let LogMsg::ArrowMsg(store, arrow) = msg {
            if store.is_recording() {
                stream.send_chunk(Chunk::from_arrow_msg(&arrow).map_err(|e| fail(&e))?);
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::manifest::{CaseEntry, FORMAT};
    use super::super::ShardIndex;
    use super::*;
    use crate::run::CaseRef;

    fn plan_cases(n: usize) -> Vec<Case> {
        (0..n)
            .map(|i| Case {
                id: format!("m{i}/0"),
                cost_s: 1.0 + i as f64,
                at: CaseRef {
                    plan: 0,
                    mode: i,
                    realization: 0,
                },
            })
            .collect()
    }

    fn manifests(all: &[Case], count: usize) -> Vec<Manifest> {
        assign(all, count)
            .into_iter()
            .enumerate()
            .map(|(k, members)| Manifest {
                format: FORMAT.into(),
                ptolife_version: "0".into(),
                plan_hash: "h".into(),
                shard: ShardIndex::new(k, count).unwrap(),
                files: Vec::new(),
                cases: members
                    .into_iter()
                    .map(|i| CaseEntry {
                        id: all[i].id.clone(),
                        timings: Default::default(),
                        files: Vec::new(),
                    })
                    .collect(),
            })
            .collect()
    }

    #[test]
    fn coverage_names_missing_duplicated_and_unknown_cases() {
        let all = plan_cases(7);
        let full = manifests(&all, 3);
        let owner = coverage(&all, &full, 3).unwrap();
        assert_eq!(owner.len(), 7);
        // Shard 1 gone: its cases are named with their index.
        let mut without = full.clone();
        let gone = without.remove(1);
        let lines = coverage(&all, &without, 3).unwrap_err();
        assert!(lines[0].contains("resubmit array index 1:"), "{lines:?}");
        assert_eq!(lines.len(), 1 + gone.cases.len());
        assert!(lines[1].contains(&gone.cases[0].id) && lines[1].contains("(shard 1/3)"));
        // A case in two shards.
        let mut twice = full.clone();
        let moved = twice[0].cases[0].clone();
        twice[2].cases.push(moved.clone());
        let lines = coverage(&all, &twice, 3).unwrap_err();
        assert!(
            lines[1].contains(&format!("case {} is in shards 0/3 and 2/3", moved.id)),
            "{lines:?}"
        );
        // A case the plan has not.
        let mut foreign = full;
        foreign[0].cases[0].id = "other/0".into();
        let lines = coverage(&all, &foreign, 3).unwrap_err();
        assert!(lines[0].contains("case other/0, which the plan has not"));
    }
}
