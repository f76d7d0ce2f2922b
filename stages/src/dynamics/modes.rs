//! The natural modes of a driveline model ([`NaturalModes`]): the generalised symmetric
//! eigenproblem K·φ = ω²·M·φ of the network linearised about rest, each mesh at its mean
//! stiffness, undamped; and where the engine's and the meshes' excitation orders cross them
//! ([`crossings`]), the points of a Campbell diagram.

use crate::dynamics::model::DrivelineModel;
use nalgebra::{DMatrix, SymmetricEigen};
use std::f64::consts::TAU;

/// One natural mode of vibration.
#[derive(Debug, Clone, PartialEq)]
pub struct NaturalMode {
    /// Natural frequency \[Hz\].
    pub frequency_hz: f64,
    /// Each coordinate's share of the mode's kinetic energy, m_i·φ_i² / Σ m·φ²: where the mode
    /// lives, summing to 1.
    pub energy_shares: Vec<f64>,
}

impl NaturalMode {
    /// The coordinates holding the most of the mode's energy, largest first, with their shares.
    pub fn dominant(&self, count: usize) -> Vec<(usize, f64)> {
        let mut order: Vec<(usize, f64)> = self.energy_shares.iter().copied().enumerate().collect();
        order.sort_by(|a, b| b.1.total_cmp(&a.1));
        order.truncate(count);
        order
    }
}

/// The elastic modes of a network, lowest first; the rigid-body rotation of the whole train
/// (engine and load are not held) is left out.
#[derive(Debug, Clone, PartialEq)]
pub struct NaturalModes {
    /// Coordinate names, in the model's order: `gear2 rotation`, `gear2 lateral`.
    pub coordinates: Vec<String>,
    /// The modes.
    pub modes: Vec<NaturalMode>,
}

/// Below this fraction of the largest ω², an eigenvalue is the rigid-body mode: rounding leaves
/// it near zero rather than at zero.
const RIGID_BODY_TOLERANCE: f64 = 1e-10;

impl NaturalModes {
    /// The modes of `model`, its meshes at the mean stiffness of their tables (for a model at
    /// an operating point, the loaded contact at its static force).
    pub fn of(model: &DrivelineModel) -> Self {
        let masses: Vec<f64> = (0..model.dof_count()).map(|i| model.mass(i)).collect();
        let coordinates = (0..model.dof_count())
            .map(|i| model.coordinate_name(i))
            .collect();
        Self {
            coordinates,
            modes: Self::solve(&masses, &model.stiffness_matrix()),
        }
    }

    /// The elastic modes of a diagonal mass matrix `masses` and a symmetric `stiffness`, by the
    /// symmetric eigenproblem of M^-½·K·M^-½, whose eigenvectors ψ give the mode shapes
    /// φ = M^-½·ψ.
    pub fn solve(masses: &[f64], stiffness: &DMatrix<f64>) -> Vec<NaturalMode> {
        let n = masses.len();
        let scale: Vec<f64> = masses.iter().map(|m| 1.0 / m.sqrt()).collect();
        let a = DMatrix::from_fn(n, n, |i, j| {
            // Symmetrised: the products round differently on the two sides of the diagonal.
            0.5 * (stiffness[(i, j)] + stiffness[(j, i)]) * scale[i] * scale[j]
        });
        let eigen = SymmetricEigen::new(a);
        let largest = eigen.eigenvalues.amax();
        let mut modes: Vec<NaturalMode> = eigen
            .eigenvalues
            .iter()
            .zip(eigen.eigenvectors.column_iter())
            .filter(|(w2, _)| **w2 > RIGID_BODY_TOLERANCE * largest)
            .map(|(w2, psi)| {
                // m·φ² = m·(ψ/√m)² = ψ², and Σψ² = 1.
                let energy_shares = psi.iter().map(|p| p * p).collect();
                NaturalMode {
                    frequency_hz: w2.sqrt() / TAU,
                    energy_shares,
                }
            })
            .collect();
        modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
        modes
    }
}

/// An excitation that grows with the engine speed: `order` cycles per engine revolution.
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationOrder {
    /// What excites: `firing order 3`, `mesh 2-4`.
    pub name: String,
    /// Cycles per engine revolution: a firing order, or a mesh's teeth times its pinion's speed
    /// over the engine's.
    pub order: f64,
}

/// Where an excitation order meets a natural frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// Index of the excitation order.
    pub order: usize,
    /// Index of the natural mode.
    pub mode: usize,
    /// Engine speed where order × speed = the natural frequency \[r/min\].
    pub engine_speed_rpm: f64,
}

/// Every crossing of `orders` with `modes` at engine speeds up to `up_to_rpm`, by speed.
pub fn crossings(
    modes: &[NaturalMode],
    orders: &[ExcitationOrder],
    up_to_rpm: f64,
) -> Vec<Crossing> {
    let mut out: Vec<Crossing> = orders
        .iter()
        .enumerate()
        .flat_map(|(o, order)| {
            modes.iter().enumerate().filter_map(move |(m, mode)| {
                let rpm = 60.0 * mode.frequency_hz / order.order;
                (rpm <= up_to_rpm).then_some(Crossing {
                    order: o,
                    mode: m,
                    engine_speed_rpm: rpm,
                })
            })
        })
        .collect();
    out.sort_by(|a, b| a.engine_speed_rpm.total_cmp(&b.engine_speed_rpm));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::driveline::{DampingMass, Support};
    use crate::dynamics::shao2022::Shao2022Parameters;

    #[test]
    fn two_inertias_on_a_shaft_have_their_closed_form_frequency() {
        // J1 —k— J2: ω² = k·(1/J1 + 1/J2), and the rigid-body rotation left out.
        let (j1, j2, k) = (2.5, 1.5, 2.0e4);
        let stiffness = DMatrix::from_row_slice(2, 2, &[k, -k, -k, k]);
        let modes = NaturalModes::solve(&[j1, j2], &stiffness);
        assert_eq!(modes.len(), 1);
        let expected = (k * (1.0 / j1 + 1.0 / j2)).sqrt() / TAU;
        assert!(
            (modes[0].frequency_hz / expected - 1.0).abs() < 1e-12,
            "{modes:?}"
        );
        // The lighter inertia swings more: the energy splits as J2 : J1.
        let e = &modes[0].energy_shares;
        assert!((e[0] - j2 / (j1 + j2)).abs() < 1e-12 && (e[1] - j1 / (j1 + j2)).abs() < 1e-12);
    }

    /// The cyclic Jacobi method on a symmetric matrix: its eigenvalues, with none of nalgebra.
    fn jacobi_eigenvalues(mut a: Vec<Vec<f64>>) -> Vec<f64> {
        let n = a.len();
        for _sweep in 0..100 {
            let off: f64 = (0..n)
                .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
                .map(|(i, j)| a[i][j] * a[i][j])
                .sum();
            if off < 1e-30 {
                break;
            }
            for p in 0..n {
                for q in p + 1..n {
                    if a[p][q].abs() < 1e-300 {
                        continue;
                    }
                    // The rotation in the (p, q) plane that zeroes a[p][q] (Numerical Recipes
                    // §11.1): t = tan φ, the smaller root of t² + 2θt − 1 = 0.
                    let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                    let t = if theta == 0.0 {
                        1.0
                    } else {
                        theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
                    };
                    let c = 1.0 / (t * t + 1.0).sqrt();
                    let s = t * c;
                    for row in a.iter_mut() {
                        let (akp, akq) = (row[p], row[q]);
                        row[p] = c * akp - s * akq;
                        row[q] = s * akp + c * akq;
                    }
                    let (rp, rq) = (a[p].clone(), a[q].clone());
                    for k in 0..n {
                        a[p][k] = c * rp[k] - s * rq[k];
                        a[q][k] = s * rp[k] + c * rq[k];
                    }
                }
            }
        }
        let mut values: Vec<f64> = (0..n).map(|i| a[i][i]).collect();
        values.sort_by(f64::total_cmp);
        values
    }

    #[test]
    fn the_reduced_network_agrees_with_its_equations_written_out_and_solved_apart() {
        let p = Shao2022Parameters::default();
        let model = DrivelineModel::new(p.reduced()).unwrap();
        let modes = NaturalModes::of(&model);
        // Eq. (12)'s coordinates θe, θ2, θ4, θL, x2, y2, x4, y4, its matrices written from the
        // parameters: the clutch between θe and θ2, the coupling between θ4 and θL, the supports
        // on the four translations, the mesh k along δ = rb2·θ2 − rb4·θ4 + x2 − x4.
        let d = model.driveline();
        let (g2, g4) = (
            d.bodies[1].gear.as_ref().unwrap(),
            d.bodies[2].gear.as_ref().unwrap(),
        );
        let (rb2, rb4) = (g2.geometry.base_radius_m(), g4.geometry.base_radius_m());
        let masses = [
            d.bodies[0].inertia_kg_m2,
            d.bodies[1].inertia_kg_m2,
            d.bodies[2].inertia_kg_m2,
            d.bodies[3].inertia_kg_m2,
            g2.mass_kg,
            g2.mass_kg,
            g4.mass_kg,
            g4.mass_kg,
        ];
        let (kcl, kco) = (
            p.clutch_stiffness_nm_per_rad,
            p.coupling_stiffness_nm_per_rad,
        );
        let (kx, ky) = (
            p.support.lateral_stiffness_n_per_m,
            p.support.vertical_stiffness_n_per_m,
        );
        let km = model.mean_mesh_stiffness_n_per_m(0);
        let mut k = vec![vec![0.0; 8]; 8];
        let mut add = |g: &[(usize, f64)], stiffness: f64| {
            for &(i, a) in g {
                for &(j, b) in g {
                    k[i][j] += stiffness * a * b;
                }
            }
        };
        add(&[(0, 1.0), (1, -1.0)], kcl);
        add(&[(2, 1.0), (3, -1.0)], kco);
        add(&[(4, 1.0)], kx);
        add(&[(5, 1.0)], ky);
        add(&[(6, 1.0)], kx);
        add(&[(7, 1.0)], ky);
        add(&[(1, rb2), (2, -rb4), (4, 1.0), (6, -1.0)], km);
        let scaled: Vec<Vec<f64>> = (0..8)
            .map(|i| {
                (0..8)
                    .map(|j| k[i][j] / (masses[i] * masses[j]).sqrt())
                    .collect()
            })
            .collect();
        let expected: Vec<f64> = jacobi_eigenvalues(scaled)
            .into_iter()
            .skip(1) // the rigid-body rotation
            .map(|w2| w2.sqrt() / TAU)
            .collect();
        assert_eq!(modes.modes.len(), 7);
        for (mode, f) in modes.modes.iter().zip(&expected) {
            // Two eigen solvers of one matrix agree to rounding; 1e-8 allows for the spread of
            // eigenvalues over nine decades.
            assert!(
                (mode.frequency_hz / f - 1.0).abs() < 1e-8,
                "{} vs {f}",
                mode.frequency_hz
            );
        }
        // The lowest is the load swinging on the coupling, the highest the mesh mode: gear 2
        // turning against its own translation through the stiff teeth.
        let name = |m: &NaturalMode| modes.coordinates[m.dominant(1)[0].0].as_str();
        assert_eq!(name(&modes.modes[0]), "load rotation");
        assert_eq!(name(modes.modes.last().unwrap()), "gear2 rotation");
    }

    /// The damped mode of `model` nearest in frequency to `frequency_hz`, by the complex
    /// eigenvalues λ of the first-order system ẏ = [[0, I], [−K̃, −C̃]]·y, K̃ = M^-½·K·M^-½ and C̃
    /// likewise, with every coupling of the modes through C kept: ζ = −Re λ/|λ|.
    fn damping_ratio_near(model: &DrivelineModel, frequency_hz: f64) -> f64 {
        let n = model.dof_count();
        let scale: Vec<f64> = (0..n).map(|i| 1.0 / model.mass(i).sqrt()).collect();
        let (k, c) = (model.stiffness_matrix(), model.damping_matrix());
        let a = DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => 0.0,
            (true, false) => f64::from(u8::from(j - n == i)),
            (false, true) => -k[(i - n, j)] * scale[i - n] * scale[j],
            (false, false) => -c[(i - n, j - n)] * scale[i - n] * scale[j - n],
        });
        let distance = |l: &nalgebra::Complex<f64>| (l.norm() / TAU - frequency_hz).abs();
        let nearest = a
            .complex_eigenvalues()
            .iter()
            .filter(|l| l.im > 0.0)
            .min_by(|a, b| distance(a).total_cmp(&distance(b)))
            .copied()
            .unwrap();
        -nearest.re / nearest.norm()
    }

    #[test]
    fn the_torsional_equivalent_mass_gives_the_mesh_mode_the_stated_damping_ratio() {
        let xi = 0.07;
        let with = |mass| Shao2022Parameters {
            mesh_damping_mass: mass,
            ..Shao2022Parameters::default()
        };
        let (torsional, translational) = (
            with(DampingMass::Torsional),
            with(DampingMass::Translational),
        );
        // The teeth's own damping: the gears' centres held and the clutch and coupling without
        // dampers, so that only the mesh damps gear 2 turning against gear 4.
        let teeth_only = |p: &Shao2022Parameters| {
            let p = Shao2022Parameters {
                support: Support {
                    lateral_stiffness_n_per_m: 1e14,
                    vertical_stiffness_n_per_m: 1e14,
                    lateral_damping_n_s_per_m: 0.0,
                    vertical_damping_n_s_per_m: 0.0,
                },
                clutch_damping_nm_s_per_rad: 0.0,
                coupling_damping_nm_s_per_rad: 0.0,
                ..p.clone()
            };
            DrivelineModel::new(p.reduced()).unwrap()
        };
        // The held network's mesh mode: the one in which gears 2 and 4 turn the most.
        let mesh_mode_damping = |model: &DrivelineModel| {
            let gears = |m: &&NaturalMode| m.energy_shares[1] + m.energy_shares[2];
            let modes = NaturalModes::of(model).modes;
            let mode = modes
                .iter()
                .max_by(|a, b| gears(a).total_cmp(&gears(b)))
                .unwrap();
            damping_ratio_near(model, mode.frequency_hz)
        };
        // c = 2ξ·√(k·Je) and ζ = c/(2·√(k·Je)): ξ itself, but for what the clutch's spring
        // changes of the mode: 2e4 N·m/rad on gear 2 against the teeth's k·rb2² = 1.7e6, 1 %.
        let zeta = mesh_mode_damping(&teeth_only(&torsional));
        assert!((zeta / xi - 1.0).abs() < 1e-2, "{zeta}");
        // The gear masses, 2.1 times the torsional equivalent mass here, give ξ·√(mt/mτ).
        let model = teeth_only(&translational);
        let d = model.driveline();
        let (g2, g4) = (
            d.bodies[1].gear.as_ref().unwrap(),
            d.bodies[2].gear.as_ref().unwrap(),
        );
        let (j2, j4) = (d.bodies[1].inertia_kg_m2, d.bodies[2].inertia_kg_m2);
        let (rb2, rb4) = (g2.geometry.base_radius_m(), g4.geometry.base_radius_m());
        let m_torsional = j2 * j4 / (j2 * rb4 * rb4 + j4 * rb2 * rb2);
        let m_translational = g2.mass_kg * g4.mass_kg / (g2.mass_kg + g4.mass_kg);
        let expected = xi * (m_translational / m_torsional).sqrt();
        let zeta = mesh_mode_damping(&model);
        assert!((zeta / expected - 1.0).abs() < 1e-2, "{zeta} vs {expected}");
        // In the whole network the mesh mode, its highest, moves the supports and gear 2's
        // clutch too, whose dampers add to the teeth's: 0.155 with the torsional mass, 0.214
        // with the gear masses.
        let whole = |p: &Shao2022Parameters| {
            let model = DrivelineModel::new(p.reduced()).unwrap();
            let mode = NaturalModes::of(&model).modes.pop().unwrap();
            damping_ratio_near(&model, mode.frequency_hz)
        };
        let (torsional, translational) = (whole(&torsional), whole(&translational));
        assert!((torsional - 0.155).abs() < 5e-3, "{torsional}");
        assert!((translational - 0.214).abs() < 5e-3, "{translational}");
    }

    #[test]
    fn crossings_are_where_an_order_meets_a_frequency_below_the_speed_asked() {
        let modes = [
            NaturalMode {
                frequency_hz: 100.0,
                energy_shares: vec![1.0],
            },
            NaturalMode {
                frequency_hz: 1000.0,
                energy_shares: vec![1.0],
            },
        ];
        let orders = [
            ExcitationOrder {
                name: "firing order 3".into(),
                order: 3.0,
            },
            ExcitationOrder {
                name: "mesh".into(),
                order: 22.0,
            },
        ];
        let c = crossings(&modes, &orders, 2200.0);
        // 100 Hz: order 22 at 272.7 r/min, order 3 at 2000; 1000 Hz: order 22 at 2727 (beyond).
        let rpm: Vec<f64> = c.iter().map(|c| c.engine_speed_rpm).collect();
        assert_eq!(c.len(), 2);
        assert!((rpm[0] - 6000.0 / 22.0).abs() < 1e-9 && (rpm[1] - 2000.0).abs() < 1e-9);
        assert_eq!((c[1].order, c[1].mode), (0, 0));
    }
}
