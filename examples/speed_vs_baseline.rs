//! This build's `ptolife` against a baseline binary (the previous commit's, built in a worktree),
//! back to back: this machine's speed drifts by up to 2× within the hour, so only ratios of
//! alternating runs mean anything. Two cases, each run as a whole process, `N` times per binary
//! (default 3), alternating:
//!
//! - the default sweep, `ptolife run` (the embedded `paper-table5`, everything it writes);
//! - one drive mode of the 17-DOF model, 1 s warm-up + 10 s at 6 kHz, `stages: [simulate,
//!   mesh_force]`, no signals and no recording: the real-time factor of the dynamics.
//!
//! Prints each run's wall time, the medians, the ratios (this build / baseline) and the single
//! case's real-time factor.
//!
//! ```text
//! git worktree add /tmp/base HEAD~1 && (cd /tmp/base && cargo build --release)
//! cargo run --release --example speed_vs_baseline -- /tmp/base/target/release/ptolife [N]
//! ```

use ptolife::stages::statistics::SummaryStatistics;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// The single case: group 6 of the 1000 position, 11 s simulated.
const SINGLE_CASE: &str = "name: single-case\n\
    driveline: { preset: shao2022 }\n\
    drive_modes: { preset: table5, only: [pto1000-g06] }\n\
    simulation: { duration_s: 10, warmup_s: 1 }\n\
    outputs: { signals: off }\n\
    stages: [simulate, mesh_force]\n\
    rerun: off\n";

/// Simulated seconds of the single case, warm-up included.
const SINGLE_CASE_SIMULATED_S: f64 = 11.0;

/// The median of `x`, which has at least one value.
fn median(x: Vec<f64>) -> f64 {
    SummaryStatistics::of(&x).expect("at least one run").median
}

/// The wall time of `binary run [pipeline] --out out`, which must succeed.
fn wall_s(binary: &Path, pipeline: Option<&Path>, out: &Path) -> f64 {
    let mut command = Command::new(binary);
    command.arg("run");
    command.args(pipeline);
    command.arg("--out").arg(out);
    let started = Instant::now();
    let done = command.output().expect("the binary starts");
    let s = started.elapsed().as_secs_f64();
    assert!(
        done.status.success(),
        "{} failed: {}",
        binary.display(),
        String::from_utf8_lossy(&done.stderr)
    );
    s
}

fn main() {
    let mut args = std::env::args().skip(1);
    let baseline = PathBuf::from(
        args.next()
            .expect("usage: speed_vs_baseline BASELINE_PTOLIFE [N]"),
    );
    let runs: usize = args
        .next()
        .map(|n| n.parse().expect("N is a count"))
        .unwrap_or(3);
    // target/release/examples/speed_vs_baseline → target/release/ptolife
    let this = std::env::current_exe()
        .expect("the example knows where it is")
        .parent()
        .and_then(Path::parent)
        .expect("the example lies in target/<profile>/examples")
        .join("ptolife");
    assert!(
        this.exists(),
        "{} is missing: `cargo build --release` first",
        this.display()
    );
    let scratch = std::env::temp_dir().join(format!("ptolife-speed-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("a scratch folder");
    let single = scratch.join("single-case.yaml");
    std::fs::write(&single, SINGLE_CASE).expect("the single case is written");
    let cases: [(&str, Option<&Path>); 2] = [
        ("default sweep", None),
        ("17-DOF single case", Some(&single)),
    ];
    for (name, pipeline) in cases {
        let mut times = [Vec::new(), Vec::new()];
        for i in 0..runs {
            for (k, binary) in [&baseline, &this].into_iter().enumerate() {
                let s = wall_s(binary, pipeline, &scratch.join(format!("out-{k}")));
                println!(
                    "{name}, run {i}, {}: {s:.3} s",
                    ["baseline", "this build"][k]
                );
                times[k].push(s);
            }
        }
        let ratios: Vec<f64> = times[1].iter().zip(&times[0]).map(|(a, b)| a / b).collect();
        let [before, after] = times.map(median);
        println!(
            "{name}: medians {before:.3} s (baseline) and {after:.3} s (this build); \
             ratio of the medians {:.3}, median of the pairs' ratios {:.3}",
            after / before,
            median(ratios)
        );
        if pipeline.is_some() {
            println!(
                "{name}: real-time factor {:.1} (baseline {:.1}), whole process",
                SINGLE_CASE_SIMULATED_S / after,
                SINGLE_CASE_SIMULATED_S / before
            );
        }
    }
    std::fs::remove_dir_all(&scratch).expect("the scratch folder is removed");
}
