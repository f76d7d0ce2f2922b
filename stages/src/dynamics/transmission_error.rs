//! The transmission error of a mesh, rb1·θ1 − rb2·θ2 along its line of action: what shaft
//! encoders on its two gears measure. Its peak-to-peak and its first three mesh harmonics
//! ([`TransmissionErrorSummary`]) of the static loaded error over one mesh period and of the
//! simulated one, the harmonics by order tracking on the mesh phase ([`MeshOrderTracker`]).

use std::f64::consts::TAU;

/// Mesh harmonics a summary gives: fm, 2fm and 3fm.
pub const MESH_HARMONICS: usize = 3;

/// Peak-to-peak and mesh harmonics of a transmission error \[m\].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TransmissionErrorSummary {
    /// Largest less smallest value.
    pub peak_to_peak_m: f64,
    /// Amplitude (zero to peak) of the 1st, 2nd and 3rd mesh harmonic.
    pub harmonics_m: [f64; MESH_HARMONICS],
}

/// A streaming order tracker: each sample comes with the mesh phase it was taken at (mesh
/// periods since any origin), and the k-th harmonic is the Fourier coefficient at k cycles per
/// mesh period, Σ (x − x̄)·e^(−i2πkφ) over the samples. Tracking the phase rather than a
/// frequency keeps each harmonic in its bin while the speed varies, and a harmonic above the
/// sample rate's Nyquist frequency is still measured, the sample and its reference aliasing
/// alike, unless another component of the signal aliases onto it. The mean is taken out: a
/// transmission error's mean (the static deflection, tens of µm) would otherwise leak into a
/// harmonic whose alias falls near zero frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshOrderTracker {
    count: u64,
    /// Σ x.
    sum: f64,
    /// Σ x·cos(2πkφ) and Σ x·sin(2πkφ), k = 1…3.
    sums: [[f64; 2]; MESH_HARMONICS],
    /// Σ cos(2πkφ) and Σ sin(2πkφ): the mean's share of each, taken out at the end.
    references: [[f64; 2]; MESH_HARMONICS],
    min: f64,
    max: f64,
}

impl Default for MeshOrderTracker {
    fn default() -> Self {
        Self {
            count: 0,
            sum: 0.0,
            sums: [[0.0; 2]; MESH_HARMONICS],
            references: [[0.0; 2]; MESH_HARMONICS],
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }
}

impl MeshOrderTracker {
    /// Take in value `x` at mesh phase `phase`.
    pub fn push(&mut self, x: f64, phase: f64) {
        self.count += 1;
        self.sum += x;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        let sums = self.sums.iter_mut().zip(&mut self.references);
        for (k, (sum, reference)) in sums.enumerate() {
            let (sin, cos) = (TAU * (k + 1) as f64 * phase).sin_cos();
            sum[0] += x * cos;
            sum[1] += x * sin;
            reference[0] += cos;
            reference[1] += sin;
        }
    }

    /// The summary; `None` if nothing was pushed. Exact for a whole number of mesh periods
    /// sampled uniformly in phase; over a long record the leakage of a part period is its share
    /// of the record.
    pub fn finish(&self) -> Option<TransmissionErrorSummary> {
        let n = self.count as f64;
        let mean = self.sum / n;
        let mut harmonics_m = [0.0; MESH_HARMONICS];
        let sums = self.sums.iter().zip(&self.references);
        for (h, ([c, s], [rc, rs])) in harmonics_m.iter_mut().zip(sums) {
            *h = 2.0 * (c - mean * rc).hypot(s - mean * rs) / n;
        }
        (self.count > 0).then_some(TransmissionErrorSummary {
            peak_to_peak_m: self.max - self.min,
            harmonics_m,
        })
    }
}

impl TransmissionErrorSummary {
    /// The summary of one mesh period of values at uniformly spaced phases from 0.
    pub fn of_period(values: &[f64]) -> Option<Self> {
        let mut tracker = MeshOrderTracker::default();
        let n = values.len() as f64;
        for (i, &x) in values.iter().enumerate() {
            tracker.push(x, i as f64 / n);
        }
        tracker.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::gear::{pair_22_41, GearMaterial, Relief, ReliefShape};
    use crate::dynamics::mesh_stiffness::{MeshContact, MeshStiffness};

    #[test]
    fn a_period_of_three_harmonics_gives_their_amplitudes_and_its_range() {
        let values: Vec<f64> = (0..1000)
            .map(|i| {
                let phi = i as f64 / 1000.0;
                5.0 + 2.0 * (TAU * phi).cos() + 0.5 * (2.0 * TAU * phi + 1.0).sin()
                    - 0.25 * (3.0 * TAU * phi).cos()
            })
            .collect();
        let s = TransmissionErrorSummary::of_period(&values).unwrap();
        for (got, expected) in s.harmonics_m.iter().zip([2.0, 0.5, 0.25]) {
            // A whole period sampled uniformly: the discrete Fourier sum is exact to rounding.
            assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
        }
        let (min, max) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        assert_eq!(s.peak_to_peak_m, max - min);
    }

    #[test]
    fn order_tracking_keeps_a_harmonic_in_its_bin_while_the_speed_varies_and_above_nyquist() {
        // 2000 mesh periods at a speed swinging by ±20 %, sampled 2.2 times per period: the
        // third harmonic, 1.36 cycles per sample, lies far above the sampling's Nyquist
        // frequency (0.5), yet is measured, since the sample and its reference alias alike.
        // 1e-2: the oscillating terms of the products average out only as the record grows.
        let mut tracker = MeshOrderTracker::default();
        let mut phase = 0.0;
        for n in 0..4400 {
            let speed = 1.0 + 0.2 * (TAU * n as f64 / 97.0).sin();
            phase += speed / 2.2;
            let x = 3.0 * (TAU * phase).cos() + 1.0 * (3.0 * TAU * phase + 0.3).cos();
            tracker.push(x, phase);
        }
        let s = tracker.finish().unwrap();
        assert!((s.harmonics_m[0] - 3.0).abs() < 1e-2, "{:?}", s.harmonics_m);
        assert!(s.harmonics_m[1] < 1e-2, "{:?}", s.harmonics_m);
        assert!((s.harmonics_m[2] - 1.0).abs() < 1e-2, "{:?}", s.harmonics_m);
    }

    #[test]
    fn a_large_mean_does_not_leak_into_a_harmonic_whose_alias_falls_near_zero() {
        // 50 µm of mean and a 7 µm first harmonic, sampled 2.999 times per mesh period: the
        // third harmonic's reference turns by 1e-3 of a cycle per sample, nearly constant over
        // the 1800 samples, so with the mean left in it would read about 2·50·|Σ e^(−i2π3φ)|/N,
        // tens of µm.
        let mut tracker = MeshOrderTracker::default();
        for n in 0..1800 {
            let phase = n as f64 / 2.999;
            tracker.push(50e-6 + 7e-6 * (TAU * phase).cos(), phase);
        }
        let s = tracker.finish().unwrap();
        // The first harmonic to 1e-3 of itself; the absent third below 1e-2 of the first, what
        // the cross terms of the record leave.
        assert!(
            (s.harmonics_m[0] / 7e-6 - 1.0).abs() < 1e-3,
            "{:?}",
            s.harmonics_m
        );
        assert!(s.harmonics_m[2] < 7e-8, "{:?}", s.harmonics_m);
    }

    /// The static loaded transmission error of `pair` over a mesh period under `force_n`, the
    /// deflection that carries the force, at 1024 phases \[m\].
    fn static_error_m(mesh: &MeshStiffness, force_n: f64) -> Vec<f64> {
        (0..1024)
            .map(|i| {
                let phase = i as f64 / 1024.0;
                mesh.contact_at(phase, MeshContact::Loaded { force_n })
                    .deflection_m
            })
            .collect()
    }

    #[test]
    fn a_linear_tip_relief_makes_the_static_error_least_near_its_design_load() {
        // Harris's map (1958): a tip relief that removes, at the tip, what a single pair
        // deflects under a design load, starting at the highest point of single contact (a
        // "long" relief), lets each pair take up and give up its load as the mate's does,
        // so the loaded transmission error is smoothest at that load: its peak-to-peak falls
        // to a minimum there and rises on either side, while the unmodified pair's grows in
        // proportion to the load.
        let material = GearMaterial::default();
        let plain = pair_22_41();
        let design_force_n = 12_632.0;
        // Each tip relieved from the gear's highest point of single contact, by what the pair
        // alone deflects there under the design load: the pinion's at s_A + pb, where single
        // contact ends (phase → 1), the wheel's at s_E − pb, where it begins (phase εα − 1).
        let plain_mesh = MeshStiffness::new(&plain, &material);
        let single = |phase: f64| {
            plain_mesh
                .contact_at(phase, MeshContact::Unloaded)
                .stiffness_n_per_m
        };
        let eps = plain.contact_ratio();
        let amounts_m = [
            design_force_n / single(1.0 - 1e-9),
            design_force_n / single(eps - 1.0 + 1e-9),
        ];
        let mut relieved = plain.clone();
        let start = [
            plain.pinion_contact_radius_m(plain.pinion_outer_single_contact_m()),
            plain.wheel_contact_radius_m(plain.wheel_outer_single_contact_m()),
        ];
        for ((gear, start_radius_m), amount_m) in [&mut relieved.pinion, &mut relieved.wheel]
            .into_iter()
            .zip(start)
            .zip(amounts_m)
        {
            gear.profile.tip = Some(Relief {
                amount_m,
                start_radius_m,
                shape: ReliefShape::Linear,
            });
        }
        let relieved_mesh = MeshStiffness::new(&relieved, &material);
        let loads: Vec<f64> = (1..=50).map(|i| 0.05 * i as f64).collect();
        let peak_to_peak = |mesh: &MeshStiffness, load: f64| {
            TransmissionErrorSummary::of_period(&static_error_m(mesh, load * design_force_n))
                .unwrap()
                .peak_to_peak_m
        };
        let curves: Vec<[f64; 2]> = loads
            .iter()
            .map(|&l| {
                [
                    peak_to_peak(&plain_mesh, l),
                    peak_to_peak(&relieved_mesh, l),
                ]
            })
            .collect();
        let (least, at) = curves
            .iter()
            .zip(&loads)
            .map(|(c, &l)| (c[1], l))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap();
        let plain_at_design = curves[19][0];
        println!(
            "relief {:.1} / {:.1} µm; least {:.2} µm at {at:.2} of the design load; plain {:.2} µm there",
            1e6 * amounts_m[0],
            1e6 * amounts_m[1],
            1e6 * least,
            1e6 * plain_at_design
        );
        for (l, c) in loads.iter().zip(&curves) {
            println!(
                "{l:.2}: plain {:.2} µm, relieved {:.2} µm",
                1e6 * c[0],
                1e6 * c[1]
            );
        }
        assert!(
            (0.8..1.25).contains(&at),
            "least at {at} of the design load"
        );
        assert!(
            least < 0.3 * plain_at_design,
            "{least} vs {plain_at_design}"
        );
        // Away from the design load the relieved pair's error grows again on both sides.
        assert!(curves[4][1] > 2.0 * least && curves[49][1] > 2.0 * least);
        write_harris_map(&loads, &curves, amounts_m.map(|a| 1e6 * a));
    }

    /// The figure of the map in docs/validation.md, held to what the test computes (rewritten with
    /// `PTOLIFE_WRITE_DOCS` set).
    fn write_harris_map(loads: &[f64], curves: &[[f64; 2]], relief_um: [f64; 2]) {
        let (w, h, left, bottom) = (640.0, 380.0, 60.0, 40.0);
        let (x_max, y_max) = (
            2.5,
            1e6 * curves.iter().map(|c| c[0].max(c[1])).fold(0.0, f64::max),
        );
        let y_max = (y_max / 5.0).ceil() * 5.0;
        let x = |l: f64| left + (w - left - 20.0) * l / x_max;
        let y = |um: f64| h - bottom - (h - bottom - 20.0) * um / y_max;
        let mut svg = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
             font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n"
        );
        svg += &format!(
            "<line x1=\"{left}\" y1=\"{0}\" x2=\"{1}\" y2=\"{0}\" stroke=\"black\"/>\n\
             <line x1=\"{left}\" y1=\"20\" x2=\"{left}\" y2=\"{0}\" stroke=\"black\"/>\n",
            h - bottom,
            w - 20.0
        );
        for i in 0..=5 {
            let l = 0.5 * i as f64;
            svg += &format!(
                "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{l:.1}</text>\n",
                x(l),
                h - bottom + 16.0
            );
            let um = y_max * i as f64 / 5.0;
            svg += &format!(
                "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{um:.0}</text>\n",
                left - 6.0,
                y(um) + 4.0
            );
        }
        svg += &format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">mesh force / design force (12.6 kN)</text>\n\
             <text x=\"14\" y=\"{:.1}\" transform=\"rotate(-90 14 {:.1})\" text-anchor=\"middle\">static TE peak-to-peak (µm)</text>\n",
            x(0.5 * x_max),
            h - 6.0,
            0.5 * h,
            0.5 * h
        );
        for (k, (colour, label)) in [
            ("#888888", "unmodified"),
            (
                "#c0392b",
                &*format!(
                    "linear tip relief from each gear's HPSTC, {:.1} µm (pinion) and {:.1} µm (wheel)",
                    relief_um[0], relief_um[1]
                ),
            ),
        ]
        .into_iter()
        .enumerate()
        {
            let points: Vec<String> = loads
                .iter()
                .zip(curves)
                .map(|(&l, c)| format!("{:.1},{:.1}", x(l), y(1e6 * c[k])))
                .collect();
            svg += &format!(
                "<polyline fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\" points=\"{}\"/>\n\
                 <text x=\"{:.1}\" y=\"{:.1}\" fill=\"{colour}\">{label}</text>\n",
                points.join(" "),
                left + 16.0,
                36.0 + 18.0 * k as f64
            );
        }
        svg += "</svg>\n";
        let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/harris-map.svg");
        if std::env::var_os("PTOLIFE_WRITE_DOCS").is_some() {
            std::fs::write(&file, &svg).unwrap();
        } else {
            let written = std::fs::read_to_string(&file).unwrap_or_default();
            assert!(
                written == svg,
                "docs/harris-map.svg is not what the test computes; run it with PTOLIFE_WRITE_DOCS=1"
            );
        }
    }
}
