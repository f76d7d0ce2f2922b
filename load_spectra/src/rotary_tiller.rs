//! The load of a PTO-driven rotary tiller: the mean torque of the drive mode, the blade impacts
//! at the blade passing frequency, and the random soil component.

use crate::soil::{SoilProcess, SoilSpectrum};
use ptolife_stages::dynamics::mesh_stiffness::fractional_part;
use ptolife_stages::parameter::{non_negative, positive, InvalidParameter};

ptolife_stages::vocabulary! {
    /// The fields of a [`RotaryTiller`], as its validation names them.
    pub enum TillerField ("rotary tiller field") {
        /// [`RotaryTiller::gearbox_ratio`].
        GearboxRatio = "gearbox_ratio",
        /// [`RotaryTiller::flanges`].
        Flanges = "flanges",
        /// [`RotaryTiller::blades_per_flange`].
        BladesPerFlange = "blades_per_flange",
        /// [`RotaryTiller::impact_ratio`].
        ImpactRatio = "impact_ratio",
        /// [`RotaryTiller::impact_decay`].
        ImpactDecay = "impact_decay",
        /// [`RotaryTiller::soil_std_ratio`].
        SoilStdRatio = "soil_std_ratio",
        /// [`RotaryTiller::soil_corner_hz`].
        SoilCornerHz = "soil_corner_hz",
    }
}

/// A rotary tiller's geometry and load figures. Defaults and their sources are in
/// `docs/parameters.md`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotaryTiller {
    /// PTO speed over rotor speed (default 2.45: 540 r/min at the PTO turns the rotor at
    /// 220 r/min).
    pub gearbox_ratio: f64,
    /// Blade flanges on the rotor (default 8).
    pub flanges: u32,
    /// Blades per flange (default 6). The flanges are staggered on a helix, so every blade
    /// enters the soil at its own angle: flanges × blades impacts per rotor turn.
    pub blades_per_flange: u32,
    /// Peak of the impact torque above its mean, as a fraction of the mean torque (default 0.3).
    pub impact_ratio: f64,
    /// Decay of an impact, as a fraction of the blade passing period (default 0.2): the torque
    /// jumps as a blade strikes and falls off exponentially as the blades ahead leave the soil.
    pub impact_decay: f64,
    /// Standard deviation of the soil component as a fraction of the mean torque (default 0.15).
    pub soil_std_ratio: f64,
    /// Corner frequency of the soil component's spectrum \[Hz\] (default 5).
    pub soil_corner_hz: f64,
}

impl Default for RotaryTiller {
    fn default() -> Self {
        Self {
            gearbox_ratio: 2.45,
            flanges: 8,
            blades_per_flange: 6,
            impact_ratio: 0.3,
            impact_decay: 0.2,
            soil_std_ratio: 0.15,
            soil_corner_hz: 5.0,
        }
    }
}

impl RotaryTiller {
    /// Blade impacts per PTO revolution.
    pub fn impacts_per_pto_revolution(&self) -> f64 {
        f64::from(self.flanges * self.blades_per_flange) / self.gearbox_ratio
    }

    /// Blade passing frequency at PTO speed `pto_speed_rpm` \[Hz\].
    pub fn blade_passing_hz(&self, pto_speed_rpm: f64) -> f64 {
        pto_speed_rpm / 60.0 * self.impacts_per_pto_revolution()
    }

    /// Check every figure, naming the field.
    pub fn validate(&self) -> Result<(), InvalidParameter<TillerField>> {
        positive(TillerField::GearboxRatio, self.gearbox_ratio)?;
        positive(TillerField::ImpactDecay, self.impact_decay)?;
        positive(TillerField::SoilCornerHz, self.soil_corner_hz)?;
        for (field, count) in [
            (TillerField::Flanges, self.flanges),
            (TillerField::BladesPerFlange, self.blades_per_flange),
        ] {
            if count == 0 {
                return Err(InvalidParameter::new(field, "expected at least 1, got 0"));
            }
        }
        non_negative(TillerField::ImpactRatio, self.impact_ratio)?;
        non_negative(TillerField::SoilStdRatio, self.soil_std_ratio)
    }
}

/// The tiller's torque for one drive mode: T = T_mean·(1 + a·p(φ)) + soil(t), where φ is the
/// phase of the blade passing (from the load's angle, so it follows the actual speed) and p the
/// impact pulse, exponential over the period, shifted to zero mean and scaled to peak at 1.
#[derive(Debug, Clone, PartialEq)]
pub struct RotaryTillerLoad {
    tiller: RotaryTiller,
    mean_nm: f64,
    impacts_per_rad: f64,
    /// Mean of e^(−φ/d) over a period.
    pulse_mean: f64,
    soil: Option<SoilProcess>,
    prepared_s: f64,
}

impl RotaryTillerLoad {
    /// The tiller at mean torque `mean_nm`, its soil process drawn from `seed`.
    pub fn new(tiller: RotaryTiller, mean_nm: f64, seed: u64) -> Self {
        let d = tiller.impact_decay;
        let soil_std = tiller.soil_std_ratio * mean_nm.abs();
        Self {
            impacts_per_rad: tiller.impacts_per_pto_revolution() / std::f64::consts::TAU,
            pulse_mean: d * (1.0 - (-1.0 / d).exp()),
            soil: (soil_std > 0.0).then(|| {
                SoilProcess::new(
                    SoilSpectrum {
                        std_nm: soil_std,
                        corner_hz: tiller.soil_corner_hz,
                    },
                    seed,
                )
            }),
            tiller,
            mean_nm,
            prepared_s: 0.0,
        }
    }

    /// The tiller's figures.
    pub fn tiller(&self) -> &RotaryTiller {
        &self.tiller
    }

    /// Mean torque \[N·m\].
    pub fn mean_nm(&self) -> f64 {
        self.mean_nm
    }

    /// The periodic part alone, T_mean·(1 + a·p(φ)), at PTO angle `pto_angle_rad`.
    #[inline]
    pub fn impacts_nm(&self, pto_angle_rad: f64) -> f64 {
        let phase = fractional_part(pto_angle_rad * self.impacts_per_rad);
        let pulse =
            ((-phase / self.tiller.impact_decay).exp() - self.pulse_mean) / (1.0 - self.pulse_mean);
        self.mean_nm * (1.0 + self.tiller.impact_ratio * pulse)
    }

    /// Torque at `time_s` with the PTO at `pto_angle_rad` \[N·m\].
    #[inline]
    pub fn at(&self, time_s: f64, pto_angle_rad: f64) -> f64 {
        self.impacts_nm(pto_angle_rad) + self.soil.as_ref().map_or(0.0, |s| s.at(time_s))
    }

    /// Generate the soil process up to `until_s`.
    pub fn prepare(&mut self, until_s: f64) {
        if let Some(soil) = &mut self.soil {
            soil.prepare(self.prepared_s, until_s);
        }
        self.prepared_s = until_s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_impacts_average_to_the_mean_and_peak_at_the_impact_ratio() {
        let load = RotaryTillerLoad::new(
            RotaryTiller {
                soil_std_ratio: 0.0,
                ..RotaryTiller::default()
            },
            1000.0,
            1,
        );
        let per_impact = std::f64::consts::TAU / load.tiller().impacts_per_pto_revolution();
        let n = 100_000;
        let values: Vec<f64> = (0..n)
            .map(|i| load.at(0.0, per_impact * (i as f64 + 0.5) / n as f64))
            .collect();
        let mean = values.iter().sum::<f64>() / n as f64;
        assert_relative_eq!(mean, 1000.0, max_relative = 1e-6);
        let peak = values.iter().copied().fold(f64::MIN, f64::max);
        assert_relative_eq!(peak, 1300.0, max_relative = 1e-4);
        // 48 blades at 540/2.45 r/min of the rotor: 176.3 Hz.
        assert_relative_eq!(
            load.tiller().blade_passing_hz(540.0),
            540.0 / 60.0 / 2.45 * 48.0,
            max_relative = 1e-12
        );
    }

    #[test]
    fn every_rule_names_its_field() {
        let d = RotaryTiller::default();
        assert!(d.validate().is_ok());
        let cases: [(RotaryTiller, TillerField); 7] = [
            (
                RotaryTiller {
                    gearbox_ratio: 0.0,
                    ..d
                },
                TillerField::GearboxRatio,
            ),
            (
                RotaryTiller {
                    impact_decay: f64::NAN,
                    ..d
                },
                TillerField::ImpactDecay,
            ),
            (
                RotaryTiller {
                    soil_corner_hz: -5.0,
                    ..d
                },
                TillerField::SoilCornerHz,
            ),
            (RotaryTiller { flanges: 0, ..d }, TillerField::Flanges),
            (
                RotaryTiller {
                    blades_per_flange: 0,
                    ..d
                },
                TillerField::BladesPerFlange,
            ),
            (
                RotaryTiller {
                    impact_ratio: -0.1,
                    ..d
                },
                TillerField::ImpactRatio,
            ),
            (
                RotaryTiller {
                    soil_std_ratio: f64::INFINITY,
                    ..d
                },
                TillerField::SoilStdRatio,
            ),
        ];
        for (tiller, field) in cases {
            assert_eq!(tiller.validate().unwrap_err().field, field);
        }
    }
}
