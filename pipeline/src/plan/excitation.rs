//! The excitation: the engine's firing harmonics and the PTO load (constant, rotary tiller or a
//! measured record, read and checked here).

use super::LoadPlan;
use super::PlanError;
use super::Resolver;
use crate::spec::LoadKind;
use crate::spec::LoadSpec;
use crate::units;
use ptolife_load_spectra::EngineTorque;
use ptolife_load_spectra::FiringHarmonic;
use ptolife_load_spectra::MeasuredRecord;
use ptolife_load_spectra::Playback;
use ptolife_load_spectra::RecordColumn;
use ptolife_load_spectra::RotaryTiller;
use ptolife_load_spectra::TillerField;
use std::path::Path;
use std::sync::Arc;

impl Resolver<'_> {
    /// The load model, its fields checked against its kind.
    pub(super) fn load(&self, spec: &LoadSpec, duration_s: f64) -> Result<LoadPlan, PlanError> {
        let given = |name: &str, present: bool| present.then(|| name.to_string());
        let tiller_fields = [
            given("gearbox_ratio", spec.gearbox_ratio.is_some()),
            given("flanges", spec.flanges.is_some()),
            given("blades_per_flange", spec.blades_per_flange.is_some()),
            given("impact_ratio", spec.impact_ratio.is_some()),
            given("impact_decay", spec.impact_decay.is_some()),
            given("soil", spec.soil.is_some()),
        ];
        let measured_fields = [
            given("file", spec.file.is_some()),
            given("time", spec.time.is_some()),
            given("torque", spec.torque.is_some()),
            given("speed", spec.speed.is_some()),
            given("length", spec.length.is_some()),
        ];
        let refuse_foreign = |fields: &[Option<String>]| -> Result<(), PlanError> {
            match fields.iter().flatten().next() {
                Some(field) => Err(self.error(
                    format!("excitation.load.{field}"),
                    format!("`{field}` does not belong to a `{}` load", spec.kind.name()),
                )),
                None => Ok(()),
            }
        };
        match spec.kind {
            LoadKind::Constant => {
                refuse_foreign(&tiller_fields)?;
                refuse_foreign(&measured_fields)?;
                Ok(LoadPlan::Constant)
            }
            LoadKind::RotaryTiller => {
                refuse_foreign(&measured_fields)?;
                let soil = spec.soil.expect("phase 1 states the soil");
                let tiller = RotaryTiller {
                    gearbox_ratio: spec.gearbox_ratio.expect("phase 1 states it").0,
                    flanges: spec.flanges.expect("phase 1 states it"),
                    blades_per_flange: spec.blades_per_flange.expect("phase 1 states it"),
                    impact_ratio: spec.impact_ratio.expect("phase 1 states it").0,
                    impact_decay: spec.impact_decay.expect("phase 1 states it").0,
                    soil_std_ratio: soil.std_ratio.0,
                    soil_corner_hz: soil.corner_hz.0,
                };
                tiller
                    .validate()
                    .map_err(|e| self.error(tiller_field_path(e.field), e.reason))?;
                Ok(LoadPlan::RotaryTiller(tiller))
            }
            LoadKind::Measured => {
                refuse_foreign(&tiller_fields)?;
                self.measured(spec, duration_s)
            }
        }
    }

    /// Read and check a measured record (its path made absolute by phase 1).
    fn measured(&self, spec: &LoadSpec, duration_s: f64) -> Result<LoadPlan, PlanError> {
        let field = "excitation.load";
        let missing = |name: &str, what: &str| {
            self.error(
                format!("{field}.{name}"),
                format!("a `measured` load needs `{name}`: {what}"),
            )
        };
        let file = spec
            .file
            .as_ref()
            .ok_or_else(|| missing("file", "the CSV or Parquet record"))?;
        let time = spec
            .time
            .as_ref()
            .ok_or_else(|| missing("time", "{column: NAME, unit: s}"))?;
        let torque = spec
            .torque
            .as_ref()
            .ok_or_else(|| missing("torque", "{column: NAME, unit: N·m}"))?;
        let unit = |column: &str| {
            let path = format!("{field}.{column}.unit");
            move |e: units::UnknownUnit| self.error(path, e.to_string())
        };
        let time_scale = units::time_s(&time.unit).map_err(unit("time"))?;
        let torque_scale = units::torque_nm(&torque.unit).map_err(unit("torque"))?;
        let speed_scale = match &spec.speed {
            Some(s) => Some(units::speed_rad_per_s(&s.unit).map_err(unit("speed"))?),
            None => None,
        };
        let path = Path::new(file);
        let mut names = vec![time.column.as_str(), torque.column.as_str()];
        names.extend(spec.speed.as_ref().map(|s| s.column.as_str()));
        let columns = ptolife_reports::read_columns(path, &names)
            .map_err(|e| self.error(format!("{field}.file"), e.to_string()))?;
        let scaled = |i: usize, scale: f64| columns[i].iter().map(|x| x * scale).collect();
        let record = MeasuredRecord::new(
            scaled(0, time_scale),
            scaled(1, torque_scale),
            speed_scale.map(|s| scaled(2, s)),
        )
        .map_err(|e| {
            let (i, column) = match e.column {
                RecordColumn::Time => (0, time),
                RecordColumn::Torque => (1, torque),
                RecordColumn::Speed => {
                    (2, spec.speed.as_ref().expect("a speed error needs a speed"))
                }
            };
            // The value as the file has it, in its unit, beside the check's SI reading.
            let read = columns[i].get(e.row).map_or(String::new(), |x| {
                format!(
                    " (the file's {} {})",
                    ptolife_load_spectra::measured::shown(*x),
                    column.unit
                )
            });
            self.error(
                format!("{field}.file"),
                format!(
                    "{}: column `{}`, row {}: {}{read}",
                    path.display(),
                    column.column,
                    e.row + 1,
                    e.message
                ),
            )
        })?;
        if record.mean_torque_nm() <= 0.0 {
            return Err(self.error(
                format!("{field}.torque"),
                format!(
                    "the record's mean torque is {:.1} N·m; the PTO must deliver a positive mean torque",
                    record.mean_torque_nm()
                ),
            ));
        }
        if record.mean_speed_rad_per_s().is_some_and(|s| s <= 0.0) {
            return Err(self.error(format!("{field}.speed"), "the record's mean speed is zero"));
        }
        let playback = spec.length.expect("phase 1 states the playback");
        if playback == Playback::Truncate && record.span_s() < duration_s {
            return Err(self.error(
                format!("{field}.length"),
                format!(
                    "`truncate` plays the record once, but it spans {:.3} s and the run analyses \
                     {duration_s} s; shorten `simulation.duration_s` or use `repeat`",
                    record.span_s()
                ),
            ));
        }
        Ok(LoadPlan::Measured {
            record: Arc::new(record),
            playback,
        })
    }

    pub(super) fn harmonics(
        &self,
        spec: &crate::spec::EngineSpec,
    ) -> Result<Vec<FiringHarmonic>, PlanError> {
        let list = spec
            .harmonics
            .as_deref()
            .expect("phase 1 expands the engine preset");
        let harmonics: Vec<FiringHarmonic> = list
            .iter()
            .map(|h| FiringHarmonic {
                order: h.order.0,
                amplitude_ratio: h.amplitude_ratio.0,
                phase_rad: h.phase_rad,
            })
            .collect();
        let engine = EngineTorque {
            mean_nm: 1.0,
            harmonics,
        };
        engine
            .validate()
            .map_err(|e| self.error(format!("excitation.engine.{}", e.field), e.reason))?;
        Ok(engine.harmonics)
    }
}

/// Where a rotary tiller's field is written in the pipeline file.
pub(super) fn tiller_field_path(field: TillerField) -> String {
    let within = match field {
        TillerField::SoilStdRatio => "soil.std_ratio",
        TillerField::SoilCornerHz => "soil.corner_hz",
        other => other.name(),
    };
    format!("excitation.load.{within}")
}
