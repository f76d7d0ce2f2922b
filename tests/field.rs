//! End-to-end tests of field loads: the rotary tiller's blade passing and soil
//! component, the governor under every load kind, a measured record played back with its load
//! spectra, streaming invariance of a minute-long run, Monte Carlo realizations, and bad records.

use crate::cli::{f64s, pipeline_file, ptolife, read_csv, scratch, strings};
use polars::prelude::*;
use ptolife::load_spectra::{RotaryTiller, RotaryTillerLoad};
use ptolife::stages::dynamics::speed::rad_per_s_to_rpm;
use ptolife::stages::statistics::welch_psd;
use std::path::{Path, PathBuf};

pub(crate) fn read_parquet(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap())
        .finish()
        .unwrap()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn std(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
}

pub(crate) fn run_ok(args: &[&str]) -> String {
    let result = ptolife(args);
    assert!(
        result.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&result.stderr)
    );
    String::from_utf8_lossy(&result.stdout).into_owned()
}

const TILLER: &str = "name: tiller\noutput: OUT\ndriveline: { preset: shao2022 }\n\
drive_modes:\n  - { id: till-540, gear_position: pto540, pto_speed_rpm: 540, pto_torque_nm: 1000 }\n\
excitation:\n  load: { kind: rotary_tiller }\n";

#[test]
fn a_rotary_tiller_shows_its_blade_passing_and_the_configured_soil_std() {
    // 2 kHz output with 30 steps each: the default 60 kHz integration, a third of the samples.
    let (file, out) = pipeline_file(
        "tiller-spectrum",
        &format!(
            "{TILLER}simulation: {{ duration_s: 60, warmup_s: 3, sample_rate_hz: 2000, steps_per_sample: 30 }}\noutputs: {{ signals: full }}\nstages: [simulate]\n"
        ),
    );
    run_ok(&["run", file.to_str().unwrap()]);
    let signals = read_parquet(&out.join("signals/till-540.parquet"));
    let torque = f64s(&signals, "load_torque_nm");
    let angle = f64s(&signals, "load.angle_rad");
    let speed = f64s(&signals, "load.speed_rad_per_s");
    // The governor holds the mean PTO speed within 0.5 % of 540 r/min under the tiller.
    let rpm = rad_per_s_to_rpm(mean(&speed));
    assert!((rpm / 540.0 - 1.0).abs() < 0.005, "{rpm} r/min");
    // The soil component is what is left of the torque without the impacts at the PTO angle.
    let tiller = RotaryTiller::default();
    let impacts = RotaryTillerLoad::new(tiller, 1000.0, 0);
    let soil: Vec<f64> = torque
        .iter()
        .zip(&angle)
        .map(|(t, a)| t - impacts.impacts_nm(*a))
        .collect();
    // The standard error of an Ornstein–Uhlenbeck process's std over T = 60 s with
    // τ = 1/(2π·5 Hz) is sqrt(τ/(2T)) = 1.6 %: 5 % is three of them.
    let configured = tiller.soil_std_ratio * 1000.0;
    assert!(
        (std(&soil) / configured - 1.0).abs() < 0.05,
        "soil std {} N·m against {configured}",
        std(&soil)
    );
    assert!(mean(&soil).abs() < 0.1 * configured, "{}", mean(&soil));
    // The torque spectrum peaks at the blade passing frequency of the actual mean speed, and
    // the peak stands far above the band around it.
    let blade_hz = tiller.blade_passing_hz(rpm);
    let psd = welch_psd(&torque, 2000.0, 8192).unwrap();
    let resolution = 2000.0 / 8192.0;
    let peak = psd.peak_in(100.0, 400.0).unwrap();
    assert!(
        (peak - blade_hz).abs() <= 2.0 * resolution,
        "peak {peak} Hz, blades {blade_hz} Hz"
    );
    let mut band: Vec<f64> = psd
        .frequency_hz
        .iter()
        .zip(&psd.density)
        .filter(|(f, _)| (100.0..=400.0).contains(*f))
        .map(|(_, d)| *d)
        .collect();
    band.sort_by(f64::total_cmp);
    let at_peak = band[band.len() - 1];
    eprintln!(
        "tiller: mean speed {rpm:.2} r/min, soil std {:.1} N·m (configured {configured}), \
         torque PSD peak {peak:.2} Hz (blade passing {blade_hz:.2} Hz), {:.0}× the band median",
        std(&soil),
        at_peak / band[band.len() / 2]
    );
    assert!(
        at_peak > 100.0 * band[band.len() / 2],
        "{at_peak} vs median {}",
        band[band.len() / 2]
    );
}

#[test]
fn under_the_constant_load_the_governor_holds_every_modes_mean_speed() {
    // The default sweep's simulation (the same integration as with every stage), every 10th
    // sample written.
    let (file, out) = pipeline_file(
        "governor",
        "name: governor\noutput: OUT\ndriveline: { preset: shao2022 }\n\
         drive_modes: { preset: table5 }\noutputs: { signals: decimated }\n\
         stages: [simulate]\nrerun: off\n",
    );
    run_ok(&["run", file.to_str().unwrap()]);
    let summary = read_csv(&out.join("summary.csv"));
    for (id, nominal) in strings(&summary, "mode_id")
        .iter()
        .zip(f64s(&summary, "pto_speed_rpm"))
    {
        let signals = read_parquet(&out.join(format!("signals/{id}.parquet")));
        let rpm = rad_per_s_to_rpm(mean(&f64s(&signals, "load.speed_rad_per_s")));
        assert!((rpm / nominal - 1.0).abs() < 0.005, "{id}: {rpm} r/min");
    }
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("pipeline/examples")
        .join(name)
}

#[test]
fn the_field_example_plays_its_record_and_writes_the_spectra() {
    let out = scratch("field-example").join("out");
    let stdout = run_ok(&[
        "run",
        example("field-rotary-tiller.yaml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(stdout.contains("tillage-540"), "{stdout}");
    // The mode carries the record's mean torque and speed.
    let record = ptolife::reports::read_columns(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("load_spectra/data/rotary-tiller-540-synthetic.csv"),
        &["pto_torque_nm", "pto_speed_rpm"],
    )
    .unwrap();
    let summary = read_csv(&out.join("summary.csv"));
    let record_torque = mean(&record[0]);
    let record_rpm = mean(&record[1]);
    // 1e-4: the plan's mean is time-weighted with the closing interval, this one is plain.
    assert!((f64s(&summary, "pto_torque_nm")[0] / record_torque - 1.0).abs() < 1e-4);
    assert!((f64s(&summary, "pto_speed_rpm")[0] / record_rpm - 1.0).abs() < 1e-4);
    // The governor follows the record's speed: mean within 0.5 % (decimated signals suffice for
    // a mean).
    let signals = read_parquet(&out.join("signals/tillage-540.parquet"));
    assert_eq!(signals.height(), 60 * 600);
    let rpm = rad_per_s_to_rpm(mean(&f64s(&signals, "load.speed_rad_per_s")));
    assert!(
        (rpm / record_rpm - 1.0).abs() < 0.005,
        "{rpm} vs {record_rpm}"
    );
    eprintln!("measured: mean PTO speed {rpm:.3} r/min against the record's {record_rpm:.3}");

    let spectra = read_parquet(&out.join("spectra/tillage-540.parquet"));
    let kind = strings(&spectra, "spectrum");
    let signal = strings(&spectra, "signal");
    let value = f64s(&spectra, "value");
    let rows = |k: &str, s: &str| -> Vec<usize> {
        (0..kind.len())
            .filter(|&i| kind[i] == k && signal[i] == s)
            .collect()
    };
    // Time at level: every output sample once, 60 s in all, for torque and mesh force.
    for s in ["load_torque_nm", "mesh1-3.force_n"] {
        let total: f64 = rows("time_at_level", s).iter().map(|&i| value[i]).sum();
        assert!((total - 60.0).abs() < 1e-9, "{s}: {total} s");
    }
    // The torque's rainflow matrix: the record's fluctuation gives thousands of cycles.
    let from_to: f64 = rows("rainflow_from_to", "load_torque_nm")
        .iter()
        .map(|&i| value[i])
        .sum();
    assert!(from_to > 1000.0, "{from_to}");
    // The cumulative stress spectrum of each gear's worst tooth falls with the level and starts
    // at that tooth's cycle count in damage.csv.
    let damage = read_csv(&out.join("damage.csv"));
    let (gears, failures, cycles) = (
        strings(&damage, "gear"),
        strings(&damage, "failure_mode"),
        f64s(&damage, "cycles"),
    );
    for j in 0..gears.len() {
        let rows = rows(
            "cumulative_stress",
            &format!("{}.{}", gears[j], failures[j]),
        );
        assert_eq!(rows.len(), 65);
        let counts: Vec<f64> = rows.iter().map(|&i| value[i]).collect();
        assert!(counts.windows(2).all(|w| w[1] <= w[0]), "{counts:?}");
        assert_eq!(counts[0], cycles[j], "{} {}", gears[j], failures[j]);
        assert!(counts[64] >= 0.5, "the top level holds the largest cycle");
    }
}

fn tiller_run(name: &str, extra: &str) -> PathBuf {
    let (file, out) = pipeline_file(
        name,
        &format!(
            "{TILLER}{extra}fatigue:\n  duty_cycle: {{ hours: {{ till-540: 2000 }} }}\nstages: [simulate, mesh_force, tooth_stress, rainflow, damage]\n"
        ),
    );
    run_ok(&["run", file.to_str().unwrap()]);
    out
}

#[test]
fn a_minute_of_tillage_gives_identical_damage_and_cycles_in_any_blocks() {
    let runs: Vec<PathBuf> = ["60", "1", "7.3"]
        .iter()
        .map(|block| {
            tiller_run(
                &format!("blocks-{block}"),
                &format!(
                    "simulation: {{ duration_s: 60, warmup_s: 3, block_s: {block} }}\noutputs: {{ signals: off }}\n"
                ),
            )
        })
        .collect();
    for file in [
        "damage.csv",
        "duty_cycle.csv",
        "cycles/till-540.parquet",
        "spectra/till-540.parquet",
    ] {
        let first = std::fs::read(runs[0].join(file)).unwrap();
        for other in &runs[1..] {
            assert!(
                std::fs::read(other.join(file)).unwrap() == first,
                "{file} differs in {}",
                other.display()
            );
        }
    }
    let cycles = read_parquet(&runs[0].join("cycles/till-540.parquet"));
    assert!(cycles.height() > 100_000, "{}", cycles.height());
    assert!(!runs[0].join("signals").exists());
}

#[test]
fn realizations_differ_and_a_seed_repeats_bit_for_bit() {
    let extra = |seed: u32| {
        format!(
            "simulation: {{ duration_s: 4, warmup_s: 3, seed: {seed}, realizations: 3 }}\noutputs: {{ signals: off }}\n"
        )
    };
    let a = tiller_run("mc-a", &extra(1));
    let again = tiller_run("mc-again", &extra(1));
    let other = tiller_run("mc-other", &extra(2));
    let bytes = |dir: &Path| std::fs::read(dir.join("damage.csv")).unwrap();
    assert_eq!(bytes(&a), bytes(&again));
    let damage = read_csv(&a.join("damage.csv"));
    let realizations = damage.column("realizations").unwrap().i64().unwrap();
    assert!(realizations.into_no_null_iter().all(|n| n == 3));
    let (p05, mean, p95) = (
        f64s(&damage, "damage_per_hour_p05"),
        f64s(&damage, "damage_per_hour_mean"),
        f64s(&damage, "damage_per_hour_p95"),
    );
    for i in 0..damage.height() {
        // Each realization draws its own soil: the damage spreads.
        assert!(p05[i] < p95[i], "row {i}: {} ≥ {}", p05[i], p95[i]);
        assert!(p05[i] <= mean[i] && mean[i] <= p95[i], "row {i}");
    }
    let first = f64s(&damage, "damage_per_hour");
    let second = f64s(&read_csv(&other.join("damage.csv")), "damage_per_hour");
    assert!(first.iter().zip(&second).all(|(x, y)| x != y));
}

/// A small record, `rows` as CSV lines after the header `t,torque,speed`.
fn record(dir: &Path, name: &str, rows: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, format!("# test record\nt,torque,speed\n{rows}")).unwrap();
    path
}

fn measured_pipeline(file: &Path, torque: &str, unit: &str, extra: &str) -> String {
    format!(
        "name: measured\ndriveline: {{ preset: shao2022 }}\n\
         drive_modes:\n  - {{ id: field, gear_position: pto540, pto_speed_rpm: 540, pto_torque_nm: 1000 }}\n\
         excitation:\n  load:\n    kind: measured\n    file: {}\n    time: {{ column: t, unit: s }}\n    \
         torque: {{ column: {torque}, unit: {unit} }}\n    speed: {{ column: speed, unit: rpm }}\n{extra}\
         stages: [simulate]\n",
        file.display()
    )
}

#[test]
fn bad_records_and_runs_too_long_to_keep_exit_2_naming_what_is_wrong() {
    let dir = scratch("bad-records");
    let good = "0,1000,540\n0.001,1010,541\n0.002,990,539\n";
    let cases = [
        ("missing.csv", good, "force", "N·m", "no column `force`"),
        (
            "backwards.csv",
            "0,1000,540\n0.002,1000,540\n0.001,1000,540\n",
            "torque",
            "N·m",
            "column `t`, row 3",
        ),
        (
            "nan.csv",
            "0,1000,540\n0.001,NaN,540\n0.002,1000,540\n",
            "torque",
            "N·m",
            "column `torque`, row 2",
        ),
        (
            "reverse.csv",
            "0,1000,540\n0.001,1000,-5\n0.002,1000,540\n",
            "torque",
            "N·m",
            "column `speed`, row 2",
        ),
        (
            "unit.csv",
            good,
            "torque",
            "kgf",
            "excitation.load.torque.unit: unit `kgf`",
        ),
        (
            "single.csv",
            "0,1000,540\n",
            "torque",
            "N·m",
            "at least two samples",
        ),
        // The absurd sample: refused at its row with its value, not a singular matrix.
        (
            "absurd.csv",
            "0,1000,540\n0.001,1e300,540\n0.002,1000,540\n",
            "torque",
            "N·m",
            "column `torque`, row 2: expected a torque within ±1e5 N·m",
        ),
        // In the file's unit: 150 kN·m is beyond the bound, and is named as the file has it.
        (
            "kilo.csv",
            "0,1,540\n0.001,150,540\n0.002,1,540\n",
            "torque",
            "kN·m",
            "got 150000 N·m (the file's 150 kN·m)",
        ),
        (
            "fast.csv",
            "0,1000,540\n0.001,1000,54000\n0.002,1000,540\n",
            "torque",
            "N·m",
            "column `speed`, row 2: expected a speed from 0",
        ),
        (
            "time.csv",
            "0,1000,540\n0.001,1000,540\n1e300,1000,540\n",
            "torque",
            "N·m",
            "column `t`, row 3: expected a time within",
        ),
    ];
    for (name, rows, torque, unit, expected) in cases {
        let file = record(&dir, name, rows);
        let pipeline = dir.join(format!("{name}.yaml"));
        std::fs::write(&pipeline, measured_pipeline(&file, torque, unit, "")).unwrap();
        let result = ptolife(&["validate", pipeline.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{name}: {stderr}");
        assert!(stderr.contains(expected), "{name}: {stderr}");
        if name != "unit.csv" {
            assert!(stderr.contains(name), "{name}: the file is named: {stderr}");
        }
    }
    // A good record: CSV and Parquet resolve to the same mode, its mean torque and speed.
    let csv = record(&dir, "good.csv", good);
    let parquet = dir.join("good.parquet");
    let mut frame = df!("t" => [0.0, 0.001, 0.002], "torque" => [1000.0, 1010.0, 990.0], "speed" => [540.0, 541.0, 539.0]).unwrap();
    ParquetWriter::new(std::fs::File::create(&parquet).unwrap())
        .finish(&mut frame)
        .unwrap();
    let resolved: Vec<String> = [&csv, &parquet]
        .iter()
        .map(|file| {
            let pipeline = dir.join("good.yaml");
            std::fs::write(&pipeline, measured_pipeline(file, "torque", "N·m", "")).unwrap();
            let text = run_ok(&["validate", pipeline.to_str().unwrap()]);
            let at = text.find("pto_torque_nm").unwrap();
            text[at..at + 40].lines().next().unwrap().to_string()
        })
        .collect();
    assert_eq!(resolved[0], resolved[1]);
    // Time-weighted over the period: trapezoids 1005 and 1000, the closing interval 995: 1000.
    assert!(resolved[0].contains("1000"), "{}", resolved[0]);
    // A record played once must cover the run.
    let pipeline = dir.join("short.yaml");
    std::fs::write(
        &pipeline,
        measured_pipeline(&csv, "torque", "N·m", "    length: truncate\n"),
    )
    .unwrap();
    let result = ptolife(&["validate", pipeline.to_str().unwrap()]);
    assert_eq!(result.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&result.stderr).contains("excitation.load.length"));
    // An hour keeps neither every signal nor every cycle; Monte Carlo needs a random load.
    for (extra, expected) in [
        (
            "simulation: { duration_s: 3600 }\noutputs: { signals: full }\n",
            "outputs.signals: `full` would write",
        ),
        (
            "simulation: { duration_s: 3600 }\noutputs: { signals: off, cycles: all }\n",
            "outputs.cycles",
        ),
        (
            "simulation: { realizations: 2 }\n",
            "simulation.realizations",
        ),
    ] {
        let pipeline = dir.join("long.yaml");
        std::fs::write(
            &pipeline,
            measured_pipeline(&csv, "torque", "N·m", "")
                .replace("stages:", &format!("{extra}stages:")),
        )
        .unwrap();
        let result = ptolife(&["validate", pipeline.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{extra}: {stderr}");
        assert!(stderr.contains(expected), "{extra}: {stderr}");
    }
}
