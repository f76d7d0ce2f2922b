//! The `mesh_force` stage: reads the simulated blocks and keeps what the summary reports of the
//! engaged pair — the statistics of its mesh force and the vibration of its pinion and wheel — in
//! memory that does not grow with the run.

use crate::dynamics::signal::{MissingSignal, Quantity, Signal, SignalBlock, SignalLayout};
use crate::dynamics::transmission_error::{MeshOrderTracker, TransmissionErrorSummary};
use crate::statistics::{StreamingPercentiles, SummaryStatistics};

/// Running mean, standard deviation, RMS and extremes of a signal, sample by sample (Welford), so
/// that any split into blocks gives bit-identical values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunningMoments {
    count: u64,
    mean: f64,
    /// Σ (x − mean)², updated by Welford's recurrence.
    squared_deviation: f64,
    sum_of_squares: f64,
    min: f64,
    max: f64,
}

impl Default for RunningMoments {
    fn default() -> Self {
        Self {
            count: 0,
            mean: 0.0,
            squared_deviation: 0.0,
            sum_of_squares: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }
}

impl RunningMoments {
    /// Add one sample.
    pub fn push(&mut self, x: f64) {
        self.count += 1;
        let delta = x - self.mean;
        self.mean += delta / self.count as f64;
        self.squared_deviation += delta * (x - self.mean);
        self.sum_of_squares += x * x;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
    }

    /// Number of samples.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Mean.
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// Population standard deviation (divided by n).
    pub fn std(&self) -> f64 {
        (self.squared_deviation / self.count as f64).sqrt()
    }

    /// Root mean square.
    pub fn rms(&self) -> f64 {
        (self.sum_of_squares / self.count as f64).sqrt()
    }

    /// Smallest sample.
    pub fn min(&self) -> f64 {
        self.min
    }

    /// Largest sample.
    pub fn max(&self) -> f64 {
        self.max
    }

    /// Largest absolute sample (Table 3's "maximum amplitude").
    pub fn max_abs(&self) -> f64 {
        self.min.abs().max(self.max.abs())
    }
}

/// The engaged pair the stage watches: its mesh and its two gears, by name.
#[derive(Debug, Clone, PartialEq)]
pub struct EngagedPair {
    /// Mesh name, `2-4` or `1-3`.
    pub mesh: String,
    /// Body name of the driving gear, `gear2`.
    pub pinion: String,
    /// Body name of the driven gear, `gear4`.
    pub wheel: String,
    /// The driving gear's base radius, at which the mesh force takes its power \[m\].
    pub pinion_base_radius_m: f64,
    /// The driving gear's teeth: the mesh phase is z1·θ1/2π.
    pub pinion_teeth: u32,
}

impl EngagedPair {
    /// The pair's mesh force.
    pub fn force(&self) -> Signal {
        Signal::mesh(&self.mesh, Quantity::MeshForce)
    }
}

/// Vibration of one gear: lateral (along the line of action) and vertical accelerations \[g\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GearVibration {
    /// Lateral acceleration.
    pub lateral_g: RunningMoments,
    /// Vertical acceleration.
    pub vertical_g: RunningMoments,
}

/// What the stage found over the analysed window.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshForceSummary {
    /// Mesh force of the engaged pair \[N\]: mean, std, RMS and extremes exact (running moments),
    /// percentiles within `percentile_bound_n` of the exact ones.
    pub force_n: SummaryStatistics,
    /// The largest error of the force percentiles \[N\] ([`StreamingPercentiles::error_bound`]).
    pub percentile_bound_n: f64,
    /// Pinion vibration.
    pub pinion: GearVibration,
    /// Wheel vibration.
    pub wheel: GearVibration,
    /// Mean power the tooth friction dissipates \[W\].
    pub friction_loss_w: f64,
    /// The mesh's efficiency, 1 − (mean friction loss)/(mean power Fm·rb1·ω1 the pinion puts
    /// in).
    pub efficiency: f64,
    /// The dynamic transmission error's peak-to-peak and mesh harmonics, by order tracking on
    /// the pinion's angle.
    pub transmission_error: TransmissionErrorSummary,
}

/// The `mesh_force` stage: [`MeshForceStage::push`] every block of one drive mode, then
/// [`MeshForceStage::finish`]. The force is kept as running moments and a streaming percentile
/// histogram (128 kB whatever the duration), the accelerations as running moments.
#[derive(Debug, Clone)]
pub struct MeshForceStage {
    /// Column indices: force, pinion lateral, pinion vertical, wheel lateral, wheel vertical,
    /// friction loss, pinion speed, transmission error, pinion angle.
    columns: [usize; 9],
    pinion_base_radius_m: f64,
    /// Mesh periods per radian of pinion rotation, z1/2π.
    phase_per_rad: f64,
    transmission_error: MeshOrderTracker,
    force_moments: RunningMoments,
    friction_loss_w: RunningMoments,
    input_power_w: RunningMoments,
    force_percentiles: StreamingPercentiles,
    pinion: GearVibration,
    wheel: GearVibration,
}

impl MeshForceStage {
    /// A stage reading blocks of `layout` for `pair`.
    pub fn new(layout: &SignalLayout, pair: &EngagedPair) -> Result<Self, MissingSignal> {
        let gear = |body: &str, quantity| layout.index(&Signal::body(body, quantity));
        Ok(Self {
            columns: [
                layout.index(&pair.force())?,
                gear(&pair.pinion, Quantity::LateralAcceleration)?,
                gear(&pair.pinion, Quantity::VerticalAcceleration)?,
                gear(&pair.wheel, Quantity::LateralAcceleration)?,
                gear(&pair.wheel, Quantity::VerticalAcceleration)?,
                layout.index(&Signal::mesh(&pair.mesh, Quantity::MeshFrictionLoss))?,
                gear(&pair.pinion, Quantity::Speed)?,
                layout.index(&Signal::mesh(&pair.mesh, Quantity::TransmissionError))?,
                gear(&pair.pinion, Quantity::Angle)?,
            ],
            pinion_base_radius_m: pair.pinion_base_radius_m,
            phase_per_rad: f64::from(pair.pinion_teeth) / std::f64::consts::TAU,
            transmission_error: MeshOrderTracker::default(),
            force_moments: RunningMoments::default(),
            friction_loss_w: RunningMoments::default(),
            input_power_w: RunningMoments::default(),
            force_percentiles: StreamingPercentiles::default(),
            pinion: GearVibration::default(),
            wheel: GearVibration::default(),
        })
    }

    /// Take in one block.
    pub fn push(&mut self, block: &SignalBlock) {
        let [force, pl, pv, wl, wv, loss, speed, te, angle] =
            self.columns.map(|c| block.columns[c].as_slice());
        for (&te, &angle) in te.iter().zip(angle) {
            self.transmission_error.push(te, self.phase_per_rad * angle);
        }
        for ((&f, &loss), &speed) in force.iter().zip(loss).zip(speed) {
            self.force_moments.push(f);
            self.force_percentiles.push(f);
            self.friction_loss_w.push(loss);
            self.input_power_w
                .push(f * self.pinion_base_radius_m * speed);
        }
        for (moments, samples) in [
            (&mut self.pinion.lateral_g, pl),
            (&mut self.pinion.vertical_g, pv),
            (&mut self.wheel.lateral_g, wl),
            (&mut self.wheel.vertical_g, wv),
        ] {
            samples.iter().for_each(|&x| moments.push(x));
        }
    }

    /// The summary; `None` if no sample was pushed.
    pub fn finish(self) -> Option<MeshForceSummary> {
        let (m, p) = (&self.force_moments, &self.force_percentiles);
        let percentile = |q| p.percentile(q);
        Some(MeshForceSummary {
            force_n: SummaryStatistics {
                mean: m.mean(),
                std: m.std(),
                rms: m.rms(),
                min: m.min(),
                max: m.max(),
                max_abs: m.max_abs(),
                p05: percentile(0.05)?,
                p25: percentile(0.25)?,
                median: percentile(0.5)?,
                p75: percentile(0.75)?,
                p95: percentile(0.95)?,
            },
            percentile_bound_n: p.error_bound(),
            pinion: self.pinion,
            wheel: self.wheel,
            friction_loss_w: self.friction_loss_w.mean(),
            efficiency: 1.0 - self.friction_loss_w.mean() / self.input_power_w.mean(),
            transmission_error: self.transmission_error.finish()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn running_moments_match_the_batch_statistics() {
        let x: Vec<f64> = (0..1000)
            .map(|i| (i as f64 * 0.37).sin() * 3.0 + 1.5)
            .collect();
        let mut m = RunningMoments::default();
        x.iter().for_each(|&v| m.push(v));
        let s = SummaryStatistics::of(&x).unwrap();
        assert_eq!(m.count(), 1000);
        assert_relative_eq!(m.mean(), s.mean, max_relative = 1e-12);
        assert_relative_eq!(m.std(), s.std, max_relative = 1e-12);
        assert_relative_eq!(m.rms(), s.rms, max_relative = 1e-12);
        assert_eq!((m.min(), m.max(), m.max_abs()), (s.min, s.max, s.max_abs));
    }
}
