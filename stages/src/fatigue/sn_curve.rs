//! S-N curves of gear teeth and Palmgren-Miner damage: a piecewise power law N = N_i·(S_i/S)^k_i
//! down to the knee (N_D, S_D), what a [`MinerRule`] makes of the stresses below it, the damage of counted
//! cycles, and the safety factor on stress that makes a required life come out at damage 1
//! ([`safety_factor`], over one curve or over the drive modes of a duty cycle, each with its own).
//! Stresses are the ranges of pulsating (0 → σ) cycles, as ISO 6336 rates gear teeth.
//! [`DamageScatter`] turns a computed damage into a probability of failure.

use crate::fatigue::vocabulary::MinerRule;
use crate::parameter::{positive, InvalidParameter};
use statrs::distribution::{ContinuousCDF, Normal};

/// The parts of an S-N curve's points that its validation names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SnCurveField {
    /// The list of points as a whole.
    Points,
    /// The cycles of point i.
    Cycles(usize),
    /// The stress of point i.
    Stress(usize),
}

impl std::fmt::Display for SnCurveField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SnCurveField::Points => f.write_str("points"),
            SnCurveField::Cycles(i) => write!(f, "points[{i}].cycles"),
            SnCurveField::Stress(i) => write!(f, "points[{i}].stress"),
        }
    }
}

/// A bad S-N curve: which point's cycles or stress, and what is wrong.
pub type SnCurveError = InvalidParameter<SnCurveField>;

/// A piecewise power-law S-N curve through points (N_i, S_i), cycles rising and stress falling:
/// the first is the static point (the curve's upper end), the last the knee (N_D, S_D), below which
/// the [`MinerRule`] decides, with the slope of the last segment. The last segment may be flat
/// (ISO 6336's long-life line under optimum conditions: the strength holds to 10¹⁰ cycles); its
/// slope is then infinite, and no rule finds damage below it.
#[derive(Debug, Clone, PartialEq)]
pub struct SnCurve {
    /// (cycles, stress range \[Pa\]) of every point.
    points: Vec<(f64, f64)>,
    /// Slope k of each segment, N ∝ S^−k; infinite for a flat last segment.
    slopes: Vec<f64>,
}

impl SnCurve {
    /// The curve through `points`, (cycles, stress range \[Pa\]): at least two, cycles strictly
    /// rising, stresses strictly falling (the last segment may keep its stress), all finite and
    /// positive.
    pub fn new(points: Vec<(f64, f64)>) -> Result<Self, SnCurveError> {
        let bad = |field, reason: String| Err(SnCurveError::new(field, reason));
        if points.len() < 2 {
            return bad(
                SnCurveField::Points,
                format!(
                    "expected at least two points (static point and knee), got {}",
                    points.len()
                ),
            );
        }
        for (i, &(n, s)) in points.iter().enumerate() {
            positive(SnCurveField::Cycles(i), n)?;
            positive(SnCurveField::Stress(i), s)?;
            if i > 0 {
                let (n0, s0) = points[i - 1];
                if n <= n0 {
                    return bad(
                        SnCurveField::Cycles(i),
                        format!("cycles must rise from point to point: {n} after {n0}"),
                    );
                }
                let flat_end = i == points.len() - 1 && i >= 2 && s == s0;
                if s >= s0 && !flat_end {
                    return bad(
                        SnCurveField::Stress(i),
                        format!("stress must fall from point to point: {s} after {s0}"),
                    );
                }
            }
        }
        let slopes = points
            .windows(2)
            .map(|w| (w[1].0 / w[0].0).ln() / (w[0].1 / w[1].1).ln())
            .collect();
        Ok(Self { points, slopes })
    }

    /// Tooth-root bending of case-carburized 18CrNiMo7-6 (ISO 6336-5, quality MQ): σFlim = 430 MPa
    /// with the stress correction factor YST = 2 gives σFE = 860 MPa at the knee, 3e6 cycles; the
    /// life factor YNT rises to 2.5 at 1e3 cycles and stays there below (ISO 6336-3 life-factor
    /// table, the line of case-hardened steels Eh, IF: 2.5 static up to 1e3, 1.0 from 3e6).
    /// Slope k = lg(3e6/1e3)/lg 2.5 = 8.74. The strength factors of a gear (YδrelT, YRrelT, YX)
    /// are not in it: [`crate::fatigue::rating`] lays them over it.
    pub fn bending_18crnimo7_6() -> Self {
        let knee = 430e6 * 2.0;
        Self::new(vec![(1e3, 2.5 * knee), (3e6, knee)]).expect("a valid curve")
    }

    /// Flank contact of case-carburized 18CrNiMo7-6 (ISO 6336-5, MQ): σHlim = 1500 MPa at the knee,
    /// 5e7 cycles; the life factor ZNT rises to 1.6 at 1e5 cycles (ISO 6336-2 life-factor table,
    /// the line of St, V, GGG, GTS, Eh and IF when no pitting is permitted; the line that allows
    /// some pitting runs 1.6 at 6e5 to 1.0 at 1e9). Slope k = lg(5e7/1e5)/lg 1.6 = 13.2. The
    /// strength factors of a pair (ZL, ZV, ZR, ZW, ZX) are laid over it by [`crate::fatigue::rating`].
    pub fn contact_18crnimo7_6() -> Self {
        Self::new(vec![(1e5, 1.6 * 1500e6), (5e7, 1500e6)]).expect("a valid curve")
    }

    /// The points (cycles, stress range \[Pa\]), the knee last.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// The knee (N_D, S_D): the last point.
    pub fn knee(&self) -> (f64, f64) {
        *self.points.last().expect("at least two points")
    }

    /// Slope k of the last segment, which continues below the knee (infinite for a flat one).
    pub fn knee_slope(&self) -> f64 {
        *self.slopes.last().expect("at least one segment")
    }

    /// The stress range the curve gives at `cycles` \[Pa\]: the static stress before the first
    /// point, the knee stress after the last (the strength the curve's points define; what the
    /// Miner rule makes of lower stresses is not a strength).
    pub fn stress_at(&self, cycles: f64) -> f64 {
        let (first, last) = (self.points[0], self.knee());
        if cycles <= first.0 {
            return first.1;
        }
        if cycles >= last.0 {
            return last.1;
        }
        let i = self
            .points
            .windows(2)
            .position(|w| cycles <= w[1].0)
            .expect("between the first and the last point");
        let (n, s) = self.points[i];
        s * (n / cycles).powf(1.0 / self.slopes[i])
    }

    /// Cycles to failure at stress range `stress_pa` under `rule`; infinite when the range does no
    /// damage. Above the static strength ISO 6336 allows no stress at all; the first segment is
    /// extended there, and [`SnCurve::exceeds_static`] says when a stress is in that range.
    pub fn cycles_to_failure(&self, stress_pa: f64, rule: MinerRule) -> f64 {
        if stress_pa <= 0.0 {
            return f64::INFINITY;
        }
        let (knee_cycles, knee_stress) = self.knee();
        if stress_pa >= knee_stress {
            // The segment whose lower stress is at or below the stress (the first if above all).
            let i = self
                .points
                .windows(2)
                .position(|w| stress_pa >= w[1].1)
                .expect("at or above the knee");
            let (n, s) = self.points[i];
            return n * (s / stress_pa).powf(self.slopes[i]);
        }
        match rule {
            MinerRule::Original => f64::INFINITY,
            rule => {
                knee_cycles
                    * (knee_stress / stress_pa).powf(rule.slope_below_knee(self.knee_slope()))
            }
        }
    }

    /// Whether `stress_pa` is above the static strength, where the tooth would break at once.
    pub fn exceeds_static(&self, stress_pa: f64) -> bool {
        stress_pa > self.points[0].1
    }

    /// Palmgren-Miner damage of `cycles`, each `(stress range [Pa], count)`.
    pub fn damage(&self, cycles: impl IntoIterator<Item = (f64, f64)>, rule: MinerRule) -> f64 {
        cycles
            .into_iter()
            .map(|(s, n)| n / self.cycles_to_failure(s, rule))
            // A fold from +0: an empty sum of floats is −0, whose reciprocal life is −∞.
            .fold(0.0, |total, d| total + d)
    }

    /// The safety factor on stress S_F of `cycles` repeated `repetitions` times on this curve
    /// alone; see [`safety_factor`].
    pub fn safety_factor(
        &self,
        cycles: &[(f64, f64)],
        rule: MinerRule,
        repetitions: f64,
    ) -> Option<f64> {
        safety_factor(
            &[SpectrumOnCurve {
                curve: self,
                cycles,
                repetitions,
            }],
            rule,
        )
    }
}

/// A stress spectrum rated on one curve, repeated a number of times: one drive mode of a duty
/// cycle, whose permissible curve depends on the mode (ISO 6336-2's velocity factor does).
#[derive(Debug, Clone, Copy)]
pub struct SpectrumOnCurve<'a> {
    /// The curve the spectrum is rated on.
    pub curve: &'a SnCurve,
    /// (stress range \[Pa\], count) of each cycle.
    pub cycles: &'a [(f64, f64)],
    /// How many times the spectrum is repeated (the hours it stands for, over its own hours).
    pub repetitions: f64,
}

/// The safety factor on stress S_F, as ISO 6336 means it (greater than 1 is safe): multiplying
/// every stress range of every part by S_F makes the summed damage exactly 1 (for a required life,
/// each part repeated as often as the required life's hours hold its own). Solved on ln D against
/// ln S_F, which is straight on each power-law segment, by regula falsi (Illinois) inside a
/// bracket, to 1e-13 in ln D or 1e-12 in ln S_F; `None` when no stress does damage (every range
/// below an endurance limit, or none at all).
pub fn safety_factor(parts: &[SpectrumOnCurve], rule: MinerRule) -> Option<f64> {
    let damage_at = |factor: f64| {
        parts.iter().fold(0.0, |total, p| {
            total
                + p.repetitions
                    * p.curve
                        .damage(p.cycles.iter().map(|&(s, n)| (s * factor, n)), rule)
        })
    };
    // Damage grows with the factor. Start from the root of the last segment's power law,
    // D(f) = f^k·D(1), exact when every range is on that segment, and widen by halves and
    // doublings until the root is bracketed.
    let knee_slope = parts
        .iter()
        .map(|p| p.curve.knee_slope())
        .fold(f64::INFINITY, f64::min);
    let at_one = damage_at(1.0);
    let guess = if at_one > 0.0 && at_one.is_finite() && knee_slope.is_finite() {
        at_one.powf(-1.0 / knee_slope)
    } else {
        1.0
    };
    let (mut low, mut high) = (guess / 1.02, guess * 1.02);
    let mut at_low = damage_at(low);
    for _ in 0..256 {
        if at_low <= 1.0 {
            break;
        }
        low /= 2.0;
        at_low = damage_at(low);
    }
    let mut at_high = damage_at(high);
    for _ in 0..256 {
        if at_high >= 1.0 {
            break;
        }
        high *= 2.0;
        at_high = damage_at(high);
    }
    if at_low > 1.0 || at_high < 1.0 {
        return None;
    }
    // g(x) = −ln D(e^x): positive at a, at most zero at b; +∞ where no range does damage.
    let g = |x: f64| -damage_at(x.exp()).ln();
    let (mut a, mut b) = (low.ln(), high.ln());
    let (mut ga, mut gb) = (-at_low.ln(), -at_high.ln());
    let mut kept = 0i8;
    for _ in 0..200 {
        if b - a <= 1e-12 {
            break;
        }
        let secant = b - gb * (b - a) / (gb - ga);
        let x = if ga.is_finite() && gb.is_finite() && secant > a && secant < b {
            secant
        } else {
            0.5 * (a + b)
        };
        let gx = g(x);
        if gx.abs() < 1e-13 {
            return Some(x.exp());
        }
        // Illinois: when one end has stayed twice, halve its value so it moves too.
        if gx > 0.0 {
            a = x;
            ga = gx;
            if kept == 1 {
                gb *= 0.5;
            }
            kept = 1;
        } else {
            b = x;
            gb = gx;
            if kept == -1 {
                ga *= 0.5;
            }
            kept = -1;
        }
    }
    Some((0.5 * (a + b)).exp())
}

crate::vocabulary! {
    /// The figures a [`DamageScatter`] is made from.
    pub enum ScatterField ("scatter field") {
        /// The life scatter T_N = N(10 %)/N(90 %).
        LifeScatterRatio = "life_scatter_ratio",
        /// The failure probability the S-N curve stands for.
        CurveProbability = "curve_probability",
    }
}

/// Scatter of the damage at failure, log-normal: a computed damage D fails with probability
/// P = Φ(ln D / s + Φ⁻¹(p_curve)), where s is the standard deviation of ln(life) and p_curve the
/// failure probability the S-N curve stands for (ISO 6336-5 material values: 1 %), so that D = 1
/// fails with probability p_curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamageScatter {
    /// Standard deviation s of ln(life) (and of ln(damage at failure)).
    log_std: f64,
    /// Φ⁻¹(p_curve).
    curve_quantile: f64,
}

impl DamageScatter {
    /// From the life scatter T_N = N(10 %)/N(90 %) (greater than 1) and the curve's failure
    /// probability (between 0 and 1): s = ln T_N / (2·Φ⁻¹(0.9)).
    pub fn new(
        life_scatter_ratio: f64,
        curve_probability: f64,
    ) -> Result<Self, InvalidParameter<ScatterField>> {
        if !(life_scatter_ratio.is_finite() && life_scatter_ratio > 1.0) {
            return Err(InvalidParameter::new(
                ScatterField::LifeScatterRatio,
                format!(
                    "life scatter N10/N90: expected a number greater than 1, got {life_scatter_ratio}"
                ),
            ));
        }
        if !(curve_probability > 0.0 && curve_probability < 1.0) {
            return Err(InvalidParameter::new(
                ScatterField::CurveProbability,
                format!(
                    "failure probability of the S-N curve: expected between 0 and 1, got {curve_probability}"
                ),
            ));
        }
        let z = Normal::standard();
        Ok(Self {
            log_std: life_scatter_ratio.ln() / (2.0 * z.inverse_cdf(0.9)),
            curve_quantile: z.inverse_cdf(curve_probability),
        })
    }

    /// Probability that a tooth with computed damage `damage` has failed.
    pub fn failure_probability(&self, damage: f64) -> f64 {
        if damage <= 0.0 {
            return 0.0;
        }
        Normal::standard().cdf(damage.ln() / self.log_std + self.curve_quantile)
    }

    /// The computed damage at which the failure probability is `probability`.
    pub fn damage_at(&self, probability: f64) -> f64 {
        (self.log_std * (Normal::standard().inverse_cdf(probability) - self.curve_quantile)).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_scatter_puts_the_curve_at_its_probability_and_spans_the_life_ratio() {
        let scatter = DamageScatter::new(3.0, 0.01).unwrap();
        // D = 1 on a 1 % curve fails with probability 1 %.
        assert_relative_eq!(scatter.failure_probability(1.0), 0.01, max_relative = 1e-9);
        // The damages at 90 % and 10 % failure probability are T_N = 3 apart.
        assert_relative_eq!(
            scatter.damage_at(0.9) / scatter.damage_at(0.1),
            3.0,
            max_relative = 1e-9
        );
        assert_relative_eq!(
            scatter.failure_probability(scatter.damage_at(0.5)),
            0.5,
            max_relative = 1e-9
        );
        assert_eq!(scatter.failure_probability(0.0), 0.0);
        let field = |t, p| DamageScatter::new(t, p).unwrap_err().field;
        assert_eq!(field(1.0, 0.01), ScatterField::LifeScatterRatio);
        assert_eq!(field(3.0, 1.0), ScatterField::CurveProbability);
    }

    #[test]
    fn the_preset_curves_have_the_iso_slopes_and_knees() {
        let b = SnCurve::bending_18crnimo7_6();
        assert_relative_eq!(b.knee_slope(), 8.738, max_relative = 1e-3);
        assert_relative_eq!(
            b.cycles_to_failure(860e6, MinerRule::Original),
            3e6,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            b.cycles_to_failure(2150e6, MinerRule::Original),
            1e3,
            max_relative = 1e-9
        );
        let c = SnCurve::contact_18crnimo7_6();
        assert_relative_eq!(c.knee_slope(), 13.22, max_relative = 1e-3);
        assert_relative_eq!(
            c.cycles_to_failure(2400e6, MinerRule::Original),
            1e5,
            max_relative = 1e-9
        );
    }

    #[test]
    fn a_curve_with_two_knees_is_continuous_and_keeps_each_slope() {
        let c = SnCurve::new(vec![(1e3, 2000e6), (1e6, 1000e6), (1e8, 800e6)]).unwrap();
        // At the middle point both segments give its cycles.
        assert_relative_eq!(
            c.cycles_to_failure(1000e6, MinerRule::Original),
            1e6,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            c.cycles_to_failure(1000e6 * (1.0 + 1e-9), MinerRule::Original),
            1e6,
            max_relative = 1e-7
        );
        // First segment: k = 3 / lg 2 = 9.97; last: k = 2 / lg 1.25 = 20.6.
        let k1 = 3.0 / 2f64.log10();
        assert_relative_eq!(
            c.cycles_to_failure(1414e6, MinerRule::Original),
            1e3 * (2000.0 / 1414.0f64).powf(k1),
            max_relative = 1e-12
        );
        assert_relative_eq!(c.knee_slope(), 2.0 / 1.25f64.log10(), max_relative = 1e-12);
        // One case of every rule.
        for (points, field) in [
            (vec![(1e3, 2000e6)], SnCurveField::Points),
            (
                vec![(f64::NAN, 2000e6), (1e6, 1000e6)],
                SnCurveField::Cycles(0),
            ),
            (vec![(1e3, -1.0), (1e6, 1000e6)], SnCurveField::Stress(0)),
            (vec![(1e3, 2000e6), (1e3, 1000e6)], SnCurveField::Cycles(1)),
            (vec![(1e3, 2000e6), (1e6, 2000e6)], SnCurveField::Stress(1)),
        ] {
            assert_eq!(SnCurve::new(points).unwrap_err().field, field);
        }
    }

    #[test]
    fn the_miner_rules_differ_only_below_the_knee() {
        let c = SnCurve::bending_18crnimo7_6();
        let above = 1000e6;
        let n = c.cycles_to_failure(above, MinerRule::Original);
        for rule in [MinerRule::Elementary, MinerRule::Haibach] {
            assert_eq!(c.cycles_to_failure(above, rule), n);
        }
        let below = 0.5 * c.knee().1;
        assert!(c
            .cycles_to_failure(below, MinerRule::Original)
            .is_infinite());
        assert!(c.exceeds_static(2200e6) && !c.exceeds_static(2100e6));
        // Half the knee stress: 2^k and 2^(2k − 1) times the knee cycles.
        assert_relative_eq!(
            c.cycles_to_failure(below, MinerRule::Elementary),
            3e6 * 2f64.powf(c.knee_slope()),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            c.cycles_to_failure(below, MinerRule::Haibach),
            3e6 * 2f64.powf(2.0 * c.knee_slope() - 1.0),
            max_relative = 1e-12
        );
    }

    #[test]
    fn a_counted_constant_amplitude_signal_gives_n_over_n_of_s_for_every_rule() {
        use crate::fatigue::rainflow::count_cycles;
        use crate::fatigue::vocabulary::{RainflowMethod, ResiduePolicy};
        let c = SnCurve::bending_18crnimo7_6();
        let n = 1000;
        for stress in [1200e6, 0.7 * c.knee().1] {
            // Pulsating 0 → S → 0, n times: n − 1 closed cycles and two residue halves.
            let signal: Vec<f64> = (0..=2 * n)
                .map(|i| if i % 2 == 1 { stress } else { 0.0 })
                .collect();
            let counted =
                count_cycles(&signal, RainflowMethod::FourPoint, 0.0, ResiduePolicy::Half);
            assert_eq!(
                counted.cycles.iter().map(|x| x.count).sum::<f64>(),
                n as f64
            );
            for rule in [
                MinerRule::Original,
                MinerRule::Elementary,
                MinerRule::Haibach,
            ] {
                let d = c.damage(counted.cycles.iter().map(|x| (x.range, x.count)), rule);
                let exact = n as f64 / c.cycles_to_failure(stress, rule);
                // 1e-12: the sum of 1001 terms against one division.
                assert!(
                    (d - exact).abs() <= 1e-12 * exact.max(f64::MIN_POSITIVE),
                    "{rule:?} {stress}: {d} vs {exact}"
                );
            }
        }
    }

    #[test]
    fn the_safety_factor_matches_the_closed_form_of_one_level() {
        // One level above the knee: D = r·n·(S·S_F)^k/(N_D·S_D^k) = 1 gives
        // S_F = (N_D·S_D^k/(r·n))^(1/k)/S.
        let c = SnCurve::bending_18crnimo7_6();
        let (s, n, r) = (1200e6, 1000.0, 500.0);
        let exact =
            (c.knee().0 * c.knee().1.powf(c.knee_slope()) / (r * n)).powf(1.0 / c.knee_slope()) / s;
        let solved = c
            .safety_factor(&[(s, n)], MinerRule::Elementary, r)
            .unwrap();
        assert_relative_eq!(solved, exact, max_relative = 1e-10);
        // At S_F the damage is 1.
        let d = r * c.damage([(s * solved, n)], MinerRule::Elementary);
        assert_relative_eq!(d, 1.0, max_relative = 1e-9);
        // Nothing above an endurance limit can fail under Miner's original rule.
        assert!(c.safety_factor(&[], MinerRule::Original, r).is_none());
    }
}
