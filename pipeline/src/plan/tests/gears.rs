//! The gears' checks: centre distance and mesh, backlash, the tool's cut, profile relief, lead
//! modification, accuracy grade and shaft, each refused at its own line.

use super::*;

/// The plan of group 6 of the 1000 position on the `shao2022` preset with the `driveline` lines
/// (indented by two) laid over it: the preset is line 3, the first of these line 4.
fn over_the_preset(driveline: &str) -> Result<Plan, PlanError> {
    plan(&format!(
        "name: t\ndriveline:\n  preset: shao2022\n{driveline}\
         drive_modes: {{preset: table5, only: [pto1000-g06]}}\nstages: [simulate]\n"
    ))
}

/// Asserts that `driveline` laid over the preset is refused at `path`, on `line`, with `words`.
fn refused(driveline: &str, path: &str, line: usize, words: &str) {
    let e = over_the_preset(driveline).map(|_| ()).expect_err("refused");
    assert_eq!(e.path, path, "{e}");
    assert_eq!(e.location.map(|l| l.line), Some(line), "{e}");
    assert!(e.message.contains(words), "{e}");
}

#[test]
fn gears_that_cannot_reach_their_centre_distance_or_cannot_mesh_are_refused() {
    let with = over_the_preset;
    // A gear 1 of 1000 teeth: 2398.5 mm against the 189 mm the preset's mesh 1-3 states.
    let e = with("  gears: [{teeth: 1000}]\n")
        .map(|_| ())
        .expect_err("refused");
    assert_eq!(e.path, "driveline.meshes[0].centre_distance_mm");
    assert!(
        e.message.contains("2398.500 mm") && e.message.contains("189 mm"),
        "{e}"
    );
    // One tooth less on gear 3 moves the reference centre distance to 186.75 mm; at the stated
    // 189 mm the pair meshes only with a positive shift sum, which the error gives:
    // cos αw = 186.75·cos 20°/189, x1 + x2 = (inv αw − inv 20°)·83/(2·tan 20°) = 0.5218.
    let e = with("  gears: [{}, {}, {teeth: 65}]\n")
        .map(|_| ())
        .expect_err("refused");
    assert_eq!(e.path, "driveline.meshes[0].centre_distance_mm");
    assert!(
        e.message.contains("186.750 mm") && e.message.contains("x1 + x2 = 0.5218"),
        "{e}"
    );
    // Shifted as the error says, it passes (to the 0.01 mm a centre distance is stated to);
    // 0.0118 off in x is 0.05 mm off in aw: refused.
    assert!(with("  gears: [{}, {}, {teeth: 65, profile_shift_coefficient: 0.5218}]\n").is_ok());
    let e = with("  gears: [{}, {}, {teeth: 65, profile_shift_coefficient: 0.51}]\n")
        .map(|_| ())
        .expect_err("refused");
    assert_eq!(e.path, "driveline.meshes[0].centre_distance_mm");
    // One tooth more (67) needs x1 + x2 = −0.4768: the shafts 2.25 mm closer than the teeth's
    // reference distance bring gear 3's tip to diameter 76.120 mm on gear 1, inside its root
    // form diameter 76.128 mm.
    let e = with("  gears: [{}, {}, {teeth: 67, profile_shift_coefficient: -0.4768}]\n")
        .map(|_| ())
        .expect_err("refused");
    assert_eq!(e.path, "driveline.gears[2]");
    assert!(e.message.contains("fillet interference"), "{e}");
    // Closer than a·cos α no shift can reach.
    let e = with(
        "  gears: [{}, {}, {teeth: 70}]\n  meshes:\n    - {id: 1-3, centre_distance_mm: 185}\n",
    )
    .map(|_| ())
    .expect_err("refused");
    assert_eq!(e.location.map(|l| l.line), Some(6));
    assert!(e.message.contains("no profile shift"), "{e}");
    // Stated where the unshifted gears put their shafts (88 teeth of 4.5 mm: 198 mm), it passes.
    assert!(with(
        "  gears: [{}, {}, {teeth: 70}]\n  meshes:\n    - {id: 1-3, centre_distance_mm: 198}\n"
    )
    .is_ok());
    // A wheel with a long addendum (1.2·m, its tip at 153.9 mm, still 0.05·m clear of gear 1's
    // root circle) against the 18-tooth gear 1: its tip circle cuts the line of action 0.26 mm
    // before the pinion's base tangency point, and digs into the pinion's root.
    let e = with("  gears: [{}, {}, {tool_dedendum_coefficient: 1.2}]\n")
        .map(|_| ())
        .expect_err("refused");
    assert_eq!(e.path, "driveline.gears[2].teeth");
    assert!(e.message.contains("involute interference"), "{e}");
    // A pair of two modules or two pressure angles is refused at the wheel's field, before its
    // centre distance is looked at.
    refused(
        "  gears:\n    - {}\n    - {}\n    - {module_mm: 5}\n",
        "driveline.gears[2].module_mm",
        7,
        "must equal the pinion's module",
    );
    refused(
        "  gears:\n    - {}\n    - {}\n    - {pressure_angle_deg: 22}\n",
        "driveline.gears[2].pressure_angle_deg",
        7,
        "must equal the pinion's pressure angle",
    );
    // x1 + x2 below −inv α·(z1 + z2)/(2·tan α) = −0.0149044·84/0.727940 = −1.7199 leaves no
    // working pressure angle.
    refused(
        "  gears:\n    - {}\n    - {}\n    - {profile_shift_coefficient: -1.8}\n",
        "driveline.gears[2].profile_shift_coefficient",
        7,
        "below -1.7199",
    );
}

#[test]
fn a_computed_default_backlash_is_stated_in_the_resolved_file_and_reads_back_the_same() {
    // The one-speed example's mesh gives no backlash: ISO/TR 10064-2's minimum at 186.75 mm and
    // module 4.5, ⅔·(0.06 + 0.0005·186.75 + 0.03·4.5) = 0.19225 mm, to the µm 0.192 mm.
    let first = plan(include_str!("../../../examples/one-speed-pto.yaml")).unwrap();
    assert_eq!(first.network.meshes[0].backlash_m, 1e-3 * 0.192);
    let resolved = first.resolved_yaml();
    assert!(resolved.contains("backlash_mm: 0.192"), "{resolved}");
    let again = plan(&resolved).unwrap();
    assert_eq!(
        again.network.meshes[0].backlash_m.to_bits(),
        first.network.meshes[0].backlash_m.to_bits()
    );
}

#[test]
fn a_tooth_the_tool_undercuts_or_points_or_cannot_cut_is_refused_at_its_line() {
    // Gear 1, 18 teeth: x_min = h_FfP/m − z·sin²α/2 = 0.99997 − 1.05283 = −0.0528.
    refused(
        "  gears:\n    - {profile_shift_coefficient: -0.1}\n",
        "driveline.gears[0].profile_shift_coefficient",
        5,
        "at least -0.0528",
    );
    // 16 teeth undercut at x = 0 (x_min = 0.0641): named at the teeth, the field the file gives.
    refused(
        "  gears:\n    - {teeth: 16}\n",
        "driveline.gears[0].teeth",
        5,
        "at least 0.0641",
    );
    // Gear 1 at x = +1.0: its tip is 0.103·m thick, pointed.
    refused(
        "  gears:\n    - {profile_shift_coefficient: 1.0}\n",
        "driveline.gears[0].profile_shift_coefficient",
        5,
        "0.103·m thick at its tip",
    );
    // The default tool is a 20° one: at 25° its tip holds a radius of
    // (π/4 − 1.25·tan 25°)·cos 25°/(1 − sin 25°) = 0.318·m, not its 0.38·m.
    refused(
        "  gears:\n    - {pressure_angle_deg: 25}\n",
        "driveline.gears[0].pressure_angle_deg",
        5,
        "0.318·m at most",
    );
    // A tip radius of half a module does not fit a tool of addendum 1.25·m at 20°:
    // (π/4 − 1.25·tan 20°)·cos 20°/(1 − sin 20°) = 0.472 at most.
    refused(
        "  gears:\n    - {tool_tip_radius_coefficient: 0.5}\n",
        "driveline.gears[0].tool_tip_radius_coefficient",
        5,
        "0.472·m at most",
    );
    // A wheel cut 1.0·m deep (its root 0.25·m higher) with x1 + x2 = +0.6 on the 18/66 pair:
    // at the working centre distance, 191.574 mm (which the mesh must state), gear 1's tip
    // reaches 0.126 mm past the wheel's root circle.
    refused(
        "  gears:\n    - {profile_shift_coefficient: 0.3}\n    - {}\n    \
         - {tool_addendum_coefficient: 1.0, profile_shift_coefficient: 0.3}\n  \
         meshes:\n    - {id: 1-3, centre_distance_mm: 191.57}\n",
        "driveline.gears[0]",
        5,
        "reaches 0.126 mm past",
    );
    // The pair's geometry comes before its centre distance: left at the preset's 189 mm, the
    // mesh is refused for the clearance all the same.
    refused(
        "  gears:\n    - {profile_shift_coefficient: 0.3}\n    - {}\n    \
         - {tool_addendum_coefficient: 1.0, profile_shift_coefficient: 0.3}\n",
        "driveline.gears[0]",
        5,
        "working centre distance 191.574 mm",
    );
}

#[test]
fn a_profile_relief_is_refused_at_its_line_unless_its_start_lies_on_the_flank() {
    let with = over_the_preset;
    // Gear 2, 22 teeth of module 6: tip diameter 144 mm.
    refused(
        "  gears:\n    - {id: gear2, tip_relief_um: 20}\n",
        "driveline.gears[0].tip_relief_start_diameter_mm",
        5,
        "where the tip relief starts",
    );
    refused(
        "  gears:\n    - {id: gear2, root_relief_start_diameter_mm: 130}\n",
        "driveline.gears[0].root_relief_um",
        5,
        "amount beside it",
    );
    refused(
        "  gears:\n    - {id: gear2, tip_relief_um: 20, tip_relief_start_diameter_mm: 150}\n",
        "driveline.gears[0].tip_relief_start_diameter_mm",
        5,
        "tip diameter 144.00 mm",
    );
    refused(
        "  mesh_contact: unloaded\n  gears:\n    - {id: gear2, tip_relief_um: 20, tip_relief_start_diameter_mm: 138}\n",
        "driveline.gears[0].tip_relief_um",
        6,
        "unloaded involutes have no profile relief",
    );
    refused(
        "  gears:\n    - {id: gear2, relief_shape: parabolic}\n",
        "driveline.gears[0].relief_shape",
        5,
        "no relief to shape",
    );
    // A root relief from 139 mm and a tip relief from 138 mm would overlap between them.
    refused(
        "  gears:\n    - {id: gear2, tip_relief_um: 20, tip_relief_start_diameter_mm: 138, \
         root_relief_um: 10, root_relief_start_diameter_mm: 139}\n",
        "driveline.gears[0].root_relief_start_diameter_mm",
        5,
        "would overlap",
    );
    let relieved = with(
        "  gears:\n    - {id: gear2, tip_relief_um: 20, tip_relief_start_diameter_mm: 138, relief_shape: parabolic}\n",
    )
    .unwrap();
    let gear2 = body(&relieved, "gear2")
        .gear
        .as_ref()
        .unwrap()
        .geometry
        .profile;
    let tip = gear2.tip.unwrap();
    // 20 µm and 138 mm, converted once: to rounding.
    assert!((tip.amount_m / 20e-6 - 1.0).abs() < 1e-12, "{tip:?}");
    assert!((tip.start_radius_m / 0.069 - 1.0).abs() < 1e-12, "{tip:?}");
    assert_eq!(tip.shape, ReliefShape::Parabolic);
    assert_eq!(gear2.root, None);
    // The preset's backlash: ISO/TR 10064-2's minimum for the 22/41 pair at 189 mm.
    let mesh = &relieved.network.meshes[1];
    assert!(
        (mesh.backlash_m - 0.223e-3).abs() < 1e-12,
        "{}",
        mesh.backlash_m
    );
}

#[test]
fn a_lead_modification_is_checked_and_takes_no_face_load_factor_besides() {
    let refused = |driveline: &str, path: &str, words: &str| {
        let e = over_the_preset(driveline).map(|_| ()).expect_err("refused");
        assert_eq!(e.path, path, "{e}");
        assert!(e.message.contains(words), "{e}");
    };
    refused(
        "  gears:\n    - {id: gear2, end_relief_um: 10}\n",
        "driveline.gears[0].end_relief_width_mm",
        "how far the end relief reaches",
    );
    refused(
        "  gears:\n    - {id: gear2, end_relief_um: 10, end_relief_width_mm: 15}\n",
        "driveline.gears[0].end_relief_width_mm",
        "half the face width, 14.00 mm",
    );
    let modified = over_the_preset(
        "  gears:\n    - {id: gear2, crowning_um: 8, end_relief_um: 10, end_relief_width_mm: 4}\n  \
         meshes:\n    - {id: 2-4, misalignment_um: 12}\n",
    )
    .unwrap();
    let lead = body(&modified, "gear2")
        .gear
        .as_ref()
        .unwrap()
        .geometry
        .lead;
    assert!((lead.crowning_m / 8e-6 - 1.0).abs() < 1e-12, "{lead:?}");
    assert!(
        (lead.end_relief_width_m / 4e-3 - 1.0).abs() < 1e-12,
        "{lead:?}"
    );
    assert!((modified.network.meshes[1].misalignment_m / 12e-6 - 1.0).abs() < 1e-12);
    refused(
        "  gears:\n    - {id: gear2, end_relief_um: 10, end_relief_width_mm: 2}\n",
        "driveline.gears[0].end_relief_width_mm",
        "a tenth of the face width, 2.80 mm",
    );
    refused(
        "  mesh_contact: unloaded\n  gears:\n    - {id: gear2, crowning_um: 8}\n",
        "driveline.gears[0].crowning_um",
        "uniform face",
    );
    refused(
        "  mesh_contact: unloaded\n  meshes:\n    - {id: 2-4, misalignment_um: 12}\n",
        "driveline.meshes[0].misalignment_um",
        "uniform face",
    );
    // The simulation distributes the face load itself: a face load factor besides is refused.
    let e = plan(
        "name: t\ndriveline:\n  preset: shao2022\n  meshes:\n    - {id: 2-4, misalignment_um: 12}\n\
         drive_modes: {preset: table5, only: [pto1000-g06]}\n\
         fatigue: {load_factors: {kh_beta: 1.2}}\nstages: [simulate]\n",
    )
    .map(|_| ())
    .expect_err("refused");
    assert_eq!(e.path, "fatigue.load_factors.kh_beta", "{e}");
    assert!(e.message.contains("mesh 2-4"), "{e}");
}

#[test]
fn a_gears_accuracy_grade_and_shaft_are_checked_at_their_lines_and_set_its_load_factors() {
    refused(
        "  gears:\n    - {id: gear2, accuracy_grade: 13}\n",
        "driveline.gears[0].accuracy_grade",
        5,
        "from 0 to 12",
    );
    refused(
        "  gears:\n    - id: gear2\n      shaft: {offset_mm: 20}\n",
        "driveline.gears[0].shaft.bearing_span_mm",
        6,
        "needs the bearing span",
    );
    refused(
        "  gears:\n    - id: gear2\n      shaft: {offset_mm: 40, bearing_span_mm: 100}\n",
        "driveline.gears[0].shaft.offset_mm",
        6,
        "reaches past a bearing",
    );
    refused(
        "  gears:\n    - id: gear2\n      shaft: {offset_mm: 20, bearing_span_mm: 200, arrangement_constant: 1.5}\n",
        "driveline.gears[0].shaft.arrangement_constant",
        6,
        "from −1 to 1.33",
    );
    refused(
        "  gears:\n    - id: gear2\n      shaft: {arrangement_constant: .nan}\n",
        "driveline.gears[0].shaft.arrangement_constant",
        6,
        "got NaN",
    );
    refused(
        "  gears:\n    - id: gear2\n      shaft: {offset_mm: 40, bearing_span_mm: 120}\n",
        "driveline.gears[0].shaft.offset_mm",
        6,
        "below 0.3 of the span",
    );
    refused(
        "  gears:\n    - id: gear2\n      shaft: {bearing_span_mm: 20}\n",
        "driveline.gears[0].shaft.bearing_span_mm",
        6,
        "reaches past a bearing",
    );
    // Left out: grade 7 and centred. Gear 2's f_Hβ: 0.07·√187.1 + 0.45·√28.3 + 3 = 6.35 µm at
    // grade 5 (d = 132 mm in 125–280, b = 28 mm in 20–40), 12.7 → 13 µm at grade 7, 25.4 → 25
    // at grade 9. A coarser grade raises KHβ, an offset pinion too; a given KHβ replaces it.
    let factors = |driveline: &str, fatigue: &str| {
        let p = plan(&format!(
            "name: t\ndriveline:\n  preset: shao2022\n{driveline}\
             drive_modes: {{preset: table5, only: [pto1000-g06]}}\n{fatigue}stages: [simulate]\n"
        ))
        .unwrap();
        p.modes[0].load_factors[0]
    };
    let default = factors("", "");
    assert_eq!(default.iso.tolerances[0].helix_slope_um, 13.0);
    assert_eq!(default.applied.face_contact, default.iso.face.contact);
    let coarse = factors("  gears:\n    - {id: gear2, accuracy_grade: 9}\n", "");
    assert_eq!(coarse.iso.tolerances[0].helix_slope_um, 25.0);
    assert!(coarse.applied.face_contact > default.applied.face_contact + 0.1);
    let offset = factors(
        "  gears:\n    - id: gear2\n      shaft: {offset_mm: 30, bearing_span_mm: 200}\n",
        "",
    );
    assert!(offset.iso.face.shaft_deflection_um > 2.0 * default.iso.face.shaft_deflection_um);
    let arranged = factors(
        "  gears:\n    - id: gear2\n      shaft: {offset_mm: 30, bearing_span_mm: 200, arrangement_constant: 1.33}\n",
        "",
    );
    assert!(arranged.iso.face.shaft_deflection_um > offset.iso.face.shaft_deflection_um);
    let given = factors("", "fatigue: {load_factors: {kh_beta: 1.1}}\n");
    assert_eq!(given.applied.face_contact, 1.1);
    assert_eq!(given.applied.face_bending, default.iso.face.bending);
    // A misaligned mesh is simulated in slices: its face factors are 1, ISO's stay beside them.
    let sliced = factors("  meshes:\n    - {id: 2-4, misalignment_um: 12}\n", "");
    assert_eq!(
        [sliced.applied.face_contact, sliced.applied.face_bending],
        [1.0, 1.0]
    );
    assert_eq!(sliced.origins.face_contact, FactorOrigin::Simulated);
    assert_eq!(sliced.iso.face.contact, default.iso.face.contact);
}
