//! The Rerun recording (docs/recording.md): which signal goes to which entity path in which unit, the
//! min/max decimation of every series, its size, and the per-mode recorder that sends the series
//! as columns. Opening and closing the stream is the run's.

use ptolife_stages::dynamics::signal::{Owner, Quantity, Signal, SignalBlock, SignalLayout};
use ptolife_stages::dynamics::speed::rad_per_s_to_rpm;
use ptolife_stages::fatigue::from_to::FromToMatrix;
use ptolife_stages::fatigue::histories::StressHistory;
use ptolife_stages::fatigue::tooth_stress::{ToothSample, INDEX_STEPS_PER_SAMPLE};
use ptolife_stages::fatigue::vocabulary::FailureMode;
use rerun::blueprint::{
    BarChartView, Blueprint, ContainerLike, Grid, Horizontal, Tabs, TensorView, TextDocumentView,
    TimePanel, TimeSeriesView,
};
use rerun::external::ndarray::{Array1, Array2};
use rerun::{RecordingStream, Scalars, SeriesLines, Tensor, TextDocument, TimeColumn};

/// The recording's timeline: seconds since the start of the analysed window.
pub const TIMELINE: &str = "time";

/// Bytes of `.rrd` per recorded point of a series: its value, its time and its row id (8, 8 and
/// 16 bytes) after the file's LZ4 compression, and the chunks' share. Measured on the default
/// run: 194.2 MB for 8.64 million points at decimation 13 (docs/validation.md, "Recording").
pub const BYTES_PER_POINT: f64 = 22.5;

/// Without `rerun.decimation`, the smallest decimation that keeps the recording under this many
/// bytes: a file a viewer loads in seconds, and a tenth of the run's Parquet signals at most.
pub const RECORDING_BUDGET_BYTES: f64 = 150e6;

/// A `rerun.decimation` that would write more than this is refused: the viewer holds the whole
/// recording in memory.
pub const RECORDING_LIMIT_BYTES: f64 = 2e9;

/// Points a series holds before it is sent as one chunk: large enough that the chunk overhead is
/// small, small enough that an hour-long run holds a few MB per mode.
const FLUSH_POINTS: usize = 16_384;

/// One recorded series of the simulator's signals.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalSeries {
    /// Column in the signal layout.
    pub column: usize,
    /// Entity path below the mode, `mesh/1-3/force` ([`Signal::entity_path`]).
    pub entity: String,
    /// The series' name in the viewer, with its unit.
    pub label: String,
    /// Factor from the column's SI unit to the recorded unit.
    pub scale: f64,
    /// The plot of the recording's layout that shows it.
    pub view: String,
}

/// The simulator's signals as recorded series: every signal that has an entity path (the angles
/// have none: they grow without bound and their rates are recorded as the speeds).
pub fn signal_series(layout: &SignalLayout) -> Vec<SignalSeries> {
    layout
        .signals()
        .iter()
        .enumerate()
        .filter_map(|(column, signal)| {
            let entity = signal.entity_path()?;
            let (label, scale, view) = presentation(signal)?;
            Some(SignalSeries {
                column,
                entity,
                label,
                scale,
                view,
            })
        })
        .collect()
}

/// A signal's name in the viewer, the factor to its recorded unit, and its plot.
fn presentation(signal: &Signal) -> Option<(String, f64, String)> {
    let same = 1.0;
    let micrometres = 1e6;
    let gear = |body: &str, direction: &str, what: &str, unit: &str| {
        format!("{body} {direction} {what} [{unit}]")
    };
    Some(match (&signal.owner, signal.quantity) {
        (Owner::Excitation, Quantity::EngineTorque) => (
            "engine torque [N·m]".into(),
            same,
            "excitation [N·m]".into(),
        ),
        (Owner::Excitation, Quantity::LoadTorque) => {
            ("load torque [N·m]".into(), same, "excitation [N·m]".into())
        }
        (Owner::Body(body), Quantity::Speed) => (
            format!("{body} speed [r/min]"),
            rad_per_s_to_rpm(1.0),
            "speed [r/min]".into(),
        ),
        (Owner::Body(body), Quantity::LateralDisplacement) => (
            gear(body, "lateral", "displacement", "µm"),
            micrometres,
            "displacement [µm]".into(),
        ),
        (Owner::Body(body), Quantity::VerticalDisplacement) => (
            gear(body, "vertical", "displacement", "µm"),
            micrometres,
            "displacement [µm]".into(),
        ),
        (Owner::Body(body), Quantity::LateralAcceleration) => (
            gear(body, "lateral", "accel", "g"),
            same,
            "acceleration [g]".into(),
        ),
        (Owner::Body(body), Quantity::VerticalAcceleration) => (
            gear(body, "vertical", "accel", "g"),
            same,
            "acceleration [g]".into(),
        ),
        (Owner::Mesh(pair), quantity) => {
            let (leaf, unit, view) = match quantity {
                Quantity::MeshForce => ("force", "N", "force and friction"),
                Quantity::MeshFriction => ("friction", "N", "force and friction"),
                Quantity::MeshStiffness => ("stiffness", "N/m", "stiffness"),
                Quantity::MeshFrictionLoss => ("friction loss", "W", "friction loss"),
                Quantity::TransmissionError => {
                    return Some((
                        format!("mesh {pair} transmission error [µm]"),
                        micrometres,
                        format!("mesh {pair} transmission error [µm]"),
                    ))
                }
                _ => return None,
            };
            (
                format!("mesh {pair} {leaf} [{unit}]"),
                same,
                format!("mesh {pair} {view} [{unit}]"),
            )
        }
        _ => return None,
    })
}

/// One recorded tooth stress series: a loaded gear's root or flank.
#[derive(Debug, Clone, PartialEq)]
pub struct StressSeries {
    /// The history's stress signal.
    pub signal: Signal,
    /// The series' name in the viewer.
    pub label: String,
}

/// The stress series of a mode's `histories`, in history order.
pub fn stress_series(histories: &[StressHistory]) -> Vec<StressSeries> {
    histories
        .iter()
        .map(|h| {
            let what = match &h.signal.owner {
                Owner::Flank(gear, flank) => format!("{gear} {} {}", flank.name(), h.failure),
                _ => format!("{} {}", h.gear, h.failure),
            };
            StressSeries {
                signal: h.signal.clone(),
                label: format!("{what} stress [MPa]"),
            }
        })
        .collect()
}

/// Series a mode records: its signals' and, with the tooth stresses, one per stress history
/// (`histories`).
pub fn recorded_series(layout: &SignalLayout, histories: Option<&[StressHistory]>) -> usize {
    signal_series(layout).len() + histories.map_or(0, <[StressHistory]>::len)
}

/// Points a series of `samples` output samples keeps at `decimation`: every sample at 1, else
/// two per window of `decimation` samples (its smallest and its largest), and the last window's
/// one sample when it has only one.
pub fn recorded_points(samples: usize, decimation: u32) -> usize {
    let n = decimation.max(1) as usize;
    if n == 1 {
        return samples;
    }
    let rest = samples % n;
    2 * (samples / n) + rest.min(2)
}

/// Estimated `.rrd` bytes of `series` series of `samples` output samples each at `decimation`.
pub fn recording_bytes(series: usize, samples: usize, decimation: u32) -> f64 {
    series as f64 * recorded_points(samples, decimation) as f64 * BYTES_PER_POINT
}

/// The smallest decimation whose recording fits [`RECORDING_BUDGET_BYTES`].
pub fn budget_decimation(series: usize, samples: usize) -> u32 {
    // Two points per window: start from the window that halves the points to the budget's and
    // step up over the rounding.
    let all = recording_bytes(series, samples, 1);
    let mut n = ((2.0 * all / RECORDING_BUDGET_BYTES).floor() as u32).max(1);
    while n < u32::MAX && recording_bytes(series, samples, n) > RECORDING_BUDGET_BYTES {
        n += 1;
    }
    // A window of two keeps every sample, as does one.
    if n == 2 {
        1
    } else {
        n
    }
}

/// Keeps the smallest and the largest sample of every window of `n` consecutive samples, in
/// time order, at their own times: the envelope an oscilloscope's peak detection draws, so that
/// the peaks the fatigue rating sees stay in the recording at any decimation. Windows start at
/// the first sample, so the points do not depend on how the samples were split into blocks.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakDecimator {
    n: usize,
    seen: usize,
    /// (position in the window, time, value) of the window's first smallest sample.
    low: (usize, f64, f64),
    /// … and of its last largest sample, so that a constant window keeps two points.
    high: (usize, f64, f64),
}

/// The points of one series waiting to be sent.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SeriesPoints {
    /// Seconds since the start of the analysed window.
    pub time_s: Vec<f64>,
    /// Values in the series' unit.
    pub values: Vec<f64>,
}

impl SeriesPoints {
    fn push(&mut self, time_s: f64, value: f64) {
        self.time_s.push(time_s);
        self.values.push(value);
    }

    fn len(&self) -> usize {
        self.values.len()
    }
}

impl PeakDecimator {
    /// A decimator over windows of `n` samples (at least 1).
    pub fn new(n: u32) -> Self {
        Self {
            n: n.max(1) as usize,
            seen: 0,
            low: (0, 0.0, f64::INFINITY),
            high: (0, 0.0, f64::NEG_INFINITY),
        }
    }

    /// Take in one sample; a completed window's points go to `out`.
    pub fn push(&mut self, time_s: f64, value: f64, out: &mut SeriesPoints) {
        if self.n == 1 {
            out.push(time_s, value);
            return;
        }
        if value < self.low.2 {
            self.low = (self.seen, time_s, value);
        }
        if value >= self.high.2 {
            self.high = (self.seen, time_s, value);
        }
        self.seen += 1;
        if self.seen == self.n {
            self.finish(out);
        }
    }

    /// Emit the window in progress, if it has begun.
    pub fn finish(&mut self, out: &mut SeriesPoints) {
        if self.seen == 0 {
            return;
        }
        let (first, second) = if self.low.0 <= self.high.0 {
            (self.low, self.high)
        } else {
            (self.high, self.low)
        };
        out.push(first.1, first.2);
        if second.0 != first.0 {
            out.push(second.1, second.2);
        }
        *self = Self::new(self.n as u32);
    }
}

/// A gear's stress at the output samples: the largest of its teeth's stresses there in magnitude,
/// with its sign (an idler's root is compressed by its second mesh), from the tooth samples of the
/// `tooth_stress` stage (teeth out of contact carry none).
#[derive(Debug, Clone, PartialEq)]
struct GearStressTrace {
    /// Tooth-sample index steps per output sample.
    steps_per_output: u64,
    /// The output sample in progress.
    next: u64,
    largest_pa: f64,
}

impl GearStressTrace {
    fn new(steps_per_output: u64) -> Self {
        Self {
            steps_per_output,
            next: 0,
            largest_pa: 0.0,
        }
    }

    /// Take in one tooth sample (in time order); every output sample before it is complete and
    /// goes to `done` as (output sample, stress \[Pa\]).
    fn push(&mut self, index: u64, stress_pa: f64, done: &mut impl FnMut(u64, f64)) {
        if !index.is_multiple_of(self.steps_per_output) {
            return;
        }
        self.complete_until(index / self.steps_per_output, done);
        if stress_pa.abs() > self.largest_pa.abs() {
            self.largest_pa = stress_pa;
        }
    }

    /// Complete every output sample before `sample`.
    fn complete_until(&mut self, sample: u64, done: &mut impl FnMut(u64, f64)) {
        while self.next < sample {
            done(self.next, self.largest_pa);
            self.largest_pa = 0.0;
            self.next += 1;
        }
    }
}

/// Why the recording could not be sent.
#[derive(Debug, thiserror::Error)]
#[error("the Rerun recording: {0}")]
pub struct RecordingError(String);

impl RecordingError {
    pub(crate) fn of(e: impl std::fmt::Display) -> Self {
        Self(e.to_string())
    }
}

/// One series being recorded: where, how decimated, and its points not yet sent.
#[derive(Debug)]
struct Series {
    entity: String,
    decimator: PeakDecimator,
    points: SeriesPoints,
}

impl Series {
    fn new(mode_id: &str, entity: &str, decimation: u32) -> Self {
        Self {
            entity: format!("{mode_id}/{entity}"),
            decimator: PeakDecimator::new(decimation),
            points: SeriesPoints::default(),
        }
    }

    /// Send the points held, if there are `at_least` of them.
    fn send(&mut self, stream: &RecordingStream, at_least: usize) -> Result<(), RecordingError> {
        if self.points.len() < at_least.max(1) {
            return Ok(());
        }
        let points = std::mem::take(&mut self.points);
        stream
            .send_columns(
                self.entity.as_str(),
                [TimeColumn::new_duration_secs(TIMELINE, points.time_s)],
                Scalars::new(points.values)
                    .columns_of_unit_batches()
                    .map_err(RecordingError::of)?,
            )
            .map_err(RecordingError::of)
    }
}

/// Records one drive mode: its signals block by block and the engaged gears' stresses sample by
/// sample, each decimated and sent in chunks of [`FLUSH_POINTS`].
#[derive(Debug)]
pub struct ModeRecorder {
    stream: RecordingStream,
    mode_id: String,
    signals: Vec<(SignalSeries, Series)>,
    /// (trace, series) of each stress history; empty without tooth stresses.
    stresses: Vec<(GearStressTrace, Series)>,
    output_rate_hz: f64,
}

impl ModeRecorder {
    /// A recorder of mode `mode_id`'s signals of `layout`, at `output_rate_hz`, decimated by
    /// `decimation`; with `stress`, the mode's stress histories and the tooth stress stage's
    /// oversampling, also their stresses. Names each series in the viewer.
    pub fn new(
        stream: RecordingStream,
        mode_id: &str,
        layout: &SignalLayout,
        output_rate_hz: f64,
        decimation: u32,
        stress: Option<(&[StressHistory], u32)>,
    ) -> Result<Self, RecordingError> {
        let signals: Vec<(SignalSeries, Series)> = signal_series(layout)
            .into_iter()
            .map(|s| {
                let series = Series::new(mode_id, &s.entity, decimation);
                (s, series)
            })
            .collect();
        let mut names: Vec<(String, String)> = signals
            .iter()
            .map(|(s, series)| (series.entity.clone(), s.label.clone()))
            .collect();
        let mut stresses = Vec::new();
        if let Some((histories, oversampling)) = stress {
            let steps = INDEX_STEPS_PER_SAMPLE * u64::from(oversampling);
            for s in stress_series(histories) {
                let entity = s.signal.entity_path().expect("a stress has an entity");
                let series = Series::new(mode_id, &entity, decimation);
                names.push((series.entity.clone(), s.label));
                stresses.push((GearStressTrace::new(steps), series));
            }
        }
        for (entity, label) in names {
            stream
                .log_static(entity, &SeriesLines::new().with_names([label]))
                .map_err(RecordingError::of)?;
        }
        Ok(Self {
            stream,
            mode_id: mode_id.to_string(),
            signals,
            stresses,
            output_rate_hz,
        })
    }

    /// The mode it records.
    pub fn mode_id(&self) -> &str {
        &self.mode_id
    }

    /// Take in one block of output samples.
    pub fn push(&mut self, block: &SignalBlock) -> Result<(), RecordingError> {
        for (signal, series) in &mut self.signals {
            let column = &block.columns[signal.column];
            for (&t, &v) in block.time_s.iter().zip(column) {
                series
                    .decimator
                    .push(t, v * signal.scale, &mut series.points);
            }
        }
        self.send(FLUSH_POINTS)
    }

    /// Take in one tooth sample of the `tooth_stress` stage.
    pub fn stress(&mut self, sample: &ToothSample) {
        let rate = self.output_rate_hz;
        if let Some((trace, series)) = self.stresses.get_mut(sample.history as usize) {
            trace.push(sample.index, sample.stress_pa, &mut |j, pa| {
                series
                    .decimator
                    .push(j as f64 / rate, pa * 1e-6, &mut series.points)
            });
        }
    }

    /// Complete the series of a mode of `output_samples` samples and send what is left.
    pub fn finish(mut self, output_samples: usize) -> Result<(), RecordingError> {
        let rate = self.output_rate_hz;
        for (trace, series) in &mut self.stresses {
            let Series {
                decimator, points, ..
            } = series;
            trace.complete_until(output_samples as u64, &mut |j, pa| {
                decimator.push(j as f64 / rate, pa * 1e-6, points)
            });
        }
        for series in self.series_mut() {
            let Series {
                decimator, points, ..
            } = series;
            decimator.finish(points);
        }
        self.send(1)
    }

    fn series_mut(&mut self) -> impl Iterator<Item = &mut Series> {
        self.signals
            .iter_mut()
            .map(|(_, s)| s)
            .chain(self.stresses.iter_mut().map(|(_, s)| s))
    }

    fn send(&mut self, at_least: usize) -> Result<(), RecordingError> {
        let stream = self.stream.clone();
        for series in self.series_mut() {
            series.send(&stream, at_least)?;
        }
        Ok(())
    }
}

/// What the recording shows of a tooth's cycles.
#[derive(Debug, Clone, PartialEq)]
pub enum RecordedRainflow<'a> {
    /// The from-to matrix \[MPa\], its classes from zero.
    FromTo(&'a FromToMatrix),
    /// Counts per range class, when only the ranges are kept: (lower edge, count) \[MPa\] of every
    /// occupied bin of `width_mpa`.
    Ranges {
        /// The bins.
        bins: Vec<(f64, f64)>,
        /// Their width \[MPa\].
        width_mpa: f64,
    },
}

/// Range classes of a binned tooth's rainflow tensor.
const RANGE_CLASSES: usize = 40;

/// Record a gear's worst tooth's rainflow matrix of its stress `stress` at
/// `/{mode_id}/rainflow/{gear}/{failure}`: a 2-D tensor of from-to counts, or a 1-D tensor of
/// counts per range class when the run kept only ranges. The dimension names say the classes.
pub fn record_rainflow(
    stream: &RecordingStream,
    mode_id: &str,
    stress: &Signal,
    tooth: u32,
    matrix: &RecordedRainflow,
) -> Result<(), RecordingError> {
    let entity = format!(
        "{mode_id}/{}",
        stress
            .rainflow_entity_path()
            .expect("a tooth stress has a rainflow matrix")
    );
    let tensor = match matrix {
        RecordedRainflow::FromTo(matrix) => {
            if matrix.is_empty() {
                return Ok(());
            }
            let dense = matrix.dense();
            let classes = dense.len();
            let counts = Array2::from_shape_fn((classes, classes), |(f, t)| dense[f][t]);
            let top = classes as f64 * matrix.width();
            Tensor::try_from(counts)
                .map_err(RecordingError::of)?
                .with_dim_names([
                    format!("from: tooth {tooth}, 0–{top:.0} MPa in {classes} classes"),
                    format!("to: 0–{top:.0} MPa in {classes} classes"),
                ])
        }
        RecordedRainflow::Ranges { bins, width_mpa } => {
            let Some(top) = bins.iter().map(|b| b.0 + width_mpa).reduce(f64::max) else {
                return Ok(());
            };
            let class_width = top / RANGE_CLASSES as f64;
            let mut counts = Array1::<f64>::zeros(RANGE_CLASSES);
            for &(lower, n) in bins {
                let class = ((lower / class_width) as usize).min(RANGE_CLASSES - 1);
                counts[class] += n;
            }
            Tensor::try_from(counts)
                .map_err(RecordingError::of)?
                .with_dim_names([format!(
                    "range: tooth {tooth}, 0–{top:.0} MPa in {RANGE_CLASSES} classes"
                )])
        }
    };
    stream
        .log_static(entity, &tensor)
        .map_err(RecordingError::of)
}

/// The limiting gear's damage per hour in its failure mode, mode by mode.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitingDamage<'a> {
    /// The gear.
    pub gear: &'a str,
    /// Its failure mode.
    pub failure: FailureMode,
    /// (mode id, damage per hour \[1/h\]) in the plan's order.
    pub per_mode: Vec<(String, f64)>,
}

/// Record the run's summary: `/summary/damage_per_hour`, one bar per mode (in the plan's order,
/// from 1) of the limiting gear's damage per hour in its failure mode, with the order in
/// `/summary/modes`; and the report as `/summary/report`.
pub fn record_summary(
    stream: &RecordingStream,
    limiting: Option<LimitingDamage>,
    report_markdown: Option<&str>,
) -> Result<(), RecordingError> {
    if let Some(LimitingDamage {
        gear,
        failure,
        per_mode,
    }) = limiting
    {
        let values: Vec<f64> = per_mode.iter().map(|(_, d)| *d).collect();
        let abscissa: Vec<f64> = (1..=per_mode.len()).map(|i| i as f64).collect();
        stream
            .log_static(
                "summary/damage_per_hour",
                &rerun::BarChart::new(values).with_abscissa(abscissa),
            )
            .map_err(RecordingError::of)?;
        let mut modes = format!(
            "# Damage per hour of {gear} in {failure}\n\nBar | mode | damage per hour\n---|---|---\n"
        );
        for (i, (mode, d)) in per_mode.iter().enumerate() {
            modes.push_str(&format!("{} | {mode} | {d:.4e}\n", i + 1));
        }
        stream
            .log_static("summary/modes", &TextDocument::from_markdown(modes))
            .map_err(RecordingError::of)?;
    }
    if let Some(markdown) = report_markdown {
        stream
            .log_static("summary/report", &TextDocument::from_markdown(markdown))
            .map_err(RecordingError::of)?;
    }
    Ok(())
}

/// What the recording's layout shows of one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedMode {
    /// The mode's id, the first part of its entity paths.
    pub mode_id: String,
    /// Its signals' series.
    pub signals: Vec<SignalSeries>,
    /// The loaded meshes, `1-3` or `2-4`.
    pub loaded_meshes: Vec<String>,
    /// The stress series, when the tooth stresses are recorded.
    pub stresses: Option<Vec<StressSeries>>,
    /// Whether their worst teeth's rainflow matrices are.
    pub rainflow: bool,
}

/// The recording's default layout: a summary tab (the damage bars, the bars' modes and the
/// report), then one tab per mode with a plot per quantity and unit — the loads, the engaged
/// mesh and the tooth stresses first, the idle mesh last — and the rainflow matrices.
pub fn blueprint(modes: &[RecordedMode]) -> Blueprint {
    let mut tabs: Vec<ContainerLike> = vec![Horizontal::new([
        BarChartView::new("damage per hour")
            .with_origin("/summary/damage_per_hour")
            .into(),
        TextDocumentView::new("modes")
            .with_origin("/summary/modes")
            .into(),
        TextDocumentView::new("report")
            .with_origin("/summary/report")
            .into(),
    ])
    .with_name("summary")
    .into()];
    for mode in modes {
        let id = &mode.mode_id;
        // The plots in order of first appearance, each with its series.
        let mut views: Vec<(String, Vec<String>)> = Vec::new();
        let mut add = |view: &str, entity: String| match views.iter_mut().find(|v| v.0 == view) {
            Some(v) => v.1.push(entity),
            None => views.push((view.to_string(), vec![entity])),
        };
        for s in &mode.signals {
            add(&s.view, format!("/{id}/{}", s.entity));
        }
        let mut rainflow = Vec::new();
        if let Some(stresses) = &mode.stresses {
            for s in stresses {
                let entity = s.signal.entity_path().expect("a stress has an entity");
                add("tooth stress [MPa]", format!("/{id}/{entity}"));
                if !mode.rainflow {
                    continue;
                }
                let matrix = s
                    .signal
                    .rainflow_entity_path()
                    .expect("a stress has a matrix");
                let name = s.label.trim_end_matches(" stress [MPa]");
                rainflow.push(
                    TensorView::new(format!("{name} rainflow"))
                        .with_origin(format!("/{id}/{matrix}"))
                        .into(),
                );
            }
        }
        order_plots(&mut views, &mode.loaded_meshes);
        let plots = views.into_iter().map(|(view, entities)| {
            TimeSeriesView::new(view)
                .with_origin(format!("/{id}"))
                .with_contents(entities)
                .into()
        });
        tabs.push(
            Grid::new(plots.chain(rainflow))
                .with_grid_columns(3)
                .with_name(id.clone())
                .into(),
        );
    }
    Blueprint::new(Tabs::new(tabs))
        .with_time_panel(TimePanel::new().with_timeline(TIMELINE))
        .with_auto_views(false)
}

/// Put what the fatigue result rests on first: the loads, then the loaded meshes and the tooth
/// stresses, then the vibration, and the idle mesh last; in layout order within each.
fn order_plots(views: &mut [(String, Vec<String>)], loaded_meshes: &[String]) {
    let loaded: Vec<String> = loaded_meshes.iter().map(|m| format!("mesh {m} ")).collect();
    views.sort_by_key(|(view, _)| match view.as_str() {
        v if v.starts_with("excitation") || v.starts_with("speed") => 0,
        v if loaded.iter().any(|l| v.starts_with(l.as_str())) || v.starts_with("tooth stress") => 1,
        v if v.starts_with("mesh ") => 3,
        _ => 2,
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decimate(values: &[f64], n: u32, blocks: &[usize]) -> SeriesPoints {
        let mut d = PeakDecimator::new(n);
        let mut out = SeriesPoints::default();
        let mut start = 0;
        for &len in blocks.iter().chain(std::iter::once(&values.len())) {
            let end = (start + len).min(values.len());
            for (i, &v) in values.iter().enumerate().take(end).skip(start) {
                d.push(i as f64, v, &mut out);
            }
            start = end;
        }
        d.finish(&mut out);
        out
    }

    #[test]
    fn decimation_keeps_each_windows_extremes_in_time_order() {
        let values = [3.0, 1.0, 4.0, 1.0, 5.0, 9.0, 2.0, 6.0, 5.0, 3.0, 5.0];
        let out = decimate(&values, 4, &[]);
        // Windows [3,1,4,1], [5,9,2,6], [5,3,5]: min then max or max then min, by time.
        assert_eq!(out.time_s, vec![1.0, 2.0, 5.0, 6.0, 9.0, 10.0]);
        assert_eq!(out.values, vec![1.0, 4.0, 9.0, 2.0, 3.0, 5.0]);
        assert_eq!(out.len(), recorded_points(values.len(), 4));
    }

    #[test]
    fn decimation_does_not_depend_on_the_blocks() {
        let values: Vec<f64> = (0..1000).map(|i| ((i * 37) % 101) as f64).collect();
        let whole = decimate(&values, 7, &[]);
        let split = decimate(&values, 7, &[3, 250, 1, 500]);
        assert_eq!(whole, split);
        assert_eq!(whole.len(), recorded_points(1000, 7));
    }

    #[test]
    fn point_counts_cover_full_constant_and_single_sample_windows() {
        // A constant window keeps its first and last samples, so every full window gives two.
        let constant = decimate(&[2.0; 9], 4, &[]);
        assert_eq!(constant.time_s, vec![0.0, 3.0, 4.0, 7.0, 8.0]);
        assert_eq!(recorded_points(9, 4), 5);
        assert_eq!(recorded_points(10, 4), 6);
        assert_eq!(recorded_points(10, 1), 10);
        // Windows of two keep every sample.
        assert_eq!(
            decimate(&[1.0, 2.0, 3.0], 2, &[]).values,
            vec![1.0, 2.0, 3.0]
        );
        assert_eq!(
            decimate(&[1.0, 2.0, 3.0], 1, &[]).values,
            vec![1.0, 2.0, 3.0]
        );
    }

    #[test]
    fn the_budget_decimation_is_the_smallest_that_fits() {
        // The default run: 24 modes × 39 series of 60 000 samples.
        let (series, samples) = (24 * 39, 60_000);
        let n = budget_decimation(series, samples);
        assert_eq!(n, 17);
        assert!(recording_bytes(series, samples, n) <= RECORDING_BUDGET_BYTES);
        assert!(recording_bytes(series, samples, n - 1) > RECORDING_BUDGET_BYTES);
        // A short run keeps every sample.
        assert_eq!(budget_decimation(39, 3000), 1);
        // An hour of 24 modes still fits, in wider windows.
        let hour = budget_decimation(series, 3600 * 6000);
        assert!(recording_bytes(series, 3600 * 6000, hour) <= RECORDING_BUDGET_BYTES);
        assert!(recording_bytes(series, 3600 * 6000, hour - 1) > RECORDING_BUDGET_BYTES);
    }

    #[test]
    fn gear_stress_is_the_largest_tooth_at_each_output_sample() {
        // Oversampling 2: output samples every 2·INDEX_STEPS_PER_SAMPLE index steps.
        let step = 2 * INDEX_STEPS_PER_SAMPLE;
        let mut trace = GearStressTrace::new(step);
        let mut done = Vec::new();
        let mut record = |j: u64, pa: f64| done.push((j, pa));
        trace.push(0, 5.0, &mut record);
        trace.push(0, 7.0, &mut record);
        // Between output samples (a fine sample and a contact change): not output samples.
        trace.push(INDEX_STEPS_PER_SAMPLE, 100.0, &mut record);
        trace.push(step + 3, 100.0, &mut record);
        // No tooth sample at output sample 1 (nothing in contact): zero.
        trace.push(2 * step, 4.0, &mut record);
        // An idler's root: the compressed tooth is the larger in magnitude, and keeps its sign.
        trace.push(3 * step, 30.0, &mut record);
        trace.push(3 * step, -45.0, &mut record);
        trace.complete_until(4, &mut record);
        assert_eq!(done, vec![(0, 7.0), (1, 0.0), (2, 4.0), (3, -45.0)]);
    }

    #[test]
    fn a_modes_plots_start_with_its_loads_engaged_mesh_and_stresses() {
        let names = [
            "excitation [N·m]",
            "speed [r/min]",
            "displacement [µm]",
            "acceleration [g]",
            "mesh 1-3 force and friction [N]",
            "mesh 1-3 stiffness [N/m]",
            "mesh 2-4 force and friction [N]",
            "mesh 2-4 stiffness [N/m]",
            "tooth stress [MPa]",
        ];
        let mut views: Vec<(String, Vec<String>)> =
            names.iter().map(|n| (n.to_string(), Vec::new())).collect();
        order_plots(&mut views, &["2-4".to_string()]);
        let order: Vec<&str> = views.iter().map(|v| v.0.as_str()).collect();
        assert_eq!(
            order,
            [
                "excitation [N·m]",
                "speed [r/min]",
                "mesh 2-4 force and friction [N]",
                "mesh 2-4 stiffness [N/m]",
                "tooth stress [MPa]",
                "displacement [µm]",
                "acceleration [g]",
                "mesh 1-3 force and friction [N]",
                "mesh 1-3 stiffness [N/m]",
            ]
        );
    }

    #[test]
    fn signal_series_name_every_signal_but_the_angles() {
        let layout = SignalLayout::new(vec![
            Signal::excitation(Quantity::EngineTorque),
            Signal::excitation(Quantity::LoadTorque),
            Signal::body("engine", Quantity::Angle),
            Signal::body("engine", Quantity::Speed),
            Signal::body("gear1", Quantity::LateralDisplacement),
            Signal::body("gear1", Quantity::VerticalAcceleration),
            Signal::mesh("1-3", Quantity::MeshStiffness),
        ]);
        let series = signal_series(&layout);
        let entities: Vec<&str> = series.iter().map(|s| s.entity.as_str()).collect();
        assert_eq!(
            entities,
            [
                "excitation/engine_torque",
                "excitation/load_torque",
                "speed/engine",
                "displacement/gear1/lateral",
                "accel/gear1/vertical",
                "mesh/1-3/stiffness"
            ]
        );
        assert_eq!(series[2].column, 3);
        assert!((series[2].scale - 30.0 / std::f64::consts::PI).abs() < 1e-12);
        assert_eq!(series[3].scale, 1e6);
        assert_eq!(series[3].label, "gear1 lateral displacement [µm]");
        assert_eq!(series[4].label, "gear1 vertical accel [g]");
        assert_eq!(series[5].view, "mesh 1-3 stiffness [N/m]");
    }
}
