//! The run's tables over all its modes, written once every mode is done: `mesh_stiffness.csv`,
//! `damage.*` and `duty_cycle.*`, the summary row of each mode, and the recording's summary.

use super::{ModeResult, RunError};
use crate::plan::{Plan, PlannedMode};
use crate::recording::{record_summary, LimitingDamage};
use ptolife_reports::{
    damage_frame, duty_cycle_frame, mesh_stiffness_frame, write_csv, write_parquet, DamageColumns,
    DamageRow, MeshColumns, MeshStiffnessCurve, StressColumns, SummaryRow, VibrationColumns,
};
use ptolife_stages::dynamics::mesh_force::GearVibration;
use ptolife_stages::dynamics::mesh_stiffness::MeshContact;
use ptolife_stages::dynamics::speed::rad_per_s_to_rpm;
use ptolife_stages::fatigue::damage::{
    life_of, limiting_duty_cycle, rate_duty_cycle, DutyCycleEntry, GearDutyCycle,
};
use ptolife_stages::fatigue::vocabulary::{FailureMode, GearRole};
use ptolife_stages::statistics::SummaryStatistics;
use rerun::RecordingStream;
use std::path::Path;

use super::chain::ModeOutcome;

/// Points per mesh period in `mesh_stiffness.csv`: at least 200, so that the contact changes
/// of a period are resolved.
const MESH_STIFFNESS_POINTS: usize = 256;

/// `mesh_stiffness.csv`: every pair's unloaded k(φ), and the engaged pair's loaded k(φ) of every
/// mode whose contact is loaded. Returns the curves the report's Fig. 5 shows: the unloaded ones
/// and the loaded ones of group 6 (or each position's first mode).
pub(super) fn write_mesh_stiffness(
    plan: &Plan,
    path: &Path,
) -> Result<MeshStiffnessTables, RunError> {
    let mut curves: Vec<MeshStiffnessCurve> = Vec::new();
    for m in &plan.modes {
        let model = &m.model;
        for (i, mesh) in model.driveline().meshes.iter().enumerate() {
            if !curves
                .iter()
                .any(|c| c.pair == mesh.name && c.mode_id.is_none())
            {
                curves.push(MeshStiffnessCurve {
                    pair: mesh.name.clone(),
                    curve: "unloaded",
                    mode_id: None,
                    mesh_force_n: 0.0,
                    points: model.mesh_stiffness(i).tabulate(MESH_STIFFNESS_POINTS),
                });
            }
        }
    }
    for m in &plan.modes {
        let i = m.engaged_mesh;
        if let MeshContact::Loaded { force_n } = m.model.mesh_conditions(i).contact {
            curves.push(MeshStiffnessCurve {
                pair: m.model.driveline().meshes[i].name.clone(),
                curve: "loaded",
                mode_id: Some(m.mode.id.clone()),
                mesh_force_n: force_n,
                points: m
                    .model
                    .mesh_stiffness(i)
                    .tabulate_for(MESH_STIFFNESS_POINTS, MeshContact::Loaded { force_n }),
            });
        }
    }
    write_csv(&mut mesh_stiffness_frame(&curves)?, path)?;
    let shown_mode = |pair: &str| {
        let of_pair = plan
            .modes
            .iter()
            .filter(|m| m.model.driveline().meshes[m.engaged_mesh].name == pair);
        of_pair
            .clone()
            .find(|m| m.mode.group == Some(6))
            .or_else(|| of_pair.clone().next())
            .map(|m| m.mode.id.clone())
    };
    Ok(curves
        .into_iter()
        .filter(|c| c.mode_id.is_none() || c.mode_id == shown_mode(&c.pair))
        .collect())
}

/// The k(φ) curves of the report's Fig. 5.
pub(super) type MeshStiffnessTables = Vec<MeshStiffnessCurve>;

/// `damage.*` for every mode (realization 0's damage, and the spread of the damage per hour over
/// every realization), and `duty_cycle.*` for every gear that carries load in some mode.
pub(super) fn write_damage(
    plan: &Plan,
    modes: &[Vec<&ModeResult>],
    dir: &Path,
) -> Result<(Vec<DamageRow>, Vec<GearDutyCycle>), RunError> {
    let fatigue = &plan.fatigue;
    let mut rows: Vec<DamageRow> = Vec::new();
    for realizations in modes {
        let first = realizations[0];
        for (j, g) in first.damage.iter().enumerate() {
            let per_hour: Vec<f64> = realizations
                .iter()
                .map(|r| r.damage[j].damage_per_hour)
                .collect();
            let spread = SummaryStatistics::of(&per_hour).expect("realization 0 is there");
            rows.push(DamageRow {
                mode_id: first.row.mode_id.clone(),
                gear: first.gears[g.role as usize].clone(),
                role: g.role,
                failure_mode: g.failure,
                worst_tooth: g.worst_tooth,
                cycles: g.cycles,
                max_range_mpa: g.max_range_pa * 1e-6,
                damage: g.damage,
                damage_per_hour: g.damage_per_hour,
                life_hours: g.life_hours,
                safety_factor: g.safety_factor,
                required_life_h: fatigue.rating.required_life_h,
                residue_policy: fatigue.residue,
                residue_damage_share: g.residue_damage_share,
                below_knee_damage_share: g.below_reference_damage_share,
                exceeds_static: g.exceeds_static,
                failure_probability: fatigue.rating.failure_probability(g.damage_per_hour),
                realizations: per_hour.len() as u32,
                damage_per_hour_mean: spread.mean,
                damage_per_hour_p05: spread.p05,
                damage_per_hour_p95: spread.p95,
            });
        }
    }
    let mut frame = damage_frame(&rows)?;
    write_parquet(&mut frame, &dir.join("damage.parquet"))?;
    write_csv(&mut frame, &dir.join("damage.csv"))?;
    let results: Vec<(&ModeResult, &PlannedMode)> =
        modes.iter().map(|r| r[0]).zip(&plan.modes).collect();
    let mut gears: Vec<&str> = results
        .iter()
        .flat_map(|(r, _)| r.gears.iter().map(String::as_str))
        .collect();
    gears.sort_unstable();
    gears.dedup();
    let mut duty = Vec::new();
    for gear in gears {
        for failure in FailureMode::ALL {
            let entries: Vec<DutyCycleEntry> = results
                .iter()
                .zip(&fatigue.duty_hours)
                .filter(|(_, &hours)| hours > 0.0)
                .flat_map(|((r, planned), &hours)| {
                    r.damage
                        .iter()
                        .filter(move |g| r.gears[g.role as usize] == gear && g.failure == failure)
                        .map(move |g| DutyCycleEntry {
                            hours,
                            damage: g,
                            curve: planned.rating.curve(g.role, g.failure),
                        })
                })
                .collect();
            duty.push(GearDutyCycle {
                gear: gear.into(),
                failure,
                damage: rate_duty_cycle(&entries, fatigue.duty_total_h, &fatigue.rating),
            });
        }
    }
    let mut frame = duty_cycle_frame(&duty)?;
    write_parquet(&mut frame, &dir.join("duty_cycle.parquet"))?;
    write_csv(&mut frame, &dir.join("duty_cycle.csv"))?;
    Ok((rows, duty))
}

/// The recording's summary: the limiting gear's damage per hour in each mode, and the report's
/// Markdown.
pub(super) fn record_run_summary(
    plan: &Plan,
    stream: &RecordingStream,
    damage: &[DamageRow],
    duty_cycle: &[GearDutyCycle],
    report: Option<&str>,
) -> Result<(), RunError> {
    let limiting = limiting_duty_cycle(duty_cycle).map(|limit| {
        let per_mode = plan
            .modes
            .iter()
            .map(|m| {
                let per_hour = damage
                    .iter()
                    .find(|d| {
                        d.mode_id == m.mode.id
                            && d.gear == limit.gear
                            && d.failure_mode == limit.failure
                    })
                    .map_or(0.0, |d| d.damage_per_hour);
                (m.mode.id.clone(), per_hour)
            })
            .collect();
        LimitingDamage {
            gear: &limit.gear,
            failure: limit.failure,
            per_mode,
        }
    });
    record_summary(stream, limiting, report)?;
    Ok(())
}

/// The summary row of `planned` from what its stages found.
pub(super) fn summary_row(plan: &Plan, planned: &PlannedMode, outcome: &ModeOutcome) -> SummaryRow {
    let mode = &planned.mode;
    let vibration = |v: &GearVibration| {
        [&v.lateral_g, &v.vertical_g].map(|m| VibrationColumns {
            rms: m.rms(),
            std: m.std(),
            max: m.max_abs(),
        })
    };
    let mesh = outcome.mesh.as_ref().map(|s| MeshColumns {
        force_n: s.force_n,
        percentile_bound_n: s.percentile_bound_n,
        pinion: vibration(&s.pinion),
        wheel: vibration(&s.wheel),
    });
    let stress = outcome.stress_peaks_pa.map(|peaks| {
        let of = |failure: FailureMode| {
            GearRole::ALL.map(|r| peaks[r as usize][failure as usize] * 1e-6)
        };
        StressColumns {
            bending_max_mpa: of(FailureMode::Bending),
            contact_max_mpa: of(FailureMode::Contact),
        }
    });
    let damage = &outcome.damage;
    let damage_columns = (!damage.is_empty()).then(|| {
        let per_hour = |role: GearRole, failure: FailureMode| {
            damage
                .iter()
                .find(|g| g.role == role && g.failure == failure)
                .map_or(0.0, |g| g.damage_per_hour)
        };
        let of = |failure| GearRole::ALL.map(|r| per_hour(r, failure));
        let bending = of(FailureMode::Bending);
        let contact = of(FailureMode::Contact);
        DamageColumns {
            bending_damage_per_hour: bending,
            contact_damage_per_hour: contact,
            life_hours: [0, 1].map(|g| life_of(bending[g].max(contact[g]))),
        }
    });
    let engine_speed_rpm = rad_per_s_to_rpm(planned.engine_speed_rad_per_s);
    SummaryRow {
        mode_id: mode.id.clone(),
        gear_position: mode.gear_position.clone(),
        group: mode.group,
        pto_speed_rpm: mode.pto_speed_rpm,
        pto_torque_nm: mode.pto_torque_nm,
        engine_speed_rpm,
        engine_torque_nm: planned.engine_torque_nm,
        engine_above_rated_speed: engine_speed_rpm > plan.engine_rated_speed_rpm,
        pair: outcome.pair.mesh.clone(),
        mesh_frequency_hz: planned.mesh_frequency_hz(),
        mesh,
        stress,
        damage: damage_columns,
    }
}
