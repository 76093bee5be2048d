//! Sweep plots: each metric against the first parameter (one line per combination of the other
//! parameters, their envelope, a limit line, marks such as resonance speeds), and for Monte
//! Carlo runs histograms of each metric over the seeds.

use super::journal::Entry;
use super::report::percentile;
use super::{Case, SweepSpec};
use crate::error::{Error, Result};
use crate::output::csv::write_atomic;
use crate::output::plot::PALETTE;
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
        // Group by the values of the other parameters; within a group, by x.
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
        draw_lines(
            &path,
            &title,
            &xlabel,
            &m.text,
            &lines,
            &limits,
            &spec.plot.marks,
        )?;
        files.push(path);

        if multi_seed {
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
                    &limits,
                )?;
                files.push(path);
            }
        }
    }
    Ok(files)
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
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 620)).into_drawing_area();
        let mut chart = crate::output::plot::chart(&root, title, x0..x1, y0..y1, xlabel, ylabel)
            .map_err(|e| err(&e))?;
        let grey = RGBColor(150, 150, 150);
        for (k, (x, label)) in marks.iter().enumerate() {
            if *x < x0 || *x > x1 {
                continue;
            }
            // Labels of neighbouring marks are staggered in three rows so that they stay legible.
            let ylab = y1 - (k % 3) as f64 * 0.035 * (y1 - y0);
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(*x, y0), (*x, y1)],
                    4,
                    4,
                    grey.stroke_width(1),
                ))
                .map_err(|e| err(&e))?;
            if !label.is_empty() {
                chart
                    .draw_series(std::iter::once(Text::new(
                        label.clone(),
                        (*x, ylab),
                        ("sans-serif", 11).into_font().color(&RGBColor(90, 90, 90)),
                    )))
                    .map_err(|e| err(&e))?;
            }
        }
        for l in lines {
            let c = l.color;
            let w = l.width;
            chart
                .draw_series(LineSeries::new(
                    l.pts.iter().copied().filter(|p| p.1.is_finite()),
                    c.stroke_width(w),
                ))
                .map_err(|e| err(&e))?
                .label(l.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(w))
                });
        }
        // Dashed, so that it never reads as one of the lines (the palette has a red too).
        let red = RGBColor(200, 0, 0);
        for &h in limits {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x0, h), (x1, h)],
                    10,
                    5,
                    red.stroke_width(3),
                ))
                .map_err(|e| err(&e))?
                .label(format!("limit {h}"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], red.stroke_width(3))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    write_atomic(path, |w| w.write_all(svg.as_bytes()))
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
