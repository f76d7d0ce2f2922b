//! One drive mode of the 17-DOF `shao2022` model (1000 position, group 6, `diesel-6cyl` firing
//! pulses): 1 s warm-up plus 10 s analysed at 6000 Hz output, 10 RK4 steps per sample, on one
//! thread. Target of issue 2: ≤ 0.5 s.
//!
//! Two variants: instantaneous output samples (the simulate stage alone, as the issue-2 target was
//! set), and the pipeline's default output, the accelerations through the acquisition's
//! anti-aliasing filter on a 30 kHz fine grid.

use criterion::{criterion_group, criterion_main, Criterion};
use ptolife_load_spectra::table5;
use ptolife_pipeline::{run_drive_mode, ModeSetup};
use ptolife_stages::dynamics::simulate::SimulationSettings;
use std::hint::black_box;
use std::time::Duration;

fn simulate_group6(c: &mut Criterion) {
    let mode = table5()
        .into_iter()
        .find(|m| m.id == "pto1000-g06")
        .unwrap();
    let anti_aliased = ModeSetup {
        settings: SimulationSettings {
            warmup_s: 1.0,
            ..SimulationSettings::default()
        },
        ..ModeSetup::default()
    };
    let instantaneous = ModeSetup {
        anti_aliasing: None,
        ..anti_aliased.clone()
    };
    let mut group = c.benchmark_group("simulate");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    group.bench_function("shao2022_pto1000_g06_1s_warmup_10s", |b| {
        b.iter(|| black_box(run_drive_mode(&instantaneous, &mode).unwrap().signals.len()))
    });
    group.bench_function("shao2022_pto1000_g06_1s_warmup_10s_anti_aliased", |b| {
        b.iter(|| black_box(run_drive_mode(&anti_aliased, &mode).unwrap().signals.len()))
    });
    group.finish();
}

criterion_group!(benches, simulate_group6);
criterion_main!(benches);
