//! The `driveline` and `drive_modes` sections: the network, the gears and what is lumped on
//! them, the couplings, and the operating points.

use super::NonNegative;
use super::Positive;
use ptolife_stages::dynamics::driveline::ContactModel;
use ptolife_stages::dynamics::driveline::DampingMass;
use ptolife_stages::dynamics::shao2022::Network;
use ptolife_stages::dynamics::vocabulary::GearPosition;
use schemars::JsonSchema;
use serde::Deserialize;
use serde::Deserializer;
use serde::Serialize;

/// The driveline. With `preset`, every field left out comes from the preset; without, every field
/// must be given.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DrivelineSpec {
    /// `shao2022` or `shao2022-reduced`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// The network the parameters build.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub network: Option<Network>,
    /// Gear material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialSpec>,
    /// Gears 1 to 5, in order: gear 1 and 3 the 540 pair, 2 and 4 the 1000 pair, 5 the sliding
    /// sleeve. An override list replaces gears by position; fields left out keep their values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gears: Option<Vec<GearSpec>>,
    /// Bearing supports of every gear (paper Table 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub support: Option<SupportSpec>,
    /// Engine inertia Je \[kg·m²\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine_inertia_kg_m2: Option<Positive>,
    /// Load inertia JL \[kg·m²\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_inertia_kg_m2: Option<Positive>,
    /// Clutch torsional stiffness \[N·m/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clutch_stiffness_nm_per_rad: Option<Positive>,
    /// Clutch damping \[N·m·s/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clutch_damping_nm_s_per_rad: Option<NonNegative>,
    /// Coupling torsional stiffness \[N·m/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coupling_stiffness_nm_per_rad: Option<Positive>,
    /// Coupling damping \[N·m·s/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coupling_damping_nm_s_per_rad: Option<NonNegative>,
    /// Driving-shaft stiffness between gears 1 and 2 \[N·m/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shaft_stiffness_nm_per_rad: Option<Positive>,
    /// Its damping \[N·m·s/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shaft_damping_nm_s_per_rad: Option<NonNegative>,
    /// Spline torsional stiffness of gear 5 in the engaged gear \[N·m/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spline_stiffness_nm_per_rad: Option<Positive>,
    /// Its damping \[N·m·s/rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spline_damping_nm_s_per_rad: Option<NonNegative>,
    /// Spline radial stiffness \[N/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spline_radial_stiffness_n_per_m: Option<Positive>,
    /// Its damping \[N·s/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spline_radial_damping_n_s_per_m: Option<NonNegative>,
    /// Mesh damping ratio ξ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh_damping_ratio: Option<NonNegative>,
    /// Tooth friction coefficient.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_coefficient: Option<NonNegative>,
    /// Drag on the idle driven gear \[N·m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub idle_drag_torque_nm: Option<NonNegative>,
    /// Masses of the mesh damping's equivalent mass: `translational` (the gear masses, as the
    /// paper's formula writes them) or `torsional` (J1·J2/(J1·rb2² + J2·rb1²)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh_damping_mass: Option<DampingMass>,
    /// Stiffness of the pair in power flow: `loaded` (extended tooth contact under the mode's
    /// mean mesh force) or `unloaded` (the theoretical involutes, jumps at the contact changes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh_contact: Option<ContactModel>,
    /// Regularisation velocity of the tooth friction \[m/s\]: the friction direction is the
    /// sliding velocity over it, clamped to ±1; 0 is Coulomb's switch at the pitch point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_regularisation_m_per_s: Option<NonNegative>,
    /// The engine's rated speed \[r/min\]; modes above it are flagged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine_rated_speed_rpm: Option<Positive>,
    /// The distance between the two shafts that carry gears 1 and 2 and gears 3 and 4 \[mm\],
    /// for profile-shifted pairs: each pair's standard centre distance m·(z₁ + z₂)/2 may then
    /// differ from it by up to one module (a sum of profile shift coefficients of ±1). Without
    /// it, the two pairs' standard centre distances must agree within 0.01 mm. The stiffness and
    /// stresses are computed for the standard (unshifted) teeth either way.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre_distance_mm: Option<Positive>,
}

impl DrivelineSpec {
    /// The paper's driveline, `{preset: shao2022}`: the default of a file that names none.
    pub fn paper() -> Self {
        Self {
            preset: Some("shao2022".into()),
            ..Self::default()
        }
    }
}

/// Gear material.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Young's modulus \[GPa\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_gpa: Option<Positive>,
    /// Poisson's ratio.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson_ratio: Option<Positive>,
    /// Density \[kg/m³\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_per_m3: Option<Positive>,
}

/// One standard spur gear (full-depth basic rack) and what is lumped onto it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GearSpec {
    /// Number of teeth.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub teeth: Option<u32>,
    /// Module \[mm\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub module_mm: Option<Positive>,
    /// Face width \[mm\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub face_width_mm: Option<Positive>,
    /// Pressure angle \[degrees\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_angle_deg: Option<Positive>,
    /// Bore diameter \[mm\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bore_mm: Option<Positive>,
    /// Shaft and bearing mass lumped onto the gear's translation \[kg\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lumped_mass_kg: Option<NonNegative>,
    /// Shaft inertia turning with the gear \[kg·m²\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lumped_inertia_kg_m2: Option<NonNegative>,
}

/// Bearing support of a gear, lateral (along the line of action) and vertical.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SupportSpec {
    /// \[N/m\]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral_stiffness_n_per_m: Option<Positive>,
    /// \[N/m\]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_stiffness_n_per_m: Option<Positive>,
    /// \[N·s/m\]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral_damping_n_s_per_m: Option<NonNegative>,
    /// \[N·s/m\]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_damping_n_s_per_m: Option<NonNegative>,
}

/// The drive modes: a preset (`table5`) with an optional selection, or an explicit list.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum DriveModesSpec {
    /// `{preset: table5, only: [pto1000-g06]}`.
    Preset(DriveModesPreset),
    /// `[{id, gear_position, pto_speed_rpm, pto_torque_nm}, …]`.
    List(Vec<DriveModeSpec>),
}

/// A drive-mode preset and which of its modes to run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DriveModesPreset {
    /// `table5`: the 24 modes of the paper's Table 5.
    pub preset: String,
    /// Mode ids to keep, in the preset's order; all when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub only: Option<Vec<String>>,
}

// By hand rather than `untagged`, whose error says only that no variant matched: a mapping is a
// preset, a sequence a list, and each reports its own errors with their locations.
impl<'de> Deserialize<'de> for DriveModesSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = DriveModesSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a mapping {preset: table5} or a list of drive modes")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<Self::Value, A::Error> {
                DriveModesPreset::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(DriveModesSpec::Preset)
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                seq: A,
            ) -> Result<Self::Value, A::Error> {
                Vec::deserialize(serde::de::value::SeqAccessDeserializer::new(seq))
                    .map(DriveModesSpec::List)
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// One drive mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DriveModeSpec {
    /// Identifier, used in file names: letters, digits, `-` and `_`.
    pub id: String,
    /// Gear position.
    pub gear_position: GearPosition,
    /// Table 5 group, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub group: Option<u32>,
    /// PTO speed \[r/min\].
    pub pto_speed_rpm: Positive,
    /// PTO torque \[N·m\].
    pub pto_torque_nm: Positive,
    /// The network for this mode, when it differs from the driveline's (to compare the full and
    /// reduced models at one operating point).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub network: Option<Network>,
}
