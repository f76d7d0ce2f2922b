//! The plan's checks, each with the field and line it reports.

use super::*;
use ptolife_load_spectra::{EngineTorque, TillerField};
use ptolife_stages::dynamics::driveline::Body;
use ptolife_stages::dynamics::gear::ReliefShape;
use ptolife_stages::dynamics::shao2022::Shao2022Parameters;
use ptolife_stages::dynamics::signal::SignalLayout;
use ptolife_stages::fatigue::load_factors::FactorOrigin;
use ptolife_stages::fatigue::sn_curve::SnCurve;
use ptolife_stages::fatigue::vocabulary::MinerRule;

mod gears;

fn plan(text: &str) -> Result<Plan, PlanError> {
    Plan::from_yaml("test.yaml", text)
}

/// The body named `name` of the plan's network.
fn body<'p>(plan: &'p Plan, name: &str) -> &'p Body {
    plan.network.bodies.iter().find(|b| b.name == name).unwrap()
}

/// The library's `shao2022` network under the name a file's network has.
fn library_network() -> DrivelineNetwork {
    DrivelineNetwork {
        name: FILE_NETWORK.into(),
        ..Shao2022Parameters::default().network()
    }
}

const MINIMAL: &str = "name: t\ndriveline: {preset: shao2022}\ndrive_modes: {preset: table5, only: [pto1000-g06]}\nstages: [simulate, mesh_force]\n";

#[test]
fn a_preset_pipeline_resolves_and_its_resolved_file_resolves_to_the_same_plan() {
    let first = plan(MINIMAL).unwrap();
    assert_eq!(first.modes.len(), 1);
    assert!(first.stages.mesh_force);
    assert_same_values(&*first.network, library_network());
    let again = plan(&first.resolved_yaml()).unwrap();
    assert_eq!(again.resolved, first.resolved);
    assert_eq!(again.network, first.network);
    assert_eq!(again.harmonics, first.harmonics);
}

/// The numbers of a `Debug` rendering, and the rendering with each number replaced by `#`.
fn numbers(debug: &str) -> (String, Vec<f64>) {
    let (mut shape, mut values) = (String::new(), Vec::new());
    let chars: Vec<char> = debug.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let starts = chars[i].is_ascii_digit()
            && (i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_'));
        if !starts {
            shape.push(chars[i]);
            i += 1;
            continue;
        }
        let start = i;
        while i < chars.len()
            && (chars[i].is_ascii_digit()
                || chars[i] == '.'
                || chars[i] == 'e'
                || (chars[i] == '-' && chars[i - 1] == 'e'))
        {
            i += 1;
        }
        values.push(chars[start..i].iter().collect::<String>().parse().unwrap());
        shape.push('#');
    }
    (shape, values)
}

/// Equal in structure, and every number to 1e-14 relative: the files write lengths in mm,
/// moduli in GPa and angles in degrees, whose conversion to SI can change the last bit.
fn assert_same_values(file: impl fmt::Debug, library: impl fmt::Debug) {
    let (file, library) = (format!("{file:?}"), format!("{library:?}"));
    let ((fs, fv), (ls, lv)) = (numbers(&file), numbers(&library));
    assert_eq!(fs, ls);
    for (x, y) in fv.iter().zip(&lv) {
        assert!((x - y).abs() <= 1e-14 * y.abs(), "{x} vs {y} in {library}");
    }
}

#[test]
fn the_preset_files_hold_the_libraries_documented_values() {
    let default = plan(crate::presets::pipeline_text("paper-table5").unwrap()).unwrap();
    assert_same_values(&*default.network, library_network());
    assert_eq!(default.engine_rated_speed_rpm, 2200.0);
    let modes: Vec<_> = default.modes.iter().map(|m| &m.mode).collect();
    assert_same_values(modes, ptolife_load_spectra::table5());
    assert_same_values(&default.harmonics, EngineTorque::diesel_6cyl(1.0).harmonics);
    let rating = &default.fatigue.rating;
    assert_same_values(
        rating.bending.points(),
        SnCurve::bending_18crnimo7_6().points(),
    );
    assert_same_values(
        rating.contact.points(),
        SnCurve::contact_18crnimo7_6().points(),
    );
    let reduced = plan(&MINIMAL.replace("shao2022}", "shao2022-reduced}")).unwrap();
    // Gear 5's mass and inertia merged onto gear 4 are written out in the file, their sum
    // rounded once rather than twice: equal to 1e-14.
    assert_same_values(
        &*reduced.network,
        DrivelineNetwork {
            name: FILE_NETWORK.into(),
            ..Shao2022Parameters::default().reduced_network()
        },
    );
    let constant = plan(&format!(
        "{MINIMAL}excitation: {{engine: {{preset: constant}}}}\n"
    ))
    .unwrap();
    assert!(constant.harmonics.is_empty());
}

#[test]
fn an_override_changes_one_gear_and_keeps_the_rest() {
    let text = MINIMAL.replace(
        "{preset: shao2022}",
        "\n  preset: shao2022\n  gears:\n    - {}\n    - {face_width_mm: 30}\n",
    );
    let p = plan(&text).unwrap();
    let width = |p: &Plan, gear| body(p, gear).gear.as_ref().unwrap().geometry.face_width_m;
    assert!((width(&p, "gear2") - 0.030).abs() < 1e-15);
    let library = library_network();
    for (i, gear) in [(1, "gear1"), (4, "gear4")] {
        assert_same_values(body(&p, gear), &library.bodies[i]);
    }
    // By id, whatever the item's place.
    let by_id = plan(&MINIMAL.replace(
        "{preset: shao2022}",
        "{preset: shao2022, gears: [{id: gear2, face_width_mm: 30}], couplings: [{id: coupling, stiffness_nm_per_rad: 4.0e4}]}",
    ))
    .unwrap();
    assert_eq!(width(&by_id, "gear2"), width(&p, "gear2"));
    assert_eq!(by_id.network.couplings[4].stiffness_nm_per_rad, 4.0e4);
    assert_eq!(by_id.network.couplings[0], library.couplings[0]);
}

#[test]
fn errors_name_the_field_the_line_and_what_was_expected() {
    let text = "name: t\ndriveline:\n  preset: shao2022\n  gears:\n    - {}\n    - {}\n    - {module_mm: -4}\ndrive_modes: {preset: table5}\nstages: [simulate]\n";
    let e = plan(text).unwrap_err();
    assert_eq!(e.path, "driveline.gears[2].module_mm");
    assert_eq!(e.location.map(|l| l.line), Some(7));
    assert!(e.message.contains("greater than zero"), "{e}");

    let e = plan(&MINIMAL.replace("name: t", "name: t\nnmae: u")).unwrap_err();
    assert_eq!(e.location.map(|l| l.line), Some(2));
    assert!(e.message.contains("unknown field `nmae`"), "{e}");
}

#[test]
fn a_name_or_output_that_climbs_out_of_the_working_folder_is_refused_at_its_line() {
    let at_name = |name: &str| {
        let e = plan(&format!(
            "stages: [simulate]\nname: {name}\ndrive_modes: {{preset: table5}}\n"
        ))
        .unwrap_err();
        assert_eq!(e.path, "name", "{e}");
        assert_eq!(e.location.map(|l| (l.line, l.column)), Some((2, 1)), "{e}");
        assert!(e.message.contains("letters, digits"), "{e}");
    };
    for name in [
        "../../victim",
        "\"a b\"",
        "/etc",
        "\"\"",
        "x/..",
        "x/.hidden",
        "\"a\\\\b\"",
    ] {
        at_name(name);
    }
    // A study's variant plan, `<name>/<variant>`, resolves alone from its resolved.yaml.
    let variant = plan(&MINIMAL.replace("name: t", "name: t/wider-540.v2")).unwrap();
    assert_eq!(
        variant.output,
        std::path::PathBuf::from("out/t/wider-540.v2")
    );
    for (output, refused) in [
        ("../victim", true),
        ("out/../../victim", true),
        (".", true),
        ("out/..", true),
        ("out/../results", false),
        ("/tmp/ptolife-anywhere", false),
        ("results/run1", false),
    ] {
        let text = MINIMAL.replace("name: t\n", &format!("name: t\noutput: {output}\n"));
        match plan(&text) {
            Err(e) => {
                assert!(refused, "{output}: {e}");
                assert_eq!(e.path, "output", "{e}");
                assert_eq!(e.location.map(|l| l.line), Some(2), "{e}");
            }
            Ok(p) => {
                assert!(!refused, "{output}");
                assert_eq!(p.output, std::path::PathBuf::from(output));
            }
        }
    }
    // The recording, relative to the output folder, may not climb out either.
    let e = plan(&format!("{MINIMAL}rerun: {{save: ../../../x.rrd}}\n")).unwrap_err();
    assert_eq!(e.path, "rerun.save", "{e}");
    assert!(plan(&format!("{MINIMAL}rerun: {{save: ../x.rrd}}\n")).is_ok());
}

#[test]
fn stages_out_of_order_or_unknown_are_refused() {
    let e = plan(&MINIMAL.replace("mesh_force]", "mesh_force, rainflow]")).unwrap_err();
    assert_eq!(e.path, "stages[2]");
    assert!(e.message.contains("expected `tooth_stress`"), "{e}");
    let e = plan(&MINIMAL.replace("[simulate, mesh_force]", "[mesh_force]")).unwrap_err();
    assert!(e.message.contains("expected `simulate`"), "{e}");
    let e = plan(&MINIMAL.replace("mesh_force]", "mesh_farce]")).unwrap_err();
    assert!(e.message.contains("unknown stage"), "{e}");
    // Found by the parser's fuzz test: a stage after the last one (it indexed past the chain).
    let e = plan(&MINIMAL.replace(
        "mesh_force]",
        "mesh_force, tooth_stress, rainflow, damage, report, report]",
    ))
    .unwrap_err();
    assert_eq!(e.path, "stages[6]");
    assert!(e.message.contains("nothing after `report`"), "{e}");
}

#[test]
fn the_fatigue_section_resolves_presets_and_user_curves() {
    let p = plan(&MINIMAL.replace("mesh_force]", "mesh_force, tooth_stress, rainflow, damage]"))
        .unwrap();
    assert!(p.stages.damage);
    assert_eq!(p.fatigue.rating.bending, SnCurve::bending_18crnimo7_6());
    assert_eq!(p.fatigue.rating.rule, MinerRule::Elementary);
    // Uniform duty cycle of one mode: all of the required life.
    assert_eq!(p.fatigue.duty_hours, vec![2000.0]);
    // A curve by stress and slope: 2150 MPa at 1e3, slope 8.74 to 3e6.
    let text = MINIMAL.replace(
        "stages:",
        "fatigue:\n  material:\n    preset: 18CrNiMo7-6-case-carburized\n    bending:\n      points:\n        - { cycles: 1.0e3, stress_mpa: 2150 }\n        - { cycles: 3.0e6, slope: 8.74 }\n  duty_cycle: { hours: { pto1000-g06: 500 } }\nstages:",
    );
    let p = plan(&text).unwrap();
    let (n, s) = p.fatigue.rating.bending.knee();
    assert_eq!(n, 3e6);
    // 2150·(1e3/3e6)^(1/8.74) = 859.9 MPa.
    assert!((s / 859.9e6 - 1.0).abs() < 1e-3, "{s}");
    assert_eq!(p.fatigue.duty_total_h, 500.0);
    let again = plan(&p.resolved_yaml()).unwrap();
    assert_eq!(again.fatigue.rating, p.fatigue.rating);
}

#[test]
fn bad_fatigue_input_names_the_field() {
    let curve = |points: &str| {
        MINIMAL.replace(
            "stages:",
            &format!("fatigue:\n  material:\n    bending:\n      points: {points}\n    contact:\n      points: [{{cycles: 1.0e5, stress_mpa: 2400}}, {{cycles: 5.0e7, stress_mpa: 1500}}]\nstages:"),
        )
    };
    for (points, path, message) in [
        (
            "[{cycles: 1.0e3, stress_mpa: 2150}, {cycles: 3.0e6, slope: -8}]",
            "fatigue.material.bending.points[1].slope",
            "greater than zero",
        ),
        (
            "[{cycles: 1.0e3, stress_mpa: 0}, {cycles: 3.0e6, stress_mpa: 860}]",
            "fatigue.material.bending.points[0].stress_mpa",
            "greater than zero",
        ),
        (
            "[{cycles: 3.0e6, stress_mpa: 2150}, {cycles: 1.0e3, stress_mpa: 860}]",
            "fatigue.material.bending.points[1].cycles",
            "cycles must rise",
        ),
        (
            "[{cycles: 1.0e3, stress_mpa: 800}, {cycles: 3.0e6, stress_mpa: 860}]",
            "fatigue.material.bending.points[1].stress_mpa",
            "stress must fall",
        ),
    ] {
        let e = plan(&curve(points)).unwrap_err();
        assert_eq!(e.path, path, "{e}");
        assert!(e.message.contains(message), "{e}");
        assert_eq!(e.location.map(|l| l.line), Some(7), "{e}");
    }
    let duty = |map: &str| {
        MINIMAL.replace(
            "stages:",
            &format!("fatigue:\n  duty_cycle: {map}\nstages:"),
        )
    };
    let e = plan(&duty("{ shares: { pto1000-g07: 1 } }")).unwrap_err();
    assert_eq!(e.path, "fatigue.duty_cycle.shares.pto1000-g07");
    assert!(e.message.contains("no drive mode `pto1000-g07`"), "{e}");
    let e = plan(&duty("{ shares: { pto1000-g06: -0.5 } }")).unwrap_err();
    assert!(e.message.contains("zero or more"), "{e}");
    assert_eq!(e.location.map(|l| l.line), Some(5));
    let e = plan(&duty("{ preset: uniform, hours: {} }")).unwrap_err();
    assert!(e.message.contains("exactly one of"), "{e}");
}

#[test]
fn cross_field_checks_point_at_the_field() {
    let text = MINIMAL.replace("stages:", "simulation: {sample_rate_hz: 1000}\nstages:");
    let e = plan(&text).unwrap_err();
    assert_eq!(e.path, "simulation.sample_rate_hz");
    assert_eq!(e.location.map(|l| l.line), Some(4));
    let text = MINIMAL
        .replace("preset: shao2022}", "preset: shao2022-reduced}")
        .replace("only: [pto1000-g06]", "only: [pto540-g06]");
    let e = plan(&text).unwrap_err();
    assert_eq!(e.path, "drive_modes[0].gear_position");
    assert!(
        e.message.contains("no position `pto540`") && e.message.contains("are `pto1000`"),
        "{e}"
    );
}

#[test]
fn the_recording_resolves_its_sink_and_decimation() {
    // The default run's recording: in the output folder, decimated to the budget.
    let default = crate::presets::pipeline_text("paper-table5").unwrap();
    let recording = plan(default).unwrap().recording.unwrap();
    assert_eq!(recording.sink, RecordingSink::Save("recording.rrd".into()));
    assert_eq!(recording.decimation, 19);
    let off = plan(&format!("{MINIMAL}rerun: off\n")).unwrap();
    assert!(off.recording.is_none());
    let spawn = plan(&format!("{MINIMAL}rerun: {{spawn: true, decimation: 2}}\n")).unwrap();
    assert_eq!(
        spawn.recording,
        Some(RecordingPlan {
            sink: RecordingSink::Spawn,
            decimation: 2
        })
    );
    // Every sample of a 24-mode, 600 s sweep would be tens of GB: refused, with the
    // smallest decimation that fits the limit.
    let long =
        default.replace("duration_s: 10", "duration_s: 600") + "\n" + "outputs: { signals: off }\n";
    let long = long.replace(
        "rerun: { save: recording.rrd }",
        "rerun: { save: recording.rrd, decimation: 1 }",
    );
    let e = plan(&long).unwrap_err();
    assert_eq!(e.path, "rerun.decimation");
    assert!(e.message.contains("above the limit of 2 GB"), "{e}");
}

#[test]
fn the_libraries_rules_are_reported_at_the_files_own_paths() {
    let with = |section: &str| MINIMAL.replace("stages:", &format!("{section}stages:"));
    for (section, path, line, message) in [
        (
            "excitation:\n  load: { kind: rotary_tiller, flanges: 0 }\n",
            "excitation.load.flanges",
            5,
            "at least 1",
        ),
        (
            "excitation:\n  load:\n    kind: rotary_tiller\n    blades_per_flange: 0\n",
            "excitation.load.blades_per_flange",
            7,
            "at least 1",
        ),
        (
            "excitation:\n  engine:\n    harmonics: [{order: 3, amplitude_ratio: 0.8}, {order: 50, amplitude_ratio: 0.1}]\n",
            "excitation.engine.harmonics[1].order",
            6,
            "multiple of 0.5 between 0.5 and 48",
        ),
        (
            "fatigue: { scatter: { life_ratio_n10_n90: 3, curve_failure_probability: 1.5 } }\n",
            "fatigue.scatter.curve_failure_probability",
            4,
            "between 0 and 1",
        ),
        (
            "fatigue:\n  material:\n    bending: { points: [{cycles: 1.0e3, stress_mpa: 2150}] }\n",
            "fatigue.material.bending.points",
            6,
            "at least two points",
        ),
        (
            "fatigue:\n  strength:\n    work_hardening: { pairing: through_hardened_wheel, wheel_brinell_hb: -200 }\n",
            "fatigue.strength.work_hardening.wheel_brinell_hb",
            6,
            "greater than zero",
        ),
    ] {
        let e = plan(&with(section)).unwrap_err();
        assert_eq!(e.path, path, "{e}");
        assert_eq!(e.location.map(|l| l.line), Some(line), "{e}");
        assert!(e.message.contains(message), "{e}");
    }
    // Every field of a tiller has its place in the file, the soil's in its own section.
    let paths: Vec<String> = TillerField::ALL
        .into_iter()
        .map(super::excitation::tiller_field_path)
        .collect();
    assert_eq!(
        paths,
        [
            "excitation.load.gearbox_ratio",
            "excitation.load.flanges",
            "excitation.load.blades_per_flange",
            "excitation.load.impact_ratio",
            "excitation.load.impact_decay",
            "excitation.load.soil.std_ratio",
            "excitation.load.soil.corner_hz",
        ]
    );
}

#[test]
fn the_cost_of_a_plan_is_its_cases_and_their_integration_steps() {
    let text = crate::presets::pipeline_text("paper-table5").unwrap();
    let plan = Plan::from_yaml("preset", text).unwrap();
    let cost = plan.cost();
    assert_eq!(cost.cases, 24);
    assert!((cost.simulated_s - 24.0 * 13.0).abs() < 1e-9);
    // 60 000 steps per simulated second and the mesh jumps (a few thousand a second): between
    // 60 000 and 70 000 steps per second, each at `CPU_S_PER_STEP`.
    let per_second = cost.cpu_s / cost.simulated_s / CPU_S_PER_STEP;
    assert!((60_000.0..70_000.0).contains(&per_second), "{per_second}");
    assert_eq!(cost.written_bytes, plan.estimated_bytes());
}

#[test]
fn the_bytes_a_plan_writes_are_counted_from_what_it_asks_for() {
    let base = |duration_s: f64| {
        format!("name: t\ndrive_modes: {{preset: table5, only: [pto1000-g06]}}\nsimulation: {{duration_s: {duration_s}, warmup_s: 0.1}}\n")
    };
    let with = |extra: &str| plan(&format!("{}{extra}", base(1.0))).unwrap();
    let off = with("rerun: off\nstages: [simulate]\n");
    let mode = |p: &Plan| p.estimated_mode_bytes(0);
    // Nothing asked for but the tables: no bytes of the mode's own, no recording.
    assert_eq!(mode(&off), 0.0);
    assert_eq!(off.estimated_recording_bytes(0), 0.0);
    // The signals: every column and `time_s`, 6000 samples of 8 bytes.
    let signals = with("rerun: off\nstages: [simulate]\noutputs: {signals: full}\n");
    let columns = SignalLayout::of(&signals.modes[0].model).len() + 1;
    assert_eq!(mode(&signals), (columns * 6000 * 8) as f64);
    let tenth =
        with("rerun: off\nstages: [simulate]\noutputs: {signals: decimated, decimation: 10}\n");
    assert_eq!(mode(&tenth), (columns * 600 * 8) as f64);
    // Every cycle: 683.3 engagements a second for each gear of the engaged pair, in bending and
    // contact, at 135 bytes each, and the spectra's 16 kB.
    let all = with("rerun: off\nstages: [simulate, mesh_force, tooth_stress, rainflow]\n");
    let fm = all.modes[0].mesh_frequency_hz(0);
    assert!((fm - 683.33).abs() < 0.01);
    assert!((mode(&all) - (4.0 * fm * 135.0 + 16e3)).abs() < 1e-6);
    // Binned, 10 s: at most 1000 bins of 4 bytes for each of the 22 + 41 teeth in bending and
    // contact, below the 3.7 MB of every cycle.
    let binned = plan(&format!(
        "{}rerun: off\nstages: [simulate, mesh_force, tooth_stress, rainflow]\noutputs: {{cycles: binned}}\n",
        base(10.0)
    ))
    .unwrap();
    assert!((mode(&binned) - (2.0 * 63.0 * 1000.0 * 4.0 + 16e3)).abs() < 1e-6);
    // The recording: its series at its decimation, 22.5 bytes a point, counted unless it goes
    // to a viewer.
    let recorded = with("stages: [simulate]\n");
    let decimation = recorded.recording.as_ref().unwrap().decimation;
    let layout = SignalLayout::of(&recorded.modes[0].model);
    let points = crate::recording::recorded_points(6000, decimation);
    let series = crate::recording::recorded_series(&layout, None);
    let recording = (series * points) as f64 * 22.5;
    assert!((recorded.estimated_recording_bytes(0) - recording).abs() < 1e-6);
    let tables = |p: &Plan| (64e3 + 48e3) as u64 + p.resolved_yaml().len() as u64;
    assert_eq!(
        recorded.estimated_bytes(),
        tables(&recorded) + recording.ceil() as u64
    );
    let viewer = with("stages: [simulate]\nrerun: {connect: rerun+http://127.0.0.1:9876/proxy}\n");
    assert_eq!(viewer.estimated_bytes(), tables(&viewer));
    // The whole run: its modes, the tables, the report when there is one, and resolved.yaml.
    assert_eq!(off.estimated_bytes(), tables(&off));
    let reported = with("rerun: off\n");
    assert_eq!(
        reported.estimated_bytes(),
        tables(&reported) + 512_000 + mode(&reported).ceil() as u64
    );
}

#[test]
fn a_file_without_driveline_or_stages_gets_the_paper_driveline_and_every_stage() {
    let bare = plan("name: t\ndrive_modes: {preset: table5, only: [pto1000-g06]}\n").unwrap();
    let explicit = plan(
        "name: t\ndriveline: {preset: shao2022}\ndrive_modes: {preset: table5, only: [pto1000-g06]}\n\
         stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]\n",
    )
    .unwrap();
    assert_eq!(bare.resolved_yaml(), explicit.resolved_yaml());
    assert!(bare.stages.report && bare.stages.damage);
    // The schema says so, for an editor's completion.
    let schema = serde_json::to_value(schemars::schema_for!(crate::spec::PipelineFile)).unwrap();
    let required: Vec<&str> = schema["required"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(required, ["name", "drive_modes"]);
    assert_eq!(
        schema["properties"]["driveline"]["default"]["preset"],
        "shao2022"
    );
    assert_eq!(schema["properties"]["stages"]["default"][5], "report");
}

#[test]
fn a_key_given_twice_is_refused_at_its_second_line() {
    let e = plan(&format!("{MINIMAL}name: again\n")).unwrap_err();
    assert!(e.message.contains("duplicate field `name`"), "{e}");
    let nested = MINIMAL.replace(
        "stages: [simulate, mesh_force]\n",
        "fatigue:\n  duty_cycle:\n    hours: {pto1000-g06: 10, pto1000-g06: 20}\nstages: [simulate, mesh_force]\n",
    );
    let e = plan(&nested).unwrap_err();
    assert!(e.message.contains("duplicate entry"), "{e}");
    assert_eq!(e.path, "fatigue.duty_cycle.hours");
    assert_eq!(e.location.map(|l| l.line), Some(6), "{e}");
}

#[test]
fn over_a_preset_an_empty_list_empties_and_an_item_is_reported_at_its_own_line() {
    let with = |driveline: &str| {
        plan(&format!(
            "name: t\ndriveline:\n  preset: shao2022\n{driveline}\
             drive_modes: {{preset: table5, only: [pto540-g06]}}\nstages: [simulate]\n"
        ))
    };
    let p = with("  positions: [{id: pto540, drags: []}]\n").unwrap();
    assert!(p.network.positions[0].drags.is_empty());
    assert_eq!(p.network.positions[1].drags.len(), 1);
    // The second item of the file, whatever its place in the complete file (gear 1 is first).
    let e =
        with("  gears:\n    - {id: gear4, face_width_mm: 30}\n    - {id: gear1, bore_mm: 200}\n")
            .map(|_| ())
            .expect_err("a bore beyond the root");
    assert_eq!(e.path, "driveline.gears[1].bore_mm", "{e}");
    assert_eq!(e.location.map(|l| l.line), Some(6), "{e}");
    // One id twice would merge into one item: refused.
    let e = with("  couplings:\n    - {id: dog, bodies: [gear1, gear3], stiffness_nm_per_rad: 1e6, damping_nm_s_per_rad: 1}\n    - {id: dog, bodies: [gear2, gear4], stiffness_nm_per_rad: 1e6, damping_nm_s_per_rad: 1}\n")
        .map(|_| ())
        .expect_err("a duplicate id");
    assert_eq!(e.path, "driveline.couplings[1].id", "{e}");
    assert!(e.message.contains("already the id of couplings[0]"), "{e}");
    // Digits alone would read as a place in a study path.
    let e = with("  meshes: [{id: \"540\", gears: [gear1, gear3]}]\n")
        .map(|_| ())
        .expect_err("an id of digits alone");
    assert!(e.message.contains("not digits alone"), "{e}");
}

#[test]
fn the_old_spelling_is_refused_in_a_variant_and_in_a_drive_mode_too() {
    let e = plan(
        "name: t\ndriveline: {preset: shao2022}\ndrive_modes: {preset: table5, only: [pto540-g06]}\n\
         stages: [simulate]\nvariants:\n  stiff:\n    driveline: {clutch_stiffness_nm_per_rad: 3e4}\n",
    )
    .unwrap_err();
    assert_eq!(
        e.path,
        "variants.stiff.driveline.clutch_stiffness_nm_per_rad"
    );
    assert!(e.message.contains("couplings: [{id: clutch"), "{e}");
    let e = plan(
        "name: t\ndrive_modes:\n  - {id: m, gear_position: pto1000, pto_speed_rpm: 1000, pto_torque_nm: 1460, network: shao2022-reduced}\n\
         stages: [simulate]\n",
    )
    .unwrap_err();
    assert_eq!(e.path, "drive_modes[0].network");
    assert!(e.message.contains("`driveline: shao2022-reduced`"), "{e}");
}
