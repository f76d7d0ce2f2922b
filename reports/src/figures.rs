//! The report's figures, drawn with plotters into SVG strings: the paper's Figs. 5, 8, 9, 10 and
//! 11 for this run, and the fatigue figures (stress spectrum over the S-N curve, rainflow matrix,
//! damage per mode); a study's are in [`crate::study_figures`]. Every figure has axes with units
//! and is sized for A4 width.

use crate::tables::PositionModes;
use plotters::coord::Shift;
use plotters::prelude::*;
use ptolife_stages::fatigue::from_to::{FromToCell, FromToMatrix};

/// Width of every figure \[px\]: an A4 text column at 96 dpi.
const WIDTH: u32 = 760;
pub(crate) const HEIGHT: u32 = 340;
pub(crate) const FONT: &str = "sans-serif";

/// Series colours (Okabe–Ito, readable by colour-blind readers).
pub(crate) const COLOURS: [RGBColor; 4] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
];

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("figure {figure}: {message}")]
pub struct FigureError {
    /// Which figure.
    pub figure: &'static str,
    /// What plotters said.
    pub message: String,
}

/// One drawn figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File stem and HTML id, `fig10-mesh-force`.
    pub id: &'static str,
    /// Caption.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

pub(crate) fn draw(
    id: &'static str,
    caption: String,
    height: u32,
    paint: impl FnOnce(&Area) -> Result<(), Box<dyn std::error::Error>>,
) -> Result<Figure, FigureError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        let result = root
            .fill(&WHITE)
            .map_err(|e| e.to_string())
            .and_then(|_| paint(&root).map_err(|e| e.to_string()))
            .and_then(|_| root.present().map_err(|e| e.to_string()));
        result.map_err(|message| FigureError {
            figure: id,
            message,
        })?;
    }
    Ok(Figure { id, caption, svg })
}

/// (min, max) of `values`, widened by 5 % each side, never empty.
fn span(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(hi.abs().max(1e-12) * 1e-3);
    (lo - pad, hi + pad)
}

/// (min, max) of positive `values` for a logarithmic axis, a factor 1.5 wider each side.
fn log_span(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (1e-12, 1.0);
    }
    (lo / 1.5, hi * 1.5)
}

/// The legend, one style for every figure.
pub(crate) fn legend<'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, CT>,
    position: SeriesLabelPosition,
) -> Result<(), Box<dyn std::error::Error>> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 13))
        .draw()?;
    Ok(())
}

/// One distribution per group: (group, p05, p25, median, p75, p95).
pub type BoxRow = (u32, [f64; 5]);

/// Fig. 10: mesh-force box plots per Table 5 group, one panel per gear position (box p25–p75,
/// median line, whiskers p05–p95).
pub fn mesh_force_boxes(panels: &[(String, Vec<BoxRow>)]) -> Result<Figure, FigureError> {
    draw(
        "fig10-mesh-force",
        "Fig. 10: dynamic mesh force per drive mode (box p25–p75 with the median, whiskers p05–p95)".into(),
        HEIGHT,
        |root| {
            let areas = root.split_evenly((1, panels.len().max(1)));
            for (area, (title, rows)) in areas.iter().zip(panels) {
                let (lo, hi) = span(rows.iter().flat_map(|(_, q)| [q[0], q[4]]));
                let groups = rows.iter().map(|r| r.0).max().unwrap_or(1);
                let mut chart = ChartBuilder::on(area)
                    .caption(title, (FONT, 15))
                    .margin(8)
                    .x_label_area_size(36)
                    .y_label_area_size(62)
                    .build_cartesian_2d(0.5f64..groups as f64 + 0.5, lo / 1e3..hi / 1e3)?;
                chart
                    .configure_mesh()
                    .x_desc("Table 5 group")
                    .y_desc("mesh force [kN]")
                    .x_labels(groups as usize)
                    .x_label_formatter(&|x| format!("{x:.0}"))
                    .disable_x_mesh()
                    .draw()?;
                let colour = COLOURS[0];
                for (g, q) in rows {
                    let x = f64::from(*g);
                    let q: Vec<f64> = q.iter().map(|v| v / 1e3).collect();
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(x - 0.3, q[1]), (x + 0.3, q[3])],
                        colour.mix(0.35).filled(),
                    )))?;
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(x - 0.3, q[1]), (x + 0.3, q[3])],
                        colour.stroke_width(1),
                    )))?;
                    for segment in [
                        vec![(x - 0.3, q[2]), (x + 0.3, q[2])],
                        vec![(x, q[0]), (x, q[1])],
                        vec![(x, q[3]), (x, q[4])],
                        vec![(x - 0.15, q[0]), (x + 0.15, q[0])],
                        vec![(x - 0.15, q[4]), (x + 0.15, q[4])],
                    ] {
                        chart.draw_series(std::iter::once(PathElement::new(
                            segment,
                            BLACK.stroke_width(1),
                        )))?;
                    }
                }
            }
            Ok(())
        },
    )
}

/// A named line of (x, y) points.
pub type Series = (String, Vec<(f64, f64)>);

fn lines(
    root: &Area,
    title: &str,
    (x_desc, y_desc): (&str, &str),
    series: &[Series],
    x_range: Option<(f64, f64)>,
) -> Result<(), Box<dyn std::error::Error>> {
    let (x0, x1) =
        x_range.unwrap_or_else(|| span(series.iter().flat_map(|s| s.1.iter().map(|p| p.0))));
    let (y0, y1) = span(series.iter().flat_map(|s| s.1.iter().map(|p| p.1)));
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, 15))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(62)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()?;
    for (i, (name, points)) in series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                colour.stroke_width(2),
            ))?
            .label(name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
            });
    }
    if series.len() > 1 {
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    Ok(())
}

/// Fig. 11: RMS lateral acceleration of the engaged pinion per Table 5 group, one line per gear
/// position.
pub fn rms_acceleration(series: &[Series]) -> Result<Figure, FigureError> {
    draw(
        "fig11-rms-acceleration",
        "Fig. 11: RMS lateral acceleration of the engaged pinion per Table 5 group".into(),
        HEIGHT,
        |root| {
            lines(
                root,
                "RMS lateral acceleration",
                ("Table 5 group", "RMS acceleration [g]"),
                series,
                None,
            )?;
            Ok(())
        },
    )
}

/// The dynamic factor of each loaded pair over the engine speed: the simulated one (largest
/// mesh force over the nominal) beside ISO 6336-1 method B's KV.
pub fn dynamic_factor(series: &[Series]) -> Result<Figure, FigureError> {
    draw(
        "dynamic-factor",
        "Dynamic factor of each loaded pair: simulated (largest over nominal mesh force) and ISO 6336-1 method B's KV".into(),
        HEIGHT,
        |root| {
            lines(
                root,
                "Dynamic factor",
                ("engine speed [r/min]", "largest / nominal mesh force"),
                series,
                None,
            )?;
            Ok(())
        },
    )
}

/// Fig. 9: the engaged pair's mesh force over the first milliseconds of the analysed window,
/// one panel per mode.
pub fn mesh_force_history(panels: &[Series]) -> Result<Figure, FigureError> {
    draw(
        "fig9-mesh-force-history",
        "Fig. 9: dynamic mesh force at the start of the analysed window".into(),
        HEIGHT,
        |root| {
            let areas = root.split_evenly((1, panels.len().max(1)));
            for (area, (title, points)) in areas.iter().zip(panels) {
                let ms: Vec<(f64, f64)> = points.iter().map(|&(t, f)| (t * 1e3, f / 1e3)).collect();
                lines(
                    area,
                    title,
                    ("time [ms]", "mesh force [kN]"),
                    &[(title.clone(), ms)],
                    None,
                )?;
            }
            Ok(())
        },
    )
}

/// The Campbell diagram's order lines: [`COLOURS`] and the rest of the Okabe–Ito palette, for
/// three firing orders and several meshes.
const ORDER_COLOURS: [RGBColor; 7] = [
    COLOURS[0],
    COLOURS[1],
    COLOURS[2],
    COLOURS[3],
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(0, 0, 0),
];

/// The Campbell diagram, one panel per gear position: its natural frequencies (horizontal, grey)
/// against the engine speed, the firing and mesh orders as lines from the origin, each crossing
/// circled, and the drive modes' engine speeds as dotted verticals. The frequency axis ends a
/// tenth above the highest order at the end of the speed range.
pub fn campbell(positions: &[&PositionModes]) -> Result<Figure, FigureError> {
    let height = HEIGHT * positions.len().max(1) as u32;
    draw(
        "campbell",
        "Campbell diagram: natural frequencies of each gear position against the engine speed, \
         with the firing and mesh orders and the drive modes' speeds"
            .into(),
        height,
        |root| {
            let areas = root.split_evenly((positions.len().max(1), 1));
            for (area, p) in areas.iter().zip(positions) {
                let x1 = p.up_to_rpm;
                let top_order = p.orders.iter().map(|o| o.order).fold(0.0, f64::max);
                let y1 = (1.1 * top_order * x1 / 60.0).max(1.0);
                let title = format!("{} (mesh stiffness at {})", p.label(), p.stiffness_of_mode);
                let mut chart = ChartBuilder::on(area)
                    .caption(title, (FONT, 15))
                    .margin(8)
                    .x_label_area_size(36)
                    .y_label_area_size(62)
                    .build_cartesian_2d(0.0..x1, 0.0..y1)?;
                chart
                    .configure_mesh()
                    .x_desc("engine speed [r/min]")
                    .y_desc("frequency [Hz]")
                    .draw()?;
                for mode in p.modes.modes.iter().filter(|m| m.frequency_hz < y1) {
                    let f = mode.frequency_hz;
                    chart.draw_series(LineSeries::new(
                        [(0.0, f), (x1, f)],
                        RGBColor(90, 90, 90).stroke_width(1),
                    ))?;
                }
                for (i, order) in p.orders.iter().enumerate() {
                    let colour = ORDER_COLOURS[i % ORDER_COLOURS.len()];
                    chart
                        .draw_series(LineSeries::new(
                            [(0.0, 0.0), (x1, order.order * x1 / 60.0)],
                            colour.stroke_width(2),
                        ))?
                        .label(format!("{} ({:.1} per rev)", order.name, order.order))
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                        });
                }
                for c in &p.crossings {
                    let f = p.modes.modes[c.mode].frequency_hz;
                    if f < y1 {
                        chart.draw_series([Circle::new(
                            (c.engine_speed_rpm, f),
                            4,
                            BLACK.stroke_width(1),
                        )])?;
                    }
                }
                for (_, rpm) in &p.drive_modes {
                    chart.draw_series(DashedLineSeries::new(
                        [(*rpm, 0.0), (*rpm, y1)],
                        3,
                        3,
                        BLACK.mix(0.5).stroke_width(1),
                    ))?;
                }
                legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
            }
            Ok(())
        },
    )
}

/// Fig. 8: power spectral density of the pinion's lateral and vertical acceleration (log scale),
/// with the mesh frequency and its multiples marked.
pub fn acceleration_spectrum(
    title: &str,
    series: &[Series],
    mesh_frequency_hz: f64,
) -> Result<Figure, FigureError> {
    draw(
        "fig8-acceleration-spectrum",
        format!("Fig. 8: acceleration spectrum of {title}; dashed: fm = {mesh_frequency_hz:.1} Hz and 2–4 fm"),
        HEIGHT,
        |root| {
            let x1 = 5.0 * mesh_frequency_hz;
            let (y0, y1) = log_span(
                series
                    .iter()
                    .flat_map(|s| s.1.iter().filter(|p| p.0 <= x1 && p.0 > 0.0).map(|p| p.1)),
            );
            let mut chart = ChartBuilder::on(root)
                .caption(title, (FONT, 15))
                .margin(8)
                .x_label_area_size(36)
                .y_label_area_size(70)
                .build_cartesian_2d(0f64..x1, (y0..y1).log_scale())?;
            chart
                .configure_mesh()
                .x_desc("frequency [Hz]")
                .y_desc("PSD [g²/Hz]")
                .y_label_formatter(&|y| format!("{y:.0e}"))
                .draw()?;
            for (i, (name, points)) in series.iter().enumerate() {
                let colour = COLOURS[i % COLOURS.len()];
                chart
                    .draw_series(LineSeries::new(
                        points
                            .iter()
                            .copied()
                            .filter(|p| p.0 <= x1 && p.1 > 0.0),
                        colour.stroke_width(1),
                    ))?
                    .label(name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                    });
            }
            for k in 1..=4 {
                let f = k as f64 * mesh_frequency_hz;
                chart.draw_series(DashedLineSeries::new(
                    vec![(f, y0), (f, y1)],
                    4,
                    4,
                    BLACK.mix(0.6).stroke_width(1),
                ))?;
            }
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
            Ok(())
        },
    )
}

/// Fig. 5: each pair's mesh stiffness over one mesh period.
pub fn mesh_stiffness(pairs: &[Series]) -> Result<Figure, FigureError> {
    draw(
        "fig5-mesh-stiffness",
        "Fig. 5: time-varying mesh stiffness over one mesh period (φ = 0 where a tooth pair enters contact)".into(),
        HEIGHT,
        |root| {
            let scaled: Vec<Series> = pairs
                .iter()
                .map(|(n, p)| (format!("pair {n}"), p.iter().map(|&(x, k)| (x, k / 1e8)).collect()))
                .collect();
            lines(
                root,
                "mesh stiffness",
                ("mesh phase φ [–]", "stiffness [10⁸ N/m]"),
                &scaled,
                Some((0.0, 1.0)),
            )?;
            Ok(())
        },
    )
}

/// The stress spectrum of the worst tooth over the S-N curve (ISO 6336-6 style): cycles with at
/// least a stress range, scaled to the required life, against cycles to failure.
pub fn stress_spectrum(
    title: &str,
    spectrum: &[(f64, f64)],
    curve: &[(f64, f64)],
) -> Result<Figure, FigureError> {
    draw(
        "fatigue-stress-spectrum",
        format!("Stress spectrum of {title} over its S-N curve"),
        HEIGHT,
        |root| {
            let (x0, x1) = log_span(
                spectrum
                    .iter()
                    .map(|p| p.1)
                    .filter(|&n| n >= 1.0)
                    .chain(curve.iter().map(|p| p.0)),
            );
            let (y0, y1) = log_span(
                spectrum
                    .iter()
                    .filter(|p| p.1 >= 1.0)
                    .map(|p| p.0)
                    .chain(curve.iter().map(|p| p.1)),
            );
            let mut chart = ChartBuilder::on(root)
                .caption(title, (FONT, 15))
                .margin(8)
                .x_label_area_size(36)
                .y_label_area_size(62)
                .build_cartesian_2d(
                    (x0.max(1.0)..x1).log_scale(),
                    (y0.max(10.0)..y1).log_scale(),
                )?;
            chart
                .configure_mesh()
                .x_desc("cycles (at least the range) / cycles to failure [–]")
                .y_desc("stress range [MPa]")
                .x_label_formatter(&|x| format!("{x:.0e}"))
                .draw()?;
            let step = |points: &[(f64, f64)]| -> Vec<(f64, f64)> {
                points
                    .iter()
                    .filter(|p| p.1 >= 1.0)
                    .map(|&(s, n)| (n, s))
                    .collect()
            };
            chart
                .draw_series(LineSeries::new(step(spectrum), COLOURS[0].stroke_width(2)))?
                .label("spectrum over the required life")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], COLOURS[0].stroke_width(2))
                });
            chart
                .draw_series(LineSeries::new(
                    curve.iter().copied(),
                    COLOURS[1].stroke_width(2),
                ))?
                .label("S-N curve")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], COLOURS[1].stroke_width(2))
                });
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
            Ok(())
        },
    )
}

/// A colour from dark blue through green to yellow (viridis, five anchors) for `t` in 0…1.
fn viridis(t: f64) -> RGBColor {
    const ANCHORS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let u = t.clamp(0.0, 1.0) * 4.0;
    let i = (u as usize).min(3);
    let w = u - i as f64;
    let mix = |a: f64, b: f64| (a + w * (b - a)).round() as u8;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The rainflow matrix as a heat map: cycles per (from, to) cell, colour on a log scale.
pub fn rainflow_matrix(
    title: &str,
    unit: &str,
    matrix: &FromToMatrix,
) -> Result<Figure, FigureError> {
    let cells: Vec<FromToCell> = matrix.cells().collect();
    draw(
        "fatigue-rainflow-matrix",
        format!("Rainflow matrix (from → to) of {title}; colour: log₁₀ of the cycle count"),
        420,
        |root| {
            let (lo, hi) = span(cells.iter().flat_map(|c| {
                [
                    c.from_lower,
                    c.to_lower,
                    c.from_lower + c.width,
                    c.to_lower + c.width,
                ]
            }));
            let max = cells.iter().map(|c| c.count).fold(1.0, f64::max).log10();
            let mut chart = ChartBuilder::on(root)
                .caption(title, (FONT, 15))
                .margin(8)
                .x_label_area_size(36)
                .y_label_area_size(62)
                .build_cartesian_2d(lo..hi, lo..hi)?;
            chart
                .configure_mesh()
                .x_desc(format!("from [{unit}]"))
                .y_desc(format!("to [{unit}]"))
                .disable_mesh()
                .draw()?;
            chart.draw_series(cells.iter().filter(|c| c.count > 0.0).map(|c| {
                let t = if max > 0.0 {
                    c.count.max(1.0).log10() / max
                } else {
                    1.0
                };
                let (from, to, w) = (c.from_lower, c.to_lower, c.width);
                Rectangle::new([(from, to), (from + w, to + w)], viridis(t).filled())
            }))?;
            Ok(())
        },
    )
}

/// Rows of a chart with one row per drive mode: its height \[px\] for `n` modes.
fn per_mode_height(n: usize) -> u32 {
    70 + 16 * n.max(1) as u32
}

/// The y-axis labels of a chart of `names` from the top: the name at a row's centre, none
/// between rows.
fn row_label(names: &[String], y: f64) -> String {
    let from_top = names.len() as f64 - 1.0 - y;
    names
        .get(from_top.round().max(0.0) as usize)
        .filter(|_| (y - y.round()).abs() < 1e-6)
        .cloned()
        .unwrap_or_default()
}

/// Damage per hour per drive mode as horizontal bars (log scale), the modes from the top in the
/// plan's order, one bar per failure mode: the larger of pinion and wheel.
pub fn damage_bars(modes: &[(String, [f64; 2])]) -> Result<Figure, FigureError> {
    let names: Vec<String> = modes.iter().map(|m| m.0.clone()).collect();
    let n = modes.len().max(1);
    draw(
        "fatigue-damage-per-mode",
        "Damage per hour of each drive mode (the more damaged gear of the pair)".into(),
        per_mode_height(n),
        |root| {
            let (x0, x1) = log_span(modes.iter().flat_map(|m| m.1));
            let mut chart = ChartBuilder::on(root)
                .margin(8)
                .x_label_area_size(40)
                .y_label_area_size(110)
                .build_cartesian_2d((x0..x1).log_scale(), -0.5f64..n as f64 - 0.5)?;
            chart
                .configure_mesh()
                .x_desc("damage per hour [1/h]")
                .x_label_formatter(&|x| format!("{x:.0e}"))
                .y_labels(n)
                .y_label_formatter(&|y| row_label(&names, *y))
                .y_label_style((FONT, 11))
                .disable_y_mesh()
                .draw()?;
            for (k, name) in ["bending", "contact"].iter().enumerate() {
                let colour = COLOURS[k];
                chart
                    .draw_series(modes.iter().enumerate().filter(|(_, m)| m.1[k] > 0.0).map(
                        |(i, m)| {
                            let y = (n - 1 - i) as f64 + 0.4 - 0.4 * k as f64;
                            Rectangle::new([(x0, y - 0.38), (m.1[k], y)], colour.filled())
                        },
                    ))?
                    .label(*name)
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 12, y + 5)], colour.filled())
                    });
            }
            legend(&mut chart, SeriesLabelPosition::LowerRight)?;
            Ok(())
        },
    )
}

/// Each drive mode's share of the limiting row's (`row`, such as `gear1 contact`) damage over
/// the duty cycle \[%\], as horizontal bars, the modes from the top in the plan's order.
pub fn damage_shares(row: &str, shares: &[(String, f64)]) -> Result<Figure, FigureError> {
    let names: Vec<String> = shares.iter().map(|s| s.0.clone()).collect();
    let n = shares.len().max(1);
    let top = shares.iter().map(|s| s.1).fold(0.0, f64::max).max(1.0) * 1.1;
    draw(
        "verdict-damage-share",
        format!("Where {row}'s damage over the duty cycle comes from: each drive mode's share"),
        per_mode_height(n),
        |root| {
            let mut chart = ChartBuilder::on(root)
                .margin(8)
                .x_label_area_size(40)
                .y_label_area_size(110)
                .build_cartesian_2d(0.0..top, -0.5f64..n as f64 - 0.5)?;
            chart
                .configure_mesh()
                .x_desc(format!("share of {row}'s damage [%]"))
                .y_labels(n)
                .y_label_formatter(&|y| row_label(&names, *y))
                .y_label_style((FONT, 11))
                .disable_y_mesh()
                .draw()?;
            chart.draw_series(shares.iter().enumerate().map(|(i, s)| {
                let y = (n - 1 - i) as f64;
                Rectangle::new([(0.0, y - 0.38), (s.1, y + 0.38)], COLOURS[1].filled())
            }))?;
            Ok(())
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_is_one_svg_document_with_its_axis_labels() {
        let f =
            mesh_stiffness(&[("2-4".into(), vec![(0.0, 5e8), (0.5, 3e8), (1.0, 5e8)])]).unwrap();
        assert!(f.svg.starts_with("<svg"), "{}", &f.svg[..40]);
        assert_eq!(f.svg.matches("<svg").count(), 1);
        assert!(f.svg.contains("mesh phase"));
        assert!(f.svg.contains("stiffness [10⁸ N/m]"));
    }

    #[test]
    fn viridis_runs_from_purple_to_yellow() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(2.0), viridis(1.0));
    }
}
