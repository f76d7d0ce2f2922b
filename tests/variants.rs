//! End-to-end tests of design variants in one pipeline (`variants:`): per-variant folders, the
//! comparison against the first variant, and a bad variant refused before anything runs.

use crate::cli::{f64s, pipeline_file, ptolife, read_csv, strings};
use polars::prelude::DataType::Float64;
use std::path::Path;

/// Groups 1 and 12 of the 540 position, 1 s after 0.5 s: gear 1 is the engaged pinion.
const TWO_MODES: &str = "name: variants\noutput: OUT\ndriveline: { preset: shao2022 }\n\
drive_modes: { preset: table5, only: [pto540-g01, pto540-g12] }\n\
simulation: { duration_s: 1, warmup_s: 0.5 }\n\
fatigue: { required_life_h: 2000, duty_cycle: { preset: uniform } }\n\
stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]\nrerun: off\nvariants:\n";

fn run_ok(file: &Path) {
    crate::field::run_ok(&["run", file.to_str().unwrap()]);
}

#[test]
fn a_variant_equal_to_the_first_gives_the_same_outputs_and_no_change() {
    // The second variant states the preset's own clutch stiffness.
    let (file, out) = pipeline_file(
        "variants-equal",
        &format!(
            "{TWO_MODES}  a: {{}}\n  b: {{ driveline: {{ couplings: [{{ id: clutch, stiffness_nm_per_rad: 2.0e4 }}] }} }}\n"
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
    crate::docs::assert_documented(&out.join("comparison.csv"), "comparison.csv");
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
    // A case gives the same bytes whatever else runs beside it: variant b run alone, from its
    // own resolved.yaml, writes b's tables again.
    let alone = out.with_file_name("b-alone");
    crate::field::run_ok(&[
        "run",
        out.join("b/resolved.yaml").to_str().unwrap(),
        "--out",
        alone.to_str().unwrap(),
    ]);
    for table in [
        "summary.csv",
        "damage.csv",
        "duty_cycle.csv",
        "cycles/pto540-g12.parquet",
    ] {
        let (study, single) = (
            std::fs::read(out.join("b").join(table)).unwrap(),
            std::fs::read(alone.join(table)).unwrap(),
        );
        assert!(
            study == single,
            "{table}: the study's and the single run's differ"
        );
    }
    // The study's resolved.yaml runs the same study.
    let resolved = std::fs::read_to_string(out.join("resolved.yaml")).unwrap();
    assert!(resolved.contains("variants:") && resolved.contains("id: clutch"));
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

/// Group 6 of the 1000 position, 1 s after 0.5 s, with a sensitivity section.
fn sensitivity_pipeline(name: &str, parameters: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    pipeline_file(
        name,
        &format!(
            "name: sens\noutput: OUT\ndriveline: {{ preset: shao2022 }}\n\
             drive_modes: {{ preset: table5, only: [pto1000-g06] }}\n\
             simulation: {{ duration_s: 1, warmup_s: 0.5 }}\n\
             stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]\nrerun: off\n\
             sensitivity:\n{parameters}"
        ),
    )
}

#[test]
fn the_sensitivity_of_the_verdict_is_nil_where_a_parameter_does_not_act_and_follows_the_formula_where_it_does(
) {
    let (file, out) = sensitivity_pipeline(
        "sensitivity",
        "  parameters:\n    - { path: \"driveline.positions[pto540].drags[0].torque_nm\", low: 1, high: 4 }\n\
         \x20   - { path: \"driveline.gears[1].face_width_mm\", low: 24, high: 28 }\n\
         \x20   - { path: fatigue.material.contact, low: 1300, high: 1650, label: flank strength }\n\
         \x20   - { path: fatigue.material.bending, low: 624, high: 1050 }\n\
         \x20   - { path: \"driveline.gears[1].accuracy_grade\", low: 6, high: 8 }\n",
    );
    run_ok(&file);
    let table = read_csv(&out.join("sensitivity.csv"));
    crate::docs::assert_documented(&out.join("sensitivity.csv"), "sensitivity.csv");
    assert_eq!(
        strings(&table, "parameter"),
        [
            "driveline.positions[pto540].drags[0].torque_nm",
            "driveline.gears[1].face_width_mm",
            "fatigue.material.contact",
            "fatigue.material.bending",
            "driveline.gears[1].accuracy_grade"
        ]
    );
    assert_eq!(strings(&table, "label")[2], "flank strength");
    assert_eq!(strings(&table, "label")[3], "fatigue.material.bending");
    // Group 6 of the 1000 position: gear 2 limits.
    assert_eq!(strings(&table, "gear"), ["gear2"; 5]);
    let (life, safety) = (
        f64s(&table, "life_elasticity"),
        f64s(&table, "safety_factor_elasticity"),
    );
    // The idle pair (1-3) drags with 1 to 4 N·m against 784 N·m through the engaged pair: its
    // effect on the engaged mesh force is below a part in a thousand of the torque, so both
    // elasticities are below 1e-2.
    assert!(
        life[0].abs() < 1e-2 && safety[0].abs() < 1e-3,
        "{life:?} {safety:?}"
    );
    // σH ∝ √(F·KHβ/b) at a fixed force, and method C's KHβ − 1 grows with b (F_βy·c_γβ·b/2F):
    // S ∝ b^½/√KHβ has the elasticity 0.5·(1 − (KHβ − 1)/KHβ), 0.39 at the 1000 pair's 1.29.
    // A narrower gear 2 also makes the mesh softer, which changes the dynamic force by a few
    // per cent over this range: 0.25 to 0.45.
    assert!((0.25..0.45).contains(&safety[1]), "{safety:?}");
    assert!(
        life[1] > 2.0,
        "the life rises steeply with the width: {life:?}"
    );
    // S is the factor on every stress that brings the damage at the required life to 1, and a
    // strength grade scales the whole curve: the limiting mode's S is proportional to its
    // curve's knee (above 1200 MPa ISO's ZL, ZV and ZR do not depend on σHlim), elasticity 1
    // to the solver's 1e-13 in ln D; the other mode's curve cannot move it at all.
    let limiting_curve = match strings(&table, "failure_mode")[0].as_str() {
        "contact" => 2,
        _ => 3,
    };
    assert!((safety[limiting_curve] - 1.0).abs() < 1e-6, "{safety:?}");
    assert_eq!(safety[5 - limiting_curve], 0.0, "{safety:?}");
    // A coarser grade means larger deviations, a larger KHβ and KFβ: S falls from grade 6 to 8.
    let s_low = f64s(&table, "safety_factor_low")[4];
    let s_high = f64s(&table, "safety_factor_high")[4];
    let s_base = f64s(&table, "safety_factor")[4];
    assert!(
        s_low > s_base && s_base > s_high,
        "{s_low} {s_base} {s_high}"
    );
    for end in ["low", "high"] {
        let point = out.join(format!(
            "sensitivity/driveline-positions-pto540-drags-0-torque_nm-{end}"
        ));
        assert!(point.join("duty_cycle.csv").is_file() && !point.join("cycles").exists());
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## Sensitivity of the verdict"));
    assert!(
        report.contains("The verdict hangs most on flank strength (S 0.858 … 1.089)"),
        "{report}"
    );
    assert!(out.join("figures/sensitivity-tornado.svg").is_file());
    // resolved.yaml states every point's values and runs the same study.
    let resolved = std::fs::read_to_string(out.join("resolved.yaml")).unwrap();
    assert!(
        resolved.contains("low: 24.0") && resolved.contains("high: 4.0"),
        "{resolved}"
    );
}

/// Every file under `dir`, relative to it, in order.
fn files_under(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files.extend(
                files_under(&path)
                    .into_iter()
                    .map(|f| Path::new(path.file_name().unwrap()).join(f)),
            );
        } else {
            files.push(path.file_name().unwrap().into());
        }
    }
    files.sort();
    files
}

#[test]
fn a_point_that_changes_only_the_rating_or_the_stresses_reuses_the_baselines_as_a_run_of_it_would_be(
) {
    let (file, out) = sensitivity_pipeline(
        "sensitivity-rated",
        "  parameters:\n    - { path: fatigue.material.contact, low: 1300, high: 1650 }\n\
         \x20   - { path: fatigue.strength.root_roughness_rz_um, low: 6, high: 19 }\n\
         \x20   - { path: driveline.friction_coefficient, low: 0.04, high: 0.08 }\n\
         \x20   - { path: \"driveline.gears[1].accuracy_grade\", low: 6, high: 8 }\n",
    );
    run_ok(&file);
    let simulated = |point: &str| {
        let timings = read_csv(&out.join("sensitivity").join(point).join("timings.csv"));
        f64s(&timings, "simulate_s")[0] > 0.0
    };
    // The material's curve and the root's roughness change what rates the stresses, not the
    // stresses: those points take the baseline's; the friction changes the dynamics.
    assert!(!simulated("fatigue-material-contact-low"));
    assert!(!simulated("fatigue-strength-root_roughness_rz_um-high"));
    assert!(simulated("driveline-friction_coefficient-low"));
    // The accuracy grade sets the load factors, and so the stresses, not the dynamics: the
    // point's stages run on the baseline's simulation.
    assert!(!simulated("driveline-gears-1-accuracy_grade-high"));
    // Each file a rated point wrote is, byte for byte, what a run of its own complete file
    // writes, simulating: the same stresses, cycles and worst teeth, rated on the same curves.
    for point in [
        "fatigue-material-contact-low",
        "fatigue-strength-root_roughness_rz_um-high",
        "driveline-gears-1-accuracy_grade-high",
    ] {
        assert_as_its_own_run(
            &out.join("sensitivity").join(point),
            &out.parent().unwrap().join(format!("own-{point}")),
        );
    }
}

#[test]
fn a_rated_point_rates_the_teeth_on_its_own_curve_and_writes_the_spectra_of_its_worst() {
    // Miner's original rule: no damage below the knee. On the preset's curve (1500 MPa) no
    // contact cycle of this second reaches it, and the first tooth is as good as any; at
    // 1250 MPa the largest do, on the teeth that carry them. The rated point's worst teeth are
    // then not the baseline's, and its spectra are those of its own.
    let (file, out) = pipeline_file(
        "sensitivity-worst-tooth",
        "name: sens\noutput: OUT\ndriveline: { preset: shao2022 }\n\
         drive_modes: { preset: table5, only: [pto1000-g06] }\n\
         simulation: { duration_s: 1, warmup_s: 0.5 }\nfatigue: { miner: original }\n\
         stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]\nrerun: off\n\
         sensitivity:\n  parameters:\n    - { path: fatigue.material.contact, low: 1250, high: 1450 }\n",
    );
    run_ok(&file);
    let contact_rows = |dir: &Path| {
        let damage = read_csv(&dir.join("damage.csv"));
        let failure = strings(&damage, "failure_mode");
        let teeth = damage
            .column("worst_tooth")
            .unwrap()
            .cast(&Float64)
            .unwrap();
        let teeth: Vec<f64> = teeth.f64().unwrap().into_no_null_iter().collect();
        let damages = f64s(&damage, "damage");
        (0..failure.len())
            .filter(|&i| failure[i] == "contact")
            .map(|i| (teeth[i], damages[i]))
            .collect::<Vec<_>>()
    };
    let point = out.join("sensitivity").join("fatigue-material-contact-low");
    let (baseline, rated) = (contact_rows(&out.join("baseline")), contact_rows(&point));
    assert_eq!(baseline, [(0.0, 0.0), (0.0, 0.0)]);
    assert!(
        rated
            .iter()
            .all(|&(tooth, damage)| tooth > 0.0 && damage > 0.0),
        "{rated:?}"
    );
    let timings = read_csv(&point.join("timings.csv"));
    assert_eq!(f64s(&timings, "simulate_s")[0], 0.0, "rated, not simulated");
    assert_as_its_own_run(&point, &out.parent().unwrap().join("own-worst-tooth"));
}

/// Each file `rated` holds is byte for byte what a run of its own `resolved.yaml` writes, and
/// that run wrote nothing else but its cycles: the wall times, and the folder's marker that
/// lists the cycles besides, aside.
fn assert_as_its_own_run(rated: &Path, own: &Path) {
    crate::field::run_ok(&[
        "run",
        rated.join("resolved.yaml").to_str().unwrap(),
        "--out",
        own.to_str().unwrap(),
        "--force",
    ]);
    let files = files_under(rated);
    assert!(files.iter().any(|f| f.starts_with("spectra")), "{files:?}");
    for f in files
        .iter()
        .filter(|f| !["timings.csv", ".ptolife-output"].contains(&f.to_str().unwrap()))
    {
        assert!(
            std::fs::read(rated.join(f)).unwrap() == std::fs::read(own.join(f)).unwrap(),
            "{}: {} differs",
            rated.display(),
            f.display()
        );
    }
    for f in files_under(own) {
        assert!(
            files.contains(&f) || f.starts_with("cycles"),
            "{}: {} not written",
            rated.display(),
            f.display()
        );
    }
}

#[test]
fn samples_that_change_only_the_rating_are_rated_realization_by_realization() {
    // A tiller's random load in two realizations, and samples of the material and the oil
    // alone: every sample is rated on the baseline's cases, each realization on its own.
    let (file, out) = pipeline_file(
        "uncertainty-rated",
        "name: unc\noutput: OUT\ndriveline: { preset: shao2022 }\n\
         drive_modes:\n  - { id: till-540, gear_position: pto540, pto_speed_rpm: 540, pto_torque_nm: 1000 }\n\
         excitation:\n  load: { kind: rotary_tiller }\n\
         simulation: { duration_s: 1, warmup_s: 0.5, realizations: 2 }\n\
         stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]\nrerun: off\n\
         uncertainty:\n  samples: 2\n  parameters:\n\
         \x20   - { path: fatigue.material.contact, distribution: uniform, low: 1300, high: 1650 }\n\
         \x20   - { path: fatigue.strength.lubricant.viscosity_40c_mm2_per_s, distribution: uniform, low: 46, high: 100 }\n",
    );
    run_ok(&file);
    let sample = out.join("uncertainty/sample-001");
    let timings = read_csv(&sample.join("timings.csv"));
    assert!(f64s(&timings, "simulate_s").iter().all(|&t| t == 0.0));
    // damage.csv holds the spread over both realizations: each was rated on its own.
    let damage = read_csv(&sample.join("damage.csv"));
    let (p05, p95) = (
        f64s(&damage, "damage_per_hour_p05"),
        f64s(&damage, "damage_per_hour_p95"),
    );
    assert!(p05.iter().zip(&p95).any(|(a, b)| a < b), "{p05:?} {p95:?}");
    assert_as_its_own_run(&sample, &out.parent().unwrap().join("own-sample-001"));
}

#[test]
fn a_bad_sensitivity_parameter_exits_2_naming_it() {
    for (parameter, expected) in [
        (
            "{ path: driveline.no_such_field, relative: 0.1 }",
            "no number at `driveline.no_such_field`",
        ),
        (
            "{ path: driveline.friction_coefficient }",
            "expected `low` and `high`, or `relative`, or `absolute`",
        ),
        (
            "{ path: driveline.friction_coefficient, low: 0.08, high: 0.04 }",
            "a finite low below the high",
        ),
        (
            "{ path: \"driveline.bodies[engine].inertia_kg_m2\", low: -1, high: 2 }",
            "`driveline.bodies[engine].inertia_kg_m2` = -1 (low)",
        ),
        (
            "{ path: \"driveline.gears[0].accuracy_grade\", low: 6.5, high: 8 }",
            "is a whole number: expected whole numbers at both ends, got 6.5 and 8",
        ),
    ] {
        let (file, out) = sensitivity_pipeline(
            "sensitivity-bad",
            &format!("  parameters:\n    - {parameter}\n"),
        );
        let result = ptolife(&["run", file.to_str().unwrap()]);
        assert_eq!(result.status.code(), Some(2), "{parameter}");
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert!(
            stderr.contains("sensitivity.parameters[0]") && stderr.contains(expected),
            "{parameter}: {stderr}"
        );
        assert!(!out.exists());
    }
}

/// Group 6 of the 1000 position with an uncertainty section of `samples` samples.
fn uncertainty_pipeline(
    name: &str,
    samples: u32,
    parameters: &str,
) -> (std::path::PathBuf, std::path::PathBuf) {
    pipeline_file(
        name,
        &format!(
            "name: unc\noutput: OUT\ndriveline: {{ preset: shao2022 }}\n\
             drive_modes: {{ preset: table5, only: [pto1000-g06] }}\n\
             simulation: {{ duration_s: 1, warmup_s: 0.5 }}\n\
             fatigue: {{ scatter: {{ life_ratio_n10_n90: 3 }} }}\n\
             stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]\nrerun: off\n\
             uncertainty:\n  samples: {samples}\n  seed: 5\n  parameters:\n{parameters}"
        ),
    )
}

#[test]
fn with_no_spread_every_sample_is_the_baseline_and_the_percentiles_are_ordered() {
    let (file, out) = uncertainty_pipeline(
        "uncertainty-still",
        4,
        "    - { path: driveline.friction_coefficient, distribution: uniform, low: 0.06, high: 0.06 }\n\
         \x20   - { path: \"driveline.gears[1].face_width_mm\", distribution: normal, std: 0 }\n",
    );
    run_ok(&file);
    let baseline = read_csv(&out.join("baseline/duty_cycle.csv"));
    let table = read_csv(&out.join("uncertainty.csv"));
    crate::docs::assert_documented(&out.join("uncertainty.csv"), "uncertainty.csv");
    let life = f64s(&baseline, "life_hours");
    for (column, estimate) in [
        "life_hours_p10",
        "life_hours_p50",
        "life_hours_p90",
        "life_hours_p50_half",
    ]
    .map(|c| (c, f64s(&table, c)))
    {
        // The same plan as the baseline's, so the same bytes: equal to the last digit.
        assert_eq!(estimate, life, "{column}");
    }
    let probability = f64s(&table, "failure_probability");
    assert_eq!(probability, f64s(&baseline, "failure_probability"));
}

#[test]
fn uncertain_parameters_spread_the_life_in_order_and_a_seed_repeats_it_bit_for_bit() {
    let parameters = "    - { path: \"driveline.gears[1].face_width_mm\", distribution: normal, std: 1.5, low: 24, high: 32 }\n\
                      \x20   - { path: \"driveline.couplings[driving-shaft].stiffness_nm_per_rad\", distribution: log_normal, sigma: 0.2 }\n";
    let (file, out) = uncertainty_pipeline("uncertainty-spread", 8, parameters);
    run_ok(&file);
    let first = std::fs::read(out.join("uncertainty.csv")).unwrap();
    let table = read_csv(&out.join("uncertainty.csv"));
    let (p10, p50, p90) = (
        f64s(&table, "life_hours_p10"),
        f64s(&table, "life_hours_p50"),
        f64s(&table, "life_hours_p90"),
    );
    for i in 0..p10.len() {
        assert!(p10[i] <= p50[i] && p50[i] <= p90[i], "row {i}");
    }
    // Gear 2's width spreads its contact life: P90 above P10 by more than the 1 % a mere
    // rounding would give.
    let gear = strings(&table, "gear");
    let failure = strings(&table, "failure_mode");
    let row = (0..gear.len())
        .find(|&i| gear[i] == "gear2" && failure[i] == "contact")
        .unwrap();
    assert!(p90[row] > 1.01 * p10[row], "{} … {}", p10[row], p90[row]);
    assert!(out.join("figures/uncertainty-life.svg").is_file());
    assert!(std::fs::read_to_string(out.join("report.md"))
        .unwrap()
        .contains("## Uncertainty of the life"));
    let again = crate::field::run_ok(&["run", file.to_str().unwrap()]);
    assert!(again.contains("wrote"));
    assert_eq!(std::fs::read(out.join("uncertainty.csv")).unwrap(), first);
}

/// Group 6 of the 1000 position, 0.3 s after 0.2 s, through `mesh_force`.
const CALIBRATION_BASE: &str = "output: OUT\n\
drive_modes: { preset: table5, only: [pto1000-g06] }\n\
simulation: { duration_s: 0.3, warmup_s: 0.2 }\nstages: [simulate, mesh_force]\nrerun: off\n";

/// The calibration runs take the frozen contact: under the instantaneous one the idle 1-3 pair
/// rattles, chaotically, and the statistics then vary with the unknowns by a jitter (docs/studies.md:
/// the 2-4 force's std moves by up to 1.5 % for steps of 0.0002 in ξ, where the frozen contact's
/// falls by 0.06 % a step), which no simplex fits to the 0.5 % these tests ask.
///
/// Targets from a run with the mesh damping ratio at 0.10 and gear 2's lumped mass at 5 kg.
fn synthetic_targets(dir: &str) -> std::path::PathBuf {
    let (file, out) = pipeline_file(
        dir,
        &format!(
            "name: truth\n{CALIBRATION_BASE}driveline:\n  preset: shao2022\n  mesh_contact: loaded\n  mesh_damping_ratio: 0.10\n  gears: [{{}}, {{ lumped_mass_kg: 5.0 }}]\n"
        ),
    );
    run_ok(&file);
    let summary = read_csv(&out.join("summary.csv"));
    let mut text = String::from(
        "# a synthetic bench: the model itself at known values\nmode_id,statistic,value\n",
    );
    for column in [
        "accel_lateral_rms_g_gear2",
        "accel_vertical_rms_g_gear2",
        "mesh_force_std_n_2-4",
        "accel_lateral_rms_g_gear4",
    ] {
        text.push_str(&format!(
            "pto1000-g06,{column},{}\n",
            f64s(&summary, column)[0]
        ));
    }
    let targets = out.with_file_name("targets.csv");
    std::fs::write(&targets, text).unwrap();
    targets
}

#[test]
fn calibration_finds_the_values_a_synthetic_bench_was_simulated_with() {
    let targets = synthetic_targets("calibration-truth");
    let (file, out) = pipeline_file(
        "calibration-fit",
        &format!(
            "name: fit\n{CALIBRATION_BASE}driveline: {{ preset: shao2022, mesh_contact: loaded }}\ncalibration:\n  unknowns:\n\
             \x20   - {{ path: driveline.mesh_damping_ratio, low: 0.03, high: 0.15 }}\n\
             \x20   - {{ path: \"driveline.gears[1].lumped_mass_kg\", low: 2.0, high: 6.0 }}\n"
        ),
    );
    crate::field::run_ok(&[
        "calibrate",
        file.to_str().unwrap(),
        "--targets",
        targets.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    // From 0.07 and 3.8 kg. The four statistics are deterministic functions of the two
    // unknowns, so the fit is limited by the simplex's tolerance: 0.5 % leaves a margin of ten.
    let calibrated = std::fs::read_to_string(out.join("calibrated.yaml")).unwrap();
    let fitted = |path: &str| -> f64 {
        let line = calibrated
            .lines()
            .find(|l| l.starts_with(&format!("# {path} = ")))
            .unwrap_or_else(|| panic!("{path} in the header:\n{calibrated}"));
        line.split(" = ")
            .nth(1)
            .unwrap()
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!((fitted("driveline.mesh_damping_ratio") / 0.10 - 1.0).abs() < 5e-3);
    assert!((fitted("driveline.gears[1].lumped_mass_kg") / 5.0 - 1.0).abs() < 5e-3);
    let table = read_csv(&out.join("calibration.csv"));
    crate::docs::assert_documented(&out.join("calibration.csv"), "calibration.csv");
    assert!(f64s(&table, "error_after").iter().all(|e| e.abs() < 1e-3));
    // The calibrated pipeline resolves as it is.
    crate::field::run_ok(&["validate", out.join("calibrated.yaml").to_str().unwrap()]);
    // Its runs (staged inside its own staging folder) and the lock file are gone: the pipeline
    // file and the output, marked as a calibration's, are left.
    let mut left: Vec<String> = std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["calibration-fit.yaml", "out"]);
    let marker = crate::outputs::marker(&out);
    assert_eq!(marker["kind"], "calibration");
    assert_eq!(
        marker["entries"],
        serde_json::json!(["calibrated.yaml", "calibration.csv"])
    );
}

#[test]
fn calibration_keeps_its_bounds_and_says_which_targets_it_cannot_meet() {
    let targets = synthetic_targets("calibration-truth-bounded");
    // Gear 2's mass may not reach the 5 kg the targets were simulated with.
    let (file, out) = pipeline_file(
        "calibration-bounded",
        &format!(
            "name: fit\n{CALIBRATION_BASE}driveline: {{ preset: shao2022, mesh_contact: loaded }}\ncalibration:\n  max_iterations: 30\n  unknowns:\n\
             \x20   - {{ path: \"driveline.gears[1].lumped_mass_kg\", low: 2.0, high: 4.0 }}\n"
        ),
    );
    let stdout = crate::field::run_ok(&[
        "calibrate",
        file.to_str().unwrap(),
        "--targets",
        targets.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let fitted: f64 = stdout
        .lines()
        .find_map(|l| l.strip_prefix("driveline.gears[1].lumped_mass_kg = "))
        .and_then(|l| l.split(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!((2.0..=4.0).contains(&fitted), "{fitted}");
    assert!(
        stdout.contains("at a bound") && stdout.contains("cannot meet"),
        "{stdout}"
    );
    // A target of a mode the pipeline does not run is refused before anything runs.
    let bad = out.with_file_name("bad-targets.csv");
    std::fs::write(
        &bad,
        "mode_id,statistic,value\npto540-g01,mesh_force_std_n_1-3,100\n",
    )
    .unwrap();
    let result = ptolife(&[
        "calibrate",
        file.to_str().unwrap(),
        "--targets",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(result.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&result.stderr).contains("pto540-g01"));
}
