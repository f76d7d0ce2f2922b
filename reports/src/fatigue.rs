//! The fatigue tables: `damage.*` (drive mode × gear × failure mode), `rating.*` (the ISO 6336
//! rating of each, quantity by quantity), `duty_cycle.*` (gear × failure mode over the duty cycle), `cycles/<mode_id>.parquet` (every rainflow cycle of every
//! tooth, or their range bins), `spectra/<mode_id>.parquet` (the load spectra), and the stress
//! and damage columns of the summary.

use crate::error::{polars_error, TableError};
use crate::tables::RowColumns;
use polars::prelude::*;
use ptolife_stages::fatigue::damage::GearDutyCycle;
use ptolife_stages::fatigue::histories::LoadedFlanks;
use ptolife_stages::fatigue::vocabulary::{FailureMode, ResiduePolicy};

/// What the `tooth_stress` stage adds to a gear's summary columns: the largest stress of any
/// tooth over the analysed window (its magnitude, for a root bent both ways), over its flanks
/// \[MPa\].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StressColumns {
    /// Largest root stress.
    pub bending_max_mpa: f64,
    /// Largest flank contact stress.
    pub contact_max_mpa: f64,
}

/// What the `damage` stage adds to a gear's summary columns.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DamageColumns {
    /// Bending damage per operating hour of the worst tooth \[1/h\].
    pub bending_damage_per_hour: f64,
    /// Contact damage per operating hour of the worst tooth of the worse flank \[1/h\].
    pub contact_damage_per_hour: f64,
    /// Hours to the first failure of the gear, in either failure mode \[h\].
    pub life_hours: f64,
}

/// One row of `damage.*`: one gear in one failure mode in one drive mode.
#[derive(Debug, Clone, PartialEq)]
pub struct DamageRow {
    /// The drive mode.
    pub mode_id: String,
    /// The gear, `gear1` … `gear4`.
    pub gear: String,
    /// The flank its stresses come from: a contact's, or a root's (`both` for an idler's).
    pub flanks: LoadedFlanks,
    /// Bending or contact.
    pub failure_mode: FailureMode,
    /// The tooth with the largest damage, from 0.
    pub worst_tooth: u32,
    /// Cycles counted on it.
    pub cycles: f64,
    /// Its largest stress range \[MPa\].
    pub max_range_mpa: f64,
    /// Its damage over the analysed duration.
    pub damage: f64,
    /// Its damage per operating hour \[1/h\].
    pub damage_per_hour: f64,
    /// Hours to damage 1 \[h\].
    pub life_hours: f64,
    /// Safety factor on stress for damage 1 at the required life (smallest over the teeth).
    pub safety_factor: Option<f64>,
    /// The required life it is for \[h\].
    pub required_life_h: f64,
    /// What the residue counted as.
    pub residue_policy: ResiduePolicy,
    /// Share of the damage that comes from the residue.
    pub residue_damage_share: f64,
    /// Share of the damage from stress ranges below the curve's reference point (its knee):
    /// what the long-life line or the Miner rule rates.
    pub below_knee_damage_share: f64,
    /// Whether a range exceeded the static strength of the S-N curve.
    pub exceeds_static: bool,
    /// Probability of failure at the required life, with `fatigue.scatter`.
    pub failure_probability: Option<f64>,
    /// Realizations of the random load the next three columns are taken over (1 otherwise).
    pub realizations: u32,
    /// Mean of the damage per hour over the realizations \[1/h\].
    pub damage_per_hour_mean: f64,
    /// Its 5 % quantile (linear between order statistics) \[1/h\].
    pub damage_per_hour_p05: f64,
    /// Its 95 % quantile \[1/h\].
    pub damage_per_hour_p95: f64,
}

impl DamageRow {
    /// Whether this row is one of those the duty-cycle row `row` sums: its gear's root, or the
    /// same flank.
    pub fn sums_into(&self, row: &GearDutyCycle) -> bool {
        self.gear == row.gear
            && self.failure_mode == row.failure
            && (self.failure_mode == FailureMode::Bending || self.flanks == row.flanks)
    }
}

/// The rainflow cycles of one drive mode, column by column.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CycleColumns {
    /// `{gear}.{failure_mode}`, for example `gear2.bending`.
    pub signal: Vec<String>,
    /// Tooth number, from 0.
    pub tooth: Vec<u32>,
    /// Stress range \[MPa\].
    pub range_mpa: Vec<f64>,
    /// Mean stress \[MPa\].
    pub mean_mpa: Vec<Option<f64>>,
    /// 1 or 0.5.
    pub count: Vec<f64>,
    /// Sample index of the first reversal (the sample at or before it: a reversal at a contact
    /// change lies between two samples).
    pub start_sample: Vec<Option<u64>>,
    /// Sample index of the second reversal, likewise.
    pub end_sample: Vec<Option<u64>>,
    /// Whether the cycle comes from the residue.
    pub from_residue: Vec<bool>,
    /// 0 for an exact cycle; the bin width when cycles are binned by range (then `range_mpa` is
    /// the bin's centre and mean and samples are null) \[MPa\].
    pub bin_width_mpa: Vec<f64>,
}

/// `damage.*`, rows in the given order.
pub fn damage_frame(rows: &[DamageRow]) -> Result<DataFrame, TableError> {
    let columns = RowColumns(rows);
    DataFrame::new_infer_height(vec![
        columns.text("mode_id", |r| &r.mode_id),
        columns.text("gear", |r| &r.gear),
        columns.text("flank", |r| r.flanks.name()),
        columns.text("failure_mode", |r| r.failure_mode.name()),
        Column::new(
            "worst_tooth".into(),
            rows.iter().map(|r| r.worst_tooth).collect::<Vec<u32>>(),
        ),
        columns.number("cycles", |r| r.cycles),
        columns.number("max_range_mpa", |r| r.max_range_mpa),
        columns.number("damage", |r| r.damage),
        columns.number("damage_per_hour", |r| r.damage_per_hour),
        columns.number("life_hours", |r| r.life_hours),
        columns.optional("safety_factor", |r| r.safety_factor),
        columns.number("required_life_h", |r| r.required_life_h),
        columns.text("residue_policy", |r| r.residue_policy.name()),
        columns.number("residue_damage_share", |r| r.residue_damage_share),
        columns.number("below_knee_damage_share", |r| r.below_knee_damage_share),
        Column::new(
            "exceeds_static".into(),
            rows.iter().map(|r| r.exceeds_static).collect::<Vec<bool>>(),
        ),
        columns.optional("failure_probability", |r| r.failure_probability),
        Column::new(
            "realizations".into(),
            rows.iter().map(|r| r.realizations).collect::<Vec<u32>>(),
        ),
        columns.number("damage_per_hour_mean", |r| r.damage_per_hour_mean),
        columns.number("damage_per_hour_p05", |r| r.damage_per_hour_p05),
        columns.number("damage_per_hour_p95", |r| r.damage_per_hour_p95),
    ])
    .map_err(polars_error("damage"))
}

/// One line of `rating.*`: one quantity of the ISO 6336 rating of one gear in one failure mode
/// in one drive mode, in the order a reviewer retraces it (the stress side, then the strength
/// side, then the comparison).
#[derive(Debug, Clone, PartialEq)]
pub struct RatingRow {
    /// The drive mode.
    pub mode_id: String,
    /// The gear.
    pub gear: String,
    /// The flank the stresses come from: a contact's, or a root's (`both` for an idler's).
    pub flanks: LoadedFlanks,
    /// Bending or contact.
    pub failure_mode: FailureMode,
    /// ISO 6336's symbol, ASCII: `YF`, `sigma_F0`, `ZL`, …
    pub symbol: &'static str,
    /// Its value.
    pub value: f64,
    /// Its unit (`1` for a factor).
    pub unit: &'static str,
    /// What it is and where it comes from.
    pub meaning: &'static str,
}

/// `rating.*`, rows in the given order.
pub fn rating_frame(rows: &[RatingRow]) -> Result<DataFrame, TableError> {
    let columns = RowColumns(rows);
    DataFrame::new_infer_height(vec![
        columns.text("mode_id", |r| &r.mode_id),
        columns.text("gear", |r| &r.gear),
        columns.text("flank", |r| r.flanks.name()),
        columns.text("failure_mode", |r| r.failure_mode.name()),
        columns.text("symbol", |r| r.symbol),
        columns.number("value", |r| r.value),
        columns.text("unit", |r| r.unit),
        columns.text("meaning", |r| r.meaning),
    ])
    .map_err(polars_error("rating"))
}

/// `duty_cycle.*`.
pub fn duty_cycle_frame(rows: &[GearDutyCycle]) -> Result<DataFrame, TableError> {
    let columns = RowColumns(rows);
    DataFrame::new_infer_height(vec![
        columns.text("gear", |r| &r.gear),
        columns.text("flank", |r| r.flanks.name()),
        columns.text("failure_mode", |r| r.failure.name()),
        columns.number("loaded_hours", |r| r.damage.hours),
        columns.number("duty_cycle_hours", |r| r.damage.duty_cycle_hours),
        columns.number("damage", |r| r.damage.damage),
        columns.number("damage_per_hour", |r| r.damage.damage_per_hour),
        columns.number("life_hours", |r| r.damage.life_hours),
        columns.optional("safety_factor", |r| r.damage.safety_factor),
        columns.optional("failure_probability", |r| r.damage.failure_probability),
    ])
    .map_err(polars_error("duty_cycle"))
}

/// `cycles/<mode_id>.parquet`.
pub fn cycles_frame(c: CycleColumns) -> Result<DataFrame, TableError> {
    DataFrame::new_infer_height(vec![
        Column::new("signal".into(), c.signal),
        Column::new("tooth".into(), c.tooth),
        Column::new("range_mpa".into(), c.range_mpa),
        Column::new("mean_mpa".into(), c.mean_mpa),
        Column::new("count".into(), c.count),
        Column::new("start_sample".into(), c.start_sample),
        Column::new("end_sample".into(), c.end_sample),
        Column::new("from_residue".into(), c.from_residue),
        Column::new("bin_width_mpa".into(), c.bin_width_mpa),
    ])
    .map_err(polars_error("cycles"))
}

/// The columns of `spectra/<mode_id>.parquet`, one row per bin of one spectrum (long format, so
/// that one table holds all of them):
/// - `time_at_level`: `signal` `load_torque_nm` or `mesh<pair>.force_n`, bin `[lower, upper)` in
///   the signal's unit, `value` the time spent there \[s\];
/// - `rainflow_from_to`: `signal` `load_torque_nm`, from-bin `[lower, upper)` and to-bin
///   `[to_lower, to_upper)` \[N·m\], `value` the cycles (half cycles count 0.5);
/// - `cumulative_stress`: `signal` `gear<N>.<bending|contact>`, the gear's worst `tooth`, `lower`
///   the stress range level \[MPa\] (`upper` the next level), `value` the cycles with at least
///   that range.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SpectraColumns {
    /// `time_at_level`, `rainflow_from_to` or `cumulative_stress`.
    pub spectrum: Vec<&'static str>,
    /// The signal the spectrum is of.
    pub signal: Vec<String>,
    /// The worst tooth, for `cumulative_stress`.
    pub tooth: Vec<Option<u32>>,
    /// The bin's lower edge (the level, for `cumulative_stress`), in the signal's unit.
    pub lower: Vec<f64>,
    /// The bin's upper edge (the next level).
    pub upper: Vec<f64>,
    /// For `rainflow_from_to`, the to-bin's lower edge.
    pub to_lower: Vec<Option<f64>>,
    /// For `rainflow_from_to`, the to-bin's upper edge.
    pub to_upper: Vec<Option<f64>>,
    /// Time \[s\] or cycles.
    pub value: Vec<f64>,
}

/// `spectra/<mode_id>.parquet`.
pub fn spectra_frame(c: SpectraColumns) -> Result<DataFrame, TableError> {
    DataFrame::new_infer_height(vec![
        Column::new("spectrum".into(), c.spectrum),
        Column::new("signal".into(), c.signal),
        Column::new("tooth".into(), c.tooth),
        Column::new("lower".into(), c.lower),
        Column::new("upper".into(), c.upper),
        Column::new("to_lower".into(), c.to_lower),
        Column::new("to_upper".into(), c.to_upper),
        Column::new("value".into(), c.value),
    ])
    .map_err(polars_error("spectra"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ptolife_stages::dynamics::placement::Flank;

    #[test]
    fn the_damage_table_keeps_a_missing_safety_factor_as_null() {
        let row = DamageRow {
            mode_id: "m".into(),
            gear: "gear2".into(),
            flanks: LoadedFlanks::One(Flank::Leading),
            failure_mode: FailureMode::Bending,
            worst_tooth: 3,
            cycles: 100.0,
            max_range_mpa: 400.0,
            damage: 1e-6,
            damage_per_hour: 3.6e-4,
            life_hours: 2777.8,
            safety_factor: None,
            required_life_h: 2000.0,
            residue_policy: ResiduePolicy::Half,
            residue_damage_share: 0.01,
            below_knee_damage_share: 1.0,
            exceeds_static: false,
            failure_probability: None,
            realizations: 1,
            damage_per_hour_mean: 3.6e-4,
            damage_per_hour_p05: 3.6e-4,
            damage_per_hour_p95: 3.6e-4,
        };
        let frame = damage_frame(&[row.clone(), row]).unwrap();
        assert_eq!(frame.width(), 21);
        assert_eq!(frame.column("safety_factor").unwrap().null_count(), 2);
    }
}
