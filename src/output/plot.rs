//! SVG plots of channel groups against time (the paper's printer and CalComp plots, redone).

use super::csv::Recording;
use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;

/// Line colours of every plot, in order (blue, red, green, purple, orange, cyan, brown, pink,
/// grey, olive).
pub(crate) const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
];

/// One line of a plot.
pub struct Series<'a> {
    pub label: String,
    pub x: &'a [f64],
    pub y: Vec<f64>,
}

/// Plot `series` into an SVG file at `path`; the legend goes in a strip under the chart, so it
/// never covers a curve.
pub fn plot_xy(
    path: &Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    hline: Option<(f64, &str)>,
) -> Result<()> {
    let panel = Panel {
        ylabel: ylabel.to_string(),
        series,
        hline,
    };
    plot_panels(path, title, xlabel, &[panel])
}

/// One panel of [`plot_panels`]: curves sharing a y axis.
pub struct Panel<'a, 'b> {
    pub ylabel: String,
    pub series: &'b [Series<'a>],
    pub hline: Option<(f64, &'b str)>,
}

/// Panels stacked vertically over one x axis (e.g. two runs, then their difference), the first
/// with the title, each with its legend strip under it.
pub fn plot_panels(path: &Path, title: &str, xlabel: &str, panels: &[Panel]) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| Error::io(path, format!("cannot draw plot: {e}"));
    let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in panels {
        for s in p.series {
            for (&x, &y) in s.x.iter().zip(&s.y) {
                if x.is_finite() && y.is_finite() {
                    x0 = x0.min(x);
                    x1 = x1.max(x);
                }
            }
        }
    }
    if !x0.is_finite() {
        (x0, x1) = (0.0, 1.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    const W: u32 = 960;
    const CHART_H: u32 = 500;
    let legends: Vec<Vec<LegendEntry>> = panels
        .iter()
        .map(|p| {
            let mut v: Vec<LegendEntry> = p
                .series
                .iter()
                .enumerate()
                .map(|(k, s)| LegendEntry {
                    label: s.label.clone(),
                    color: PALETTE[k % PALETTE.len()],
                    width: 2,
                    dashed: false,
                })
                .collect();
            if let Some((_, l)) = p.hline {
                v.push(LegendEntry {
                    label: l.to_string(),
                    color: BLACK,
                    width: 1,
                    dashed: false,
                });
            }
            v
        })
        .collect();
    let heights: Vec<u32> = legends
        .iter()
        .map(|l| CHART_H + legend_height(l, W))
        .collect();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (W, heights.iter().sum())).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let mut rest = root.clone();
        for (i, p) in panels.iter().enumerate() {
            let (area, below) = rest.split_vertically(heights[i]);
            rest = below;
            let (y0, y1) = y_range(p);
            let (top, strip) = area.split_vertically(CHART_H);
            let t = if i == 0 { title } else { "" };
            let mut chart =
                chart(&top, t, x0..x1, y0..y1, xlabel, &p.ylabel).map_err(|e| err(&e))?;
            for (k, s) in p.series.iter().enumerate() {
                let c = PALETTE[k % PALETTE.len()];
                chart
                    .draw_series(LineSeries::new(
                        s.x.iter()
                            .copied()
                            .zip(s.y.iter().copied())
                            .filter(|p| p.1.is_finite()),
                        c.stroke_width(2),
                    ))
                    .map_err(|e| err(&e))?;
            }
            if let Some((h, _)) = p.hline {
                chart
                    .draw_series(LineSeries::new(
                        vec![(x0, h), (x1, h)],
                        BLACK.stroke_width(1),
                    ))
                    .map_err(|e| err(&e))?;
            }
            draw_legend(&strip, &legends[i]).map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    super::csv::write_atomic(path, |w| w.write_all(svg.as_bytes()))
}

/// The y range of a panel, padded by 5 %.
fn y_range(p: &Panel) -> (f64, f64) {
    let (mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in p.series {
        for &y in &s.y {
            if y.is_finite() {
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
    }
    if let Some((h, _)) = p.hline {
        y0 = y0.min(h);
        y1 = y1.max(h);
    }
    if !y0.is_finite() {
        (y0, y1) = (-1.0, 1.0);
    }
    let pad = if y1 > y0 {
        0.05 * (y1 - y0)
    } else {
        y0.abs().max(1e-12) * 0.1
    };
    (y0 - pad, y1 + pad)
}

/// One entry of a legend strip.
pub(crate) struct LegendEntry {
    pub label: String,
    pub color: RGBColor,
    pub width: u32,
    pub dashed: bool,
}

const LEGEND_ROW: u32 = 22;

/// Entries per row and the column width (px) of a legend strip `w` wide.
fn legend_layout(entries: &[LegendEntry], w: u32) -> (usize, u32) {
    let longest = entries
        .iter()
        .map(|e| e.label.chars().count())
        .max()
        .unwrap_or(0) as u32;
    // About 7 px per character at 13 px, plus the line sample and a gap.
    let col = longest * 7 + 50;
    let per_row = ((w.saturating_sub(100)) / col.max(1)).max(1) as usize;
    (per_row, col)
}

/// Height (px) of the legend strip of `entries` (0 without entries).
pub(crate) fn legend_height(entries: &[LegendEntry], w: u32) -> u32 {
    if entries.is_empty() {
        return 0;
    }
    let (per_row, _) = legend_layout(entries, w);
    8 + LEGEND_ROW * entries.len().div_ceil(per_row) as u32
}

/// Draws `entries` into `area` (a strip under a chart), left to right, row by row.
pub(crate) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[LegendEntry],
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, _) = area.dim_in_pixel();
    let (per_row, col) = legend_layout(entries, w);
    for (k, e) in entries.iter().enumerate() {
        let x = 94 + (k % per_row) as i32 * col as i32;
        let y = 4 + (k / per_row) as i32 * LEGEND_ROW as i32 + LEGEND_ROW as i32 / 2;
        let style = e.color.stroke_width(e.width);
        if e.dashed {
            area.draw(&PathElement::new(vec![(x, y), (x + 10, y)], style))?;
            area.draw(&PathElement::new(vec![(x + 16, y), (x + 26, y)], style))?;
        } else {
            area.draw(&PathElement::new(vec![(x, y), (x + 26, y)], style))?;
        }
        area.draw(&Text::new(
            e.label.clone(),
            (x + 32, y - 7),
            ("sans-serif", 13).into_font(),
        ))?;
    }
    Ok(())
}

/// A chart over f64 x f64 on backend DB.
pub(crate) type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The house chart: caption, label areas, and a mesh with readable ticks on both axes (every
/// plot guideway draws, time histories and sweep results alike, starts here).
pub(crate) fn chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    xlabel: &str,
    ylabel: &str,
) -> std::result::Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    // Ticks within round-off of zero (-5.55e-17 on a symmetric range) read as 0.
    let (xs, ys) = (x.end - x.start, y.end - y.start);
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(x, y)?;
    let fx = move |v: &f64| tick(snap(*v, xs));
    let fy = move |v: &f64| tick(snap(*v, ys));
    chart
        .configure_mesh()
        .x_desc(xlabel)
        .y_desc(ylabel)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()?;
    Ok(chart)
}

/// `v`, or 0 when it is within 1e-9 of the axis span `span` of zero.
pub(crate) fn snap(v: f64, span: f64) -> f64 {
    if v.abs() < 1e-9 * span.abs() {
        0.0
    } else {
        v
    }
}

/// Tick labels that read well: plain decimals in a human range, exponents outside it.
pub(crate) fn tick(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&a) {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.2e}")
    }
}

/// A plot of named channels from a recording against time. `relative`: plot each channel's
/// change from its initial value, the reference named by the given words (e.g. "static
/// equilibrium"), which the y label states.
pub fn plot_channels(
    path: &Path,
    title: &str,
    rec: &Recording,
    channels: &[String],
    ylabel: &str,
    relative: Option<&str>,
) -> Result<()> {
    let series: Vec<Series> = channels
        .iter()
        .filter_map(|c| {
            rec.column(c).map(|mut y| {
                if relative.is_some() {
                    let y0 = y.first().copied().unwrap_or(0.0);
                    y.iter_mut().for_each(|v| *v -= y0);
                }
                Series {
                    label: c.clone(),
                    x: &rec.time,
                    y,
                }
            })
        })
        .collect();
    let ylabel = match relative {
        Some(r) => format!("relative to {r} {ylabel}").trim_end().to_string(),
        None => ylabel.to_string(),
    };
    plot_xy(path, title, "time [s]", &ylabel, &series, None)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn draw(series: &[Series], relative: Option<&str>) -> String {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("p.svg");
        let rec = Recording {
            names: series.iter().map(|s| s.label.clone()).collect(),
            time: series[0].x.to_vec(),
            values: (0..series[0].x.len())
                .map(|k| series.iter().map(|s| s.y[k]).collect())
                .collect(),
        };
        plot_channels(&p, "T", &rec, &rec.names, "[m]", relative).unwrap();
        std::fs::read_to_string(p).unwrap()
    }

    #[test]
    fn a_tick_at_zero_reads_0_not_round_off() {
        assert_eq!(tick(snap(-5.551115123125783e-17, 2.0)), "0");
        assert_eq!(tick(snap(1e-12, 1e-4)), "1.00e-12");
        // A symmetric range whose ticks pass zero with round-off.
        let t: Vec<f64> = (0..101).map(|k| k as f64 * 0.01).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| 0.1 * (2.0 * PI * t).sin() + 0.3 - 0.3)
            .collect();
        let svg = draw(
            &[Series {
                label: "a".into(),
                x: &t,
                y,
            }],
            None,
        );
        assert!(!svg.contains("e-17") && !svg.contains("e-18"), "{svg}");
    }

    #[test]
    fn relative_plots_say_relative_to_what_and_legends_sit_below_the_chart() {
        let t: Vec<f64> = (0..50).map(|k| k as f64 * 0.02).collect();
        let y: Vec<f64> = t.iter().map(|t| 5.0 + t).collect();
        let svg = draw(
            &[Series {
                label: "body.z".into(),
                x: &t,
                y,
            }],
            Some("static equilibrium"),
        );
        assert!(svg.contains("relative to static equilibrium [m]"), "{svg}");
        assert!(!svg.contains("initial"));
        // The legend text lies below the plotting area (the x axis label is at the bottom of
        // the 500 px chart).
        let legend_y = text_y(&svg, "body.z").unwrap();
        assert!(legend_y > 500.0, "legend at y = {legend_y}");
    }

    /// The y coordinate of the `<text>` whose content is `what`.
    fn text_y(svg: &str, what: &str) -> Option<f64> {
        let end = svg
            .find(&format!(">{what}</text>"))
            .or_else(|| svg.find(&format!(">\n{what}\n</text>")))?;
        let start = svg[..end].rfind("<text")?;
        let tag = &svg[start..end];
        let y = tag.split(" y=\"").nth(1)?.split('"').next()?;
        y.parse().ok()
    }
    use std::f64::consts::PI;
}
