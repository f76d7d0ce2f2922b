//! The build itself: what the README's two commands compile.

use std::collections::BTreeMap;
use std::process::Command;

/// Each package of the workspace's dependency graph for this machine's target, with the features
/// cargo resolves for it with or without the dev-dependencies.
fn features(with_dev: bool) -> BTreeMap<String, String> {
    let edges = if with_dev {
        "normal,build,dev"
    } else {
        "normal,build"
    };
    let out = Command::new(env!("CARGO"))
        .args(["tree", "--offline", "--workspace", "--prefix", "none"])
        .args(["-e", edges, "-f", "{p}|{f}"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .filter_map(|l| {
            let (package, features) = l.trim_end_matches(" (*)").split_once('|')?;
            Some((package.to_string(), features.to_string()))
        })
        .collect()
}

/// `cargo run --release` builds without the dev-dependencies, `cargo test --release` with them;
/// a dependency whose features differ between the two is compiled twice, and polars and rerun
/// take most of the 40 minutes of a first build. (A dev-dependency on `tempfile` once turned on
/// features of `rustix`, under both.)
#[test]
fn the_test_build_reuses_every_dependency_build_of_the_binary() {
    let (binary, tests) = (features(false), features(true));
    let differing: Vec<String> = binary
        .iter()
        .filter(|(package, f)| tests.get(*package).is_some_and(|g| g != *f))
        .map(|(package, f)| format!("{package}: [{f}] vs [{}]", tests[package]))
        .collect();
    assert!(
        binary.len() > 100,
        "the graph has {} packages",
        binary.len()
    );
    assert!(differing.is_empty(), "features differ: {differing:#?}");
}
