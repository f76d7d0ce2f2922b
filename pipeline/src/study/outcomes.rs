//! The study's own tables from its runs' reports: the baseline's limiting row at both ends of
//! each sensitivity point, each of its gears over the uncertainty samples, and the drive mode
//! that limits a duty-cycle row.

use super::Study;
use crate::plan::Plan;
use crate::run::RunReport;
use ptolife_reports::{DamageRow, SensitivityRow, UncertaintyRow, VariantOutcome};
use ptolife_stages::fatigue::damage::{limiting_duty_cycle, GearDutyCycle};

/// The baseline's limiting row at both ends of every sensitivity point of `study`, from the
/// points' runs (`reports`, in the points' order).
pub(super) fn sensitivity_rows(
    study: &Study,
    baseline: &VariantOutcome,
    reports: &[[RunReport; 2]],
) -> Vec<SensitivityRow> {
    let Some(limiting) = limiting_duty_cycle(&baseline.duty_cycle) else {
        return Vec::new();
    };
    let required_life_h = study.variants[0].plan.fatigue.rating.required_life_h;
    let mut rows = Vec::new();
    for (point, ends_run) in study.sensitivity.iter().zip(reports) {
        let mut ends = [(f64::NAN, None); 2];
        for (end, report) in ends_run.iter().enumerate() {
            let same = report
                .duty_cycle
                .iter()
                .find(|r| r.gear == limiting.gear && r.failure == limiting.failure);
            ends[end] = same.map_or((f64::NAN, None), |r| {
                (r.damage.life_hours, r.damage.safety_factor)
            });
        }
        rows.push(SensitivityRow {
            parameter: point.path.clone(),
            label: point.label.clone(),
            reason: point.reason.clone(),
            value: point.value,
            low: point.values[0],
            high: point.values[1],
            gear: limiting.gear.clone(),
            failure_mode: limiting.failure,
            life_hours: [limiting.damage.life_hours, ends[0].0, ends[1].0],
            safety_factor: [limiting.damage.safety_factor, ends[0].1, ends[1].1],
            required_life_h,
        });
    }
    rows
}

/// Each of the baseline's gears and failure modes over the uncertainty samples of `study`, from
/// the samples' runs (`reports`), and the index of the baseline's limiting one.
pub(super) fn uncertainty_rows(
    study: &Study,
    baseline: &VariantOutcome,
    reports: &[RunReport],
) -> Option<(Vec<UncertaintyRow>, usize)> {
    study.uncertainty.as_ref()?;
    let duty: Vec<&Vec<GearDutyCycle>> = reports.iter().map(|r| &r.duty_cycle).collect();
    let required_life_h = study.variants[0].plan.fatigue.rating.required_life_h;
    let rows: Vec<UncertaintyRow> = baseline
        .duty_cycle
        .iter()
        .map(|row| {
            let same: Vec<_> = duty
                .iter()
                .map(|d| {
                    d.iter()
                        .find(|r| r.gear == row.gear && r.failure == row.failure)
                        .map(|r| r.damage)
                })
                .collect();
            let probabilities: Option<Vec<f64>> = same
                .iter()
                .map(|d| d.and_then(|d| d.failure_probability))
                .collect();
            UncertaintyRow {
                gear: row.gear.clone(),
                failure_mode: row.failure,
                lives_h: same
                    .iter()
                    .map(|d| d.map_or(f64::NAN, |d| d.life_hours))
                    .collect(),
                failure_probabilities: probabilities,
                required_life_h,
            }
        })
        .collect();
    let limiting = limiting_duty_cycle(&baseline.duty_cycle)
        .and_then(|l| {
            rows.iter()
                .position(|r| r.gear == l.gear && r.failure_mode == l.failure)
        })
        .unwrap_or(0);
    Some((rows, limiting))
}

/// The drive mode with the largest share of `row`'s duty-cycle damage (hours × damage per hour);
/// `None` when no mode adds any.
pub(super) fn limiting_mode(
    plan: &Plan,
    damage: &[DamageRow],
    row: &GearDutyCycle,
) -> Option<String> {
    plan.modes
        .iter()
        .zip(&plan.fatigue.duty_hours)
        .filter_map(|(planned, &hours)| {
            let id = &planned.mode.id;
            damage
                .iter()
                .find(|d| &d.mode_id == id && d.gear == row.gear && d.failure_mode == row.failure)
                .map(|d| (id, hours * d.damage_per_hour))
        })
        .filter(|(_, share)| *share > 0.0)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(id, _)| id.clone())
}
