//! Engine torque with firing pulses and the load torque at the PTO, combined into the excitation
//! the driveline model is driven by.

use crate::measured::MeasuredLoad;
use crate::rotary_tiller::RotaryTillerLoad;
use ptolife_stages::dynamics::mesh_stiffness::fractional_part;
use ptolife_stages::dynamics::simulate::Excitation;
use ptolife_stages::parameter::InvalidParameter;

/// One harmonic of the engine's torque in crank-angle orders.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FiringHarmonic {
    /// Engine order (multiples of the crank speed): 3, 6, 9 for six cylinders, four strokes. A
    /// four-stroke cycle repeats every two revolutions, so every order is a multiple of 0.5.
    pub order: f64,
    /// Amplitude as a fraction of the mean engine torque.
    pub amplitude_ratio: f64,
    /// Phase at crank angle zero \[rad\].
    pub phase_rad: f64,
}

/// The fields of an [`EngineTorque`], as its validation names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EngineField {
    /// The order of harmonic i.
    Order(usize),
    /// The amplitude of harmonic i.
    AmplitudeRatio(usize),
    /// The phase of harmonic i.
    Phase(usize),
    /// The mean torque.
    MeanTorque,
}

impl std::fmt::Display for EngineField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EngineField::Order(i) => write!(f, "harmonics[{i}].order"),
            EngineField::AmplitudeRatio(i) => write!(f, "harmonics[{i}].amplitude_ratio"),
            EngineField::Phase(i) => write!(f, "harmonics[{i}].phase_rad"),
            EngineField::MeanTorque => f.write_str("mean_nm"),
        }
    }
}

/// Engine torque T(θe) = T_mean·(1 + Σ a_k·sin(order_k·θe + φ_k)).
#[derive(Debug, Clone, PartialEq)]
pub struct EngineTorque {
    /// Mean torque \[N·m\]: the PTO torque divided by the ratio.
    pub mean_nm: f64,
    /// Firing harmonics; empty for a constant torque.
    pub harmonics: Vec<FiringHarmonic>,
}

impl EngineTorque {
    /// A constant engine torque.
    pub fn constant(mean_nm: f64) -> Self {
        Self {
            mean_nm,
            harmonics: Vec::new(),
        }
    }

    /// The `diesel-6cyl` firing pulses: a six-cylinder four-stroke fires three times per crank
    /// revolution, so only orders 3, 6, 9 … survive at the crank. Amplitudes 0.8, 0.25 and 0.08 of
    /// the mean torque: the gas-torque harmonic coefficients of a four-stroke diesel at rated load
    /// (order 3 about equal to the mean torque, falling roughly threefold per multiple), less about
    /// 20 % of order 3 for the opposing reciprocating-inertia torque near rated speed. An
    /// engineering assumption: the paper gives no values.
    pub fn diesel_6cyl(mean_nm: f64) -> Self {
        let h = |order, amplitude_ratio| FiringHarmonic {
            order,
            amplitude_ratio,
            phase_rad: 0.0,
        };
        Self {
            mean_nm,
            harmonics: vec![h(3.0, 0.8), h(6.0, 0.25), h(9.0, 0.08)],
        }
    }

    /// Check the harmonics: orders positive multiples of 0.5 up to 48, finite amplitudes and
    /// phases, and a finite mean torque.
    pub fn validate(&self) -> Result<(), InvalidParameter<EngineField>> {
        let finite = |field, value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(InvalidParameter::new(
                    field,
                    format!("expected a finite number, got {value}"),
                ))
            }
        };
        for (i, h) in self.harmonics.iter().enumerate() {
            let half_orders = 2.0 * h.order;
            if !(half_orders.fract() == 0.0 && (1.0..=96.0).contains(&half_orders)) {
                return Err(InvalidParameter::new(
                    EngineField::Order(i),
                    format!(
                        "expected a multiple of 0.5 between 0.5 and 48 (a four-stroke cycle spans \
                         two revolutions), got {}",
                        h.order
                    ),
                ));
            }
            finite(EngineField::AmplitudeRatio(i), h.amplitude_ratio)?;
            finite(EngineField::Phase(i), h.phase_rad)?;
        }
        finite(EngineField::MeanTorque, self.mean_nm)
    }

    /// Torque at crank angle `angle_rad` \[N·m\].
    pub fn at(&self, angle_rad: f64) -> f64 {
        PulseTerms::new(self).torque_nm(angle_rad)
    }
}

/// The firing pulses tabulated over one period of their base order (the greatest common divisor
/// of the orders: 3 for a six-cylinder engine) for linear interpolation: the engine torque is
/// evaluated four times per integration step, and a table lookup costs a fraction of the sines.
/// With 512 points per period of the highest harmonic the interpolation error, (2π/512)²/8, is below
/// 2e-5 of its amplitude.
#[derive(Debug, Clone, PartialEq)]
struct PulseTerms {
    mean_nm: f64,
    /// Base periods per radian of crank angle.
    periods_per_rad: f64,
    /// Table intervals per base period, `table.len() − 1`.
    points: f64,
    /// 1 + Σ a·sin(order·θ + φ) over one base period, with the first point repeated at the end.
    table: Vec<f64>,
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

impl PulseTerms {
    fn new(engine: &EngineTorque) -> Self {
        let half_orders: Vec<u32> = engine
            .harmonics
            .iter()
            .map(|h| (2.0 * h.order).round() as u32)
            .collect();
        let base = half_orders.iter().copied().fold(0, gcd).max(1);
        let highest_multiple = half_orders.iter().map(|h| h / base).max().unwrap_or(1);
        let points = (512 * highest_multiple as usize).max(1024);
        let period_rad = std::f64::consts::TAU * 2.0 / f64::from(base);
        let table = (0..=points)
            .map(|i| {
                let angle = period_rad * i as f64 / points as f64;
                1.0 + engine
                    .harmonics
                    .iter()
                    .map(|h| h.amplitude_ratio * (h.order * angle + h.phase_rad).sin())
                    .sum::<f64>()
            })
            .collect();
        Self {
            mean_nm: engine.mean_nm,
            periods_per_rad: 1.0 / period_rad,
            points: points as f64,
            table,
        }
    }

    #[inline]
    fn torque_nm(&self, angle_rad: f64) -> f64 {
        let u = self.points * fractional_part(angle_rad * self.periods_per_rad);
        let i = (u as usize).min(self.table.len() - 2);
        let w = u - i as f64;
        self.mean_nm * (self.table[i] + w * (self.table[i + 1] - self.table[i]))
    }
}

/// Load torque of the machine at the PTO.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum LoadTorque {
    /// A constant torque, as the paper's test bench applies \[N·m\].
    Constant {
        /// The torque \[N·m\].
        torque_nm: f64,
    },
    /// A rotary tiller: blade impacts and a random soil component about the mean.
    RotaryTiller(RotaryTillerLoad),
    /// A measured record played back.
    Measured(MeasuredLoad),
}

impl LoadTorque {
    /// Torque at time `time_s` with the PTO at angle `pto_angle_rad` \[N·m\].
    #[inline]
    pub fn at(&self, time_s: f64, pto_angle_rad: f64) -> f64 {
        match self {
            LoadTorque::Constant { torque_nm } => *torque_nm,
            LoadTorque::RotaryTiller(tiller) => tiller.at(time_s, pto_angle_rad),
            LoadTorque::Measured(record) => record.torque_nm(time_s),
        }
    }

    /// Mean torque \[N·m\].
    pub fn mean_nm(&self) -> f64 {
        match self {
            LoadTorque::Constant { torque_nm } => *torque_nm,
            LoadTorque::RotaryTiller(tiller) => tiller.mean_nm(),
            LoadTorque::Measured(record) => record.record().mean_torque_nm(),
        }
    }

    /// The governor's speed target relative to nominal at `time_s`.
    #[inline]
    pub fn speed_ratio(&self, time_s: f64) -> f64 {
        match self {
            LoadTorque::Measured(record) => record.speed_ratio(time_s),
            _ => 1.0,
        }
    }

    /// Generate whatever random process the load needs up to `until_s`.
    pub fn prepare(&mut self, until_s: f64) {
        if let LoadTorque::RotaryTiller(tiller) = self {
            tiller.prepare(until_s);
        }
    }
}

/// Engine and load together: what one drive mode applies to the driveline.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveExcitation {
    engine: EngineTorque,
    pulses: PulseTerms,
    load: LoadTorque,
}

impl DriveExcitation {
    /// The excitation of `engine` against `load`; fails, naming the field, when the engine's
    /// harmonics are not valid.
    pub fn new(
        engine: EngineTorque,
        load: LoadTorque,
    ) -> Result<Self, InvalidParameter<EngineField>> {
        engine.validate()?;
        Ok(Self {
            pulses: PulseTerms::new(&engine),
            engine,
            load,
        })
    }

    /// The engine torque model.
    pub fn engine(&self) -> &EngineTorque {
        &self.engine
    }

    /// The load torque model.
    pub fn load(&self) -> &LoadTorque {
        &self.load
    }
}

// Inlined into the integrator's inner loop, which lives in another crate.
impl Excitation for DriveExcitation {
    #[inline]
    fn engine_torque_nm(&self, _time_s: f64, engine_angle_rad: f64) -> f64 {
        self.pulses.torque_nm(engine_angle_rad)
    }

    #[inline]
    fn load_torque_nm(&self, time_s: f64, load_angle_rad: f64) -> f64 {
        self.load.at(time_s, load_angle_rad)
    }

    #[inline]
    fn speed_target_ratio(&self, time_s: f64) -> f64 {
        self.load.speed_ratio(time_s)
    }

    fn prepare(&mut self, until_s: f64) {
        self.load.prepare(until_s);
    }

    fn mean_engine_torque_nm(&self) -> f64 {
        self.engine.mean_nm
    }

    fn mean_load_torque_nm(&self) -> f64 {
        self.load.mean_nm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::TAU;

    #[test]
    fn firing_pulses_average_to_the_mean_torque() {
        let t = EngineTorque::diesel_6cyl(784.0);
        let n = 3600;
        let mean = (0..n).map(|i| t.at(TAU * i as f64 / n as f64)).sum::<f64>() / n as f64;
        assert_relative_eq!(mean, 784.0, max_relative = 1e-12);
    }

    #[test]
    fn tabulated_harmonics_equal_direct_sines() {
        let h = |order, amplitude_ratio, phase_rad| FiringHarmonic {
            order,
            amplitude_ratio,
            phase_rad,
        };
        let t = EngineTorque {
            mean_nm: 500.0,
            harmonics: vec![h(0.5, 0.1, 0.3), h(3.0, 0.8, -1.0), h(1.5, 0.2, 2.0)],
        };
        for i in 0..50 {
            let a = 1234.5 + 0.37 * i as f64;
            let direct: f64 = t
                .harmonics
                .iter()
                .map(|h| h.amplitude_ratio * (h.order * a + h.phase_rad).sin())
                .sum();
            // The table's interpolation error is below 2e-5 of the largest amplitude (0.8 here).
            assert!((t.at(a) - 500.0 * (1.0 + direct)).abs() < 500.0 * 0.8 * 2e-5);
        }
        assert!(t.validate().is_ok());
        let bad = EngineTorque {
            mean_nm: 500.0,
            harmonics: vec![h(0.3, 0.1, 0.0)],
        };
        assert_eq!(bad.validate().unwrap_err().field, EngineField::Order(0));
        let nan = |h: FiringHarmonic| EngineTorque {
            mean_nm: 500.0,
            harmonics: vec![h],
        };
        let e = nan(h(3.0, f64::NAN, 0.0)).validate().unwrap_err();
        assert_eq!(e.field, EngineField::AmplitudeRatio(0));
        let e = nan(h(3.0, 0.1, f64::INFINITY)).validate().unwrap_err();
        assert_eq!(e.field, EngineField::Phase(0));
        let e = EngineTorque::constant(f64::NAN).validate().unwrap_err();
        assert_eq!(
            (e.field, e.to_string().starts_with("mean_nm")),
            (EngineField::MeanTorque, true)
        );
    }

    #[test]
    fn six_cylinder_pulses_repeat_three_times_per_revolution() {
        let t = EngineTorque::diesel_6cyl(784.0);
        for i in 0..10 {
            let a = 0.1 * i as f64;
            assert_relative_eq!(t.at(a), t.at(a + TAU / 3.0), max_relative = 1e-9);
        }
    }
}
