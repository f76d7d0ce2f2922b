//! `ptolife init`: a commented starter pipeline written from a pipeline preset — the sections a
//! user is likely to change (the gears, the drive modes, the load, the simulated time, the
//! required life and duty cycle, the recording), each with its unit and the preset's value, so
//! that `ptolife validate` resolves it to the preset's plan but for its name.

use crate::plan::{is_id, STAGE_CHAIN};
use crate::presets::{self, PresetKind};
use crate::spec::{
    DriveModesSpec, DrivelineSpec, DutyCycleSpec, EngineSpec, PipelineFile, RerunSpec,
};
use std::path::Path;

/// Why no starter could be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StarterError {
    /// No pipeline preset of that name.
    #[error("--from: no pipeline preset `{name}`; the pipeline presets are {}", .known.join(", "))]
    UnknownPreset {
        /// The name given.
        name: String,
        /// The pipeline presets there are.
        known: Vec<&'static str>,
    },
    /// The file exists: it is never overwritten.
    #[error("{0} exists; ptolife init does not overwrite a file: give another name")]
    Exists(String),
    /// The file's name cannot name a run.
    #[error(
        "{0}: the file's name names the run and its output folder: expected letters, digits, `-` \
         and `_` before the extension, such as my-pto.yaml"
    )]
    BadName(String),
    /// It could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// What happened.
        source: std::io::Error,
    },
}

/// What each gear of the paper's network is, by position.
const GEAR_ROLES: [&str; 5] = [
    "the 540 pinion",
    "the 1000 pinion",
    "the 540 wheel",
    "the 1000 wheel",
    "the sliding sleeve",
];

/// A number as the preset writes it, without a float's last-digit noise (4.500000000000001 is
/// 4.5 to the reader).
fn shown(x: f64) -> String {
    let rounded = (x * 1e9).round() / 1e9;
    format!("{rounded}")
}

/// The column the comments start at.
const COMMENT_COLUMN: usize = 40;

/// `code` with `comment` after it, at [`COMMENT_COLUMN`] or one space past a longer line.
fn commented(code: &str, comment: &str) -> String {
    format!(
        "{code:<width$} # {comment}",
        width = COMMENT_COLUMN.max(code.len() + 1) - 1
    )
}

/// The starter pipeline of the run `name` from pipeline preset `preset`.
pub fn starter_pipeline(preset: &str, name: &str) -> Result<String, StarterError> {
    let text = presets::pipeline_text(preset).ok_or_else(|| StarterError::UnknownPreset {
        name: preset.into(),
        known: presets::names(PresetKind::Pipeline),
    })?;
    let spec: PipelineFile = serde_yaml::from_str(text).expect("a preset reads as a pipeline");
    let driveline_preset = spec
        .driveline
        .preset
        .clone()
        .or(DrivelineSpec::paper().preset)
        .expect("the paper's driveline is a preset");
    let driveline_preset = driveline_preset.as_str();
    let driveline: DrivelineSpec = serde_yaml::from_str(
        presets::text(PresetKind::Driveline, driveline_preset).expect("the preset's driveline"),
    )
    .expect("a driveline preset reads as a driveline");
    let mut lines = vec![
        format!("# {name}: a starter pipeline written by `ptolife init` from the preset {preset}."),
        "# Each value is the preset's; `ptolife validate` prints every other one.".to_string(),
        commented(
            &format!("name: {name}"),
            "names the output folder, out/<name>",
        ),
        "driveline:".into(),
        commented(
            &format!("  preset: {driveline_preset}"),
            &format!("`ptolife presets show {driveline_preset}` lists every parameter"),
        ),
        commented("  gears:", "by id, in mm; a field left out keeps its value"),
    ];
    for (i, gear) in driveline.gears.iter().flatten().enumerate() {
        let (teeth, face, bore) = (
            gear.teeth.expect("a preset gear's teeth"),
            gear.face_width_mm.expect("a preset gear's face width").0,
            gear.bore_mm.expect("a preset gear's bore").0,
        );
        let module = gear.module_mm.expect("a preset gear's module").0;
        lines.push(commented(
            &format!(
                "    - {{ id: {}, teeth: {teeth}, face_width_mm: {}, bore_mm: {} }}",
                gear.id.as_deref().expect("a preset gear's id"),
                shown(face),
                shown(bore)
            ),
            &format!(
                "{}; module_mm: {}",
                GEAR_ROLES.get(i).copied().unwrap_or("a gear"),
                shown(module)
            ),
        ));
    }
    match &spec.drive_modes {
        DriveModesSpec::Preset(p) => {
            let only = p
                .only
                .as_ref()
                .map_or(String::new(), |ids| format!(", only: [{}]", ids.join(", ")));
            lines.push(commented(
                &format!("drive_modes: {{ preset: {}{only} }}", p.preset),
                "or a list of {id, gear_position, pto_speed_rpm, pto_torque_nm}",
            ));
        }
        DriveModesSpec::List(modes) => {
            lines.push(commented(
                "drive_modes:",
                "PTO speeds in r/min, torques in N·m",
            ));
            for m in modes {
                lines.push(format!(
                    "  - {{ id: {}, gear_position: {}{}, pto_speed_rpm: {}, pto_torque_nm: {}{} }}",
                    m.id,
                    m.gear_position,
                    m.group.map_or(String::new(), |g| format!(", group: {g}")),
                    shown(m.pto_speed_rpm.0),
                    shown(m.pto_torque_nm.0),
                    m.driveline
                        .as_ref()
                        .map_or(String::new(), |d| format!(", driveline: {d}"))
                ));
            }
        }
    }
    let engine = spec
        .excitation
        .engine
        .preset
        .clone()
        .or(EngineSpec::default().preset)
        .expect("the default engine is a preset");
    lines.push("excitation:".into());
    lines.push(commented(
        &format!("  engine: {{ preset: {engine} }}"),
        "its firing pulses; or constant",
    ));
    lines.push(commented(
        &format!("  load: {{ kind: {} }}", spec.excitation.load.kind.name()),
        "or rotary_tiller, or measured: {file, time, torque, speed}",
    ));
    let sim = &spec.simulation;
    lines.push(commented(
        &format!(
            "simulation: {{ duration_s: {}, warmup_s: {} }}",
            shown(sim.duration_s.0),
            shown(sim.warmup_s.0)
        ),
        "analysed after a discarded warm-up [s]",
    ));
    lines.push("fatigue:".into());
    lines.push(commented(
        &format!(
            "  required_life_h: {}",
            shown(spec.fatigue.required_life_h.0)
        ),
        "[h], what the safety factors are for",
    ));
    let duty = spec
        .fatigue
        .duty_cycle
        .preset
        .clone()
        .or(DutyCycleSpec::default().preset)
        .expect("the default duty cycle is a preset");
    lines.push(commented(
        &format!("  duty_cycle: {{ preset: {duty} }}"),
        "or hours: {<mode id>: h, …}",
    ));
    if spec.stages != STAGE_CHAIN {
        lines.push(commented(
            &format!("stages: [{}]", spec.stages.join(", ")),
            &format!("a prefix of {}", STAGE_CHAIN.join(", ")),
        ));
    }
    lines.push(match &spec.rerun {
        RerunSpec::Off(_) => commented("rerun: off", "or { save: recording.rrd }"),
        RerunSpec::Record(_) => commented(
            "rerun: { save: recording.rrd }",
            "the Rerun recording; or off",
        ),
    });
    Ok(lines.join("\n") + "\n")
}

/// Write the starter pipeline from `preset` to `file`, named after the file's stem; never over an
/// existing file.
pub fn write_starter(file: &Path, preset: &str) -> Result<String, StarterError> {
    let shown_file = || file.display().to_string();
    let name = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| is_id(s))
        .ok_or_else(|| StarterError::BadName(shown_file()))?;
    let text = starter_pipeline(preset, &name)?;
    let io = |source| StarterError::Io {
        path: shown_file(),
        source,
    };
    let mut out = match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(file)
    {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            return Err(StarterError::Exists(shown_file()))
        }
        Err(e) => return Err(io(e)),
    };
    if let Err(e) = std::io::Write::write_all(&mut out, text.as_bytes()) {
        // Only what this call made is removed.
        let _ = std::fs::remove_file(file);
        return Err(io(e));
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Plan;

    /// `resolved` without its `name` and `output`.
    fn without_name(mut plan: Plan) -> crate::spec::PipelineFile {
        plan.resolved.name = String::new();
        plan.resolved.output = None;
        plan.resolved
    }

    #[test]
    fn the_starter_resolves_to_its_presets_plan_but_for_its_name() {
        for preset in presets::names(PresetKind::Pipeline) {
            let text = starter_pipeline(preset, "my-pto").unwrap();
            let starter =
                Plan::from_yaml("my-pto.yaml", &text).unwrap_or_else(|e| panic!("{e}\n{text}"));
            assert_eq!(starter.output, std::path::PathBuf::from("out/my-pto"));
            let original =
                Plan::from_yaml(preset, presets::pipeline_text(preset).unwrap()).unwrap();
            assert_eq!(without_name(starter), without_name(original), "{preset}");
        }
    }

    #[test]
    fn the_starter_comments_every_line_it_sets_with_a_unit_or_a_choice() {
        for preset in presets::names(PresetKind::Pipeline) {
            let text = starter_pipeline(preset, "my-pto").unwrap();
            let mut listed = false;
            for line in text.lines() {
                // A list of drive modes is commented once, on its key.
                let item = line.trim_start().starts_with("- {") && !line.contains("teeth");
                let set = line.contains(": ") && !line.trim_start().starts_with('#');
                assert!(
                    !set || item || line.contains(" # "),
                    "{preset}: uncommented: {line}"
                );
                listed |= item;
            }
            assert_eq!(listed, preset == "paper-validation", "{preset}");
        }
        let text = starter_pipeline("paper-table5", "my-pto").unwrap();
        assert!(
            text.contains("teeth: 18, face_width_mm: 28, bore_mm: 50"),
            "{text}"
        );
        assert!(text.contains("module_mm: 4.5"), "{text}");
    }

    #[test]
    fn a_starter_never_overwrites_and_needs_a_name() {
        let dir = std::env::temp_dir().join(format!("ptolife-starter-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("mine.yaml");
        std::fs::write(&file, "my own").unwrap();
        assert!(matches!(
            write_starter(&file, "paper-table5"),
            Err(StarterError::Exists(_))
        ));
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "my own");
        assert!(matches!(
            write_starter(&dir.join("a b.yaml"), "paper-table5"),
            Err(StarterError::BadName(_))
        ));
        assert!(matches!(
            write_starter(&dir.join("x.yaml"), "nope"),
            Err(StarterError::UnknownPreset { .. })
        ));
        assert!(!dir.join("x.yaml").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
