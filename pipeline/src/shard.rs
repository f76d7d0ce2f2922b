//! The cases of a pipeline as a scheduler sees them (issue 17): each with a stable id
//! (`[variant/]mode/realization`, a study's points and samples under `sensitivity/<point>/` and
//! `uncertainty/<sample>/`) and its estimated cost, the plan's hash (sha256 of its complete
//! `resolved.yaml`), and a balanced assignment of the cases to `N` shards.

use crate::plan::{Plan, CPU_S_PER_STEP};
use crate::study::Pipeline;
use sha2::{Digest, Sha256};

/// One case of a pipeline.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Its id, stable whatever else the plan holds.
    pub id: String,
    /// Its estimated CPU time \[s\].
    pub cost_s: f64,
}

/// Every case of `pipeline`, in the order a single-machine run lists them.
pub fn cases(pipeline: &Pipeline) -> Vec<Case> {
    let plans: Vec<&Plan> = match pipeline {
        Pipeline::Plan(plan) => vec![plan],
        Pipeline::Study(study) => study
            .variants
            .iter()
            .map(|v| &v.plan)
            .chain(study.sensitivity.iter().flat_map(|p| p.plans.iter()))
            .chain(
                study
                    .uncertainty
                    .iter()
                    .flat_map(|u| u.samples.iter().map(|s| &s.plan)),
            )
            .collect(),
    };
    plans
        .into_iter()
        .flat_map(|plan| {
            // A study's plans are named `<name>/<place>`; a single plan's cases have no prefix.
            let prefix = plan
                .name
                .split_once('/')
                .map_or(String::new(), |(_, rest)| format!("{rest}/"));
            (0..plan.realizations).flat_map(move |r| {
                let prefix = prefix.clone();
                plan.modes.iter().map(move |m| Case {
                    id: format!("{prefix}{}/{r}", m.mode.id),
                    cost_s: m.estimated_steps(plan) * CPU_S_PER_STEP,
                })
            })
        })
        .collect()
}

/// sha256 of `resolved_yaml`, in hex: what every shard of one plan must agree on.
pub fn plan_hash(resolved_yaml: &str) -> String {
    Sha256::digest(resolved_yaml.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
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
