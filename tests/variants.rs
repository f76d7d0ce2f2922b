//! End-to-end tests of design variants in one pipeline (`variants:`): per-variant folders, the
//! comparison against the first variant, and a bad variant refused before anything runs.

use crate::cli::{f64s, pipeline_file, ptolife, read_csv, strings};
use std::path::Path;

/// Groups 1 and 12 of the 540 position, 1 s after 0.5 s: gear 1 is the engaged pinion.
const TWO_MODES: &str = "name: variants\noutput: OUT\ndriveline: { preset: shao2022 }\n\
drive_modes: { preset: table5, only: [pto540-g01, pto540-g12] }\n\
simulation: { duration_s: 1, warmup_s: 0.5 }\n\
fatigue: { required_life_h: 2000, duty_cycle: { preset: uniform } }\n\
stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]\nrerun: off\nvariants:\n";

fn run_ok(file: &Path) {
    let result = ptolife(&["run", file.to_str().unwrap()]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
}

#[test]
fn a_variant_equal_to_the_first_gives_the_same_outputs_and_no_change() {
    // The second variant states the preset's own clutch stiffness.
    let (file, out) = pipeline_file(
        "variants-equal",
        &format!(
            "{TWO_MODES}  a: {{}}\n  b: {{ driveline: {{ clutch_stiffness_nm_per_rad: 2.0e4 }} }}\n"
        ),
    );
    run_ok(&file);
    for table in [
        "summary.csv",
        "damage.csv",
        "duty_cycle.csv",
        "rating.csv",
        "cycles/pto540-g01.parquet",
        "cycles/pto540-g12.parquet",
    ] {
        let (a, b) = (
            std::fs::read(out.join("a").join(table)).unwrap(),
            std::fs::read(out.join("b").join(table)).unwrap(),
        );
        assert!(a == b, "{table} differs between the variants");
    }
    let comparison = read_csv(&out.join("comparison.csv"));
    assert_eq!(
        strings(&comparison, "variant"),
        ["a", "a", "a", "a", "b", "b", "b", "b"]
    );
    assert!(f64s(&comparison, "life_ratio").iter().all(|&r| r == 1.0));
    assert!(f64s(&comparison, "safety_factor_change")
        .iter()
        .all(|&d| d == 0.0));
    assert!(out.join("comparison.parquet").is_file());
    assert!(out.join("a/report.html").is_file() && out.join("b/report.html").is_file());
    // The study's resolved.yaml runs the same study.
    let resolved = std::fs::read_to_string(out.join("resolved.yaml")).unwrap();
    assert!(resolved.contains("variants:") && resolved.contains("clutch_stiffness_nm_per_rad"));
}

#[test]
fn the_wider_540_pair_raises_gear_1s_contact_life_and_the_report_opens_with_it() {
    let (file, out) = pipeline_file(
        "variants-wider",
        &format!(
            "{TWO_MODES}  baseline: {{}}\n  wider-540:\n    driveline:\n      gears: [{{ face_width_mm: 36 }}, {{}}, {{ face_width_mm: 36 }}]\n"
        ),
    );
    run_ok(&file);
    let comparison = read_csv(&out.join("comparison.csv"));
    let (variant, gear, failure) = (
        strings(&comparison, "variant"),
        strings(&comparison, "gear"),
        strings(&comparison, "failure_mode"),
    );
    let row = (0..variant.len())
        .find(|&i| variant[i] == "wider-540" && gear[i] == "gear1" && failure[i] == "contact")
        .expect("gear 1's contact row of the wider variant");
    let ratio = f64s(&comparison, "life_ratio")[row];
    let safety = f64s(&comparison, "safety_factor")[row];
    let change = f64s(&comparison, "safety_factor_change")[row];
    assert!(ratio > 1.5, "life ratio {ratio}");
    // σH ∝ √(F/b): 36 mm instead of 28 raises the safety factor by √(36/28) = 1.134 when the
    // force stays; the wider, stiffer mesh changes the dynamic force by a few per cent, so the
    // ratio lies between 1.08 and 1.16.
    let before = safety - change;
    assert!(
        (1.08..1.16).contains(&(safety / before)),
        "safety factor {before} → {safety}"
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let verdict = report
        .find("- **wider-540: limiting")
        .expect("a verdict per variant");
    let table = report.find("## Comparison over the duty cycle").unwrap();
    let details = report.find("## Each variant").unwrap();
    assert!(verdict < table && table < details, "{report}");
    assert!(report.contains("[wider-540](wider-540/report.md)"));
}

#[test]
fn a_bad_variant_exits_2_naming_the_variant_the_field_and_the_line_and_writes_nothing() {
    let (file, out) = pipeline_file(
        "variants-bad",
        &format!(
            "{TWO_MODES}  baseline: {{}}\n  wider:\n    driveline:\n      gears: [{{ face_widht_mm: 36 }}]\n"
        ),
    );
    let result = ptolife(&["run", file.to_str().unwrap()]);
    assert_eq!(result.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&result.stderr);
    // Line 13, column 17: the misspelled key, on the variant's `gears:` line (after the 9 lines
    // of TWO_MODES, `baseline`, `wider` and `driveline`).
    assert!(
        stderr.contains("variants-bad.yaml:13:17: variants.wider.driveline.gears[0]")
            && stderr.contains("face_widht_mm"),
        "{stderr}"
    );
    assert!(!out.exists());
}
