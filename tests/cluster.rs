//! End-to-end tests of a plan run as shards and merged: the merge of 1 and of 3 shards
//! gives a single run's bytes, what a merge refuses, a resumed shard, the schedulers' variables,
//! the Kubernetes manifests, and the shipped Slurm scripts on a real single-node Slurm.

use crate::cli::{pipeline_file, ptolife, scratch};
use crate::recording::read_recording;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Six modes × two realizations of the rotary tiller (whose soil differs per realization), 1 s
/// each after 0.5 s of warm-up: every stage, decimated signals and a recording, so that every
/// kind of per-case file crosses the merge; about 1 s of CPU in all.
const SMALL: &str = "name: small\noutput: OUT\ndriveline: { preset: shao2022 }\n\
drive_modes: { preset: table5, only: [pto540-g01, pto540-g06, pto540-g12, pto1000-g01, pto1000-g06, pto1000-g12] }\n\
excitation:\n  load: { kind: rotary_tiller }\n\
simulation: { duration_s: 1, warmup_s: 0.5, realizations: 2 }\n\
outputs: { signals: decimated }\n\
stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]\n\
rerun: { save: recording.rrd }\n";

fn ok(output: Output) -> Output {
    assert!(
        output.status.success(),
        "exit {:?}: {}",
        output.status.code(),
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// Every file of a run's folder by relative path, with its bytes (a report's dates blanked), but
/// the two that no two runs share: `timings.csv` (wall times) and `recording.rrd` (Rerun's chunk
/// ids are time-based); the recording's content is compared by [`assert_same_recording`].
fn compared_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, files: &mut BTreeMap<String, Vec<u8>>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(root, &path, files);
            } else {
                let name = path
                    .strip_prefix(root)
                    .unwrap()
                    .to_string_lossy()
                    .into_owned();
                if !name.ends_with("timings.csv") && !name.ends_with(".rrd") {
                    let mut bytes = std::fs::read(&path).unwrap();
                    if name.contains("report.") {
                        blank_dates(&mut bytes);
                    }
                    files.insert(name, bytes);
                }
            }
        }
    }
    let mut files = BTreeMap::new();
    walk(dir, dir, &mut files);
    files
}

/// Every `YYYY-MM-DD` in `bytes` as `0000-00-00`: a report names the day it was written, which
/// a run just before midnight and its merge just after do not share.
fn blank_dates(bytes: &mut [u8]) {
    let shape = *b"dddd-dd-dd";
    for i in 0..bytes.len().saturating_sub(shape.len() - 1) {
        let window = &bytes[i..i + shape.len()];
        let is_date = window.iter().zip(shape).all(|(&b, s)| {
            if s == b'd' {
                b.is_ascii_digit()
            } else {
                b == s
            }
        });
        if is_date {
            for (b, s) in bytes[i..i + shape.len()].iter_mut().zip(shape) {
                if s == b'd' {
                    *b = b'0';
                }
            }
        }
    }
}

fn assert_same_files(expected: &Path, got: &Path) {
    let (expected_files, got_files) = (compared_files(expected), compared_files(got));
    assert_eq!(
        expected_files.keys().collect::<Vec<_>>(),
        got_files.keys().collect::<Vec<_>>(),
        "{} against {}",
        got.display(),
        expected.display()
    );
    for (name, bytes) in &expected_files {
        assert!(
            &got_files[name] == bytes,
            "{name} of {} differs from the single run's",
            got.display()
        );
    }
}

/// The same entities with the same points (times and values, exactly) in both recordings.
fn assert_same_recording(expected: &Path, got: &Path) {
    let (a, b) = (read_recording(expected), read_recording(got));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, entity) in &a {
        assert!(entity.points == b[name].points, "{name}");
    }
}

/// Run every shard of `count` of `file` into `<dir>/shard-K`; the shard folders.
fn run_shards(file: &Path, dir: &Path, count: usize) -> Vec<PathBuf> {
    (0..count)
        .map(|k| {
            let out = dir.join(format!("shard-{k}"));
            ok(ptolife(&[
                "run",
                file.to_str().unwrap(),
                "--shard",
                &format!("{k}/{count}"),
                "--out",
                out.to_str().unwrap(),
            ]));
            out
        })
        .collect()
}

fn merge(shards: &[PathBuf], out: &Path) -> Output {
    let mut args = vec!["merge".to_string()];
    args.extend(shards.iter().map(|s| s.display().to_string()));
    args.extend(["--out".to_string(), out.display().to_string()]);
    ptolife(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

/// Each case's files in a shard's manifest: id → (path, bytes, sha256) of each, the per-mode
/// recordings left out (their chunk ids are time-based).
fn case_files(shards: &[PathBuf]) -> BTreeMap<String, Vec<(String, u64, String)>> {
    let mut cases = BTreeMap::new();
    for shard in shards {
        let manifest: serde_json::Value =
            serde_json::from_slice(&std::fs::read(shard.join("manifest.json")).unwrap()).unwrap();
        for case in manifest["cases"].as_array().unwrap() {
            let files = case["files"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|f| !f["path"].as_str().unwrap().ends_with(".rrd"))
                .map(|f| {
                    (
                        f["path"].as_str().unwrap().to_string(),
                        f["bytes"].as_u64().unwrap(),
                        f["sha256"].as_str().unwrap().to_string(),
                    )
                })
                .collect();
            cases.insert(case["id"].as_str().unwrap().to_string(), files);
        }
    }
    cases
}

#[test]
fn one_and_three_shards_merge_to_the_single_runs_bytes() {
    let (file, single) = pipeline_file("shards-merge", SMALL);
    ok(ptolife(&["run", file.to_str().unwrap()]));
    let dir = file.parent().unwrap();
    let one = run_shards(&file, &dir.join("n1"), 1);
    let three = run_shards(&file, &dir.join("n3"), 3);
    for (shards, name) in [(&one, "merged-1"), (&three, "merged-3")] {
        let merged = dir.join(name);
        ok(merge(shards, &merged));
        assert_same_files(&single, &merged);
        assert_same_recording(&single.join("recording.rrd"), &merged.join("recording.rrd"));
    }
    // A case's files are the same bytes in any shard of any N.
    let (by_one, by_three) = (case_files(&one), case_files(&three));
    assert_eq!(by_one.len(), 12);
    assert_eq!(by_one, by_three);
    // The ids are the plan's.
    let plan: serde_json::Value =
        serde_json::from_slice(&ok(ptolife(&["plan", file.to_str().unwrap(), "--json"])).stdout)
            .unwrap();
    let ids: Vec<&str> = plan["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids.len(), 12);
    assert!(ids.iter().all(|id| by_one.contains_key(*id)));
}

/// Two modes, two variants, one sensitivity parameter at two ends and three uncertainty samples:
/// 14 cases over every kind of plan a study has.
const STUDY: &str = "name: st\noutput: OUT\ndriveline: { preset: shao2022 }\n\
drive_modes: { preset: table5, only: [pto1000-g06, pto540-g06] }\n\
simulation: { duration_s: 1, warmup_s: 0.5 }\n\
fatigue: { scatter: { life_ratio_n10_n90: 3 } }\n\
stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]\nrerun: off\n\
variants:\n  baseline: {}\n  wide:\n    driveline:\n      gears:\n        - {}\n        - { face_width_mm: 32 }\n\
sensitivity:\n  parameters:\n    - { path: \"driveline.positions[pto540].drags[0].torque_nm\", relative: 0.5 }\n\
uncertainty:\n  samples: 3\n  seed: 5\n  parameters:\n\
\x20   - { path: \"driveline.couplings[driving-shaft].stiffness_nm_per_rad\", distribution: log_normal, sigma: 0.2 }\n";

#[test]
fn a_studys_shards_merge_to_its_single_runs_bytes() {
    let (file, single) = pipeline_file("shards-study", STUDY);
    ok(ptolife(&["run", file.to_str().unwrap()]));
    let dir = file.parent().unwrap();
    let shards = run_shards(&file, &dir.join("shards"), 2);
    assert_eq!(case_files(&shards).len(), 14);
    assert!(case_files(&shards).contains_key(
        "sensitivity/driveline-positions-pto540-drags-0-torque_nm-high/pto540-g06/0"
    ));
    let merged = dir.join("merged");
    let stdout = String::from_utf8(ok(merge(&shards, &merged)).stdout).unwrap();
    // The verdicts a run prints.
    assert!(
        stdout.contains("baseline") && stdout.contains("wide"),
        "{stdout}"
    );
    // Every variant's, point's and sample's tables, comparison.csv, sensitivity.csv and
    // uncertainty.csv.
    assert_same_files(&single, &merged);
    assert!(merged.join("comparison.csv").is_file() && merged.join("uncertainty.csv").is_file());
}

#[test]
fn merge_refuses_a_missing_duplicated_foreign_or_corrupt_shard_and_writes_nothing() {
    let (file, _) = pipeline_file("shards-refused", SMALL);
    let dir = file.parent().unwrap().to_path_buf();
    let shards = run_shards(&file, &dir.join("shards"), 3);
    let out = dir.join("merged");
    let refused = |shards: &[PathBuf], expected: &[&str]| {
        let result = merge(shards, &out);
        let stderr = String::from_utf8_lossy(&result.stderr).into_owned();
        assert_eq!(result.status.code(), Some(2), "{stderr}");
        for text in expected {
            assert!(stderr.contains(text), "expected {text:?} in: {stderr}");
        }
        assert!(!out.exists(), "the merge wrote {}", out.display());
        let litter: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().starts_with(".merged"))
            .collect();
        assert!(litter.is_empty(), "{litter:?}");
    };
    // Shard 1 not there: its cases, and the index to resubmit.
    refused(
        &[shards[0].clone(), shards[2].clone()],
        &[
            "cases are in no shard; resubmit array index 1:",
            "(shard 1/3)",
        ],
    );
    // Shard 1 given twice.
    let copy = dir.join("shard-1-copy");
    assert!(Command::new("cp")
        .args(["-r", shards[1].to_str().unwrap(), copy.to_str().unwrap()])
        .status()
        .unwrap()
        .success());
    refused(
        &[
            shards[0].clone(),
            shards[1].clone(),
            copy,
            shards[2].clone(),
        ],
        &["shard 1/3 is given twice"],
    );
    // A shard of another plan (a longer simulation).
    let (other, _) = pipeline_file(
        "shards-refused-other",
        &SMALL.replace("duration_s: 1,", "duration_s: 1.25,"),
    );
    let foreign = run_shards(&other, &dir.join("other"), 3);
    refused(
        &[shards[0].clone(), foreign[1].clone(), shards[2].clone()],
        &["the shards are of different plans", "other/shard-1"],
    );
    // A truncated Parquet file in shard 2.
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(shards[2].join("manifest.json")).unwrap()).unwrap();
    let cycles = manifest["cases"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|c| c["files"].as_array().unwrap())
        .map(|f| f["path"].as_str().unwrap())
        .find(|p| p.starts_with("cycles/"))
        .expect("shard 2 has a realization-0 case")
        .to_string();
    let path = shards[2].join(&cycles);
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    refused(
        &shards,
        &[
            "resubmit array index 2:",
            &format!("{cycles}: {} bytes", bytes.len() / 2),
            "truncated",
        ],
    );
    // The same size but other bytes.
    let mut flipped = bytes.clone();
    flipped[bytes.len() / 2] ^= 0xff;
    std::fs::write(&path, &flipped).unwrap();
    refused(&shards, &["resubmit array index 2:", "the file is corrupt"]);
}

#[test]
fn a_resumed_shard_reruns_only_what_its_manifest_no_longer_vouches_for() {
    let (file, _) = pipeline_file("shards-resume", SMALL);
    let dir = file.parent().unwrap().to_path_buf();
    let shard = run_shards(&file, &dir, 3).swap_remove(1);
    let before = case_files(std::slice::from_ref(&shard));
    let (id, files) = before
        .iter()
        .find(|(_, files)| files.len() > 1)
        .expect("shard 1 has a realization-0 case");
    std::fs::remove_file(shard.join(&files[1].0)).unwrap();
    let resumed = ok(ptolife(&[
        "run",
        file.to_str().unwrap(),
        "--shard",
        "1/3",
        "--out",
        shard.to_str().unwrap(),
        "--resume",
    ]));
    let stdout = String::from_utf8_lossy(&resumed.stdout);
    let n = before.len();
    assert!(
        stdout.contains(&format!("{n} case(s) (1 run, {} kept from before)", n - 1)),
        "{id}: {stdout}"
    );
    // The rerun case's files are its bytes again.
    assert_eq!(case_files(std::slice::from_ref(&shard)), before);
    let refused = |args: &[&str], expected: &str| {
        let result = ptolife(args);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(expected), "{stderr}");
    };
    let (file, shard) = (file.to_str().unwrap(), shard.to_str().unwrap());
    refused(
        &["run", file, "--shard", "0/3", "--out", shard, "--resume"],
        "is shard 1/3, not 0/3",
    );
    refused(&["run", file, "--resume"], "only a shard resumes");
    refused(&["run", file, "--shard", "3/3"], "numbered 0 to 2");
}

#[test]
fn shard_from_env_takes_each_schedulers_index_and_refuses_none() {
    let (file, _) = pipeline_file("shards-env", SMALL);
    let dir = file.parent().unwrap().to_path_buf();
    let expected = case_files(&run_shards(&file, &dir.join("given"), 3)[1..2]);
    let schedulers: [&[(&str, &str)]; 3] = [
        &[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ],
        &[("JOB_COMPLETION_INDEX", "1"), ("PTOLIFE_SHARD_COUNT", "3")],
        &[
            ("AWS_BATCH_JOB_ARRAY_INDEX", "1"),
            ("AWS_BATCH_JOB_ARRAY_SIZE", "3"),
        ],
    ];
    let from_env = |vars: &[(&str, &str)], out: &Path| {
        let mut command = Command::new(env!("CARGO_BIN_EXE_ptolife"));
        command.args([
            "run",
            file.to_str().unwrap(),
            "--shard-from-env",
            "--out",
            out.to_str().unwrap(),
        ]);
        for (name, _, count) in ptolife::pipeline::shard::index::SCHEDULERS {
            command.env_remove(name);
            if let Some(count) = count {
                command.env_remove(count);
            }
        }
        command.env_remove("PTOLIFE_SHARD_COUNT");
        command.envs(vars.iter().copied());
        command.output().unwrap()
    };
    for (i, vars) in schedulers.iter().enumerate() {
        let out = dir.join(format!("env-{i}"));
        ok(from_env(vars, &out));
        assert_eq!(case_files(&[out]), expected, "{vars:?}");
    }
    let none = from_env(&[], &dir.join("env-none"));
    let stderr = String::from_utf8_lossy(&none.stderr);
    assert_eq!(none.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains(
            "none of SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX, AWS_BATCH_JOB_ARRAY_INDEX is set"
        ),
        "{stderr}"
    );
    assert!(!dir.join("env-none").exists());
}

/// The repository's `cluster/` folder.
fn cluster_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cluster")
}

#[test]
fn the_kubernetes_manifests_are_an_indexed_job_and_its_merge() {
    let read = |name: &str| -> serde_yaml::Value {
        serde_yaml::from_str(
            &std::fs::read_to_string(cluster_dir().join("k8s").join(name)).unwrap(),
        )
        .unwrap()
    };
    let (shards, merge) = (read("indexed-job.yaml"), read("merge-job.yaml"));
    for job in [&shards, &merge] {
        assert_eq!(job["apiVersion"].as_str(), Some("batch/v1"));
        assert_eq!(job["kind"].as_str(), Some("Job"));
        assert_eq!(
            job["spec"]["template"]["spec"]["restartPolicy"].as_str(),
            Some("Never")
        );
    }
    let spec = &shards["spec"];
    assert_eq!(spec["completionMode"].as_str(), Some("Indexed"));
    let completions = spec["completions"].as_u64().unwrap();
    assert!((1..=completions).contains(&spec["parallelism"].as_u64().unwrap()));
    let container = &spec["template"]["spec"]["containers"][0];
    // The pods are told the shard count: Kubernetes sets only the index.
    let count = container["env"]
        .as_sequence()
        .unwrap()
        .iter()
        .find(|e| e["name"].as_str() == Some("PTOLIFE_SHARD_COUNT"))
        .and_then(|e| e["value"].as_str())
        .unwrap();
    assert_eq!(count.parse::<u64>().unwrap(), completions);
    let shard_command = container["args"][0].as_str().unwrap();
    for text in [
        "--shard-from-env",
        "--resume",
        "/work/shards/shard-${JOB_COMPLETION_INDEX}",
    ] {
        assert!(shard_command.contains(text), "{shard_command}");
    }
    let merge_container = &merge["spec"]["template"]["spec"]["containers"][0];
    assert!(merge_container["args"][0]
        .as_str()
        .unwrap()
        .contains("ptolife merge /work/shards/shard-* --out /work/merged"));
    // Both mount the same claim at the same place.
    for (job, container) in [(&shards, container), (&merge, merge_container)] {
        let volumes = &job["spec"]["template"]["spec"]["volumes"][0];
        assert_eq!(
            volumes["persistentVolumeClaim"]["claimName"].as_str(),
            Some("ptolife-work")
        );
        assert_eq!(
            container["volumeMounts"][0]["mountPath"].as_str(),
            Some("/work")
        );
    }
    // Against Kubernetes' own schemas, from PyPI's kubernetes-validate, for the oldest release
    // with `backoffLimitPerIndex` (1.29) and the newest it has. `.ci/run` installs it.
    let validator = Command::new("python3")
        .args(["-m", "kubernetes_validate", "--version"])
        .output();
    if !validator.is_ok_and(|v| v.status.success()) {
        assert!(
            std::env::var("PTOLIFE_REQUIRE_K8S_SCHEMA").as_deref() != Ok("1"),
            "kubernetes-validate is not installed (pip install kubernetes-validate)"
        );
        eprintln!("kubernetes-validate is not installed: the schema check is skipped");
        return;
    }
    for version in ["1.29.0", "1.37.0"] {
        let result = Command::new("python3")
            .args(["-m", "kubernetes_validate", "--strict", "-k", version])
            .args(["indexed-job.yaml", "merge-job.yaml"])
            .current_dir(cluster_dir().join("k8s"))
            .output()
            .unwrap();
        assert!(
            result.status.success(),
            "{version}: {}{}",
            String::from_utf8_lossy(&result.stdout),
            String::from_utf8_lossy(&result.stderr)
        );
    }
}

/// A Slurm cluster of one node on localhost, its daemons children of the test: munged as the
/// munge user, `slurmctld -D -i` on a fresh state folder, `slurmd -D`. Stopped (and reaped) on
/// drop.
struct SingleNodeSlurm {
    conf: PathBuf,
    daemons: Vec<(&'static str, Child)>,
}

impl SingleNodeSlurm {
    fn start(dir: &Path) -> Result<Self, String> {
        let memory_mb = std::fs::read_to_string("/proc/meminfo")
            .ok()
            .and_then(|m| {
                m.lines()
                    .find(|l| l.starts_with("MemTotal:"))
                    .and_then(|l| l.split_whitespace().nth(1)?.parse::<u64>().ok())
            })
            .ok_or("no MemTotal in /proc/meminfo")?
            / 1024;
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        let d = dir.display();
        for sub in ["state", "spool"] {
            std::fs::create_dir_all(dir.join(sub)).map_err(|e| e.to_string())?;
        }
        let conf = dir.join("slurm.conf");
        // RealMemory above the machine's drains the node; proctrack/cgroup cannot run here.
        std::fs::write(
            &conf,
            format!(
                "ClusterName=ci\nSlurmctldHost=localhost\nSlurmUser=root\nSlurmdUser=root\n\
                 AuthType=auth/munge\nStateSaveLocation={d}/state\nSlurmdSpoolDir={d}/spool\n\
                 SlurmctldPidFile={d}/slurmctld.pid\nSlurmdPidFile={d}/slurmd.pid\n\
                 ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n\
                 JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n\
                 SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n\
                 SchedulerParameters=sched_interval=1,batch_sched_delay=0\nReturnToService=2\n\
                 MpiDefault=none\n\
                 NodeName=localhost CPUs={cpus} RealMemory={} State=UNKNOWN\n\
                 PartitionName=ci Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n",
                memory_mb.saturating_sub(512)
            ),
        )
        .map_err(|e| e.to_string())?;
        let mut cluster = Self {
            conf,
            daemons: Vec::new(),
        };
        std::fs::create_dir_all("/run/munge").map_err(|e| format!("/run/munge: {e}"))?;
        cluster.check(Command::new("chown").args(["munge:munge", "/run/munge"]))?;
        cluster.spawn(
            "munged",
            Command::new("setpriv").args([
                "--reuid=munge",
                "--regid=munge",
                "--init-groups",
                "/usr/sbin/munged",
                "-F",
            ]),
            dir,
        )?;
        cluster.wait_for("munge", || {
            let credential = Command::new("munge").arg("-n").output().ok()?;
            let mut unmunge = Command::new("unmunge")
                .stdin(Stdio::piped())
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .ok()?;
            std::io::Write::write_all(unmunge.stdin.as_mut()?, &credential.stdout).ok()?;
            unmunge.wait().ok()?.success().then_some(())
        })?;
        let conf_path = cluster.conf.clone();
        let conf = conf_path.display().to_string();
        cluster.spawn(
            "slurmctld",
            Command::new("/usr/sbin/slurmctld").args(["-D", "-i", "-f", &conf]),
            dir,
        )?;
        cluster.wait_for("slurmctld", || {
            let out = client(&conf_path, "scontrol").arg("ping").output().ok()?;
            String::from_utf8_lossy(&out.stdout)
                .contains("UP")
                .then_some(())
        })?;
        cluster.spawn(
            "slurmd",
            Command::new("/usr/sbin/slurmd").args(["-D", "-N", "localhost", "-f", &conf]),
            dir,
        )?;
        cluster.wait_for("slurmd", || {
            let out = client(&conf_path, "sinfo")
                .args(["-h", "-o", "%T"])
                .output()
                .ok()?;
            (String::from_utf8_lossy(&out.stdout).trim() == "idle").then_some(())
        })?;
        Ok(cluster)
    }

    /// A Slurm client command of this cluster.
    fn command(&self, program: &str) -> Command {
        client(&self.conf, program)
    }

    fn check(&self, command: &mut Command) -> Result<(), String> {
        let out = command.output().map_err(|e| format!("{command:?}: {e}"))?;
        out.status
            .success()
            .then_some(())
            .ok_or_else(|| format!("{command:?}: {}", String::from_utf8_lossy(&out.stderr)))
    }

    fn spawn(
        &mut self,
        name: &'static str,
        command: &mut Command,
        dir: &Path,
    ) -> Result<(), String> {
        let log =
            std::fs::File::create(dir.join(format!("{name}.log"))).map_err(|e| e.to_string())?;
        let child = command
            .env("SLURM_CONF", &self.conf)
            .stdout(log.try_clone().map_err(|e| e.to_string())?)
            .stderr(log)
            .spawn()
            .map_err(|e| format!("{name}: {e}"))?;
        self.daemons.push((name, child));
        Ok(())
    }

    /// Poll `ready` for up to 20 s; a daemon that has exited meanwhile is named.
    fn wait_for(&mut self, what: &str, ready: impl Fn() -> Option<()>) -> Result<(), String> {
        let started = Instant::now();
        while started.elapsed() < Duration::from_secs(20) {
            if ready().is_some() {
                return Ok(());
            }
            for (name, child) in &mut self.daemons {
                if let Ok(Some(status)) = child.try_wait() {
                    return Err(format!("{name} exited ({status}) before {what} was ready"));
                }
            }
            std::thread::sleep(Duration::from_millis(200));
        }
        Err(format!("{what} not ready after 20 s"))
    }
}

/// `program` with `SLURM_CONF` set to `conf`.
fn client(conf: &Path, program: &str) -> Command {
    let mut command = Command::new(program);
    command.env("SLURM_CONF", conf);
    command
}

impl Drop for SingleNodeSlurm {
    fn drop(&mut self) {
        // By process id, the node first; SIGTERM, then SIGKILL for one that does not stop.
        for (_, child) in self.daemons.iter_mut().rev() {
            let _ = Command::new("kill").arg(child.id().to_string()).status();
            let started = Instant::now();
            while matches!(child.try_wait(), Ok(None))
                && started.elapsed() < Duration::from_secs(10)
            {
                std::thread::sleep(Duration::from_millis(100));
            }
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

#[test]
fn a_slurm_array_and_its_dependent_merge_give_the_local_runs_bytes() {
    let required = std::env::var("PTOLIFE_REQUIRE_SLURM").as_deref() == Ok("1");
    let installed = [
        "/usr/sbin/slurmctld",
        "/usr/sbin/slurmd",
        "/usr/sbin/munged",
    ]
    .iter()
    .all(|p| Path::new(p).exists());
    if !installed {
        assert!(
            !required,
            "Slurm is not installed (apt-get install slurm-wlm munge)"
        );
        eprintln!("Slurm is not installed: the single-node test is skipped");
        return;
    }
    let (file, local) = pipeline_file("shards-slurm", SMALL);
    let dir = file.parent().unwrap().to_path_buf();
    let cluster = match SingleNodeSlurm::start(&scratch("slurm-state")) {
        Ok(cluster) => cluster,
        Err(e) => {
            assert!(!required, "the single-node Slurm did not start: {e}");
            eprintln!("the single-node Slurm did not start ({e}): the test is skipped");
            return;
        }
    };
    let work = dir.join("work");
    // Submit with `submit`'s `extra` options and wait for its two jobs to leave the queue; the
    // array job's id. `sbatch --wait` returns 0 even for a merge cancelled by a failed
    // dependency: judge by the outputs instead.
    let submit_and_wait = |extra: &[&str]| -> String {
        let submitted = cluster
            .command(cluster_dir().join("slurm/submit").to_str().unwrap())
            .args([file.to_str().unwrap(), work.to_str().unwrap()])
            .args(["--shards", "3", "--throttle", "2", "--cpus", "1"])
            .args(extra)
            .env("PTOLIFE", env!("CARGO_BIN_EXE_ptolife"))
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&submitted.stdout).into_owned();
        assert!(
            submitted.status.success(),
            "{stdout}{}",
            String::from_utf8_lossy(&submitted.stderr)
        );
        let ids: BTreeMap<&str, &str> = stdout
            .lines()
            .last()
            .unwrap()
            .split_whitespace()
            .filter_map(|pair| pair.split_once('='))
            .collect();
        let jobs = format!("{},{}", ids["array"], ids["merge"]);
        let started = Instant::now();
        loop {
            let queue = cluster
                .command("squeue")
                .args(["-h", "-j", &jobs])
                .output()
                .unwrap();
            if String::from_utf8_lossy(&queue.stdout).trim().is_empty() {
                return ids["array"].to_string();
            }
            assert!(
                started.elapsed() < Duration::from_secs(300),
                "jobs {jobs} still queued after 300 s"
            );
            std::thread::sleep(Duration::from_millis(500));
        }
    };
    let logs = || {
        std::fs::read_dir(work.join("logs"))
            .map(|d| {
                d.filter_map(|e| e.ok())
                    .map(|e| {
                        format!(
                            "{}:\n{}",
                            e.path().display(),
                            std::fs::read_to_string(e.path()).unwrap_or_default()
                        )
                    })
                    .collect::<Vec<_>>()
                    .join("\n")
            })
            .unwrap_or_default()
    };
    submit_and_wait(&[]);
    for k in 0..3 {
        let manifest = work.join(format!("shards/shard-{k}/manifest.json"));
        assert!(manifest.exists(), "no {}\n{}", manifest.display(), logs());
    }
    let merged = work.join("merged");
    assert!(merged.join("summary.csv").exists(), "no merge\n{}", logs());
    // A corrupt file in shard 1: resubmitting index 1 alone reruns that one case.
    let shard = work.join("shards/shard-1");
    let (_, files) = case_files(std::slice::from_ref(&shard))
        .into_iter()
        .find(|(_, files)| files.len() > 1)
        .expect("shard 1 has a realization-0 case");
    std::fs::write(shard.join(&files[1].0), b"corrupt").unwrap();
    std::fs::remove_dir_all(&merged).unwrap();
    let again = submit_and_wait(&["--indices", "1"]);
    let log = std::fs::read_to_string(work.join(format!("logs/shard-{again}_1.out")))
        .unwrap_or_else(|e| panic!("{e}\n{}", logs()));
    assert!(log.contains("(1 run, 3 kept from before)"), "{log}");
    assert!(
        merged.join("summary.csv").exists(),
        "no second merge\n{}",
        logs()
    );
    drop(cluster);
    ok(ptolife(&["run", file.to_str().unwrap()]));
    assert_same_files(&local, &merged);
    assert_same_recording(&local.join("recording.rrd"), &merged.join("recording.rrd"));
}

#[test]
fn a_shard_stopped_by_sigterm_keeps_its_finished_cases_for_resume() {
    // The default sweep as one shard on one thread (about 0.45 s a case), stopped by the
    // SIGTERM a scheduler sends at a time limit once three cases have written their cycles.
    let dir = scratch("shard-sigterm");
    let pipeline =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("pipeline/examples/paper-table5.yaml");
    let shard = dir.join("shard-0");
    let child = Command::new(env!("CARGO_BIN_EXE_ptolife"))
        .args([
            "run",
            pipeline.to_str().unwrap(),
            "--shard",
            "0/1",
            "--threads",
            "1",
        ])
        .args(["--out", shard.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let cycles = dir
        .join(format!(".shard-0.partial-{}", child.id()))
        .join("cycles");
    let started = Instant::now();
    while std::fs::read_dir(&cycles).map_or(0, |d| d.count()) < 3 {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no cases finished"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap()
        .success());
    let stopped = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&stopped.stderr);
    assert_eq!(stopped.status.code(), Some(143), "{stderr}");
    let kept = case_files(std::slice::from_ref(&shard));
    assert!((3..24).contains(&kept.len()), "{}: {stderr}", kept.len());
    assert!(
        stderr.contains(&format!(
            "keeps the {} of its 24 case(s) that finished",
            kept.len()
        )),
        "{stderr}"
    );
    // Only the finished cases' files are there: nothing half-written of the stopped one.
    let written = std::fs::read_dir(shard.join("cycles")).unwrap().count();
    assert_eq!(written, kept.len());
    // The resubmitted task runs the others, and the merge is the single run's.
    let resumed = ok(ptolife(&[
        "run",
        pipeline.to_str().unwrap(),
        "--shard",
        "0/1",
        "--out",
        shard.to_str().unwrap(),
        "--resume",
    ]));
    let stdout = String::from_utf8_lossy(&resumed.stdout);
    assert!(
        stdout.contains(&format!(
            "({} run, {} kept from before)",
            24 - kept.len(),
            kept.len()
        )),
        "{stdout}"
    );
    let merged = dir.join("merged");
    ok(merge(std::slice::from_ref(&shard), &merged));
    let single = crate::cli::default_sweep();
    for table in ["summary.csv", "damage.csv", "duty_cycle.csv", "rating.csv"] {
        assert!(
            std::fs::read(merged.join(table)).unwrap()
                == std::fs::read(single.join(table)).unwrap(),
            "{table}"
        );
    }
}
