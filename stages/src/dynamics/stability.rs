//! Whether an RK4 step can integrate a driveline at all: the network linearised about its
//! static state at an operating point, its eigenvalues against RK4's stability region, and the
//! coordinate whose own stiffness and damping over its mass make the fastest of them.

use super::driveline::ParameterError;
use super::model::{DrivelineModel, Inputs};
use nalgebra::{Complex, DMatrix};

pub use super::simulate::DIVERGED_DEFLECTION_M;

/// What limits the integration step of a driveline at one operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct StepLimit {
    /// The largest RK4 step for which every decaying eigenvalue stays in the stability region
    /// \[s\].
    pub largest_stable_step_s: f64,
    /// The eigenvalue that sets it \[1/s\].
    pub limiting_eigenvalue: Complex<f64>,
    /// The coordinate whose own stiffness and damping over its mass or inertia are the fastest
    /// (`gear5 lateral`), with them: where the limiting eigenvalue comes from.
    pub stiffest: StiffCoordinate,
    /// Each mesh's deflection in the static state \[m\], by mesh index: beyond
    /// [`DIVERGED_DEFLECTION_M`] no step integrates the network.
    pub static_mesh_deflection_m: Vec<f64>,
}

/// A coordinate's own dynamics: its diagonal of the linearised network.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffCoordinate {
    /// `<body> rotation`, `<body> lateral` or `<body> vertical`.
    pub name: String,
    /// The coordinate's mass \[kg\] or inertia \[kg·m²\].
    pub mass: f64,
    /// Everything that pulls it back per unit displacement \[N/m or N·m/rad\].
    pub stiffness: f64,
    /// Everything that damps it per unit velocity \[N·s/m or N·m·s/rad\].
    pub damping: f64,
    /// The fastest eigenvalue of that one-coordinate oscillator \[1/s\].
    pub eigenvalue: Complex<f64>,
}

/// RK4's amplification factor R(z) = 1 + z + z²/2 + z³/6 + z⁴/24.
fn rk4_amplification(z: Complex<f64>) -> f64 {
    (Complex::new(1.0, 0.0) + z * (1.0 + z / 2.0 * (1.0 + z / 3.0 * (1.0 + z / 4.0)))).norm()
}

/// The largest step h for which RK4 is stable on λ, |R(hλ)| ≤ 1 for every step up to it
/// \[s\]; infinite for λ = 0 and for a growing λ (no step makes a growing mode decay: that is
/// the model's, not the step's). On the negative real axis h·|λ| = 2.785, on the imaginary
/// axis 2√2.
pub fn rk4_stable_step_s(lambda: Complex<f64>) -> f64 {
    let magnitude = lambda.norm();
    if magnitude == 0.0 || lambda.re >= 0.0 {
        return f64::INFINITY;
    }
    // RK4's region lies within |z| < 2.9: scan for the first unstable step, then bisect.
    let unstable = |h: f64| rk4_amplification(lambda * h) > 1.0 + 1e-12;
    let scan = 290;
    let mut low = 0.0;
    let mut high = 2.9 / magnitude;
    for i in 1..=scan {
        let h = 2.9 / magnitude * f64::from(i) / f64::from(scan);
        if unstable(h) {
            high = h;
            break;
        }
        low = h;
    }
    for _ in 0..60 {
        let mid = 0.5 * (low + high);
        if unstable(mid) {
            high = mid;
        } else {
            low = mid;
        }
    }
    low
}

/// The step limit of `model` running with the engine at `engine_speed_rad_per_s` under the
/// mean `inputs`: the Jacobian of the accelerations about the static state by central
/// differences (the forces are piecewise linear in the displacements and linear in the
/// velocities), its eigenvalues by the Schur decomposition.
pub fn step_limit(
    model: &DrivelineModel,
    engine_speed_rad_per_s: f64,
    inputs: Inputs,
) -> Result<StepLimit, ParameterError> {
    let v0 = model.nominal_velocities(engine_speed_rad_per_s)?;
    let q0 = model.static_displacements(&v0, inputs)?;
    let n = model.dof_count();
    let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
    let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
    let accelerations = |q: &[f64], v: &[f64], out: &mut [f64]| {
        model.accelerations(q, v, inputs, out, None);
    };
    for i in 0..n {
        a[(i, n + i)] = 1.0;
    }
    for j in 0..n {
        // Small against any deflection the network holds (µm, mrad), large against rounding.
        let h = 1e-9;
        let (mut q, mut v) = (q0.clone(), v0.clone());
        q[j] += h;
        accelerations(&q, &v0, &mut plus);
        q[j] -= 2.0 * h;
        accelerations(&q, &v0, &mut minus);
        for i in 0..n {
            a[(n + i, j)] = (plus[i] - minus[i]) / (2.0 * h);
        }
        // A velocity step above the drags' sign change, which only the engine body's zero
        // speed would cross: the forces are linear in it.
        let hv = 1e-6 * v0[j].abs().max(1.0);
        v[j] += hv;
        accelerations(&q0, &v, &mut plus);
        v[j] -= 2.0 * hv;
        accelerations(&q0, &v, &mut minus);
        for i in 0..n {
            a[(n + i, n + j)] = (plus[i] - minus[i]) / (2.0 * hv);
        }
    }
    let stiffest = stiffest_coordinate(model, &a);
    let eigenvalues = a.complex_eigenvalues();
    let (largest_stable_step_s, limiting_eigenvalue) = eigenvalues
        .iter()
        .map(|&l| (rk4_stable_step_s(l), l))
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .expect("a driveline has coordinates");
    Ok(StepLimit {
        largest_stable_step_s,
        limiting_eigenvalue,
        stiffest,
        static_mesh_deflection_m: (0..model.driveline().meshes.len())
            .map(|i| model.mesh_deflection_m(i, &q0))
            .collect(),
    })
}

/// The coordinate whose own oscillator m·ẍ + c·ẋ + k·x = 0 (its diagonal of the Jacobian `a`)
/// has the fastest eigenvalue.
fn stiffest_coordinate(model: &DrivelineModel, a: &DMatrix<f64>) -> StiffCoordinate {
    let n = model.dof_count();
    (0..n)
        .map(|i| {
            // Per unit mass: ẍ = −k/m·x − c/m·ẋ.
            let (k, c) = (-a[(n + i, i)], -a[(n + i, n + i)]);
            let half = Complex::new(0.5 * c, 0.0);
            let eigenvalue = -half - (half * half - Complex::new(k, 0.0)).sqrt();
            let mass = model.mass(i);
            StiffCoordinate {
                name: model.coordinate_name(i),
                mass,
                stiffness: k * mass,
                damping: c * mass,
                eigenvalue,
            }
        })
        .max_by(|x, y| x.eigenvalue.norm().total_cmp(&y.eigenvalue.norm()))
        .expect("a driveline has coordinates")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::model::OperatingPoint;
    use crate::dynamics::shao2022::Position;
    use crate::dynamics::shao2022::Shao2022Parameters;

    #[test]
    fn the_stable_steps_are_rk4s_on_the_real_and_imaginary_axes() {
        // |R(−2.7853)| = 1: the classic bound on the negative real axis.
        let real = rk4_stable_step_s(Complex::new(-1.0, 0.0));
        assert!((real - 2.785_293).abs() < 1e-5, "{real}");
        // A barely damped oscillation: nearly 2√2 on the imaginary axis.
        let imaginary = rk4_stable_step_s(Complex::new(-1e-9, 1.0));
        assert!((imaginary - 2.0 * 2f64.sqrt()).abs() < 1e-3, "{imaginary}");
        // Scales as 1/|λ|.
        let fast = rk4_stable_step_s(Complex::new(-1e5, 0.0));
        assert!((fast * 1e5 - real).abs() < 1e-9);
        assert_eq!(rk4_stable_step_s(Complex::new(0.0, 0.0)), f64::INFINITY);
        assert_eq!(rk4_stable_step_s(Complex::new(1.0, 3.0)), f64::INFINITY);
    }

    fn paper_model(parameters: &Shao2022Parameters) -> (DrivelineModel, f64, Inputs) {
        let driveline = parameters.full(Position::Pto1000);
        let engine_speed = 2000.0 * std::f64::consts::PI / 30.0;
        let inputs = Inputs {
            engine_torque_nm: 800.0,
            load_torque_nm: 1460.0,
            mesh_lead_s: 0.0,
        };
        let model = DrivelineModel::new(driveline)
            .unwrap()
            .at_operating_point(&OperatingPoint {
                engine_speed_rad_per_s: engine_speed,
                engine_torque_nm: inputs.engine_torque_nm,
                load_torque_nm: inputs.load_torque_nm,
            })
            .unwrap();
        (model, engine_speed, inputs)
    }

    #[test]
    fn the_papers_network_is_limited_by_a_supports_damping_and_runs_at_60_khz() {
        let (model, speed, inputs) = paper_model(&Shao2022Parameters::default());
        let limit = step_limit(&model, speed, inputs).unwrap();
        // The integrator's own estimate: −c/m ≈ −1.2e5 1/s for the 3.5 kg gear 5 on its
        // 4e5 N·s/m support, so a step below about 2.3e-5 s; the coupled network is within
        // a factor of two of the one-coordinate figure.
        assert!(
            (1.0e-5..3.0e-5).contains(&limit.largest_stable_step_s),
            "{limit:?}"
        );
        assert!(limit.largest_stable_step_s > 1.0 / 60_000.0, "{limit:?}");
        assert!(limit.stiffest.name.starts_with("gear5"), "{limit:?}");
        // 3e-5 m of static deflection at full torque, as the divergence bound says.
        let deflection = limit.static_mesh_deflection_m[1];
        assert!((1e-5..1e-4).contains(&deflection), "{deflection}");
        assert!(limit.limiting_eigenvalue.re < -5e4, "{limit:?}");
    }

    #[test]
    fn a_gear_of_no_inertia_is_named_as_what_makes_the_network_stiff() {
        let mut parameters = Shao2022Parameters::default();
        // 0.001 mm wide, the case: gear 4's inertia is its body's, nearly none.
        parameters.gear4.geometry.face_width_m = 1e-6;
        let (model, speed, inputs) = paper_model(&parameters);
        let limit = step_limit(&model, speed, inputs).unwrap();
        // Its spline damping over its 2.8e-6 kg·m²: a decay of 7e6 1/s, a step below 0.4 µs.
        assert!(limit.largest_stable_step_s < 1e-6, "{limit:?}");
        assert_eq!(limit.stiffest.name, "gear4 rotation", "{limit:?}");
    }
}
