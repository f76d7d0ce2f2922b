//! Fixed-step time integration behind a small interface, so that the driveline model does not
//! depend on the scheme; classic fourth-order Runge–Kutta is the one in use.

/// A first-order system dy/dt = f(t, y).
pub trait OdeSystem {
    /// Length of the state vector.
    fn dimension(&self) -> usize;
    /// Write f(t, y) into `dydt`.
    fn derivative(&self, t_s: f64, y: &[f64], dydt: &mut [f64]);
}

/// Advances a state by one step of a given size.
pub trait Integrator {
    /// Advance `y` from `t_s` to `t_s + dt_s`.
    fn step<S: OdeSystem>(&mut self, system: &S, t_s: f64, dt_s: f64, y: &mut [f64]);
}

/// Classic fourth-order Runge–Kutta. With the Table 2 supports (ζ ≈ 5) the fastest eigenvalues are
/// near −c/m ≈ −1.5e5 s⁻¹ for a 2.6 kg gear; RK4 is stable for |λ·dt| < 2.78 on the negative real
/// axis, so dt must stay below about 1.8e-5 s for the lightest body.
#[derive(Debug, Clone, Default)]
pub struct Rk4 {
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
}

impl Integrator for Rk4 {
    fn step<S: OdeSystem>(&mut self, system: &S, t_s: f64, dt_s: f64, y: &mut [f64]) {
        let n = y.len();
        if self.stage.len() != n {
            self.stage = vec![0.0; n];
            self.k = std::array::from_fn(|_| vec![0.0; n]);
        }
        let [k1, k2, k3, k4] = &mut self.k;
        let stage = &mut self.stage;
        system.derivative(t_s, y, k1);
        for i in 0..n {
            stage[i] = y[i] + 0.5 * dt_s * k1[i];
        }
        system.derivative(t_s + 0.5 * dt_s, stage, k2);
        for i in 0..n {
            stage[i] = y[i] + 0.5 * dt_s * k2[i];
        }
        system.derivative(t_s + 0.5 * dt_s, stage, k3);
        for i in 0..n {
            stage[i] = y[i] + dt_s * k3[i];
        }
        system.derivative(t_s + dt_s, stage, k4);
        for i in 0..n {
            y[i] += dt_s / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Decay;
    impl OdeSystem for Decay {
        fn dimension(&self) -> usize {
            1
        }
        fn derivative(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
            dydt[0] = -y[0];
        }
    }

    #[test]
    fn rk4_is_fourth_order() {
        let error = |steps: usize| {
            let mut y = [1.0];
            let mut rk = Rk4::default();
            let dt = 1.0 / steps as f64;
            for i in 0..steps {
                rk.step(&Decay, i as f64 * dt, dt, &mut y);
            }
            (y[0] - (-1f64).exp()).abs()
        };
        // Halving the step divides the error by 2⁴ = 16 (to within 10 %).
        let ratio = error(20) / error(40);
        assert!((14.4..17.6).contains(&ratio), "{ratio}");
    }
}
