//! The report's first screen: each gear and failure mode over the duty cycle against the
//! required life, pass or fail, the limiting row first; one sentence for each failing row saying
//! what limits it (the drive mode, the tooth, its stress against the permissible); and each drive
//! mode's share of the limiting row's damage.

use crate::fatigue::DamageRow;
use crate::report::{duty_hours, fixed, ReportInput, Table};
use ptolife_stages::fatigue::damage::{limiting_duty_cycle, GearDutyCycle};
use ptolife_stages::fatigue::vocabulary::FailureMode;

/// The verdict of one row: it holds when the safety factor is at least 1 (no damaging stress
/// at all holds too).
pub(crate) fn holds(row: &GearDutyCycle) -> bool {
    row.damage.safety_factor.is_none_or(|s| s >= 1.0)
}

/// The duty-cycle rows, the limiting one first, then by rising safety factor (those without one,
/// which nothing damages, last).
pub(crate) fn ordered<'a>(
    rows: &'a [GearDutyCycle],
    limiting: Option<&GearDutyCycle>,
) -> Vec<&'a GearDutyCycle> {
    let mut ordered: Vec<&GearDutyCycle> = rows.iter().collect();
    ordered.sort_by(|a, b| {
        let first = |r: &GearDutyCycle| !limiting.is_some_and(|l| std::ptr::eq(l, r));
        let s = |r: &GearDutyCycle| r.damage.safety_factor.unwrap_or(f64::INFINITY);
        first(a)
            .cmp(&first(b))
            .then(s(a).total_cmp(&s(b)))
            .then(a.damage.life_hours.total_cmp(&b.damage.life_hours))
    });
    ordered
}

/// The verdict in one sentence: `FAIL: gear1 in contact lasts 449 h (S = 0.875) of the required
/// 2000 h; 1 of the 8 rows falls short.`, or `PASS: …` naming the limiting row.
pub fn headline(rows: &[GearDutyCycle], required_life_h: f64) -> String {
    let failing = rows.iter().filter(|r| !holds(r)).count();
    let limiting = limiting_duty_cycle(rows).map_or(String::new(), |l| {
        format!(
            "{} in {} lasts {} h (S = {})",
            l.gear,
            l.failure,
            fixed(l.damage.life_hours, 0),
            l.damage.safety_factor.map_or("—".into(), |s| fixed(s, 3))
        )
    });
    let required = fixed(required_life_h, 0);
    if failing == 0 {
        format!(
            "PASS: every gear reaches the required {required} h in both failure modes; the \
             limiting, {limiting}."
        )
    } else {
        format!(
            "FAIL: {limiting} of the required {required} h; {failing} of the {} rows {} short.",
            rows.len(),
            if failing == 1 { "falls" } else { "fall" }
        )
    }
}

/// What a failure mode is called in the verdict.
fn failure_words(failure: FailureMode) -> &'static str {
    match failure {
        FailureMode::Bending => "bending (tooth root)",
        FailureMode::Contact => "contact (pitting)",
    }
}

/// The verdict table of `rows` (ordered), the first marked when it is the limiting one.
pub(crate) fn verdict_table(
    rows: &[&GearDutyCycle],
    required_life_h: f64,
    limiting: bool,
) -> Table {
    Table {
        header: [
            "gear",
            "failure mode",
            "life over the duty cycle [h]",
            "required [h]",
            "safety factor S",
            "verdict",
        ]
        .iter()
        .map(|h| h.to_string())
        .collect(),
        rows: rows
            .iter()
            .map(|r| {
                vec![
                    r.gear.clone(),
                    failure_words(r.failure).into(),
                    fixed(r.damage.life_hours, 0),
                    fixed(required_life_h, 0),
                    r.damage.safety_factor.map_or("—".into(), |s| fixed(s, 3)),
                    if holds(r) { "pass" } else { "FAIL" }.into(),
                ]
            })
            .collect(),
        marked: if limiting { vec![0] } else { Vec::new() },
    }
}

/// Each drive mode's share of `row`'s duty-cycle damage \[%\], in the summary's order (all 0
/// when nothing damages it).
pub(crate) fn damage_shares(input: &ReportInput, row: &GearDutyCycle) -> Vec<(String, f64)> {
    let damage: Vec<(String, f64)> = input
        .summary
        .iter()
        .enumerate()
        .map(|(i, mode)| {
            let hours = input.duty_hours.get(i).copied().unwrap_or(0.0);
            let d = input
                .damage
                .iter()
                .filter(|d| {
                    d.mode_id == mode.mode_id && d.gear == row.gear && d.failure_mode == row.failure
                })
                .map(|d| hours * d.damage_per_hour)
                // From +0: an empty float sum is −0, printed "-0.0".
                .fold(0.0, |a, b| a + b);
            (mode.mode_id.clone(), d)
        })
        .collect();
    let total: f64 = damage.iter().map(|d| d.1).fold(0.0, |a, b| a + b);
    damage
        .into_iter()
        .map(|(mode, d)| (mode, if total > 0.0 { 100.0 * d / total } else { 0.0 }))
        .collect()
}

/// Why a failing `row` fails: the drive mode that gives it most damage, its worst tooth there,
/// and that tooth's largest stress against the permissible stress at the knee.
pub(crate) fn failing_reason(
    input: &ReportInput,
    row: &GearDutyCycle,
    required_life_h: f64,
) -> String {
    let duty_damage = |d: &DamageRow| duty_hours(input, &d.mode_id) * d.damage_per_hour;
    let worst = input
        .damage
        .iter()
        .filter(|d| d.gear == row.gear && d.failure_mode == row.failure)
        .max_by(|a, b| duty_damage(a).total_cmp(&duty_damage(b)));
    let mut sentence = format!(
        "{} fails in {}: {} h of the required {} h, S = {}.",
        row.gear,
        failure_words(row.failure),
        fixed(row.damage.life_hours, 0),
        fixed(required_life_h, 0),
        row.damage.safety_factor.map_or("—".into(), |s| fixed(s, 3))
    );
    let Some(d) = worst else { return sentence };
    let share = damage_shares(input, row)
        .into_iter()
        .find(|(mode, _)| *mode == d.mode_id)
        .map_or(0.0, |s| s.1);
    let rating = |symbol: &str| {
        input
            .rating
            .iter()
            .find(|r| {
                r.mode_id == d.mode_id
                    && r.gear == d.gear
                    && r.failure_mode == d.failure_mode
                    && r.symbol == symbol
            })
            .map(|r| r.value)
    };
    let (stress, permissible, symbol) = match row.failure {
        FailureMode::Bending => ("root", rating("sigma_FG_reference"), "σFG"),
        FailureMode::Contact => ("contact", rating("sigma_HG_reference"), "σHG"),
    };
    let peak = rating(match row.failure {
        FailureMode::Bending => "sigma_F_max",
        FailureMode::Contact => "sigma_H_max",
    });
    sentence.push_str(&format!(
        " The largest share of its damage, {} %, comes from {}, on tooth {}",
        fixed(share, 0),
        d.mode_id,
        d.worst_tooth
    ));
    match (peak, permissible) {
        (Some(peak), Some(permissible)) => sentence.push_str(&format!(
            ", whose largest {stress} stress of {} MPa {} the {} MPa permissible at the knee \
             ({symbol}){}.",
            fixed(peak, 0),
            if peak > permissible {
                "exceeds"
            } else {
                "stays below"
            },
            fixed(permissible, 0),
            if peak > permissible {
                ""
            } else {
                ": the damage is that of its many cycles below it"
            }
        )),
        _ => sentence.push('.'),
    }
    sentence
}
