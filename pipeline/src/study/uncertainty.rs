//! The `uncertainty` section: the uncertain parameters' distributions about the baseline,
//! sampled by Latin hypercube, every sample a plan of its own ([`UncertaintyStudy`]).

use super::{holds_whole_number, set_number, PlanContext};
use crate::plan::{Plan, PlanError};
use crate::spec::{DistributionKind, UncertaintySpec};
use ptolife_stages::uncertainty::{latin_hypercube, Distribution, ParameterDistribution};
use serde_yaml::Value;

/// One sample: the parameters' values and the plan they give.
#[derive(Debug, Clone)]
pub struct UncertaintySample {
    /// One value per parameter, in the section's order.
    pub values: Vec<f64>,
    /// The baseline with those values.
    pub plan: Plan,
}

/// The resolved `uncertainty` section.
#[derive(Debug, Clone)]
pub struct UncertaintyStudy {
    /// Each parameter's field path and distribution.
    pub parameters: Vec<(String, ParameterDistribution)>,
    /// The Latin hypercube's seed.
    pub seed: u64,
    /// The samples.
    pub samples: Vec<UncertaintySample>,
}

impl UncertaintyStudy {
    /// The folder of sample `i` in the study's `uncertainty/`.
    pub fn folder(i: usize) -> String {
        format!("sample-{:03}", i + 1)
    }
}

/// `spec` checked against `baseline` (the complete file of the first variant), sampled and
/// resolved.
pub(super) fn study(
    spec: &UncertaintySpec,
    baseline: &Value,
    context: &PlanContext,
) -> Result<UncertaintyStudy, PlanError> {
    if spec.samples < 2 {
        return Err(context.error(
            "uncertainty.samples".into(),
            format!(
                "expected at least 2 samples (the convergence column compares N with N/2), got {}",
                spec.samples
            ),
        ));
    }
    if spec.parameters.is_empty() {
        return Err(context.error(
            "uncertainty.parameters".into(),
            "expected at least one uncertain parameter".into(),
        ));
    }
    let mut parameters = Vec::new();
    for (i, p) in spec.parameters.iter().enumerate() {
        let at = format!("uncertainty.parameters[{i}]");
        let value = context.number_at(baseline, &p.path, &at)?;
        let need = |field: &str, x: Option<f64>| {
            x.ok_or_else(|| {
                context.error(
                    format!("{at}.{field}"),
                    format!("expected `{field}` for a {:?} distribution", p.distribution)
                        .to_lowercase(),
                )
            })
        };
        let distribution = match p.distribution {
            DistributionKind::Normal => Distribution::Normal {
                mean: p.mean.unwrap_or(value),
                std: need("std", p.std.map(|s| s.0))?,
            },
            DistributionKind::LogNormal => Distribution::LogNormal {
                median: p.median.map_or(value, |m| m.0),
                sigma: need("sigma", p.sigma.map(|s| s.0))?,
            },
            DistributionKind::Uniform => Distribution::Uniform {
                low: need("low", p.low)?,
                high: need("high", p.high)?,
            },
        };
        if let (Some(low), Some(high)) = (p.low, p.high) {
            if !(low.is_finite() && high.is_finite() && low <= high) {
                return Err(context.error(
                    at,
                    format!("expected finite bounds, low at most high, got {low} and {high}"),
                ));
            }
        }
        parameters.push((
            p.path.clone(),
            ParameterDistribution {
                distribution,
                low: p.low,
                high: p.high,
            },
        ));
    }
    let distributions: Vec<ParameterDistribution> = parameters.iter().map(|p| p.1).collect();
    // A whole-number field (an accuracy grade) takes each draw rounded to its nearest whole
    // number, and the sample records what it ran: a uniform draw from 5.5 to 8.5 is grade 6, 7
    // or 8 alike.
    let whole: Vec<bool> = parameters
        .iter()
        .map(|(path, _)| holds_whole_number(baseline, path))
        .collect();
    let points: Vec<Vec<f64>> = latin_hypercube(&distributions, spec.samples as usize, spec.seed)
        .into_iter()
        .map(|draw| {
            draw.iter()
                .zip(&whole)
                .map(|(&v, &whole)| if whole { v.round() } else { v })
                .collect()
        })
        .collect();
    let samples = points
        .into_iter()
        .enumerate()
        .map(|(i, values)| {
            let mut doc = baseline.clone();
            for ((path, _), &v) in parameters.iter().zip(&values) {
                set_number(&mut doc, path, v);
            }
            let folder = format!("uncertainty/{}", UncertaintyStudy::folder(i));
            let plan = context.resolve_point(doc, &folder).map_err(|e| {
                context.error(
                    "uncertainty".into(),
                    format!(
                        "sample {} ({}): {}{}",
                        i + 1,
                        parameters
                            .iter()
                            .zip(&values)
                            .map(|((p, _), v)| format!("{p} = {v}"))
                            .collect::<Vec<_>>()
                            .join(", "),
                        if e.path.is_empty() {
                            String::new()
                        } else {
                            format!("{}: ", e.path)
                        },
                        e.message
                    ),
                )
            })?;
            Ok(UncertaintySample { values, plan })
        })
        .collect::<Result<_, PlanError>>()?;
    Ok(UncertaintyStudy {
        parameters,
        seed: spec.seed,
        samples,
    })
}
