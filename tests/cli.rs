//! End-to-end tests of the `ptolife` binary: the default Table 5 sweep and what it writes, its
//! reproducibility (resolved.yaml, thread count), and how bad input is refused.

use crate::paper_validation::{assert_figs9_to_11, TrendRow};
use polars::prelude::*;
use ptolife::stages::dynamics::shao2022::Position;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

pub(crate) fn ptolife(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ptolife"))
        .args(args)
        .output()
        .expect("the binary starts")
}

/// A fresh folder for one test. It lives under cargo's target tmp dir with a fixed name, so each
/// run replaces the last one's (the default sweep writes about 211 MB).
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{name}"));
    if dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub(crate) fn read_csv(path: &Path) -> DataFrame {
    CsvReadOptions::default()
        .with_has_header(true)
        .try_into_reader_with_file_path(Some(path.into()))
        .unwrap()
        .finish()
        .unwrap()
}

pub(crate) fn f64s(frame: &DataFrame, name: &str) -> Vec<f64> {
    frame
        .column(name)
        .unwrap()
        .f64()
        .unwrap()
        .into_no_null_iter()
        .collect()
}

/// Row i's value of the column `{name}_{ids[i]}`: a summary column of a mesh or gear by its id,
/// each row its own (its loaded mesh, that mesh's pinion).
pub(crate) fn of_rows(frame: &DataFrame, name: &str, ids: &[String]) -> Vec<f64> {
    ids.iter()
        .enumerate()
        .map(|(i, id)| {
            let column = format!("{name}_{id}");
            frame
                .column(&column)
                .unwrap()
                .f64()
                .unwrap()
                .get(i)
                .unwrap_or_else(|| panic!("{column} is empty in row {i}"))
        })
        .collect()
}

/// Each summary row's first loaded mesh, the one the engine drives.
pub(crate) fn first_meshes(summary: &DataFrame) -> Vec<String> {
    strings(summary, "loaded_meshes")
        .iter()
        .map(|m| m.split(' ').next().unwrap().to_string())
        .collect()
}

/// The driving gear of each of `shao2022`'s meshes.
pub(crate) fn shao2022_pinions(meshes: &[String]) -> Vec<String> {
    meshes
        .iter()
        .map(|m| match m.as_str() {
            "2-4" => "gear2".to_string(),
            "1-3" => "gear1".to_string(),
            other => panic!("shao2022 has no mesh {other}"),
        })
        .collect()
}

pub(crate) fn strings(frame: &DataFrame, name: &str) -> Vec<String> {
    let column = frame.column(name).unwrap();
    (0..column.len())
        .map(|i| column.get(i).unwrap().get_str().unwrap().to_string())
        .collect()
}

/// `ptolife run --out … --threads 2` with no file: the embedded paper-table5 sweep, run once and
/// shared by the tests that read it; its stdout is kept beside it in `stdout.txt`.
pub(crate) fn default_sweep() -> &'static Path {
    static OUT: OnceLock<PathBuf> = OnceLock::new();
    OUT.get_or_init(|| {
        let out = scratch("default").join("paper-table5");
        let result = ptolife(&["run", "--out", out.to_str().unwrap(), "--threads", "2"]);
        assert!(
            result.status.success(),
            "{}",
            String::from_utf8_lossy(&result.stderr)
        );
        std::fs::write(out.with_file_name("stdout.txt"), &result.stdout).unwrap();
        out
    })
}

#[test]
fn the_default_sweep_writes_every_output_and_reproduces_the_papers_findings() {
    let out = default_sweep();
    for file in [
        "resolved.yaml",
        "summary.parquet",
        "summary.csv",
        "mesh_stiffness.csv",
        "timings.csv",
        "report.html",
        "recording.rrd",
    ] {
        assert!(out.join(file).is_file(), "{file}");
    }
    // The signal files are an option (`outputs.signals`); what a design review needs stays
    // within a budget of 250 MB.
    assert!(!out.join("signals").exists());
    let written = folder_bytes(out);
    assert!(
        written < 250_000_000,
        "the default run wrote {written} bytes"
    );
    let leftovers: Vec<_> = std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n.to_string_lossy().contains(".partial-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");

    // It ends with the verdict and where the report is.
    let stdout = std::fs::read_to_string(out.with_file_name("stdout.txt")).unwrap();
    let tail: Vec<&str> = stdout.lines().rev().take(2).collect();
    assert!(
        tail[1].starts_with("FAIL: gear1 in contact lasts 73 h (S = 0.743)"),
        "{stdout}"
    );
    assert_eq!(
        tail[0],
        format!("report: {}", out.join("report.html").display())
    );
    let summary = read_csv(&out.join("summary.csv"));
    assert_eq!(summary.height(), 24);
    let ids = strings(&summary, "mode_id");
    assert_eq!(
        (ids[0].as_str(), ids[23].as_str()),
        ("pto540-g01", "pto1000-g12")
    );
    let pairs = first_meshes(&summary);
    assert_eq!(pairs, strings(&summary, "loaded_meshes"));
    let (fm, engine_rpm, engine_torque, mean) = (
        of_rows(&summary, "mesh_frequency_hz", &pairs),
        f64s(&summary, "engine_speed_rpm"),
        f64s(&summary, "engine_torque_nm"),
        of_rows(&summary, "mesh_force_mean_n", &pairs),
    );
    // A mesh a mode does not load is empty in its row: the 540 modes have no 2-4 columns.
    let idle = summary.column("mesh_force_mean_n_2-4").unwrap();
    assert_eq!(idle.null_count(), 12);
    for i in 0..24 {
        // The pinion turns with the engine: fm = z·n/60 (z = 22 for 2-4, 18 for 1-3), and the
        // mean force is the engine torque over the pinion's base radius, rb = z·m/2·cos 20°.
        let (z, module_m) = if pairs[i] == "2-4" {
            (22.0, 6e-3)
        } else {
            (18.0, 4.5e-3)
        };
        assert!(
            (fm[i] / (z * engine_rpm[i] / 60.0) - 1.0).abs() < 1e-9,
            "{}",
            ids[i]
        );
        let rb = z * module_m / 2.0 * 20f64.to_radians().cos();
        // Within 1 %: the idle pair's drag and the governor's correction are a few N·m.
        assert!(
            (mean[i] / (engine_torque[i] / rb) - 1.0).abs() < 0.01,
            "{}: {} N against {} N",
            ids[i],
            mean[i],
            engine_torque[i] / rb
        );
    }
    // Group 6 of the 1000 position: fm = 683 Hz (paper Table 4).
    let g6 = ids.iter().position(|id| id == "pto1000-g06").unwrap();
    assert!((fm[g6] - 683.3).abs() < 0.1);

    let (p05, p95, rms) = (
        of_rows(&summary, "mesh_force_p05_n", &pairs),
        of_rows(&summary, "mesh_force_p95_n", &pairs),
        of_rows(&summary, "accel_lateral_rms_g", &shao2022_pinions(&pairs)),
    );
    let groups: Vec<u32> = summary
        .column("group")
        .unwrap()
        .cast(&DataType::UInt32)
        .unwrap()
        .u32()
        .unwrap()
        .into_no_null_iter()
        .collect();
    // mesh_stiffness.csv: each pair's unloaded k(φ), and each mode's loaded k(φ) of its engaged
    // pair, every curve at the same phases.
    let stiffness = read_csv(&out.join("mesh_stiffness.csv"));
    let (curve, pair_of, mode_of, k) = (
        strings(&stiffness, "curve"),
        strings(&stiffness, "pair"),
        stiffness.column("mode_id").unwrap().clone(),
        f64s(&stiffness, "stiffness_n_per_m"),
    );
    let points = |pair: &str, mode: Option<&str>| -> Vec<f64> {
        (0..k.len())
            .filter(|&i| {
                pair_of[i] == pair
                    && match mode {
                        None => curve[i] == "unloaded",
                        Some(m) => mode_of.get(i).unwrap().get_str() == Some(m),
                    }
            })
            .map(|i| k[i])
            .collect()
    };
    for pair in ["2-4", "1-3"] {
        assert!(points(pair, None).len() >= 200, "{pair}");
    }
    let rows: Vec<TrendRow> = (0..24)
        .map(|i| {
            let (unloaded, loaded) = (points(&pairs[i], None), points(&pairs[i], Some(&ids[i])));
            assert_eq!(loaded.len(), unloaded.len(), "{}", ids[i]);
            let changed = loaded
                .iter()
                .zip(&unloaded)
                .filter(|(l, u)| (*l / *u - 1.0).abs() > 0.01)
                .count() as f64
                / loaded.len() as f64;
            TrendRow {
                id: ids[i].clone(),
                position: if ids[i].starts_with("pto540") {
                    Position::Pto540
                } else {
                    Position::Pto1000
                },
                group: groups[i],
                mean_n: mean[i],
                spread_n: p95[i] - p05[i],
                lateral_rms_g: rms[i],
                transition_s: changed / 2.0 / fm[i],
            }
        })
        .collect();
    assert_figs9_to_11(&rows);
}

/// Every byte of the files under `dir`.
fn folder_bytes(dir: &Path) -> u64 {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            if e.file_type().unwrap().is_dir() {
                folder_bytes(&e.path())
            } else {
                e.metadata().unwrap().len()
            }
        })
        .sum()
}

#[test]
fn a_run_writes_the_same_tables_whether_or_not_it_writes_its_signals() {
    // Without a signals file (or a recording) a case records only the signals its stages and
    // report read; with one, every signal. The tables come from the same samples, bit for bit.
    let run = |name: &str, outputs: &str| {
        let (file, out) = pipeline_file(
            name,
            &format!(
                "name: carried\noutput: OUT\ndriveline: {{ preset: shao2022 }}\n\
                 drive_modes: {{ preset: table5, only: [pto540-g01] }}\n\
                 simulation: {{ duration_s: 0.5, warmup_s: 0.5 }}\n{outputs}\
                 stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]\n\
                 rerun: off\n"
            ),
        );
        crate::field::run_ok(&["run", file.to_str().unwrap()]);
        out
    };
    let every = run("carried-every", "outputs: { signals: full }\n");
    let analysed = run("carried-analysed", "");
    // The signals file holds the idle 1000 pair's gears too, which the analysis does not read.
    let signals =
        ParquetReader::new(std::fs::File::open(every.join("signals/pto540-g01.parquet")).unwrap())
            .finish()
            .unwrap();
    assert!(signals.column("gear4.accel_lateral_g").is_ok());
    assert!(!analysed.join("signals").exists());
    for table in [
        "summary.csv",
        "damage.csv",
        "duty_cycle.csv",
        "rating.csv",
        "mesh_stiffness.csv",
        "spectra/pto540-g01.parquet",
        "cycles/pto540-g01.parquet",
    ] {
        assert!(
            std::fs::read(every.join(table)).unwrap()
                == std::fs::read(analysed.join(table)).unwrap(),
            "{table} differs"
        );
    }
}

#[test]
fn the_streamed_percentiles_are_within_their_bound_of_the_written_signals() {
    // Group 6 of the 1000 position as the default sweep runs it, with every signal sample written.
    let dir = scratch("percentiles");
    let pipeline = dir.join("g06.yaml");
    std::fs::write(
        &pipeline,
        "name: g06\ndriveline: { preset: shao2022 }\n\
         drive_modes: { preset: table5, only: [pto1000-g06] }\n\
         outputs: { signals: full }\nstages: [simulate, mesh_force]\nrerun: off\n",
    )
    .unwrap();
    let out = dir.join("out");
    let result = ptolife(&[
        "run",
        pipeline.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let summary = read_csv(&out.join("summary.csv"));
    let g6 = 0;
    let signals =
        ParquetReader::new(std::fs::File::open(out.join("signals/pto1000-g06.parquet")).unwrap())
            .finish()
            .unwrap();
    assert_eq!(signals.get_column_names()[0].as_str(), "time_s");
    assert_eq!(signals.height(), 60_000);
    // The summary's percentiles are streamed in fixed memory: within their stated bound of the
    // exact percentiles of the samples written.
    let mut force = f64s(&signals, "mesh2-4.force_n");
    force.sort_by(f64::total_cmp);
    let exact = |p: f64| {
        let position = p * (force.len() - 1) as f64;
        let i = position as usize;
        force[i] + (position - i as f64) * (force[i + 1] - force[i])
    };
    let bound = f64s(&summary, "mesh_force_percentile_bound_n_2-4")[g6];
    // A few 16 384ths of the force's range (the histogram's bins).
    let range = force[force.len() - 1] - force[0];
    assert!(
        bound > 0.0 && bound <= 4.0 * range / 16_384.0,
        "{bound} N of {range} N"
    );
    for (p, name) in [
        (0.05, "p05"),
        (0.25, "p25"),
        (0.5, "median"),
        (0.75, "p75"),
        (0.95, "p95"),
    ] {
        let streamed = f64s(&summary, &format!("mesh_force_{name}_n_2-4"))[g6];
        assert!(
            (streamed - exact(p)).abs() <= bound,
            "{name}: {streamed} vs {} (bound {bound})",
            exact(p)
        );
    }
}

#[test]
fn the_resolved_plan_reruns_to_identical_tables() {
    let out = default_sweep();
    let again = scratch("resolved").join("again");
    let result = ptolife(&[
        "run",
        out.join("resolved.yaml").to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    for file in [
        "summary.csv",
        "mesh_stiffness.csv",
        "resolved.yaml",
        "damage.csv",
        "duty_cycle.csv",
    ] {
        assert_eq!(
            std::fs::read(out.join(file)).unwrap(),
            std::fs::read(again.join(file)).unwrap(),
            "{file}"
        );
    }
    std::fs::remove_dir_all(&again).unwrap();
}

#[test]
fn one_and_two_threads_give_identical_summary_bytes() {
    let out = default_sweep();
    let single = scratch("threads").join("one");
    let result = ptolife(&["run", "--out", single.to_str().unwrap(), "--threads", "1"]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    assert_eq!(
        std::fs::read(out.join("summary.csv")).unwrap(),
        std::fs::read(single.join("summary.csv")).unwrap()
    );
    std::fs::remove_dir_all(&single).unwrap();
}

/// Write `text` as a pipeline in a fresh folder; its output would go to `<folder>/out`.
pub(crate) fn pipeline_file(name: &str, text: &str) -> (PathBuf, PathBuf) {
    let dir = scratch(name);
    let file = dir.join(format!("{name}.yaml"));
    std::fs::write(
        &file,
        text.replace("OUT", dir.join("out").to_str().unwrap()),
    )
    .unwrap();
    (file, dir.join("out"))
}

pub(crate) const SHORT: &str = "name: short\noutput: OUT\ndriveline: { preset: shao2022 }\ndrive_modes: { preset: table5, only: [pto1000-g06] }\nsimulation: { duration_s: 0.2, warmup_s: 0.1 }\nstages: [simulate, mesh_force]\n";

#[test]
fn bad_input_exits_2_naming_file_field_line_and_writes_nothing() {
    let only = "only: [pto1000-g06] }";
    let cases = [
        (
            "unknown-key",
            SHORT.replace("stages:", "simulaton: {}\nstages:"),
            vec!["unknown-key.yaml:6:", "unknown field `simulaton`", "expected one of"],
        ),
        (
            "wrong-type",
            SHORT.replace("duration_s: 0.2", "duration_s: ten"),
            vec!["wrong-type.yaml:5:", "simulation.duration_s", "invalid type"],
        ),
        (
            "negative-module",
            SHORT.replace(
                "{ preset: shao2022 }",
                "\n  preset: shao2022\n  gears: [{}, {}, {module_mm: -4}]",
            ),
            vec!["negative-module.yaml:5:", "driveline.gears[2].module_mm", "greater than zero"],
        ),
        (
            "nan",
            SHORT.replace("duration_s: 0.2", "duration_s: .nan"),
            vec!["nan.yaml:5:", "simulation.duration_s", "got NaN"],
        ),
        (
            "unknown-preset",
            SHORT.replace("preset: shao2022 }", "preset: shao2023 }"),
            vec!["unknown-preset.yaml:3:", "driveline.preset", "shao2022, shao2022-reduced"],
        ),
        (
            "empty",
            "\n".to_string(),
            vec!["empty.yaml:1:1", "the file is empty"],
        ),
        (
            "duplicate-ids",
            SHORT.replace(
                "{ preset: table5, only: [pto1000-g06] }",
                "\n  - { id: a, gear_position: pto1000, pto_speed_rpm: 1000, pto_torque_nm: 1460 }\n  - { id: a, gear_position: pto540, pto_speed_rpm: 540, pto_torque_nm: 2704 }",
            ),
            vec!["duplicate-ids.yaml:6:", "drive_modes[1].id", "already the id of drive_modes[0]"],
        ),
        (
            "long-warmup",
            SHORT.replace("warmup_s: 0.1", "warmup_s: 5"),
            vec!["long-warmup.yaml:5:", "simulation.warmup_s", "no longer than the analysed duration"],
        ),
        (
            "unknown-stage",
            SHORT.replace("mesh_force]", "mesh_farce]"),
            vec!["unknown-stage.yaml:6:", "stages[1]", "unknown stage `mesh_farce`"],
        ),
        (
            "low-rate",
            SHORT.replace("warmup_s: 0.1", "warmup_s: 0.1, sample_rate_hz: 1200"),
            vec!["low-rate.yaml:5:", "simulation.sample_rate_hz", "twice the mesh frequency"],
        ),
        (
            "unknown-mode",
            SHORT.replace(only, "only: [pto1000-g13] }"),
            vec!["unknown-mode.yaml:4:", "drive_modes.only[0]", "no mode `pto1000-g13`"],
        ),
        (
            // A 66 mm bore leaves gear 1 a rim of 1.9 mm under a 10.1 mm tooth: sR/ht = 0.19,
            // below the 0.5 ISO 6336-3 rates.
            "thin-rim",
            SHORT.replace(
                "{ preset: shao2022 }",
                "\n  preset: shao2022\n  gears: [{bore_mm: 66}]",
            ),
            vec![
                "thin-rim.yaml:5:",
                "driveline.gears[0].bore_mm",
                "gear1: the rim under the root circle is 1.88 mm thick",
                "sR/ht > 0.5",
            ],
        ),
        (
            "filter-band",
            SHORT.replace(
                "warmup_s: 0.1",
                "warmup_s: 0.1, anti_aliasing: {pass_band: 0.46, stop_band: 1.2, attenuation_db: 100}",
            ),
            vec![
                "filter-band.yaml:5:",
                "simulation.anti_aliasing.stop_band",
                "less than 1",
            ],
        ),
        (
            "two-viscosities",
            format!(
                "{SHORT}fatigue: {{ strength: {{ lubricant: {{ iso_vg: 68, viscosity_40c_mm2_per_s: 60 }} }} }}\n"
            ),
            vec![
                "two-viscosities.yaml:7:",
                "fatigue.strength.lubricant",
                "exactly one of",
            ],
        ),
    ];
    for (name, text, expected) in cases {
        let (file, out) = pipeline_file(name, &text);
        let result = ptolife(&["run", file.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{name}: {stderr}");
        for e in expected {
            assert!(stderr.contains(e), "{name}: `{e}` not in {stderr}");
        }
        assert!(!out.exists(), "{name} wrote {out:?}");
        let parent = out.parent().unwrap();
        assert!(
            std::fs::read_dir(parent).unwrap().count() == 1,
            "{name}: only the pipeline file is left"
        );
    }
    let missing = scratch("missing").join("no-such.yaml");
    let result = ptolife(&["run", missing.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("no-such.yaml") && stderr.contains("No such file"),
        "{stderr}"
    );
}

#[test]
fn a_diverging_run_exits_1_naming_the_mode_and_time_and_writes_nothing() {
    // What no estimate at the static state foresees: gear 4 a thousandth of a millimetre wide,
    // idling in the 540 position, its teeth a frozen spring that pulls as it pushes (with the
    // instantaneous contact they would part and the gear fly free across its backlash). Its
    // pair's stiffness and its inertia are nearly nothing, the engine's pulses shake it, and its
    // mesh deflects beyond 1 mm within half a millisecond.
    // (A step RK4 cannot take is refused before the run: see the test below.)
    let (file, out) = pipeline_file(
        "diverging",
        &SHORT
            .replace(
                "driveline: { preset: shao2022 }",
                "driveline: { preset: shao2022, mesh_contact: loaded, gears: [{}, {}, {}, {face_width_mm: 0.001}] }",
            )
            .replace("only: [pto1000-g06]", "only: [pto540-g06]"),
    );
    let result = ptolife(&["run", file.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("pto540-g06") && stderr.contains("diverged at t ="),
        "{stderr}"
    );
    assert!(!out.exists());
}

#[test]
fn validate_schema_and_presets_describe_the_pipeline_file() {
    let (file, _) = pipeline_file("validate", SHORT);
    let result = ptolife(&["validate", file.to_str().unwrap()]);
    assert!(result.status.success());
    let resolved = String::from_utf8(result.stdout).unwrap();
    assert!(
        resolved.contains("stiffness_nm_per_rad: 20000.0"),
        "{resolved}"
    );

    let schema = ptolife(&["schema"]);
    let schema: serde_json::Value = serde_json::from_slice(&schema.stdout).unwrap();
    assert!(schema["properties"]["driveline"].is_object(), "{schema}");

    let list = String::from_utf8(ptolife(&["presets"]).stdout).unwrap();
    for name in [
        "paper-table5",
        "shao2022",
        "shao2022-reduced",
        "table5",
        "diesel-6cyl",
    ] {
        assert!(list.contains(name), "{list}");
    }
    let shown = ptolife(&["presets", "show", "table5"]);
    let modes: Vec<serde_yaml::Value> = serde_yaml::from_slice(&shown.stdout).unwrap();
    assert_eq!(modes.len(), 24);
    assert_eq!(
        ptolife(&["presets", "show", "nothing"]).status.code(),
        Some(2)
    );
    for command in [&["--help"][..], &["run", "--help"], &["validate", "--help"]] {
        assert!(ptolife(command).status.success());
    }
}

#[test]
fn the_example_pipelines_validate() {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("pipeline/examples");
    for name in [
        "paper-table5",
        "paper-validation",
        "stiffer-clutch",
        "wider-540-pair",
    ] {
        let file = examples.join(format!("{name}.yaml"));
        let result = ptolife(&["validate", file.to_str().unwrap()]);
        assert!(
            result.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&result.stderr)
        );
    }
}

#[test]
fn the_rainflow_command_counts_the_astm_example_and_refuses_bad_columns() {
    let dir = scratch("rainflow");
    let csv = dir.join("series.csv");
    std::fs::write(
        &csv,
        "t,load\n0,-2\n1,1\n2,-3\n3,5\n4,-1\n5,3\n6,-4\n7,4\n8,-2\n",
    )
    .unwrap();
    for method in ["astm", "four-point"] {
        let result = ptolife(&[
            "rainflow",
            csv.to_str().unwrap(),
            "--column",
            "load",
            "--method",
            method,
        ]);
        assert!(
            result.status.success(),
            "{}",
            String::from_utf8_lossy(&result.stderr)
        );
        let text = String::from_utf8(result.stdout).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("range,mean,count,start,end"));
        // ASTM E1049 §5.4.4: ranges 3, 4, 6, 8, 9 with counts 0.5, 1.5, 0.5, 1.0, 0.5.
        let mut totals = std::collections::BTreeMap::new();
        for line in lines {
            let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            *totals.entry(f[0] as i64).or_insert(0.0) += f[2];
            assert!(f[3] < f[4], "{line}");
        }
        let expected: std::collections::BTreeMap<i64, f64> =
            [(3, 0.5), (4, 1.5), (6, 0.5), (8, 1.0), (9, 0.5)]
                .into_iter()
                .collect();
        assert_eq!(totals, expected, "{method}");
    }
    std::fs::write(dir.join("bad.csv"), "load\n1\nNaN\n2\n").unwrap();
    for (file, column, expected) in [
        (
            "series.csv",
            "force",
            "no column `force`; the columns are `t`, `load`",
        ),
        ("bad.csv", "load", "row 2"),
        ("none.csv", "load", "none.csv"),
    ] {
        let result = ptolife(&[
            "rainflow",
            dir.join(file).to_str().unwrap(),
            "--column",
            column,
        ]);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{file}: {stderr}");
        assert!(stderr.contains(expected), "{file}: {stderr}");
        assert!(result.stdout.is_empty());
    }
}

#[test]
fn a_run_states_its_cases_and_their_cost_before_it_starts() {
    let (file, _) = pipeline_file("cost", SHORT);
    let result = ptolife(&["run", file.to_str().unwrap()]);
    assert!(result.status.success());
    // One mode, 0.1 s + 0.2 s: 18 000 steps of 1/60 000 s plus the mesh jumps, at 1.0 µs each
    // 0.02 s.
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(
        stderr.starts_with("1 case (0.3 s of driveline time), about 0.0 s of CPU"),
        "{stderr}"
    );
}

#[test]
fn the_plan_command_lists_the_cases_their_shards_and_the_plans_hash() {
    let (file, _) = pipeline_file(
        "plan",
        &SHORT.replace(
            "only: [pto1000-g06]",
            "only: [pto1000-g06, pto540-g01, pto540-g12]",
        ),
    );
    let result = ptolife(&["plan", file.to_str().unwrap(), "--json", "--shards", "2"]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let plan: serde_json::Value = serde_json::from_slice(&result.stdout).unwrap();
    // The hash is the sha256 of the resolved plan `validate` prints.
    let validate = ptolife(&["validate", file.to_str().unwrap()]);
    let resolved = String::from_utf8(validate.stdout).unwrap();
    assert_eq!(
        plan["hash"].as_str().unwrap(),
        ptolife::pipeline::shard::plan_hash(&resolved)
    );
    let cases = plan["cases"].as_array().unwrap();
    let ids: Vec<&str> = cases.iter().map(|c| c["id"].as_str().unwrap()).collect();
    assert_eq!(ids, ["pto540-g01/0", "pto540-g12/0", "pto1000-g06/0"]);
    // Three cases of about equal cost over two shards: two in one, one in the other.
    let mut per_shard = [0; 2];
    for c in cases {
        per_shard[c["shard"].as_u64().unwrap() as usize] += 1;
    }
    per_shard.sort_unstable();
    assert_eq!(per_shard, [1, 2]);
    let bad = ptolife(&["plan", file.to_str().unwrap(), "--shards", "0"]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn geometry_and_steps_that_cannot_run_exit_2_naming_the_cause_and_a_step_that_works() {
    let refused = |name: &str, text: &str, expected: &[&str]| {
        let (file, out) = pipeline_file(name, text);
        let result = ptolife(&["run", file.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&result.stderr).into_owned();
        assert_eq!(result.status.code(), Some(2), "{name}: {stderr}");
        for text in expected {
            assert!(
                stderr.contains(text),
                "{name}: expected {text:?} in {stderr}"
            );
        }
        assert!(!out.exists(), "{name}");
        stderr
    };
    let with_gears = |gears: &str| {
        format!(
            "name: g\noutput: OUT\ndriveline:\n  preset: shao2022\n  gears: {gears}\n\
             drive_modes: {{ preset: table5, only: [pto1000-g06] }}\n\
             simulation: {{ duration_s: 0.2, warmup_s: 0.1 }}\nrerun: off\n"
        )
    };
    // A gear 1 of 1000 teeth, which once diverged 33 µs in: far from the 189 mm its mesh
    // states.
    refused(
        "gear-1000-teeth",
        &with_gears("[{teeth: 1000}]"),
        &[
            "driveline.meshes[0].centre_distance_mm",
            "no profile shift brings them closer",
            "2398.500 mm",
        ],
    );
    // The face width of 0.001 mm: pair 2-4 would deflect 0.22 m before it moved.
    refused(
        "face-width",
        &with_gears("[{}, {face_width_mm: 0.001}]"),
        &["pair 2-4 deflects 2.220e-1 m", "face widths"],
    );
    // Five steps per 6000 Hz sample: 33 µs against the 24 µs the supports' damping allows.
    let coarse = "name: coarse\noutput: OUT\ndrive_modes: { preset: table5, only: [pto540-g06] }\n\
                  simulation: { duration_s: 0.2, warmup_s: 0.1, steps_per_sample: 5 }\nrerun: off\n";
    let stderr = refused(
        "coarse-step",
        coarse,
        &[
            "simulation.steps_per_sample: a step of 33.333 µs",
            "needs a step below 24.2",
            "gear5 vertical",
        ],
    );
    // The step it names runs.
    let needed = stderr
        .split("`steps_per_sample: ")
        .nth(1)
        .and_then(|rest| rest.split('`').next())
        .expect("a step that works");
    assert_eq!(needed, "10");
    let (file, out) = pipeline_file(
        "coarse-step-fixed",
        &coarse.replace(
            "steps_per_sample: 5",
            &format!("steps_per_sample: {needed}"),
        ),
    );
    let result = ptolife(&["run", file.to_str().unwrap()]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    assert!(out.join("summary.csv").exists());
}
