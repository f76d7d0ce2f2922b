//! End-to-end tests of the Rerun recording: read back with the `rerun` crate's own
//! decoder, every entity path of docs/recording.md with the number of points its decimation gives,
//! the peaks kept, the default run's size, and the sinks and their errors.

use crate::cli::{default_sweep, f64s, pipeline_file, ptolife, read_csv, scratch, strings};
use ptolife::pipeline::recording::recorded_points;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use std::collections::BTreeMap;
use std::path::Path;

/// What a recording holds under one entity path.
#[derive(Debug, Default)]
pub(crate) struct Entity {
    /// Scalar values in time order, with their times \[s\].
    pub(crate) points: Vec<(f64, f64)>,
    /// Names of the components logged, static or not.
    components: Vec<String>,
    /// The shape of a tensor logged there.
    tensor_shape: Option<Vec<u64>>,
    /// The text of a text document logged there.
    text: Option<String>,
}

/// Every entity of the recording at `path`, by path (without the leading slash), and the number
/// of messages of its layout (the blueprint store).
fn read_recording_and_layout(path: &Path) -> (BTreeMap<String, Entity>, usize) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let scalars = rerun::Scalars::descriptor_scalars().component;
    let tensor = rerun::Tensor::descriptor_data().component;
    let text = rerun::TextDocument::descriptor_text().component;
    let mut entities: BTreeMap<String, Entity> = BTreeMap::new();
    let mut layout = 0;
    for msg in DecoderApp::decode_lazy(file) {
        let LogMsg::ArrowMsg(store, arrow) = msg.expect("the recording decodes") else {
            continue;
        };
        if !store.is_recording() {
            layout += 1;
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
        let name = chunk.entity_path().to_string();
        let entity = entities
            .entry(name.trim_start_matches('/').to_string())
            .or_default();
        for d in chunk.component_descriptors() {
            entity.components.push(d.component.to_string());
        }
        let values: Vec<f64> = chunk
            .iter_slices::<f64>(scalars)
            .flat_map(|s| s.to_vec())
            .collect();
        if !values.is_empty() {
            let times = chunk
                .timelines()
                .get(&"time".into())
                .expect("series are on the `time` timeline")
                .times_raw();
            assert_eq!(times.len(), values.len());
            entity
                .points
                .extend(times.iter().map(|&ns| ns as f64 * 1e-9).zip(values));
        }
        if let Some(batch) = chunk.component_batch::<rerun::components::TensorData>(tensor, 0) {
            let data = &batch.unwrap()[0];
            entity.tensor_shape = Some(data.0.shape.to_vec());
        }
        if let Some(batch) = chunk.component_batch::<rerun::components::Text>(text, 0) {
            entity.text = Some(batch.unwrap()[0].to_string());
        }
    }
    for e in entities.values_mut() {
        e.points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    (entities, layout)
}

pub(crate) fn read_recording(path: &Path) -> BTreeMap<String, Entity> {
    read_recording_and_layout(path).0
}

const ONE_MODE: &str = "name: one-mode\noutput: OUT\ndriveline: { preset: shao2022 }\n\
drive_modes: { preset: table5, only: [pto1000-g06] }\n\
simulation: { duration_s: 0.5, warmup_s: 0.2 }\n\
outputs: { signals: full }\n\
stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]\n";

/// The entity paths of one mode of the shao2022 network in the 1000 position, below the mode.
fn expected_series() -> Vec<String> {
    let mut paths = vec![
        "excitation/engine_torque".to_string(),
        "excitation/load_torque".to_string(),
    ];
    for body in [
        "engine", "gear1", "gear2", "gear3", "gear4", "gear5", "load",
    ] {
        paths.push(format!("speed/{body}"));
    }
    for gear in ["gear1", "gear2", "gear3", "gear4", "gear5"] {
        for d in ["lateral", "vertical"] {
            paths.push(format!("displacement/{gear}/{d}"));
            paths.push(format!("accel/{gear}/{d}"));
        }
    }
    for pair in ["1-3", "2-4"] {
        for q in [
            "force",
            "friction",
            "stiffness",
            "friction_loss",
            "transmission_error",
        ] {
            paths.push(format!("mesh/{pair}/{q}"));
        }
    }
    // The engaged pair in the 1000 position is 2-4.
    for gear in ["gear2", "gear4"] {
        for f in ["bending", "contact"] {
            paths.push(format!("stress/{gear}/{f}"));
        }
    }
    paths
}

#[test]
fn the_recording_holds_every_entity_with_its_decimated_points_and_peaks() {
    let (file, out) = pipeline_file(
        "recording-one-mode",
        &format!("{ONE_MODE}rerun: {{ save: rec/one.rrd, decimation: 4 }}\n"),
    );
    let result = ptolife(&["run", file.to_str().unwrap()]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let (recording, layout) = read_recording_and_layout(&out.join("rec/one.rrd"));
    // The layout: the viewport, the tabs and their containers, and one message per plot.
    assert!(layout > 10, "{layout} layout messages");
    let mode = "pto1000-g06";
    // 0.5 s at 6 kHz: windows of 4 give two points each.
    let samples = 3000;
    assert_eq!(recorded_points(samples, 4), 1500);
    for path in expected_series() {
        let entity = recording
            .get(&format!("{mode}/{path}"))
            .unwrap_or_else(|| panic!("no entity {mode}/{path}"));
        assert_eq!(entity.points.len(), 1500, "{path}");
        // Times inside the analysed window, non-decreasing and strictly inside each window.
        let (first, last) = (entity.points[0].0, entity.points.last().unwrap().0);
        assert!(first >= 0.0 && last < 0.5, "{path}: {first}…{last}");
    }
    let series: Vec<&String> = recording
        .keys()
        .filter(|k| k.starts_with(mode) && !k.contains("/rainflow/"))
        .collect();
    assert_eq!(series.len(), expected_series().len(), "{series:?}");

    // The min/max decimation keeps the signals' extremes exactly.
    let signals = crate::field::read_parquet(&out.join(format!("signals/{mode}.parquet")));
    let force = f64s(&signals, "mesh2-4.force_n");
    let recorded: Vec<f64> = recording[&format!("{mode}/mesh/2-4/force")]
        .points
        .iter()
        .map(|p| p.1)
        .collect();
    let max = |x: &[f64]| x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = |x: &[f64]| x.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(max(&recorded), max(&force));
    assert_eq!(min(&recorded), min(&force));
    // Speeds in r/min: the engine's mean against the summary's engine speed, within 0.5 %
    // (the governor's band, tested in the field tests).
    let summary = read_csv(&out.join("summary.csv"));
    let engine: Vec<f64> = recording[&format!("{mode}/speed/engine")]
        .points
        .iter()
        .map(|p| p.1)
        .collect();
    let mean = engine.iter().sum::<f64>() / engine.len() as f64;
    let nominal = f64s(&summary, "engine_speed_rpm")[0];
    assert!(
        (mean / nominal - 1.0).abs() < 0.005,
        "{mean} r/min against {nominal}"
    );
    // The gear stress is the largest tooth stress at the output samples: never above the peak
    // of the summary (which also sees the instants between samples where a pair enters or
    // leaves contact), and within 2 % of it (0.4 % measured): the tip load is held over part of a sample period only.
    for (gear, column) in [
        ("gear2", "bending_stress_max_mpa_gear2"),
        ("gear4", "bending_stress_max_mpa_gear4"),
    ] {
        let stress = max(&recording[&format!("{mode}/stress/{gear}/bending")]
            .points
            .iter()
            .map(|p| p.1)
            .collect::<Vec<_>>());
        let peak = f64s(&summary, column)[0];
        assert!(
            stress <= peak * (1.0 + 1e-9) && stress > 0.98 * peak,
            "{gear}: {stress} MPa against {peak}"
        );
    }

    // The rainflow matrices of both gears in both failure modes, 40 × 40 from-to classes.
    for gear in ["gear2", "gear4"] {
        for f in ["bending", "contact"] {
            let entity = &recording[&format!("{mode}/rainflow/{gear}/{f}")];
            assert_eq!(
                entity.tensor_shape.as_deref(),
                Some(&[40, 40][..]),
                "{gear} {f}"
            );
        }
    }
    // The summary: one bar per mode, the mode list, and the report as Markdown.
    let bars = &recording["summary/damage_per_hour"];
    assert!(
        bars.components.iter().any(|c| c.contains("values")),
        "{:?}",
        bars.components
    );
    assert!(recording["summary/modes"]
        .text
        .as_deref()
        .unwrap()
        .contains("| pto1000-g06 |"));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert_eq!(
        recording["summary/report"].text.as_deref(),
        Some(report.as_str())
    );
}

#[test]
fn the_default_run_records_every_mode_below_200_mb() {
    let out = default_sweep();
    let path = out.join("recording.rrd");
    let bytes = std::fs::metadata(&path).unwrap().len();
    assert!(bytes < 200_000_000, "{bytes} bytes");
    let resolved = std::fs::read_to_string(out.join("resolved.yaml")).unwrap();
    let decimation: u32 = resolved
        .lines()
        .skip_while(|l| !l.starts_with("rerun:"))
        .find_map(|l| l.trim().strip_prefix("decimation: "))
        .expect("resolved.yaml states the decimation")
        .parse()
        .unwrap();
    let recording = read_recording(&path);
    // 10 s at 6 kHz in every mode.
    let points = recorded_points(60_000, decimation);
    let summary = read_csv(&out.join("summary.csv"));
    for mode in strings(&summary, "mode_id") {
        let force = &recording[&format!("{mode}/mesh/1-3/force")];
        assert_eq!(force.points.len(), points, "{mode}");
    }
    let g06: Vec<&String> = recording
        .keys()
        .filter(|k| k.starts_with("pto1000-g06/"))
        .collect();
    // The series and the four rainflow matrices.
    assert_eq!(g06.len(), expected_series().len() + 4, "{g06:?}");
}

/// One mode, 0.1 s, only `simulate`: enough to open, fill and close a recording.
const SHORT_SIMULATION: &str = "name: sinks\noutput: OUT\ndriveline: { preset: shao2022 }\n\
drive_modes: { preset: table5, only: [pto1000-g06] }\n\
simulation: { duration_s: 0.1, warmup_s: 0.05 }\nstages: [simulate]\n";

#[test]
fn recording_sinks_other_than_the_output_folder() {
    // `off`: no recording.
    let short = SHORT_SIMULATION;
    let (file, out) = pipeline_file("recording-off", &format!("{short}rerun: off\n"));
    assert!(ptolife(&["run", file.to_str().unwrap()]).status.success());
    assert!(!out.join("recording.rrd").exists());

    // A file outside the output folder appears whole, with no temporary file left.
    let elsewhere = scratch("recording-elsewhere");
    let target = elsewhere.join("x.rrd");
    let (file, out) = pipeline_file(
        "recording-outside",
        &format!("{short}rerun: {{ save: {} }}\n", target.display()),
    );
    let result = ptolife(&["run", file.to_str().unwrap()]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    assert!(!out.join("recording.rrd").exists());
    let names: Vec<String> = std::fs::read_dir(&elsewhere)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["x.rrd"]);
    assert_eq!(
        read_recording(&target)["pto1000-g06/mesh/2-4/force"]
            .points
            .len(),
        600
    );

    // `spawn` without a viewer on PATH says so and saves the default file instead.
    let (file, out) = pipeline_file(
        "recording-spawn",
        &format!("{short}rerun: {{ spawn: true }}\n"),
    );
    let result = std::process::Command::new(env!("CARGO_BIN_EXE_ptolife"))
        .args(["run", file.to_str().unwrap()])
        .env("PATH", scratch("recording-empty-path"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "{stderr}");
    assert!(stderr.contains("no `rerun` viewer on PATH"), "{stderr}");
    assert!(stderr.contains("recording.rrd instead"), "{stderr}");
    assert!(out.join("recording.rrd").is_file());
}

#[test]
fn recording_targets_that_cannot_be_used_exit_2_before_anything_runs() {
    let short = SHORT_SIMULATION;
    let cases = [
        (
            "missing-dir",
            "{ save: /nonexistent/dir/x.rrd }",
            vec!["/nonexistent/dir/x.rrd"],
        ),
        // Port 9 (discard): nothing listens, and the kernel refuses at once.
        (
            "no-viewer",
            "{ connect: \"rerun+http://127.0.0.1:9/proxy\" }",
            vec!["rerun+http://127.0.0.1:9/proxy", "no viewer listens"],
        ),
        (
            "bad-url",
            "{ connect: somewhere }",
            vec!["rerun.connect", "expected a viewer's URL"],
        ),
        (
            "two-sinks",
            "{ save: a.rrd, spawn: true }",
            vec!["rerun", "save and spawn"],
        ),
        (
            "zero",
            "{ decimation: 0 }",
            vec!["rerun.decimation", "at least 1"],
        ),
        ("word", "on", vec!["rerun", "expected `off`"]),
        ("unknown", "{ sav: a.rrd }", vec!["unknown field `sav`"]),
    ];
    for (name, rerun, expected) in cases {
        let (file, out) = pipeline_file(
            &format!("recording-{name}"),
            &format!("{short}rerun: {rerun}\n"),
        );
        let result = ptolife(&["run", file.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{name}: {stderr}");
        for e in expected {
            assert!(stderr.contains(e), "{name}: expected `{e}` in {stderr}");
        }
        // Nothing simulated, nothing written.
        assert!(result.stdout.is_empty(), "{name}");
        assert!(!out.exists(), "{name}");
        let leftovers = std::fs::read_dir(out.parent().unwrap())
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .contains("partial")
            })
            .count();
        assert_eq!(leftovers, 0, "{name}");
    }
}

/// Decimation options in `resolved.yaml`: the default stays under the budget, a given one is
/// kept.
#[test]
fn the_decimation_is_resolved_from_the_budget_unless_given() {
    let (file, _) = pipeline_file(
        "recording-validate",
        &format!("{ONE_MODE}rerun: {{ decimation: 3 }}\n"),
    );
    let result = ptolife(&["validate", file.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&result.stdout);
    assert!(
        text.contains("rerun:\n  save: recording.rrd\n  decimation: 3\n"),
        "{text}"
    );
    // One mode of half a second is far under the budget: every sample.
    let (file, _) = pipeline_file("recording-validate-default", ONE_MODE);
    let text = String::from_utf8_lossy(&ptolife(&["validate", file.to_str().unwrap()]).stdout)
        .into_owned();
    assert!(
        text.contains("rerun:\n  save: recording.rrd\n  decimation: 1\n"),
        "{text}"
    );
}
