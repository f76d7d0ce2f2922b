//! The embedded presets. The driveline, drive-mode and engine presets are defined once in code,
//! beside the documentation of each value (`ptolife_stages::dynamics::shao2022`, `ptolife_load_spectra`),
//! and shown as the YAML they resolve to; the pipelines are the example files, compiled in with
//! `include_str!`. `ptolife presets show NAME` prints exactly what runs.

use crate::spec::{
    DriveModeSpec, DrivelineSpec, FatigueMaterialSpec, GearSpec, HarmonicSpec, MaterialSpec,
    NonNegative, Positive, SnCurveSpec, SnPointSpec, SupportSpec,
};
use ptolife_load_spectra::{table5, EngineTorque};
use ptolife_stages::dynamics::mesh_stiffness::FrictionLaw;
use ptolife_stages::dynamics::shao2022::Network;
use ptolife_stages::dynamics::shao2022::{GearParameters, Shao2022Parameters};
use ptolife_stages::fatigue::sn_curve::SnCurve;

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
}

/// Every preset, by kind.
pub const PRESETS: [Preset; 9] = [
    Preset {
        name: "shao2022",
        kind: PresetKind::Driveline,
        description: "Shao et al. 2022 PTO driveline, 17 DOF, both gear positions",
    },
    Preset {
        name: "shao2022-reduced",
        kind: PresetKind::Driveline,
        description:
            "the same parameters in the paper's Eq. (12) network, 8 DOF, 1000 position only",
    },
    Preset {
        name: "table5",
        kind: PresetKind::DriveModes,
        description: "the 24 drive modes of the paper's Table 5, pto540-g01 … pto1000-g12",
    },
    Preset {
        name: "diesel-6cyl",
        kind: PresetKind::Engine,
        description: "six-cylinder four-stroke firing pulses: orders 3, 6, 9 at 0.8, 0.25, 0.08",
    },
    Preset {
        name: "constant",
        kind: PresetKind::Engine,
        description: "constant engine torque, no firing pulses",
    },
    Preset {
        name: "18CrNiMo7-6-case-carburized",
        kind: PresetKind::Material,
        description: "S-N curves of case-carburized gear steel (ISO 6336-5 MQ): bending 430 MPa·YST, contact 1500 MPa",
    },
    Preset {
        name: "uniform",
        kind: PresetKind::DutyCycle,
        description: "every drive mode of the run an equal share of the required life",
    },
    Preset {
        name: "paper-table5",
        kind: PresetKind::Pipeline,
        description: "the default run: Table 5 sweep of the 17-DOF model with firing pulses",
    },
    Preset {
        name: "paper-validation",
        kind: PresetKind::Pipeline,
        description: "group 6 of the 1000 position, full and reduced model",
    },
];

/// The text of pipeline preset `name`.
pub fn pipeline_text(name: &str) -> Option<&'static str> {
    match name {
        "paper-table5" => Some(include_str!("../examples/paper-table5.yaml")),
        "paper-validation" => Some(include_str!("../examples/paper-validation.yaml")),
        _ => None,
    }
}

/// The driveline preset `name`, every field given.
pub fn driveline(name: &str) -> Option<DrivelineSpec> {
    let network = match name {
        "shao2022" => Network::Shao2022,
        "shao2022-reduced" => Network::Shao2022Reduced,
        _ => return None,
    };
    let p = Shao2022Parameters::default();
    let gear = |g: &GearParameters| GearSpec {
        teeth: Some(g.geometry.teeth),
        module_mm: Some(Positive(g.geometry.module_m * 1e3)),
        face_width_mm: Some(Positive(g.geometry.face_width_m * 1e3)),
        pressure_angle_deg: Some(Positive(g.geometry.pressure_angle_rad.to_degrees())),
        bore_mm: Some(Positive(2e3 * g.geometry.bore_radius_m)),
        lumped_mass_kg: Some(NonNegative(g.lumped_mass_kg)),
        lumped_inertia_kg_m2: Some(NonNegative(g.lumped_inertia_kg_m2)),
    };
    let s = p.support;
    Some(DrivelineSpec {
        preset: None,
        network: Some(network),
        material: Some(MaterialSpec {
            youngs_modulus_gpa: Some(Positive(p.material.youngs_modulus_pa * 1e-9)),
            poisson_ratio: Some(Positive(p.material.poisson_ratio)),
            density_kg_per_m3: Some(Positive(p.material.density_kg_per_m3)),
        }),
        gears: Some(
            [&p.gear1, &p.gear2, &p.gear3, &p.gear4, &p.gear5]
                .map(gear)
                .to_vec(),
        ),
        support: Some(SupportSpec {
            lateral_stiffness_n_per_m: Some(Positive(s.lateral_stiffness_n_per_m)),
            vertical_stiffness_n_per_m: Some(Positive(s.vertical_stiffness_n_per_m)),
            lateral_damping_n_s_per_m: Some(NonNegative(s.lateral_damping_n_s_per_m)),
            vertical_damping_n_s_per_m: Some(NonNegative(s.vertical_damping_n_s_per_m)),
        }),
        engine_inertia_kg_m2: Some(Positive(p.engine_inertia_kg_m2)),
        load_inertia_kg_m2: Some(Positive(p.load_inertia_kg_m2)),
        clutch_stiffness_nm_per_rad: Some(Positive(p.clutch_stiffness_nm_per_rad)),
        clutch_damping_nm_s_per_rad: Some(NonNegative(p.clutch_damping_nm_s_per_rad)),
        coupling_stiffness_nm_per_rad: Some(Positive(p.coupling_stiffness_nm_per_rad)),
        coupling_damping_nm_s_per_rad: Some(NonNegative(p.coupling_damping_nm_s_per_rad)),
        shaft_stiffness_nm_per_rad: Some(Positive(p.shaft_stiffness_nm_per_rad)),
        shaft_damping_nm_s_per_rad: Some(NonNegative(p.shaft_damping_nm_s_per_rad)),
        spline_stiffness_nm_per_rad: Some(Positive(p.spline_stiffness_nm_per_rad)),
        spline_damping_nm_s_per_rad: Some(NonNegative(p.spline_damping_nm_s_per_rad)),
        spline_radial_stiffness_n_per_m: Some(Positive(p.spline_radial_stiffness_n_per_m)),
        spline_radial_damping_n_s_per_m: Some(NonNegative(p.spline_radial_damping_n_s_per_m)),
        mesh_damping_ratio: Some(NonNegative(p.mesh_damping_ratio)),
        friction_coefficient: Some(NonNegative(p.friction_coefficient)),
        idle_drag_torque_nm: Some(NonNegative(p.idle_drag_torque_nm)),
        mesh_damping_mass: Some(p.mesh_damping_mass),
        mesh_contact: Some(p.mesh_contact),
        friction_regularisation_m_per_s: Some(NonNegative(match p.friction_law {
            FrictionLaw::Switch => 0.0,
            FrictionLaw::Regularised { velocity_m_per_s } => velocity_m_per_s,
        })),
        engine_rated_speed_rpm: Some(Positive(p.engine_rated_speed_rpm)),
    })
}

/// The drive-mode preset `name`.
pub fn drive_modes(name: &str) -> Option<Vec<DriveModeSpec>> {
    (name == "table5").then(|| {
        table5()
            .into_iter()
            .map(|m| DriveModeSpec {
                id: m.id,
                gear_position: m.gear_position,
                group: m.group,
                pto_speed_rpm: Positive(m.pto_speed_rpm),
                pto_torque_nm: Positive(m.pto_torque_nm),
                network: None,
            })
            .collect()
    })
}

/// The engine preset `name`: its firing harmonics.
pub fn engine(name: &str) -> Option<Vec<HarmonicSpec>> {
    let torque = match name {
        "diesel-6cyl" => EngineTorque::diesel_6cyl(1.0),
        "constant" => EngineTorque::constant(1.0),
        _ => return None,
    };
    Some(torque.harmonics.iter().map(HarmonicSpec::from).collect())
}

/// The S-N curves of material preset `name`.
pub fn material(name: &str) -> Option<FatigueMaterialSpec> {
    (name == "18CrNiMo7-6-case-carburized").then(|| {
        let curve = |c: SnCurve| SnCurveSpec {
            points: c
                .points()
                .iter()
                .map(|&(n, s)| SnPointSpec {
                    cycles: Positive(n),
                    stress_mpa: Some(Positive(s * 1e-6)),
                    slope: None,
                })
                .collect(),
        };
        FatigueMaterialSpec {
            preset: None,
            bending: Some(curve(SnCurve::bending_18crnimo7_6())),
            contact: Some(curve(SnCurve::contact_18crnimo7_6())),
        }
    })
}

/// What duty-cycle preset `uniform` resolves to, which depends on the run's drive modes.
const UNIFORM_DUTY_CYCLE: &str =
    "# shares: 1/N of the required life for each of the run's N drive modes\n\
                                  # (resolved.yaml lists them)\n";

/// The YAML that preset `name` stands for.
pub fn show(name: &str) -> Option<String> {
    fn yaml<T: serde::Serialize>(value: T) -> String {
        serde_yaml::to_string(&value).expect("preset types serialise")
    }
    pipeline_text(name)
        .map(str::to_string)
        .or_else(|| driveline(name).map(yaml))
        .or_else(|| drive_modes(name).map(yaml))
        .or_else(|| engine(name).map(yaml))
        .or_else(|| material(name).map(yaml))
        .or_else(|| (name == "uniform").then(|| UNIFORM_DUTY_CYCLE.to_string()))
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
