//! What the Rerun recording adds to the default run (docs/performance.md): the embedded
//! `paper-table5` pipeline run alternately without (`rerun: off`) and with its recording, `N`
//! times each (default 3), all cores; prints each run's wall time, the medians, their ratio and
//! the recording's size.
//!
//! `cargo run --release --example recording_overhead [N]`

use ptolife::pipeline::plan::Plan;
use ptolife::pipeline::presets;
use ptolife::pipeline::run::{run, RunOptions};
use ptolife::stages::statistics::SummaryStatistics;
use std::time::Instant;

/// The median of `x`, which has at least one value.
fn median(x: Vec<f64>) -> f64 {
    SummaryStatistics::of(&x).expect("at least one run").median
}

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .map(|n| n.parse().expect("N is a count"))
        .unwrap_or(3);
    let text = presets::pipeline_text("paper-table5").expect("the default pipeline is embedded");
    let with = Plan::from_yaml("preset paper-table5", text).expect("the default resolves");
    let without = Plan::from_yaml(
        "preset paper-table5, rerun: off",
        &format!("{text}\nrerun: off\n").replace("rerun: { save: recording.rrd }\n", ""),
    )
    .expect("the default resolves without its recording");
    assert!(with.recording.is_some() && without.recording.is_none());
    let out = std::env::temp_dir().join("ptolife-recording-overhead");
    let mut times = [Vec::new(), Vec::new()];
    for i in 0..runs {
        for (k, plan) in [&without, &with].into_iter().enumerate() {
            let options = RunOptions {
                output: Some(out.join(if k == 0 { "off" } else { "on" })),
                ..RunOptions::default()
            };
            let started = Instant::now();
            run(plan, &options).expect("the default run succeeds");
            let s = started.elapsed().as_secs_f64();
            println!(
                "run {i}: {} {s:.2} s",
                if k == 0 {
                    "without recording"
                } else {
                    "with recording   "
                }
            );
            times[k].push(s);
        }
    }
    let [off, on] = times.map(median);
    let bytes = std::fs::metadata(out.join("on/recording.rrd"))
        .expect("the recording is written")
        .len();
    println!(
        "median without {off:.2} s, with {on:.2} s: ratio {:.3} (target ≤ 1.20); recording.rrd {:.1} MB at decimation {}",
        on / off,
        bytes as f64 * 1e-6,
        with.recording.as_ref().map_or(0, |r| r.decimation)
    );
    std::fs::remove_dir_all(&out).expect("the scratch folder is removable");
}
