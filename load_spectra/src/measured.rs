//! A measured PTO torque (and optionally speed) record, played back as the load: linear
//! interpolation at whatever time the integrator asks for, repeated or played once.

use std::sync::Arc;

ptolife_stages::vocabulary! {
    /// A column of a record, by its role.
    pub enum RecordColumn ("record column") {
        /// The sample times.
        Time = "time",
        /// The PTO torque.
        Torque = "torque",
        /// The PTO speed.
        Speed = "speed",
    }
}

/// What is wrong with a record: the column and the data row (0-based) where it was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("column `{column}`, row {row}: {message}")]
pub struct RecordError {
    /// The column's role.
    pub column: RecordColumn,
    /// Data row, 0-based.
    pub row: usize,
    /// What was found.
    pub message: String,
}

/// The largest torque magnitude a PTO record may hold \[N·m\]: ten times the 8.8 kN·m a 500 kW
/// tractor delivers at 540 r/min, so that only a unit mistake or a logger's fault exceeds it.
pub const MAX_TORQUE_NM: f64 = 1.0e5;

/// The largest PTO speed a record may hold \[rad/s\]: 10 000 r/min, ten times the 1000 r/min
/// PTO standard and three times a tractor engine's highest speed.
pub const MAX_SPEED_RAD_PER_S: f64 = 10_000.0 * std::f64::consts::PI / 30.0;

/// The largest time magnitude a record may hold \[s\]: 10¹⁰ s, so that a logger's Unix
/// timestamps (1.8·10⁹ s in 2026) are read and a corrupted exponent is not.
pub const MAX_TIME_S: f64 = 1.0e10;

/// `x` as a person reads it: in full between 10⁻³ and 10⁶, else with an exponent (1e300, not
/// three hundred digits).
pub fn shown(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-3..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A checked record in SI units: at least two samples, strictly increasing times within
/// ±[`MAX_TIME_S`], torques within ±[`MAX_TORQUE_NM`], speeds from zero to
/// [`MAX_SPEED_RAD_PER_S`].
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredRecord {
    time_s: Vec<f64>,
    torque_nm: Vec<f64>,
    speed_rad_per_s: Option<Vec<f64>>,
}

impl MeasuredRecord {
    /// Check and keep a record; the columns must have the same length.
    pub fn new(
        time_s: Vec<f64>,
        torque_nm: Vec<f64>,
        speed_rad_per_s: Option<Vec<f64>>,
    ) -> Result<Self, RecordError> {
        let error = |column, row, message: String| RecordError {
            column,
            row,
            message,
        };
        if time_s.len() < 2 {
            return Err(error(
                RecordColumn::Time,
                time_s.len(),
                format!(
                    "a record needs at least two samples to be interpolated, this one has {}",
                    time_s.len()
                ),
            ));
        }
        if let Some(row) = time_s
            .iter()
            .position(|t| !(t.is_finite() && t.abs() <= MAX_TIME_S))
        {
            return Err(error(
                RecordColumn::Time,
                row,
                format!(
                    "expected a time within ±{MAX_TIME_S:e} s (a logger's Unix time included), got {} s",
                    shown(time_s[row])
                ),
            ));
        }
        for (row, pair) in time_s.windows(2).enumerate() {
            if pair[1] <= pair[0] {
                return Err(error(
                    RecordColumn::Time,
                    row + 1,
                    format!(
                        "time must increase from row to row: {} follows {}",
                        pair[1], pair[0]
                    ),
                ));
            }
        }
        if let Some(row) = torque_nm
            .iter()
            .position(|x| !(x.is_finite() && x.abs() <= MAX_TORQUE_NM))
        {
            return Err(error(
                RecordColumn::Torque,
                row,
                format!(
                    "expected a torque within ±{MAX_TORQUE_NM:e} N·m (ten times a 500 kW \
                     tractor's PTO torque at 540 r/min), got {} N·m",
                    shown(torque_nm[row])
                ),
            ));
        }
        if let Some(speed) = &speed_rad_per_s {
            if let Some(row) = speed
                .iter()
                .position(|x| !(x.is_finite() && (0.0..=MAX_SPEED_RAD_PER_S).contains(x)))
            {
                return Err(error(
                    RecordColumn::Speed,
                    row,
                    format!(
                        "expected a speed from 0 (the PTO does not run backwards) to {:.0} rad/s \
                         (10 000 r/min), got {} rad/s",
                        MAX_SPEED_RAD_PER_S,
                        shown(speed[row])
                    ),
                ));
            }
        }
        Ok(Self {
            time_s,
            torque_nm,
            speed_rad_per_s,
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Always false: a record has at least two samples.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Time from the first to the last sample \[s\].
    pub fn span_s(&self) -> f64 {
        self.time_s[self.len() - 1] - self.time_s[0]
    }

    /// Repetition period: the span and one mean sample interval, the interval from the last
    /// sample back to the first.
    pub fn period_s(&self) -> f64 {
        self.span_s() * self.len() as f64 / (self.len() - 1) as f64
    }

    /// Whether the record has a speed column.
    pub fn has_speed(&self) -> bool {
        self.speed_rad_per_s.is_some()
    }

    /// Time-weighted mean torque over one repetition period \[N·m\].
    pub fn mean_torque_nm(&self) -> f64 {
        self.periodic_mean(&self.torque_nm)
    }

    /// Time-weighted mean speed over one repetition period \[rad/s\], if the record has one.
    pub fn mean_speed_rad_per_s(&self) -> Option<f64> {
        self.speed_rad_per_s.as_ref().map(|s| self.periodic_mean(s))
    }

    fn periodic_mean(&self, x: &[f64]) -> f64 {
        let n = self.len();
        let closing = self.period_s() - self.span_s();
        let inner: f64 = (0..n - 1)
            .map(|i| 0.5 * (x[i] + x[i + 1]) * (self.time_s[i + 1] - self.time_s[i]))
            .sum();
        (inner + 0.5 * (x[n - 1] + x[0]) * closing) / self.period_s()
    }

    /// Torque and speed interpolated at record time `t` from the first sample (already folded
    /// into one period by the caller).
    fn interpolate(&self, t: f64, column: &[f64]) -> f64 {
        let n = self.len();
        let absolute = self.time_s[0] + t;
        let i = self.time_s.partition_point(|&x| x <= absolute);
        if i == 0 {
            return column[0];
        }
        if i == n {
            // Between the last sample and the repeated first one.
            let w = ((absolute - self.time_s[n - 1]) / (self.period_s() - self.span_s())).min(1.0);
            return column[n - 1] + w * (column[0] - column[n - 1]);
        }
        let w = (absolute - self.time_s[i - 1]) / (self.time_s[i] - self.time_s[i - 1]);
        column[i - 1] + w * (column[i] - column[i - 1])
    }
}

ptolife_stages::vocabulary! {
    /// What happens when the run outlasts the record.
    pub enum Playback ("playback") {
        /// The record starts again after its last sample, as often as the run needs.
        Repeat = "repeat",
        /// The record plays once and is cut at the run's end; a run longer than the record is
        /// refused when the plan is resolved.
        Truncate = "truncate",
    }
}

/// A record played back as the PTO load. The record's first sample falls at the start of the
/// analysed window; during the warm-up the load holds the first sample.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredLoad {
    record: Arc<MeasuredRecord>,
    playback: Playback,
    /// Simulation time of the record's first sample (the warm-up) \[s\].
    start_s: f64,
    /// The drive mode's PTO speed the speed record is divided by \[rad/s\].
    nominal_speed_rad_per_s: f64,
}

impl MeasuredLoad {
    /// Play `record` from simulation time `start_s`; its speeds are relative to
    /// `nominal_speed_rad_per_s`.
    pub fn new(
        record: Arc<MeasuredRecord>,
        playback: Playback,
        start_s: f64,
        nominal_speed_rad_per_s: f64,
    ) -> Self {
        Self {
            record,
            playback,
            start_s,
            nominal_speed_rad_per_s,
        }
    }

    /// The record.
    pub fn record(&self) -> &MeasuredRecord {
        &self.record
    }

    fn record_time(&self, time_s: f64) -> f64 {
        let t = (time_s - self.start_s).max(0.0);
        match self.playback {
            Playback::Repeat => t % self.record.period_s(),
            Playback::Truncate => t.min(self.record.span_s()),
        }
    }

    /// Torque at simulation time `time_s` \[N·m\].
    pub fn torque_nm(&self, time_s: f64) -> f64 {
        self.record
            .interpolate(self.record_time(time_s), &self.record.torque_nm)
    }

    /// The governor's target at `time_s` relative to the nominal speed; 1 without a speed record.
    pub fn speed_ratio(&self, time_s: f64) -> f64 {
        match &self.record.speed_rad_per_s {
            Some(speed) => {
                self.record.interpolate(self.record_time(time_s), speed)
                    / self.nominal_speed_rad_per_s
            }
            None => 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn record() -> MeasuredRecord {
        MeasuredRecord::new(
            vec![0.0, 1.0, 2.0, 3.0],
            vec![10.0, 20.0, 30.0, 20.0],
            Some(vec![50.0, 55.0, 60.0, 55.0]),
        )
        .unwrap()
    }

    #[test]
    fn playback_interpolates_repeats_and_holds_the_first_sample_in_the_warm_up() {
        let load = MeasuredLoad::new(Arc::new(record()), Playback::Repeat, 2.0, 55.0);
        assert_eq!(load.torque_nm(0.5), 10.0);
        assert_relative_eq!(load.torque_nm(3.25), 22.5);
        // Period 4 s: the closing interval runs from the last sample back to the first.
        assert_relative_eq!(load.torque_nm(2.0 + 3.5), 15.0);
        assert_relative_eq!(load.torque_nm(2.0 + 4.0 + 1.5), 25.0);
        assert_relative_eq!(load.speed_ratio(2.0 + 2.0), 60.0 / 55.0);
        let once = MeasuredLoad::new(Arc::new(record()), Playback::Truncate, 0.0, 55.0);
        assert_relative_eq!(once.torque_nm(10.0), 20.0);
        // The periodic mean: trapezoids 15, 25, 25 and the closing 15, over 4 s.
        assert_relative_eq!(record().mean_torque_nm(), 20.0);
        assert_relative_eq!(record().mean_speed_rad_per_s().unwrap(), 55.0);
    }

    #[test]
    fn bad_records_name_the_column_and_row() {
        let e = MeasuredRecord::new(vec![0.0], vec![1.0], None).unwrap_err();
        assert_eq!((e.column, e.row), (RecordColumn::Time, 1));
        let e = MeasuredRecord::new(vec![0.0, 1.0, 1.0], vec![1.0; 3], None).unwrap_err();
        assert_eq!((e.column, e.row), (RecordColumn::Time, 2));
        let e =
            MeasuredRecord::new(vec![0.0, 1.0, 2.0], vec![1.0, f64::NAN, 1.0], None).unwrap_err();
        assert_eq!((e.column, e.row), (RecordColumn::Torque, 1));
        let e =
            MeasuredRecord::new(vec![0.0, 1.0], vec![1.0; 2], Some(vec![1.0, -2.0])).unwrap_err();
        assert_eq!((e.column, e.row), (RecordColumn::Speed, 1));
        assert!(e.message.contains("-2"), "{e}");
    }

    #[test]
    fn values_outside_what_a_pto_record_can_hold_are_refused_at_their_row() {
        let times = || vec![0.0, 0.1, 0.2, 0.3];
        // One absurd torque sample in a normal record, the 1e300 N·m.
        let e = MeasuredRecord::new(times(), vec![900.0, 1e300, 900.0, 900.0], None).unwrap_err();
        assert_eq!((e.column, e.row), (RecordColumn::Torque, 1));
        assert!(e.message.contains("1e300"), "{e}");
        // The bound itself is accepted, either sign; just beyond it is not.
        let edge = vec![MAX_TORQUE_NM, -MAX_TORQUE_NM, 0.0, 1.0];
        assert!(MeasuredRecord::new(times(), edge, None).is_ok());
        let beyond = vec![0.0, 0.0, -MAX_TORQUE_NM * 1.000001, 0.0];
        let e = MeasuredRecord::new(times(), beyond, None).unwrap_err();
        assert_eq!(e.row, 2);
        // 10 000 r/min is the fastest PTO speed read.
        let speeds = vec![0.0, 56.5, MAX_SPEED_RAD_PER_S * 1.01, 56.5];
        let e = MeasuredRecord::new(times(), vec![900.0; 4], Some(speeds)).unwrap_err();
        assert_eq!((e.column, e.row), (RecordColumn::Speed, 2));
        // A logger's Unix time is a time; 1e300 s is not, nor is infinity.
        let unix: Vec<f64> = (0..4).map(|i| 1.8e9 + 0.001 * i as f64).collect();
        assert!(MeasuredRecord::new(unix, vec![900.0; 4], None).is_ok());
        for bad in [1e300, f64::INFINITY] {
            let e =
                MeasuredRecord::new(vec![0.0, 0.1, 0.2, bad], vec![900.0; 4], None).unwrap_err();
            assert_eq!((e.column, e.row), (RecordColumn::Time, 3), "{bad}");
        }
    }
}
