//! `ptolife calibrate`: the pipeline's `calibration.unknowns` (field paths with bounds) fitted so
//! that simulated statistics match a bench's (a targets file of drive mode, statistic, value and
//! weight), by argmin's Nelder–Mead on a weighted least-squares objective of relative errors. The
//! bounds hold by construction: the simplex moves in u, and each unknown is
//! low + (high − low)·(1 + sin u)/2.

use crate::plan::{Plan, PlanError};
use crate::run::{io_error, run, OutputKind, RunError, RunOptions, Staging, StagingPolicy};
use crate::spec::{CalibrationSpec, DriveModesSpec};
use crate::study::{set_number, PlanContext};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use ptolife_reports::summary_numbers;
use serde_yaml::Value;
use std::cell::RefCell;
use std::path::{Path, PathBuf};

/// Unknowns at most: Nelder–Mead's simplex has one vertex more than unknowns, and each vertex
/// is a run of every target's drive mode.
pub const MAX_UNKNOWNS: usize = 4;

/// One measured statistic to match.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// The drive mode.
    pub mode_id: String,
    /// A column of `summary.csv` (`accel_lateral_rms_g_gear2`, `mesh_force_std_n_2-4`, …).
    pub statistic: String,
    /// The measured value.
    pub value: f64,
    /// Its weight in the objective (default 1).
    pub weight: f64,
}

/// An unknown's value before and after the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedUnknown {
    /// Field path.
    pub path: String,
    /// Bounds.
    pub bounds: [f64; 2],
    /// The pipeline's value, and the fitted one.
    pub values: [f64; 2],
}

impl FittedUnknown {
    /// Whether the fit ended within 1 % of the range from a bound: the targets may want a value
    /// beyond it.
    pub fn at_bound(&self) -> bool {
        let [low, high] = self.bounds;
        let margin = 0.01 * (high - low);
        self.values[1] <= low + margin || self.values[1] >= high - margin
    }
}

/// A target before and after the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedTarget {
    /// The target.
    pub target: Target,
    /// The simulated statistic with the pipeline's values, and with the fitted ones.
    pub simulated: [f64; 2],
}

impl FittedTarget {
    /// The fit's relative error.
    pub fn error(&self) -> f64 {
        (self.simulated[1] - self.target.value) / self.target.value
    }
}

/// What a calibration found.
#[derive(Debug, Clone)]
pub struct CalibrationReport {
    /// Every unknown.
    pub unknowns: Vec<FittedUnknown>,
    /// Every target.
    pub targets: Vec<FittedTarget>,
    /// The objective, Σ w·(relative error)², before and after.
    pub objective: [f64; 2],
    /// Runs of the targets' drive modes it took.
    pub evaluations: usize,
    /// The relative error within which a target counts as met.
    pub tolerance: f64,
    /// The complete pipeline with the fitted values, with a comment of where they came from.
    pub calibrated_yaml: String,
}

impl CalibrationReport {
    /// `calibration.csv`: every target before and after, and whether the fit meets it.
    pub fn targets_csv(&self) -> String {
        let mut out = String::from(
            "mode_id,statistic,measured,weight,before,after,error_before,error_after,met\n",
        );
        for t in &self.targets {
            let error_before = (t.simulated[0] - t.target.value) / t.target.value;
            out.push_str(&format!(
                "{},{},{},{},{},{},{},{},{}\n",
                t.target.mode_id,
                t.target.statistic,
                t.target.value,
                t.target.weight,
                t.simulated[0],
                t.simulated[1],
                error_before,
                t.error(),
                t.error().abs() <= self.tolerance
            ));
        }
        out
    }

    /// The targets not met within the tolerance.
    pub fn unmet(&self) -> impl Iterator<Item = &FittedTarget> {
        self.targets
            .iter()
            .filter(|t| t.error().abs() > self.tolerance)
    }
}

/// Why a calibration could not be done.
#[derive(Debug, thiserror::Error)]
pub enum CalibrationError {
    /// The pipeline or the targets are not usable (exit 2).
    #[error("{0}")]
    Input(#[from] PlanError),
    /// A run failed (exit 1).
    #[error("{0}")]
    Run(#[from] RunError),
    /// The optimiser stopped with an error.
    #[error("calibration: {0}")]
    Optimiser(String),
}

/// Read a targets file: `mode_id,statistic,value[,weight]` with a header, `#` lines skipped.
pub fn read_targets(path: &str, text: &str) -> Result<Vec<Target>, PlanError> {
    let error = |line: usize, column: usize, message: String| PlanError {
        file: path.into(),
        path: String::new(),
        location: Some(crate::locate::Location { line, column }),
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((h, header)) = lines.next() else {
        return Err(error(
            1,
            1,
            "expected a header `mode_id,statistic,value[,weight]`".into(),
        ));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if names.len() < 3
        || names[..3] != ["mode_id", "statistic", "value"]
        || names.get(3).is_some_and(|w| *w != "weight")
    {
        return Err(error(
            h + 1,
            1,
            format!("expected the header `mode_id,statistic,value[,weight]`, got `{header}`"),
        ));
    }
    let mut targets = Vec::new();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(error(
                i + 1,
                1,
                format!("expected {} fields, got {}", names.len(), cells.len()),
            ));
        }
        let number = |k: usize| {
            cells[k]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v != 0.0)
                .ok_or_else(|| {
                    let column = line.split(',').take(k).map(|c| c.len() + 1).sum::<usize>() + 1;
                    error(
                        i + 1,
                        column,
                        format!(
                            "{}: expected a finite number other than 0, got `{}`",
                            names[k], cells[k]
                        ),
                    )
                })
        };
        targets.push(Target {
            mode_id: cells[0].to_string(),
            statistic: cells[1].to_string(),
            value: number(2)?,
            weight: if names.len() == 4 { number(3)? } else { 1.0 },
        });
    }
    if targets.is_empty() {
        return Err(error(
            h + 1,
            1,
            "expected at least one target below the header".into(),
        ));
    }
    Ok(targets)
}

/// The objective's state: the complete file restricted to the targets' modes, and where runs go.
struct Fit<'a> {
    file: &'a str,
    doc: Value,
    unknowns: Vec<(String, [f64; 2])>,
    targets: &'a [Target],
    work: PathBuf,
    threads: Option<usize>,
    evaluations: RefCell<usize>,
}

impl Fit<'_> {
    fn value(u: f64, [low, high]: [f64; 2]) -> f64 {
        low + (high - low) * 0.5 * (1.0 + u.sin())
    }

    fn angle(x: f64, [low, high]: [f64; 2]) -> f64 {
        // Start inside the bounds, where sin is not flat.
        let s = (2.0 * (x - low) / (high - low) - 1.0).clamp(-0.95, 0.95);
        s.asin()
    }

    /// The plan of the targets' runs with the unknowns at `x`.
    fn plan(&self, x: &[f64]) -> Result<Plan, PlanError> {
        let mut doc = self.doc.clone();
        for ((path, _), &v) in self.unknowns.iter().zip(x) {
            set_number(&mut doc, path, v);
        }
        let text = serde_yaml::to_string(&doc).expect("a YAML value serialises");
        Plan::from_yaml(self.file, &text)
    }

    /// The simulated statistics of the targets with the unknowns at `x`.
    fn simulate(&self, x: &[f64]) -> Result<Vec<f64>, CalibrationError> {
        *self.evaluations.borrow_mut() += 1;
        let plan = self.plan(x)?;
        let report = run(
            &plan,
            &RunOptions {
                // Inside the calibration's staging folder, which the outer lock covers.
                output: Some(self.work.join("run")),
                threads: self.threads,
                progress: false,
                staging: Default::default(),
            },
        )?;
        let wanted: Vec<(&str, &str)> = self
            .targets
            .iter()
            .map(|t| (t.mode_id.as_str(), t.statistic.as_str()))
            .collect();
        summary_numbers(&report.rows, &wanted)
            .into_iter()
            .zip(self.targets)
            .map(|(value, t)| {
                value.ok_or_else(|| {
                    CalibrationError::Optimiser(format!(
                        "no number `{}` in the summary of {}",
                        t.statistic, t.mode_id
                    ))
                })
            })
            .collect()
    }

    fn objective(&self, simulated: &[f64]) -> f64 {
        self.targets
            .iter()
            .zip(simulated)
            .map(|(t, s)| t.weight * ((s - t.value) / t.value).powi(2))
            .sum()
    }
}

/// The objective as argmin sees it: of the angles u.
struct Objective<'f, 'a>(&'f Fit<'a>);

impl CostFunction for Objective<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Self::Param) -> Result<f64, argmin::core::Error> {
        let fit = self.0;
        let x: Vec<f64> = u
            .iter()
            .zip(&fit.unknowns)
            .map(|(&u, (_, b))| Fit::value(u, *b))
            .collect();
        let simulated = fit
            .simulate(&x)
            .map_err(|e| argmin::core::Error::msg(e.to_string()))?;
        Ok(fit.objective(&simulated))
    }
}

/// How to calibrate.
#[derive(Debug, Clone, Default)]
pub struct CalibrateOptions {
    /// Worker threads (default: one per core).
    pub threads: Option<usize>,
    /// What to do about the output folder and other runs of it.
    pub staging: StagingPolicy,
}

/// Where the target's runs go in the calibration's staging folder (removed before it is
/// committed).
const RUNS: &str = ".runs";

/// Fit the unknowns of the pipeline `text` (read from `file`) to `targets` and write
/// `calibrated.yaml` and `calibration.csv` into `out`, staged and swapped in whole like a run's
/// outputs. The output folder is checked (ptolife's to replace, room for the runs) before the
/// first run; the targets' drive modes run inside its staging folder, replaced at every
/// evaluation.
pub fn calibrate(
    file: &str,
    text: &str,
    targets: &[Target],
    out: &Path,
    options: &CalibrateOptions,
) -> Result<CalibrationReport, CalibrationError> {
    let base = Plan::from_yaml(file, text)?;
    let context = PlanContext::new(file, text, &base);
    let error = |path: String, message: String| context.error(path, message);
    let document: Value = serde_yaml::from_str(text).expect("parsed as a pipeline above");
    let Some(spec) = document
        .get("calibration")
        .map(|c| serde_yaml::from_value::<CalibrationSpec>(c.clone()).expect("parsed above"))
    else {
        return Err(error(
            String::new(),
            "expected a `calibration` section with the `unknowns` to fit".into(),
        )
        .into());
    };
    if spec.unknowns.is_empty() || spec.unknowns.len() > MAX_UNKNOWNS {
        return Err(error(
            "calibration.unknowns".into(),
            format!(
                "expected 1 to {MAX_UNKNOWNS} unknowns, got {}",
                spec.unknowns.len()
            ),
        )
        .into());
    }
    let mut doc = serde_yaml::to_value(&base.resolved).expect("the plan serialises");
    let mut unknowns = Vec::new();
    let mut start = Vec::new();
    for (i, u) in spec.unknowns.iter().enumerate() {
        let at = format!("calibration.unknowns[{i}]");
        let x = context.number_at(&doc, &u.path, &at)?;
        if !(u.low.is_finite() && u.high.is_finite() && u.low < u.high) {
            return Err(error(
                at,
                format!(
                    "expected a finite low below the high, got {} and {}",
                    u.low, u.high
                ),
            )
            .into());
        }
        unknowns.push((u.path.clone(), [u.low, u.high]));
        start.push(x);
    }
    // Only the targets' drive modes, through `mesh_force`, with nothing but the tables written.
    let DriveModesSpec::List(modes) = &base.resolved.drive_modes else {
        unreachable!("a resolved plan lists its modes")
    };
    for t in targets {
        if !modes.iter().any(|m| m.id == t.mode_id) {
            return Err(error(
                "drive_modes".into(),
                format!(
                    "the targets name drive mode `{}`, which the pipeline does not run",
                    t.mode_id
                ),
            )
            .into());
        }
    }
    let kept: Vec<_> = modes
        .iter()
        .filter(|m| targets.iter().any(|t| t.mode_id == m.id))
        .cloned()
        .collect();
    doc["drive_modes"] = serde_yaml::to_value(DriveModesSpec::List(kept)).expect("modes serialise");
    doc["stages"] = serde_yaml::to_value(["simulate", "mesh_force"]).expect("names");
    doc["rerun"] = Value::from("off");
    doc["outputs"]["signals"] = Value::from("off");
    if let Some(duty) = doc.get_mut("fatigue").and_then(|f| f.get_mut("duty_cycle")) {
        // The shares name every mode of the file; the calibration runs a few.
        *duty = serde_yaml::to_value(crate::spec::DutyCycleSpec {
            preset: Some("uniform".into()),
            hours: None,
            shares: None,
        })
        .expect("serialises");
    }
    let mut fit = Fit {
        file,
        doc,
        unknowns,
        targets,
        work: PathBuf::new(),
        threads: options.threads,
        evaluations: RefCell::new(0),
    };
    // Each evaluation's run replaces the last, both on disk during the swap; the calibrated
    // file is no larger than a run's resolved.yaml, which a run's estimate holds.
    let bytes = 2 * fit.plan(&start)?.estimated_bytes();
    let staging = Staging::new(out, OutputKind::Calibration, || bytes, options.staging)?;
    fit.work = staging.path().join(RUNS);
    let before = fit.simulate(&start)?;
    let u0: Vec<f64> = start
        .iter()
        .zip(&fit.unknowns)
        .map(|(&x, (_, b))| Fit::angle(x, *b))
        .collect();
    let mut simplex = vec![u0.clone()];
    for i in 0..u0.len() {
        let mut vertex = u0.clone();
        vertex[i] += 0.6;
        simplex.push(vertex);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-8)
        .map_err(|e| CalibrationError::Optimiser(e.to_string()))?;
    let result = Executor::new(Objective(&fit), solver)
        .configure(|state| state.max_iters(u64::from(spec.max_iterations)))
        .run()
        .map_err(|e| CalibrationError::Optimiser(e.to_string()))?;
    let best_u = result
        .state()
        .get_best_param()
        .cloned()
        .ok_or_else(|| CalibrationError::Optimiser("no parameter evaluated".into()))?;
    let fitted: Vec<f64> = best_u
        .iter()
        .zip(&fit.unknowns)
        .map(|(&u, (_, b))| Fit::value(u, *b))
        .collect();
    let after = fit.simulate(&fitted)?;
    let evaluations = *fit.evaluations.borrow();
    let objective = [fit.objective(&before), fit.objective(&after)];
    let unknowns: Vec<FittedUnknown> = fit
        .unknowns
        .iter()
        .zip(start.iter().zip(&fitted))
        .map(|((path, bounds), (&b, &a))| FittedUnknown {
            path: path.clone(),
            bounds: *bounds,
            values: [b, a],
        })
        .collect();
    let mut calibrated = serde_yaml::to_value(&base.resolved).expect("the plan serialises");
    for u in &unknowns {
        set_number(&mut calibrated, &u.path, u.values[1]);
    }
    let header: String = std::iter::once(format!(
        "# Calibrated by ptolife {} from {file}: Nelder–Mead on Σ w·((simulated − measured)/measured)² over {} targets, {} runs; objective {:.4e} → {:.4e}.\n",
        env!("CARGO_PKG_VERSION"),
        targets.len(),
        evaluations,
        objective[0],
        objective[1]
    ))
    .chain(unknowns.iter().map(|u| {
        format!(
            "# {} = {} (was {}; bounds {} … {}{})\n",
            u.path,
            u.values[1],
            u.values[0],
            u.bounds[0],
            u.bounds[1],
            if u.at_bound() { "; at a bound" } else { "" }
        )
    }))
    .collect();
    let calibrated_yaml = header + &serde_yaml::to_string(&calibrated).expect("serialises");
    let report = CalibrationReport {
        unknowns,
        targets: targets
            .iter()
            .zip(before.iter().zip(&after))
            .map(|(t, (&b, &a))| FittedTarget {
                target: t.clone(),
                simulated: [b, a],
            })
            .collect(),
        objective,
        evaluations,
        tolerance: spec.tolerance.0,
        calibrated_yaml,
    };
    std::fs::remove_dir_all(&fit.work).map_err(io_error(&fit.work))?;
    for (name, text) in [
        ("calibrated.yaml", report.calibrated_yaml.clone()),
        ("calibration.csv", report.targets_csv()),
    ] {
        let path = staging.path().join(name);
        std::fs::write(&path, text).map_err(io_error(&path))?;
    }
    staging.commit()?;
    Ok(report)
}
