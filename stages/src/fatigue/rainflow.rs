//! Rainflow counting (ASTM E1049-85 §5.4.4), split as pyLife splits it: [`TurningPoints`] finds
//! the reversals of a streamed signal, a detector ([`RainflowMethod`]) closes cycles from them,
//! and [`RainflowCounter::finish`] applies the [`ResiduePolicy`] to what stays open. Cycles carry a
//! range (peak to valley, not an amplitude), a mean, a count and where they start and end.

use crate::fatigue::vocabulary::{RainflowMethod, ResiduePolicy};
/// Samples the turning-point search tests at once where the signal has no plateau: one bit of a
/// `u64` each.
const STRICT_RUN: usize = 64;

/// A reversal of the signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurningPoint {
    /// Value at the reversal.
    pub value: f64,
    /// Sample index, counted from the first sample pushed.
    pub index: u64,
}

/// Finds the turning points of a signal pushed sample by sample or block by block. A plateau
/// (equal successive samples) counts once, at its first sample; with a hysteresis gate h > 0 a
/// reversal is kept only once the signal has moved more than h away from it, which drops the
/// small wiggles that cost time and no damage. The first sample is a turning point, and
/// [`TurningPoints::finish`] gives the last.
#[derive(Debug, Clone)]
pub struct TurningPoints {
    hysteresis: f64,
    next_index: u64,
    /// Value of the last confirmed turning point; `None` before the first sample.
    last: Option<f64>,
    /// The extreme since then that may become the next turning point.
    extreme: TurningPoint,
    /// +1 while the extreme is a peak candidate, −1 a valley candidate, 0 before the signal has
    /// left the last turning point by more than the gate.
    direction: f64,
}

impl TurningPoints {
    /// A finder with hysteresis gate `hysteresis` (in the signal's unit; 0 keeps every
    /// reversal).
    pub fn new(hysteresis: f64) -> Self {
        Self {
            hysteresis: hysteresis.max(0.0),
            next_index: 0,
            last: None,
            extreme: TurningPoint {
                value: 0.0,
                index: 0,
            },
            direction: 0.0,
        }
    }

    /// Take in `samples`; every turning point confirmed by them goes to `out`.
    #[inline]
    pub fn push(&mut self, samples: &[f64], out: &mut impl FnMut(TurningPoint)) {
        let mut rest = samples;
        // Until the signal has first moved by more than the gate, `take` handles each sample.
        while self.direction == 0.0 {
            let Some((&value, tail)) = rest.split_first() else {
                return;
            };
            self.take(value, out);
            rest = tail;
        }
        // Without a gate, runs of samples with no plateau take the fast path.
        while !rest.is_empty() {
            if self.hysteresis == 0.0 {
                rest = self.push_strict_runs(rest, out);
            }
            let (now, later) = rest.split_at(rest.len().min(STRICT_RUN));
            self.push_each(now, out);
            rest = later;
        }
    }

    /// Each of `samples`, once the signal has left its first value by more than the gate.
    #[inline]
    fn push_each(&mut self, samples: &[f64], out: &mut impl FnMut(TurningPoint)) {
        // A sample either extends the current extreme or turns the signal back, and the loop
        // keeps its state in locals.
        let (mut extreme, mut direction, mut index) =
            (self.extreme, self.direction, self.next_index);
        for &value in samples {
            let here = TurningPoint { value, index };
            index += 1;
            let beyond = direction * (value - extreme.value);
            if beyond > 0.0 {
                extreme = here;
            } else if -beyond > self.hysteresis {
                out(extreme);
                self.last = Some(extreme.value);
                extreme = here;
                direction = -direction;
            }
        }
        (self.extreme, self.direction, self.next_index) = (extreme, direction, index);
    }

    /// Without a gate, and while no two successive samples are equal (or not finite), a sample is
    /// a turning point exactly where the signal's step changes sign. Whole runs of
    /// [`STRICT_RUN`] samples are tested for that at once, without a branch per sample (half the
    /// samples of a rough signal turn it, and a branch on it is mispredicted half the time); the
    /// turning points are then read off a bit mask. Returns the samples not taken: a run with a
    /// plateau, the tail shorter than a run, or all of them while a plateau is pending.
    fn push_strict_runs<'a>(
        &mut self,
        samples: &'a [f64],
        out: &mut impl FnMut(TurningPoint),
    ) -> &'a [f64] {
        let mut rest = samples;
        // The extreme must be the last sample: no plateau pending.
        if self.extreme.index + 1 != self.next_index {
            return rest;
        }
        while let Some((run, later)) = rest.split_first_chunk::<STRICT_RUN>() {
            let before = self.extreme;
            let mut step = [0.0; STRICT_RUN];
            step[0] = run[0] - before.value;
            for k in 1..STRICT_RUN {
                step[k] = run[k] - run[k - 1];
            }
            let mut strict = true;
            let mut turns = 0u64;
            let mut falling = self.direction < 0.0;
            for (k, &d) in step.iter().enumerate() {
                strict &= d.abs() > 0.0;
                let falls = d < 0.0;
                turns |= u64::from(falls != falling) << k;
                falling = falls;
            }
            if !strict {
                break;
            }
            // Bit k: the sample before step k, `before` for k = 0, is a turning point.
            while turns != 0 {
                let k = turns.trailing_zeros() as usize;
                turns &= turns - 1;
                let point = if k == 0 {
                    before
                } else {
                    TurningPoint {
                        value: run[k - 1],
                        index: self.next_index + k as u64 - 1,
                    }
                };
                out(point);
                self.last = Some(point.value);
            }
            self.direction = if falling { -1.0 } else { 1.0 };
            self.next_index += STRICT_RUN as u64;
            self.extreme = TurningPoint {
                value: run[STRICT_RUN - 1],
                index: self.next_index - 1,
            };
            rest = later;
        }
        rest
    }

    /// Take in one sample at `index`, for a signal known to repeat its previous value at every
    /// index skipped (a tooth's stress between contacts): the skipped samples would be a plateau,
    /// which adds no turning point. Indices must rise.
    #[inline]
    pub fn push_at(&mut self, index: u64, value: f64, out: &mut impl FnMut(TurningPoint)) {
        debug_assert!(index >= self.next_index, "indices must rise");
        self.next_index = index;
        self.take(value, out);
    }

    #[inline]
    fn take(&mut self, value: f64, out: &mut impl FnMut(TurningPoint)) {
        let here = TurningPoint {
            value,
            index: self.next_index,
        };
        self.next_index += 1;
        let Some(last) = self.last else {
            self.last = Some(value);
            out(here);
            return;
        };
        if self.direction == 0.0 {
            if (value - last).abs() > self.hysteresis {
                self.direction = if value > last { 1.0 } else { -1.0 };
                self.extreme = here;
            }
            return;
        }
        let beyond = self.direction * (value - self.extreme.value);
        if beyond > 0.0 {
            self.extreme = here;
        } else if -beyond > self.hysteresis {
            // The signal has turned back by more than the gate: the extreme is a turning
            // point, and this sample starts the move the other way.
            out(self.extreme);
            self.last = Some(self.extreme.value);
            self.extreme = here;
            self.direction = -self.direction;
        }
    }

    /// The last turning point: the pending extreme, if any.
    pub fn finish(self) -> Option<TurningPoint> {
        (self.direction != 0.0).then_some(self.extreme)
    }
}

/// One counted cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RainflowCycle {
    /// Range, |from − to| (twice the amplitude).
    pub range: f64,
    /// Mean, (from + to)/2.
    pub mean: f64,
    /// Where the cycle starts (the first of its two reversals) and its value there.
    pub from: TurningPoint,
    /// Where it ends.
    pub to: TurningPoint,
    /// 1 for a full cycle, 0.5 for a half cycle.
    pub count: f64,
    /// Whether the cycle comes from the residue.
    pub from_residue: bool,
}

impl RainflowCycle {
    fn between(from: TurningPoint, to: TurningPoint, count: f64, from_residue: bool) -> Self {
        Self {
            range: (from.value - to.value).abs(),
            mean: 0.5 * (from.value + to.value),
            from,
            to,
            count,
            from_residue,
        }
    }
}

/// The outcome of a count: every cycle, and the residue that the policy was applied to.
#[derive(Debug, Clone, PartialEq)]
pub struct RainflowCount {
    /// Closed cycles, then the residue's cycles (marked [`RainflowCycle::from_residue`]).
    pub cycles: Vec<RainflowCycle>,
    /// The unclosed reversals, in signal order.
    pub residue: Vec<TurningPoint>,
    /// The policy that was applied.
    pub policy: ResiduePolicy,
}

/// A streaming rainflow counter: [`RainflowCounter::push`] blocks of any size, then
/// [`RainflowCounter::finish`]; each cycle goes to a recorder as it closes, so the counter holds
/// only the unclosed reversals, whatever the length of the signal. Any split of a signal into
/// blocks gives the same cycles.
#[derive(Debug, Clone)]
pub struct RainflowCounter {
    method: RainflowMethod,
    turning_points: TurningPoints,
    /// Reversals not yet closed.
    stack: Vec<TurningPoint>,
    /// Reversals the three-point method retired from the front of the stack (in order): with the
    /// stack, the residue.
    retired: Vec<TurningPoint>,
}

impl RainflowCounter {
    /// A counter with `method` and a turning-point hysteresis gate `hysteresis`.
    pub fn new(method: RainflowMethod, hysteresis: f64) -> Self {
        Self {
            method,
            turning_points: TurningPoints::new(hysteresis),
            stack: Vec::new(),
            retired: Vec::new(),
        }
    }

    /// Take in one block of samples; every cycle it closes goes to `record`.
    pub fn push(&mut self, samples: &[f64], record: &mut impl FnMut(RainflowCycle)) {
        let Self {
            method,
            turning_points,
            stack,
            retired,
        } = self;
        turning_points.push(samples, &mut |p| {
            reversal(*method, stack, retired, p, record)
        });
    }

    /// Reversals held open: the residue so far, all the memory the counter needs.
    pub fn open_reversals(&self) -> usize {
        self.stack.len() + self.retired.len()
    }

    /// Take in one sample at `index` ([`TurningPoints::push_at`]: the skipped samples repeat the
    /// previous value).
    pub fn push_at(&mut self, index: u64, value: f64, record: &mut impl FnMut(RainflowCycle)) {
        let Self {
            method,
            turning_points,
            stack,
            retired,
        } = self;
        turning_points.push_at(index, value, &mut |p| {
            reversal(*method, stack, retired, p, record)
        });
    }

    /// Count the residue by `policy` into `record`; returns the residue, the unclosed reversals
    /// in signal order.
    pub fn finish(
        mut self,
        policy: ResiduePolicy,
        record: &mut impl FnMut(RainflowCycle),
    ) -> Vec<TurningPoint> {
        let finder = std::mem::replace(&mut self.turning_points, TurningPoints::new(0.0));
        if let Some(last) = finder.finish() {
            reversal(
                self.method,
                &mut self.stack,
                &mut self.retired,
                last,
                record,
            );
        }
        let mut residue = self.retired;
        residue.extend_from_slice(&self.stack);
        let halves = residue
            .windows(2)
            .map(|w| RainflowCycle::between(w[0], w[1], 0.5, true));
        match policy {
            ResiduePolicy::Discard => {}
            ResiduePolicy::Half => halves.for_each(&mut *record),
            ResiduePolicy::Full => halves.for_each(|c| record(RainflowCycle { count: 1.0, ..c })),
            ResiduePolicy::Repeated => {
                // Where the residue meets its repetition the junction need not be a reversal:
                // find the turning points of the doubled sequence afresh.
                let doubled: Vec<TurningPoint> = residue.iter().chain(&residue).copied().collect();
                let values: Vec<f64> = doubled.iter().map(|p| p.value).collect();
                let mut finder = TurningPoints::new(0.0);
                let mut reversals = Vec::new();
                finder.push(&values, &mut |p| reversals.push(doubled[p.index as usize]));
                reversals.extend(finder.finish().map(|p| doubled[p.index as usize]));
                let mut stack = Vec::new();
                for p in reversals {
                    stack.push(p);
                    close_four_point(&mut stack, &mut |c| {
                        record(RainflowCycle {
                            from_residue: true,
                            ..c
                        })
                    });
                }
            }
        }
        residue
    }
}

/// Count `samples` in one go, keeping every cycle: for short signals and tests. Long signals
/// stream through [`RainflowCounter`] into a recorder instead.
pub fn count_cycles(
    samples: &[f64],
    method: RainflowMethod,
    hysteresis: f64,
    policy: ResiduePolicy,
) -> RainflowCount {
    let mut cycles = Vec::new();
    let mut counter = RainflowCounter::new(method, hysteresis);
    counter.push(samples, &mut |c| cycles.push(c));
    let residue = counter.finish(policy, &mut |c| cycles.push(c));
    RainflowCount {
        cycles,
        residue,
        policy,
    }
}

/// One more reversal `p` for the detector.
#[inline]
fn reversal(
    method: RainflowMethod,
    stack: &mut Vec<TurningPoint>,
    retired: &mut Vec<TurningPoint>,
    p: TurningPoint,
    record: &mut impl FnMut(RainflowCycle),
) {
    stack.push(p);
    match method {
        RainflowMethod::FourPoint => close_four_point(stack, record),
        RainflowMethod::ThreePoint => loop {
            let n = stack.len();
            if n < 3 {
                break;
            }
            let x = (stack[n - 1].value - stack[n - 2].value).abs();
            let y = (stack[n - 2].value - stack[n - 3].value).abs();
            if x < y {
                break;
            }
            if n == 3 {
                // Y holds the starting point: ASTM's half cycle, left to the residue.
                retired.push(stack.remove(0));
            } else {
                record(RainflowCycle::between(
                    stack[n - 3],
                    stack[n - 2],
                    1.0,
                    false,
                ));
                stack[n - 3] = stack[n - 1];
                stack.truncate(n - 2);
            }
        },
    }
}

/// Close every cycle the four-point rule allows at the top of `stack`.
#[inline]
fn close_four_point(stack: &mut Vec<TurningPoint>, record: &mut impl FnMut(RainflowCycle)) {
    while stack.len() >= 4 {
        let n = stack.len();
        let [a, b, c, d] = [stack[n - 4], stack[n - 3], stack[n - 2], stack[n - 1]];
        let inner = (b.value - c.value).abs();
        if inner <= (a.value - b.value).abs() && inner <= (c.value - d.value).abs() {
            record(RainflowCycle::between(b, c, 1.0, false));
            stack[n - 3] = d;
            stack.truncate(n - 2);
        } else {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(signal: &[f64], method: RainflowMethod, policy: ResiduePolicy) -> RainflowCount {
        count_cycles(signal, method, 0.0, policy)
    }

    /// (range, count) totals, ranges rounded to 1e-9 so that equal ranges merge.
    fn histogram(cycles: &[RainflowCycle]) -> Vec<(f64, f64)> {
        let mut h: Vec<(f64, f64)> = Vec::new();
        for c in cycles {
            let r = (c.range * 1e9).round() / 1e9;
            match h.iter_mut().find(|(x, _)| *x == r) {
                Some((_, n)) => *n += c.count,
                None => h.push((r, c.count)),
            }
        }
        h.sort_by(|a, b| a.0.total_cmp(&b.0));
        h
    }

    const ASTM_SERIES: [f64; 9] = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];

    fn astm_expected() -> Vec<(f64, f64)> {
        include_str!("../../testdata/astm_e1049_rainflow_examples.csv")
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("range"))
            .map(|l| {
                let (r, n) = l.split_once(',').unwrap();
                (r.parse().unwrap(), n.parse().unwrap())
            })
            .collect()
    }

    #[test]
    fn both_methods_reproduce_the_astm_example_with_half_residue() {
        for method in [RainflowMethod::ThreePoint, RainflowMethod::FourPoint] {
            let result = count(&ASTM_SERIES, method, ResiduePolicy::Half);
            assert_eq!(histogram(&result.cycles), astm_expected(), "{method:?}");
        }
    }

    #[test]
    fn the_residue_policies_count_the_astm_residue_as_stated() {
        let full_cycles = |policy| {
            let r = count(&ASTM_SERIES, RainflowMethod::FourPoint, policy);
            (
                r.cycles.iter().map(|c| c.count).sum::<f64>(),
                r.residue.len(),
            )
        };
        // One closed cycle (range 4 at −1 → 3) and a residue of 7 points, 6 ranges.
        assert_eq!(full_cycles(ResiduePolicy::Discard), (1.0, 7));
        assert_eq!(full_cycles(ResiduePolicy::Half), (4.0, 7));
        assert_eq!(full_cycles(ResiduePolicy::Full), (7.0, 7));
        // The residue −2 1 −3 5 −4 4 −2, twice: it closes into the cycles of one repetition.
        let repeated = count(
            &ASTM_SERIES,
            RainflowMethod::FourPoint,
            ResiduePolicy::Repeated,
        );
        let residue_cycles: Vec<_> = repeated.cycles.iter().filter(|c| c.from_residue).collect();
        assert!(residue_cycles.iter().all(|c| c.count == 1.0));
        // 9 (−4 ↔ 5) is the largest, and every range of it is one of the residue's.
        assert_eq!(
            residue_cycles.iter().map(|c| c.range).fold(0.0, f64::max),
            9.0
        );
    }

    #[test]
    fn plateaus_and_the_hysteresis_gate_drop_what_they_should() {
        let mut points = Vec::new();
        let mut tp = TurningPoints::new(0.5);
        tp.push(
            &[0.0, 2.0, 2.0, 1.8, 2.1, 3.0, 3.0, -1.0, -0.8, -1.0, 4.0],
            &mut |p| points.push(p),
        );
        points.extend(tp.finish());
        let values: Vec<f64> = points.iter().map(|p| p.value).collect();
        // The dip 2.0 → 1.8 is within the gate; the plateau at 3.0 counts at its first sample.
        assert_eq!(values, [0.0, 3.0, -1.0, 4.0]);
        assert_eq!(points[1].index, 5);
        assert_eq!(points[2].index, 7);
    }

    /// A deterministic pseudo-random signal (xorshift), a random walk with jumps.
    fn random_signal(seed: u64, n: usize) -> Vec<f64> {
        let mut s = seed.max(1);
        let mut x = 0.0;
        (0..n)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                x += (s % 2001) as f64 / 1000.0 - 1.0;
                (x * 8.0).round() / 8.0
            })
            .collect()
    }

    /// The turning points of `signal` pushed in blocks of the sizes `splits` gives in turn, and
    /// pushed one sample at a time through [`TurningPoints::push_at`], which takes each sample on
    /// its own (the search as it was before the fast path for runs without plateaus).
    fn turning_points_both_ways(
        signal: &[f64],
        hysteresis: f64,
        splits: &[usize],
    ) -> (Vec<TurningPoint>, Vec<TurningPoint>) {
        let mut blocks = Vec::new();
        let mut finder = TurningPoints::new(hysteresis);
        let (mut rest, mut k) = (signal, 0);
        while !rest.is_empty() {
            let (block, later) = rest.split_at(splits[k % splits.len()].min(rest.len()));
            finder.push(block, &mut |p| blocks.push(p));
            (rest, k) = (later, k + 1);
        }
        blocks.extend(finder.finish());
        let mut each = Vec::new();
        let mut finder = TurningPoints::new(hysteresis);
        for (i, &x) in signal.iter().enumerate() {
            finder.push_at(i as u64, x, &mut |p| each.push(p));
        }
        each.extend(finder.finish());
        (blocks, each)
    }

    #[test]
    fn runs_without_plateaus_find_the_turning_points_sample_by_sample_finds() {
        // Rough signals (a turn every other sample), smooth ones (long runs one way), plateaus
        // (values on a 1/8 grid), and the values a run must hand back: NaN and infinities.
        let mut s = 0x2545_F491_4F6C_DD1Du64;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        for case in 0..60 {
            let n = 500 + (next() % 3000) as usize;
            let mut x = 0.0;
            let mut signal: Vec<f64> = (0..n)
                .map(|i| {
                    let step = (next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                    x += match case % 4 {
                        0 => step,
                        1 => step + 0.3 * (i as f64 * 0.01).sin(),
                        _ => step,
                    };
                    if case % 4 == 2 {
                        (x * 8.0).round() / 8.0
                    } else {
                        x
                    }
                })
                .collect();
            if case % 4 == 3 {
                for _ in 0..3 {
                    let i = (next() % n as u64) as usize;
                    signal[i] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][i % 3];
                }
            }
            let splits = [
                1 + (next() % 300) as usize,
                64,
                1 + (next() % 7) as usize,
                65_536,
            ];
            for hysteresis in [0.0, 0.05] {
                let (blocks, each) = turning_points_both_ways(&signal, hysteresis, &splits);
                assert!(
                    blocks.len() == each.len()
                        && blocks.iter().zip(&each).all(|(a, b)| {
                            a.index == b.index && a.value.to_bits() == b.value.to_bits()
                        }),
                    "case {case}, gate {hysteresis}: {} vs {} turning points",
                    blocks.len(),
                    each.len()
                );
                assert!(each.len() > 10, "case {case} turns");
            }
        }
    }

    #[test]
    fn any_split_into_blocks_gives_the_same_cycles() {
        for seed in 1..20 {
            let signal = random_signal(seed, 3000);
            for method in [RainflowMethod::ThreePoint, RainflowMethod::FourPoint] {
                let whole = count(&signal, method, ResiduePolicy::Half);
                for block in [1, 7, 100, 2999] {
                    let mut counter = RainflowCounter::new(method, 0.0);
                    let mut cycles = Vec::new();
                    signal
                        .chunks(block)
                        .for_each(|b| counter.push(b, &mut |c| cycles.push(c)));
                    let residue = counter.finish(ResiduePolicy::Half, &mut |c| cycles.push(c));
                    assert_eq!(
                        (cycles, residue),
                        (whole.cycles.clone(), whole.residue.clone()),
                        "seed {seed}, block {block}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_counter_holds_only_the_residue_however_long_the_signal() {
        // A random walk of 4 million samples in 1000-sample blocks: the open reversals stay a
        // few dozen (they grow like the log of the walk's range), not with the samples.
        let signal = random_signal(7, 4_000_000);
        for method in [RainflowMethod::ThreePoint, RainflowMethod::FourPoint] {
            let mut counter = RainflowCounter::new(method, 0.0);
            let mut most = 0;
            let mut at_100k = 0;
            for (i, block) in signal.chunks(1000).enumerate() {
                counter.push(block, &mut |_| {});
                most = most.max(counter.open_reversals());
                if i == 99 {
                    at_100k = most;
                }
            }
            assert!(most < 100, "{method:?}: {most} open reversals");
            assert!(most < 3 * at_100k.max(10), "{method:?}: {at_100k} → {most}");
        }
    }

    /// The textbook ASTM E1049 §5.4.4 procedure on a whole, already reduced sequence of peaks and
    /// valleys, counting half cycles on the spot: the reference the streaming counter is checked
    /// against.
    fn reference_astm(points: &[f64]) -> Vec<(f64, f64)> {
        let mut stack: Vec<f64> = Vec::new();
        let mut out = Vec::new();
        for &p in points {
            stack.push(p);
            while stack.len() >= 3 {
                let n = stack.len();
                let x = (stack[n - 1] - stack[n - 2]).abs();
                let y = (stack[n - 2] - stack[n - 3]).abs();
                if x < y {
                    break;
                }
                if n == 3 {
                    out.push((y, 0.5));
                    stack.remove(0);
                } else {
                    out.push((y, 1.0));
                    stack.drain(n - 3..n - 1);
                }
            }
        }
        out.extend(stack.windows(2).map(|w| ((w[0] - w[1]).abs(), 0.5)));
        out
    }

    #[test]
    fn the_streaming_counter_agrees_with_the_textbook_procedure_on_random_signals() {
        for seed in 1..50 {
            let signal = random_signal(seed, 500);
            let mut points = Vec::new();
            let mut tp = TurningPoints::new(0.0);
            tp.push(&signal, &mut |p| points.push(p.value));
            points.extend(tp.finish().map(|p| p.value));
            let mut expected: Vec<RainflowCycle> = Vec::new();
            for (range, count) in reference_astm(&points) {
                let p = TurningPoint {
                    value: 0.0,
                    index: 0,
                };
                expected.push(RainflowCycle {
                    range,
                    count,
                    ..RainflowCycle::between(p, p, count, false)
                });
            }
            for method in [RainflowMethod::ThreePoint, RainflowMethod::FourPoint] {
                let got = count(&signal, method, ResiduePolicy::Half);
                assert_eq!(
                    histogram(&got.cycles),
                    histogram(&expected),
                    "seed {seed} {method:?}"
                );
                // Half counts only on the residue; every cycle's range matches its reversals.
                for c in &got.cycles {
                    assert_eq!(c.count == 0.5, c.from_residue);
                    assert_eq!(c.range, (c.from.value - c.to.value).abs());
                    assert!(c.from.index < c.to.index);
                }
            }
        }
    }
}
