//! The embedded presets: YAML files of `pipeline/presets/` (a section each) and the example
//! pipelines, compiled in with `include_str!`, so `ptolife presets show NAME` prints exactly what
//! runs. The plan's first phase expands them ([`crate::plan`]); the libraries' own constructors of
//! the same values (`Shao2022Parameters::default`, `table5`, `EngineTorque::diesel_6cyl`, the
//! material's `SnCurve`s) are checked against these files by the tests.

/// What kind of section a preset fills.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PresetKind {
    /// `driveline: {preset: …}`.
    Driveline,
    /// `drive_modes: {preset: …}`.
    DriveModes,
    /// `excitation.engine: {preset: …}`.
    Engine,
    /// `fatigue.material: {preset: …}`.
    Material,
    /// `fatigue.duty_cycle: {preset: …}`.
    DutyCycle,
    /// A whole pipeline file, run by `ptolife run` when no file is given (`paper-table5`).
    Pipeline,
}

/// One embedded preset.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// Name as written in a pipeline file.
    pub name: &'static str,
    /// Section it fills.
    pub kind: PresetKind,
    /// One line on what it is.
    pub description: &'static str,
    /// The YAML it stands for.
    pub text: &'static str,
}

/// What duty-cycle preset `uniform` stands for, which depends on the run's drive modes.
const UNIFORM_DUTY_CYCLE: &str =
    "# shares: 1/N of the required life for each of the run's N drive modes\n\
     # (resolved.yaml lists them)\n";

/// Every preset, by kind.
pub const PRESETS: [Preset; 9] = [
    Preset {
        name: "shao2022",
        kind: PresetKind::Driveline,
        description: "Shao et al. 2022 PTO driveline, 17 DOF, both gear positions",
        text: include_str!("../presets/shao2022.yaml"),
    },
    Preset {
        name: "shao2022-reduced",
        kind: PresetKind::Driveline,
        description:
            "the same parameters in the paper's Eq. (12) network, 8 DOF, 1000 position only",
        text: include_str!("../presets/shao2022-reduced.yaml"),
    },
    Preset {
        name: "table5",
        kind: PresetKind::DriveModes,
        description: "the 24 drive modes of the paper's Table 5, pto540-g01 … pto1000-g12",
        text: include_str!("../presets/table5.yaml"),
    },
    Preset {
        name: "diesel-6cyl",
        kind: PresetKind::Engine,
        description: "six-cylinder four-stroke firing pulses: orders 3, 6, 9 at 0.8, 0.25, 0.08",
        text: include_str!("../presets/diesel-6cyl.yaml"),
    },
    Preset {
        name: "constant",
        kind: PresetKind::Engine,
        description: "constant engine torque, no firing pulses",
        text: include_str!("../presets/constant.yaml"),
    },
    Preset {
        name: "18CrNiMo7-6-case-carburized",
        kind: PresetKind::Material,
        description: "S-N curves of case-carburized gear steel (ISO 6336-5 MQ): bending 430 MPa·YST, contact 1500 MPa",
        text: include_str!("../presets/18CrNiMo7-6-case-carburized.yaml"),
    },
    Preset {
        name: "uniform",
        kind: PresetKind::DutyCycle,
        description: "every drive mode of the run an equal share of the required life",
        text: UNIFORM_DUTY_CYCLE,
    },
    Preset {
        name: "paper-table5",
        kind: PresetKind::Pipeline,
        description: "the default run: Table 5 sweep of the 17-DOF model with firing pulses",
        text: include_str!("../examples/paper-table5.yaml"),
    },
    Preset {
        name: "paper-validation",
        kind: PresetKind::Pipeline,
        description: "group 6 of the 1000 position, full and reduced model",
        text: include_str!("../examples/paper-validation.yaml"),
    },
];

/// The text of pipeline preset `name`.
pub fn pipeline_text(name: &str) -> Option<&'static str> {
    text(PresetKind::Pipeline, name)
}

/// The YAML file of preset `name` of `kind`: the section it stands for, which may itself start
/// from another preset of its kind (`preset: NAME`).
pub fn text(kind: PresetKind, name: &str) -> Option<&'static str> {
    PRESETS
        .iter()
        .find(|p| p.kind == kind && p.name == name)
        .map(|p| p.text)
}

/// The YAML that preset `name` stands for.
pub fn show(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|p| p.name == name).map(|p| p.text)
}

/// The names of the presets of `kind`, for error messages.
pub fn names(kind: PresetKind) -> Vec<&'static str> {
    PRESETS
        .iter()
        .filter(|p| p.kind == kind)
        .map(|p| p.name)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_preset_can_be_shown() {
        for p in PRESETS {
            let text = show(p.name).unwrap_or_else(|| panic!("{}", p.name));
            assert!(!text.is_empty());
        }
        assert!(show("nope").is_none());
    }
}
