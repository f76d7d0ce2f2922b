//! What a run may replace and where it may write: every output carries a `.ptolife-output`
//! marker listing what ptolife wrote; a folder of the user's (or a ptolife output with the
//! user's files added) is refused before anything is written, `--force` replaces it; a `name`
//! or `output` that climbs out of the working folder is refused at its line; a run that cannot
//! fit on its file system is refused before its first case. Run, study, shard, merge and
//! calibrate alike.

use crate::cli::{pipeline_file, ptolife, scratch, SHORT};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Output;

/// Every file and folder under `dir` by its `/`-separated path, with a file's bytes (a folder's
/// are empty).
pub(crate) fn folder_contents(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path
                .strip_prefix(root)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            if path.is_dir() {
                walk(root, &path, out);
                out.insert(name, Vec::new());
            } else {
                out.insert(name, std::fs::read(&path).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// The `.ptolife-output` marker of `dir`.
pub(crate) fn marker(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join(".ptolife-output"))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    serde_json::from_str(&text).unwrap()
}

/// `dir`'s marker is of `kind`, lists exactly what `dir` holds and names the sha256 of its plan.
fn assert_marked(dir: &Path, kind: &str) {
    let marker = marker(dir);
    assert_eq!(marker["kind"], kind, "{}", dir.display());
    assert_eq!(marker["version"], env!("CARGO_PKG_VERSION"));
    let mut held: Vec<String> = folder_contents(dir).into_keys().collect();
    held.retain(|e| e != ".ptolife-output");
    let listed: Vec<String> = marker["entries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e.as_str().unwrap().to_string())
        .collect();
    assert_eq!(listed, held, "{}", dir.display());
    let plan = std::fs::read_to_string(dir.join(marker["plan_file"].as_str().unwrap())).unwrap();
    assert_eq!(
        marker["plan_sha256"],
        ptolife::pipeline::shard::plan_hash(&plan)
    );
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn exit(output: &Output) -> Option<i32> {
    output.status.code()
}

/// What `dir` holds at its top level, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A folder of the user's: a file and a folder with a file in it.
fn users_folder(dir: &Path) -> PathBuf {
    let mine = dir.join("mydocs");
    std::fs::create_dir_all(mine.join("figures")).unwrap();
    std::fs::write(mine.join("thesis.tex"), "\\chapter{Gears}").unwrap();
    std::fs::write(mine.join("figures/a.svg"), "<svg/>").unwrap();
    mine
}

#[test]
fn a_users_folder_is_refused_and_survives_and_force_replaces_it() {
    let (file, _) = pipeline_file("owner-users", SHORT);
    let dir = file.parent().unwrap().to_path_buf();
    let mine = users_folder(&dir);
    let before = folder_contents(&mine);
    let args = [
        "run",
        file.to_str().unwrap(),
        "--out",
        mine.to_str().unwrap(),
    ];
    let refused = ptolife(&args);
    assert_eq!(exit(&refused), Some(2), "{}", stderr(&refused));
    let message = stderr(&refused);
    assert!(
        message.contains(&format!(
            "{} holds 2 entries and no .ptolife-output",
            mine.display()
        )),
        "{message}"
    );
    assert!(message.contains("--force"), "{message}");
    // Nothing was written: the folder as it was, nothing beside it (no lock, no staging).
    assert!(folder_contents(&mine) == before);
    assert_eq!(names(&dir), ["mydocs", "owner-users.yaml"]);
    // An empty folder is fine to use.
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let used = ptolife(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        empty.to_str().unwrap(),
    ]);
    assert_eq!(exit(&used), Some(0), "{}", stderr(&used));
    assert_marked(&empty, "run");
    // `--force` replaces it anyway, and the run's output is marked.
    let forced = ptolife(&[&args[..], &["--force"]].concat());
    assert_eq!(exit(&forced), Some(0), "{}", stderr(&forced));
    assert!(!mine.join("thesis.tex").exists());
    assert_marked(&mine, "run");
    assert_eq!(names(&dir), ["empty", "mydocs", "owner-users.yaml"]);
}

#[test]
fn a_previous_output_is_replaced_but_not_with_a_users_file_added_to_it() {
    let (file, out) = pipeline_file("owner-previous", SHORT);
    let run = || ptolife(&["run", file.to_str().unwrap()]);
    let first = run();
    assert_eq!(exit(&first), Some(0), "{}", stderr(&first));
    assert_marked(&out, "run");
    let marked = marker(&out);
    // Replaced as before, by the same files.
    let again = run();
    assert_eq!(exit(&again), Some(0), "{}", stderr(&again));
    assert_eq!(marker(&out), marked);
    // A file of the user's put into it makes it theirs in part: refused, naming it.
    std::fs::write(out.join("notes.txt"), "bench on Tuesday").unwrap();
    std::fs::create_dir_all(out.join("spectra/mine")).unwrap();
    std::fs::write(out.join("spectra/mine/x.csv"), "1,2").unwrap();
    let before = folder_contents(&out);
    let refused = run();
    assert_eq!(exit(&refused), Some(2), "{}", stderr(&refused));
    let message = stderr(&refused);
    assert!(
        message.contains("is a ptolife output, but 2 of the 12 entries in it are not ptolife's"),
        "{message}"
    );
    assert!(message.contains("(notes.txt, spectra/mine)"), "{message}");
    assert!(folder_contents(&out) == before);
    let forced = ptolife(&["run", file.to_str().unwrap(), "--force"]);
    assert_eq!(exit(&forced), Some(0), "{}", stderr(&forced));
    assert!(!out.join("notes.txt").exists());
    assert_eq!(marker(&out), marked);
}

#[test]
fn a_name_or_output_that_climbs_out_is_refused_at_its_line_and_writes_nothing() {
    let dir = scratch("owner-climb");
    let work = dir.join("work/here");
    std::fs::create_dir_all(&work).unwrap();
    // What such a file would replace: a folder two levels up from the default `out/<name>`.
    let victim = dir.join("work/victim");
    std::fs::create_dir_all(&victim).unwrap();
    std::fs::write(victim.join("keep.txt"), "mine").unwrap();
    for (field, text) in [
        ("name", "name: \"../../victim\"\n"),
        ("output", "name: fine\noutput: ../victim\n"),
    ] {
        let file = work.join("received.yaml");
        std::fs::write(
            &file,
            format!("{text}{}", SHORT.replace("name: short\noutput: OUT\n", "")),
        )
        .unwrap();
        let refused = std::process::Command::new(env!("CARGO_BIN_EXE_ptolife"))
            .args(["run", "received.yaml"])
            .current_dir(&work)
            .output()
            .unwrap();
        assert_eq!(exit(&refused), Some(2), "{}", stderr(&refused));
        let line = if field == "name" { 1 } else { 2 };
        assert!(
            stderr(&refused).contains(&format!("received.yaml:{line}:1: {field}:")),
            "{}",
            stderr(&refused)
        );
        assert_eq!(names(&work), ["received.yaml"], "nothing written");
        assert_eq!(names(&victim), ["keep.txt"]);
    }
}

/// A file system of `bytes` for the test's outputs: a tmpfs mounted at `at` where the test may
/// mount one (unmounted when dropped), else the same folder with the free space told to ptolife
/// by its test variable.
struct SmallFileSystem {
    at: PathBuf,
    mounted: bool,
    bytes: u64,
}

impl SmallFileSystem {
    fn new(at: &Path, bytes: u64) -> Self {
        std::fs::create_dir_all(at).unwrap();
        let mounted = std::process::Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={bytes}"), "tmpfs"])
            .arg(at)
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        eprintln!(
            "free space: {}",
            if mounted {
                "a tmpfs"
            } else {
                "PTOLIFE_TEST_FREE_BYTES (no tmpfs can be mounted here)"
            }
        );
        SmallFileSystem {
            at: at.to_path_buf(),
            mounted,
            bytes,
        }
    }

    fn ptolife(&self, args: &[&str]) -> Output {
        let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_ptolife"));
        command.args(args);
        if !self.mounted {
            // What a tmpfs of this size has free once `used` is on it.
            let used: u64 = folder_contents(&self.at)
                .values()
                .map(|b| b.len() as u64)
                .sum();
            command.env("PTOLIFE_TEST_FREE_BYTES", (self.bytes - used).to_string());
        }
        command.output().unwrap()
    }
}

impl Drop for SmallFileSystem {
    fn drop(&mut self) {
        if self.mounted {
            let _ = std::process::Command::new("umount").arg(&self.at).status();
        }
    }
}

#[test]
fn a_run_that_cannot_fit_is_refused_before_its_first_case_and_the_previous_output_kept() {
    let (file, _) = pipeline_file("owner-space", SHORT);
    let dir = file.parent().unwrap().to_path_buf();
    let small = SmallFileSystem::new(&dir.join("small"), 20_000_000);
    let out = small.at.join("out");
    // A short run fits (its estimate, well under a megabyte, is printed before it starts).
    let fits = small.ptolife(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(exit(&fits), Some(0), "{}", stderr(&fits));
    assert!(stderr(&fits).contains("writing about"), "{}", stderr(&fits));
    let before = folder_contents(&out);
    // The default sweep's do not: refused with both numbers, before any case runs.
    let refused = small.ptolife(&["run", "--out", out.to_str().unwrap()]);
    assert_eq!(exit(&refused), Some(2), "{}", stderr(&refused));
    let message = stderr(&refused);
    let needed = format!("{:.1} MB", default_sweep_estimate() as f64 * 1e-6);
    assert!(
        message.contains(&format!(
            "the run will write about {needed}, but its file system"
        )),
        "{message}"
    );
    let free: f64 = message
        .split("has ")
        .nth(1)
        .and_then(|rest| rest.split(" MB free").next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{message}"));
    // The 20 MB less what the short run put there.
    assert!((15.0..=20.0).contains(&free), "{message}");
    assert!(
        folder_contents(&out) == before,
        "the previous output is kept"
    );
    assert_eq!(names(&small.at), ["out"], "nothing staged");
}

/// The default sweep's estimate of what it writes.
fn default_sweep_estimate() -> u64 {
    let text = ptolife::pipeline::presets::pipeline_text("paper-table5").unwrap();
    ptolife::pipeline::Plan::from_yaml("preset", text)
        .unwrap()
        .estimated_bytes()
}

#[test]
fn the_estimate_holds_what_the_default_sweep_writes_and_errs_high_by_at_most_a_fifth() {
    let written: u64 = folder_contents(crate::cli::default_sweep())
        .values()
        .map(|b| b.len() as u64)
        .sum();
    let estimate = default_sweep_estimate();
    // The estimate takes each rate at the top of what was measured, so it must not fall short.
    // Its cycles, the part that depends on the dynamics, are 30 % high here and most of the
    // rest is counted exactly, so the whole is about 9 % high: a fifth leaves room for a change
    // of the dynamics, and a larger error means the rates need measuring again.
    assert!(
        (1.0..=1.2).contains(&(estimate as f64 / written as f64)),
        "estimated {estimate} bytes, written {written}"
    );
}

#[test]
fn a_study_a_shard_a_merge_and_a_calibration_are_marked_and_refuse_a_users_folder() {
    // Every stage (a study compares lives), two designs.
    let study = format!(
        "{}variants:\n  baseline: {{}}\n  heavier:\n    driveline: {{ gears: [{{}}, {{ lumped_mass_kg: 5.0 }}] }}\n",
        SHORT.replace("stages: [simulate, mesh_force]\n", "")
    );
    let (file, out) = pipeline_file("owner-kinds", &study);
    let dir = file.parent().unwrap().to_path_buf();
    let ran = ptolife(&["run", file.to_str().unwrap()]);
    assert_eq!(exit(&ran), Some(0), "{}", stderr(&ran));
    assert_marked(&out, "study");
    assert_marked(&out.join("baseline"), "run");
    assert_marked(&out.join("heavier"), "run");
    let mine = users_folder(&dir);
    let before = folder_contents(&mine);
    let refuses = |args: &[&str]| {
        let refused = ptolife(args);
        assert_eq!(exit(&refused), Some(2), "{args:?}: {}", stderr(&refused));
        assert!(
            stderr(&refused).contains("holds 2 entries and no .ptolife-output"),
            "{args:?}: {}",
            stderr(&refused)
        );
        assert!(folder_contents(&mine) == before, "{args:?}");
    };
    let mine_arg = mine.to_str().unwrap();
    refuses(&["run", file.to_str().unwrap(), "--out", mine_arg]);
    // A shard and the merge of the shards.
    let shards: Vec<PathBuf> = (0..2)
        .map(|k| {
            let shard = dir.join(format!("shard-{k}"));
            let ran = ptolife(&[
                "run",
                file.to_str().unwrap(),
                "--shard",
                &format!("{k}/2"),
                "--out",
                shard.to_str().unwrap(),
            ]);
            assert_eq!(exit(&ran), Some(0), "{}", stderr(&ran));
            assert_marked(&shard, "shard");
            shard
        })
        .collect();
    refuses(&[
        "run",
        file.to_str().unwrap(),
        "--shard",
        "0/2",
        "--out",
        mine_arg,
    ]);
    let shard_args: Vec<&str> = shards.iter().map(|s| s.to_str().unwrap()).collect();
    refuses(&[&["merge"], &shard_args[..], &["--out", mine_arg]].concat());
    // A shard folder is a ptolife output, but not a merge's to replace.
    let onto_shard = ptolife(&[&["merge"], &shard_args[..], &["--out", shard_args[0]]].concat());
    assert_eq!(exit(&onto_shard), Some(2), "{}", stderr(&onto_shard));
    assert!(
        stderr(&onto_shard).contains("is a ptolife shard folder; this writes a study folder"),
        "{}",
        stderr(&onto_shard)
    );
    assert_marked(&shards[0], "shard");
    let merged = dir.join("merged");
    let ran = ptolife(
        &[
            &["merge"],
            &shard_args[..],
            &["--out", merged.to_str().unwrap()],
        ]
        .concat(),
    );
    assert_eq!(exit(&ran), Some(0), "{}", stderr(&ran));
    // The merge's marker is the single run's: the same files, the same plan.
    assert_eq!(marker(&merged), marker(&out));
    // The calibration is refused before its first run.
    let (calibration, _) = pipeline_file(
        "owner-calibration",
        &format!(
            "{SHORT}rerun: off\ncalibration:\n  unknowns:\n    - {{ path: driveline.mesh_damping_ratio, low: 0.03, high: 0.15 }}\n"
        ),
    );
    let targets = dir.join("targets.csv");
    std::fs::write(
        &targets,
        "mode_id,statistic,value\npto1000-g06,mesh_force_std_n_2-4,500\n",
    )
    .unwrap();
    refuses(&[
        "calibrate",
        calibration.to_str().unwrap(),
        "--targets",
        targets.to_str().unwrap(),
        "--out",
        mine_arg,
    ]);
    // Nothing is left beside any of these outputs: no lock files, no staging folders.
    assert_eq!(
        names(&dir),
        [
            "merged",
            "mydocs",
            "out",
            "owner-kinds.yaml",
            "shard-0",
            "shard-1",
            "targets.csv"
        ]
    );
}

#[test]
fn a_recording_saved_outside_the_output_replaces_only_a_recording() {
    let (file, _) = pipeline_file("owner-recording", SHORT);
    let dir = file.parent().unwrap().to_path_buf();
    let thesis = dir.join("thesis.pdf");
    std::fs::write(&thesis, "%PDF-1.7").unwrap();
    let text = std::fs::read_to_string(&file).unwrap();
    std::fs::write(
        &file,
        format!("{text}rerun: {{ save: {} }}\n", thesis.display()),
    )
    .unwrap();
    let refused = ptolife(&["run", file.to_str().unwrap()]);
    assert_eq!(exit(&refused), Some(2), "{}", stderr(&refused));
    assert!(
        stderr(&refused).contains("exists and is not a Rerun recording"),
        "{}",
        stderr(&refused)
    );
    assert_eq!(std::fs::read(&thesis).unwrap(), b"%PDF-1.7");
    assert_eq!(names(&dir), ["owner-recording.yaml", "thesis.pdf"]);
    // A recording there is saved again.
    let rrd = dir.join("old.rrd");
    std::fs::write(
        &file,
        format!("{text}rerun: {{ save: {} }}\n", rrd.display()),
    )
    .unwrap();
    for _ in 0..2 {
        let saved = ptolife(&["run", file.to_str().unwrap()]);
        assert_eq!(exit(&saved), Some(0), "{}", stderr(&saved));
    }
    assert_eq!(&std::fs::read(&rrd).unwrap()[..4], b"RRF2");
}
