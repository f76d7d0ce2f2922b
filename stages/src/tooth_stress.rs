//! Nominal tooth stresses of a spur pair by ISO 6336: the flank contact stress σH0 of ISO 6336-2
//! (ZH, ZE, Zε) and the contact ratio factor Yε of the root stress. The root-stress form and
//! stress-correction factors YF, YS (ISO 6336-3 method B) and the per-tooth stress histories of the
//! `tooth_stress` stage are not here yet.

use crate::gear::{GearMaterial, GearPair};

/// The ISO 6336-2 factors of a spur pair without profile shift, both gears of one material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactStressFactors {
    /// Zone factor ZH = sqrt(2 / (sin α · cos α)) (spur, no shift: αw = α, βb = 0).
    pub zone: f64,
    /// Elasticity factor ZE = sqrt(1 / (π · 2(1 − ν²)/E)) \[√Pa\].
    pub elasticity_sqrt_pa: f64,
    /// Contact ratio factor Zε = sqrt((4 − εα)/3) (spur).
    pub contact_ratio: f64,
}

impl ContactStressFactors {
    /// The factors of `pair` in `material`.
    pub fn of(pair: &GearPair, material: &GearMaterial) -> Self {
        let alpha = pair.pinion.pressure_angle_rad;
        let compliance = 2.0 * (1.0 - material.poisson_ratio.powi(2)) / material.youngs_modulus_pa;
        Self {
            zone: (2.0 / (alpha.sin() * alpha.cos())).sqrt(),
            elasticity_sqrt_pa: (1.0 / (std::f64::consts::PI * compliance)).sqrt(),
            contact_ratio: ((4.0 - pair.contact_ratio()) / 3.0).sqrt(),
        }
    }

    /// Nominal contact stress σH0 = ZH·ZE·Zε·sqrt(Ft/(d1·b)·(u + 1)/u) \[Pa\] under pinion torque
    /// `pinion_torque_nm`, Ft = 2·T1/d1 at the reference circle, b the narrower face, u = z2/z1.
    pub fn nominal_stress_pa(&self, pair: &GearPair, pinion_torque_nm: f64) -> f64 {
        let d1 = 2.0 * pair.pinion.pitch_radius_m();
        let width = pair.pinion.face_width_m.min(pair.wheel.face_width_m);
        let u = f64::from(pair.wheel.teeth) / f64::from(pair.pinion.teeth);
        let tangential_force = 2.0 * pinion_torque_nm / d1;
        self.zone
            * self.elasticity_sqrt_pa
            * self.contact_ratio
            * (tangential_force / (d1 * width) * (u + 1.0) / u).sqrt()
    }
}

/// Contact ratio factor of the root stress, Yε = 0.25 + 0.75/εα (ISO 6336-3, spur).
pub fn bending_contact_ratio_factor(pair: &GearPair) -> f64 {
    0.25 + 0.75 / pair.contact_ratio()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gear::pair_22_41;
    use approx::assert_relative_eq;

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
        // 2 %: the tolerance for the hand calculation; the difference is rounding.
        assert_relative_eq!(
            f.nominal_stress_pa(&pair, 783.4),
            932.7e6,
            max_relative = 0.02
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
