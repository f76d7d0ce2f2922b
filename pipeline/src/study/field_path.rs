//! Field paths of the complete file (`driveline.couplings[clutch].stiffness_nm_per_rad`): what
//! a variant, a sensitivity point, an uncertainty sample or a calibration changes, read and set.

use serde_yaml::Value;

/// The sections of the complete file that only rate the stresses: a point or sample that
/// changes nothing else is rated on the baseline's simulated stresses and counted cycles.
pub const RATING_ONLY: [&str; 5] = [
    "fatigue.material",
    "fatigue.strength",
    "fatigue.scatter",
    "fatigue.miner",
    "fatigue.required_life_h",
];

/// Whether field path `path` lies in one of the [`RATING_ONLY`] sections.
pub fn rates_only(path: &str) -> bool {
    RATING_ONLY.iter().any(|section| in_section(path, section))
}

/// Whether field path `path` is `section` or lies within it (`section.…`, `section[…]`).
fn in_section(path: &str, section: &str) -> bool {
    path.strip_prefix(section)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with(['.', '[']))
}

/// Whether field path `path` changes only what sets the stresses from the simulation, or what
/// rates them: a gear's accuracy grade or shaft (the load factors), `fatigue.load_factors`, or
/// a [`RATING_ONLY`] section. None of them moves the dynamics.
pub fn sets_only_the_stresses(path: &str) -> bool {
    rates_only(path)
        || in_section(path, "fatigue.load_factors")
        || path
            .strip_prefix("driveline.gears[")
            .and_then(|rest| rest.split_once("]."))
            .is_some_and(|(_, field)| field == "accuracy_grade" || in_section(field, "shaft"))
}

/// The number field path `path` stands for in `doc`: the number there or, where the path names
/// an S-N curve (`fatigue.material.contact`, a mapping with `points`), the stress of its knee,
/// its last point \[MPa\], which is σHlim of a contact curve and σFE = 2·σFlim of a bending one.
pub fn number_of(doc: &Value, path: &str) -> Option<f64> {
    let value = value_at(doc, path)?;
    match value.get("points") {
        Some(points) => curve_stresses(points)?.last().copied(),
        None => value.as_f64(),
    }
}

/// Set the number `path` stands for ([`number_of`]) to `value`. A curve is scaled as a whole,
/// every point's stress by `value` over its knee's: a material's strength grade moves its curve,
/// and the life factors the curve's shape carries (ZNT, YNT) stay. A field holding a whole
/// number (an accuracy grade) takes `value` rounded to one.
pub fn set_number(doc: &mut Value, path: &str, value: f64) {
    let field = value_at_mut(doc, path).expect("checked by number_of");
    if let Some(points) = field.get_mut("points") {
        let knee = curve_stresses(points)
            .and_then(|s| s.last().copied())
            .expect("checked by number_of");
        for point in points.as_sequence_mut().into_iter().flatten() {
            if let Some(stress) = point.get("stress_mpa").and_then(Value::as_f64) {
                point["stress_mpa"] = Value::from(stress * (value / knee));
            }
        }
    } else if field.is_i64() || field.is_u64() {
        *field = Value::from(value.round() as i64);
    } else {
        *field = Value::from(value);
    }
}

/// Whether the number at `path` of `doc` is a whole number (an integer field).
pub fn holds_whole_number(doc: &Value, path: &str) -> bool {
    value_at(doc, path).is_some_and(|v| v.is_i64() || v.is_u64())
}

/// The stress of each point of a curve's `points` \[MPa\]: given, or from the one before along
/// the given slope k, S = S_prev·(N/N_prev)^(−1/k); `None` when a point has neither.
fn curve_stresses(points: &Value) -> Option<Vec<f64>> {
    let mut stresses: Vec<f64> = Vec::new();
    let mut previous_cycles = 0.0;
    for point in points.as_sequence()? {
        let cycles = point.get("cycles").and_then(Value::as_f64)?;
        let stress = match point.get("stress_mpa").and_then(Value::as_f64) {
            Some(s) => s,
            None => {
                let slope = point.get("slope").and_then(Value::as_f64)?;
                stresses.last()? * (cycles / previous_cycles).powf(-1.0 / slope)
            }
        };
        stresses.push(stress);
        previous_cycles = cycles;
    }
    Some(stresses)
}

/// The value at field path `path` (`a.b[2].c`) of `doc`.
pub fn value_at<'v>(doc: &'v Value, path: &str) -> Option<&'v Value> {
    path_steps(path).try_fold(doc, |v, step| match step {
        Step::Key(k) => v.get(k),
        Step::Index(i) => v.get(i),
        Step::Id(id) => v
            .as_sequence()?
            .iter()
            .find(|item| item.get("id").and_then(Value::as_str) == Some(id)),
    })
}

/// The same, to change it.
pub fn value_at_mut<'v>(doc: &'v mut Value, path: &str) -> Option<&'v mut Value> {
    path_steps(path).try_fold(doc, |v, step| match step {
        Step::Key(k) => v.get_mut(k),
        Step::Index(i) => v.get_mut(i),
        Step::Id(id) => v
            .as_sequence_mut()?
            .iter_mut()
            .find(|item| item.get("id").and_then(Value::as_str) == Some(id)),
    })
}

enum Step<'p> {
    Key(&'p str),
    Index(usize),
    /// The item of a list whose `id` is this: `couplings[clutch]`.
    Id(&'p str),
}

/// `a.b[2].c` as `a`, `b`, 2, `c`; `couplings[clutch]` as `couplings`, the item of id `clutch`.
fn path_steps(path: &str) -> impl Iterator<Item = Step<'_>> {
    path.split('.').flat_map(|part| {
        let (key, indices) = part.split_once('[').unwrap_or((part, ""));
        std::iter::once(Step::Key(key)).chain(indices.split('[').filter(|s| !s.is_empty()).map(
            |i| {
                let i = i.trim_end_matches(']');
                i.parse().map_or(Step::Id(i), Step::Index)
            },
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_paths_reach_into_maps_and_lists() {
        let mut doc: Value = serde_yaml::from_str("a: {b: [{c: 1}, {c: 2.5}]}\nd: 3\n").unwrap();
        assert_eq!(
            value_at(&doc, "a.b[1].c").and_then(Value::as_f64),
            Some(2.5)
        );
        assert_eq!(value_at(&doc, "d").and_then(Value::as_f64), Some(3.0));
        assert!(value_at(&doc, "a.b[2].c").is_none() && value_at(&doc, "a.b[x]").is_none());
        *value_at_mut(&mut doc, "a.b[0].c").unwrap() = Value::from(7.0);
        assert_eq!(
            value_at(&doc, "a.b[0].c").and_then(Value::as_f64),
            Some(7.0)
        );
    }

    #[test]
    fn only_the_rating_sections_rate_only() {
        assert!(rates_only("fatigue.material.contact") && rates_only("fatigue.material"));
        assert!(rates_only(
            "fatigue.strength.lubricant.viscosity_40c_mm2_per_s"
        ));
        // Another section that starts with the same letters, and the load factors, which set
        // the stresses, do not.
        assert!(!rates_only("fatigue.materials") && !rates_only("fatigue.load_factors.kh_beta"));
        assert!(!rates_only("driveline.gears[0].accuracy_grade"));
        // A grade, a shaft and a load factor set the stresses, a face width the dynamics.
        for path in [
            "driveline.gears[0].accuracy_grade",
            "driveline.gears[gear1].shaft.offset_mm",
            "fatigue.load_factors.kh_beta",
            "fatigue.material.contact",
        ] {
            assert!(sets_only_the_stresses(path), "{path}");
        }
        for path in [
            "driveline.gears[0].face_width_mm",
            "driveline.gears[0].accuracy_grades",
            "driveline.friction_coefficient",
        ] {
            assert!(!sets_only_the_stresses(path), "{path}");
        }
    }

    #[test]
    fn a_curve_stands_for_its_knee_and_is_scaled_whole() {
        // The knee given by a slope: 860·(3e6/1e3)^(−1/8.74) before it is 2150.4 at 1e3; the
        // knee is the last point's stress, found from the one before it.
        let mut doc: Value = serde_yaml::from_str(
            "c: {points: [{cycles: 1.0e3, stress_mpa: 2150.0}, {cycles: 3.0e6, slope: 8.74}]}\n\
             g: 7\n",
        )
        .unwrap();
        let knee = 2150.0 * (3e6f64 / 1e3).powf(-1.0 / 8.74);
        assert!((number_of(&doc, "c").unwrap() - knee).abs() < 1e-9);
        set_number(&mut doc, "c", 0.5 * knee);
        // Every stress halves; the slope, and with it the life factors' line, stays.
        assert_eq!(
            value_at(&doc, "c.points[0].stress_mpa").and_then(Value::as_f64),
            Some(1075.0)
        );
        assert_eq!(
            value_at(&doc, "c.points[1].slope").and_then(Value::as_f64),
            Some(8.74)
        );
        assert!((number_of(&doc, "c").unwrap() - 0.5 * knee).abs() < 1e-9);
        // A whole-number field stays one.
        assert!(holds_whole_number(&doc, "g") && !holds_whole_number(&doc, "c"));
        set_number(&mut doc, "g", 6.0);
        assert_eq!(value_at(&doc, "g").and_then(Value::as_i64), Some(6));
    }
}
