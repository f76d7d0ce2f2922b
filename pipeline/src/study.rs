//! Designs compared in one run: a pipeline file's `variants:` section resolved into one [`Plan`]
//! per variant ([`Study`]), each the complete file with the variant's overrides laid over it, and
//! run one after the other into `<output>/<variant>/` with `comparison.*` and a report that
//! compares them ([`run_study`]). A file without `variants` is one plan ([`Pipeline::Plan`]).

use crate::locate::FieldLocations;
use crate::plan::{Plan, PlanError};
use crate::run::{io_error, run, RunError, RunOptions, RunReport, Staging};
use ptolife_reports::{
    variant_rows, variants_frame, write_csv, write_parquet, write_variants_report, DamageRow,
    VariantOutcome, VariantRow, VariantsReport,
};
use ptolife_stages::fatigue::damage::GearDutyCycle;
use serde_yaml::{Mapping, Value};
use std::path::PathBuf;
use std::time::{Duration, Instant};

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
    /// Parse and resolve the pipeline `text` read from `file`, every variant with it.
    pub fn from_yaml(file: &str, text: &str) -> Result<Self, PlanError> {
        let plan = Plan::from_yaml(file, text)?;
        match Study::variants_of(text) {
            None => Ok(Pipeline::Plan(plan)),
            Some(variants) => Study::of(file, text, plan, variants).map(Pipeline::Study),
        }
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
    /// The variants, in the file's order.
    pub variants: Vec<Variant>,
    /// The complete file with its `variants` section.
    resolved: Value,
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
    /// The `variants` section of `text`, when it has one (`text` already parsed as a pipeline).
    fn variants_of(text: &str) -> Option<Mapping> {
        let value: Value = serde_yaml::from_str(text).ok()?;
        match value.get("variants")? {
            Value::Mapping(m) => Some(m.clone()),
            _ => None,
        }
    }

    fn of(file: &str, text: &str, base: Plan, variants: Mapping) -> Result<Self, PlanError> {
        let locations = FieldLocations::of(text);
        let error = |path: String, message: String| PlanError {
            file: file.into(),
            location: locations.find(&path),
            path,
            message,
        };
        if !base.stages.damage {
            return Err(error(
                "variants".into(),
                "expected `stages` to reach `damage`: variants are compared by their lives and \
                 safety factors"
                    .into(),
            ));
        }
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
            lay_over_variant(&mut merged, Value::Mapping(over), "");
            merged["name"] = Value::String(format!("{}/{name}", base.name));
            merged["output"] = Value::String(base.output.join(&name).display().to_string());
            let text = serde_yaml::to_string(&merged).expect("a YAML value serialises");
            let plan = Plan::from_yaml(file, &text).map_err(|e| {
                let path = if e.path.is_empty() {
                    at.clone()
                } else {
                    format!("{at}.{}", e.path)
                };
                error(path, format!("in variant `{name}`: {}", e.message))
            })?;
            planned.push(Variant { name, plan });
        }
        let mut resolved = complete;
        resolved["variants"] = Value::Mapping(variants);
        Ok(Study {
            name: base.name.clone(),
            output: base.output.clone(),
            variants: planned,
            resolved,
        })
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

/// A name that is one folder, on any system.
fn is_folder_name(s: &str) -> bool {
    !s.is_empty()
        && !s.starts_with('.')
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

/// `over` laid over `base`: mappings field by field, the driveline's gears item by item (they are
/// numbered by their position), every other list whole (an S-N curve, the firing harmonics).
fn lay_over_variant(base: &mut Value, over: Value, path: &str) {
    match (base, over) {
        (Value::Mapping(base), Value::Mapping(over)) => {
            for (key, value) in over {
                let inner = match &key {
                    Value::String(k) if path.is_empty() => k.clone(),
                    Value::String(k) => format!("{path}.{k}"),
                    _ => path.to_string(),
                };
                match base.get_mut(&key) {
                    Some(slot) => lay_over_variant(slot, value, &inner),
                    None => {
                        base.insert(key, value);
                    }
                }
            }
        }
        (Value::Sequence(base), Value::Sequence(over)) if path == "driveline.gears" => {
            for (i, value) in over.into_iter().enumerate() {
                match base.get_mut(i) {
                    Some(slot) => lay_over_variant(slot, value, &format!("{path}[{i}]")),
                    None => base.push(value),
                }
            }
        }
        (slot, value) => *slot = value,
    }
}

/// What a study wrote.
#[derive(Debug)]
pub struct StudyReport {
    /// The study's folder.
    pub output: PathBuf,
    /// Each variant's run, in the file's order.
    pub variants: Vec<(String, RunReport)>,
    /// Each variant's outcome over the duty cycle, in the file's order.
    pub outcomes: Vec<VariantOutcome>,
    /// The rows of `comparison.*`.
    pub rows: Vec<VariantRow>,
    /// The whole study's wall time.
    pub elapsed: Duration,
}

/// Run every variant of `study` into its folder, then write `comparison.csv`/`.parquet`,
/// `report.html`/`.md` and `resolved.yaml` beside them; the study's folder replaces the old one
/// only when all of it succeeded.
pub fn run_study(study: &Study, options: &RunOptions) -> Result<StudyReport, RunError> {
    let started = Instant::now();
    let output = options
        .output
        .clone()
        .unwrap_or_else(|| study.output.clone());
    let staging = Staging::new(&output)?;
    let mut variants = Vec::new();
    for variant in &study.variants {
        let report = run(
            &variant.plan,
            &RunOptions {
                output: Some(staging.path().join(&variant.name)),
                ..options.clone()
            },
        )?;
        variants.push((variant.name.clone(), report));
    }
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
    let dir = staging.path();
    let mut frame = variants_frame(&rows)?;
    write_parquet(&mut frame, &dir.join("comparison.parquet"))?;
    write_csv(&mut frame, &dir.join("comparison.csv"))?;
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
        },
        dir,
    )?;
    staging.commit()?;
    Ok(StudyReport {
        output,
        variants,
        outcomes: compared,
        rows,
        elapsed: started.elapsed(),
    })
}

/// The drive mode with the largest share of `row`'s duty-cycle damage (hours × damage per hour);
/// `None` when no mode adds any.
fn limiting_mode(plan: &Plan, damage: &[DamageRow], row: &GearDutyCycle) -> Option<String> {
    plan.modes
        .iter()
        .zip(&plan.fatigue.duty_hours)
        .filter_map(|(planned, &hours)| {
            let id = &planned.mode.id;
            damage
                .iter()
                .find(|d| &d.mode_id == id && d.gear == row.gear && d.failure_mode == row.failure)
                .map(|d| (id, hours * d.damage_per_hour))
        })
        .filter(|(_, share)| *share > 0.0)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(id, _)| id.clone())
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
}
