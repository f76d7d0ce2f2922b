//! Robustness: the pipeline parser and the record readers under random mutations
//! (refused or read, never a panic), the rainflow counter's invariants on random signals, and a
//! run stopped by SIGINT or SIGTERM or raced by a second run into the same folder.

use crate::cli::{pipeline_file, ptolife, scratch};
use polars::prelude::*;
use proptest::prelude::*;
use ptolife::pipeline::Pipeline;
use ptolife::stages::fatigue::rainflow::{RainflowCounter, RainflowCycle};
use ptolife::stages::fatigue::vocabulary::{RainflowMethod, ResiduePolicy};
use serde_yaml::Value;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// `cases` cases from a fixed seed: the suite tests the same cases on every run (the ignored
/// long run draws new ones).
fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(18),
        ..ProptestConfig::default()
    }
}

/// The example pipelines, by name and text; the studies are slow to resolve (hundreds of
/// plans), so they get fewer cases.
fn examples() -> Vec<(String, String, bool)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("pipeline/examples");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            // A study resolves a plan per variant, point and sample.
            let study = text.contains("\nsensitivity:") || text.contains("\nuncertainty:");
            // Paths in the examples are relative to their folder: make them absolute.
            let text = text.replace("file: ", &format!("file: {}/", dir.display()));
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                text,
                study,
            )
        })
        .collect()
}

/// One change to a pipeline's YAML tree, at the node `at` picks (modulo the node count).
#[derive(Debug, Clone)]
enum Mutation {
    /// Remove the key or item.
    Delete(usize),
    /// Put another kind of value in its place.
    Retype(usize, Value),
    /// Nest the value `depth` mappings deep.
    Nest(usize, u8),
    /// Add a key of a random name.
    AddKey(usize, String),
}

fn extreme_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::from(f64::NAN)),
        Just(Value::from(f64::INFINITY)),
        Just(Value::from(-f64::INFINITY)),
        Just(Value::from(1e308)),
        Just(Value::from(-1e308)),
        Just(Value::from(5e-324)),
        Just(Value::from(0)),
        Just(Value::from(-1)),
        Just(Value::from(u64::MAX)),
        Just(Value::from(i64::MIN)),
        Just(Value::Null),
        Just(Value::from(true)),
        Just(Value::Sequence(vec![])),
        Just(Value::Mapping(Default::default())),
        "[a-z_]{0,12}".prop_map(Value::from),
        (1usize..200_000).prop_map(|n| Value::from("x".repeat(n))),
        any::<f64>().prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::Delete),
        (any::<usize>(), extreme_value()).prop_map(|(at, v)| Mutation::Retype(at, v)),
        (any::<usize>(), 1u8..200).prop_map(|(at, d)| Mutation::Nest(at, d)),
        (any::<usize>(), "[a-z_]{1,16}").prop_map(|(at, k)| Mutation::AddKey(at, k)),
    ]
}

/// Every node of `value` as a path of keys and indices.
fn node_paths(value: &Value, path: &mut Vec<Value>, out: &mut Vec<Vec<Value>>) {
    out.push(path.clone());
    match value {
        Value::Mapping(m) => {
            for (k, v) in m {
                path.push(k.clone());
                node_paths(v, path, out);
                path.pop();
            }
        }
        Value::Sequence(s) => {
            for (i, v) in s.iter().enumerate() {
                path.push(Value::from(i));
                node_paths(v, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn apply(doc: &mut Value, m: &Mutation) {
    let mut paths = Vec::new();
    node_paths(doc, &mut Vec::new(), &mut paths);
    let at = match m {
        Mutation::Delete(i)
        | Mutation::Retype(i, _)
        | Mutation::Nest(i, _)
        | Mutation::AddKey(i, _) => *i,
    };
    let path = &paths[at % paths.len()];
    let Some((last, parent_path)) = path.split_last() else {
        // The root: retype or nest the whole file.
        match m {
            Mutation::Retype(_, v) => *doc = v.clone(),
            Mutation::Nest(_, d) => *doc = nest(doc.clone(), *d),
            _ => {}
        }
        return;
    };
    let mut parent = &mut *doc;
    for key in parent_path {
        parent = match parent {
            Value::Mapping(map) => map.get_mut(key).unwrap(),
            Value::Sequence(seq) => &mut seq[key.as_u64().unwrap() as usize],
            _ => unreachable!(),
        };
    }
    match (parent, m) {
        (Value::Mapping(map), Mutation::Delete(_)) => {
            map.remove(last);
        }
        (Value::Sequence(seq), Mutation::Delete(_)) => {
            seq.remove(last.as_u64().unwrap() as usize);
        }
        (parent, Mutation::AddKey(_, key)) => {
            if let Value::Mapping(map) = parent {
                map.insert(Value::from(key.as_str()), Value::from(1));
            }
        }
        (parent, m) => {
            let node = match parent {
                Value::Mapping(map) => map.get_mut(last).unwrap(),
                Value::Sequence(seq) => &mut seq[last.as_u64().unwrap() as usize],
                _ => unreachable!(),
            };
            match m {
                Mutation::Retype(_, v) => *node = v.clone(),
                Mutation::Nest(_, d) => *node = nest(node.clone(), *d),
                _ => unreachable!(),
            }
        }
    }
}

fn nest(value: Value, depth: u8) -> Value {
    (0..depth).fold(value, |v, _| {
        let mut m = serde_yaml::Mapping::new();
        m.insert(Value::from("a"), v);
        Value::Mapping(m)
    })
}

/// `text` resolved in this process: `Ok` or `Err`, and no panic (a panic fails the property).
fn resolves_or_refuses(text: &str) -> Result<(), TestCaseError> {
    let outcome = std::panic::catch_unwind(|| Pipeline::from_yaml("fuzz.yaml", text).is_ok());
    prop_assert!(outcome.is_ok(), "the pipeline parser panicked on:\n{text}");
    Ok(())
}

/// Mutated and textually damaged versions of every example: `cases` for each plan, a thirtieth of
/// that for each study.
fn fuzz_the_examples(cases: u32) {
    for (name, text, study) in examples() {
        let doc: Value = serde_yaml::from_str(&text).unwrap();
        let mut config = config(if study { (cases / 30).max(4) } else { cases });
        if cases > 1000 {
            config.rng_seed = proptest::test_runner::RngSeed::Random;
        }
        let mut runner = proptest::test_runner::TestRunner::new(config);
        let strategy = (
            proptest::collection::vec(mutation(), 1..4),
            any::<usize>(),
            0usize..4,
        );
        let result = runner.run(&strategy, |(mutations, line, textual)| {
            let mut doc = doc.clone();
            for m in &mutations {
                apply(&mut doc, m);
            }
            let mut text = serde_yaml::to_string(&doc).unwrap();
            // Damage the text itself: a duplicated line (duplicate keys), a cut, a tab.
            let lines: Vec<&str> = text.lines().collect();
            if !lines.is_empty() {
                let i = line % lines.len();
                text = match textual {
                    1 => {
                        let mut l = lines.clone();
                        l.insert(i, lines[i]);
                        l.join("\n")
                    }
                    2 => text[..text
                        .char_indices()
                        .nth(i * 7 % text.len().max(1))
                        .map_or(0, |c| c.0)]
                        .to_string(),
                    3 => lines.join("\n").replacen("  ", "\t", 1),
                    _ => text,
                };
            }
            resolves_or_refuses(&text)
        });
        if let Err(e) = result {
            panic!("{name}: {e}");
        }
    }
}

#[test]
fn mutated_pipelines_are_resolved_or_refused_never_a_panic() {
    // 500 cases for each of the six plans, 16 for each study: about 3000 in all.
    fuzz_the_examples(500);
}

/// The long run, for a change to the parser: `cargo test --release -- --ignored fuzz_long`.
#[test]
#[ignore = "long: 20 000 cases per example"]
fn fuzz_long_mutated_pipelines() {
    fuzz_the_examples(20_000);
}

#[test]
fn mutated_pipelines_through_the_binary_exit_0_or_2_and_write_nothing_when_refused() {
    let dir = scratch("fuzz-binary");
    let (name, text, _) = examples()
        .into_iter()
        .find(|(n, _, _)| n == "paper-table5.yaml")
        .unwrap();
    let doc: Value = serde_yaml::from_str(&text).unwrap();
    let mut runner = proptest::test_runner::TestRunner::new(config(24));
    let out = dir.join("out");
    let file = dir.join(&name);
    runner
        .run(&proptest::collection::vec(mutation(), 1..3), |mutations| {
            let mut doc = doc.clone();
            for m in &mutations {
                apply(&mut doc, m);
            }
            let mut text = serde_yaml::to_string(&doc).unwrap();
            text = text.replace("out/paper-table5", out.to_str().unwrap());
            std::fs::write(&file, &text).unwrap();
            let validate = ptolife(&["validate", file.to_str().unwrap()]);
            prop_assert!(
                matches!(validate.status.code(), Some(0 | 2)),
                "{:?}: {}",
                validate.status,
                String::from_utf8_lossy(&validate.stderr)
            );
            if validate.status.code() == Some(2) {
                // `run` refuses it too, and leaves nothing beside the pipeline file.
                let run = ptolife(&[
                    "run",
                    file.to_str().unwrap(),
                    "--out",
                    out.to_str().unwrap(),
                ]);
                prop_assert_eq!(run.status.code(), Some(2));
                let left: Vec<_> = std::fs::read_dir(&dir)
                    .unwrap()
                    .filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| n != &name && !n.ends_with(".lock"))
                    .collect();
                prop_assert!(left.is_empty(), "{:?}", left);
            }
            Ok(())
        })
        .unwrap();
}

/// A CSV cell: numbers of every size, non-finite and malformed values, empty.
fn cell() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-2000.0f64..2000.0).prop_map(|x| x.to_string()),
        1 => any::<f64>().prop_map(|x| x.to_string()),
        1 => Just("NaN".to_string()),
        1 => Just("inf".to_string()),
        1 => Just("-inf".to_string()),
        1 => Just("1e300".to_string()),
        1 => Just(String::new()),
        1 => "[a-z\"]{1,5}",
    ]
}

/// A measured pipeline reading `file`.
fn measured(file: &Path) -> String {
    format!(
        "name: record\ndriveline: {{ preset: shao2022 }}\n\
         drive_modes:\n  - {{ id: field, gear_position: pto540, pto_speed_rpm: 540, pto_torque_nm: 1000 }}\n\
         excitation:\n  load:\n    kind: measured\n    file: {}\n    time: {{ column: t, unit: s }}\n    \
         torque: {{ column: torque, unit: N·m }}\n    speed: {{ column: speed, unit: rpm }}\n\
         simulation: {{ duration_s: 0.01, warmup_s: 0.01 }}\nstages: [simulate]\n",
        file.display()
    )
}

#[test]
fn damaged_records_are_read_or_refused_never_a_panic() {
    let dir = scratch("fuzz-records");
    let csv = dir.join("record.csv");
    let parquet = dir.join("record.parquet");
    let mut runner = proptest::test_runner::TestRunner::new(config(300));
    let strategy = (
        proptest::collection::vec((cell(), cell(), cell()), 0..40),
        any::<usize>(),
        any::<bool>(),
    );
    runner
        .run(&strategy, |(rows, cut, shuffle_times)| {
            // Times: increasing, or (half the time) as random as the other cells.
            let mut text = String::from("t,torque,speed\n");
            for (i, (t, torque, speed)) in rows.iter().enumerate() {
                let t = if shuffle_times {
                    t.clone()
                } else {
                    (i as f64 * 1e-3).to_string()
                };
                text.push_str(&format!("{t},{torque},{speed}\n"));
            }
            // Truncated anywhere.
            let text = &text[..text.len() - cut % (text.len() / 2 + 1)];
            std::fs::write(&csv, text).unwrap();
            let read =
                std::panic::catch_unwind(|| Pipeline::from_yaml("r.yaml", &measured(&csv)).is_ok());
            prop_assert!(read.is_ok(), "panicked on:\n{}", text);
            // The same values as Parquet (when they parse as numbers), truncated or flipped.
            let values: Vec<[f64; 3]> = rows
                .iter()
                .map(|(a, b, c)| [a, b, c].map(|s| s.parse::<f64>().unwrap_or(f64::NAN)))
                .collect();
            let column = |k: usize| values.iter().map(|v| v[k]).collect::<Vec<f64>>();
            let mut frame =
                df!("t" => column(0), "torque" => column(1), "speed" => column(2)).unwrap();
            let mut bytes = Vec::new();
            ParquetWriter::new(&mut bytes).finish(&mut frame).unwrap();
            let damaged = match cut % 3 {
                0 => bytes[..bytes.len() * (cut % 97) / 100].to_vec(),
                1 => {
                    let mut b = bytes.clone();
                    let i = cut % b.len();
                    b[i] ^= 0x5a;
                    b
                }
                _ => bytes,
            };
            std::fs::write(&parquet, &damaged).unwrap();
            let read = std::panic::catch_unwind(|| {
                Pipeline::from_yaml("r.yaml", &measured(&parquet)).is_ok()
            });
            prop_assert!(
                read.is_ok(),
                "panicked on a Parquet file of {} bytes",
                damaged.len()
            );
            Ok(())
        })
        .unwrap();
}

#[test]
fn a_million_row_record_is_read_and_non_monotonic_or_duplicate_times_are_refused() {
    let dir = scratch("records-big");
    let big = dir.join("big.csv");
    let mut text = String::from("t,torque,speed\n");
    for i in 0..1_000_000u32 {
        let t = f64::from(i) * 1e-4;
        text.push_str(&format!("{t},{},540\n", 1000.0 + 100.0 * (t * 13.0).sin()));
    }
    std::fs::write(&big, &text).unwrap();
    let (file, _) = pipeline_file("records-big-pipeline", &measured(&big));
    let started = Instant::now();
    let result = ptolife(&["validate", file.to_str().unwrap()]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    eprintln!(
        "a million-row record validated in {:.2} s",
        started.elapsed().as_secs_f64()
    );
    for (name, rows, expected) in [
        (
            "backwards",
            "0,1000,540\n0.002,1000,540\n0.001,1000,540\n",
            "row 3: time must increase",
        ),
        (
            "duplicate",
            "0,1000,540\n0.001,1000,540\n0.001,1000,540\n",
            "row 3: time must increase",
        ),
    ] {
        let path = dir.join(format!("{name}.csv"));
        std::fs::write(&path, format!("t,torque,speed\n{rows}")).unwrap();
        let (file, _) = pipeline_file(&format!("records-{name}"), &measured(&path));
        let result = ptolife(&["validate", file.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(expected), "{name}: {stderr}");
    }
}

/// A signal of `n` samples from a random walk with occasional plateaus.
fn signal() -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(prop_oneof![8 => -10.0f64..10.0, 1 => Just(0.0)], 0..600).prop_map(
        |steps| {
            steps
                .iter()
                .scan(0.0, |x, s| {
                    *x += s;
                    Some(*x)
                })
                .collect()
        },
    )
}

/// The cycles and residue of `signal` pushed in blocks cut at `cuts` (fractions of its length).
fn count(signal: &[f64], cuts: &[f64], method: RainflowMethod) -> (Vec<RainflowCycle>, Vec<f64>) {
    let mut counter = RainflowCounter::new(method, 0.0);
    let mut cycles = Vec::new();
    let mut at: Vec<usize> = cuts
        .iter()
        .map(|c| (c * signal.len() as f64) as usize)
        .collect();
    at.push(0);
    at.push(signal.len());
    at.sort_unstable();
    for w in at.windows(2) {
        counter.push(&signal[w[0]..w[1]], &mut |c| cycles.push(c));
    }
    let residue = counter.finish(ResiduePolicy::Discard, &mut |c| cycles.push(c));
    (cycles, residue.iter().map(|p| p.value).collect())
}

proptest! {
    #![proptest_config(config(400))]

    #[test]
    fn rainflow_cycles_do_not_depend_on_the_block_split(
        signal in signal(),
        cuts in proptest::collection::vec(0.0f64..1.0, 0..12),
    ) {
        for method in [RainflowMethod::ThreePoint, RainflowMethod::FourPoint] {
            prop_assert_eq!(count(&signal, &[], method), count(&signal, &cuts, method));
        }
    }

    #[test]
    fn full_cycles_and_the_residue_account_for_the_signals_total_variation(signal in signal()) {
        let variation: f64 = signal.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
        for method in [RainflowMethod::ThreePoint, RainflowMethod::FourPoint] {
            let (cycles, residue) = count(&signal, &[], method);
            let full: f64 = cycles.iter().filter(|c| c.count == 1.0).map(|c| c.range).sum();
            prop_assert!(full <= variation * (1.0 + 1e-12) + 1e-9);
            // Each full cycle's range is travelled twice, each residue range once: no
            // variation is lost or counted twice (to rounding).
            let open: f64 = residue.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
            prop_assert!(
                (2.0 * full + open - variation).abs() <= 1e-9 * variation.max(1.0),
                "{method:?}: 2·{full} + {open} ≠ {variation}"
            );
        }
    }

    #[test]
    fn the_four_point_residue_diverges_then_converges(signal in signal()) {
        let (_, residue) = count(&signal, &[], RainflowMethod::FourPoint);
        let ranges: Vec<f64> = residue.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
        // Ranges first grow, then shrink: after the first fall there is no rise.
        let mut falling = false;
        for w in ranges.windows(2) {
            if w[1] < w[0] {
                falling = true;
            }
            prop_assert!(!(falling && w[1] > w[0]), "residue ranges {ranges:?}");
        }
    }
}

/// A default sweep into `out`, its stderr piped (for the message) and its stdout dropped.
fn sweep(out: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_ptolife"))
        .args(["run", "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Wait until the run `child` has its staging folder beside `out` (it is simulating).
fn wait_for_staging(child: &Child, out: &Path) -> PathBuf {
    let staging = out.with_file_name(format!(
        ".{}.partial-{}",
        out.file_name().unwrap().to_string_lossy(),
        child.id()
    ));
    let started = Instant::now();
    while !staging.exists() {
        assert!(
            started.elapsed() < Duration::from_secs(30),
            "no {}",
            staging.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    // Into the modes, past the prologue.
    std::thread::sleep(Duration::from_millis(500));
    staging
}

#[test]
fn sigint_and_sigterm_stop_a_sweep_leaving_the_output_as_it_was_and_no_staging_folder() {
    let dir = scratch("interrupted");
    let out = dir.join("out");
    // The previous output: a short run's.
    let (file, _) = pipeline_file("interrupted-previous", crate::cli::SHORT);
    let previous = ptolife(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(previous.status.success());
    let before = crate::outputs::folder_contents(&out);
    for (signal, status) in [("-INT", 130), ("-TERM", 143)] {
        let child = sweep(&out);
        let staging = wait_for_staging(&child, &out);
        let sent = Instant::now();
        assert!(Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap()
            .success());
        let output = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(status), "{signal}: {stderr}");
        assert!(stderr.contains("interrupted by SIG"), "{stderr}");
        // It stops at the next block of every mode: well within the 6 s the sweep takes.
        assert!(
            sent.elapsed() < Duration::from_secs(5),
            "{:?}",
            sent.elapsed()
        );
        assert!(!staging.exists());
        let left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        // `out` alone: the lock file goes with the run.
        assert_eq!(left, ["out"]);
        assert!(
            crate::outputs::folder_contents(&out) == before,
            "the previous output changed"
        );
    }
}

#[test]
fn a_second_run_into_the_same_folder_is_refused_naming_the_first_or_waits_for_it() {
    let dir = scratch("locked");
    let out = dir.join("out");
    let first = sweep(&out);
    wait_for_staging(&first, &out);
    let (file, _) = pipeline_file(
        "locked-short",
        "name: short\ndrive_modes: { preset: table5, only: [pto1000-g06] }\n\
         simulation: { duration_s: 0.2, warmup_s: 0.1 }\nrerun: off\n",
    );
    let second = ptolife(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!("another ptolife run (pid {})", first.id())),
        "{stderr}"
    );
    // With --wait it runs once the first is done, and its output is what is left.
    let waiting = Command::new(env!("CARGO_BIN_EXE_ptolife"))
        .args([
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--wait",
        ])
        .output()
        .unwrap();
    assert!(
        waiting.status.success(),
        "{}",
        String::from_utf8_lossy(&waiting.stderr)
    );
    assert!(String::from_utf8_lossy(&waiting.stderr).contains("waiting for it"));
    let first = first.wait_with_output().unwrap();
    assert!(first.status.success());
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 2, "the second run's one mode");
}
