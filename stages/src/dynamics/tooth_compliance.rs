//! The compliance of one tooth loaded at one point of its flank by the potential energy method
//! (Yang & Lin 1987, Tian 2004): bending, shear and axial compression of the tooth as a cantilever
//! on its root circle, with the root segment below the base circle, the fillet-foundation
//! compliance of Sainsot et al. (2004), and the Hertzian contact compliance of a pair. What a pair
//! of teeth makes of them is [`crate::dynamics::mesh_stiffness`]'s.

use crate::dynamics::gear::{GearGeometry, GearMaterial};

/// Shear correction factor of a rectangular section in the shear energy (Tian 2004).
const SHEAR_CORRECTION: f64 = 1.2;

/// Simpson intervals per tooth segment. The integrands are smooth: the 22/41 pair's mesh stiffness
/// changes by 5e-7 from 64 to 256 intervals (and by 7e-6 from 32 to 64), and the tabulation is a
/// sizeable part of a drive mode's set-up.
const SIMPSON_INTERVALS: usize = 64;

/// The compliances of one tooth loaded at one point of its flank, each in m/N per unit face width
/// already divided out (that is, for the gear's face width).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothCompliance {
    /// 1/kb, bending of the tooth as a variable-section cantilever \[m/N\].
    pub bending_m_per_n: f64,
    /// 1/ks, shear \[m/N\].
    pub shear_m_per_n: f64,
    /// 1/ka, axial compression \[m/N\].
    pub axial_m_per_n: f64,
    /// 1/kf, deflection of the fillet and gear body (Sainsot et al. 2004) \[m/N\].
    pub fillet_foundation_m_per_n: f64,
}

impl ToothCompliance {
    /// The sum of the four compliances \[m/N\].
    pub fn total_m_per_n(&self) -> f64 {
        self.bending_m_per_n
            + self.shear_m_per_n
            + self.axial_m_per_n
            + self.fillet_foundation_m_per_n
    }
}

/// Where on a tooth the contact force acts and at what angle, in the tooth's own frame: x along the
/// tooth centre line from the gear centre, h across it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothLoadPoint {
    /// Position of the contact point along the centre line \[m\].
    pub x_m: f64,
    /// Half-thickness offset of the contact point from the centre line \[m\].
    pub h_m: f64,
    /// Load angle β between the force and the normal to the centre line \[rad\].
    pub load_angle_rad: f64,
}

impl ToothLoadPoint {
    /// The load point at contact radius `radius_m` on the involute of `gear`:
    /// β = α_R − ψ(R), with α_R = arccos(rb/R).
    pub fn on_involute(gear: &GearGeometry, radius_m: f64) -> Self {
        let psi = gear.half_tooth_angle_rad(radius_m);
        let alpha = (gear.base_radius_m() / radius_m).acos();
        Self {
            x_m: radius_m * psi.cos(),
            h_m: radius_m * psi.sin(),
            load_angle_rad: alpha - psi,
        }
    }
}

/// Hertzian contact compliance of a pair, 1/kh = 4(1 − ν²)/(π·E·b) (Yang & Sun 1985), \[m/N\].
pub fn hertz_compliance_m_per_n(material: &GearMaterial, face_width_m: f64) -> f64 {
    4.0 * (1.0 - material.poisson_ratio.powi(2))
        / (std::f64::consts::PI * material.youngs_modulus_pa * face_width_m)
}

/// The bending, shear and axial energy integrands of the cantilever tooth for a unit force,
/// per unit length dx at a section of half-thickness `h_m` and position `x_m`.
fn beam_energy_densities(
    material: &GearMaterial,
    width_m: f64,
    load: &ToothLoadPoint,
    x_m: f64,
    h_m: f64,
) -> [f64; 3] {
    let (sb, cb) = load.load_angle_rad.sin_cos();
    let e = material.youngs_modulus_pa;
    let area = 2.0 * h_m * width_m;
    let second_moment = 2.0 * h_m.powi(3) * width_m / 3.0;
    let moment = cb * (load.x_m - x_m) - sb * load.h_m;
    [
        moment * moment / (e * second_moment),
        SHEAR_CORRECTION * cb * cb / (material.shear_modulus_pa() * area),
        sb * sb / (e * area),
    ]
}

/// Simpson's rule for N integrands at once over \[a, b\] in `n` (even) intervals.
pub(crate) fn simpson<const N: usize>(
    a: f64,
    b: f64,
    n: usize,
    f: impl Fn(f64) -> [f64; N],
) -> [f64; N] {
    let step = (b - a) / n as f64;
    let mut sum = [0.0; N];
    for i in 0..=n {
        let weight = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let v = f(a + step * i as f64);
        for (s, vi) in sum.iter_mut().zip(v) {
            *s += weight * vi;
        }
    }
    sum.map(|s| s * step / 3.0)
}

/// Sainsot, Velex & Duverger (2004), Table 1: coefficients A..F of L*, M*, P*, Q* in
/// X*(hfi, θf) = A/θf² + B·hfi² + C·hfi/θf + D/θf + E·hfi + F.
const SAINSOT_COEFFICIENTS: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// The compliance model of one gear's teeth: the tooth is a cantilever on the root circle,
/// involute above the base circle and, where the root circle lies inside the base circle, a
/// straight segment of the base-circle thickness below it (the usual simplification of the
/// trochoidal fillet, Chen & Shao 2011).
#[derive(Debug, Clone)]
pub struct ToothModel {
    gear: GearGeometry,
    material: GearMaterial,
}

impl ToothModel {
    /// The tooth model of `gear` in `material`.
    pub fn new(gear: GearGeometry, material: GearMaterial) -> Self {
        Self { gear, material }
    }

    /// Half angle θf of the tooth at the root circle \[rad\].
    pub fn root_half_angle_rad(&self) -> f64 {
        let g = &self.gear;
        if g.has_root_segment() {
            let hb = g.base_radius_m() * g.base_half_tooth_angle_rad().sin();
            (hb / g.root_radius_m()).asin()
        } else {
            g.half_tooth_angle_rad(g.root_radius_m())
        }
    }

    /// The compliances of the tooth loaded at contact radius `radius_m`.
    pub fn compliance_at(&self, radius_m: f64) -> ToothCompliance {
        let g = &self.gear;
        let load = ToothLoadPoint::on_involute(g, radius_m);
        let (rb, rf, b) = (g.base_radius_m(), g.root_radius_m(), g.face_width_m);
        let psi_b = g.base_half_tooth_angle_rad();

        // Involute part, parametrised by the roll length t = sqrt(R² − rb²), in which x(t) and
        // h(t) are smooth down to the base circle.
        let involute_start_m = rf.max(rb);
        let t0 = (involute_start_m.powi(2) - rb * rb).max(0.0).sqrt();
        let tc = (radius_m * radius_m - rb * rb).max(0.0).sqrt();
        let involute = simpson(t0, tc, SIMPSON_INTERVALS, |t| {
            let r = rb.hypot(t);
            let psi = psi_b - (t / rb - (t / rb).atan());
            let (sp, cp) = psi.sin_cos();
            let dx_dt = t / r * cp + sp * t * t / (rb * r);
            beam_energy_densities(&self.material, b, &load, r * cp, r * sp).map(|d| d * dx_dt)
        });

        let root = if g.has_root_segment() {
            let hb = rb * psi_b.sin();
            let x_root = (rf * rf - hb * hb).sqrt();
            let x_base = rb * psi_b.cos();
            simpson(x_root, x_base, SIMPSON_INTERVALS, |x| {
                beam_energy_densities(&self.material, b, &load, x, hb)
            })
        } else {
            [0.0; 3]
        };

        ToothCompliance {
            bending_m_per_n: involute[0] + root[0],
            shear_m_per_n: involute[1] + root[1],
            axial_m_per_n: involute[2] + root[2],
            fillet_foundation_m_per_n: self.fillet_foundation_compliance(&load),
        }
    }

    /// Sainsot et al. (2004), Eq. (5): 1/kf = cos²β/(E·b)·[L*(uf/Sf)² + M*(uf/Sf) + P*(1 + Q*·tan²β)],
    /// with uf the distance from the root circle to where the force line crosses the centre line,
    /// Sf = 2·rf·θf the root thickness and hfi = rf/r_bore.
    fn fillet_foundation_compliance(&self, load: &ToothLoadPoint) -> f64 {
        let g = &self.gear;
        let rf = g.root_radius_m();
        let theta_f = self.root_half_angle_rad();
        let hfi = rf / g.bore_radius_m;
        let [l, m, p, q] = SAINSOT_COEFFICIENTS.map(|[a, b, c, d, e, f]| {
            a / (theta_f * theta_f) + b * hfi * hfi + c * hfi / theta_f + d / theta_f + e * hfi + f
        });
        let beta = load.load_angle_rad;
        let uf = load.x_m - load.h_m * beta.tan() - rf * theta_f.cos();
        let ratio = uf / (2.0 * rf * theta_f);
        beta.cos().powi(2) / (self.material.youngs_modulus_pa * g.face_width_m)
            * (l * ratio * ratio + m * ratio + p * (1.0 + q * beta.tan().powi(2)))
    }
}
