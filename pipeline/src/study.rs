//! Designs compared in one run: a pipeline file's `variants:` section resolved into one [`Plan`]
//! per variant ([`Study`]), each the complete file with the variant's overrides laid over it, and
//! its `sensitivity:` section into a plan per parameter and end ([`sensitivity`]) and its
//! `uncertainty:` section into a plan per sample ([`uncertainty`]); all of them run as one set of
//! cases into `<output>/<variant>/`, `sensitivity/<point>/` and `uncertainty/<sample>/`, with
//! `comparison.*`, `sensitivity.*`, `uncertainty.*` and a report that compares them
//! ([`run_study`]). A file with none of these sections is one plan ([`Pipeline::Plan`]).

mod field_path;
mod outcomes;
pub mod sensitivity;
pub mod uncertainty;

pub use field_path::{
    holds_whole_number, number_of, rates_only, set_number, sets_only_the_stresses, value_at,
    value_at_mut, RATING_ONLY,
};

/// The share of a case's CPU time its stages after the simulation take: the default sweep's
/// output sampling, mesh force, tooth stress, rainflow and damage, 4.1 s of its 14.5 s of
/// stages (`timings.csv`, 2026-12-21), rounded up.
const DOWNSTREAM_SHARE: f64 = 0.3;
use outcomes::{limiting_mode, sensitivity_rows, uncertainty_rows};

use crate::locate::FieldLocations;
use crate::plan::{is_folder_name, lay_over, Lists, Plan, PlanCost, PlanError};
use crate::run::{
    check_recording_target, io_error, run_all_from, CaseSource, OutputKind, RunError, RunOptions,
    RunReport, Staging,
};
use crate::run::{rates_alike, Reuse};
use crate::spec::{SensitivitySpec, UncertaintySpec};
use ptolife_reports::{
    sensitivity_frame, uncertainty_frame, variant_rows, variants_frame, write_csv, write_parquet,
    write_variants_report, SensitivityRow, UncertaintyRow, VariantOutcome, VariantRow,
    VariantsReport,
};
use sensitivity::SensitivityPoint;
use serde_yaml::{Mapping, Value};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use uncertainty::UncertaintyStudy;

/// What a pipeline file asks for: one design, or several compared.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum Pipeline {
    /// A file without `variants`.
    Plan(Plan),
    /// A file with `variants`.
    Study(Study),
}

impl Pipeline {
    /// Every plan the pipeline runs, each with its folder relative to the output folder (empty
    /// for a single plan): the variants, then each sensitivity point's two ends, then the
    /// uncertainty samples. A plan's cases are `<folder>/<mode>/<realization>`.
    pub fn plans(&self) -> Vec<(&Plan, PathBuf)> {
        match self {
            Pipeline::Plan(plan) => vec![(plan, PathBuf::new())],
            Pipeline::Study(study) => study.plans(),
        }
    }

    /// What the pipeline will cost: its cases, their CPU time and the bytes it writes.
    pub fn cost(&self) -> PlanCost {
        match self {
            Pipeline::Plan(plan) => plan.cost(),
            Pipeline::Study(study) => study.cost(),
        }
    }

    /// The complete file, every preset expanded and every default explicit: what the pipeline's
    /// hash is of.
    pub fn resolved_yaml(&self) -> String {
        match self {
            Pipeline::Plan(plan) => plan.resolved_yaml(),
            Pipeline::Study(study) => study.resolved_yaml(),
        }
    }

    /// Parse and resolve the pipeline `text` read from `file`, every variant with it.
    pub fn from_yaml(file: &str, text: &str) -> Result<Self, PlanError> {
        let plan = Plan::from_yaml(file, text)?;
        // The sections read again as values: the typed reading above passed, so what fails
        // here is a corner where the two readings differ (a null where text is expected).
        let section_error = |section: &str, e: serde_yaml::Error| {
            PlanError::of_yaml(file, Some(section.into()), &e)
        };
        let document: Value =
            serde_yaml::from_str(text).map_err(|e| PlanError::of_yaml(file, None, &e))?;
        let variants = match document.get("variants") {
            Some(Value::Mapping(m)) => Some(m.clone()),
            _ => None,
        };
        let sensitivity = document
            .get("sensitivity")
            .map(|s| {
                serde_yaml::from_value::<Option<SensitivitySpec>>(s.clone())
                    .map(Option::unwrap_or_default)
                    .map_err(|e| section_error("sensitivity", e))
            })
            .transpose()?;
        let uncertainty = document
            .get("uncertainty")
            .map(|s| {
                serde_yaml::from_value::<UncertaintySpec>(s.clone())
                    .map_err(|e| section_error("uncertainty", e))
            })
            .transpose()?;
        if variants.is_none() && sensitivity.is_none() && uncertainty.is_none() {
            return Ok(Pipeline::Plan(plan));
        }
        Study::of(
            file,
            text,
            plan,
            Sections {
                variants,
                sensitivity,
                uncertainty,
            },
        )
        .map(Pipeline::Study)
    }
}

/// One design of a study.
#[derive(Debug, Clone)]
pub struct Variant {
    /// Its name, also its folder.
    pub name: String,
    /// Its plan: the complete file with its overrides.
    pub plan: Plan,
}

/// The variants of one pipeline file, the first the reference.
#[derive(Debug, Clone)]
pub struct Study {
    /// The file's `name`.
    pub name: String,
    /// The study's folder; each variant's is in it.
    pub output: PathBuf,
    /// The variants, in the file's order; without a `variants` section, the file itself as
    /// `baseline`.
    pub variants: Vec<Variant>,
    /// The sensitivity points about the first variant.
    pub sensitivity: Vec<SensitivityPoint>,
    /// The uncertainty samples about the first variant.
    pub uncertainty: Option<UncertaintyStudy>,
    /// The complete file with its `variants` section.
    resolved: Value,
}

/// The study sections of a pipeline file.
struct Sections {
    variants: Option<Mapping>,
    sensitivity: Option<SensitivitySpec>,
    uncertainty: Option<UncertaintySpec>,
}

/// Top-level fields a variant may not change: every variant runs the same drive modes and duty
/// cycle, through the same stages, into the study's folder.
const FIXED_FIELDS: [&str; 6] = [
    "name",
    "output",
    "drive_modes",
    "stages",
    "variants",
    "fatigue.duty_cycle",
];

impl Study {
    /// Every plan of the study with its folder in the output folder: the variants, then each
    /// sensitivity point's two ends, then the uncertainty samples.
    pub fn plans(&self) -> Vec<(&Plan, PathBuf)> {
        let mut plans: Vec<(&Plan, PathBuf)> = self
            .variants
            .iter()
            .map(|v| (&v.plan, PathBuf::from(&v.name)))
            .collect();
        for point in &self.sensitivity {
            for (end, plan) in point.plans.iter().enumerate() {
                plans.push((plan, Path::new("sensitivity").join(point.folder(end))));
            }
        }
        for (i, sample) in self
            .uncertainty
            .iter()
            .flat_map(|u| u.samples.iter().enumerate())
        {
            plans.push((
                &sample.plan,
                Path::new("uncertainty").join(UncertaintyStudy::folder(i)),
            ));
        }
        plans
    }

    /// For each of [`Self::plans`], the plan whose cases it takes instead of simulating its own,
    /// and what it takes: the baseline's (the first) stresses and cycles, for a sensitivity
    /// point or uncertainty sample that changes only what rates the stresses ([`RATING_ONLY`]);
    /// its simulation, for one that changes besides only what sets the stresses from it
    /// ([`sets_only_the_stresses`]: an accuracy grade, a shaft, a load factor).
    pub fn rated_from(&self) -> Vec<Option<(usize, Reuse)>> {
        let baseline = &self.variants[0].plan;
        let rated = |paths: &[&str], plan: &Plan| {
            if !rates_alike(plan, baseline) {
                None
            } else if paths.iter().all(|p| rates_only(p)) {
                Some((0, Reuse::Stresses))
            } else if paths.iter().all(|p| sets_only_the_stresses(p)) {
                Some((0, Reuse::Simulation))
            } else {
                None
            }
        };
        let mut from = vec![None; self.variants.len()];
        for point in &self.sensitivity {
            from.extend(point.plans.iter().map(|p| rated(&[&point.path], p)));
        }
        if let Some(u) = &self.uncertainty {
            let paths: Vec<&str> = u.parameters.iter().map(|(p, _)| p.as_str()).collect();
            from.extend(u.samples.iter().map(|s| rated(&paths, &s.plan)));
        }
        from
    }

    fn of(file: &str, text: &str, base: Plan, sections: Sections) -> Result<Self, PlanError> {
        let Sections {
            variants,
            sensitivity,
            uncertainty,
        } = sections;
        let context = PlanContext::new(file, text, &base);
        let error = |path: String, message: String| context.error(path, message);
        if !base.stages.damage {
            let section = if variants.is_some() {
                "variants"
            } else if sensitivity.is_some() {
                "sensitivity"
            } else {
                "uncertainty"
            };
            return Err(error(
                section.into(),
                "expected `stages` to reach `damage`: designs are compared by their lives and \
                 safety factors"
                    .into(),
            ));
        }
        let given = variants.is_some();
        let variants = variants.unwrap_or_else(|| {
            let mut only = Mapping::new();
            only.insert(Value::from("baseline"), Value::Mapping(Mapping::new()));
            only
        });
        if variants.is_empty() {
            return Err(error(
                "variants".into(),
                "expected at least one variant, such as `baseline: {}`".into(),
            ));
        }
        let complete = serde_yaml::to_value(&base.resolved).expect("the plan serialises");
        let mut planned = Vec::new();
        for (key, over) in variants.iter() {
            let name = match key {
                Value::String(s) if is_folder_name(s) => s.clone(),
                other => {
                    return Err(error(
                        "variants".into(),
                        format!(
                            "expected variant names of letters, digits, `-`, `_` and `.` (a \
                             folder each), got `{}`",
                            serde_yaml::to_string(other).unwrap_or_default().trim_end()
                        ),
                    ))
                }
            };
            let at = format!("variants.{name}");
            let over = match over {
                Value::Null => Mapping::new(),
                Value::Mapping(m) => m.clone(),
                _ => {
                    return Err(error(
                        at,
                        "expected a map of the fields this variant changes, or `{}`".into(),
                    ))
                }
            };
            for fixed in FIXED_FIELDS {
                let mut path = fixed.split('.');
                let first = path.next().expect("a field");
                let inner = over.get(first);
                let given = match path.next() {
                    None => inner.is_some(),
                    Some(second) => inner.and_then(|v| v.get(second)).is_some(),
                };
                if given {
                    return Err(error(
                        format!("{at}.{fixed}"),
                        format!(
                            "a variant may not change `{fixed}`: every variant runs the same \
                             drive modes and duty cycle through the same stages"
                        ),
                    ));
                }
            }
            let mut merged = complete.clone();
            lay_over_variant(&mut merged, over);
            let plan = context.resolve(merged, &name).map_err(|e| {
                let path = if e.path.is_empty() {
                    at.clone()
                } else {
                    format!("{at}.{}", e.path)
                };
                error(path, format!("in variant `{name}`: {}", e.message))
            })?;
            planned.push(Variant { name, plan });
        }
        let baseline =
            serde_yaml::to_value(&planned[0].plan.resolved).expect("the plan serialises");
        let sensitivity_points = match &sensitivity {
            Some(spec) => sensitivity::points(spec, &baseline, &planned[0].plan, &context)?,
            None => Vec::new(),
        };
        let uncertainty_study = uncertainty
            .as_ref()
            .map(|spec| uncertainty::study(spec, &baseline, &context))
            .transpose()?;
        let mut resolved = complete;
        if given {
            resolved["variants"] = Value::Mapping(variants);
        }
        if sensitivity.is_some() {
            // Every point as its values, the defaults written out.
            let parameters = sensitivity_points
                .iter()
                .map(|p| crate::spec::SensitivityParameterSpec {
                    path: p.path.clone(),
                    label: (p.label != p.path).then(|| p.label.clone()),
                    low: Some(p.values[0]),
                    high: Some(p.values[1]),
                    relative: None,
                    absolute: None,
                    reason: (!p.reason.is_empty()).then(|| p.reason.clone()),
                })
                .collect();
            resolved["sensitivity"] = serde_yaml::to_value(SensitivitySpec {
                parameters: Some(parameters),
            })
            .expect("the section serialises");
        }
        if let Some(spec) = uncertainty {
            resolved["uncertainty"] = serde_yaml::to_value(spec).expect("the section serialises");
        }
        Ok(Study {
            name: base.name.clone(),
            output: base.output.clone(),
            variants: planned,
            sensitivity: sensitivity_points,
            uncertainty: uncertainty_study,
            resolved,
        })
    }

    /// What the whole study will cost run here: every variant, sensitivity point and
    /// uncertainty sample, and the study's own files. One rated on the baseline's stresses
    /// ([`Self::rated_from`]) simulates nothing and costs next to no CPU; one on its simulation
    /// costs the stages after it ([`DOWNSTREAM_SHARE`]).
    pub fn cost(&self) -> PlanCost {
        let plans = self
            .plans()
            .into_iter()
            .zip(self.rated_from())
            .map(|((plan, _), rated)| {
                let cost = plan.cost();
                match rated {
                    None => cost,
                    Some((_, reuse)) => PlanCost {
                        simulated_s: 0.0,
                        cpu_s: match reuse {
                            Reuse::Stresses => 0.0,
                            Reuse::Simulation => DOWNSTREAM_SHARE * cost.cpu_s,
                        },
                        ..cost
                    },
                }
            })
            .fold(PlanCost::default(), |a, b| a + b);
        PlanCost {
            written_bytes: plans.written_bytes
                + crate::plan::REPORT_BYTES as u64
                + self.resolved_yaml().len() as u64,
            ..plans
        }
    }

    /// The bytes the study writes: every plan's, and its own tables and report (a report's
    /// worth: they are a few rows) and `resolved.yaml`.
    pub fn estimated_bytes(&self) -> u64 {
        self.cost().written_bytes
    }

    /// The study as a pipeline file: the complete file and its `variants` (each variant's own
    /// complete file is the `resolved.yaml` in its folder).
    pub fn resolved_yaml(&self) -> String {
        format!(
            "# Resolved by ptolife {}: every parameter explicit. `ptolife run` on this file\n\
             # reproduces the run.\n{}",
            env!("CARGO_PKG_VERSION"),
            serde_yaml::to_string(&self.resolved).expect("the study serialises")
        )
    }
}

/// What resolving a variant or a sensitivity point needs of the study's file.
pub(crate) struct PlanContext<'a> {
    file: &'a str,
    locations: FieldLocations,
    /// The file's `name` and output folder.
    name: String,
    output: PathBuf,
}

impl<'a> PlanContext<'a> {
    /// The context of `base`, resolved from `text` read from `file`.
    pub(crate) fn new(file: &'a str, text: &str, base: &Plan) -> Self {
        PlanContext {
            file,
            locations: FieldLocations::of(text),
            name: base.name.clone(),
            output: base.output.clone(),
        }
    }

    /// An error at `path` of the study's file.
    pub(crate) fn error(&self, path: String, message: String) -> PlanError {
        PlanError {
            file: self.file.into(),
            location: self.locations.find(&path),
            path,
            message,
        }
    }

    /// The plan of the complete file `doc`, named and placed as `<name>/<folder>`.
    fn resolve(&self, mut doc: Value, folder: &str) -> Result<Plan, PlanError> {
        doc["name"] = Value::String(format!("{}/{folder}", self.name));
        doc["output"] = Value::String(self.output.join(folder).display().to_string());
        let text = serde_yaml::to_string(&doc).expect("a YAML value serialises");
        Plan::from_yaml(self.file, &text)
    }

    /// The plan of a sensitivity point or an uncertainty sample, in `folder` of the study's: the
    /// stages to `damage`, no signals, no recording (its tables are what the study reads of it).
    fn resolve_point(&self, mut doc: Value, folder: &str) -> Result<Plan, PlanError> {
        doc["stages"] = serde_yaml::to_value(&crate::plan::STAGE_CHAIN[..5]).expect("names");
        doc["rerun"] = Value::from("off");
        doc["outputs"]["signals"] = Value::from("off");
        let mut plan = self.resolve(doc, folder)?;
        // Nor its cycles, which the study does not read: the 36 points a design review had
        // before the rating's assumptions joined them would have written 0.9 GB.
        plan.cycles_file = false;
        Ok(plan)
    }
}

impl PlanContext<'_> {
    /// The number field path `path` stands for in `baseline` ([`number_of`]), which `at` (a
    /// section's item) names; an error at `<at>.path` when there is none.
    pub(crate) fn number_at(
        &self,
        baseline: &Value,
        path: &str,
        at: &str,
    ) -> Result<f64, PlanError> {
        number_of(baseline, path).ok_or_else(|| {
            self.error(
                format!("{at}.path"),
                format!(
                    "no number at `{path}` in the complete file (`ptolife validate` prints it)"
                ),
            )
        })
    }
}

/// `over` laid over the complete file `base` as phase 1 lays a file over its presets: mappings
/// field by field, the driveline's lists item by item (by `id`, else by place), every other list
/// whole (an S-N curve, the firing harmonics).
fn lay_over_variant(base: &mut Value, over: Mapping) {
    let Value::Mapping(base) = base else {
        unreachable!("a complete file is a mapping")
    };
    for (key, value) in over {
        let lists = if key.as_str() == Some("driveline") {
            Lists::ByItem
        } else {
            Lists::Replace
        };
        match base.get_mut(&key) {
            Some(slot) => lay_over(slot, value, lists),
            None => {
                base.insert(key, value);
            }
        }
    }
}

/// What a study wrote.
#[derive(Debug)]
pub struct StudyReport {
    /// The study's name.
    pub name: String,
    /// The study's folder.
    pub output: PathBuf,
    /// Each variant's run, in the file's order.
    pub variants: Vec<(String, RunReport)>,
    /// Each variant's outcome over the duty cycle, in the file's order.
    pub outcomes: Vec<VariantOutcome>,
    /// The rows of `comparison.*`.
    pub rows: Vec<VariantRow>,
    /// The rows of `sensitivity.*`.
    pub sensitivity: Vec<SensitivityRow>,
    /// The rows of `uncertainty.*`.
    pub uncertainty: Vec<UncertaintyRow>,
    /// The whole study's wall time.
    pub elapsed: Duration,
}

/// Run every variant, sensitivity point and uncertainty sample of `study` into its folder, as one
/// set of cases, then write `comparison.*`, `sensitivity.*`, `uncertainty.*`, `report.html`/`.md`
/// and `resolved.yaml` beside them; the study's folder replaces the old one only when all of it
/// succeeded.
pub fn run_study(study: &Study, options: &RunOptions) -> Result<StudyReport, RunError> {
    run_study_from(study, options, &CaseSource::Simulate)
}

/// [`run_study`] with the cases' results from `source`.
pub(crate) fn run_study_from(
    study: &Study,
    options: &RunOptions,
    source: &CaseSource,
) -> Result<StudyReport, RunError> {
    let started = Instant::now();
    let output = options
        .output
        .clone()
        .unwrap_or_else(|| study.output.clone());
    for (plan, folder) in study.plans() {
        check_recording_target(plan, &output.join(folder), options.staging.force)?;
    }
    let staging = Staging::new(
        &output,
        OutputKind::Study,
        || study.estimated_bytes(),
        options.staging,
    )?;
    let dir = staging.path();
    // Every plan of the study, its cases on one pool.
    let plans: Vec<(&Plan, PathBuf)> = study
        .plans()
        .into_iter()
        .map(|(plan, folder)| (plan, dir.join(folder)))
        .collect();
    let rated_from = match source {
        CaseSource::Simulate => study.rated_from(),
        CaseSource::Recorded(_) => vec![None; plans.len()],
    };
    let mut reports = run_all_from(&plans, options, source, &rated_from)?.into_iter();
    let variants: Vec<(String, RunReport)> = study
        .variants
        .iter()
        .map(|v| (v.name.clone(), reports.next().expect("a report per plan")))
        .collect();
    let point_reports: Vec<[RunReport; 2]> = study
        .sensitivity
        .iter()
        .map(|_| {
            let mut next = || reports.next().expect("a report per plan");
            [next(), next()]
        })
        .collect();
    let sample_reports: Vec<RunReport> = reports.collect();
    let compared: Vec<VariantOutcome> = study
        .variants
        .iter()
        .zip(&variants)
        .map(|(v, (name, report))| VariantOutcome {
            name: name.clone(),
            duty_cycle: report.duty_cycle.clone(),
            limiting_modes: report
                .duty_cycle
                .iter()
                .map(|row| limiting_mode(&v.plan, &report.damage, row))
                .collect(),
        })
        .collect();
    let required_life_h = study.variants[0].plan.fatigue.rating.required_life_h;
    let rows = variant_rows(&compared, required_life_h);
    let sensitivity = sensitivity_rows(study, &compared[0], &point_reports);
    let uncertainty = uncertainty_rows(study, &compared[0], &sample_reports);
    if let Some((rows, _)) = &uncertainty {
        let mut frame = uncertainty_frame(rows)?;
        write_parquet(&mut frame, &dir.join("uncertainty.parquet"))?;
        write_csv(&mut frame, &dir.join("uncertainty.csv"))?;
    }
    let mut frame = variants_frame(&rows)?;
    write_parquet(&mut frame, &dir.join("comparison.parquet"))?;
    write_csv(&mut frame, &dir.join("comparison.csv"))?;
    if !sensitivity.is_empty() {
        let mut frame = sensitivity_frame(&sensitivity)?;
        write_parquet(&mut frame, &dir.join("sensitivity.parquet"))?;
        write_csv(&mut frame, &dir.join("sensitivity.csv"))?;
    }
    let resolved = dir.join("resolved.yaml");
    std::fs::write(&resolved, study.resolved_yaml()).map_err(io_error(&resolved))?;
    let date = crate::run::utc_date(std::time::SystemTime::now());
    write_variants_report(
        &VariantsReport {
            name: &study.name,
            version: env!("CARGO_PKG_VERSION"),
            date: &date,
            variants: &compared,
            rows: &rows,
            sensitivity: &sensitivity,
            uncertainty: uncertainty.as_ref().map(|(rows, i)| (rows.as_slice(), *i)),
        },
        dir,
    )?;
    staging.commit()?;
    Ok(StudyReport {
        name: study.name.clone(),
        output,
        variants,
        outcomes: compared,
        rows,
        sensitivity,
        uncertainty: uncertainty.map(|(rows, _)| rows).unwrap_or_default(),
        elapsed: started.elapsed(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "name: s\ndriveline: {preset: shao2022}\n\
        drive_modes: {preset: table5, only: [pto540-g01, pto1000-g06]}\n\
        simulation: {duration_s: 0.2, warmup_s: 0.1}\n\
        stages: [simulate, mesh_force, tooth_stress, rainflow, damage]\nrerun: off\n";

    fn study(variants: &str) -> Result<Study, PlanError> {
        match Pipeline::from_yaml("s.yaml", &format!("{BASE}variants:\n{variants}"))? {
            Pipeline::Study(s) => Ok(s),
            Pipeline::Plan(_) => panic!("a file with variants is a study"),
        }
    }

    #[test]
    fn a_variant_lays_its_fields_over_the_complete_file() {
        let s = study("  baseline: {}\n  wider-540:\n    driveline:\n      gears: [{face_width_mm: 36}, {}, {face_width_mm: 36}]\n")
            .unwrap();
        assert_eq!(s.variants.len(), 2);
        let gears = |v: &Variant| v.plan.resolved.driveline.gears.clone().unwrap();
        let (base, wider) = (gears(&s.variants[0]), gears(&s.variants[1]));
        assert_eq!(base[0].face_width_mm.unwrap().0, 28.0);
        // Gears 1 and 3 widened, the others and every other field of gear 1 kept.
        assert_eq!(wider[0].face_width_mm.unwrap().0, 36.0);
        assert_eq!(wider[2].face_width_mm.unwrap().0, 36.0);
        assert_eq!(wider[1], base[1]);
        assert_eq!(wider[0].teeth, base[0].teeth);
        assert_eq!(s.variants[1].plan.output, PathBuf::from("out/s/wider-540"));
        assert_eq!(s.variants[1].plan.modes.len(), 2);
        // The study's file reads back as the same study.
        let again = match Pipeline::from_yaml("r.yaml", &s.resolved_yaml()).unwrap() {
            Pipeline::Study(again) => again,
            Pipeline::Plan(_) => panic!("resolved.yaml keeps the variants"),
        };
        assert_eq!(
            again.variants[1].plan.resolved_yaml(),
            s.variants[1].plan.resolved_yaml()
        );
    }

    #[test]
    fn lists_other_than_the_gears_are_replaced_whole() {
        let s = study(
            "  two-orders:\n    excitation:\n      engine:\n        harmonics: [{order: 3, amplitude_ratio: 0.5, phase_rad: 0}]\n",
        )
        .unwrap();
        assert_eq!(s.variants[0].plan.harmonics.len(), 1);
    }

    #[test]
    fn a_bad_variant_is_refused_naming_the_variant_the_field_and_the_line() {
        let e =
            study("  baseline: {}\n  wider:\n    driveline:\n      gears: [{face_widht_mm: 36}]\n")
                .unwrap_err();
        assert!(
            e.path.starts_with("variants.wider.driveline.gears[0]"),
            "{e}"
        );
        assert!(
            e.message.contains("variant `wider`") && e.message.contains("face_widht_mm"),
            "{e}"
        );
        // The bad key itself: line 11 (`      gears: [...]` after the 6 base lines, `variants:`,
        // `baseline`, `wider` and `driveline`), column 16.
        assert_eq!(
            e.location.map(|l| (l.line, l.column)),
            Some((11, 16)),
            "{e}"
        );
        let e =
            study("  baseline: {}\n  thin:\n    driveline:\n      gears: [{face_width_mm: -1}]\n")
                .unwrap_err();
        assert!(
            e.path.starts_with("variants.thin.driveline.gears[0]"),
            "{e}"
        );
        let e =
            study("  fewer:\n    drive_modes: {preset: table5, only: [pto540-g01]}\n").unwrap_err();
        assert_eq!(e.path, "variants.fewer.drive_modes", "{e}");
        assert_eq!(e.location.map(|l| l.line), Some(9), "{e}");
        let e =
            study("  other-hours:\n    fatigue: {duty_cycle: {preset: uniform}}\n").unwrap_err();
        assert_eq!(e.path, "variants.other-hours.fatigue.duty_cycle", "{e}");
        let e = study("  ../up: {}\n").unwrap_err();
        assert_eq!(e.path, "variants", "{e}");
        let e = study("  scalar: 3\n").unwrap_err();
        assert_eq!(e.path, "variants.scalar", "{e}");
    }

    #[test]
    fn the_default_sensitivity_is_every_assumed_parameter_at_its_range() {
        let text = BASE.replace("rerun: off\n", "rerun: off\nsensitivity: {}\n");
        let Pipeline::Study(s) = Pipeline::from_yaml("s.yaml", &text).unwrap() else {
            panic!("a file with a sensitivity section is a study")
        };
        assert_eq!(s.variants.len(), 1);
        assert_eq!(s.variants[0].name, "baseline");
        assert_eq!(s.sensitivity.len(), sensitivity::DEFAULT_PARAMETERS.len());
        let friction = s
            .sensitivity
            .iter()
            .find(|p| p.path == "driveline.friction_coefficient")
            .unwrap();
        assert_eq!((friction.value, friction.values), (0.06, [0.04, 0.08]));
        // The rating's assumptions are in the set: the material's grade moves its whole curve
        // (ISO 6336-5's ML to ME), an accuracy grade stays a whole number.
        let point = |path: &str| s.sensitivity.iter().find(|p| p.path == path).unwrap();
        let contact = point("fatigue.material.contact");
        assert_eq!((contact.value, contact.values), (1500.0, [1300.0, 1650.0]));
        let curve = |p: &Plan| p.fatigue.rating.contact.points().to_vec();
        let (ml, mq) = (curve(&contact.plans[0]), curve(&s.variants[0].plan));
        for ((n, at_ml), (m, at_mq)) in ml.iter().zip(&mq) {
            assert_eq!(n, m);
            assert!(
                (at_ml / at_mq - 1300.0 / 1500.0).abs() < 1e-12,
                "{ml:?} {mq:?}"
            );
        }
        let grade = point("driveline.gears[0].accuracy_grade");
        assert_eq!((grade.value, grade.values), (7.0, [6.0, 8.0]));
        let accuracy = |p: &Plan| p.resolved.driveline.gears.clone().unwrap()[0].accuracy_grade;
        assert_eq!(
            (accuracy(&grade.plans[0]), accuracy(&grade.plans[1])),
            (Some(6), Some(8))
        );
        assert_eq!(grade.label, "accuracy grade of gear 1");
        // With modes of the 540 position only, the sleeve into gear 4 and the drag of the 1000
        // position move nothing, and are left out.
        let only_540 = text.replace("pto540-g01, pto1000-g06", "pto540-g01");
        let Pipeline::Study(s) = Pipeline::from_yaml("s.yaml", &only_540).unwrap() else {
            panic!("a file with a sensitivity section is a study")
        };
        let paths: Vec<&str> = s.sensitivity.iter().map(|p| p.path.as_str()).collect();
        // So are the accuracy grades of gears 2 and 4, which no 540 mode loads.
        assert_eq!(
            paths.len(),
            sensitivity::DEFAULT_PARAMETERS.len() - 4,
            "{paths:?}"
        );
        assert!(!paths
            .iter()
            .any(|p| p.contains("gears[1].accuracy") || p.contains("gears[3].accuracy")));
        assert!(paths.contains(&"driveline.gears[2].accuracy_grade"));
        assert!(paths.contains(&"driveline.couplings[sleeve-540].stiffness_nm_per_rad"));
        assert!(!paths
            .iter()
            .any(|p| p.contains("sleeve-1000") || p.contains("pto1000")));
        let mass = &s.sensitivity[0];
        assert_eq!(mass.path, "driveline.gears[0].lumped_mass_kg");
        assert!(
            (mass.values[0] - 0.7 * 3.8).abs() < 1e-12
                && (mass.values[1] - 1.3 * 3.8).abs() < 1e-12
        );
        // Each end is a plan of its own, with the parameter changed and nothing else.
        let gear1 = |p: &Plan| p.resolved.driveline.gears.clone().unwrap()[0].clone();
        let (low, base) = (gear1(&mass.plans[0]), gear1(&s.variants[0].plan));
        assert_eq!(low.lumped_mass_kg.unwrap().0, mass.values[0]);
        assert_eq!(low.teeth, base.teeth);
        assert!(!mass.plans[0].stages.report && mass.plans[0].recording.is_none());
        assert_eq!(
            mass.plans[1].output,
            PathBuf::from("out/s/sensitivity/driveline-gears-0-lumped_mass_kg-high")
        );
    }

    /// `BASE` with the uncertainty section `section`.
    fn with_uncertainty(section: &str) -> Result<Pipeline, PlanError> {
        let text = BASE.replace(
            "rerun: off\n",
            &format!("rerun: off\nuncertainty:\n{section}"),
        );
        Pipeline::from_yaml("s.yaml", &text)
    }

    #[test]
    fn uncertain_parameters_are_checked_before_anything_runs() {
        let with = |section: &str| with_uncertainty(section).map(|_| ());
        let e = with(
            "  parameters:\n    - { path: driveline.friction_coefficient, distribution: normal }\n",
        )
        .unwrap_err();
        assert_eq!(e.path, "uncertainty.parameters[0].std", "{e}");
        let e = with("  parameters:\n    - { path: driveline.nothing, distribution: uniform, low: 0, high: 1 }\n")
            .unwrap_err();
        assert_eq!(e.path, "uncertainty.parameters[0].path", "{e}");
        let e = with("  samples: 1\n  parameters:\n    - { path: driveline.friction_coefficient, distribution: log_normal, sigma: 0.1 }\n")
            .unwrap_err();
        assert_eq!(e.path, "uncertainty.samples", "{e}");
        // A sample outside what the plan accepts names the sample and its values.
        let e = with("  samples: 4\n  parameters:\n    - { path: \"driveline.bodies[engine].inertia_kg_m2\", distribution: uniform, low: -2, high: -1 }\n")
            .unwrap_err();
        assert!(
            e.path == "uncertainty"
                && e.message
                    .contains("driveline.bodies[engine].inertia_kg_m2 = -"),
            "{e}"
        );
    }

    #[test]
    fn a_sample_reuses_what_its_parameters_leave_alone_and_a_grade_is_drawn_whole() {
        let with = |parameters: &str| match with_uncertainty(&format!(
            "  samples: 6\n  parameters:\n{parameters}"
        ))
        .unwrap()
        {
            Pipeline::Study(s) => s,
            Pipeline::Plan(_) => panic!("a file with uncertainty is a study"),
        };
        let material = "    - { path: fatigue.material.contact, distribution: uniform, low: 1300, high: 1650 }\n";
        let grade = "    - { path: \"driveline.gears[0].accuracy_grade\", distribution: uniform, low: 5.5, high: 8.5 }\n";
        // The baseline is simulated; the samples of the material alone are rated on it.
        let s = with(material);
        let rated = Some((0, Reuse::Stresses));
        assert_eq!(
            s.rated_from(),
            [None, rated, rated, rated, rated, rated, rated]
        );
        // With a grade beside it, which sets the load factors and so the stresses, each takes
        // the baseline's simulation, and its own stages after it.
        let s = with(&format!("{material}{grade}"));
        let shared = Some((0, Reuse::Simulation));
        assert_eq!(
            s.rated_from(),
            [None, shared, shared, shared, shared, shared, shared]
        );
        // With the friction beside them, which moves the dynamics, none is.
        let friction = "    - { path: driveline.friction_coefficient, distribution: uniform, low: 0.04, high: 0.08 }\n";
        let s = with(&format!("{material}{grade}{friction}"));
        assert!(s.rated_from().iter().all(Option::is_none));
        let s = with(&format!("{material}{grade}"));
        // Each grade drawn is a whole number from 6 to 8, recorded as the plan ran it.
        let samples = &s.uncertainty.as_ref().unwrap().samples;
        let mut grades = Vec::new();
        for sample in samples {
            let drawn = sample.values[1];
            assert!(
                drawn.fract() == 0.0 && (6.0..=8.0).contains(&drawn),
                "{drawn}"
            );
            let planned = sample.plan.resolved.driveline.gears.clone().unwrap()[0].accuracy_grade;
            assert_eq!(planned, Some(drawn as u32));
            grades.push(drawn);
        }
        // Six Latin-hypercube strata of 5.5–8.5 give each grade twice.
        grades.sort_by(f64::total_cmp);
        assert_eq!(grades, [6.0, 6.0, 7.0, 7.0, 8.0, 8.0]);
    }
}
