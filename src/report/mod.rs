//! The HTML report (issue 15): one self-contained file, `DIR/report.html`, that a person opens
//! in a browser with no network: the summary table, interactive time histories (zoom, pan, pick
//! channels, units on the axes), the ride-comfort channels, and an animation of the vehicle over
//! the guideway (side view; spans deflecting from their modal coordinates). For a sweep folder:
//! each metric against the first parameter, one trace per combination of the others, the
//! envelope and the limits.
//!
//! The page's script and style (`page.js`, `page.css`) are written for guideway and inlined; the
//! data goes in as one JSON object. The page exposes what it drew as `window.guidewayReport`
//! (traces and point counts per plot, the animation's frame), which the browser test reads.
//!
//! Decimation, stated in the page too: a history of more than [`MAX_POINTS`] samples is cut into
//! `MAX_POINTS / 2` equal buckets of consecutive samples, and each bucket contributes its
//! minimum and its maximum, in time order, at their own times (peaks survive). The animation
//! holds at most [`MAX_FRAMES`] frames, every k-th output sample (k the smallest that fits).
//! The summary table's min / max / rms come from every sample.

pub mod anim;
pub mod sweep;

use crate::error::{Error, Result};
use crate::output::csv::{read_csv, write_atomic, Recording};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Most points of one history in the page (see the module doc for the rule).
pub const MAX_POINTS: usize = 2000;
/// Most frames of the animation.
pub const MAX_FRAMES: usize = 400;

const PAGE_JS: &str = include_str!("page.js");
const PAGE_CSS: &str = include_str!("page.css");

/// Suffixes of a comfort meter's channels (`outputs.comfort`): `X.aw_running` marks X a meter.
const METER_SUFFIXES: [&str; 5] = ["weighted", "aw", "aw_running", "mtvv", "vdv"];

/// Sample indices kept of a history of `n` samples whose values are `v` (the module doc's rule).
pub fn decimate(v: &[f64]) -> Vec<usize> {
    let n = v.len();
    if n <= MAX_POINTS {
        return (0..n).collect();
    }
    let buckets = MAX_POINTS / 2;
    let mut out = Vec::with_capacity(MAX_POINTS);
    for b in 0..buckets {
        let (i0, i1) = (b * n / buckets, (b + 1) * n / buckets);
        let (mut lo, mut hi) = (i0, i0);
        for i in i0..i1 {
            // NaN never wins a comparison: a bucket of NaN keeps its first sample.
            if v[i] < v[lo] {
                lo = i;
            }
            if v[i] > v[hi] {
                hi = i;
            }
        }
        if lo == hi {
            out.push(lo);
        } else {
            out.push(lo.min(hi));
            out.push(lo.max(hi));
        }
    }
    out
}

/// A number for the page: 7 significant digits (the plots need no more; the file stays small).
fn num(x: f64) -> Value {
    if !x.is_finite() {
        return Value::Null;
    }
    let s = format!("{x:.6e}");
    serde_json::from_str(&s).unwrap_or(Value::Null)
}

fn nums(xs: impl IntoIterator<Item = f64>) -> Value {
    Value::Array(xs.into_iter().map(num).collect())
}

/// The page: `data` is the report's JSON, inlined where no `</script>` can end it early.
pub fn page(title: &str, data: &Value) -> String {
    let json = data.to_string().replace("</", "<\\/");
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>\n{PAGE_CSS}</style></head>\n<body>\n\
         <div id=\"app\"></div>\n\
         <script type=\"application/json\" id=\"guideway-data\">{json}</script>\n\
         <script>\n{PAGE_JS}</script>\n</body></html>\n",
        html_escape(title)
    )
}

pub fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// What a run folder holds that the report shows.
pub struct RunFolder {
    pub dir: PathBuf,
    pub rec: Recording,
    pub units: BTreeMap<String, String>,
    pub unit_system: String,
    pub summary: String,
    /// The model path as the run recorded it, and whether the file is still the one run.
    pub model: Option<(PathBuf, bool)>,
}

impl RunFolder {
    /// Reads DIR/results.csv, its sidecar and DIR/summary.txt (optional).
    pub fn read(dir: &Path) -> Result<RunFolder> {
        let csv = dir.join("results.csv");
        let text = std::fs::read_to_string(&csv).map_err(|e| {
            Error::io(
                &csv,
                format!("cannot read it ({e}): `guideway report` needs a run folder (results.csv) or a sweep folder (cases.csv)"),
            )
        })?;
        let rec = read_csv(&text).map_err(|e| Error::io(&csv, e))?;
        let meta = crate::output::meta::read_meta(&csv)?;
        let summary = std::fs::read_to_string(dir.join("summary.txt")).unwrap_or_default();
        let (units, unit_system, model) = match meta {
            Some(m) => {
                let model = m.model.map(|o| {
                    let p = PathBuf::from(&o.path);
                    let same = match (&o.sha256, std::fs::read(&p)) {
                        (Some(h), Ok(bytes)) => *h == crate::output::meta::sha256_hex(&bytes),
                        _ => false,
                    };
                    (p, same)
                });
                (m.channels, m.units, model)
            }
            None => (BTreeMap::new(), String::new(), None),
        };
        Ok(RunFolder {
            dir: dir.to_path_buf(),
            rec,
            units,
            unit_system,
            summary,
            model,
        })
    }
}

/// Min, max and rms of a channel over every sample.
fn stats(v: &[f64]) -> (f64, f64, f64) {
    let (mut lo, mut hi, mut sq) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
    for &x in v {
        lo = lo.min(x);
        hi = hi.max(x);
        sq += x * x;
    }
    let rms = if v.is_empty() {
        0.0
    } else {
        (sq / v.len() as f64).sqrt()
    };
    (lo, hi, rms)
}

/// The channels that are comfort meters' outputs (their prefix has an `.aw_running`).
fn meter_channels(names: &[String]) -> Vec<bool> {
    names
        .iter()
        .map(|n| {
            METER_SUFFIXES.iter().any(|s| {
                n.strip_suffix(s)
                    .and_then(|p| p.strip_suffix('.'))
                    .is_some_and(|p| names.iter().any(|m| *m == format!("{p}.aw_running")))
            })
        })
        .collect()
}

/// The report's data for a run: channels (decimated), summary rows, plot groups, animation.
pub fn run_data(title: &str, f: &RunFolder, animation: Option<Value>) -> Value {
    let rec = &f.rec;
    let cols: Vec<Vec<f64>> = (0..rec.names.len())
        .map(|j| rec.values.iter().map(|r| r[j]).collect())
        .collect();
    let unit = |n: &str| f.units.get(n).cloned().unwrap_or_default();
    let mut channels = Vec::new();
    let mut rows = Vec::new();
    for (j, name) in rec.names.iter().enumerate() {
        let keep = decimate(&cols[j]);
        let (lo, hi, rms) = stats(&cols[j]);
        rows.push(json!([name, unit(name), num(lo), num(hi), num(rms)]));
        channels.push(json!({
            "name": name,
            "unit": unit(name),
            "t": nums(keep.iter().map(|&i| rec.time[i])),
            "v": nums(keep.iter().map(|&i| cols[j][i])),
        }));
    }
    // One plot per unit (channels of one unit share an axis), the meters in a plot of their own.
    let meters = meter_channels(&rec.names);
    let mut by_unit: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    let mut comfort = Vec::new();
    for (j, name) in rec.names.iter().enumerate() {
        if meters[j] {
            comfort.push(j);
        } else {
            by_unit.entry(unit(name)).or_default().push(j);
        }
    }
    let mut plots: Vec<Value> = by_unit
        .into_iter()
        .map(|(u, js)| {
            let label = if u.is_empty() { "(no unit)".into() } else { u };
            json!({"id": format!("unit:{label}"), "title": format!("Channels in {label}"),
                   "channels": js, "shown": js.iter().take(4).collect::<Vec<_>>()})
        })
        .collect();
    if !comfort.is_empty() {
        let shown: Vec<usize> = comfort
            .iter()
            .copied()
            .filter(|&j| !rec.names[j].ends_with(".weighted") && !rec.names[j].ends_with(".vdv"))
            .collect();
        plots.push(
            json!({"id": "comfort", "title": "Ride comfort (ISO 2631-1 meters)",
                          "channels": comfort, "shown": shown}),
        );
    }
    json!({
        "kind": "run",
        "title": title,
        "units": f.unit_system,
        "samples": rec.time.len(),
        "maxPoints": MAX_POINTS,
        "channels": channels,
        "summaryRows": rows,
        "summaryText": f.summary,
        "plots": plots,
        "animation": animation,
    })
}

/// Writes DIR/report.html for a run folder; `model` overrides the one the sidecar names (the
/// animation re-runs it). Returns the file and the warnings (e.g. no animation, and why).
pub fn write_run_report(dir: &Path, model: Option<&Path>) -> Result<(PathBuf, Vec<String>)> {
    let f = RunFolder::read(dir)?;
    let mut warnings = Vec::new();
    let model_path = match (model, &f.model) {
        (Some(m), _) => Some(m.to_path_buf()),
        (None, Some((p, true))) => Some(p.clone()),
        (None, Some((p, false))) => {
            warnings.push(format!(
                "no animation: the model {} {} (give it with --model)",
                p.display(),
                if p.is_file() {
                    "is no longer the file this run used (its SHA-256 differs)"
                } else {
                    "is not there"
                }
            ));
            None
        }
        (None, None) => {
            warnings.push("no animation: results.meta.json names no model".into());
            None
        }
    };
    let mut title = String::new();
    let animation = match model_path {
        Some(m) => match anim::animation(&m) {
            Ok((t, a)) => {
                title = t;
                Some(a)
            }
            Err(e) => {
                warnings.push(format!("no animation: {e}"));
                None
            }
        },
        None => None,
    };
    if title.is_empty() {
        title = f
            .summary
            .lines()
            .next()
            .unwrap_or("guideway run")
            .to_string();
    }
    let data = run_data(&title, &f, animation);
    let path = dir.join("report.html");
    let html = page(&title, &data);
    write_atomic(&path, |w| w.write_all(html.as_bytes()))?;
    Ok((path, warnings))
}

/// Writes DIR/report.html for a run folder (results.csv) or a sweep folder (cases.csv).
pub fn write_report(dir: &Path, model: Option<&Path>) -> Result<(PathBuf, Vec<String>)> {
    if dir.join("cases.csv").is_file() && !dir.join("results.csv").is_file() {
        let p = sweep::write_sweep_report(dir, None)?;
        return Ok((p, vec![]));
    }
    write_run_report(dir, model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_histories_are_kept_whole() {
        let v: Vec<f64> = (0..MAX_POINTS).map(|i| i as f64).collect();
        assert_eq!(decimate(&v), (0..MAX_POINTS).collect::<Vec<_>>());
    }

    #[test]
    fn decimation_keeps_every_peak_and_the_order() {
        let n = 10 * MAX_POINTS + 7;
        let v: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let keep = decimate(&v);
        assert!(keep.len() <= MAX_POINTS);
        assert!(keep.windows(2).all(|w| w[0] < w[1]));
        let max = v.iter().cloned().fold(f64::MIN, f64::max);
        let min = v.iter().cloned().fold(f64::MAX, f64::min);
        assert!(keep.iter().any(|&i| v[i] == max) && keep.iter().any(|&i| v[i] == min));
        // A spike of one sample anywhere survives.
        let mut w = vec![0.0; n];
        w[12345] = 9.0;
        assert!(decimate(&w).contains(&12345));
    }

    #[test]
    fn the_data_cannot_close_the_script_element() {
        let p = page("a<b", &json!({"title": "</script><script>alert(1)"}));
        assert_eq!(p.matches("</script>").count(), 2);
        assert!(p.contains("<title>a&lt;b</title>"));
    }

    #[test]
    fn meters_are_found_by_their_running_rms() {
        let names: Vec<String> = [
            "seat.aw",
            "seat.aw_running",
            "seat.vdv",
            "body.aw",
            "x.mtvv",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        assert_eq!(meter_channels(&names), vec![true, true, true, false, false]);
    }
}
