//! The `sensitivity` section: one parameter at a time around the baseline, each at a low and a
//! high value, every point a plan of its own ([`SensitivityPoint`]); the default parameters are
//! the assumed ones of `docs/parameters.md` with their plausible ranges ([`DEFAULT_PARAMETERS`]).

use super::{value_at, value_at_mut, PlanContext};
use crate::plan::{Plan, PlanError};
use crate::spec::{SensitivityParameterSpec, SensitivitySpec};
use serde_yaml::Value;

/// How a default parameter's range is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// ± this fraction of the value.
    Relative(f64),
    /// From the first to the second value.
    Between(f64, f64),
}

/// The assumed parameters of the `shao2022` driveline and the `diesel-6cyl` engine
/// (`docs/parameters.md`, "Assumed"), each with its plausible range and why. A default path the
/// complete file does not hold (another network) is left out, and so is one of a gear position
/// (`couplings[sleeve-1000]`, `positions[pto1000]`) that none of the study's drive modes runs in:
/// it could not move them.
pub const DEFAULT_PARAMETERS: &[(&str, Range, &str)] = &[
    (
        "driveline.gears[0].lumped_mass_kg",
        Range::Relative(0.3),
        "shaft and bearing share lumped on gear 1: ±30 %",
    ),
    (
        "driveline.gears[1].lumped_mass_kg",
        Range::Relative(0.3),
        "shaft and bearing share lumped on gear 2: ±30 %",
    ),
    (
        "driveline.gears[2].lumped_mass_kg",
        Range::Relative(0.3),
        "shaft and bearing share lumped on gear 3: ±30 %",
    ),
    (
        "driveline.gears[3].lumped_mass_kg",
        Range::Relative(0.3),
        "shaft and bearing share lumped on gear 4: ±30 %",
    ),
    (
        "driveline.gears[4].lumped_mass_kg",
        Range::Relative(0.3),
        "shaft share lumped on gear 5: ±30 %",
    ),
    (
        "driveline.bodies[engine].inertia_kg_m2",
        Range::Between(2.0, 3.0),
        "flywheel 1.5–2 plus crank train 0.5–1 kg·m²",
    ),
    (
        "driveline.bodies[load].inertia_kg_m2",
        Range::Relative(0.3),
        "the bench's loading motor and PTO stub: ±30 %",
    ),
    (
        "driveline.couplings[clutch].stiffness_nm_per_rad",
        Range::Relative(0.3),
        "shaft 1.7e4 N·m/rad in series with a wet clutch of uncertain stiffness: ±30 %",
    ),
    (
        "driveline.couplings[clutch].damping_nm_s_per_rad",
        Range::Relative(0.5),
        "3–9 % of the first mode's critical damping: ±50 %",
    ),
    (
        "driveline.couplings[coupling].stiffness_nm_per_rad",
        Range::Between(2.0e4, 3.9e4),
        "the stub shaft alone (3.9e4) down to a compliant universal joint",
    ),
    (
        "driveline.couplings[coupling].damping_nm_s_per_rad",
        Range::Relative(0.5),
        "assumed: ±50 %",
    ),
    (
        "driveline.couplings[driving-shaft].stiffness_nm_per_rad",
        Range::Relative(0.3),
        "Ø50 × 100 mm, the length between the gears uncertain: ±30 %",
    ),
    (
        "driveline.couplings[sleeve-540].stiffness_nm_per_rad",
        Range::Relative(0.5),
        "spline teeth of the sleeve in gear 3 in half contact: ±50 %",
    ),
    (
        "driveline.couplings[sleeve-1000].stiffness_nm_per_rad",
        Range::Relative(0.5),
        "spline teeth of the sleeve in gear 4 in half contact: ±50 %",
    ),
    (
        "driveline.friction_coefficient",
        Range::Between(0.04, 0.08),
        "Benedict–Kelley for oil-lubricated case-hardened gears at these loads",
    ),
    (
        "driveline.positions[pto540].drags[0].torque_nm",
        Range::Between(1.0, 4.0),
        "churning and needle-bearing drag of the free gear 4",
    ),
    (
        "driveline.positions[pto1000].drags[0].torque_nm",
        Range::Between(1.0, 4.0),
        "churning and needle-bearing drag of the free gear 3",
    ),
    (
        "excitation.engine.harmonics[0].amplitude_ratio",
        Range::Relative(0.25),
        "firing order 3, not given by the paper: ±25 %",
    ),
    (
        "excitation.engine.harmonics[1].amplitude_ratio",
        Range::Relative(0.25),
        "firing order 6: ±25 %",
    ),
    (
        "excitation.engine.harmonics[2].amplitude_ratio",
        Range::Relative(0.25),
        "firing order 9: ±25 %",
    ),
];

/// One parameter of the study at its low and high value.
#[derive(Debug, Clone)]
pub struct SensitivityPoint {
    /// Field path of the complete file.
    pub path: String,
    /// Why this range.
    pub reason: String,
    /// The baseline's value.
    pub value: f64,
    /// The low and the high value.
    pub values: [f64; 2],
    /// The plans at the low and the high value.
    pub plans: [Plan; 2],
}

impl SensitivityPoint {
    /// The folder of the point at the low (0) or high (1) value, in the study's `sensitivity/`.
    pub fn folder(&self, end: usize) -> String {
        Self::folder_of(&self.path, end)
    }

    /// `path` with its brackets and dots as dashes, then `-low` or `-high`.
    fn folder_of(path: &str, end: usize) -> String {
        let stem: String = path
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' {
                    c
                } else {
                    '-'
                }
            })
            .collect();
        let stem = stem.replace("--", "-");
        format!("{}-{}", stem.trim_end_matches('-'), ["low", "high"][end])
    }
}

/// The parameters `spec` names (or the defaults), checked against `baseline` (the complete file of
/// the first variant) and resolved at both ends.
pub(super) fn points(
    spec: &SensitivitySpec,
    baseline: &Value,
    context: &PlanContext,
) -> Result<Vec<SensitivityPoint>, PlanError> {
    let given: Vec<(String, SensitivityParameterSpec)> = match &spec.parameters {
        Some(list) => list
            .iter()
            .enumerate()
            .map(|(i, p)| (format!("sensitivity.parameters[{i}]"), p.clone()))
            .collect(),
        None => DEFAULT_PARAMETERS
            .iter()
            .filter(|(path, _, _)| value_at(baseline, path).and_then(Value::as_f64).is_some())
            .filter(|(path, _, _)| reaches_a_mode(baseline, path))
            .map(|&(path, range, reason)| {
                let (low, high, relative) = match range {
                    Range::Relative(r) => (None, None, Some(crate::spec::Positive(r))),
                    Range::Between(l, h) => (Some(l), Some(h), None),
                };
                (
                    "sensitivity".to_string(),
                    SensitivityParameterSpec {
                        path: path.into(),
                        low,
                        high,
                        relative,
                        absolute: None,
                        reason: Some(reason.into()),
                    },
                )
            })
            .collect(),
    };
    given
        .into_iter()
        .map(|(at, p)| point(&at, &p, baseline, context))
        .collect()
}

/// Whether a default `path` can move one of `baseline`'s drive modes: not when it belongs to a
/// shiftable coupling or a position that none of them runs in.
fn reaches_a_mode(baseline: &Value, path: &str) -> bool {
    let positions: Vec<&str> = baseline
        .get("drive_modes")
        .and_then(Value::as_sequence)
        .into_iter()
        .flatten()
        .filter_map(|m| m.get("gear_position").and_then(Value::as_str))
        .collect();
    let driveline = baseline.get("driveline");
    let position_of = |name: &str| {
        driveline
            .and_then(|d| d.get("positions"))
            .and_then(Value::as_sequence)
            .into_iter()
            .flatten()
            .filter(|p| {
                p.get("engage")
                    .and_then(Value::as_sequence)
                    .is_some_and(|e| e.iter().any(|x| x.as_str() == Some(name)))
            })
            .filter_map(|p| p.get("id").and_then(Value::as_str))
            .collect::<Vec<_>>()
    };
    let item = |list: &str| {
        path.strip_prefix(&format!("driveline.{list}["))
            .and_then(|rest| rest.split_once(']'))
            .map(|(id, _)| id)
    };
    if let Some(position) = item("positions") {
        return positions.contains(&position);
    }
    if let Some(coupling) = item("couplings") {
        let engaged_in = position_of(coupling);
        return engaged_in.is_empty() || engaged_in.iter().any(|p| positions.contains(p));
    }
    true
}

fn point(
    at: &str,
    p: &SensitivityParameterSpec,
    baseline: &Value,
    context: &PlanContext,
) -> Result<SensitivityPoint, PlanError> {
    let value = context.number_at(baseline, &p.path, at)?;
    let values = match (p.low, p.high, p.relative, p.absolute) {
        (Some(l), Some(h), None, None) => [l, h],
        (None, None, Some(r), None) => [value * (1.0 - r.0), value * (1.0 + r.0)],
        (None, None, None, Some(a)) => [value - a.0, value + a.0],
        _ => {
            return Err(context.error(
                at.to_string(),
                "expected `low` and `high`, or `relative`, or `absolute`".into(),
            ))
        }
    };
    if !(values[0].is_finite() && values[1].is_finite() && values[0] < values[1]) {
        return Err(context.error(
            at.to_string(),
            format!(
                "expected a finite low below the high, got {} and {}",
                values[0], values[1]
            ),
        ));
    }
    let folder = |end: usize| SensitivityPoint::folder_of(&p.path, end);
    let resolve = |end: usize| {
        let mut doc = baseline.clone();
        *value_at_mut(&mut doc, &p.path).expect("found above") = Value::from(values[end]);
        context
            .resolve_point(doc, &format!("sensitivity/{}", folder(end)))
            .map_err(|e| {
                context.error(
                    at.to_string(),
                    format!(
                        "`{}` = {} ({}): {}{}",
                        p.path,
                        values[end],
                        ["low", "high"][end],
                        if e.path.is_empty() {
                            String::new()
                        } else {
                            format!("{}: ", e.path)
                        },
                        e.message
                    ),
                )
            })
    };
    Ok(SensitivityPoint {
        path: p.path.clone(),
        reason: p.reason.clone().unwrap_or_default(),
        value,
        values,
        plans: [resolve(0)?, resolve(1)?],
    })
}
