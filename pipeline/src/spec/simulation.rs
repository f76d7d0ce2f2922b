//! The `simulation` section: duration, rates, steps, the acquisition's anti-aliasing filter and
//! the governor.

use super::off_or_map;
use super::NonNegative;
use super::Off;
use super::Positive;
use schemars::JsonSchema;
use serde::Deserialize;
use serde::Deserializer;
use serde::Serialize;

/// Integration and sampling; every field has a default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// Analysed duration \[s\] (default 10).
    pub duration_s: Positive,
    /// Discarded warm-up \[s\] (default 3: the slowest start-up transient has settled).
    pub warmup_s: NonNegative,
    /// Output sample rate \[Hz\] (default 6000).
    pub sample_rate_hz: Positive,
    /// RK4 steps per output sample (default 10).
    pub steps_per_sample: u32,
    /// Samples streamed through the stages at a time, as a duration \[s\] (default 0.1: the
    /// simulator's block on the 30 kHz fine grid, 3000 samples of 42 signals or 1 MB, stays in
    /// the processor's L2 cache while the output sampler and the stages read it; 1 s blocks run
    /// the default pipeline about 5 % slower and with a third more memory).
    pub block_s: Positive,
    /// Seed of the random loads (default 1); each mode and realization derives its own.
    pub seed: u64,
    /// Monte Carlo: how many times each mode is run with a random load, each with its own
    /// seed (default 1).
    pub realizations: u32,
    /// Engine speed governor.
    pub governor: GovernorSpec,
    /// The acquisition's low-pass before the output samples of the accelerations:
    /// `{pass_band: 0.46, stop_band: 0.54, attenuation_db: 100}` (default, fractions of the
    /// output rate, as a sigma-delta acquisition) or `off` (instantaneous samples). The filter
    /// reads the fine grid (`fatigue.oversampling` times the output rate).
    pub anti_aliasing: AntiAliasingSpec,
}

/// `off`, or the anti-aliasing filter's band edges and attenuation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum AntiAliasingSpec {
    /// Instantaneous samples.
    Off(Off),
    /// A low-pass before sampling.
    Filter(AntiAliasingFilterSpec),
}

/// The band edges (fractions of the output rate) and the stop-band attenuation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AntiAliasingFilterSpec {
    /// Upper edge of the pass band over the output rate.
    pub pass_band: Positive,
    /// Lower edge of the stop band over the output rate.
    pub stop_band: Positive,
    /// Stop-band attenuation \[dB\].
    pub attenuation_db: Positive,
}

impl Default for AntiAliasingSpec {
    fn default() -> Self {
        let a = ptolife_stages::dynamics::output_sampler::AntiAliasing::default();
        AntiAliasingSpec::Filter(AntiAliasingFilterSpec {
            pass_band: Positive(a.pass_band),
            stop_band: Positive(a.stop_band),
            attenuation_db: Positive(a.attenuation_db),
        })
    }
}

impl<'de> Deserialize<'de> for AntiAliasingSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(off_or_map(
            d,
            "`off`, or a map with `pass_band`, `stop_band` and `attenuation_db`",
            "{pass_band: 0.46, stop_band: 0.54, attenuation_db: 100}",
        )?
        .map_or(AntiAliasingSpec::Off(Off::Off), AntiAliasingSpec::Filter))
    }
}

impl Default for SimulationSpec {
    fn default() -> Self {
        let s = ptolife_stages::dynamics::simulate::SimulationSettings::default();
        Self {
            duration_s: Positive(s.duration_s),
            warmup_s: NonNegative(s.warmup_s),
            sample_rate_hz: Positive(s.sample_rate_hz),
            steps_per_sample: s.steps_per_sample,
            block_s: Positive(0.1),
            seed: 1,
            realizations: 1,
            governor: GovernorSpec::default(),
            anti_aliasing: AntiAliasingSpec::default(),
        }
    }
}

/// PI governor on engine speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct GovernorSpec {
    /// Proportional gain \[N·m·s/rad\] (default 20).
    pub proportional_nm_s_per_rad: NonNegative,
    /// Integral gain \[N·m/rad\] (default 40).
    pub integral_nm_per_rad: Positive,
}

impl Default for GovernorSpec {
    fn default() -> Self {
        let g = ptolife_stages::dynamics::simulate::Governor::default();
        Self {
            proportional_nm_s_per_rad: NonNegative(g.proportional_nm_s_per_rad),
            integral_nm_per_rad: Positive(g.integral_nm_per_rad),
        }
    }
}
