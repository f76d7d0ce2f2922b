//! A pipeline's run split over a cluster's job array (docs/cluster.md): the cases as a scheduler sees
//! them, each with a stable id (`[<folder>/]<mode>/<realization>`, the folder a study's plan
//! has in the output: `<variant>`, `sensitivity/<point>`, `uncertainty/<sample>`) and its
//! estimated cost; the plan's hash (sha256 of its complete `resolved.yaml`); a balanced
//! assignment of the cases to `N` shards; which shard a task is ([`index`]); the shard folder
//! and its manifest ([`manifest`]); running one shard ([`execute`]) and merging the shards into
//! what a single run writes ([`merge`]).

pub mod execute;
pub mod index;
pub mod manifest;
pub mod merge;

pub use execute::{run_shard, ShardOptions, ShardReport};
pub use index::{ShardIndex, ShardIndexError};
pub use merge::{merge, Merged};

use crate::plan::CPU_S_PER_STEP;
use crate::run::{all_cases, CaseRef};
use crate::study::Pipeline;
use sha2::{Digest, Sha256};
use std::path::Path;

/// One case of a pipeline.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Its id, stable whatever else the plan holds.
    pub id: String,
    /// Its estimated CPU time \[s\].
    pub cost_s: f64,
    /// Which plan of [`Pipeline::plans`], mode and realization it is.
    pub(crate) at: CaseRef,
}

/// Every case of `pipeline`, in the order a single-machine run lays out their results.
pub fn cases(pipeline: &Pipeline) -> Vec<Case> {
    let plans = pipeline.plans();
    let refs: Vec<_> = plans.iter().map(|(plan, _)| *plan).collect();
    all_cases(&refs)
        .into_iter()
        .map(|at| {
            let (plan, folder) = &plans[at.plan];
            let mode = &plan.modes[at.mode];
            Case {
                id: case_id(folder, &mode.mode.id, at.realization),
                cost_s: mode.estimated_steps(plan) * CPU_S_PER_STEP,
                at,
            }
        })
        .collect()
}

/// `<folder>/<mode>/<realization>`, or `<mode>/<realization>` for a single plan's.
fn case_id(folder: &Path, mode_id: &str, realization: u32) -> String {
    let folder = folder.to_string_lossy();
    if folder.is_empty() {
        format!("{mode_id}/{realization}")
    } else {
        format!("{folder}/{mode_id}/{realization}")
    }
}

/// sha256 of `bytes`, in hex.
pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// sha256 of `resolved_yaml`, in hex: what every shard of one plan must agree on.
pub fn plan_hash(resolved_yaml: &str) -> String {
    sha256_hex(resolved_yaml.as_bytes())
}

/// `cases` over `shards` shards, balanced by cost: the costliest case first, each to the shard
/// with the least cost so far (the lowest index on a tie). Returns each shard's case indices in
/// the cases' order. Deterministic: the same cases and N give the same assignment.
pub fn assign(cases: &[Case], shards: usize) -> Vec<Vec<usize>> {
    let shards = shards.max(1);
    let mut order: Vec<usize> = (0..cases.len()).collect();
    order.sort_by(|&a, &b| cases[b].cost_s.total_cmp(&cases[a].cost_s));
    let mut load = vec![0.0f64; shards];
    let mut assigned: Vec<Vec<usize>> = vec![Vec::new(); shards];
    for i in order {
        let lightest = (0..shards)
            .min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b)))
            .expect("at least one shard");
        load[lightest] += cases[i].cost_s;
        assigned[lightest].push(i);
    }
    for shard in &mut assigned {
        shard.sort_unstable();
    }
    assigned
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cases(costs: &[f64]) -> Vec<Case> {
        costs
            .iter()
            .enumerate()
            .map(|(i, &c)| Case {
                id: format!("m{i}/0"),
                cost_s: c,
                at: CaseRef {
                    plan: 0,
                    mode: i,
                    realization: 0,
                },
            })
            .collect()
    }

    #[test]
    fn every_case_lands_in_exactly_one_shard_for_any_count() {
        let costs: Vec<f64> = (0..37).map(|i| 1.0 + (i * 7 % 11) as f64).collect();
        let all = cases(&costs);
        for n in 1..=64 {
            let shards = assign(&all, n);
            assert_eq!(shards.len(), n);
            let mut seen: Vec<usize> = shards.iter().flatten().copied().collect();
            seen.sort_unstable();
            assert_eq!(seen, (0..all.len()).collect::<Vec<_>>(), "N = {n}");
            // Greedy longest-first: no shard exceeds the mean load by more than the largest case.
            let loads: Vec<f64> = shards
                .iter()
                .map(|s| s.iter().map(|&i| all[i].cost_s).sum())
                .collect();
            let mean = costs.iter().sum::<f64>() / n as f64;
            let largest = costs.iter().copied().fold(0.0, f64::max);
            assert!(
                loads.iter().all(|&l| l <= mean + largest),
                "N = {n}: {loads:?}"
            );
            assert_eq!(assign(&all, n), shards, "deterministic");
        }
    }

    #[test]
    fn the_hash_is_the_sha256_of_the_text() {
        // sha256("abc"), FIPS 180-2's example.
        assert_eq!(
            plan_hash("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
