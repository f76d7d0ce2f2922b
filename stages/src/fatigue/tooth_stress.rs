//! The `tooth_stress` stage ([`ToothStressStage`]) and the ISO 6336 factors behind it: the root
//! section and the form and stress-correction factors YF, YS of ISO 6336-3 method B at any load
//! radius ([`RootSection`], [`RootFactors`]), the rim thickness factor YB ([`RimThickness`]), the
//! contact factors ZH, ZE, Zε, ZB, ZD of ISO 6336-2 ([`ContactStressFactors`]), and the stress of
//! every tooth of the engaged pair
//! ([`ToothStressModel`]) — the tooth pair's share of the simulated mesh force (by the pair
//! stiffnesses) at its place on the path of contact: pulsating, zero outside contact.

use crate::dynamics::gear::{involute, GearGeometry, GearMaterial, GearPair};
use crate::dynamics::mesh_stiffness::{MeshContact, MeshStiffness};
use crate::dynamics::signal::{MissingSignal, Quantity, Signal, SignalBlock, SignalLayout};
use crate::fatigue::histories::MeshFeed;
use crate::fatigue::vocabulary::{FailureMode, GearRole};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_6, TAU};
use std::sync::Arc;

/// The ISO 6336-2 factors of a spur pair, both gears of one material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactStressFactors {
    /// Zone factor ZH = sqrt(2·cos αw / (cos²α · sin αw)) (spur: βb = 0), at the working
    /// pressure angle αw the profile shifts set.
    pub zone: f64,
    /// Elasticity factor ZE = sqrt(1 / (π · 2(1 − ν²)/E)) \[√Pa\].
    pub elasticity_sqrt_pa: f64,
    /// Contact ratio factor Zε = sqrt((4 − εα)/3) (spur).
    pub contact_ratio: f64,
}

impl ContactStressFactors {
    /// The factors of `pair` in `material`.
    pub fn of(pair: &GearPair, material: &GearMaterial) -> Self {
        let (alpha, working) = (
            pair.pinion.pressure_angle_rad,
            pair.working_pressure_angle_rad(),
        );
        let compliance = 2.0 * (1.0 - material.poisson_ratio.powi(2)) / material.youngs_modulus_pa;
        Self {
            // Written so that αw = α (no shift) is sqrt(2/(sin α·cos α)) to the last bit.
            zone: (2.0 / (working.sin() * working.cos())).sqrt() * (working.cos() / alpha.cos()),
            elasticity_sqrt_pa: (1.0 / (std::f64::consts::PI * compliance)).sqrt(),
            contact_ratio: ((4.0 - pair.contact_ratio()) / 3.0).sqrt(),
        }
    }

    /// Nominal contact stress σH0 = ZH·ZE·Zε·sqrt(Ft/(d1·b)·(u + 1)/u) \[Pa\] under pinion torque
    /// `pinion_torque_nm`, Ft = 2·T1/d1 at the reference circle, b the narrower face, u = z2/z1.
    pub fn nominal_stress_pa(&self, pair: &GearPair, pinion_torque_nm: f64) -> f64 {
        let d1 = 2.0 * pair.pinion.pitch_radius_m();
        let width = pair.contact_width_m();
        let u = f64::from(pair.wheel.teeth) / f64::from(pair.pinion.teeth);
        let tangential_force = 2.0 * pinion_torque_nm / d1;
        self.zone
            * self.elasticity_sqrt_pa
            * self.contact_ratio
            * (tangential_force / (d1 * width) * (u + 1.0) / u).sqrt()
    }
}

/// The single pair tooth contact factors ZB (pinion) and ZD (wheel) of ISO 6336-2 for a spur
/// pair: M1, M2 carry the pitch-point stress to the inner point of single pair contact of the
/// pinion (B) and of the wheel (D), where ISO rates pitting; each factor is 1 when its M is
/// below 1. M1 = tan αw / sqrt((√(ra1²/rb1² − 1) − 2π/z1)·(√(ra2²/rb2² − 1) − (εα − 1)·2π/z2)).
pub fn single_pair_contact_factors(pair: &GearPair) -> [f64; 2] {
    let eps = pair.contact_ratio();
    let (z1, z2) = (f64::from(pair.pinion.teeth), f64::from(pair.wheel.teeth));
    let roll = |g: &GearGeometry| ((g.tip_radius_m() / g.base_radius_m()).powi(2) - 1.0).sqrt();
    let (r1, r2) = (roll(&pair.pinion), roll(&pair.wheel));
    let tan_alpha = pair.working_pressure_angle_rad().tan();
    let m1 = tan_alpha / ((r1 - TAU / z1) * (r2 - (eps - 1.0) * TAU / z2)).sqrt();
    let m2 = tan_alpha / ((r2 - TAU / z2) * (r1 - (eps - 1.0) * TAU / z1)).sqrt();
    [m1.max(1.0), m2.max(1.0)]
}

/// The rim of a gear under its root circle and the rim thickness factor YB of ISO 6336-3 for an
/// external gear: YB = 1 for sR/ht ≥ 1.2 and YB = 1.6·ln(2.242·ht/sR) for 0.5 < sR/ht < 1.2, with
/// sR the rim thickness from the root circle to the bore and ht the tooth height. The standard
/// covers no thinner rim ("sR/ht ≤ 0.5 should be avoided"): [`RimThickness::of`] refuses one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RimThickness {
    /// Rim thickness sR = rf − r_bore \[m\].
    pub rim_m: f64,
    /// Tooth height ht = ra − rf \[m\].
    pub tooth_height_m: f64,
    /// The rim thickness factor YB.
    pub factor: f64,
}

/// A rim too thin for ISO 6336-3's rim thickness factor (sR/ht ≤ 0.5).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error(
    "the rim under the root circle is {:.2} mm thick, {:.2} of the {:.2} mm tooth height; ISO 6336-3 \
     rates rims thicker than half the tooth height (sR/ht > 0.5): a smaller bore is needed",
    1e3 * .rim_m,
    .rim_m / .tooth_height_m,
    1e3 * .tooth_height_m
)]
pub struct RimTooThin {
    /// Rim thickness sR \[m\].
    pub rim_m: f64,
    /// Tooth height ht \[m\].
    pub tooth_height_m: f64,
}

impl RimThickness {
    /// The rim of `gear` and its factor; an error when sR/ht ≤ 0.5.
    pub fn of(gear: &GearGeometry) -> Result<Self, RimTooThin> {
        let rim_m = gear.root_radius_m() - gear.bore_radius_m;
        let tooth_height_m = gear.tip_radius_m() - gear.root_radius_m();
        let ratio = rim_m / tooth_height_m;
        if ratio.is_nan() || ratio <= 0.5 {
            return Err(RimTooThin {
                rim_m,
                tooth_height_m,
            });
        }
        let factor = if ratio >= 1.2 {
            1.0
        } else {
            1.6 * (2.242 / ratio).ln()
        };
        Ok(Self {
            rim_m,
            tooth_height_m,
            factor,
        })
    }

    /// sR/ht.
    pub fn ratio(&self) -> f64 {
        self.rim_m / self.tooth_height_m
    }
}

/// Deep tooth factor YDT of ISO 6336-3, taken as 1: it falls below 1 only for a transverse contact
/// ratio above 2.05 and an accuracy grade of 4 or finer, and the standard-depth spur teeth here
/// (εα ≤ 1.75 at 20°) are neither; 1 is also the conservative value.
pub const DEEP_TOOTH_FACTOR: f64 = 1.0;

/// Helix angle factor Yβ of ISO 6336-3 and Zβ of ISO 6336-2: 1 for spur gears (β = 0).
pub const SPUR_HELIX_FACTOR: f64 = 1.0;

/// Contact ratio factor of the root stress, Yε = 0.25 + 0.75/εα (ISO 6336-3, spur).
pub fn bending_contact_ratio_factor(pair: &GearPair) -> f64 {
    0.25 + 0.75 / pair.contact_ratio()
}

/// The critical root section of ISO 6336-3 method B for a gear generated by a rack-type tool with
/// profile shift x: where the 30° tangent touches the root fillet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootSection {
    /// Tooth root chord sFn at the critical section \[m\].
    pub chord_m: f64,
    /// Root fillet radius ρF at the critical section \[m\].
    pub fillet_radius_m: f64,
    /// Auxiliary angle ϑ of the 30° tangent construction \[rad\].
    pub tangent_angle_rad: f64,
    /// Auxiliary quantity G = ρfP/mn − hfP/mn + x.
    pub g: f64,
}

impl RootSection {
    /// The critical section of `gear` (ISO 6336-3:2006, 6.2, external gear, no protuberance).
    pub fn of(gear: &GearGeometry) -> Self {
        let m = gear.module_m;
        let z = f64::from(gear.teeth);
        let alpha = gear.pressure_angle_rad;
        let dedendum = gear.dedendum_coefficient * m;
        let fillet = gear.root_fillet_coefficient * m;
        let e = FRAC_PI_2 / 2.0 * m
            - dedendum * alpha.tan()
            - (1.0 - alpha.sin()) * fillet / alpha.cos();
        let g = fillet / m - dedendum / m + gear.profile_shift_coefficient;
        let h = 2.0 / z * (FRAC_PI_2 - e / m) - FRAC_PI_3;
        // ϑ = 2G/z·tan ϑ − H converges from π/6 in a few iterations (ISO 6336-3 Eq. 6.4).
        let mut theta = FRAC_PI_6;
        for _ in 0..64 {
            let next = 2.0 * g / z * theta.tan() - h;
            if (next - theta).abs() < 1e-15 {
                theta = next;
                break;
            }
            theta = next;
        }
        Self {
            chord_m: m
                * (z * (FRAC_PI_3 - theta).sin() + 3f64.sqrt() * (g / theta.cos() - fillet / m)),
            fillet_radius_m: m
                * (fillet / m + 2.0 * g * g / (theta.cos() * (z * theta.cos().powi(2) - 2.0 * g))),
            tangent_angle_rad: theta,
            g,
        }
    }
}

/// YF and YS of ISO 6336-3 method B for a load on the involute at one radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootFactors {
    /// Form factor YF = 6·(hFe/mn)·cos αFen / ((sFn/mn)²·cos αn).
    pub form: f64,
    /// Stress correction factor YS = (1.2 + 0.13·L)·qs^(1/(1.21 + 2.3/L)), L = sFn/hFe,
    /// qs = sFn/(2ρF).
    pub stress_correction: f64,
    /// Bending moment arm hFe \[m\].
    pub moment_arm_m: f64,
    /// Load direction angle αFen \[rad\].
    pub load_angle_rad: f64,
}

impl RootFactors {
    /// The factors of `gear` loaded at radius `load_radius_m` (ISO 6336-3 Eqs. 6.7–6.11 with
    /// den = 2·`load_radius_m`; method B puts den at the outer point of single pair contact, the
    /// tip radius gives method C's YFa, YSa). γe = (π/2 + 2x·tan α)/z + inv α − inv αen is the
    /// half tooth angle at the load radius.
    pub fn at(gear: &GearGeometry, section: &RootSection, load_radius_m: f64) -> Self {
        let m = gear.module_m;
        let z = f64::from(gear.teeth);
        let alpha = gear.pressure_angle_rad;
        let fillet = gear.root_fillet_coefficient * m;
        let load_pressure_angle = (gear.base_radius_m() / load_radius_m).min(1.0).acos();
        let gamma = gear.base_half_tooth_angle_rad() - involute(load_pressure_angle);
        let load_angle = load_pressure_angle - gamma;
        let theta = section.tangent_angle_rad;
        let arm = 0.5
            * m
            * ((gamma.cos() - gamma.sin() * load_angle.tan()) * 2.0 * load_radius_m / m
                - z * (FRAC_PI_3 - theta).cos()
                - section.g / theta.cos()
                + fillet / m);
        let chord = section.chord_m;
        let l = chord / arm;
        let notch = chord / (2.0 * section.fillet_radius_m);
        Self {
            form: 6.0 * arm / m * load_angle.cos() / ((chord / m).powi(2) * alpha.cos()),
            stress_correction: (1.2 + 0.13 * l) * notch.powf(1.0 / (1.21 + 2.3 / l)),
            moment_arm_m: arm,
            load_angle_rad: load_angle,
        }
    }
}

/// The stress signal of gear `gear` in `failure`: its root stress in bending, its flank stress
/// in contact.
pub fn stress_signal(gear: &str, failure: FailureMode) -> Signal {
    let quantity = match failure {
        FailureMode::Bending => Quantity::BendingStress,
        FailureMode::Contact => Quantity::ContactStress,
    };
    Signal::body(gear, quantity)
}

/// Load factors of ISO 6336 that the simulation does not resolve. KA and KV are 1 by construction
/// (the dynamics and the load are simulated), and the load share between the pairs in contact is
/// taken from their stiffnesses; face load distribution and any transverse correction remain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadFactors {
    /// Face load factor for root stress KFβ (default 1: uniform load across the face).
    pub face_bending: f64,
    /// Transverse load factor for root stress KFα (default 1: the simulated share is the share).
    pub transverse_bending: f64,
    /// Face load factor for contact stress KHβ (default 1).
    pub face_contact: f64,
    /// Transverse load factor for contact stress KHα (default 1).
    pub transverse_contact: f64,
}

impl Default for LoadFactors {
    fn default() -> Self {
        Self {
            face_bending: 1.0,
            transverse_bending: 1.0,
            face_contact: 1.0,
            transverse_contact: 1.0,
        }
    }
}

/// Points of the stress tables along the path of contact; YF·YS and the pair stiffness vary
/// smoothly, so linear interpolation on 256 intervals is within 1e-5 of the formulas.
const PATH_POINTS: usize = 257;

/// Stresses of one tooth pair in contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairStress {
    /// The count of the mesh cycle in which the pair came into contact: the pinion tooth is this
    /// modulo z1, the wheel tooth this modulo z2.
    pub entered: i64,
    /// Its line-of-action position \[m\].
    pub position_m: f64,
    /// Its share of the mesh force.
    pub share: f64,
    /// Root stress of the pinion and of the wheel tooth \[Pa\].
    pub bending_pa: [f64; 2],
    /// Flank contact stress of the pinion and of the wheel tooth \[Pa\].
    pub contact_pa: [f64; 2],
}

/// The stresses of the teeth of one gear pair as a function of mesh position and mesh force,
/// tabulated once along the path of contact (and beyond it, for the tip contacts of a loaded
/// mesh), with each pair's share of the force from the mesh's contact model.
///
/// Root stress of a tooth: σF = Fpair·cos α/(b·mn)·YF(r)·YS(r)·YB·KFβ·KFα, with Fpair the pair's
/// share of the mesh force and YF, YS for the load at the contact radius r; at the outer point of
/// single contact this is ISO 6336-3 method B's σF0·KFβ·KFα exactly. A tip contact loads the tip
/// of one tooth (YF, YS at its tip radius) and the other's flank where the corner meets it.
///
/// Contact stress: σH = ZB·ZH·ZE·Zε·sqrt(Fpair·cos α/(d1·b)·(u + 1)/u·KHβ·KHα) for the pinion, with
/// ZD for the wheel: ISO 6336-2's σH at the inner point of single contact, with the pair's share of
/// the force in place of the whole. The Hertz stress at the contact point itself is not used: an
/// unmodified involute's radius of curvature falls towards zero at the first point of contact,
/// where real teeth carry tip relief and ISO does not rate, and σHlim is calibrated on ISO's
/// formula, Zε included.
///
/// Under instantaneous contact each pair's share is that of the deflection carrying the
/// simulated force at that instant, so the tip contacts take up their load as the force has it;
/// under the frozen loaded contact the shares are those at the mean force, scaled with the
/// simulated force.
#[derive(Debug, Clone)]
pub struct ToothStressModel {
    teeth: [u32; 2],
    mesh: Arc<MeshStiffness>,
    contact: MeshContact,
    contact_ratio: f64,
    /// The line-of-action range the tables cover \[m\].
    range_start_m: f64,
    /// Table intervals per metre of path.
    points_per_m: f64,
    /// Root stress per newton of pair force, pinion and wheel \[Pa/N\].
    bending_pa_per_n: [Vec<f64>; 2],
    /// Contact stress of the pinion and of the wheel per square root of a newton of pair force
    /// \[Pa/√N\].
    contact_pa_per_sqrt_n: [f64; 2],
}

impl ToothStressModel {
    /// The model of `pair` in `material`, its pairs sharing the force as `mesh` does under
    /// `contact`; an error when a gear's rim is too thin for ISO 6336-3's rim thickness factor.
    pub fn new(
        pair: &GearPair,
        material: &GearMaterial,
        mesh: Arc<MeshStiffness>,
        contact: MeshContact,
        factors: LoadFactors,
    ) -> Result<Self, RimTooThin> {
        let rim = [
            RimThickness::of(&pair.pinion)?.factor,
            RimThickness::of(&pair.wheel)?.factor,
        ];
        let (start, end) = mesh.loaded_range_m(contact);
        let length = end - start;
        let alpha = pair.pinion.pressure_angle_rad;
        let contact_factors = ContactStressFactors::of(pair, material);
        let sections = [RootSection::of(&pair.pinion), RootSection::of(&pair.wheel)];
        let gears = [&pair.pinion, &pair.wheel];
        // The contact radii of each table point: on the involutes along the path, where the
        // corner meets the flank beyond it.
        let radii: Vec<[f64; 2]> = (0..PATH_POINTS)
            .map(|i| {
                let s = start + length * i as f64 / (PATH_POINTS - 1) as f64;
                match pair.corner_contact(s) {
                    Some(c) => [c.pinion_radius_m, c.wheel_radius_m],
                    None => [
                        pair.pinion_contact_radius_m(s)
                            .min(pair.pinion.tip_radius_m()),
                        pair.wheel_contact_radius_m(s)
                            .min(pair.wheel.tip_radius_m()),
                    ],
                }
            })
            .collect();
        let bending = |role: GearRole| {
            let gear = gears[role as usize];
            let width = pair.bending_width_m(role);
            radii
                .iter()
                .map(|r| {
                    let y = RootFactors::at(gear, &sections[role as usize], r[role as usize]);
                    gear.pressure_angle_rad.cos() / (width * gear.module_m)
                        * y.form
                        * y.stress_correction
                        * rim[role as usize]
                        * factors.face_bending
                        * factors.transverse_bending
                })
                .collect()
        };
        Ok(Self {
            teeth: [pair.pinion.teeth, pair.wheel.teeth],
            contact_ratio: pair.contact_ratio(),
            range_start_m: start,
            points_per_m: (PATH_POINTS - 1) as f64 / length,
            bending_pa_per_n: [bending(GearRole::Pinion), bending(GearRole::Wheel)],
            contact_pa_per_sqrt_n: single_pair_contact_factors(pair).map(|z| {
                // σH0 per √N of pair force along the line of action (Ft = F·cos α).
                z * contact_factors
                    .nominal_stress_pa(pair, pair.pinion.pitch_radius_m() * alpha.cos())
                    * (factors.face_contact * factors.transverse_contact).sqrt()
            }),
            mesh,
            contact,
        })
    }

    /// Mesh stiffness at mesh position `mesh_position` \[N/m\].
    pub fn stiffness_n_per_m(&self, mesh_position: f64) -> f64 {
        self.mesh
            .contact_at(mesh_position, self.contact)
            .stiffness_n_per_m
    }

    /// The mesh phases inside one period where the pairs' shares jump: where a pair enters (0)
    /// and where one leaves (frac εα) the path of unloaded contact; none for a loaded mesh, whose
    /// pairs take up and give up their load gradually.
    pub fn contact_change_phases(&self) -> Vec<f64> {
        match self.contact {
            MeshContact::Unloaded => vec![0.0, self.contact_ratio.fract()],
            MeshContact::Loaded { .. } | MeshContact::Instantaneous { .. } => Vec::new(),
        }
    }

    /// Teeth of the pinion and of the wheel.
    pub fn teeth(&self, role: GearRole) -> u32 {
        self.teeth[role as usize]
    }

    /// The pairs in contact at mesh position `mesh_position` (z1·θ1/2π, not wrapped: its integer
    /// part counts mesh cycles) under mesh force `force_n`, newest pair first. Under
    /// instantaneous contact the pairs share the force as the deflection that carries it
    /// shares it, under the frozen contacts as at the static force. A negative force (the teeth
    /// apart, or the back flanks in contact, whose stresses are not rated) stresses nothing.
    pub fn pairs_in_contact(&self, mesh_position: f64, force_n: f64, out: &mut Vec<PairStress>) {
        out.clear();
        let cycle = mesh_position.floor();
        let force = force_n.max(0.0);
        let contact = match self.contact {
            MeshContact::Instantaneous { .. } => MeshContact::Loaded { force_n: force },
            frozen => frozen,
        };
        let state = self.mesh.contact_at(mesh_position - cycle, contact);
        out.extend(state.pairs().iter().map(|p| {
            let (i, t) = table_point((p.position_m - self.range_start_m) * self.points_per_m);
            // The stresses at the most loaded slice of the face, where a lead modification or
            // a misalignment puts more than the mean load per width.
            let pair_force = p.share * force;
            let peak_force = pair_force * p.face_load_factor;
            PairStress {
                entered: cycle as i64 - p.age,
                position_m: p.position_m,
                share: p.share,
                bending_pa: [0, 1].map(|g| peak_force * lerp(&self.bending_pa_per_n[g], i, t)),
                contact_pa: self.contact_pa_per_sqrt_n.map(|c| c * peak_force.sqrt()),
            }
        }));
    }
}

fn table_point(u: f64) -> (usize, f64) {
    let i = (u.max(0.0) as usize).min(PATH_POINTS - 2);
    (i, u - i as f64)
}

fn lerp(table: &[f64], i: usize, t: f64) -> f64 {
    table[i] + t * (table[i + 1] - table[i])
}

/// The factors of ISO 6336-3 method B's nominal root stress of one gear of a pair:
/// σF0 = Ft/(b·mn)·YF·YS·Yβ·YB·YDT, YF and YS at the gear's outer point of single pair contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NominalRootStress {
    /// YF, YS at the outer point of single pair contact, and the root section they come from.
    pub root: RootFactors,
    /// The critical root section.
    pub section: RootSection,
    /// The rim and its factor YB.
    pub rim: RimThickness,
    /// Face width b that carries the root stress: the common width, plus at most a module at
    /// each end for the wider gear \[m\].
    pub face_width_m: f64,
}

impl NominalRootStress {
    /// The factors of the `role` gear of `pair`; an error when its rim is too thin.
    pub fn of(pair: &GearPair, role: GearRole) -> Result<Self, RimTooThin> {
        let (gear, radius) = match role {
            GearRole::Pinion => (
                &pair.pinion,
                pair.pinion_contact_radius_m(pair.pinion_outer_single_contact_m()),
            ),
            GearRole::Wheel => (
                &pair.wheel,
                pair.wheel_contact_radius_m(pair.wheel_outer_single_contact_m()),
            ),
        };
        let section = RootSection::of(gear);
        Ok(Self {
            root: RootFactors::at(gear, &section, radius),
            section,
            rim: RimThickness::of(gear)?,
            face_width_m: pair.bending_width_m(role),
        })
    }

    /// σF0 under the tangential force `tangential_force_n` at the reference circle, for a gear of
    /// module `module_m` \[Pa\].
    pub fn stress_pa(&self, tangential_force_n: f64, module_m: f64) -> f64 {
        tangential_force_n / (self.face_width_m * module_m)
            * self.root.form
            * self.root.stress_correction
            * SPUR_HELIX_FACTOR
            * self.rim.factor
            * DEEP_TOOTH_FACTOR
    }
}

/// ISO 6336-3 method B nominal root stress σF0 = Ft/(b·mn)·YF·YS·Yβ·YB·YDT of the `role` gear
/// under pinion torque `pinion_torque_nm`, Ft = 2·T1/d1, with YF and YS at that gear's outer
/// point of single pair contact \[Pa\]; an error when its rim is too thin.
pub fn nominal_root_stress_pa(
    pair: &GearPair,
    role: GearRole,
    pinion_torque_nm: f64,
) -> Result<f64, RimTooThin> {
    let module_m = match role {
        GearRole::Pinion => pair.pinion.module_m,
        GearRole::Wheel => pair.wheel.module_m,
    };
    let tangential_force = pinion_torque_nm / pair.pinion.pitch_radius_m();
    Ok(NominalRootStress::of(pair, role)?.stress_pa(tangential_force, module_m))
}

/// Steps of [`ToothSample::index`] per input sample: sample i is at `i·8`; the instants either
/// side of the contact changes between two samples (at most four, as the sample rate exceeds
/// twice the mesh frequency) take the indices between, in time order.
pub const INDEX_STEPS_PER_SAMPLE: u64 = 8;

/// How far either side of a contact change its two evaluations are, in mesh cycles: far below the
/// resolution of the tables, far above the rounding of the mesh position.
const CONTACT_CHANGE_OFFSET: f64 = 1e-9;

/// One stress sample of one tooth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothSample {
    /// The history, a gear's root or flank, by its place in
    /// [`crate::fatigue::histories::StressHistories::histories`].
    pub history: u32,
    /// Tooth number, 0 to z − 1.
    pub tooth: u32,
    /// Position in time from the start of the analysed window, in [`INDEX_STEPS_PER_SAMPLE`]ths
    /// of a sample period.
    pub index: u64,
    /// Stress \[Pa\].
    pub stress_pa: f64,
}

/// One input sample: mesh position z1·θ1/2π, mesh force, and the deflection F/k.
#[derive(Debug, Clone, Copy, PartialEq)]
struct MeshSampleAt {
    position: f64,
    force_n: f64,
    deflection_m: f64,
}

/// The `tooth_stress` stage of one loaded mesh: from the pinion angle and the mesh force of each
/// block, the stress of every tooth of its two gears, sent to their histories as its
/// [`MeshFeed`] says.
///
/// A tooth's stress is its pair's force k_pair·δ times a factor of its place on the path. It jumps
/// where the pair enters or leaves contact, at the tips, where the root stresses are largest; the
/// first sample after a jump finds the pair up to a sample period further on, and which teeth
/// the samples catch near a jump depends on how the sample rate divides the tooth passing. So
/// between two samples the stage also evaluates the stresses either side of every contact change
/// (a pair enters, a pair leaves), the mesh position interpolated linearly and the deflection
/// δ = F/k by a Catmull-Rom cubic through the four samples around (δ is continuous where the force
/// jumps with the stiffness). This needs the next sample, so the stage runs one sample behind, and
/// [`ToothStressStage::finish`] completes the last interval.
///
/// Between the changes the samples must resolve δ itself, which rings at the mesh mode (about
/// 3 kHz in the paper's driveline): the pipeline feeds this stage a grid finer than the output
/// samples (`fatigue.oversampling`).
///
/// A tooth's history is zero outside contact, so the stage emits only what differs from a silent
/// tooth: every tooth at the first sample, each tooth in contact, and the zero that follows its
/// contact. Fed to a [`crate::fatigue::rainflow::RainflowCounter`] at their indices, these give the cycles
/// of the full history (a run of zeros is a plateau).
#[derive(Debug, Clone)]
pub struct ToothStressStage {
    model: ToothStressModel,
    feed: MeshFeed,
    /// Column of the pinion angle, the mesh force and the mesh stiffness.
    columns: [usize; 3],
    /// z1/2π: mesh cycles per radian of pinion rotation.
    cycles_per_rad: f64,
    /// Mesh phases of the contact changes where the shares jump (none for a loaded mesh).
    change_phases: Vec<f64>,
    /// Samples taken in so far.
    received: u64,
    /// The last samples, oldest first: the one before the interval in progress, its two ends and
    /// the newest. The first sample stands in twice, as the one before the first interval.
    window: Vec<MeshSampleAt>,
    previous: Vec<PairStress>,
    current: Vec<PairStress>,
    /// The contact changes within the interval in progress, kept so that no interval (one per
    /// fine sample) allocates.
    instants: Vec<(f64, f64)>,
    /// Largest stress of any tooth so far, per role and failure mode \[Pa\].
    peak_pa: [[f64; 2]; 2],
}

impl ToothStressStage {
    /// A stage reading the pinion's angle and the mesh's force and stiffness of `layout`,
    /// sending its teeth's stresses as `feed` says.
    pub fn new(
        layout: &SignalLayout,
        mesh: &str,
        pinion: &str,
        model: ToothStressModel,
        feed: MeshFeed,
    ) -> Result<Self, MissingSignal> {
        let of_mesh = |quantity| layout.index(&Signal::mesh(mesh, quantity));
        Ok(Self {
            feed,
            cycles_per_rad: f64::from(model.teeth(GearRole::Pinion)) / TAU,
            change_phases: model.contact_change_phases(),
            columns: [
                layout.index(&Signal::body(pinion, Quantity::Angle))?,
                of_mesh(Quantity::MeshForce)?,
                of_mesh(Quantity::MeshStiffness)?,
            ],
            model,
            received: 0,
            window: Vec::with_capacity(4),
            previous: Vec::new(),
            current: Vec::new(),
            instants: Vec::new(),
            peak_pa: [[0.0; 2]; 2],
        })
    }

    /// The tooth model.
    pub fn model(&self) -> &ToothStressModel {
        &self.model
    }

    /// Largest stress of any tooth of `role` so far \[Pa\].
    pub fn peak_pa(&self, role: GearRole, failure: FailureMode) -> f64 {
        self.peak_pa[role as usize][failure as usize]
    }

    /// Take in the samples `samples` of one block (a block's part in the analysed window, read
    /// in place); each tooth sample goes to `out`, in time order, up to the sample before the
    /// last.
    pub fn push(
        &mut self,
        block: &SignalBlock,
        samples: std::ops::Range<usize>,
        out: &mut impl FnMut(ToothSample),
    ) {
        let [angle, force, stiffness] = self.columns.map(|c| &block.columns[c][samples.clone()]);
        for ((&theta, &f), &k) in angle.iter().zip(force).zip(stiffness) {
            let sample = MeshSampleAt {
                position: theta * self.cycles_per_rad + self.feed.phase_offset,
                force_n: f,
                // The stiffness is zero while the teeth are apart, and so is the force.
                deflection_m: if k > 0.0 { f / k } else { 0.0 },
            };
            if self.received == 0 {
                self.evaluate(sample.position, sample.force_n, 0, out);
                self.window.push(sample);
            }
            self.received += 1;
            self.window.push(sample);
            // With the newest sample, the interval before the one it ends can be completed.
            if let [a, b, c, d] = self.window[..] {
                self.interval([a, b, c, d], self.received - 3, out);
                self.window.remove(0);
            }
        }
    }

    /// Complete the last interval; everything has then been emitted.
    pub fn finish(&mut self, out: &mut impl FnMut(ToothSample)) {
        // After two samples or more the window holds the last interval and the one before.
        if let [a, b, c] = self.window[..] {
            self.interval([a, b, c, c], self.received - 2, out);
        }
        self.window.clear();
    }

    /// The instants between `w[1]` (sample `start`) and `w[2]`, and `w[2]` itself.
    fn interval(&mut self, w: [MeshSampleAt; 4], start: u64, out: &mut impl FnMut(ToothSample)) {
        let [a, b, c, d] = w.map(|s| s.deflection_m);
        // Catmull-Rom through a, b, c, d, at t between b and c.
        let deflection = |t: f64| {
            0.5 * (2.0 * b
                + t * (c - a)
                + t * t * (2.0 * a - 5.0 * b + 4.0 * c - d)
                + t * t * t * (3.0 * b - a - 3.0 * c + d))
        };
        let (p0, p1) = (w[1].position, w[2].position);
        // (t, mesh position) of every evaluation, t the fraction of the sample period.
        let mut instants = std::mem::take(&mut self.instants);
        instants.clear();
        if p1 > p0 {
            for &phase in &self.change_phases {
                let change = (p0 - phase).floor() + 1.0 + phase;
                if change < p1 {
                    let t = (change - p0) / (p1 - p0);
                    instants.push((t, change - CONTACT_CHANGE_OFFSET));
                    instants.push((t, change + CONTACT_CHANGE_OFFSET));
                }
            }
        }
        instants.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
        for (k, &(t, position)) in instants.iter().enumerate() {
            let force = deflection(t) * self.model.stiffness_n_per_m(position);
            self.evaluate(
                position,
                force,
                start * INDEX_STEPS_PER_SAMPLE + 1 + k as u64,
                out,
            );
        }
        self.instants = instants;
        self.evaluate(p1, w[2].force_n, (start + 1) * INDEX_STEPS_PER_SAMPLE, out);
    }

    /// The stresses at mesh position `position` under mesh force `force_n`, emitted at `index`.
    fn evaluate(
        &mut self,
        position: f64,
        force_n: f64,
        index: u64,
        out: &mut impl FnMut(ToothSample),
    ) {
        let mut current = std::mem::take(&mut self.current);
        self.model.pairs_in_contact(position, force_n, &mut current);
        let teeth = GearRole::ALL.map(|r| self.model.teeth(r));
        let peak_pa = &mut self.peak_pa;
        let feed = &self.feed;
        let mut emit = |role: GearRole, entered: i64, pair: Option<&PairStress>| {
            let side = feed.side(role);
            let tooth =
                (entered + side.tooth_offset).rem_euclid(i64::from(teeth[role as usize])) as u32;
            for failure in FailureMode::ALL {
                let stress_pa = pair.map_or(0.0, |p| match failure {
                    FailureMode::Bending => p.bending_pa[role as usize],
                    FailureMode::Contact => p.contact_pa[role as usize],
                });
                let peak = &mut peak_pa[role as usize][failure as usize];
                *peak = peak.max(stress_pa);
                let (history, stress_pa) = match failure {
                    FailureMode::Bending => (side.bending, side.bending_sign * stress_pa),
                    FailureMode::Contact => (side.contact, stress_pa),
                };
                out(ToothSample {
                    history,
                    tooth,
                    index,
                    stress_pa,
                });
            }
        };
        if index == 0 {
            // Every tooth starts at its first sample: zero unless it is in contact.
            let newest = current.first().map_or(0, |p| p.entered);
            for role in GearRole::ALL {
                let z = i64::from(teeth[role as usize]);
                for entered in (newest - z + 1)..=newest {
                    if !current.iter().any(|p| p.entered == entered) {
                        emit(role, entered, None);
                    }
                }
            }
        }
        for p in &self.previous {
            if !current.iter().any(|c| c.entered == p.entered) {
                for role in GearRole::ALL {
                    emit(role, p.entered, None);
                }
            }
        }
        for p in &current {
            for role in GearRole::ALL {
                emit(role, p.entered, Some(p));
            }
        }
        self.current = std::mem::replace(&mut self.previous, current);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::gear::{pair_22_41, GearGeometry};
    use crate::fatigue::rainflow::count_cycles;
    use crate::fatigue::tooth_rainflow::{CycleRecording, ToothRainflow};
    use crate::fatigue::vocabulary::{RainflowMethod, ResiduePolicy};
    use approx::assert_relative_eq;
    use std::sync::Arc;

    #[test]
    fn iso6336_3_method_b_root_stress_of_the_22_41_pair_matches_a_hand_calculation() {
        // Worked by hand from ISO 6336-3:2006 Eqs. 6.1–6.11 (m = 6 mm, x = 0, hfP = 1.25·m,
        // ρfP = 0.38·m, α = 20°), T1 = 783.4 N·m, Ft = 11 869.7 N, b·mn = 168 mm²:
        //   pinion z = 22: E = 0.3861 mm, G = −0.87, H = −0.9102, ϑ = 47.251°, sFn = 11.861 mm,
        //     ρF = 3.4067 mm, den = 133.789 mm, αen = 22.008°, γe = 3.7945°, αFen = 18.214°,
        //     hFe = 5.9032 mm, YF = 1.5270, YS = 1.8491, σF0 = 199.49 MPa;
        //   wheel z = 41: ϑ = 52.608°, sFn = 12.811 mm, ρF = 3.1672 mm, den = 248.638 mm,
        //     hFe = 6.1863 mm, YF = 1.3601, YS = 1.9901, σF0 = 191.24 MPa.
        let pair = pair_22_41();
        let section = RootSection::of(&pair.pinion);
        assert_relative_eq!(
            section.tangent_angle_rad.to_degrees(),
            47.251,
            max_relative = 1e-4
        );
        assert_relative_eq!(section.chord_m, 11.861e-3, max_relative = 1e-4);
        assert_relative_eq!(section.fillet_radius_m, 3.4067e-3, max_relative = 1e-4);
        let radius = pair.pinion_contact_radius_m(pair.pinion_outer_single_contact_m());
        assert_relative_eq!(2.0 * radius, 133.789e-3, max_relative = 1e-5);
        let y = RootFactors::at(&pair.pinion, &section, radius);
        assert_relative_eq!(y.load_angle_rad.to_degrees(), 18.214, max_relative = 1e-4);
        assert_relative_eq!(y.moment_arm_m, 5.9032e-3, max_relative = 1e-4);
        assert_relative_eq!(y.form, 1.5270, max_relative = 1e-4);
        assert_relative_eq!(y.stress_correction, 1.8491, max_relative = 1e-4);
        // Both rims are thicker than 1.2 tooth heights (33.5 and 80.5 mm under 13.5 mm teeth):
        // YB = 1. 1e-4: the hand calculation's five figures.
        for (role, hand) in [(GearRole::Pinion, 199.493e6), (GearRole::Wheel, 191.238e6)] {
            assert_relative_eq!(
                nominal_root_stress_pa(&pair, role, 783.4).unwrap(),
                hand,
                max_relative = 1e-4
            );
        }
        for gear in [&pair.pinion, &pair.wheel] {
            assert_eq!(RimThickness::of(gear).unwrap().factor, 1.0);
        }
    }

    #[test]
    fn the_wider_gear_roots_carry_the_common_width_and_at_most_a_module_more_at_each_end() {
        // ISO 6336-3's b of a pair of unequal widths: the common width for the narrower gear and
        // for the contact, at most b_narrow + 2·mn for the wider one. The 22/41 pair (mn = 6 mm)
        // with a 36 mm pinion against the 28 mm wheel: 36 mm (within 28 + 12); with a 45 mm
        // pinion, 40 mm.
        let equal = pair_22_41();
        for (pinion_width, counted) in [(36e-3, 36e-3), (45e-3, 40e-3)] {
            let mut pair = equal.clone();
            pair.pinion.face_width_m = pinion_width;
            assert_eq!(pair.bending_width_m(GearRole::Pinion), counted);
            assert_eq!(pair.bending_width_m(GearRole::Wheel), 28e-3);
            assert_eq!(pair.contact_width_m(), 28e-3);
            // σF0 of the pinion falls by 28/36 (the 29 % high root stress of the narrower
            // width, before) or 28/40; the wheel's and the contact stress stay. 1e-12: the
            // same factors, one width changed.
            let root = |p: &GearPair, role| nominal_root_stress_pa(p, role, 783.4).unwrap();
            let ratio = root(&pair, GearRole::Pinion) / root(&equal, GearRole::Pinion);
            assert_relative_eq!(ratio, 28e-3 / counted, max_relative = 1e-12);
            assert_eq!(root(&pair, GearRole::Wheel), root(&equal, GearRole::Wheel));
            let contact = |p: &GearPair| {
                ContactStressFactors::of(p, &GearMaterial::default()).nominal_stress_pa(p, 783.4)
            };
            assert_eq!(contact(&pair), contact(&equal));
            // The simulated stresses per newton of pair force follow the same widths.
            let model = |p: &GearPair| {
                let mesh = Arc::new(MeshStiffness::new(p, &GearMaterial::default()));
                ToothStressModel::new(
                    p,
                    &GearMaterial::default(),
                    mesh,
                    MeshContact::Unloaded,
                    LoadFactors::default(),
                )
                .unwrap()
            };
            let (wide, narrow) = (model(&pair), model(&equal));
            for (w, n) in wide.bending_pa_per_n[0]
                .iter()
                .zip(&narrow.bending_pa_per_n[0])
            {
                assert_relative_eq!(w / n, 28e-3 / counted, max_relative = 1e-12);
            }
            assert_eq!(wide.bending_pa_per_n[1], narrow.bending_pa_per_n[1]);
            assert_eq!(wide.contact_pa_per_sqrt_n, narrow.contact_pa_per_sqrt_n);
        }
    }

    #[test]
    fn iso6336_factors_of_the_shifted_22_40_pair_match_a_hand_calculation() {
        // Worked apart from this code from ISO 6336-2 and -3 method B (x = +0.525/−0.275,
        // αw = 21.190471°, εα = 1.529653):
        //   ZH = √(2·cos αw/(cos²α·sin αw)) = 2.417078 (2.494573 unshifted), Zε = 0.907441;
        //   M1 = 0.993893, M2 = 0.957211: ZB = ZD = 1 (the pitch point lies in the two-pair zone);
        //   pinion: G = −0.345, ϑ = 50.010977°, sFn = 13.368498 mm, ρF = 2.507354 mm,
        //     den = 140.559469 mm, αFen = 24.599370°, hFe = 5.961482 mm, YF = 1.161942,
        //     YS = 2.312626;
        //   wheel: G = −1.145, ϑ = 51.552802°, sFn = 12.169525 mm, ρF = 3.705030 mm,
        //     den = 241.391368 mm, αFen = 19.048697°, hFe = 7.261703 mm, YF = 1.775623,
        //     YS = 1.718158.
        // Unshifted (the same teeth at x = 0): YF·YS 2.827900 / 2.711933; the shift moves 5 %
        // off the pinion's root and 12 % onto the wheel's.
        let pair = crate::dynamics::gear::pair_22_40_shifted();
        let factors = ContactStressFactors::of(&pair, &GearMaterial::default());
        // 1e-8: the hand calculation carries ten figures.
        assert_relative_eq!(factors.zone, 2.417078394, max_relative = 1e-8);
        assert_relative_eq!(factors.contact_ratio, 0.9074408613, max_relative = 1e-8);
        assert_eq!(single_pair_contact_factors(&pair), [1.0, 1.0]);
        let hand = [
            (
                &pair.pinion,
                pair.pinion_contact_radius_m(pair.pinion_outer_single_contact_m()),
                [50.01097664, 13.36849822, 2.507353887, 140.5594693],
                [24.59936997, 5.961482005, 1.161942234, 2.312625904],
            ),
            (
                &pair.wheel,
                pair.wheel_contact_radius_m(pair.wheel_outer_single_contact_m()),
                [51.55280244, 12.16952546, 3.705029799, 241.3913678],
                [19.04869749, 7.261703442, 1.775622736, 1.718158294],
            ),
        ];
        // 1e-8 on the section, the load point and the factors: one formula each way, ten
        // figures by hand (ϑ iterated to 1e-15 here, to convergence there).
        for (gear, radius, [theta, chord, fillet, den], [angle, arm, form, correction]) in hand {
            let section = RootSection::of(gear);
            assert_relative_eq!(
                section.tangent_angle_rad.to_degrees(),
                theta,
                max_relative = 1e-8
            );
            assert_relative_eq!(section.chord_m, 1e-3 * chord, max_relative = 1e-8);
            assert_relative_eq!(section.fillet_radius_m, 1e-3 * fillet, max_relative = 1e-8);
            assert_relative_eq!(2.0 * radius, 1e-3 * den, max_relative = 1e-8);
            let y = RootFactors::at(gear, &section, radius);
            assert_relative_eq!(y.load_angle_rad.to_degrees(), angle, max_relative = 1e-8);
            assert_relative_eq!(y.moment_arm_m, 1e-3 * arm, max_relative = 1e-8);
            assert_relative_eq!(y.form, form, max_relative = 1e-8);
            assert_relative_eq!(y.stress_correction, correction, max_relative = 1e-8);
        }
        // The same teeth unshifted.
        let mut unshifted = pair.clone();
        unshifted.pinion.profile_shift_coefficient = 0.0;
        unshifted.wheel.profile_shift_coefficient = 0.0;
        let zone = ContactStressFactors::of(&unshifted, &GearMaterial::default()).zone;
        assert_relative_eq!(zone, 2.494573171, max_relative = 1e-8);
        for (role, hand) in [
            (GearRole::Pinion, 2.827900353),
            (GearRole::Wheel, 2.711932546),
        ] {
            let y = NominalRootStress::of(&unshifted, role).unwrap().root;
            assert_relative_eq!(y.form * y.stress_correction, hand, max_relative = 1e-8);
        }
    }

    #[test]
    fn iso6336_the_18_66_pair_at_540_group6_torque_matches_a_hand_calculation() {
        // The assumed 540 pair (z 18/66, m = 4.5 mm, b = 28 mm, bores 50 and 70 mm) at Table 5
        // group 6: T1 = 2704 N·m / (66/18) = 737.455 N·m, Ft = T1/r1 = 737.455/0.0405 = 18 208.8 N,
        // b·mn = 126 mm².
        //   ISO 6336-3 rim thickness factor, external gear: pinion rf = 40.5 − 5.625 = 34.875 mm,
        //     sR = 34.875 − 25 = 9.875 mm, ht = 2.25·4.5 = 10.125 mm, sR/ht = 0.975309,
        //     YB = 1.6·ln(2.242/0.975309) = 1.33179; wheel sR = 142.875 − 35 = 107.875 mm: YB = 1.
        //   Method B, pinion: ϑ = 44.892°, sFn = 8.57831 mm, ρF = 2.60249 mm, den = 81.9509 mm,
        //     αFen = 17.0084°, hFe = 4.31622 mm, YF = 1.61159, YS = 1.80106,
        //     σF0 = 18 208.8/126·1.61159·1.80106·1·1.33179·1 = 558.635 MPa;
        //   wheel: ϑ = 55.210°, sFn = 9.95280 mm, ρF = 2.22404 mm, den = 299.194 mm,
        //     hFe = 4.72800 mm, YF = 1.28936, YS = 2.09074, σF0 = 389.569 MPa.
        //   ISO 6336-2: εα = 1.66446, Zε = √((4 − 1.66446)/3) = 0.882334, u = 3.66667,
        //     σH0 = 2.49457·190.180·0.882334·√(18 208.8/(81·28)·4.66667/3.66667) = 1338.07 MPa.
        let a = 20f64.to_radians();
        let pair = GearPair {
            pinion: GearGeometry::standard(18, 4.5e-3, 28e-3, a, 25e-3),
            wheel: GearGeometry::standard(66, 4.5e-3, 28e-3, a, 35e-3),
        };
        let t1 = 2704.0 / (66.0 / 18.0);
        let rim = RimThickness::of(&pair.pinion).unwrap();
        assert_relative_eq!(rim.rim_m, 9.875e-3, max_relative = 1e-9);
        assert_relative_eq!(rim.ratio(), 0.975309, max_relative = 1e-5);
        assert_relative_eq!(rim.factor, 1.33179, max_relative = 1e-4);
        assert_eq!(RimThickness::of(&pair.wheel).unwrap().factor, 1.0);
        let pinion = NominalRootStress::of(&pair, GearRole::Pinion).unwrap();
        assert_relative_eq!(pinion.section.chord_m, 8.57831e-3, max_relative = 1e-4);
        assert_relative_eq!(
            pinion.section.fillet_radius_m,
            2.60249e-3,
            max_relative = 1e-4
        );
        assert_relative_eq!(pinion.root.moment_arm_m, 4.31622e-3, max_relative = 1e-4);
        assert_relative_eq!(pinion.root.form, 1.61159, max_relative = 1e-4);
        assert_relative_eq!(pinion.root.stress_correction, 1.80106, max_relative = 1e-4);
        let wheel = NominalRootStress::of(&pair, GearRole::Wheel).unwrap();
        assert_relative_eq!(wheel.root.form, 1.28936, max_relative = 1e-4);
        assert_relative_eq!(wheel.root.stress_correction, 2.09074, max_relative = 1e-4);
        for (role, hand) in [(GearRole::Pinion, 558.635e6), (GearRole::Wheel, 389.569e6)] {
            assert_relative_eq!(
                nominal_root_stress_pa(&pair, role, t1).unwrap(),
                hand,
                max_relative = 1e-4
            );
        }
        let contact = ContactStressFactors::of(&pair, &GearMaterial::default());
        assert_relative_eq!(contact.contact_ratio, 0.882334, max_relative = 1e-4);
        assert_relative_eq!(
            contact.nominal_stress_pa(&pair, t1),
            1338.07e6,
            max_relative = 1e-4
        );
    }

    #[test]
    fn tip_load_factors_match_the_iso_chart_and_method_c_brackets_method_b() {
        // ISO 6336-3 Figs. 4 and 5 (x = 0, profile A) read YFa ≈ 2.75 and YSa ≈ 1.57 at z = 22;
        // the charts are read to about 1 %.
        let pair = pair_22_41();
        let section = RootSection::of(&pair.pinion);
        let tip = RootFactors::at(&pair.pinion, &section, pair.pinion.tip_radius_m());
        assert_relative_eq!(tip.form, 2.75, max_relative = 0.015);
        assert_relative_eq!(tip.stress_correction, 1.57, max_relative = 0.01);
        // Method C (tip load, Yε) is the simpler, conservative rating: above method B, by a few
        // per cent for a contact ratio of 1.65 (212.8 vs 199.5 MPa by hand).
        let b = nominal_root_stress_pa(&pair, GearRole::Pinion, 783.4).unwrap();
        let ft = 783.4 / pair.pinion.pitch_radius_m();
        let c = ft / (28e-3 * 6e-3)
            * tip.form
            * tip.stress_correction
            * bending_contact_ratio_factor(&pair);
        assert!(c > b && c < 1.1 * b, "method C {c:.4e} vs B {b:.4e}");
    }

    fn model_22_41() -> (GearPair, ToothStressModel) {
        let pair = pair_22_41();
        let material = GearMaterial::default();
        let mesh = MeshStiffness::new(&pair, &material);
        let model = ToothStressModel::new(
            &pair,
            &material,
            Arc::new(mesh),
            MeshContact::Unloaded,
            LoadFactors::default(),
        )
        .unwrap();
        (pair, model)
    }

    #[test]
    fn a_misaligned_face_raises_the_stresses_by_its_simulated_face_load_factor() {
        // The root stress follows the most loaded slice's load per width, the contact stress
        // its square root: in single contact the ratios to the aligned pair's are the pair's
        // face load factor and its root.
        let pair = pair_22_41();
        let material = GearMaterial::default();
        let force_n = 12_632.0;
        let model = |misalignment_m: f64| {
            let mesh = MeshStiffness::with_misalignment(&pair, &material, misalignment_m);
            ToothStressModel::new(
                &pair,
                &material,
                Arc::new(mesh),
                MeshContact::Instantaneous { force_n },
                LoadFactors::default(),
            )
            .unwrap()
        };
        let (aligned, misaligned) = (model(0.0), model(10e-6));
        let factor = misaligned
            .mesh
            .contact_at(0.8, MeshContact::Loaded { force_n })
            .pairs()[0]
            .face_load_factor;
        assert!(factor > 1.05, "{factor}");
        let (mut a, mut m) = (Vec::new(), Vec::new());
        aligned.pairs_in_contact(0.8, force_n, &mut a);
        misaligned.pairs_in_contact(0.8, force_n, &mut m);
        assert_eq!((a.len(), m.len()), (1, 1));
        for g in 0..2 {
            assert!((m[0].bending_pa[g] / a[0].bending_pa[g] / factor - 1.0).abs() < 1e-12);
            assert!((m[0].contact_pa[g] / a[0].contact_pa[g] / factor.sqrt() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn under_a_steady_torque_the_peak_stresses_are_the_iso_nominal_stresses() {
        // A steady mesh force T1/rb1 swept over one mesh cycle in fine steps: the largest root
        // stress is at the outer point of single contact, where it is σF0 (method B), and the
        // largest contact stress is ZB·σH0 on the pinion, ZD·σH0 on the wheel, in single contact.
        let (pair, model) = model_22_41();
        let torque = 783.4;
        let force = torque / pair.pinion.base_radius_m();
        let mut pairs = Vec::new();
        let mut peak = [0.0f64; 2];
        let mut contact_peak = [0.0f64; 2];
        let steps = 20_000;
        for i in 0..steps {
            model.pairs_in_contact(i as f64 / steps as f64, force, &mut pairs);
            let total: f64 = pairs.iter().map(|p| p.share).sum();
            assert_relative_eq!(total, 1.0, max_relative = 1e-12);
            for p in &pairs {
                for g in 0..2 {
                    peak[g] = peak[g].max(p.bending_pa[g]);
                    contact_peak[g] = contact_peak[g].max(p.contact_pa[g]);
                }
            }
        }
        // 1e-3: the sweep's step of 1/20 000 of a base pitch along a rising YF, and the
        // interpolation of the tables.
        for role in GearRole::ALL {
            assert_relative_eq!(
                peak[role as usize],
                nominal_root_stress_pa(&pair, role, torque).unwrap(),
                max_relative = 1e-3
            );
        }
        let contact = ContactStressFactors::of(&pair, &GearMaterial::default());
        // By hand: M1 = tan 20°/sqrt((0.58969 − 2π/22)·(0.49561 − 0.64951·2π/41)) = 1.0488;
        // M2 = tan 20°/sqrt((0.49561 − 2π/41)·(0.58969 − 0.64951·2π/22)) = 0.9784, so ZD = 1.
        let z = single_pair_contact_factors(&pair);
        assert_relative_eq!(z[0], 1.0488, max_relative = 2e-4);
        assert_eq!(z[1], 1.0);
        for g in 0..2 {
            // Exact in single contact (share 1); 1e-12 for rounding.
            assert_relative_eq!(
                contact_peak[g],
                z[g] * contact.nominal_stress_pa(&pair, torque),
                max_relative = 1e-12
            );
        }
    }

    /// Blocks of a steady rotation: `samples` samples, the pinion turning `per_sample_rad` per
    /// sample under a mesh force `force_n` with a ripple, and the stiffness of `model` there.
    fn rotation(
        model: &ToothStressModel,
        samples: usize,
        per_sample_rad: f64,
        force_n: f64,
    ) -> SignalBlock {
        let layout = Arc::new(SignalLayout::new(vec![
            Signal::body("gear2", Quantity::Angle),
            Signal::mesh("2-4", Quantity::MeshForce),
            Signal::mesh("2-4", Quantity::MeshStiffness),
        ]));
        let angle: Vec<f64> = (0..samples)
            .map(|i| 0.3 + i as f64 * per_sample_rad)
            .collect();
        let force = (0..samples)
            .map(|i| force_n * (1.0 + 0.1 * (i as f64 * 0.7).sin()))
            .collect();
        let stiffness = angle
            .iter()
            .map(|a| model.stiffness_n_per_m(a * 22.0 / TAU))
            .collect();
        SignalBlock {
            layout,
            time_s: (0..samples).map(|i| i as f64).collect(),
            columns: vec![angle, force, stiffness],
        }
    }

    #[test]
    fn every_tooth_reaches_the_continuous_peak_whatever_the_sampling_phase() {
        // 10.5 samples a mesh period: even teeth enter contact on a sample, odd teeth half-way
        // between two. The deflection oscillates at the mesh frequency by ±15 %. Every tooth's
        // continuous history is the same; its largest root stress, found on a fine sweep of one
        // mesh position, must come out for every tooth whatever the samples it met.
        let (_, model) = model_22_41();
        let deflection = |position: f64| 20e-6 * (1.0 + 0.15 * (TAU * position).cos());
        let per_sample = TAU / 22.0 / 10.5;
        let mut block = rotation(&model, 3 * 22 * 21 / 2, per_sample, 0.0);
        let positions: Vec<f64> = block.columns[0].iter().map(|a| a * 22.0 / TAU).collect();
        block.columns[1] = positions
            .iter()
            .zip(&block.columns[2])
            .map(|(&p, k)| k * deflection(p))
            .collect();
        let mut pairs = Vec::new();
        let mut continuous = 0.0f64;
        for i in 0..100_000 {
            // Positions a pinion tooth passes through from entering to leaving contact.
            let p = 5.0 + 2.0 * i as f64 / 100_000.0;
            model.pairs_in_contact(p, deflection(p) * model.stiffness_n_per_m(p), &mut pairs);
            for pair in &pairs {
                continuous = continuous.max(pair.bending_pa[0]);
            }
        }
        let mut stage =
            ToothStressStage::new(&block.layout, "2-4", "gear2", model, MeshFeed::ALONE).unwrap();
        let mut peak = [0.0f64; 22];
        let mut record = |s: ToothSample| {
            if s.history == 0 {
                peak[s.tooth as usize] = peak[s.tooth as usize].max(s.stress_pa);
            }
        };
        stage.push(&block, 0..block.len(), &mut record);
        stage.finish(&mut record);
        for (tooth, p) in peak.iter().enumerate() {
            // 0.5 %: the peak falls between the four evaluations a sample period (1 − cos(π/42)
            // = 0.3 %) and the cubic's error on the oscillation.
            assert!(
                (p / continuous - 1.0).abs() < 0.005,
                "tooth {tooth}: {p:.5e} vs {continuous:.5e}"
            );
        }
    }

    #[test]
    fn each_tooth_pulses_once_a_revolution_and_the_sparse_samples_count_as_the_dense_history() {
        let (_, model) = model_22_41();
        // 9 samples per mesh period, 3 revolutions of the pinion.
        let per_sample = TAU / 22.0 / 9.0;
        let samples = 3 * 22 * 9;
        let block = rotation(&model, samples, per_sample, 10_000.0);
        let mut stage = ToothStressStage::new(
            &block.layout,
            "2-4",
            "gear2",
            model.clone(),
            MeshFeed::ALONE,
        )
        .unwrap();
        let mut emitted = Vec::new();
        stage.push(&block, 0..block.len(), &mut |s| emitted.push(s));
        stage.finish(&mut |s| emitted.push(s));
        // The dense history of pinion tooth 5 on the index grid, rebuilt from its samples: an
        // index not emitted repeats the value before it (zero outside contact).
        let steps = INDEX_STEPS_PER_SAMPLE as usize;
        let mut dense = vec![f64::NAN; samples * steps];
        let mut seen = 0;
        for s in emitted.iter().filter(|s| (s.history, s.tooth) == (0, 5)) {
            dense[s.index as usize] = s.stress_pa;
            seen += 1;
        }
        for i in 1..dense.len() {
            if dense[i].is_nan() {
                dense[i] = dense[i - 1];
            }
        }
        assert!(
            seen < dense.len() / 20,
            "sparse: {seen} of {} instants",
            dense.len()
        );
        // Three revolutions: three pulses of the tooth.
        let pulses = dense
            .windows(2)
            .filter(|w| w[0] == 0.0 && w[1] > 0.0)
            .count();
        assert_eq!(pulses, 3);
        let mut sparse = ToothRainflow::new(
            &[22, 22, 41, 41],
            RainflowMethod::FourPoint,
            &[0.0; 4],
            CycleRecording::All,
        );
        emitted.iter().for_each(|&s| sparse.push(s));
        let sparse = sparse.finish(ResiduePolicy::Half);
        let dense = count_cycles(&dense, RainflowMethod::FourPoint, 0.0, ResiduePolicy::Half);
        assert_eq!(sparse.all(0, 5), Some(dense.cycles.as_slice()));
        // Split into parts anywhere, the stage emits the same samples.
        let mut pieces =
            ToothStressStage::new(&block.layout, "2-4", "gear2", model, MeshFeed::ALONE).unwrap();
        let mut again = Vec::new();
        for part in [0..101, 101..block.len()] {
            pieces.push(&block, part, &mut |s| again.push(s));
        }
        pieces.finish(&mut |s| again.push(s));
        assert_eq!(again, emitted);
    }

    #[test]
    fn the_22_41_pair_at_group6_torque_matches_a_hand_calculation() {
        // By hand, T1 = 783.4 N·m (Table 5 group 6 through 41/22): d1 = 132 mm,
        // Ft = 2·783.4/0.132 = 11 869.7 N, Ft/(d1·b) = 3.2115e6 Pa, (u + 1)/u = 1.53659;
        // ZH = sqrt(2/(sin 20°·cos 20°)) = 2.4946; ZE = sqrt(206.8e9/(π·2·0.91)) = 190 180 √Pa;
        // Zε = sqrt((4 − 1.650)/3) = 0.8851; σH0 = 2.4946·190 180·0.8851·2221.4 = 932.7 MPa.
        let pair = pair_22_41();
        let f = ContactStressFactors::of(&pair, &GearMaterial::default());
        assert_relative_eq!(f.zone, 2.4946, max_relative = 1e-4);
        assert_relative_eq!(f.elasticity_sqrt_pa, 190_180.0, max_relative = 1e-4);
        assert_relative_eq!(f.contact_ratio, 0.8851, max_relative = 1e-3);
        // 1e-4: the hand calculation carries five figures (932.850 MPa).
        assert_relative_eq!(
            f.nominal_stress_pa(&pair, 783.4),
            932.850e6,
            max_relative = 1e-4
        );
        // Yε = 0.25 + 0.75/1.650 = 0.7045.
        assert_relative_eq!(
            bending_contact_ratio_factor(&pair),
            0.7045,
            max_relative = 1e-3
        );
    }

    #[test]
    fn contact_stress_grows_with_the_square_root_of_torque() {
        let pair = pair_22_41();
        let f = ContactStressFactors::of(&pair, &GearMaterial::default());
        let ratio = f.nominal_stress_pa(&pair, 4.0 * 500.0) / f.nominal_stress_pa(&pair, 500.0);
        assert_relative_eq!(ratio, 2.0, max_relative = 1e-12);
    }
}
