//! The acquisition's anti-aliasing filter, checked against the output rate and the warm-up.

use super::PlanError;
use super::Resolver;
use crate::spec::AntiAliasingSpec;
use crate::spec::FatigueSpec;
use ptolife_stages::dynamics::output_sampler::AntiAliasing;
use ptolife_stages::dynamics::output_sampler::AntiAliasingFilter;
use ptolife_stages::dynamics::simulate::{AccelerationSampling, SimulationSettings};

/// How the simulator samples the accelerations the anti-aliasing filter takes in: their means
/// over two fine periods, as an acquisition's integrating front end does, whose response the
/// filter equalises.
pub const FILTERED_ACCELERATIONS: AccelerationSampling = AccelerationSampling::MeanOverTwoPeriods;

impl Resolver<'_> {
    /// The anti-aliasing filter, checked against the fine grid it reads and the warm-up its
    /// lead-in comes out of, and designed for that grid, fed the accelerations as the simulator
    /// samples them for it ([`FILTERED_ACCELERATIONS`]): once per plan, for every case (its taps
    /// integrate over the band, 85 million instructions, about 0.01 s).
    pub(super) fn anti_aliasing(
        &self,
        spec: &AntiAliasingSpec,
        fatigue: &FatigueSpec,
        settings: &SimulationSettings,
    ) -> Result<Option<AntiAliasingFilter>, PlanError> {
        let AntiAliasingSpec::Filter(f) = spec else {
            return Ok(None);
        };
        let path = "simulation.anti_aliasing";
        let filter = AntiAliasing {
            pass_band: f.pass_band.0,
            stop_band: f.stop_band.0,
            attenuation_db: f.attenuation_db.0,
        };
        if filter.pass_band >= filter.stop_band {
            return Err(self.error(
                format!("{path}.stop_band"),
                format!(
                    "expected more than the pass band's {}, got {}",
                    filter.pass_band, filter.stop_band
                ),
            ));
        }
        if filter.stop_band >= 1.0 {
            return Err(self.error(
                format!("{path}.stop_band"),
                format!(
                    "expected less than 1 (a fraction of the output rate), got {}",
                    filter.stop_band
                ),
            ));
        }
        if !(20.0..=200.0).contains(&filter.attenuation_db) {
            return Err(self.error(
                format!("{path}.attenuation_db"),
                format!("expected 20 to 200 dB, got {}", filter.attenuation_db),
            ));
        }
        let factor = fatigue.oversampling;
        if factor < 2 {
            return Err(self.error(
                "fatigue.oversampling",
                format!(
                    "expected at least 2: the anti-aliasing filter reads a grid finer than the \
                     output samples (or set {path}: off), got {factor}"
                ),
            ));
        }
        let designed = AntiAliasingFilter::design(&filter, factor as usize, FILTERED_ACCELERATIONS);
        let delay_samples = designed.delay();
        let fine_rate = settings.sample_rate_hz * f64::from(factor);
        let lead_in_s = delay_samples as f64 / fine_rate;
        if settings.warmup_s < lead_in_s {
            return Err(self.error(
                "simulation.warmup_s",
                format!(
                    "expected at least the anti-aliasing filter's lead-in of {:.2} ms (or set \
                     {path}: off), got {} s",
                    1e3 * lead_in_s,
                    settings.warmup_s
                ),
            ));
        }
        Ok(Some(designed))
    }
}
