//! Which shard a task is: `K/N` from the command line, or the index a scheduler gives an array
//! task (Slurm, Kubernetes Indexed Jobs, AWS Batch) with the array's size.

use std::fmt;
use std::str::FromStr;

/// Shard `index` of `count`, `0 ≤ index < count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ShardIndex {
    /// From 0.
    pub index: usize,
    /// How many shards the plan is split into.
    pub count: usize,
}

/// Why a shard index could not be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ShardIndexError(String);

/// The variable that, when set, gives the shard count whatever the scheduler says: a
/// resubmission of some indices of an array (`sbatch --array=1,4`) is a smaller array, whose
/// size is not the plan's shard count.
pub const SHARD_COUNT_VARIABLE: &str = "PTOLIFE_SHARD_COUNT";

/// Each scheduler's index variable and, where it has one, its array-size variable, in the order
/// they are looked for. A Kubernetes pod has no count variable: the Job's manifest sets
/// [`SHARD_COUNT_VARIABLE`].
pub const SCHEDULERS: [(&str, &str, Option<&str>); 3] = [
    (
        "Slurm",
        "SLURM_ARRAY_TASK_ID",
        Some("SLURM_ARRAY_TASK_COUNT"),
    ),
    ("Kubernetes", "JOB_COMPLETION_INDEX", None),
    (
        "AWS Batch",
        "AWS_BATCH_JOB_ARRAY_INDEX",
        Some("AWS_BATCH_JOB_ARRAY_SIZE"),
    ),
];

impl ShardIndex {
    /// Check `index` against `count`.
    pub fn new(index: usize, count: usize) -> Result<Self, ShardIndexError> {
        if count == 0 {
            return Err(ShardIndexError("the shard count must be at least 1".into()));
        }
        if index >= count {
            return Err(ShardIndexError(format!(
                "shard {index} of {count} does not exist: shards are numbered 0 to {}",
                count - 1
            )));
        }
        Ok(Self { index, count })
    }

    /// The shard a scheduler's array task is, from its environment (`variable` looks one up):
    /// the first scheduler whose index variable is set gives the index, and
    /// [`SHARD_COUNT_VARIABLE`] or else that scheduler's array size the count.
    pub fn from_env(variable: impl Fn(&str) -> Option<String>) -> Result<Self, ShardIndexError> {
        let number = |name: &str, text: String| {
            text.trim().parse::<usize>().map_err(|_| {
                ShardIndexError(format!(
                    "{name}={text:?}: expected a whole number of zero or more"
                ))
            })
        };
        let Some((scheduler, index_name, count_name)) = SCHEDULERS
            .into_iter()
            .find(|(_, index, _)| variable(index).is_some())
        else {
            let names: Vec<&str> = SCHEDULERS.iter().map(|(_, index, _)| *index).collect();
            return Err(ShardIndexError(format!(
                "--shard-from-env: none of {} is set; run as an array task, or give --shard K/N",
                names.join(", ")
            )));
        };
        let index = number(index_name, variable(index_name).expect("found above"))?;
        let count = match (variable(SHARD_COUNT_VARIABLE), count_name) {
            (Some(text), _) => number(SHARD_COUNT_VARIABLE, text)?,
            (None, Some(name)) => match variable(name) {
                Some(text) => number(name, text)?,
                None => {
                    return Err(ShardIndexError(format!(
                        "--shard-from-env: {scheduler} set {index_name} but neither \
                         {SHARD_COUNT_VARIABLE} nor {name}"
                    )))
                }
            },
            (None, None) => {
                return Err(ShardIndexError(format!(
                    "--shard-from-env: {scheduler} gives no array size; set \
                     {SHARD_COUNT_VARIABLE} to the shard count"
                )))
            }
        };
        Self::new(index, count).map_err(|e| {
            ShardIndexError(format!(
                "--shard-from-env: {index_name}={index} and a count of {count}: {e} (an array \
                 must be numbered from 0, `--array=0-{}`)",
                count.saturating_sub(1)
            ))
        })
    }
}

impl FromStr for ShardIndex {
    type Err = ShardIndexError;

    /// `K/N`.
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let bad = || {
            ShardIndexError(format!(
                "expected K/N (shard K of N, K from 0), got {text:?}"
            ))
        };
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let index = k.trim().parse::<usize>().map_err(|_| bad())?;
        let count = n.trim().parse::<usize>().map_err(|_| bad())?;
        Self::new(index, count)
    }
}

impl fmt::Display for ShardIndex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn env(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let map: HashMap<String, String> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |name| map.get(name).cloned()
    }

    #[test]
    fn k_of_n_parses_and_is_checked() {
        assert_eq!("2/3".parse(), Ok(ShardIndex { index: 2, count: 3 }));
        assert_eq!(" 0 / 1 ".parse(), Ok(ShardIndex { index: 0, count: 1 }));
        for bad in ["3/3", "0/0", "1", "a/3", "-1/3", "1/3/4", "", "1/"] {
            let e = bad.parse::<ShardIndex>().unwrap_err();
            assert!(!e.0.is_empty(), "{bad}");
        }
        assert!("3/3"
            .parse::<ShardIndex>()
            .unwrap_err()
            .0
            .contains("numbered 0 to 2"));
        assert_eq!(ShardIndex { index: 4, count: 9 }.to_string(), "4/9");
    }

    #[test]
    fn every_scheduler_maps_to_its_index_and_count() {
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]);
        assert_eq!(
            ShardIndex::from_env(slurm),
            Ok(ShardIndex::new(2, 3).unwrap())
        );
        let k8s = env(&[("JOB_COMPLETION_INDEX", "5"), ("PTOLIFE_SHARD_COUNT", "8")]);
        assert_eq!(
            ShardIndex::from_env(k8s),
            Ok(ShardIndex::new(5, 8).unwrap())
        );
        let aws = env(&[
            ("AWS_BATCH_JOB_ARRAY_INDEX", "0"),
            ("AWS_BATCH_JOB_ARRAY_SIZE", "10"),
        ]);
        assert_eq!(
            ShardIndex::from_env(aws),
            Ok(ShardIndex::new(0, 10).unwrap())
        );
        // A resubmission of indices 1 and 4 of 6 is an array of 2: the shard count comes
        // from PTOLIFE_SHARD_COUNT.
        let again = env(&[
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
            ("PTOLIFE_SHARD_COUNT", "6"),
        ]);
        assert_eq!(
            ShardIndex::from_env(again),
            Ok(ShardIndex::new(4, 6).unwrap())
        );
        // Slurm is looked for first.
        let both = env(&[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
            ("JOB_COMPLETION_INDEX", "0"),
        ]);
        assert_eq!(
            ShardIndex::from_env(both),
            Ok(ShardIndex::new(1, 2).unwrap())
        );
    }

    #[test]
    fn a_missing_or_bad_environment_is_named() {
        let none = ShardIndex::from_env(env(&[])).unwrap_err().0;
        for name in [
            "SLURM_ARRAY_TASK_ID",
            "JOB_COMPLETION_INDEX",
            "AWS_BATCH_JOB_ARRAY_INDEX",
        ] {
            assert!(none.contains(name), "{none}");
        }
        let k8s = ShardIndex::from_env(env(&[("JOB_COMPLETION_INDEX", "1")]))
            .unwrap_err()
            .0;
        assert!(k8s.contains("PTOLIFE_SHARD_COUNT"), "{k8s}");
        let bad = ShardIndex::from_env(env(&[
            ("SLURM_ARRAY_TASK_ID", "x"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
        ]))
        .unwrap_err()
        .0;
        assert!(bad.contains("SLURM_ARRAY_TASK_ID=\"x\""), "{bad}");
        // `--array=1-3` numbers from 1: task 3 of a count of 3 is refused, saying why.
        let from_one = ShardIndex::from_env(env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]))
        .unwrap_err()
        .0;
        assert!(from_one.contains("--array=0-2"), "{from_one}");
    }
}
