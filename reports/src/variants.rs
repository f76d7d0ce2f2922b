//! Designs side by side: the rows of `comparison.*` (each variant's gears over the duty cycle,
//! against the first variant) and the study's `report.html`/`report.md`, which opens with them.

use crate::error::{polars_error, TableError};
use crate::report::{escape, fixed, write_file, ReportError, Table};
use crate::tables::RowColumns;
use polars::prelude::*;
use ptolife_stages::fatigue::damage::{limiting_duty_cycle, GearDutyCycle};
use ptolife_stages::fatigue::vocabulary::FailureMode;
use std::fmt::Write as _;
use std::path::Path;

/// One gear in one failure mode of one variant over the duty cycle, against the first variant: a
/// row of `comparison.*`.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantRow {
    /// The variant's name.
    pub variant: String,
    /// The gear, by its body name.
    pub gear: String,
    /// Bending or contact.
    pub failure_mode: FailureMode,
    /// Duty-cycle hours to damage 1 \[h\].
    pub life_hours: f64,
    /// Safety factor on stress at the required life over the duty cycle.
    pub safety_factor: Option<f64>,
    /// The drive mode with the largest share of the gear's duty-cycle damage; `None` when it
    /// accumulates none.
    pub limiting_mode: Option<String>,
    /// The required life \[h\].
    pub required_life_h: f64,
    /// Life over the first variant's for the same gear and failure mode (1 when both are
    /// infinite).
    pub life_ratio: f64,
    /// Safety factor minus the first variant's, when both have one.
    pub safety_factor_change: Option<f64>,
}

impl VariantRow {
    /// Whether the gear lasts the required life.
    pub fn meets_required_life(&self) -> bool {
        self.life_hours >= self.required_life_h
    }
}

/// What one variant's run gave over the duty cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantOutcome {
    /// The variant's name.
    pub name: String,
    /// Each gear in each failure mode over the duty cycle.
    pub duty_cycle: Vec<GearDutyCycle>,
    /// For each of those rows, the drive mode with the largest share of its damage.
    pub limiting_modes: Vec<Option<String>>,
}

/// The comparison rows of `variants` against the first.
pub fn variant_rows(variants: &[VariantOutcome], required_life_h: f64) -> Vec<VariantRow> {
    let Some(first) = variants.first() else {
        return Vec::new();
    };
    let reference = &first.duty_cycle;
    let mut rows = Vec::new();
    for v in variants {
        let name = &v.name;
        for (row, limiting_mode) in v.duty_cycle.iter().zip(&v.limiting_modes) {
            let same = reference
                .iter()
                .find(|r| r.gear == row.gear && r.flanks == row.flanks && r.failure == row.failure);
            let (life, safety) = (row.damage.life_hours, row.damage.safety_factor);
            let life_ratio = match same.map(|r| r.damage.life_hours) {
                Some(l) if l.is_infinite() && life.is_infinite() => 1.0,
                Some(l) => life / l,
                None => f64::NAN,
            };
            rows.push(VariantRow {
                variant: name.clone(),
                gear: row.gear.clone(),
                failure_mode: row.failure,
                life_hours: life,
                safety_factor: safety,
                limiting_mode: limiting_mode.clone(),
                required_life_h,
                life_ratio,
                safety_factor_change: same
                    .and_then(|r| r.damage.safety_factor)
                    .zip(safety)
                    .map(|(r, s)| s - r),
            });
        }
    }
    rows
}

/// `comparison.*`: one row per variant × gear × failure mode.
pub fn variants_frame(rows: &[VariantRow]) -> Result<DataFrame, TableError> {
    let columns = RowColumns(rows);
    DataFrame::new_infer_height(vec![
        columns.text("variant", |r| &r.variant),
        columns.text("gear", |r| &r.gear),
        columns.text("failure_mode", |r| r.failure_mode.name()),
        columns.number("life_hours", |r| r.life_hours),
        columns.optional("safety_factor", |r| r.safety_factor),
        Column::new(
            "limiting_mode".into(),
            rows.iter()
                .map(|r| r.limiting_mode.as_deref())
                .collect::<Vec<Option<&str>>>(),
        ),
        columns.number("required_life_h", |r| r.required_life_h),
        Column::new(
            "meets_required_life".into(),
            rows.iter()
                .map(VariantRow::meets_required_life)
                .collect::<Vec<bool>>(),
        ),
        columns.number("life_ratio", |r| r.life_ratio),
        columns.optional("safety_factor_change", |r| r.safety_factor_change),
    ])
    .map_err(polars_error("comparison"))
}

/// One parameter of a sensitivity study: the baseline's limiting gear and failure mode at the
/// parameter's low and high value: a row of `sensitivity.*`.
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityRow {
    /// Field path of the parameter.
    pub parameter: String,
    /// What it is, in words.
    pub label: String,
    /// Why this range.
    pub reason: String,
    /// The baseline's value, the low and the high.
    pub value: f64,
    /// The low value.
    pub low: f64,
    /// The high value.
    pub high: f64,
    /// The baseline's limiting gear.
    pub gear: String,
    /// Its failure mode.
    pub failure_mode: FailureMode,
    /// Its duty-cycle life at the baseline, the low and the high value \[h\].
    pub life_hours: [f64; 3],
    /// Its safety factor at the baseline, the low and the high value.
    pub safety_factor: [Option<f64>; 3],
    /// The required life \[h\].
    pub required_life_h: f64,
}

impl SensitivityRow {
    /// d ln(y) / d ln(p) between the low and the high end: ln(y_high/y_low) / ln(high/low), or
    /// over (high − low)/value when the parameter is not positive; `None` when y is not finite
    /// and positive at both ends.
    fn elasticity(&self, low: f64, high: f64) -> Option<f64> {
        let ends_fine = low.is_finite() && high.is_finite() && low > 0.0 && high > 0.0;
        let step = if self.low > 0.0 && self.value > 0.0 {
            (self.high / self.low).ln()
        } else {
            (self.high - self.low) / self.value
        };
        (ends_fine && step != 0.0).then(|| (high / low).ln() / step)
    }

    /// The life's elasticity with respect to the parameter.
    pub fn life_elasticity(&self) -> Option<f64> {
        self.elasticity(self.life_hours[1], self.life_hours[2])
    }

    /// The safety factor's elasticity with respect to the parameter.
    pub fn safety_factor_elasticity(&self) -> Option<f64> {
        match self.safety_factor {
            [_, Some(low), Some(high)] => self.elasticity(low, high),
            _ => None,
        }
    }

    /// Whether the verdict (the required life met or not) differs at either end from the
    /// baseline's.
    pub fn flips_verdict(&self) -> bool {
        let meets = |life: f64| life >= self.required_life_h;
        let base = meets(self.life_hours[0]);
        meets(self.life_hours[1]) != base || meets(self.life_hours[2]) != base
    }
}

/// `sensitivity.*`: one row per parameter.
pub fn sensitivity_frame(rows: &[SensitivityRow]) -> Result<DataFrame, TableError> {
    let columns = RowColumns(rows);
    DataFrame::new_infer_height(vec![
        columns.text("parameter", |r| &r.parameter),
        columns.text("label", |r| &r.label),
        columns.number("value", |r| r.value),
        columns.number("low", |r| r.low),
        columns.number("high", |r| r.high),
        columns.text("gear", |r| &r.gear),
        columns.text("failure_mode", |r| r.failure_mode.name()),
        columns.number("life_hours", |r| r.life_hours[0]),
        columns.number("life_hours_low", |r| r.life_hours[1]),
        columns.number("life_hours_high", |r| r.life_hours[2]),
        columns.optional("safety_factor", |r| r.safety_factor[0]),
        columns.optional("safety_factor_low", |r| r.safety_factor[1]),
        columns.optional("safety_factor_high", |r| r.safety_factor[2]),
        columns.optional("life_elasticity", SensitivityRow::life_elasticity),
        columns.optional(
            "safety_factor_elasticity",
            SensitivityRow::safety_factor_elasticity,
        ),
        Column::new(
            "flips_verdict".into(),
            rows.iter()
                .map(SensitivityRow::flips_verdict)
                .collect::<Vec<bool>>(),
        ),
        columns.text("reason", |r| &r.reason),
    ])
    .map_err(polars_error("sensitivity"))
}

/// `x` to six significant digits, in its shortest form (0.7 × 3.8 shows as 2.66).
fn significant(x: f64) -> String {
    format!("{x:.5e}")
        .parse::<f64>()
        .map_or_else(|_| x.to_string(), |r| r.to_string())
}

/// The tornado chart's bars of `rows`, in their order.
fn tornado_bars(rows: &[SensitivityRow]) -> Vec<crate::study_figures::TornadoBar> {
    rows.iter()
        .map(|r| crate::study_figures::TornadoBar {
            label: r.label.clone(),
            safety_factor: r.safety_factor,
            flips_verdict: r.flips_verdict(),
        })
        .collect()
}

/// The sentence that names the three parameters whose ranges move the limiting row's safety
/// factor most, with the S each spans.
fn hangs_on(rows: &[SensitivityRow], bars: &[crate::study_figures::TornadoBar]) -> String {
    let named: Vec<String> = crate::study_figures::tornado_order(bars)
        .into_iter()
        .filter(|&i| bars[i].largest_change().is_some_and(|c| c > 0.0))
        .take(3)
        .map(|i| {
            let [_, low, high] = rows[i].safety_factor.map(|s| s.unwrap_or(f64::NAN));
            format!(
                "{} (S {} … {})",
                rows[i].label,
                fixed(low, 3),
                fixed(high, 3)
            )
        })
        .collect();
    match named.len() {
        0 => "No parameter's range moves the verdict.".into(),
        1 => format!("The verdict hangs on {}.", named[0]),
        _ => format!(
            "The verdict hangs most on {} and {}.",
            named[..named.len() - 1].join(", "),
            named[named.len() - 1]
        ),
    }
}

fn sensitivity_table(rows: &[SensitivityRow]) -> Table {
    let order = crate::study_figures::tornado_order(&tornado_bars(rows));
    let optional = |x: Option<f64>, digits: usize| x.map_or("—".into(), |x| fixed(x, digits));
    Table {
        header: [
            "parameter",
            "field path",
            "value",
            "low … high",
            "life [h] low … high",
            "safety factor low … high",
            "elasticity of life",
            "elasticity of S",
            "flips the verdict",
        ]
        .map(String::from)
        .to_vec(),
        rows: order
            .iter()
            .map(|&i| {
                let r = &rows[i];
                vec![
                    r.label.clone(),
                    r.parameter.clone(),
                    significant(r.value),
                    format!("{} … {}", significant(r.low), significant(r.high)),
                    format!(
                        "{} … {}",
                        fixed(r.life_hours[1], 0),
                        fixed(r.life_hours[2], 0)
                    ),
                    format!(
                        "{} … {}",
                        optional(r.safety_factor[1], 3),
                        optional(r.safety_factor[2], 3)
                    ),
                    optional(r.life_elasticity(), 2),
                    optional(r.safety_factor_elasticity(), 3),
                    if r.flips_verdict() { "yes" } else { "no" }.into(),
                ]
            })
            .collect(),
        marked: order
            .iter()
            .enumerate()
            .filter(|(_, &i)| rows[i].flips_verdict())
            .map(|(row, _)| row)
            .collect(),
    }
}

/// One gear in one failure mode over the samples of an uncertainty study: a row of
/// `uncertainty.*`.
#[derive(Debug, Clone, PartialEq)]
pub struct UncertaintyRow {
    /// The gear.
    pub gear: String,
    /// Its failure mode.
    pub failure_mode: FailureMode,
    /// Its duty-cycle life in each sample, in the samples' order \[h\].
    pub lives_h: Vec<f64>,
    /// Its probability of failure at the required life in each sample, with the S-N scatter of
    /// `fatigue.scatter`; `None` without a scatter.
    pub failure_probabilities: Option<Vec<f64>>,
    /// The required life \[h\].
    pub required_life_h: f64,
}

impl UncertaintyRow {
    /// The `p`-quantile of the life over the first `n` samples.
    pub fn life_percentile(&self, p: f64, n: usize) -> Option<f64> {
        ptolife_stages::uncertainty::percentile(&self.lives_h[..n.min(self.lives_h.len())], p)
    }

    /// The probability of failing the required life over the first `n` samples: the mean of the
    /// samples' failure probabilities with an S-N scatter (the parameters' uncertainty and the
    /// material's together), else the share of samples whose life falls short.
    pub fn failure_probability(&self, n: usize) -> f64 {
        let n = n.min(self.lives_h.len()).max(1);
        match &self.failure_probabilities {
            Some(p) => p[..n].iter().sum::<f64>() / n as f64,
            None => {
                self.lives_h[..n]
                    .iter()
                    .filter(|&&l| l < self.required_life_h)
                    .count() as f64
                    / n as f64
            }
        }
    }
}

/// `uncertainty.*`: one row per gear and failure mode, the estimates over all N samples and, for
/// convergence, over the first N/2.
pub fn uncertainty_frame(rows: &[UncertaintyRow]) -> Result<DataFrame, TableError> {
    let n = |r: &UncertaintyRow| r.lives_h.len();
    let half = |r: &UncertaintyRow| r.lives_h.len() / 2;
    let columns = RowColumns(rows);
    DataFrame::new_infer_height(vec![
        columns.text("gear", |r| &r.gear),
        columns.text("failure_mode", |r| r.failure_mode.name()),
        Column::new(
            "samples".into(),
            rows.iter().map(|r| n(r) as u32).collect::<Vec<u32>>(),
        ),
        columns.optional("life_hours_p10", |r| r.life_percentile(0.1, n(r))),
        columns.optional("life_hours_p50", |r| r.life_percentile(0.5, n(r))),
        columns.optional("life_hours_p90", |r| r.life_percentile(0.9, n(r))),
        columns.optional("required_life_h", |r| Some(r.required_life_h)),
        columns.optional("failure_probability", |r| Some(r.failure_probability(n(r)))),
        columns.optional("life_hours_p50_half", |r| r.life_percentile(0.5, half(r))),
        columns.optional("failure_probability_half", |r| {
            Some(r.failure_probability(half(r)))
        }),
        Column::new(
            "with_sn_scatter".into(),
            rows.iter()
                .map(|r| r.failure_probabilities.is_some())
                .collect::<Vec<bool>>(),
        ),
    ])
    .map_err(polars_error("uncertainty"))
}

fn uncertainty_table(rows: &[UncertaintyRow]) -> Table {
    let life = |x: Option<f64>| x.map_or("—".into(), |x| fixed(x, 0));
    Table {
        header: [
            "gear",
            "failure mode",
            "life P10 [h]",
            "P50",
            "P90",
            "P(fail required life)",
            "P50 / P(fail) from N/2",
        ]
        .map(String::from)
        .to_vec(),
        rows: rows
            .iter()
            .map(|r| {
                let (n, half) = (r.lives_h.len(), r.lives_h.len() / 2);
                vec![
                    r.gear.clone(),
                    r.failure_mode.name().to_string(),
                    life(r.life_percentile(0.1, n)),
                    life(r.life_percentile(0.5, n)),
                    life(r.life_percentile(0.9, n)),
                    fixed(r.failure_probability(n), 3),
                    format!(
                        "{} / {}",
                        life(r.life_percentile(0.5, half)),
                        fixed(r.failure_probability(half), 3)
                    ),
                ]
            })
            .collect(),
        marked: rows
            .iter()
            .enumerate()
            .filter(|(_, r)| r.failure_probability(r.lives_h.len()) > 0.1)
            .map(|(i, _)| i)
            .collect(),
    }
}

/// What the study's report is made of.
#[derive(Debug, Clone)]
pub struct VariantsReport<'a> {
    /// The study's name.
    pub name: &'a str,
    /// ptolife's version.
    pub version: &'a str,
    /// The date of the run.
    pub date: &'a str,
    /// Each variant's outcome, the first the reference.
    pub variants: &'a [VariantOutcome],
    /// The comparison rows.
    pub rows: &'a [VariantRow],
    /// The sensitivity rows.
    pub sensitivity: &'a [SensitivityRow],
    /// The uncertainty rows, and the index of the baseline's limiting one.
    pub uncertainty: Option<(&'a [UncertaintyRow], usize)>,
}

/// One line per variant: its limiting gear, life and safety factor, and whether (by what margin)
/// it meets the required life.
pub fn variant_verdicts(report: &VariantsReport) -> Vec<String> {
    report
        .variants
        .iter()
        .map(|v| (&v.name, &v.duty_cycle))
        .map(|(name, duty)| match limiting_duty_cycle(duty) {
            None => format!("{name}: no damage computed."),
            Some(d) => {
                let required = report
                    .rows
                    .iter()
                    .find(|r| &r.variant == name)
                    .map_or(f64::NAN, |r| r.required_life_h);
                let margin = d.damage.life_hours / required;
                format!(
                    "{name}: limiting {} in {}, life {} h, safety factor {}; {} the required {} h \
                     (life {}× the required).",
                    d.gear,
                    d.failure,
                    fixed(d.damage.life_hours, 0),
                    d.damage.safety_factor.map_or("—".into(), |s| fixed(s, 3)),
                    if margin >= 1.0 { "meets" } else { "fails" },
                    fixed(required, 0),
                    fixed(margin, 2)
                )
            }
        })
        .collect()
}

fn comparison_table(rows: &[VariantRow]) -> Table {
    Table {
        header: [
            "variant",
            "gear",
            "failure mode",
            "life [h]",
            "safety factor",
            "limiting drive mode",
            "meets required life",
            "life / first",
            "Δ safety factor",
        ]
        .map(String::from)
        .to_vec(),
        rows: rows
            .iter()
            .map(|r| {
                vec![
                    r.variant.clone(),
                    r.gear.clone(),
                    r.failure_mode.name().to_string(),
                    fixed(r.life_hours, 0),
                    r.safety_factor.map_or("—".into(), |s| fixed(s, 3)),
                    r.limiting_mode.clone().unwrap_or_else(|| "—".into()),
                    if r.meets_required_life() { "yes" } else { "no" }.into(),
                    fixed(r.life_ratio, 3),
                    r.safety_factor_change
                        .map_or("—".into(), |s| format!("{s:+.3}")),
                ]
            })
            .collect(),
        marked: rows
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.meets_required_life())
            .map(|(i, _)| i)
            .collect(),
    }
}

/// `figure` as `dir/figures/<id>.svg`.
fn write_figure(dir: &Path, figure: &crate::figures::Figure) -> Result<(), TableError> {
    let figures = dir.join("figures");
    std::fs::create_dir_all(&figures).map_err(|source| TableError::Io {
        path: figures.display().to_string(),
        source,
    })?;
    write_file(&figures.join(format!("{}.svg", figure.id)), &figure.svg)
}

/// Write the study's `report.html` and `report.md` into `dir`: the verdict of each variant, the
/// comparison, then a link to each variant's own report (in its folder); returns the Markdown.
pub fn write_variants_report(report: &VariantsReport, dir: &Path) -> Result<String, ReportError> {
    let title = format!("ptolife design comparison: {}", report.name);
    let verdicts = variant_verdicts(report);
    let table = comparison_table(report.rows);
    let mut html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{t}</title>\
         <style>{css}</style></head><body>\n<h1>{t}</h1>\n<p>ptolife {}, run on {}. Every \
         parameter: <a href=\"resolved.yaml\">resolved.yaml</a>; the table: \
         <a href=\"comparison.csv\">comparison.csv</a>.</p>\n<ul>\n",
        report.version,
        report.date,
        t = escape(&title),
        css = crate::report::CSS,
    );
    let mut md = format!(
        "# {title}\n\nptolife {}, run on {}. Every parameter: [resolved.yaml](resolved.yaml); \
         the table: [comparison.csv](comparison.csv).\n\n",
        report.version, report.date
    );
    for v in &verdicts {
        let _ = writeln!(html, "<li><strong>{}</strong></li>", escape(v));
        let _ = writeln!(md, "- **{v}**");
    }
    html.push_str("</ul>\n<h2>Comparison over the duty cycle</h2>\n");
    html.push_str(&table.html("comparison"));
    let _ = write!(
        md,
        "\n## Comparison over the duty cycle\n\n{}\n",
        table.markdown()
    );
    html.push_str(
        "<p>Rows that fail the required life are marked. “life / first” and “Δ safety \
         factor” compare each variant with the first.</p>\n",
    );
    md.push_str(
        "Rows that fail the required life are marked in the HTML. “life / first” and “Δ safety \
         factor” compare each variant with the first.\n\n",
    );
    if let Some(first) = report.sensitivity.first() {
        let table = sensitivity_table(report.sensitivity);
        let intro =
            format!(
            "One parameter at a time about {}: {} in {} (the limiting row), its life and safety \
             factor at each end of the parameter's range (sensitivity.csv gives the reason for \
             each). Rows whose range flips the verdict on the required {} h are marked.",
            report.variants.first().map_or("the baseline", |v| v.name.as_str()),
            first.gear,
            first.failure_mode,
            fixed(first.required_life_h, 0)
        );
        let bars = tornado_bars(report.sensitivity);
        let tornado = crate::study_figures::tornado(&bars)?;
        let intro = format!("{intro} {}", hangs_on(report.sensitivity, &bars));
        write_figure(dir, &tornado)?;
        let _ = write!(
            html,
            "<h2>Sensitivity of the verdict</h2>\n<p>{}</p>\n<figure id=\"{}\">{}<figcaption>{}\
             </figcaption></figure>\n{}",
            escape(&intro),
            tornado.id,
            tornado.svg,
            escape(&tornado.caption),
            table.html("sensitivity")
        );
        let _ = write!(
            md,
            "## Sensitivity of the verdict\n\n{intro}\n\n![{c}](figures/{}.svg)\n\n*{c}*\n\n{}\n",
            tornado.id,
            table.markdown(),
            c = tornado.caption
        );
    }
    if let Some((rows, limiting)) = report.uncertainty {
        let table = uncertainty_table(rows);
        let n = rows.first().map_or(0, |r| r.lives_h.len());
        let intro =
            format!(
            "{n} samples of the uncertain parameters (Latin hypercube) through the whole chain \
             about {}. P(fail) is the probability of failing the required life: {}. The last \
             column is the same estimate from the first N/2 samples, for convergence. Rows with \
             P(fail) above 0.1 are marked.",
            report.variants.first().map_or("the baseline", |v| v.name.as_str()),
            if rows.first().is_some_and(|r| r.failure_probabilities.is_some()) {
                "the mean over the samples of each one's failure probability under the S-N \
                 scatter of fatigue.scatter"
            } else {
                "the share of samples whose life falls short (no fatigue.scatter given)"
            }
        );
        let _ = write!(
            html,
            "<h2>Uncertainty of the life</h2>\n<p>{}</p>\n{}",
            escape(&intro),
            table.html("uncertainty")
        );
        let _ = write!(
            md,
            "## Uncertainty of the life\n\n{intro}\n\n{}\n",
            table.markdown()
        );
        if let Some(row) = rows.get(limiting) {
            let n = row.lives_h.len();
            let histogram = crate::study_figures::life_histogram(
                &format!("{} {}", row.gear, row.failure_mode),
                &row.lives_h,
                row.required_life_h,
                [0.1, 0.5, 0.9].map(|p| row.life_percentile(p, n)),
            )?;
            write_figure(dir, &histogram)?;
            let _ = writeln!(
                html,
                "<figure id=\"{}\">{}<figcaption>{}</figcaption></figure>",
                histogram.id,
                histogram.svg,
                escape(&histogram.caption)
            );
            let _ = writeln!(
                md,
                "![{c}](figures/{}.svg)\n\n*{c}*\n",
                histogram.id,
                c = histogram.caption
            );
        }
    }
    html.push_str("<h2>Each variant</h2>\n<ul>\n");
    md.push_str("## Each variant\n\n");
    for name in report.variants.iter().map(|v| &v.name) {
        let _ = writeln!(
            html,
            "<li><a href=\"{name}/report.html\">{}</a></li>",
            escape(name)
        );
        let _ = writeln!(md, "- [{name}]({name}/report.md)");
    }
    html.push_str("</ul>\n</body></html>\n");
    write_file(&dir.join("report.html"), &html)?;
    write_file(&dir.join("report.md"), &md)?;
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ptolife_stages::fatigue::damage::DutyCycleDamage;
    use ptolife_stages::fatigue::histories::LoadedFlanks;

    fn row(gear: &str, failure: FailureMode, life: f64, safety: f64) -> GearDutyCycle {
        GearDutyCycle {
            gear: gear.into(),
            flanks: LoadedFlanks::Both,
            failure,
            damage: DutyCycleDamage {
                hours: 100.0,
                duty_cycle_hours: 100.0,
                damage: 100.0 / life,
                damage_per_hour: 1.0 / life,
                life_hours: life,
                safety_factor: Some(safety),
                failure_probability: None,
            },
        }
    }

    #[test]
    fn each_variant_is_compared_with_the_first() {
        let variants = vec![
            VariantOutcome {
                name: "baseline".to_string(),
                duty_cycle: vec![
                    row("gear1", FailureMode::Contact, 1000.0, 0.9),
                    row("gear3", FailureMode::Bending, f64::INFINITY, 1.5),
                ],
                limiting_modes: vec![Some("pto540-g01".to_string()), None],
            },
            VariantOutcome {
                name: "wider".to_string(),
                duty_cycle: vec![
                    row("gear1", FailureMode::Contact, 4000.0, 1.05),
                    row("gear3", FailureMode::Bending, f64::INFINITY, 1.7),
                ],
                limiting_modes: vec![Some("pto540-g01".to_string()), None],
            },
        ];
        let rows = variant_rows(&variants, 2000.0);
        assert_eq!(rows.len(), 4);
        assert_eq!(
            (rows[0].life_ratio, rows[0].safety_factor_change),
            (1.0, Some(0.0))
        );
        assert_eq!(rows[1].life_ratio, 1.0, "both infinite");
        assert_eq!(rows[2].life_ratio, 4.0);
        assert!((rows[2].safety_factor_change.unwrap() - 0.15).abs() < 1e-12);
        assert!(!rows[0].meets_required_life() && rows[2].meets_required_life());
        let frame = variants_frame(&rows).unwrap();
        assert_eq!(frame.shape(), (4, 10));
        let verdicts = variant_verdicts(&VariantsReport {
            name: "t",
            version: "0",
            date: "today",
            variants: &variants,
            rows: &rows,
            sensitivity: &[],
            uncertainty: None,
        });
        assert!(
            verdicts[0].contains("fails the required 2000 h (life 0.50×"),
            "{}",
            verdicts[0]
        );
        assert!(
            verdicts[1].contains("meets the required 2000 h (life 2.00×"),
            "{}",
            verdicts[1]
        );
    }
}
