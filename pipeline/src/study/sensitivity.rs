//! The `sensitivity` section: one parameter at a time around the baseline, each at a low and a
//! high value, every point a plan of its own ([`SensitivityPoint`]); the default parameters are
//! the assumed ones of `docs/parameters.md` with their plausible ranges ([`DEFAULT_PARAMETERS`]).

use super::{holds_whole_number, number_of, set_number, PlanContext};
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

/// One assumed parameter of the default set, with its plausible range and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultParameter {
    /// Field path of the complete file; an S-N curve's stands for its knee stress
    /// ([`super::number_of`]).
    pub path: &'static str,
    /// What it is, in words, for the tornado chart.
    pub label: &'static str,
    /// Its plausible range.
    pub range: Range,
    /// Why that range.
    pub reason: &'static str,
}

/// The assumed parameters of the `shao2022` driveline, the `diesel-6cyl` engine and the rating
/// (`docs/parameters.md`, "Assumed" and the fatigue chain), each with its plausible range and
/// why: what moves the dynamics, and what rates the stresses (the material's strength grade, the
/// oil, the roughness, the accuracy grades behind the load factors, the assumed 540 pair's face
/// and bores). A default path the complete file does not hold (another network) is left out,
/// and so is one of a gear position (`couplings[sleeve-1000]`, `positions[pto1000]`) that none
/// of the study's drive modes runs in, and the accuracy grade of a gear none of them loads: it
/// could not move them.
pub const DEFAULT_PARAMETERS: &[DefaultParameter] = &[
    DefaultParameter {
        path: "driveline.gears[0].lumped_mass_kg",
        label: "lumped mass on gear 1",
        range: Range::Relative(0.3),
        reason: "shaft and bearing share lumped on gear 1: ±30 %",
    },
    DefaultParameter {
        path: "driveline.gears[1].lumped_mass_kg",
        label: "lumped mass on gear 2",
        range: Range::Relative(0.3),
        reason: "shaft and bearing share lumped on gear 2: ±30 %",
    },
    DefaultParameter {
        path: "driveline.gears[2].lumped_mass_kg",
        label: "lumped mass on gear 3",
        range: Range::Relative(0.3),
        reason: "shaft and bearing share lumped on gear 3: ±30 %",
    },
    DefaultParameter {
        path: "driveline.gears[3].lumped_mass_kg",
        label: "lumped mass on gear 4",
        range: Range::Relative(0.3),
        reason: "shaft and bearing share lumped on gear 4: ±30 %",
    },
    DefaultParameter {
        path: "driveline.gears[4].lumped_mass_kg",
        label: "lumped mass on gear 5",
        range: Range::Relative(0.3),
        reason: "shaft share lumped on gear 5: ±30 %",
    },
    DefaultParameter {
        path: "driveline.bodies[engine].inertia_kg_m2",
        label: "engine inertia",
        range: Range::Between(2.0, 3.0),
        reason: "flywheel 1.5–2 plus crank train 0.5–1 kg·m²",
    },
    DefaultParameter {
        path: "driveline.bodies[load].inertia_kg_m2",
        label: "load inertia",
        range: Range::Relative(0.3),
        reason: "the bench's loading motor and PTO stub: ±30 %",
    },
    DefaultParameter {
        path: "driveline.couplings[clutch].stiffness_nm_per_rad",
        label: "clutch stiffness",
        range: Range::Relative(0.3),
        reason: "shaft 1.7e4 N·m/rad in series with a wet clutch of uncertain stiffness: ±30 %",
    },
    DefaultParameter {
        path: "driveline.couplings[clutch].damping_nm_s_per_rad",
        label: "clutch damping",
        range: Range::Relative(0.5),
        reason: "3–9 % of the first mode's critical damping: ±50 %",
    },
    DefaultParameter {
        path: "driveline.couplings[coupling].stiffness_nm_per_rad",
        label: "PTO coupling stiffness",
        range: Range::Between(2.0e4, 3.9e4),
        reason: "the stub shaft alone (3.9e4) down to a compliant universal joint",
    },
    DefaultParameter {
        path: "driveline.couplings[coupling].damping_nm_s_per_rad",
        label: "PTO coupling damping",
        range: Range::Relative(0.5),
        reason: "assumed: ±50 %",
    },
    DefaultParameter {
        path: "driveline.couplings[driving-shaft].stiffness_nm_per_rad",
        label: "driving-shaft stiffness",
        range: Range::Relative(0.3),
        reason: "Ø50 × 100 mm, the length between the gears uncertain: ±30 %",
    },
    DefaultParameter {
        path: "driveline.couplings[sleeve-540].stiffness_nm_per_rad",
        label: "sleeve spline stiffness (540)",
        range: Range::Relative(0.5),
        reason: "spline teeth of the sleeve in gear 3 in half contact: ±50 %",
    },
    DefaultParameter {
        path: "driveline.couplings[sleeve-1000].stiffness_nm_per_rad",
        label: "sleeve spline stiffness (1000)",
        range: Range::Relative(0.5),
        reason: "spline teeth of the sleeve in gear 4 in half contact: ±50 %",
    },
    DefaultParameter {
        path: "driveline.friction_coefficient",
        label: "tooth friction coefficient",
        range: Range::Between(0.04, 0.08),
        reason: "Benedict–Kelley for oil-lubricated case-hardened gears at these loads",
    },
    DefaultParameter {
        path: "driveline.positions[pto540].drags[0].torque_nm",
        label: "free-gear drag (540)",
        range: Range::Between(1.0, 4.0),
        reason: "churning and needle-bearing drag of the free gear 4",
    },
    DefaultParameter {
        path: "driveline.positions[pto1000].drags[0].torque_nm",
        label: "free-gear drag (1000)",
        range: Range::Between(1.0, 4.0),
        reason: "churning and needle-bearing drag of the free gear 3",
    },
    DefaultParameter {
        path: "excitation.engine.harmonics[0].amplitude_ratio",
        label: "firing order 3 amplitude",
        range: Range::Relative(0.25),
        reason: "firing order 3, not given by the paper: ±25 %",
    },
    DefaultParameter {
        path: "excitation.engine.harmonics[1].amplitude_ratio",
        label: "firing order 6 amplitude",
        range: Range::Relative(0.25),
        reason: "firing order 6: ±25 %",
    },
    DefaultParameter {
        path: "excitation.engine.harmonics[2].amplitude_ratio",
        label: "firing order 9 amplitude",
        range: Range::Relative(0.25),
        reason: "firing order 9: ±25 %",
    },
    DefaultParameter {
        path: "driveline.gears[0].face_width_mm",
        label: "face width of gear 1",
        range: Range::Between(24.0, 32.0),
        reason: "the 540 pair is not in the paper; its 28 mm is the 22/41 pair's: ±4 mm",
    },
    DefaultParameter {
        path: "driveline.gears[2].face_width_mm",
        label: "face width of gear 3",
        range: Range::Between(24.0, 32.0),
        reason: "the 540 pair is not in the paper; its 28 mm is the 22/41 pair's: ±4 mm",
    },
    DefaultParameter {
        path: "driveline.gears[0].bore_mm",
        label: "bore of gear 1",
        range: Range::Between(45.0, 55.0),
        reason: "the Ø50 driving shaft is assumed: ±5 mm (the rim under the teeth, YB)",
    },
    DefaultParameter {
        path: "driveline.gears[2].bore_mm",
        label: "bore of gear 3",
        range: Range::Between(65.0, 75.0),
        reason: "a Ø60 driven shaft and a needle bearing are assumed: ±5 mm",
    },
    DefaultParameter {
        path: "driveline.gears[0].accuracy_grade",
        label: "accuracy grade of gear 1",
        range: Range::Between(6.0, 8.0),
        reason: "ISO 1328-1 grade 7 assumed (hobbed, shaved, case-hardened): 6 if ground, 8 if not finished after hardening",
    },
    DefaultParameter {
        path: "driveline.gears[1].accuracy_grade",
        label: "accuracy grade of gear 2",
        range: Range::Between(6.0, 8.0),
        reason: "ISO 1328-1 grade 7 assumed: 6 if ground, 8 if not finished after hardening",
    },
    DefaultParameter {
        path: "driveline.gears[2].accuracy_grade",
        label: "accuracy grade of gear 3",
        range: Range::Between(6.0, 8.0),
        reason: "ISO 1328-1 grade 7 assumed: 6 if ground, 8 if not finished after hardening",
    },
    DefaultParameter {
        path: "driveline.gears[3].accuracy_grade",
        label: "accuracy grade of gear 4",
        range: Range::Between(6.0, 8.0),
        reason: "ISO 1328-1 grade 7 assumed: 6 if ground, 8 if not finished after hardening",
    },
    DefaultParameter {
        path: "fatigue.material.contact",
        label: "flank strength σHlim",
        range: Range::Between(1300.0, 1650.0),
        reason: "ISO 6336-5, case-hardened wrought steel: ML 1300, MQ 1500, ME 1650 MPa; the curve scaled with its knee",
    },
    DefaultParameter {
        path: "fatigue.material.bending",
        label: "root strength σFE = 2·σFlim",
        range: Range::Between(624.0, 1050.0),
        reason: "ISO 6336-5, case-hardened wrought steel: σFlim ML 312, MQ 425–500, ME 525 MPa; the curve scaled with its knee",
    },
    DefaultParameter {
        path: "fatigue.strength.lubricant.viscosity_40c_mm2_per_s",
        label: "oil viscosity ν40",
        range: Range::Between(46.0, 100.0),
        reason: "from an ISO VG 46 hydraulic oil to a VG 100 gear oil; tractor transmission oils are 55–65 mm²/s",
    },
    DefaultParameter {
        path: "fatigue.strength.flank_roughness_rz_um",
        label: "flank roughness Rz",
        range: Range::Between(2.0, 8.0),
        reason: "ground Ra 0.35 µm to shaved and not ground Ra 1.3 µm, Rz = 6·Ra (ISO/TR 6336-30)",
    },
    DefaultParameter {
        path: "fatigue.strength.root_roughness_rz_um",
        label: "root roughness Rz",
        range: Range::Between(6.0, 19.0),
        reason: "hobbed roots Ra 1.0 to 3.2 µm, Rz = 6·Ra",
    },
];

/// One parameter of the study at its low and high value.
#[derive(Debug, Clone)]
pub struct SensitivityPoint {
    /// Field path of the complete file.
    pub path: String,
    /// What it is, in words: the default's, the section's `label`, or else the path.
    pub label: String,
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
/// the first variant, whose plan is `base`) and resolved at both ends.
pub(super) fn points(
    spec: &SensitivitySpec,
    baseline: &Value,
    base: &Plan,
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
            // A range is the preset's; a baseline outside it (another steel, another gear set)
            // is not what it was drawn for.
            .filter(|d| {
                number_of(baseline, d.path).is_some_and(|value| match d.range {
                    Range::Relative(_) => true,
                    Range::Between(low, high) => (low..=high).contains(&value),
                })
            })
            .filter(|d| reaches_a_mode(baseline, d.path))
            .map(|d| {
                let (low, high, relative) = match d.range {
                    Range::Relative(r) => (None, None, Some(crate::spec::Positive(r))),
                    Range::Between(l, h) => (Some(l), Some(h), None),
                };
                (
                    "sensitivity".to_string(),
                    SensitivityParameterSpec {
                        path: d.path.into(),
                        label: Some(d.label.into()),
                        low,
                        high,
                        relative,
                        absolute: None,
                        reason: Some(d.reason.into()),
                    },
                )
            })
            .collect(),
    };
    let points = given
        .into_iter()
        .map(|(at, p)| point(&at, &p, baseline, context))
        .collect::<Result<Vec<_>, _>>()?;
    if spec.parameters.is_some() {
        return Ok(points);
    }
    // A gear's accuracy grade acts only through the load factors its pairs apply: a default
    // grade that moves none in any of the study's modes (the idle pair's gears, in a study of
    // one position; every gear where `fatigue.load_factors` gives all four) could not move them
    // either, and is left out.
    let factors = |plan: &Plan| {
        plan.modes
            .iter()
            .map(|m| m.load_factors.iter().map(|f| f.applied).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    };
    let baseline_factors = factors(base);
    Ok(points
        .into_iter()
        .filter(|p| {
            !p.path.ends_with(".accuracy_grade")
                || p.plans.iter().any(|plan| factors(plan) != baseline_factors)
        })
        .collect())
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
    if holds_whole_number(baseline, &p.path) && values.iter().any(|v| v.fract() != 0.0) {
        return Err(context.error(
            at.to_string(),
            format!(
                "`{}` is a whole number: expected whole numbers at both ends, got {} and {}",
                p.path, values[0], values[1]
            ),
        ));
    }
    let folder = |end: usize| SensitivityPoint::folder_of(&p.path, end);
    let resolve = |end: usize| {
        let mut doc = baseline.clone();
        set_number(&mut doc, &p.path, values[end]);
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
        label: p.label.clone().unwrap_or_else(|| p.path.clone()),
        reason: p.reason.clone().unwrap_or_default(),
        value,
        values,
        plans: [resolve(0)?, resolve(1)?],
    })
}
