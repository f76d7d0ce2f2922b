//! A design study's figures: the tornado chart of the sensitivity of the verdict and the
//! histogram of the limiting row's life over the uncertainty samples, in the report's style
//! ([`crate::figures`]).

use crate::figures::{draw, legend, Figure, FigureError, COLOURS, FONT, HEIGHT};
use plotters::prelude::*;

/// One bar of the tornado chart: the parameter in words, the limiting row's safety factor at
/// the baseline, the low and the high end, and whether either end flips the verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct TornadoBar {
    /// What the parameter is, in words.
    pub label: String,
    /// S at the baseline, the low end and the high end.
    pub safety_factor: [Option<f64>; 3],
    /// Whether an end's life falls on the other side of the required life than the baseline's.
    pub flips_verdict: bool,
}

impl TornadoBar {
    /// The largest change of S from the baseline at either end; `None` without all three.
    pub fn largest_change(&self) -> Option<f64> {
        match self.safety_factor {
            [Some(base), Some(low), Some(high)] => {
                Some((low - base).abs().max((high - base).abs()))
            }
            _ => None,
        }
    }
}

/// The order the tornado chart and its table show `bars` in: the largest change of S first, the
/// bars without one last, ties in their given order.
pub fn tornado_order(bars: &[TornadoBar]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..bars.len()).collect();
    order.sort_by(|&a, &b| {
        let change = |i: usize| bars[i].largest_change().unwrap_or(f64::NEG_INFINITY);
        change(b).total_cmp(&change(a))
    });
    order
}

/// The tornado chart of a sensitivity study: for each parameter (the largest change of S on top)
/// a bar from the limiting row's safety factor at the baseline to its low end (light) and to its
/// high end (dark), red-edged and marked where an end flips the verdict, the baseline as a line
/// and S = 1 (the verdict) dashed.
pub fn tornado(all: &[TornadoBar]) -> Result<Figure, FigureError> {
    let bars: Vec<(&TornadoBar, f64, f64, f64)> = tornado_order(all)
        .into_iter()
        .filter_map(|i| match all[i].safety_factor {
            [Some(base), Some(low), Some(high)] => Some((&all[i], base, low, high)),
            _ => None,
        })
        .collect();
    let n = bars.len().max(1);
    let values = bars.iter().flat_map(|b| [b.1, b.2, b.3]).chain([1.0]);
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
        (l.min(v), h.max(v))
    });
    let pad = 0.05 * (hi - lo).max(1e-3);
    // Room above the bars for the legend.
    let height = 120 + 22 * n as u32;
    // Two no-break spaces keep a label off the axis, which has no tick marks to do it.
    let label = |bar: &TornadoBar| {
        let flips = if bar.flips_verdict { " (flips)" } else { "" };
        format!("{}{flips}\u{a0}\u{a0}", bar.label)
    };
    draw(
        "sensitivity-tornado",
        "Safety factor of the limiting gear at each parameter's low end (light) and high end \
         (dark), the largest change on top; the baseline solid, S = 1 dashed, a bar whose end \
         flips the verdict edged in red"
            .into(),
        height,
        |root| {
            let mut chart = ChartBuilder::on(root)
                .margin(8)
                .x_label_area_size(40)
                .y_label_area_size(230)
                .build_cartesian_2d(lo - pad..hi + pad, -0.5f64..n as f64 + 1.5)?;
            let row = |i: usize| (n - 1 - i) as f64;
            chart
                .configure_mesh()
                .x_desc("safety factor S")
                .max_light_lines(0)
                .y_labels(n + 2)
                .y_label_formatter(&|y| {
                    let from_top = n as f64 - 1.0 - y;
                    bars.get(from_top.round().max(0.0) as usize)
                        .filter(|_| (y - y.round()).abs() < 1e-6 && from_top > -0.5)
                        .map(|b| label(b.0))
                        .unwrap_or_default()
                })
                .y_label_style((FONT, 11))
                // The rows above the bars hold the legend: no ticks there, none beside a bar.
                .set_tick_mark_size(LabelAreaPosition::Left, 0)
                .disable_y_mesh()
                .draw()?;
            let ends = [COLOURS[1].mix(0.45), COLOURS[1].mix(1.0)];
            for (end, name) in ["low end", "high end"].into_iter().enumerate() {
                let colour = ends[end];
                chart
                    .draw_series(bars.iter().enumerate().map(|(i, &(_, base, low, high))| {
                        let y = row(i);
                        Rectangle::new(
                            [(base, y - 0.35), ([low, high][end], y + 0.35)],
                            colour.filled(),
                        )
                    }))?
                    .label(name)
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 18, y + 5)], colour.filled())
                    });
            }
            let marks = chart.draw_series(
                bars.iter()
                    .enumerate()
                    .filter(|(_, b)| b.0.flips_verdict)
                    .map(|(i, &(_, base, low, high))| {
                        let y = row(i);
                        Rectangle::new(
                            [
                                (low.min(high).min(base), y - 0.42),
                                (low.max(high).max(base), y + 0.42),
                            ],
                            RED.stroke_width(2),
                        )
                    }),
            )?;
            // The legend names the mark only where a bar has it.
            if bars.iter().any(|b| b.0.flips_verdict) {
                marks.label("flips the verdict").legend(|(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 18, y + 5)], RED.stroke_width(2))
                });
            }
            if let Some(&(_, base, _, _)) = bars.first() {
                chart.draw_series(LineSeries::new(
                    [(base, -0.5), (base, n as f64 - 0.5)],
                    BLACK.stroke_width(1),
                ))?;
            }
            chart.draw_series(DashedLineSeries::new(
                [(1.0, -0.5), (1.0, n as f64 - 0.5)],
                6,
                4,
                RED.stroke_width(1),
            ))?;
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
            Ok(())
        },
    )
}

/// The histogram of a row's life over the samples of an uncertainty study, on a log axis (20
/// bins between the extremes of the finite lives), with the required life dashed and the
/// `percentiles` (P10, P50, P90 of the life, as the table gives them) as lines.
pub fn life_histogram(
    row: &str,
    lives_h: &[f64],
    required_h: f64,
    percentiles: [Option<f64>; 3],
) -> Result<Figure, FigureError> {
    let finite: Vec<f64> = lives_h
        .iter()
        .copied()
        .filter(|l| l.is_finite() && *l > 0.0)
        .collect();
    let (lo, hi) = finite
        .iter()
        .chain([&required_h])
        .chain(
            percentiles
                .iter()
                .flatten()
                .filter(|p| p.is_finite() && **p > 0.0),
        )
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v.log10()), h.max(v.log10()))
        });
    let (lo, hi) = (lo - 0.05, hi + 0.05);
    const BINS: usize = 20;
    let width = (hi - lo) / BINS as f64;
    let mut counts = [0u32; BINS];
    for l in &finite {
        counts[(((l.log10() - lo) / width) as usize).min(BINS - 1)] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1).max(1);
    draw(
        "uncertainty-life",
        format!(
            "Duty-cycle life of {row} over the {} samples ({} without damage left out); the required \
             life dashed red, P10 and P90 of the life dotted, P50 solid",
            lives_h.len(),
            lives_h.len() - finite.len()
        ),
        HEIGHT,
        |root| {
            let mut chart = ChartBuilder::on(root)
                .margin(8)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(lo..hi, 0.0..f64::from(top) * 1.1)?;
            chart
                .configure_mesh()
                .x_desc("life [h]")
                .y_desc("samples")
                .x_label_formatter(&|x| format!("{:.0}", 10f64.powf(*x)))
                .max_light_lines(0)
                .draw()?;
            chart.draw_series(counts.iter().enumerate().map(|(i, &c)| {
                let x = lo + i as f64 * width;
                Rectangle::new([(x, 0.0), (x + 0.95 * width, f64::from(c))], COLOURS[0].filled())
            }))?;
            chart.draw_series(DashedLineSeries::new(
                [
                    (required_h.log10(), 0.0),
                    (required_h.log10(), f64::from(top) * 1.1),
                ],
                6,
                4,
                RED.stroke_width(1),
            ))?;
            let y_top = f64::from(top) * 1.1;
            for (p, name) in percentiles.iter().zip(["P10", "P50", "P90"]) {
                let Some(life) = p.filter(|l| l.is_finite() && *l > 0.0) else {
                    continue;
                };
                let x = life.log10();
                let label = format!("{name} = {} h", significant_h(life));
                let line = [(x, 0.0), (x, y_top)];
                if name == "P50" {
                    chart
                        .draw_series(LineSeries::new(line, BLACK.stroke_width(2)))?
                        .label(label)
                        .legend(|(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(2))
                        });
                } else {
                    chart
                        .draw_series(DashedLineSeries::new(line, 2, 3, BLACK.stroke_width(1)))?
                        .label(label)
                        .legend(|(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(1))
                        });
                }
            }
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
            Ok(())
        },
    )
}

/// A life in hours to three significant figures.
fn significant_h(hours: f64) -> String {
    let digits = (2 - hours.abs().log10().floor() as i32).max(0) as usize;
    format!("{hours:.digits$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_life_histogram_names_its_percentiles() {
        let lives = [120.0, 250.0, 900.0, 1500.0, f64::INFINITY];
        let f = life_histogram(
            "gear1 contact",
            &lives,
            2000.0,
            [Some(150.0), Some(900.0), Some(1400.0)],
        )
        .unwrap();
        for label in ["P10 = 150 h", "P50 = 900 h", "P90 = 1400 h"] {
            assert!(f.svg.contains(label), "{label}");
        }
        assert!(
            f.caption.contains("1 without damage left out"),
            "{}",
            f.caption
        );
        assert_eq!(significant_h(36.43), "36.4");
        assert_eq!(significant_h(0.5), "0.500");
    }

    #[test]
    fn the_tornado_puts_the_largest_change_of_s_on_top_and_marks_the_flips() {
        let bar = |label: &str, s: [Option<f64>; 3], flips| TornadoBar {
            label: label.into(),
            safety_factor: s,
            flips_verdict: flips,
        };
        let bars = [
            bar("small", [Some(0.8), Some(0.79), Some(0.81)], false),
            bar("one-sided", [Some(0.8), Some(0.8), Some(1.05)], true),
            bar("no run", [Some(0.8), None, Some(0.9)], false),
            bar("wide", [Some(0.8), Some(0.7), Some(0.88)], false),
        ];
        // By the larger of |S_low − S| and |S_high − S|: 0.25, 0.1, 0.01, then the bar without
        // an end. A bar with one long side outranks a wider swing split about the baseline.
        assert_eq!(tornado_order(&bars), [1, 3, 0, 2]);
        let f = tornado(&bars).unwrap();
        // The height of a label on the chart: the `y` of the text element that holds it.
        let height = |label: &str| {
            let at = f
                .svg
                .find(&format!("\n{label}\u{a0}\u{a0}\n"))
                .or_else(|| f.svg.find(&format!("\n{label}\n")))
                .unwrap_or_else(|| panic!("{label}"));
            let element = &f.svg[f.svg[..at].rfind("<text").unwrap()..at];
            let y = element.split(" y=\"").nth(1).unwrap();
            y[..y.find('"').unwrap()].parse::<f64>().unwrap()
        };
        // Top down (SVG's y grows downwards), the flipping one marked; the legend names both
        // ends and the mark.
        assert!(height("one-sided (flips)") < height("wide") && height("wide") < height("small"));
        assert!(!f.svg.contains("no run"));
        for legend in ["low end", "high end", "flips the verdict"] {
            height(legend);
        }
        let none_flips: Vec<TornadoBar> = bars
            .iter()
            .map(|b| TornadoBar {
                flips_verdict: false,
                ..b.clone()
            })
            .collect();
        assert!(!tornado(&none_flips).unwrap().svg.contains("flips"));
    }
}
