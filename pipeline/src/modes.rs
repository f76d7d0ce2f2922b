//! The natural modes of each gear position a plan's drive modes run in, and where the engine's
//! firing orders and the meshes' orders cross them up to a tenth above the rated engine speed
//! (or just beyond the fastest drive mode):
//! what `ptolife modes` prints, `modes.csv` holds and the report's Campbell diagram draws.

use crate::plan::Plan;
use ptolife_reports::PositionModes;
use ptolife_stages::dynamics::modes::{crossings, ExcitationOrder, NaturalModes};
use ptolife_stages::dynamics::speed::rad_per_s_to_rpm;
use std::f64::consts::TAU;
use std::fmt::Write as _;

/// The Campbell diagram's speed range over the rated engine speed: a governor's high idle is
/// some 5–10 % above it.
const SPEED_RANGE_OVER_RATED: f64 = 1.1;

/// The range's margin beyond the fastest drive mode, where one runs above the high idle.
const SPEED_RANGE_OVER_FASTEST_MODE: f64 = 1.05;

/// Each (network, gear position) of `plan`'s drive modes, in the order the modes first use them,
/// its meshes at the loaded stiffness of its mode of the largest PTO torque.
pub fn position_modes(plan: &Plan) -> Vec<PositionModes> {
    let mut keys: Vec<(&str, &str)> = Vec::new();
    for m in &plan.modes {
        let key = (m.network.as_str(), m.mode.gear_position.as_str());
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    let fastest_rpm = plan
        .modes
        .iter()
        .map(|m| rad_per_s_to_rpm(m.engine_speed_rad_per_s))
        .fold(0.0, f64::max);
    let up_to_rpm = (SPEED_RANGE_OVER_RATED * plan.engine_rated_speed_rpm)
        .max(SPEED_RANGE_OVER_FASTEST_MODE * fastest_rpm);
    keys.into_iter()
        .map(|(network, position)| {
            let of_position: Vec<_> = plan
                .modes
                .iter()
                .filter(|m| m.network == network && m.mode.gear_position == position)
                .collect();
            let heaviest = of_position
                .iter()
                .max_by(|a, b| a.mode.pto_torque_nm.total_cmp(&b.mode.pto_torque_nm))
                .expect("a position of the plan has a mode");
            let model = &heaviest.model;
            let modes = NaturalModes::of(model);
            let mut orders: Vec<ExcitationOrder> = plan
                .harmonics
                .iter()
                .map(|h| ExcitationOrder {
                    name: format!("firing order {}", h.order),
                    order: h.order,
                })
                .collect();
            // A mesh's order: its frequency with the engine at one revolution per second.
            orders.extend(
                model
                    .driveline()
                    .meshes
                    .iter()
                    .enumerate()
                    .map(|(i, mesh)| ExcitationOrder {
                        name: format!("mesh {}", mesh.name),
                        order: model.mesh_frequency_hz(i, TAU),
                    }),
            );
            PositionModes {
                network: network.to_string(),
                gear_position: position.to_string(),
                stiffness_of_mode: heaviest.mode.id.clone(),
                crossings: crossings(&modes.modes, &orders, up_to_rpm),
                modes,
                orders,
                up_to_rpm,
                drive_modes: of_position
                    .iter()
                    .map(|m| {
                        (
                            m.mode.id.clone(),
                            rad_per_s_to_rpm(m.engine_speed_rad_per_s),
                        )
                    })
                    .collect(),
            }
        })
        .collect()
}

/// `position_modes` as text: per position its modes (frequency, where the energy is) and the
/// crossings with the orders, each with the drive mode nearest in speed.
pub fn modes_text(positions: &[PositionModes]) -> String {
    let mut out = String::new();
    for p in positions {
        let _ = writeln!(
            out,
            "gear position {} ({} coordinates; mesh stiffness under the static load of {}):",
            p.label(),
            p.modes.coordinates.len(),
            p.stiffness_of_mode
        );
        for (i, mode) in p.modes.modes.iter().enumerate() {
            let _ = writeln!(
                out,
                "  mode {:2} {:10.1} Hz  {}",
                i + 1,
                mode.frequency_hz,
                p.where_it_lives(i)
            );
        }
        let _ = writeln!(
            out,
            "  crossings up to {:.0} r/min (the orders: {}):",
            p.up_to_rpm,
            p.orders
                .iter()
                .map(|o| format!("{} = {:.3} per rev", o.name, o.order))
                .collect::<Vec<_>>()
                .join(", ")
        );
        if p.crossings.is_empty() {
            let _ = writeln!(out, "    none");
        }
        for c in &p.crossings {
            let nearest = p.drive_modes.iter().min_by(|a, b| {
                (a.1 - c.engine_speed_rpm)
                    .abs()
                    .total_cmp(&(b.1 - c.engine_speed_rpm).abs())
            });
            let near = nearest.map_or(String::new(), |(id, rpm)| {
                format!(
                    "; nearest drive mode {id} at {rpm:.0} r/min ({:+.1} %)",
                    100.0 * (c.engine_speed_rpm / rpm - 1.0)
                )
            });
            let _ = writeln!(
                out,
                "    {:6.0} r/min  {} meets mode {} ({:.1} Hz){near}",
                c.engine_speed_rpm,
                p.orders[c.order].name,
                c.mode + 1,
                p.modes.modes[c.mode].frequency_hz
            );
        }
    }
    out
}
