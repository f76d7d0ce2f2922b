//! Engine torque with firing pulses and the load torque at the PTO, combined into the excitation
//! the driveline model is driven by.

use ptolife_stages::simulate::Excitation;

/// One harmonic of the engine's torque in crank-angle orders.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FiringHarmonic {
    /// Engine order (multiples of the crank speed): 3, 6, 9 for six cylinders, four strokes.
    pub order: f64,
    /// Amplitude as a fraction of the mean engine torque.
    pub amplitude_ratio: f64,
    /// Phase at crank angle zero \[rad\].
    pub phase_rad: f64,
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
        Self { mean_nm, harmonics: Vec::new() }
    }

    /// The `diesel-6cyl` firing pulses: a six-cylinder four-stroke fires three times per crank
    /// revolution, so only orders 3, 6, 9 … survive at the crank. Amplitudes 0.8, 0.25 and 0.08 of
    /// the mean torque: the gas-torque harmonic coefficients of a four-stroke diesel at rated load
    /// (order 3 about equal to the mean torque, falling roughly threefold per multiple), less about
    /// 20 % of order 3 for the opposing reciprocating-inertia torque near rated speed. An
    /// engineering assumption: the paper gives no values.
    pub fn diesel_6cyl(mean_nm: f64) -> Self {
        let h = |order, amplitude_ratio| FiringHarmonic { order, amplitude_ratio, phase_rad: 0.0 };
        Self {
            mean_nm,
            harmonics: vec![h(3.0, 0.8), h(6.0, 0.25), h(9.0, 0.08)],
        }
    }

    /// Torque at crank angle `angle_rad` \[N·m\].
    pub fn at(&self, angle_rad: f64) -> f64 {
        let pulses: f64 = self
            .harmonics
            .iter()
            .map(|h| h.amplitude_ratio * (h.order * angle_rad + h.phase_rad).sin())
            .sum();
        self.mean_nm * (1.0 + pulses)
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
}

impl LoadTorque {
    /// Torque at time `time_s` \[N·m\].
    pub fn at(&self, _time_s: f64) -> f64 {
        match self {
            LoadTorque::Constant { torque_nm } => *torque_nm,
        }
    }

    /// Mean torque \[N·m\].
    pub fn mean_nm(&self) -> f64 {
        match self {
            LoadTorque::Constant { torque_nm } => *torque_nm,
        }
    }
}

/// Engine and load together: what one drive mode applies to the driveline.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveExcitation {
    /// Engine torque.
    pub engine: EngineTorque,
    /// Load torque.
    pub load: LoadTorque,
}

impl Excitation for DriveExcitation {
    fn engine_torque_nm(&self, _time_s: f64, engine_angle_rad: f64) -> f64 {
        self.engine.at(engine_angle_rad)
    }

    fn load_torque_nm(&self, time_s: f64, _load_angle_rad: f64) -> f64 {
        self.load.at(time_s)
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
    fn six_cylinder_pulses_repeat_three_times_per_revolution() {
        let t = EngineTorque::diesel_6cyl(784.0);
        for i in 0..10 {
            let a = 0.1 * i as f64;
            assert_relative_eq!(t.at(a), t.at(a + TAU / 3.0), max_relative = 1e-9);
        }
    }
}
