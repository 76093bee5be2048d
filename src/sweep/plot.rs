//! Sweep plots: each metric against the first parameter (one line per combination of the other
//! parameters, their envelope, a limit line, marks such as resonance speeds), and for Monte
//! Carlo runs histograms of each metric over the seeds.

use super::journal::Entry;
use super::report::percentile;
use super::{Case, SweepSpec};
use crate::error::{Error, Result};
use crate::output::csv::write_atomic;
use crate::output::plot::{draw_legend, legend_height, LegendEntry, PALETTE};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Most lines drawn one by one; beyond this only the envelope is drawn.
const MAX_SERIES: usize = 10;
/// Most grid points that get a histogram of their own.
const MAX_HISTOGRAMS: usize = 12;

fn slug(s: &str) -> String {
    let t: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    let mut out = String::new();
    for c in t.chars() {
        if !(c == '_' && out.ends_with('_')) {
            out.push(c);
        }
    }
    out.trim_matches('_').to_string()
}

/// The last component of a path, for short legends (`trains.hslm.train.id` -> `id`).
fn short(path: &str) -> &str {
    path.rsplit('.').next().unwrap_or(path)
}

/// The other parameters' values of a group of cases, and its metric values by (ordered) x.
type Group = (Vec<f64>, BTreeMap<u64, Vec<f64>>);

struct Line {
    label: String,
    pts: Vec<(f64, f64)>,
    color: RGBColor,
    width: u32,
}

/// Write every plot; returns the files.
pub fn write_plots(spec: &SweepSpec, cases: &[Case], entries: &[&Entry]) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    let paths = spec.cases.paths();
    let scale = if spec.plot.x_scale == 0.0 {
        1.0
    } else {
        spec.plot.x_scale
    };
    let xlabel = spec
        .plot
        .x_label
        .clone()
        .unwrap_or_else(|| paths.first().cloned().unwrap_or_default());
    let multi_seed = spec.seeds.is_some_and(|s| s.count > 1);
    for (k, m) in spec.metrics.iter().enumerate() {
        let (groups, env) = group_by_others(entries, k, scale);
        let lines = metric_lines(m, &paths, &groups, &env, multi_seed);
        let limits: Vec<f64> = spec
            .plot
            .limits
            .iter()
            .filter(|l| l.0 == k)
            .map(|l| l.1)
            .collect();
        let title = if groups.len() > MAX_SERIES {
            format!("{} ({} series: envelope only)", m.text, groups.len())
        } else {
            m.text.clone()
        };
        let path = spec
            .out
            .join(format!("metric{}_{}.svg", k + 1, slug(&m.text)));
        let ylabel = match metric_unit(spec, m) {
            Some(u) => format!("{} [{u}]", m.text),
            None => m.text.clone(),
        };
        draw_lines(
            &path,
            &title,
            &xlabel,
            &ylabel,
            &lines,
            &limits,
            &spec.plot.marks,
        )?;
        files.push(path);
        if multi_seed {
            files.extend(histograms(spec, cases, entries, k, &limits)?);
        }
    }
    Ok(files)
}

/// Metric `k`'s values grouped by the values of the other parameters (key: their bits) and,
/// within a group, by plotted x; and the envelope (max over everything) at each x.
fn group_by_others(
    entries: &[&Entry],
    k: usize,
    scale: f64,
) -> (BTreeMap<Vec<u64>, Group>, BTreeMap<u64, f64>) {
    let mut groups: BTreeMap<Vec<u64>, Group> = BTreeMap::new();
    let mut env: BTreeMap<u64, f64> = BTreeMap::new();
    for e in entries {
        let Some(y) = e.metrics.get(k).copied().flatten() else {
            continue;
        };
        // Seeds alone (no parameter): one point at x = 0, the histograms tell the story.
        let x = e.params.first().map_or(0.0, |p| p * scale);
        let others = e.params.get(1..).unwrap_or_default();
        let key: Vec<u64> = others.iter().map(|v| v.to_bits()).collect();
        let g = groups
            .entry(key)
            .or_insert_with(|| (others.to_vec(), BTreeMap::new()));
        g.1.entry(ordered(x)).or_default().push(y);
        let slot = env.entry(ordered(x)).or_insert(f64::NEG_INFINITY);
        *slot = slot.max(y);
    }
    (groups, env)
}

/// One line per group (the median over seeds), at most [`MAX_SERIES`], then the envelope when
/// there is more than one line's worth.
fn metric_lines(
    m: &super::metric::Metric,
    paths: &[String],
    groups: &BTreeMap<Vec<u64>, Group>,
    env: &BTreeMap<u64, f64>,
    multi_seed: bool,
) -> Vec<Line> {
    let mut lines = Vec::new();
    let several = groups.len() > 1 || multi_seed;
    if groups.len() <= MAX_SERIES {
        for (i, (_, (others, byx))) in groups.iter().enumerate() {
            let mut label: Vec<String> = paths
                .get(1..)
                .unwrap_or_default()
                .iter()
                .zip(others)
                .map(|(p, v)| format!("{} = {v}", short(p)))
                .collect();
            if multi_seed {
                label.push("P50 over seeds".into());
            }
            let pts = byx
                .iter()
                .map(|(x, ys)| {
                    let mut ys = ys.clone();
                    ys.sort_by(f64::total_cmp);
                    (unordered(*x), percentile(&ys, 50.0))
                })
                .collect();
            let label = if label.is_empty() {
                m.text.clone()
            } else {
                label.join(", ")
            };
            lines.push(Line {
                label,
                pts,
                color: PALETTE[i % PALETTE.len()],
                width: 2,
            });
        }
    }
    if several {
        let what = if multi_seed && groups.len() > 1 {
            "envelope (max over parameters and seeds)"
        } else if multi_seed {
            "max over seeds"
        } else {
            "envelope (max)"
        };
        lines.push(Line {
            label: what.into(),
            pts: env.iter().map(|(x, y)| (unordered(*x), *y)).collect(),
            color: BLACK,
            width: 3,
        });
    }
    lines
}

/// Metric `k`'s histogram over seeds at each grid point (the first [`MAX_HISTOGRAMS`]).
fn histograms(
    spec: &SweepSpec,
    cases: &[Case],
    entries: &[&Entry],
    k: usize,
    limits: &[f64],
) -> Result<Vec<PathBuf>> {
    let m = &spec.metrics[k];
    let paths = spec.cases.paths();
    let mut files = Vec::new();
    let npoints = cases.last().map_or(0, |c| c.point + 1);
    for p in 0..npoints.min(MAX_HISTOGRAMS) {
        let ys: Vec<f64> = entries
            .iter()
            .filter(|e| cases[e.case].point == p)
            .filter_map(|e| e.metrics.get(k).copied().flatten())
            .collect();
        if ys.is_empty() {
            continue;
        }
        let at: Vec<String> = cases
            .iter()
            .find(|c| c.point == p)
            .map(|c| {
                paths
                    .iter()
                    .zip(&c.values)
                    .map(|(a, v)| format!("{} = {v}", short(a)))
                    .collect()
            })
            .unwrap_or_default();
        let path = spec
            .out
            .join(format!("hist{}_{}_point{p}.svg", k + 1, slug(&m.text)));
        draw_histogram(
            &path,
            &format!("{} at {}", m.text, at.join(", ")),
            &m.text,
            &ys,
            limits,
        )?;
        files.push(path);
    }
    Ok(files)
}

/// The unit of a metric's values: the channel's in the model's unit system (aw in m/s2, wz
/// none), or `None` when the model cannot tell.
fn metric_unit(spec: &SweepSpec, m: &super::metric::Metric) -> Option<String> {
    match m.func.as_str() {
        "aw" => return Some("m/s2".into()),
        "wz" => return None,
        _ => {}
    }
    let sim = crate::Simulation::from_json_str(&spec.model_text, &spec.base_dir, &spec.model_label)
        .ok()?;
    let c = sim.channels().iter().find(|c| c.name == m.channel)?;
    Some(
        crate::units::unit_of(sim.units(), c.quantity)
            .name
            .to_string(),
    )
}

/// f64 -> u64 preserving order (for map keys).
fn ordered(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | (1 << 63)
    }
}
fn unordered(k: u64) -> f64 {
    if k >> 63 == 1 {
        f64::from_bits(k & !(1 << 63))
    } else {
        f64::from_bits(!k)
    }
}

fn bounds(lines: &[Line], extra_y: &[f64]) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for l in lines {
        for &(x, y) in &l.pts {
            if x.is_finite() && y.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    for &y in extra_y {
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    // Metrics like peak accelerations read best from zero.
    if y0 > 0.0 && y0 < 0.5 * y1 {
        y0 = 0.0;
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let pad = if y1 > y0 {
        0.05 * (y1 - y0)
    } else {
        y0.abs().max(1e-12) * 0.1
    };
    (x0, x1, y0 - if y0 == 0.0 { 0.0 } else { pad }, y1 + pad)
}

fn draw_lines(
    path: &Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    lines: &[Line],
    limits: &[f64],
    marks: &[(f64, String)],
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| Error::io(path, format!("cannot draw plot: {e}"));
    let (x0, x1, y0, y1) = bounds(lines, limits);
    let mut entries: Vec<LegendEntry> = lines
        .iter()
        .map(|l| LegendEntry {
            label: l.label.clone(),
            color: l.color,
            width: l.width,
            dashed: false,
        })
        .collect();
    // Dashed, so that it never reads as one of the lines (the palette has a red too).
    let red = RGBColor(200, 0, 0);
    for &h in limits {
        entries.push(LegendEntry {
            label: format!("limit {h}"),
            color: red,
            width: 3,
            dashed: true,
        });
    }
    const W: u32 = 1100;
    const CHART_H: u32 = 620;
    // Mark labels sit in rows above the plotting area, as many as it takes for none to overlap.
    let rows = mark_rows(marks, x0, x1, W);
    let nrows = rows.iter().copied().max().map_or(0, |r| r + 1) as u32;
    let marks_h = 14 * nrows;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(
            &mut svg,
            (W, CHART_H + marks_h + legend_height(&entries, W)),
        )
        .into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let (top, strip) = root.split_vertically(CHART_H + marks_h);
        let (label_band, plot_area) = if marks_h > 0 {
            let (a, b) = top.split_vertically(marks_h + 40);
            // The title stays above the labels: draw it in the band, chart below.
            a.draw(&Text::new(
                title.to_string(),
                (W as i32 / 2, 8),
                ("sans-serif", 22)
                    .into_font()
                    .into_text_style(&a)
                    .pos(Pos::new(HPos::Center, VPos::Top)),
            ))
            .map_err(|e| err(&e))?;
            (Some(a), b)
        } else {
            (None, top.clone())
        };
        let chart_title = if label_band.is_some() { "" } else { title };
        let mut chart =
            crate::output::plot::chart(&plot_area, chart_title, x0..x1, y0..y1, xlabel, ylabel)
                .map_err(|e| err(&e))?;
        let grey = RGBColor(150, 150, 150);
        for (k, (x, label)) in marks.iter().enumerate() {
            if *x < x0 || *x > x1 {
                continue;
            }
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(*x, y0), (*x, y1)],
                    4,
                    4,
                    grey.stroke_width(1),
                ))
                .map_err(|e| err(&e))?;
            if let (Some(band), false) = (&label_band, label.is_empty()) {
                let (px, _) = chart.backend_coord(&(*x, y1));
                let py = 40 + 14 * rows[k] as i32;
                band.draw(&Text::new(
                    label.clone(),
                    (px, py),
                    ("sans-serif", 11)
                        .into_font()
                        .color(&RGBColor(90, 90, 90))
                        .pos(Pos::new(HPos::Center, VPos::Top)),
                ))
                .map_err(|e| err(&e))?;
            }
        }
        for l in lines {
            chart
                .draw_series(LineSeries::new(
                    l.pts.iter().copied().filter(|p| p.1.is_finite()),
                    l.color.stroke_width(l.width),
                ))
                .map_err(|e| err(&e))?;
        }
        for &h in limits {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x0, h), (x1, h)],
                    10,
                    5,
                    red.stroke_width(3),
                ))
                .map_err(|e| err(&e))?;
        }
        draw_legend(&strip, &entries).map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    write_atomic(path, |w| w.write_all(svg.as_bytes()))
}

/// The label row of each mark: the first row in which its label (centred on the mark, about 6
/// px per character at 11 px) clears the labels already there. Marks outside [x0, x1] get row 0.
fn mark_rows(marks: &[(f64, String)], x0: f64, x1: f64, w: u32) -> Vec<usize> {
    // The plotting area spans roughly w - 110 px (the y label area and margins).
    let px = |x: f64| 94.0 + (x - x0) / (x1 - x0) * (w as f64 - 110.0);
    let mut order: Vec<usize> = (0..marks.len()).collect();
    order.sort_by(|&a, &b| marks[a].0.total_cmp(&marks[b].0));
    let mut row_end: Vec<f64> = Vec::new();
    let mut rows = vec![0; marks.len()];
    for k in order {
        let (x, label) = &marks[k];
        if *x < x0 || *x > x1 || label.is_empty() {
            continue;
        }
        let half = 3.0 * label.chars().count() as f64 + 4.0;
        let (a, b) = (px(*x) - half, px(*x) + half);
        let r = row_end.iter().position(|&e| e < a).unwrap_or(row_end.len());
        if r == row_end.len() {
            row_end.push(b);
        } else {
            row_end[r] = b;
        }
        rows[k] = r;
    }
    rows
}

fn draw_histogram(
    path: &Path,
    title: &str,
    xlabel: &str,
    ys: &[f64],
    limits: &[f64],
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| Error::io(path, format!("cannot draw plot: {e}"));
    let mut sorted = ys.to_vec();
    sorted.sort_by(f64::total_cmp);
    let (lo, hi) = (sorted[0], sorted[sorted.len() - 1]);
    // Square-root rule for the bin count, at least 5 and at most 50 bins.
    let nb = ((sorted.len() as f64).sqrt().ceil() as usize).clamp(5, 50);
    let width = if hi > lo {
        (hi - lo) / nb as f64
    } else {
        lo.abs().max(1e-12) * 0.1
    };
    let mut counts = vec![0usize; nb];
    for &y in &sorted {
        let b = (((y - lo) / width) as usize).min(nb - 1);
        counts[b] += 1;
    }
    let cmax = counts.iter().copied().max().unwrap_or(1) as f64;
    let x0 = lo.min(limits.iter().copied().fold(f64::INFINITY, f64::min));
    let x1 = (lo + width * nb as f64).max(limits.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    let pcts = [(50.0, "P50"), (90.0, "P90"), (99.0, "P99")];
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (960, 540)).into_drawing_area();
        let ylabel = format!("cases (of {})", sorted.len());
        let mut chart =
            crate::output::plot::chart(&root, title, x0..x1, 0.0..cmax * 1.1, xlabel, &ylabel)
                .map_err(|e| err(&e))?;
        let blue = PALETTE[0];
        chart
            .draw_series(counts.iter().enumerate().map(|(i, &c)| {
                let a = lo + i as f64 * width;
                Rectangle::new([(a, 0.0), (a + width, c as f64)], blue.mix(0.6).filled())
            }))
            .map_err(|e| err(&e))?;
        for (p, name) in pcts {
            let v = percentile(&sorted, p);
            let c = RGBColor(60, 60, 60);
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(v, 0.0), (v, cmax * 1.05)],
                    5,
                    3,
                    c.stroke_width(1),
                ))
                .map_err(|e| err(&e))?;
            // Right of the line, or left of it near the right edge, so the label stays inside.
            let near_right = v > x0 + 0.85 * (x1 - x0);
            let h = if near_right { HPos::Right } else { HPos::Left };
            let font = ("sans-serif", 12)
                .into_font()
                .into_text_style(&root)
                .pos(Pos::new(h, VPos::Top));
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{name} {v:.4}"),
                    (v, cmax * 1.08),
                    font,
                )))
                .map_err(|e| err(&e))?;
        }
        for &h in limits {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(h, 0.0), (h, cmax * 1.1)],
                    10,
                    5,
                    RGBColor(200, 0, 0).stroke_width(3),
                ))
                .map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    write_atomic(path, |w| w.write_all(svg.as_bytes()))
}
