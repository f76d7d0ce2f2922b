//! One drive mode of the 17-DOF `shao2022` model (1000 position, group 6, `diesel-6cyl` firing
//! pulses): 1 s warm-up plus 10 s analysed at 6000 Hz output, 10 RK4 steps per sample, on one
//! thread.
//!
//! The mode goes through the plan as a user's `stages: [simulate]` run does: the plan is resolved
//! once, outside the timing, and each iteration builds the mode's chain and collects its signals.
//! Two variants: instantaneous output samples (the simulate stage alone, as the issue-2 target was
//! set), and the pipeline's default output, the accelerations through the acquisition's
//! anti-aliasing filter on a 30 kHz fine grid.

use criterion::{criterion_group, criterion_main, Criterion};
use ptolife_pipeline::run::{ModeChain, OutputSignals};
use ptolife_pipeline::Plan;
use std::hint::black_box;
use std::time::Duration;

/// Group 6 of the 1000 position after a 1 s warm-up, with the extra `simulation` settings.
fn group6_plan(simulation: &str) -> Plan {
    let text = format!(
        "name: simulate-bench\n\
         driveline: {{preset: shao2022}}\n\
         drive_modes: {{preset: table5, only: [pto1000-g06]}}\n\
         simulation: {{warmup_s: 1{simulation}}}\n\
         stages: [simulate]\n\
         rerun: off\n"
    );
    Plan::from_yaml("simulate-bench.yaml", &text).expect("a valid pipeline")
}

/// The number of output samples of one run of the plan's only mode.
fn simulate(plan: &Plan) -> usize {
    let planned = &plan.modes[0];
    ModeChain::new(plan, planned, 0, &planned.mode.id, OutputSignals::Every)
        .and_then(ModeChain::collect_signals)
        .expect("the mode runs")
        .len()
}

fn simulate_group6(c: &mut Criterion) {
    let instantaneous = group6_plan(", anti_aliasing: off");
    let anti_aliased = group6_plan("");
    let mut group = c.benchmark_group("simulate");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    group.bench_function("shao2022_pto1000_g06_1s_warmup_10s", |b| {
        b.iter(|| black_box(simulate(&instantaneous)))
    });
    group.bench_function("shao2022_pto1000_g06_1s_warmup_10s_anti_aliased", |b| {
        b.iter(|| black_box(simulate(&anti_aliased)))
    });
    group.finish();
}

criterion_group!(benches, simulate_group6);
criterion_main!(benches);
