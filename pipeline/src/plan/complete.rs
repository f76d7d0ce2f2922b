//! Phase 1 of the plan: the user's file with every preset expanded into the section it stands
//! for (the file's own values laid over it) and every default the file can state written out —
//! the output folder, the rotary tiller's parameters, the record's absolute path and playback,
//! the cycles kept, the oil as a viscosity, the duty cycle's shares, the recording's file. What
//! comes out is the complete file: it reads the same without any preset or default, and it is
//! `resolved.yaml` but for what phase 2 ([`super::Resolver::resolve`]) derives from the record
//! and the models. Phase 1 checks only what it needs to expand; phase 2 checks everything.
//!
//! [`Plan`]: super::Plan

use super::file_names::{is_folder_name, is_id};
use super::{PlanError, Resolver, ALL_CYCLES_DEFAULT_MAX_S, DEFAULT_RECORDING_FILE};
use crate::presets::{self, PresetKind};
use crate::spec::{
    CyclesOutput, DriveModesSpec, DrivelineSpec, DutyCycleSpec, EngineSpec, FatigueMaterialSpec,
    LoadKind, LoadSpec, LubricantSpec, NonNegative, PipelineFile, Positive, RerunSpec, SoilSpec,
    DRIVELINE_LISTS,
};
use ptolife_load_spectra::{Playback, RotaryTiller};
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_yaml::Value;
use std::path::{Component, Path};

/// How many folders below the working folder a relative `path` ends, its `..` taken as they
/// come; `None` when it climbs above it on the way. An absolute path is taken to be as far below
/// as it names (it is the user's plain choice).
fn depth_below(path: &Path) -> Option<usize> {
    if path.is_absolute() {
        return Some(path.components().count());
    }
    let mut depth = 0usize;
    for component in path.components() {
        match component {
            Component::ParentDir => depth = depth.checked_sub(1)?,
            Component::Normal(_) => depth += 1,
            _ => {}
        }
    }
    Some(depth)
}

/// How a list of the file meets the preset's list of the same field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Lists {
    /// Item by item, for lists of mappings (the driveline's bodies, gears, meshes, couplings and
    /// positions): an item with the `id` of a preset's item lays over that item, one with a new
    /// `id` is added, one without an `id` lays over the item at its place. A list of anything
    /// else (a mesh's two gears), or an empty one (no drags), is replaced whole.
    ByItem,
    /// Whole: an S-N curve is its points together.
    Replace,
}

impl Resolver<'_> {
    /// `spec` with every preset expanded.
    pub(super) fn complete(&self, mut spec: PipelineFile) -> Result<PipelineFile, PlanError> {
        self.check_name(&spec.name)?;
        match &spec.output {
            Some(output) => self.check_output(output)?,
            None => spec.output = Some(format!("out/{}", spec.name)),
        }
        spec.driveline = self.complete_driveline(spec.driveline)?;
        spec.drive_modes = self.complete_drive_modes(spec.drive_modes)?;
        spec.excitation.engine = self.complete_engine(spec.excitation.engine)?;
        spec.fatigue.material = self.complete_material(spec.fatigue.material)?;
        spec.excitation.load = self.complete_load(spec.excitation.load)?;
        spec.outputs.cycles.get_or_insert(
            if spec.simulation.duration_s.0 <= ALL_CYCLES_DEFAULT_MAX_S {
                CyclesOutput::All
            } else {
                CyclesOutput::Binned
            },
        );
        let lubricant = &mut spec.fatigue.strength.lubricant;
        if let LubricantSpec {
            viscosity_40c_mm2_per_s: None,
            iso_vg: Some(grade),
        } = *lubricant
        {
            // An ISO VG grade is named by its nominal viscosity at 40 °C.
            *lubricant = LubricantSpec {
                viscosity_40c_mm2_per_s: Some(grade),
                iso_vg: None,
            };
        }
        spec.fatigue.duty_cycle =
            self.complete_duty_cycle(spec.fatigue.duty_cycle, &spec.drive_modes)?;
        if let RerunSpec::Record(recording) = &mut spec.rerun {
            if recording.spawn == Some(false) {
                recording.spawn = None;
            }
            if recording.save.is_none() && recording.spawn.is_none() && recording.connect.is_none()
            {
                recording.save = Some(DEFAULT_RECORDING_FILE.to_string());
            }
            if let (Some(file), Some(output)) = (&recording.save, &spec.output) {
                self.check_recording_file(output, file)?;
            }
        }
        Ok(spec)
    }

    /// `name` names the default output folder `out/<name>` and the recording: letters, digits,
    /// `-` and `_`, as a drive mode's id. A study names its variants' plans `<name>/<variant>`
    /// (each part a folder's name), so that their `resolved.yaml` runs again alone.
    fn check_name(&self, name: &str) -> Result<(), PlanError> {
        let mut parts = name.split('/');
        let valid = parts.next().is_some_and(is_id) && parts.all(is_folder_name);
        if valid {
            Ok(())
        } else {
            Err(self.error(
                "name",
                format!(
                    "expected letters, digits, `-` and `_` (it names the output folder \
                     out/<name>), got `{name}`"
                ),
            ))
        }
    }

    /// `output` may be any folder, but a relative one that climbs out of the working folder
    /// with `..` is refused: a pipeline file from someone else must not write (and replace)
    /// a folder elsewhere unseen. An absolute path, or `--out`, says so plainly.
    fn check_output(&self, output: &str) -> Result<(), PlanError> {
        if output.trim().is_empty() {
            return Err(self.error("output", "expected a folder, got an empty path"));
        }
        match depth_below(Path::new(output)) {
            Some(0) => Err(self.error(
                "output",
                format!("`{output}` is the working folder itself; expected a folder inside it"),
            )),
            None => Err(self.error(
                "output",
                format!(
                    "`{output}` climbs out of the working folder with `..`; expected a folder \
                     inside it, or write the absolute path (or give --out) if you mean to \
                     write there"
                ),
            )),
            Some(_) => Ok(()),
        }
    }

    /// A recording saved by a relative path from a relative output folder stays in the working
    /// folder, as the output does.
    fn check_recording_file(&self, output: &str, file: &str) -> Result<(), PlanError> {
        if depth_below(&Path::new(output).join(file)).is_none() {
            return Err(self.error(
                "rerun.save",
                format!(
                    "`{file}` from the output folder `{output}` climbs out of the working folder \
                     with `..`; expected a file inside it, or write the absolute path if you \
                     mean to write there"
                ),
            ));
        }
        Ok(())
    }

    /// A rotary tiller's parameters left out take the library's defaults; a record's path becomes
    /// absolute (it was relative to the pipeline file) and its playback is stated.
    fn complete_load(&self, spec: LoadSpec) -> Result<LoadSpec, PlanError> {
        match spec.kind {
            LoadKind::Constant => Ok(spec),
            LoadKind::RotaryTiller => {
                let d = RotaryTiller::default();
                Ok(LoadSpec {
                    gearbox_ratio: spec.gearbox_ratio.or(Some(Positive(d.gearbox_ratio))),
                    flanges: spec.flanges.or(Some(d.flanges)),
                    blades_per_flange: spec.blades_per_flange.or(Some(d.blades_per_flange)),
                    impact_ratio: spec.impact_ratio.or(Some(NonNegative(d.impact_ratio))),
                    impact_decay: spec.impact_decay.or(Some(Positive(d.impact_decay))),
                    soil: spec.soil.or(Some(SoilSpec {
                        std_ratio: NonNegative(d.soil_std_ratio),
                        corner_hz: Positive(d.soil_corner_hz),
                    })),
                    ..spec
                })
            }
            LoadKind::Measured => {
                let file = match &spec.file {
                    Some(file) => {
                        let path = self.base.join(file);
                        let path = path.canonicalize().map_err(|e| {
                            self.error("excitation.load.file", format!("{}: {e}", path.display()))
                        })?;
                        Some(path.display().to_string())
                    }
                    None => None,
                };
                Ok(LoadSpec {
                    file,
                    length: Some(spec.length.unwrap_or(Playback::Repeat)),
                    ..spec
                })
            }
        }
    }

    /// `preset: uniform` as a share of 1 for every drive mode.
    fn complete_duty_cycle(
        &self,
        spec: DutyCycleSpec,
        modes: &DriveModesSpec,
    ) -> Result<DutyCycleSpec, PlanError> {
        let (Some(name), None, None) = (&spec.preset, &spec.hours, &spec.shares) else {
            return Ok(spec);
        };
        if name != "uniform" {
            return Err(self.error(
                "fatigue.duty_cycle.preset",
                format!("unknown duty-cycle preset `{name}`; expected uniform"),
            ));
        }
        let DriveModesSpec::List(modes) = modes else {
            unreachable!("the drive modes are expanded first")
        };
        Ok(DutyCycleSpec {
            preset: None,
            hours: None,
            shares: Some(
                modes
                    .iter()
                    .map(|m| (m.id.clone(), NonNegative(1.0)))
                    .collect(),
            ),
        })
    }

    pub(super) fn complete_driveline(
        &self,
        spec: DrivelineSpec,
    ) -> Result<DrivelineSpec, PlanError> {
        self.check_unique_ids(&spec)?;
        let Some(name) = spec.preset.clone() else {
            return Ok(spec);
        };
        let base = self.preset::<DrivelineSpec>(
            PresetKind::Driveline,
            &name,
            "driveline.preset",
            "driveline",
        )?;
        let base = self.complete_driveline(base)?;
        Ok(DrivelineSpec {
            preset: None,
            ..laid_over(base, &spec, Lists::ByItem)
        })
    }

    fn complete_drive_modes(&self, spec: DriveModesSpec) -> Result<DriveModesSpec, PlanError> {
        let DriveModesSpec::Preset(p) = spec else {
            return Ok(spec);
        };
        let all = self.preset::<DriveModesSpec>(
            PresetKind::DriveModes,
            &p.preset,
            "drive_modes.preset",
            "drive-mode",
        )?;
        let DriveModesSpec::List(all) = all else {
            unreachable!("a drive-mode preset is a list of modes")
        };
        let Some(only) = &p.only else {
            return Ok(DriveModesSpec::List(all));
        };
        for (i, id) in only.iter().enumerate() {
            if !all.iter().any(|m| &m.id == id) {
                return Err(self.error(
                    format!("drive_modes.only[{i}]"),
                    format!("no mode `{id}` in preset {}", p.preset),
                ));
            }
        }
        Ok(DriveModesSpec::List(
            all.into_iter().filter(|m| only.contains(&m.id)).collect(),
        ))
    }

    fn complete_engine(&self, spec: EngineSpec) -> Result<EngineSpec, PlanError> {
        match (&spec.preset, &spec.harmonics) {
            // Harmonics given in full replace the preset's.
            (Some(name), None) => self.preset::<EngineSpec>(
                PresetKind::Engine,
                name,
                "excitation.engine.preset",
                "engine",
            ),
            _ => Ok(EngineSpec {
                preset: None,
                harmonics: Some(spec.harmonics.unwrap_or_default()),
            }),
        }
    }

    fn complete_material(
        &self,
        spec: FatigueMaterialSpec,
    ) -> Result<FatigueMaterialSpec, PlanError> {
        let Some(name) = &spec.preset else {
            return Ok(spec);
        };
        let base = self.preset::<FatigueMaterialSpec>(
            PresetKind::Material,
            name,
            "fatigue.material.preset",
            "material",
        )?;
        Ok(FatigueMaterialSpec {
            preset: None,
            ..laid_over(base, &spec, Lists::Replace)
        })
    }

    /// The section preset `name` of `kind` stands for; an unknown name is reported at `path`.
    fn preset<T: DeserializeOwned>(
        &self,
        kind: PresetKind,
        name: &str,
        path: &str,
        what: &str,
    ) -> Result<T, PlanError> {
        let text = presets::text(kind, name).ok_or_else(|| {
            self.error(
                path,
                format!(
                    "unknown {what} preset `{name}`; expected one of {}",
                    presets::names(kind).join(", ")
                ),
            )
        })?;
        Ok(serde_yaml::from_str(text)
            .unwrap_or_else(|e| panic!("embedded preset {name} is a valid {what} section: {e}")))
    }
}

impl Resolver<'_> {
    /// Each list of the file's `driveline` names an id once: laid over a preset, a second item of
    /// one id would merge into the first unseen.
    fn check_unique_ids(&self, spec: &DrivelineSpec) -> Result<(), PlanError> {
        for list in DRIVELINE_LISTS {
            let ids = spec.item_ids(list);
            for (i, id) in ids.iter().enumerate() {
                let Some(id) = id else { continue };
                if let Some(first) = ids[..i].iter().position(|other| other == &Some(*id)) {
                    return Err(self.error(
                        format!("driveline.{list}[{i}].id"),
                        format!("`{id}` is already the id of {list}[{first}]"),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The fields `over` gives laid over `base`: mappings field by field, lists as `lists` says,
/// every other value replaced.
fn laid_over<T: Serialize + DeserializeOwned>(base: T, over: &T, lists: Lists) -> T {
    let mut merged = serde_yaml::to_value(base).expect("file types serialise");
    lay_over(
        &mut merged,
        serde_yaml::to_value(over).expect("file types serialise"),
        lists,
    );
    serde_yaml::from_value(merged).expect("two sections of one type lay over as that type")
}

/// `over` laid over `base`: mappings field by field, lists as `lists` says, every other value
/// replaced (also a study's variants over the complete file, `crate::study`).
pub(crate) fn lay_over(base: &mut Value, over: Value, lists: Lists) {
    match (base, over) {
        (Value::Mapping(base), Value::Mapping(over)) => {
            for (key, value) in over {
                match base.get_mut(&key) {
                    Some(slot) => lay_over(slot, value, lists),
                    None => {
                        base.insert(key, value);
                    }
                }
            }
        }
        (Value::Sequence(base), Value::Sequence(over))
            if lists == Lists::ByItem && !over.is_empty() && over.iter().all(Value::is_mapping) =>
        {
            let id = |v: &Value| v.get("id").cloned();
            for (i, value) in over.into_iter().enumerate() {
                let slot = match id(&value) {
                    Some(key) => base.iter().position(|b| id(b).as_ref() == Some(&key)),
                    None => (i < base.len()).then_some(i),
                };
                match slot {
                    Some(j) => lay_over(&mut base[j], value, lists),
                    None => base.push(value),
                }
            }
        }
        (slot, value) => *slot = value,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn yaml(text: &str) -> Value {
        serde_yaml::from_str(text).unwrap()
    }

    #[test]
    fn mappings_lay_over_field_by_field_and_lists_as_told() {
        let base = || yaml("a: 1\nb: {c: 2, d: 3}\nl: [{x: 1, y: 2}, {x: 3, y: 4}]\n");
        let over = yaml("b: {d: 30}\nl: [{y: 20}]\ne: 5\n");
        let mut by_position = base();
        lay_over(&mut by_position, over.clone(), Lists::ByItem);
        assert_eq!(
            by_position,
            yaml("a: 1\nb: {c: 2, d: 30}\nl: [{x: 1, y: 20}, {x: 3, y: 4}]\ne: 5\n")
        );
        let mut replaced = base();
        lay_over(&mut replaced, over, Lists::Replace);
        assert_eq!(
            replaced,
            yaml("a: 1\nb: {c: 2, d: 30}\nl: [{y: 20}]\ne: 5\n")
        );
    }

    #[test]
    fn a_longer_list_by_position_adds_items() {
        let mut base = yaml("[{x: 1}]");
        lay_over(&mut base, yaml("[{y: 2}, {x: 3}]"), Lists::ByItem);
        assert_eq!(base, yaml("[{x: 1, y: 2}, {x: 3}]"));
    }

    #[test]
    fn items_with_an_id_lay_over_the_item_of_that_id_or_are_added() {
        let mut base = yaml("[{id: a, x: 1}, {id: b, x: 2}]");
        lay_over(
            &mut base,
            yaml("[{id: b, x: 20}, {id: c, x: 3}]"),
            Lists::ByItem,
        );
        assert_eq!(base, yaml("[{id: a, x: 1}, {id: b, x: 20}, {id: c, x: 3}]"));
        // A list of names is replaced whole, not name by name, and an empty list empties.
        let mut mesh = yaml("{gears: [g1, g3]}");
        lay_over(&mut mesh, yaml("{gears: [g2]}"), Lists::ByItem);
        assert_eq!(mesh, yaml("{gears: [g2]}"));
        let mut position = yaml("{drags: [{body: g4, torque_nm: 2}]}");
        lay_over(&mut position, yaml("{drags: []}"), Lists::ByItem);
        assert_eq!(position, yaml("{drags: []}"));
    }
}
