//! The driveline: the file's values in SI as the model's parameters, the drive modes, and one
//! assembled model per network and gear position.

use super::file_names::is_id;
use super::FatiguePlan;
use super::PlanError;
use super::PlannedMode;
use super::Resolver;
use crate::spec::DriveModeSpec;
use crate::spec::DriveModesSpec;
use crate::spec::DrivelineSpec;
use ptolife_load_spectra::DriveMode;
use ptolife_stages::dynamics::driveline::Support;
use ptolife_stages::dynamics::gear::GearGeometry;
use ptolife_stages::dynamics::gear::GearMaterial;
use ptolife_stages::dynamics::mesh_stiffness::FrictionLaw;
use ptolife_stages::dynamics::model::DrivelineModel;
use ptolife_stages::dynamics::model::{Inputs, OperatingPoint};
use ptolife_stages::dynamics::shao2022::GearParameters;
use ptolife_stages::dynamics::shao2022::Network;
use ptolife_stages::dynamics::shao2022::Shao2022Parameters;
use ptolife_stages::dynamics::simulate::SimulationSettings;
use ptolife_stages::dynamics::stability::{step_limit, DIVERGED_DEFLECTION_M};
use ptolife_stages::dynamics::vocabulary::GearPosition;
use ptolife_stages::fatigue::tooth_stress::RimThickness;
use std::collections::BTreeMap;
use std::sync::Arc;

/// A time of `seconds` in µs to three decimals, or with an exponent below a nanosecond.
fn micro(seconds: f64) -> String {
    let us = seconds * 1e6;
    if us >= 1e-3 {
        format!("{us:.3}")
    } else {
        format!("{us:.3e}")
    }
}

/// How far the standard centre distances of pairs 1/3 and 2/4 may differ without a stated
/// `centre_distance_mm` \[mm\]: below a centre distance's manufacturing tolerance (ISO 286 js7
/// is ±23 µm at 189 mm), so that only rounding passes.
pub(super) const CENTRE_DISTANCE_TOLERANCE_MM: f64 = 0.01;

impl Resolver<'_> {
    /// The preset (if any) with the file's fields laid over it.
    pub(super) fn parameters(&self, d: &DrivelineSpec) -> Result<Shao2022Parameters, PlanError> {
        let need = |path: &str| {
            self.error(
                format!("driveline.{path}"),
                "missing: give it, or a `preset` that does",
            )
        };
        // The value of `$owner.$field`, a missing one reported at `$prefix` + the field's name.
        macro_rules! get {
            ($owner:expr, $prefix:literal, $field:ident) => {
                $owner
                    .$field
                    .ok_or_else(|| need(concat!($prefix, stringify!($field))))?
                    .0
            };
        }
        if d.network.is_none() {
            return Err(need("network"));
        }
        let m = d.material.as_ref().ok_or_else(|| need("material"))?;
        let material = GearMaterial {
            youngs_modulus_pa: get!(m, "material.", youngs_modulus_gpa) * 1e9,
            poisson_ratio: get!(m, "material.", poisson_ratio),
            density_kg_per_m3: get!(m, "material.", density_kg_per_m3),
        };
        if material.poisson_ratio >= 0.5 {
            return Err(self.error(
                "driveline.material.poisson_ratio",
                format!("expected less than 0.5, got {}", material.poisson_ratio),
            ));
        }
        let gears = d.gears.as_ref().ok_or_else(|| need("gears"))?;
        if gears.len() != 5 {
            return Err(self.error(
                "driveline.gears",
                format!("expected gears 1 to 5, got {} gears", gears.len()),
            ));
        }
        let gear = |i: usize| -> Result<GearParameters, PlanError> {
            let g = &gears[i];
            let at = |f: &str| format!("gears[{i}].{f}");
            let teeth = g.teeth.ok_or_else(|| need(&at("teeth")))?;
            if teeth < 8 {
                return Err(self.error(
                    format!("driveline.{}", at("teeth")),
                    format!(
                        "expected at least 8 teeth (a standard rack undercuts below), got {teeth}"
                    ),
                ));
            }
            let module_mm = g.module_mm.ok_or_else(|| need(&at("module_mm")))?.0;
            let bore_mm = g.bore_mm.ok_or_else(|| need(&at("bore_mm")))?.0;
            let geometry = GearGeometry::standard(
                teeth,
                module_mm * 1e-3,
                g.face_width_mm.ok_or_else(|| need(&at("face_width_mm")))?.0 * 1e-3,
                g.pressure_angle_deg
                    .ok_or_else(|| need(&at("pressure_angle_deg")))?
                    .0
                    .to_radians(),
                bore_mm * 0.5e-3,
            );
            if geometry.bore_radius_m >= geometry.root_radius_m() {
                return Err(self.error(
                    format!("driveline.{}", at("bore_mm")),
                    format!(
                        "expected less than the root diameter {:.1} mm, got {bore_mm}",
                        2e3 * geometry.root_radius_m()
                    ),
                ));
            }
            if let Err(rim) = RimThickness::of(&geometry) {
                return Err(self.error(
                    format!("driveline.{}", at("bore_mm")),
                    format!("gear {}: {rim}", i + 1),
                ));
            }
            Ok(GearParameters {
                geometry,
                lumped_mass_kg: g
                    .lumped_mass_kg
                    .ok_or_else(|| need(&at("lumped_mass_kg")))?
                    .0,
                lumped_inertia_kg_m2: g
                    .lumped_inertia_kg_m2
                    .ok_or_else(|| need(&at("lumped_inertia_kg_m2")))?
                    .0,
            })
        };
        let s = d.support.as_ref().ok_or_else(|| need("support"))?;
        let gears = [gear(0)?, gear(1)?, gear(2)?, gear(3)?, gear(4)?];
        self.check_centre_distances(&gears, d.centre_distance_mm.map(|a| a.0))?;
        let [gear1, gear2, gear3, gear4, gear5] = gears;
        Ok(Shao2022Parameters {
            material,
            gear1,
            gear2,
            gear3,
            gear4,
            gear5,
            support: Support {
                lateral_stiffness_n_per_m: get!(s, "support.", lateral_stiffness_n_per_m),
                vertical_stiffness_n_per_m: get!(s, "support.", vertical_stiffness_n_per_m),
                lateral_damping_n_s_per_m: get!(s, "support.", lateral_damping_n_s_per_m),
                vertical_damping_n_s_per_m: get!(s, "support.", vertical_damping_n_s_per_m),
            },
            engine_inertia_kg_m2: get!(d, "", engine_inertia_kg_m2),
            load_inertia_kg_m2: get!(d, "", load_inertia_kg_m2),
            clutch_stiffness_nm_per_rad: get!(d, "", clutch_stiffness_nm_per_rad),
            clutch_damping_nm_s_per_rad: get!(d, "", clutch_damping_nm_s_per_rad),
            coupling_stiffness_nm_per_rad: get!(d, "", coupling_stiffness_nm_per_rad),
            coupling_damping_nm_s_per_rad: get!(d, "", coupling_damping_nm_s_per_rad),
            shaft_stiffness_nm_per_rad: get!(d, "", shaft_stiffness_nm_per_rad),
            shaft_damping_nm_s_per_rad: get!(d, "", shaft_damping_nm_s_per_rad),
            spline_stiffness_nm_per_rad: get!(d, "", spline_stiffness_nm_per_rad),
            spline_damping_nm_s_per_rad: get!(d, "", spline_damping_nm_s_per_rad),
            spline_radial_stiffness_n_per_m: get!(d, "", spline_radial_stiffness_n_per_m),
            spline_radial_damping_n_s_per_m: get!(d, "", spline_radial_damping_n_s_per_m),
            mesh_damping_ratio: get!(d, "", mesh_damping_ratio),
            friction_coefficient: get!(d, "", friction_coefficient),
            idle_drag_torque_nm: get!(d, "", idle_drag_torque_nm),
            mesh_damping_mass: d
                .mesh_damping_mass
                .ok_or_else(|| need("mesh_damping_mass"))?,
            mesh_contact: d.mesh_contact.ok_or_else(|| need("mesh_contact"))?,
            friction_law: match get!(d, "", friction_regularisation_m_per_s) {
                0.0 => FrictionLaw::Switch,
                velocity_m_per_s => FrictionLaw::Regularised { velocity_m_per_s },
            },
            engine_rated_speed_rpm: get!(d, "", engine_rated_speed_rpm),
        })
    }

    /// Gears 1/3 and 2/4 sit on the same two shafts: their standard centre distances must agree
    /// (within [`CENTRE_DISTANCE_TOLERANCE_MM`]), or, with the shafts' distance `stated`, each
    /// differ from it by no more than profile shift can absorb (one module).
    fn check_centre_distances(
        &self,
        gears: &[GearParameters; 5],
        stated: Option<f64>,
    ) -> Result<(), PlanError> {
        let pair = |p: usize, w: usize| {
            let (a, b) = (&gears[p].geometry, &gears[w].geometry);
            // In µm, so that 4.500000000000001 mm reads as the 4.5 mm of the file.
            let module_mm = (a.module_m * 1e9).round() / 1e6;
            let standard_mm = 1e3 * (a.pitch_radius_m() + b.pitch_radius_m());
            let text = format!(
                "pair {}/{} ({} + {} teeth of module {} mm: {:.3} mm)",
                p + 1,
                w + 1,
                a.teeth,
                b.teeth,
                module_mm,
                standard_mm
            );
            (standard_mm, module_mm, text)
        };
        let (pairs, a540, a1000) = ([(0, 2), (1, 3)], pair(0, 2), pair(1, 3));
        match stated {
            None => {
                if (a540.0 - a1000.0).abs() > CENTRE_DISTANCE_TOLERANCE_MM {
                    return Err(self.error(
                        "driveline.gears",
                        format!(
                            "gears 1/3 and 2/4 sit on the same two shafts, so their centre \
                             distances must agree: {} and {} differ by {:.3} mm; give \
                             `driveline.centre_distance_mm` if the pairs are profile-shifted",
                            a540.2,
                            a1000.2,
                            (a540.0 - a1000.0).abs()
                        ),
                    ));
                }
            }
            Some(shafts_mm) => {
                for ((standard_mm, module_mm, text), (p, w)) in [a540, a1000].into_iter().zip(pairs)
                {
                    if (standard_mm - shafts_mm).abs() > module_mm {
                        return Err(self.error(
                            "driveline.centre_distance_mm",
                            format!(
                                "{text} is {:.3} mm from the shafts' {shafts_mm} mm: more than \
                                 the one module ({module_mm} mm) profile shift can absorb; \
                                 change the teeth or module of gears {} and {}",
                                (standard_mm - shafts_mm).abs(),
                                p + 1,
                                w + 1
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// Refuse an integration step outside RK4's stability region for the network linearised at
    /// mode `mode_id`'s operating `point`, naming the coordinate that makes it that stiff and the
    /// `steps_per_sample` that would do (with a tenth to spare: the linearisation is at one
    /// mesh phase; a multiple of `oversampling`). A static mesh deflection beyond what the
    /// simulation takes for divergence is refused first: no step integrates that.
    fn check_step(
        &self,
        model: &DrivelineModel,
        mode_id: &str,
        point: &OperatingPoint,
        settings: &SimulationSettings,
        oversampling: u32,
    ) -> Result<(), PlanError> {
        let inputs = Inputs {
            engine_torque_nm: point.engine_torque_nm,
            load_torque_nm: point.load_torque_nm,
            mesh_lead_s: 0.0,
        };
        let limit = step_limit(model, point.engine_speed_rad_per_s, inputs)
            .map_err(|e| self.error("driveline", format!("{}: {}", e.parameter, e.reason)))?;
        for (mesh, deflection) in model
            .driveline()
            .meshes
            .iter()
            .zip(&limit.static_mesh_deflection_m)
        {
            if deflection.abs() > DIVERGED_DEFLECTION_M {
                return Err(self.error(
                    "driveline",
                    format!(
                        "in mode {}, pair {} deflects {:.3e} m under the mode's static torque, \
                         beyond the {DIVERGED_DEFLECTION_M} m at which a simulation is taken to \
                         have diverged (the paper's pairs deflect about 3e-5 m): its mesh \
                         stiffness is far too low; check the face widths and module of its gears",
                        mode_id,
                        mesh.name,
                        deflection.abs()
                    ),
                ));
            }
        }
        let step_s = settings.step_s();
        if step_s <= limit.largest_stable_step_s {
            return Ok(());
        }
        // A multiple of the stress grid's oversampling, which must divide it.
        let oversampling = f64::from(oversampling.max(1));
        let needed =
            (1.0 / (settings.sample_rate_hz * 0.9 * limit.largest_stable_step_s) / oversampling)
                .ceil()
                * oversampling;
        let s = &limit.stiffest;
        let (mass, stiffness, damping) = if s.name.ends_with("rotation") {
            ("kg·m²", "N·m/rad", "N·m·s/rad")
        } else {
            ("kg", "N/m", "N·s/m")
        };
        let l = limit.limiting_eigenvalue;
        Err(self.error(
            "simulation.steps_per_sample",
            format!(
                "a step of {} µs ({} Hz × {}) is outside RK4's stability region in mode {}: \
                 the network's fastest eigenvalue, {:.3e} {:+.3e}i 1/s, needs a step below \
                 {} µs. It comes from {}: {:.3e} {mass} against a stiffness of {:.3e} \
                 {stiffness} and a damping of {:.3e} {damping}. `steps_per_sample: {needed}` \
                 would work, or a heavier or less stiffly held {}",
                micro(step_s),
                settings.sample_rate_hz,
                settings.steps_per_sample,
                mode_id,
                l.re,
                l.im.abs(),
                micro(limit.largest_stable_step_s),
                s.name,
                s.mass,
                s.stiffness,
                s.damping,
                s.name.split(' ').next().unwrap_or("body"),
            ),
        ))
    }

    /// The drive modes of the complete file, their ids checked.
    pub(super) fn drive_modes(
        &self,
        spec: &DriveModesSpec,
    ) -> Result<Vec<DriveModeSpec>, PlanError> {
        let DriveModesSpec::List(modes) = spec else {
            unreachable!("phase 1 expands the drive-mode preset")
        };
        let modes = modes.clone();
        if modes.is_empty() {
            return Err(self.error("drive_modes", "expected at least one drive mode"));
        }
        let mut seen = BTreeMap::new();
        for (i, m) in modes.iter().enumerate() {
            if !is_id(&m.id) {
                return Err(self.error(
                    format!("drive_modes[{i}].id"),
                    format!(
                        "expected letters, digits, `-` and `_` (it names files), got `{}`",
                        m.id
                    ),
                ));
            }
            if let Some(first) = seen.insert(m.id.clone(), i) {
                return Err(self.error(
                    format!("drive_modes[{i}].id"),
                    format!("`{}` is already the id of drive_modes[{first}]", m.id),
                ));
            }
        }
        Ok(modes)
    }

    /// Assemble one model per gear position in use and derive each mode's operating point;
    /// checks the sample rate against every mode's mesh frequencies.
    pub(super) fn plan_modes(
        &self,
        specs: &[DriveModeSpec],
        parameters: &Shao2022Parameters,
        network: Network,
        settings: &SimulationSettings,
        fatigue: &FatiguePlan,
    ) -> Result<Vec<PlannedMode>, PlanError> {
        type ModelKey = (Network, GearPosition);
        let mut models: BTreeMap<ModelKey, (Arc<DrivelineModel>, f64)> = BTreeMap::new();
        specs
            .iter()
            .enumerate()
            .map(|(i, spec)| {
                let position = spec.gear_position;
                let network = spec.network.unwrap_or(network);
                let (model, ratio) = match models.get(&(network, position)) {
                    Some(m) => m.clone(),
                    None => {
                        let driveline = network.driveline(parameters, position).ok_or_else(|| {
                            self.error(
                                format!("drive_modes[{i}].gear_position"),
                                "the shao2022-reduced network models the 1000 position only (paper Eq. 12); use shao2022 for pto540 modes",
                            )
                        })?;
                        let wrap = |e: ptolife_stages::dynamics::driveline::ParameterError| {
                            self.error("driveline", format!("{}: {}", e.parameter, e.reason))
                        };
                        let ratio = driveline.transmission_ratio().map_err(wrap)?;
                        let model = Arc::new(DrivelineModel::new(driveline).map_err(wrap)?);
                        models.insert((network, position), (model.clone(), ratio));
                        (model, ratio)
                    }
                };
                let mode = DriveMode {
                    id: spec.id.clone(),
                    gear_position: position,
                    group: spec.group,
                    pto_speed_rpm: spec.pto_speed_rpm.0,
                    pto_torque_nm: spec.pto_torque_nm.0,
                };
                let engine_speed = mode.engine_speed_rad_per_s(ratio);
                let point = OperatingPoint {
                    engine_speed_rad_per_s: engine_speed,
                    engine_torque_nm: mode.engine_torque_nm(ratio),
                    load_torque_nm: mode.pto_torque_nm,
                };
                let model = Arc::new(
                    model
                        .at_operating_point(&point)
                        .map_err(|e| {
                            self.error(
                                format!("drive_modes[{i}]"),
                                format!("{}: {}", e.parameter, e.reason),
                            )
                        })?,
                );
                for (m, mesh) in model.driveline().meshes.iter().enumerate() {
                    let fm = model.mesh_frequency_hz(m, engine_speed);
                    if settings.sample_rate_hz <= 2.0 * fm {
                        return Err(self.error(
                            "simulation.sample_rate_hz",
                            format!(
                                "expected more than twice the mesh frequency of pair {} in mode {} ({fm:.1} Hz), got {}",
                                mesh.name, mode.id, settings.sample_rate_hz
                            ),
                        ));
                    }
                }
                self.check_step(&model, &mode.id, &point, settings, fatigue.oversampling)?;
                let driveline = model.driveline();
                let engaged_mesh = driveline.engaged_mesh;
                let pinion = driveline.meshes[engaged_mesh].pinion;
                let pinion_speed = engine_speed
                    * driveline.nominal_speed_ratios().expect("validated")[pinion]
                        .expect("validated");
                let pair = driveline.gear_pair(engaged_mesh).expect("validated");
                let rating = fatigue
                    .rating
                    .for_pair(&pair, pinion_speed)
                    .map_err(|e| self.error("fatigue.material", e.to_string()))?;
                Ok(PlannedMode {
                    engine_torque_nm: point.engine_torque_nm,
                    engaged_mesh,
                    engine_speed_rad_per_s: engine_speed,
                    rating,
                    model,
                    mode,
                })
            })
            .collect()
    }
}
