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

    /// The same step, given f(t_s, y) already evaluated (the caller sampled the state there).
    fn step_from<S: OdeSystem>(
        &mut self,
        system: &S,
        t_s: f64,
        dt_s: f64,
        y: &mut [f64],
        derivative: &[f64],
    );
}

/// Classic fourth-order Runge–Kutta. With the Table 2 supports (ζ ≈ 5) the fastest eigenvalues are
/// near −c/m ≈ −1.2e5 s⁻¹ for the 3.5 kg gear 5; RK4 is stable for |λ·dt| < 2.78 on the negative
/// real axis, so dt must stay below about 2.3e-5 s, and is inaccurate for that decay well below.
#[derive(Debug, Clone, Default)]
pub struct Rk4 {
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
}

impl Rk4 {
    fn resize(&mut self, n: usize) {
        if self.stage.len() != n {
            self.stage = vec![0.0; n];
            self.k = std::array::from_fn(|_| vec![0.0; n]);
        }
    }
}

/// `stage` = `y` + `h`·`k`, every slice cut to one length so that the loop has no bounds checks.
#[inline]
fn advance(stage: &mut [f64], y: &[f64], k: &[f64], h: f64) {
    let n = stage.len();
    let (y, k) = (&y[..n], &k[..n]);
    for i in 0..n {
        stage[i] = y[i] + h * k[i];
    }
}

/// `y` += `h`/6·(k1 + 2·k2 + 2·k3 + k4).
#[inline]
fn combine(y: &mut [f64], [k1, k2, k3, k4]: &[Vec<f64>; 4], h: f64) {
    let n = y.len();
    let (k1, k2, k3, k4) = (&k1[..n], &k2[..n], &k3[..n], &k4[..n]);
    let sixth = h / 6.0;
    for i in 0..n {
        y[i] += sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
}

impl Rk4 {
    /// The stages after the first, whose derivative is in `k[0]`.
    fn complete<S: OdeSystem>(&mut self, system: &S, t_s: f64, dt_s: f64, y: &mut [f64]) {
        let (k, stage) = (&mut self.k, &mut self.stage);
        let half_t = t_s + 0.5 * dt_s;
        advance(stage, y, &k[0], 0.5 * dt_s);
        system.derivative(half_t, stage, &mut k[1]);
        advance(stage, y, &k[1], 0.5 * dt_s);
        system.derivative(half_t, stage, &mut k[2]);
        advance(stage, y, &k[2], dt_s);
        system.derivative(t_s + dt_s, stage, &mut k[3]);
        combine(y, k, dt_s);
    }
}

impl Integrator for Rk4 {
    fn step<S: OdeSystem>(&mut self, system: &S, t_s: f64, dt_s: f64, y: &mut [f64]) {
        self.resize(y.len());
        system.derivative(t_s, y, &mut self.k[0]);
        self.complete(system, t_s, dt_s, y);
    }

    fn step_from<S: OdeSystem>(
        &mut self,
        system: &S,
        t_s: f64,
        dt_s: f64,
        y: &mut [f64],
        derivative: &[f64],
    ) {
        self.resize(y.len());
        self.k[0].copy_from_slice(derivative);
        self.complete(system, t_s, dt_s, y);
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
    fn a_step_from_a_given_derivative_is_the_same_step() {
        let (mut a, mut b) = ([1.0], [1.0]);
        let mut rk = Rk4::default();
        rk.step(&Decay, 0.0, 0.1, &mut a);
        rk.step_from(&Decay, 0.0, 0.1, &mut b, &[-1.0]);
        assert_eq!(a, b);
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
