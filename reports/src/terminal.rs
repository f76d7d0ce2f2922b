//! The summary and the duty cycle as text tables for the terminal, what `ptolife run` prints
//! before its verdict; the tables' files are [`crate::tables`]'.

use crate::fatigue::DamageColumns;
use crate::tables::SummaryRow;
use ptolife_stages::fatigue::damage::{limiting_duty_cycle, GearDutyCycle};
use ptolife_stages::fatigue::vocabulary::FailureMode;

/// The summary as a text table for the terminal: the quantities of the paper's Figs. 9–11 of
/// the first loaded mesh and its pinion, and with the damage stage the largest damage per hour of
/// any loaded gear in bending and in contact, and the mode's life with the gear that sets it.
pub fn summary_text(rows: &[SummaryRow]) -> String {
    // The first loaded mesh's id, the one whose force is shown; a long id widens its column.
    let width = rows
        .iter()
        .map(|r| r.first_mesh().mesh.chars().count())
        .max()
        .unwrap_or(0)
        .max(4);
    let mut out = format!(
        "mode         {:<width$}  fm [Hz]  Fm mean [N]  Fm p05–p95 [N]   a_lat RMS pinion [g]",
        "mesh"
    );
    let with_damage = rows.iter().all(|r| r.life_hours().is_some());
    if with_damage {
        out.push_str("  D/h bending   contact   life [h]  gear");
    }
    out.push('\n');
    for r in rows {
        let first = r.first_mesh();
        let vibration = r.first_pinion().and_then(|g| g.vibration);
        let mesh = match (&first.force, vibration) {
            (Some(f), Some(v)) => format!(
                "{:>12.1} {:>8.0}–{:<8.0} {:>12.2}",
                f.force_n.mean, f.force_n.p05, f.force_n.p95, v[0].rms
            ),
            _ => "           –                –                 –".to_string(),
        };
        out.push_str(&format!(
            "{:<12} {:<width$} {:>8.1} {mesh}",
            r.mode_id, first.mesh, first.frequency_hz
        ));
        if with_damage {
            let damage: Vec<(&str, DamageColumns)> = r
                .gears
                .iter()
                .filter_map(|g| g.damage.map(|d| (g.gear.as_str(), d)))
                .collect();
            let worst = |pick: fn(&DamageColumns) -> f64| {
                damage.iter().map(|(_, d)| pick(d)).fold(0.0, f64::max)
            };
            let limiting = damage
                .iter()
                .min_by(|a, b| a.1.life_hours.total_cmp(&b.1.life_hours))
                .map_or("", |(g, _)| g);
            out.push_str(&format!(
                "         {:>9.2e} {:>9.2e} {:>10.0}  {limiting}",
                worst(|d| d.bending_damage_per_hour),
                worst(|d| d.contact_damage_per_hour),
                r.life_hours().unwrap_or(f64::INFINITY)
            ));
        }
        out.push('\n');
    }
    out
}

/// The duty-cycle lines for the terminal, the limiting gear and failure mode marked: the shortest
/// life, or when nothing accumulates damage (Miner's original rule below the knee) the smallest
/// safety factor.
pub fn duty_cycle_text(rows: &[GearDutyCycle]) -> String {
    let Some(total) = rows.first().map(|r| r.damage.duty_cycle_hours) else {
        return String::new();
    };
    let limiting = limiting_duty_cycle(rows);
    // A gear rated on two flanks (an idler) names the flank of each contact row.
    let failure = |r: &GearDutyCycle| {
        let flanks = rows
            .iter()
            .filter(|o| o.gear == r.gear && o.failure == FailureMode::Contact)
            .count();
        if r.failure == FailureMode::Contact && flanks > 1 {
            format!("contact ({})", r.flanks.name())
        } else {
            r.failure.name().to_string()
        }
    };
    let gear_width = rows
        .iter()
        .map(|r| r.gear.chars().count())
        .max()
        .unwrap_or(0)
        .max(6);
    let failure_width = rows
        .iter()
        .map(|r| failure(r).len())
        .max()
        .unwrap_or(0)
        .max(8);
    let mut out = format!(
        "\nduty cycle ({total:.0} h)  {:<gear_width$} {:<failure_width$}  damage     life [h]   safety factor\n",
        "gear", "failure"
    );
    for r in rows {
        out.push_str(&format!(
            "{:<20} {:<gear_width$} {:<failure_width$} {:>9.3e} {:>12.0}   {}\n",
            if limiting.is_some_and(|l| std::ptr::eq(l, r)) {
                "  limiting →"
            } else {
                ""
            },
            r.gear,
            failure(r),
            r.damage.damage,
            r.damage.life_hours,
            r.damage
                .safety_factor
                .map_or_else(|| "–".to_string(), |s| format!("{s:.3}")),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use ptolife_stages::dynamics::placement::Flank;
    use ptolife_stages::fatigue::damage::DutyCycleDamage;
    use ptolife_stages::fatigue::histories::LoadedFlanks;

    #[test]
    fn the_duty_cycle_text_marks_the_shortest_life() {
        let row = |gear: &str, life_hours: f64| GearDutyCycle {
            gear: gear.into(),
            flanks: LoadedFlanks::Both,
            failure: FailureMode::Contact,
            damage: DutyCycleDamage {
                hours: 1000.0,
                duty_cycle_hours: 2000.0,
                damage: 2000.0 / life_hours,
                damage_per_hour: 1.0 / life_hours,
                life_hours,
                safety_factor: None,
                failure_probability: None,
            },
        };
        let text = duty_cycle_text(&[row("gear1", 5e4), row("gear3", 600.0), row("gear4", 9e5)]);
        let marked: Vec<&str> = text.lines().filter(|l| l.contains("limiting")).collect();
        assert_eq!(marked.len(), 1, "{text}");
        assert!(
            marked[0].contains("gear3") && marked[0].contains(" 600 "),
            "{text}"
        );
        assert!(duty_cycle_text(&[]).is_empty());
        // Nothing accumulates damage: the smallest safety factor is marked, and without one
        // nothing.
        let safe = |gear, s| {
            let mut r = row(gear, f64::INFINITY);
            r.damage.safety_factor = s;
            r
        };
        let text = duty_cycle_text(&[safe("gear1", Some(2.0)), safe("gear2", Some(1.3))]);
        let marked: Vec<&str> = text.lines().filter(|l| l.contains("limiting")).collect();
        assert!(marked.len() == 1 && marked[0].contains("gear2"), "{text}");
        assert!(!duty_cycle_text(&[safe("gear1", None)]).contains("limiting"));
        // A gear rated on two flanks names the flank of each contact row.
        let flank = |flank| GearDutyCycle {
            flanks: LoadedFlanks::One(flank),
            ..row("idler", 1e4)
        };
        let text = duty_cycle_text(&[flank(Flank::Trailing), flank(Flank::Leading)]);
        assert!(
            text.contains("idler  contact (trailing)")
                && text.contains("idler  contact (leading) "),
            "{text}"
        );
    }
}
