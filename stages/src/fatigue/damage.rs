//! The `damage` stage ([`rate_gears`]: Palmgren-Miner damage of every tooth on its gear's
//! permissible curve, the worst tooth of each gear, life and safety factor), the combination of
//! drive modes over a duty cycle ([`rate_duty_cycle`]), and which gear limits the design
//! ([`limiting_duty_cycle`]).

use crate::fatigue::histories::{LoadedFlanks, StressHistory};
use crate::fatigue::rating::{FatigueRating, PermissibleCurve};
use crate::fatigue::sn_curve::{safety_factor, SpectrumOnCurve};
use crate::fatigue::tooth_rainflow::ToothCycles;
use crate::fatigue::vocabulary::FailureMode;

/// The damage of one stress history (a gear's root or one flank) over one drive mode: its worst
/// tooth's.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GearDamage {
    /// The history, by its place among the mode's
    /// ([`crate::fatigue::histories::StressHistories::histories`]).
    pub history: usize,
    /// Bending or contact.
    pub failure: FailureMode,
    /// The tooth with the largest damage.
    pub worst_tooth: u32,
    /// Its damage over the analysed duration.
    pub damage: f64,
    /// Its damage per operating hour \[1/h\].
    pub damage_per_hour: f64,
    /// Hours to damage 1, 1/damage_per_hour (infinite without damage) \[h\].
    pub life_hours: f64,
    /// The smallest over the teeth of the safety factor on stress S (the factor on every stress
    /// that makes the damage at the required life exactly 1; above 1 is safe); `None` when no
    /// stress does damage.
    pub safety_factor: Option<f64>,
    /// Share of the worst tooth's damage that comes from the residue.
    pub residue_damage_share: f64,
    /// Share of the worst tooth's damage that comes from stress ranges below the reference (the
    /// knee of the curve): what the long-life line or the Miner rule rates, not the life-factor
    /// line.
    pub below_reference_damage_share: f64,
    /// Cycles counted on the worst tooth (full cycles count 1, half cycles 0.5).
    pub cycles: f64,
    /// Largest stress range on the worst tooth \[Pa\].
    pub max_range_pa: f64,
    /// Whether any tooth saw a range above the curve's static strength.
    pub exceeds_static: bool,
    /// The worst tooth's spectrum, (stress range \[Pa\], count), for the duty cycle.
    pub spectrum: Vec<(f64, f64)>,
    /// The analysed duration \[h\].
    pub duration_h: f64,
}

/// The damage stage: Miner damage of every tooth of every history over an analysed duration of
/// `duration_s`, history `h` in failure mode `failures[h]` on its permissible curve `curves[h]`,
/// reduced to each history's worst tooth, in history order.
pub fn rate_gears(
    cycles: &ToothCycles,
    rating: &FatigueRating,
    failures: &[FailureMode],
    curves: &[PermissibleCurve],
    duration_s: f64,
) -> Vec<GearDamage> {
    let duration_h = duration_s / 3600.0;
    let repetitions = rating.required_life_h / duration_h;
    let mut rows = Vec::new();
    for (history, (&failure, permissible)) in failures.iter().zip(curves).enumerate() {
        let curve = &permissible.curve;
        // (tooth, damage, spectrum) of the worst tooth so far.
        let mut worst: Option<(u32, f64, Spectrum)> = None;
        let mut safety_factor: Option<f64> = None;
        let mut exceeds_static = false;
        for tooth in 0..cycles.teeth(history) {
            let spectrum = cycles.spectrum(history, tooth, false);
            let damage = curve.damage(spectrum.iter().copied(), rating.rule);
            if let Some(s) = curve.safety_factor(&spectrum, rating.rule, repetitions) {
                safety_factor = Some(safety_factor.map_or(s, |m: f64| m.min(s)));
            }
            exceeds_static |= spectrum.iter().any(|&(s, _)| curve.exceeds_static(s));
            if worst.as_ref().is_none_or(|(_, d, _)| damage > *d) {
                worst = Some((tooth, damage, spectrum));
            }
        }
        let (worst_tooth, damage, spectrum) = worst.unwrap_or((0, 0.0, Vec::new()));
        let residue_damage = curve.damage(cycles.spectrum(history, worst_tooth, true), rating.rule);
        let reference_stress = permissible.reference.1;
        let below_reference_damage = curve.damage(
            spectrum
                .iter()
                .copied()
                .filter(|&(s, _)| s < reference_stress),
            rating.rule,
        );
        let share = |part: f64| if damage > 0.0 { part / damage } else { 0.0 };
        let damage_per_hour = damage / duration_h;
        rows.push(GearDamage {
            history,
            failure,
            worst_tooth,
            damage,
            damage_per_hour,
            life_hours: life_of(damage_per_hour),
            safety_factor,
            residue_damage_share: share(residue_damage),
            below_reference_damage_share: share(below_reference_damage),
            cycles: cycles.count(history, worst_tooth),
            max_range_pa: cycles.max_range_pa(history, worst_tooth),
            exceeds_static,
            spectrum,
            duration_h,
        });
    }
    rows
}

/// Hours to damage 1 at `damage_per_hour`: infinite without damage.
pub fn life_of(damage_per_hour: f64) -> f64 {
    if damage_per_hour > 0.0 {
        1.0 / damage_per_hour
    } else {
        f64::INFINITY
    }
}

/// (stress range \[Pa\], count) of each cycle.
type Spectrum = Vec<(f64, f64)>;

/// The damage of one gear in one failure mode over a duty cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DutyCycleDamage {
    /// Hours of the duty cycle in which the gear is loaded \[h\].
    pub hours: f64,
    /// Hours of the whole duty cycle \[h\].
    pub duty_cycle_hours: f64,
    /// Damage over the whole duty cycle, Σ hours_i·damage_per_hour_i.
    pub damage: f64,
    /// Damage per hour of the duty cycle (all its hours, loaded or not) \[1/h\].
    pub damage_per_hour: f64,
    /// Hours of the duty cycle, repeated, to damage 1 \[h\].
    pub life_hours: f64,
    /// Safety factor on stress for damage 1 at the required life over the duty cycle's mix.
    pub safety_factor: Option<f64>,
    /// Probability of failure at the required life, when the rating has a scatter.
    pub failure_probability: Option<f64>,
}

/// One gear in one failure mode over the duty cycle: a row of `duty_cycle.*`.
#[derive(Debug, Clone, PartialEq)]
pub struct GearDutyCycle {
    /// The gear, by its body name.
    pub gear: String,
    /// The flank: a contact's, or those the root's stresses come from over the modes.
    pub flanks: LoadedFlanks,
    /// Bending or contact.
    pub failure: FailureMode,
    /// Its damage over the duty cycle.
    pub damage: DutyCycleDamage,
}

impl GearDutyCycle {
    /// Whether `history` is one of the mode histories this row sums: the gear's root, or the
    /// same flank of it.
    pub fn rates(&self, history: &StressHistory) -> bool {
        history.gear == self.gear
            && history.failure == self.failure
            && (self.failure == FailureMode::Bending || history.flanks == self.flanks)
    }
}

/// The row that limits the design: the shortest finite life, or, when nothing accumulates
/// damage (Miner's original rule below the knee), the smallest safety factor.
pub fn limiting_duty_cycle(rows: &[GearDutyCycle]) -> Option<&GearDutyCycle> {
    let shortest_life = rows
        .iter()
        .filter(|r| r.damage.life_hours.is_finite())
        .min_by(|a, b| a.damage.life_hours.total_cmp(&b.damage.life_hours));
    shortest_life.or_else(|| {
        rows.iter()
            .filter_map(|r| r.damage.safety_factor.map(|s| (r, s)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(r, _)| r)
    })
}

/// A gear in one drive mode of a duty cycle: the hours spent there, its damage there and the curve
/// it was rated on (which depends on the mode: ISO 6336-2's velocity factor does).
#[derive(Debug, Clone, Copy)]
pub struct DutyCycleEntry<'a> {
    /// Hours of the duty cycle in the mode \[h\].
    pub hours: f64,
    /// The gear's damage in the mode.
    pub damage: &'a GearDamage,
    /// Its permissible curve in the mode.
    pub curve: &'a PermissibleCurve,
}

/// Combine a gear's drive modes over a duty cycle of `total_hours`. The worst teeth of the modes
/// are summed as if they were one tooth, which is conservative: which tooth is worst depends on
/// where a run starts. The safety factor scales every mode's stresses alike, each mode on its own
/// curve.
pub fn rate_duty_cycle(
    entries: &[DutyCycleEntry],
    total_hours: f64,
    rating: &FatigueRating,
) -> DutyCycleDamage {
    // Folds from +0: an empty sum of floats is −0.
    let damage = entries
        .iter()
        .fold(0.0, |d, e| d + e.hours * e.damage.damage_per_hour);
    let required_share = rating.required_life_h / total_hours;
    let parts: Vec<SpectrumOnCurve> = entries
        .iter()
        .map(|e| SpectrumOnCurve {
            curve: &e.curve.curve,
            cycles: &e.damage.spectrum,
            repetitions: required_share * e.hours / e.damage.duration_h,
        })
        .collect();
    let damage_per_hour = damage / total_hours;
    DutyCycleDamage {
        hours: entries.iter().fold(0.0, |sum, e| sum + e.hours),
        duty_cycle_hours: total_hours,
        damage,
        damage_per_hour,
        life_hours: total_hours * life_of(damage),
        safety_factor: safety_factor(&parts, rating.rule),
        failure_probability: rating.failure_probability(damage_per_hour),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fatigue::rating::{FactorEnds, LongLife, StrengthConditions};
    use crate::fatigue::sn_curve::SnCurve;
    use crate::fatigue::tooth_rainflow::{CycleRecording, ToothRainflow};
    use crate::fatigue::tooth_stress::ToothSample;
    use crate::fatigue::vocabulary::{MinerRule, RainflowMethod, ResiduePolicy};
    use approx::assert_relative_eq;

    fn rating(rule: MinerRule) -> FatigueRating {
        FatigueRating {
            bending: SnCurve::bending_18crnimo7_6(),
            contact: SnCurve::contact_18crnimo7_6(),
            conditions: StrengthConditions::default(),
            rule,
            required_life_h: 2000.0,
            scatter: None,
        }
    }

    /// The material curves themselves, every strength factor 1, bending first.
    fn material_curves() -> [PermissibleCurve; 2] {
        let unit = FactorEnds {
            at_reference: 1.0,
            at_static: 1.0,
        };
        [
            SnCurve::bending_18crnimo7_6(),
            SnCurve::contact_18crnimo7_6(),
        ]
        .map(|c| PermissibleCurve::new(&c, unit, LongLife::MinerRule).unwrap())
    }

    fn rate(cycles: &ToothCycles, rule: MinerRule, duration_s: f64) -> Vec<GearDamage> {
        let curves = material_curves();
        let failures = [FailureMode::Bending, FailureMode::Contact].repeat(2);
        let curves: Vec<PermissibleCurve> = failures
            .iter()
            .map(|&f| curves[f as usize].clone())
            .collect();
        rate_gears(cycles, &rating(rule), &failures, &curves, duration_s)
    }

    /// Counters of a pair of `teeth` (pinion, wheel): pinion bending, pinion contact, wheel
    /// bending, wheel contact.
    fn pair_rainflow(teeth: [u32; 2], recording: CycleRecording) -> ToothRainflow {
        let [p, w] = teeth;
        ToothRainflow::new(
            &[p, p, w, w],
            RainflowMethod::FourPoint,
            &[0.0; 4],
            recording,
        )
    }

    /// Pulses 0 → `peak_pa` → 0 on pinion tooth 0 (bending), `n` of them, one sample apart.
    fn pulsating(n: u64, peak_pa: f64, teeth: [u32; 2]) -> ToothCycles {
        let mut stage = pair_rainflow(teeth, CycleRecording::All);
        for i in 0..=2 * n {
            stage.push(ToothSample {
                history: 0,
                tooth: 0,
                index: i,
                stress_pa: if i % 2 == 1 { peak_pa } else { 0.0 },
            });
        }
        stage.finish(ResiduePolicy::Half)
    }

    #[test]
    fn constant_amplitude_damage_is_n_over_cycles_to_failure_for_every_rule() {
        let n = 1000;
        let curve = SnCurve::bending_18crnimo7_6();
        let (knee_n, knee_s) = curve.knee();
        let k = curve.knee_slope();
        // One stress above the knee, one below it; N(S) written out from the curve's definition.
        for (stress, expected_cycles) in [
            (1200e6, knee_n * (knee_s / 1200e6).powf(k)),
            (600e6, knee_n * (knee_s / 600e6).powf(k)),
        ] {
            for rule in [
                MinerRule::Original,
                MinerRule::Elementary,
                MinerRule::Haibach,
            ] {
                let cycles = pulsating(n, stress, [3, 5]);
                let rows = rate(&cycles, rule, 3600.0);
                let row = &rows[0];
                assert_eq!((row.history, row.failure), (0, FailureMode::Bending));
                assert_eq!(row.cycles, n as f64);
                let expected = if stress > knee_s {
                    n as f64 / expected_cycles
                } else {
                    match rule {
                        MinerRule::Original => 0.0,
                        MinerRule::Elementary => n as f64 / expected_cycles,
                        MinerRule::Haibach => {
                            n as f64 / (knee_n * (knee_s / stress).powf(2.0 * k - 1.0))
                        }
                    }
                };
                // 1e-12: the same power law evaluated in a different order.
                assert_relative_eq!(row.damage, expected, max_relative = 1e-12);
                assert_relative_eq!(row.damage_per_hour, expected, max_relative = 1e-12);
                // The first rise and the last fall stay in the residue, two half cycles of n.
                let residue_share = if expected > 0.0 { 1.0 / n as f64 } else { 0.0 };
                assert_relative_eq!(row.residue_damage_share, residue_share, max_relative = 1e-9);
                // The other gear and failure mode saw only zeros.
                assert!(rows[1..].iter().all(|r| r.damage == 0.0));
            }
        }
    }

    #[test]
    fn the_safety_factor_of_a_constant_amplitude_spectrum_is_analytic() {
        // n cycles per hour at S above the knee: damage n·L/N(x·S) = 1 at the required life L
        // gives x = S_req/S with N(S_req) = n·L, S_req = S_knee·(N_knee/(n·L))^(1/k).
        let (n, stress) = (1000u64, 1200e6);
        let curve = SnCurve::bending_18crnimo7_6();
        let (knee_n, knee_s) = curve.knee();
        let k = curve.knee_slope();
        let required = 2000.0;
        let cycles_in_life = n as f64 * required;
        let analytic = knee_s * (knee_n / cycles_in_life).powf(1.0 / k) / stress;
        let rows = rate(&pulsating(n, stress, [3, 5]), MinerRule::Elementary, 3600.0);
        // The bisection stops at 1e-12 in ln S.
        assert_relative_eq!(
            rows[0].safety_factor.unwrap(),
            analytic,
            max_relative = 1e-10
        );
        assert_relative_eq!(rows[0].life_hours, 1.0 / rows[0].damage_per_hour);
        // Nothing loads the wheel: no safety factor to give.
        assert_eq!(rows[2].safety_factor, None);
    }

    #[test]
    fn binned_cycles_rate_within_half_a_bin_of_every_cycle() {
        // A random walk of peaks on one tooth: the same samples into both recordings.
        let recordings = [
            CycleRecording::All,
            CycleRecording::Binned { width_pa: 0.1e6 },
        ];
        let [all, binned] = recordings.map(|recording| {
            let mut stage = pair_rainflow([2, 3], recording);
            let mut x: u64 = 12345;
            for i in 0..200_000u64 {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let peak = 600e6 + 600e6 * ((x >> 11) as f64 / (1u64 << 53) as f64);
                stage.push(ToothSample {
                    history: 2,
                    tooth: 1,
                    index: i,
                    stress_pa: if i % 2 == 1 { peak } else { 0.0 },
                });
            }
            stage.finish(ResiduePolicy::Half)
        });
        let rule = MinerRule::Elementary;
        let a = &rate(&all, rule, 60.0)[2];
        let b = &rate(&binned, rule, 60.0)[2];
        assert_eq!(a.cycles, b.cycles);
        assert_eq!(a.max_range_pa, b.max_range_pa);
        // Each range is off by at most w/2 = 0.05 MPa at ranges of 600 MPa or more, so each
        // cycle's damage by at most k·0.05/600 (k = 6.2 here): 5.2e-4.
        let bound = SnCurve::bending_18crnimo7_6().knee_slope() * 0.05 / 600.0;
        assert_relative_eq!(a.damage, b.damage, max_relative = bound);
        assert_relative_eq!(
            a.safety_factor.unwrap(),
            b.safety_factor.unwrap(),
            max_relative = bound
        );
        let bins = binned.bins(2, 1).unwrap();
        // The memory is the range over the width, not the 100 000 cycles.
        assert!(bins.len() <= 12_001, "{}", bins.len());
        assert!(binned.all(2, 1).is_none());
    }

    #[test]
    fn without_cycles_or_hours_the_life_is_infinite() {
        let rows = rate(
            &pair_rainflow([3, 5], CycleRecording::All).finish(ResiduePolicy::Half),
            MinerRule::Elementary,
            10.0,
        );
        assert!(rows.iter().all(|r| r.damage == 0.0
            && r.life_hours == f64::INFINITY
            && r.safety_factor.is_none()));
        let duty = rate_duty_cycle(&[], 100.0, &rating(MinerRule::Elementary));
        assert_eq!((duty.hours, duty.damage), (0.0, 0.0));
        assert!(duty.damage.is_sign_positive() && duty.life_hours == f64::INFINITY);
        assert_eq!(duty.safety_factor, None);
    }

    #[test]
    fn the_duty_cycle_adds_hours_times_damage_per_hour() {
        let curves = material_curves();
        let rule = MinerRule::Elementary;
        let rows_a = rate(&pulsating(1000, 1200e6, [3, 5]), rule, 3600.0);
        let rows_b = rate(&pulsating(500, 900e6, [3, 5]), rule, 1800.0);
        let (a, b) = (&rows_a[0], &rows_b[0]);
        let entry = |hours, damage| DutyCycleEntry {
            hours,
            damage,
            curve: &curves[0],
        };
        let duty = rate_duty_cycle(&[entry(300.0, a), entry(700.0, b)], 1000.0, &rating(rule));
        let expected = 300.0 * a.damage_per_hour + 700.0 * b.damage_per_hour;
        assert_relative_eq!(duty.damage, expected, max_relative = 1e-12);
        assert_relative_eq!(duty.life_hours, 1000.0 / expected, max_relative = 1e-12);
        // The mix's safety factor lies between those of its two modes alone.
        let s = duty.safety_factor.unwrap();
        let (sa, sb) = (a.safety_factor.unwrap(), b.safety_factor.unwrap());
        assert!(
            s > sa.min(sb) && s < sa.max(sb),
            "{s} not between {sa} and {sb}"
        );
    }

    #[test]
    fn the_limiting_row_is_the_shortest_life_else_the_smallest_safety_factor() {
        let row = |gear: &str, life_hours: f64, safety_factor: Option<f64>| GearDutyCycle {
            gear: gear.into(),
            flanks: LoadedFlanks::Both,
            failure: FailureMode::Contact,
            damage: DutyCycleDamage {
                hours: 1.0,
                duty_cycle_hours: 2.0,
                damage: 0.0,
                damage_per_hour: 0.0,
                life_hours,
                safety_factor,
                failure_probability: None,
            },
        };
        let rows = [
            row("gear1", 5e4, Some(0.8)),
            row("gear3", 600.0, Some(1.2)),
            row("gear4", f64::INFINITY, Some(0.5)),
        ];
        assert_eq!(limiting_duty_cycle(&rows).unwrap().gear, "gear3");
        let safe = [
            row("gear1", f64::INFINITY, Some(2.0)),
            row("gear2", f64::INFINITY, Some(1.3)),
        ];
        assert_eq!(limiting_duty_cycle(&safe).unwrap().gear, "gear2");
        assert!(limiting_duty_cycle(&[row("gear1", f64::INFINITY, None)]).is_none());
    }

    #[test]
    fn the_failure_probability_is_the_scatters_at_the_required_lifes_damage() {
        let mut r = rating(MinerRule::Elementary);
        assert_eq!(r.failure_probability(1e-3), None);
        let scatter = crate::fatigue::sn_curve::DamageScatter::new(3.0, 0.01).unwrap();
        r.scatter = Some(scatter);
        // Damage 1 at the required life fails with the curve's 1 %.
        let p = r.failure_probability(1.0 / r.required_life_h).unwrap();
        assert_relative_eq!(p, 0.01, max_relative = 1e-9);
        assert_eq!(
            r.failure_probability(2e-3),
            Some(scatter.failure_probability(2e-3 * 2000.0))
        );
    }
}
