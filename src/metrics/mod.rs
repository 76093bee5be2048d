//! Ride comfort and other metrics of sampled acceleration signals (uniform interval dt).
//!
//! Pure functions on slices, plus running filters ([`weighting::WeightingFilter`],
//! [`RunningRms`]) whose state is a plain value, so an FMU can output a running a_w.
//!
//! All figures are in SI: accelerations are converted to m/s² by the caller's `unit_to_m`
//! (0.0254 for a model in inches) before weighting, because the weightings and Sperling's index
//! are defined on physical units.
//!
//! - ISO 2631-1:1997: weighted rms a_w (eq. 1), running rms with integration time τ = 1 s
//!   (eq. 2 linear, eq. 3 exponential), MTVV = max of the running rms (eq. 4), VDV
//!   `(∫ a_w⁴ dt)^(1/4)` (eq. 5, m/s^1.75), crest factor max|a_w| / a_w (§6.2.1).
//! - Sperling's Wz: [`sperling`].

pub mod meter;
pub mod sperling;
pub mod weighting;

use std::fmt::Write;
use weighting::{Weighting, WeightingFilter};

/// Root mean square (0 for an empty slice).
pub fn rms(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt()
}

/// Largest |value|.
pub fn max_abs(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Vibration dose value `(Σ a⁴ dt)^(1/4)` of an already weighted signal (m/s^1.75 for m/s²).
pub fn vdv(weighted: &[f64], dt: f64) -> f64 {
    (weighted.iter().map(|a| a.powi(4)).sum::<f64>() * dt).powf(0.25)
}

/// Crest factor: max |a_w| / rms(a_w) (0 if the signal is zero).
pub fn crest_factor(weighted: &[f64]) -> f64 {
    let r = rms(weighted);
    if r > 0.0 {
        max_abs(weighted) / r
    } else {
        0.0
    }
}

/// Exponential running rms (ISO 2631-1 eq. 3): `a(t0) = sqrt(1/τ ∫ a²(t) e^((t − t0)/τ) dt)`,
/// discretized exactly for a piecewise-constant a²: `m ← α m + (1 − α) a²`, α = e^(−dt/τ).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunningRms {
    alpha: f64,
    mean_square: f64,
}

impl RunningRms {
    /// Integration time τ (s; the standard uses 1 s) and sample interval dt (s).
    pub fn new(tau: f64, dt: f64) -> Self {
        RunningRms {
            alpha: (-dt / tau).exp(),
            mean_square: 0.0,
        }
    }
    /// Takes one sample, returns the running rms.
    pub fn step(&mut self, a: f64) -> f64 {
        self.mean_square = self.alpha * self.mean_square + (1.0 - self.alpha) * a * a;
        self.mean_square.sqrt()
    }
}

/// Linear running rms over the last τ seconds (ISO 2631-1 eq. 2); shorter at the start.
pub fn running_rms_linear(values: &[f64], dt: f64, tau: f64) -> Vec<f64> {
    let w = ((tau / dt).round() as usize).max(1);
    let mut sum = 0.0;
    let mut out = Vec::with_capacity(values.len());
    for (i, v) in values.iter().enumerate() {
        sum += v * v;
        if i >= w {
            sum -= values[i - w] * values[i - w];
        }
        out.push((sum.max(0.0) / (i + 1).min(w) as f64).sqrt());
    }
    out
}

/// MTVV: the largest exponential running rms with τ = 1 s (ISO 2631-1 eq. 4).
pub fn mtvv(weighted: &[f64], dt: f64) -> f64 {
    let mut r = RunningRms::new(1.0, dt);
    weighted.iter().fold(0.0, |m, &a| m.max(r.step(a)))
}

/// Frequency-weighted rms a_w of a record (m/s² in, m/s² out), filtered from zero state.
pub fn weighted_rms(values: &[f64], dt: f64, w: Weighting) -> Result<f64, MetricsError> {
    Ok(rms(&WeightingFilter::new(w, dt)?.filter(values)))
}

/// Axis of an acceleration channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Axis {
    /// Longitudinal: Wd, Sperling lateral weighting.
    X,
    /// Lateral: Wd, Sperling lateral.
    Y,
    /// Vertical: Wk, Sperling vertical.
    Z,
}

impl Axis {
    /// ISO 2631-1 weighting for whole-body vibration along this axis.
    pub fn weighting(self) -> Weighting {
        match self {
            Axis::Z => Weighting::Wk,
            Axis::X | Axis::Y => Weighting::Wd,
        }
    }
    fn sperling(self) -> sperling::Direction {
        match self {
            Axis::Z => sperling::Direction::Vertical,
            Axis::X | Axis::Y => sperling::Direction::Lateral,
        }
    }
    /// Parses `x`, `y`, `z` (any case).
    pub fn parse(s: &str) -> Option<Axis> {
        match s.to_ascii_lowercase().as_str() {
            "x" => Some(Axis::X),
            "y" => Some(Axis::Y),
            "z" => Some(Axis::Z),
            _ => None,
        }
    }
}

/// Metrics of one acceleration channel, all in SI (m/s², VDV in m/s^1.75).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ChannelMetrics {
    pub axis: Axis,
    pub weighting: Weighting,
    /// Unweighted rms (mean included).
    pub rms: f64,
    pub max_abs: f64,
    /// Weighted rms a_w.
    pub a_w: f64,
    pub vdv: f64,
    pub crest_factor: f64,
    pub mtvv: f64,
    /// Sperling's Wz (1/3-octave form).
    pub wz: f64,
}

/// All metrics of one channel: `values` in model units, `unit_to_m` the model's length unit in m
/// (1 for SI, 0.0254 for inches), weighting from `axis`.
pub fn channel_metrics(
    values: &[f64],
    dt: f64,
    axis: Axis,
    unit_to_m: f64,
) -> Result<ChannelMetrics, MetricsError> {
    channel_metrics_with(values, dt, axis, axis.weighting(), unit_to_m)
}

/// As [`channel_metrics`], with the weighting chosen by the caller.
pub fn channel_metrics_with(
    values: &[f64],
    dt: f64,
    axis: Axis,
    w: Weighting,
    unit_to_m: f64,
) -> Result<ChannelMetrics, MetricsError> {
    let a: Vec<f64> = values.iter().map(|v| v * unit_to_m).collect();
    let aw = WeightingFilter::new(w, dt)?.filter(&a);
    Ok(ChannelMetrics {
        axis,
        weighting: w,
        rms: rms(&a),
        max_abs: max_abs(&a),
        a_w: rms(&aw),
        vdv: vdv(&aw, dt),
        crest_factor: crest_factor(&aw),
        mtvv: mtvv(&aw, dt),
        wz: sperling::wz(&a, dt, axis.sperling(), sperling::Method::ThirdOctave),
    })
}

/// The axis a channel name implies: the component before `.acc` (`body.z.acc` → z).
pub fn axis_of_channel(name: &str) -> Option<Axis> {
    let stem = name.strip_suffix(".acc")?;
    Axis::parse(stem.rsplit('.').next()?)
}

/// What is wrong with a results CSV or a metric's input. The CSV variants name the row
/// (1-based, the header is row 1) and the column.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum MetricsError {
    #[error("results CSV is empty")]
    Empty,
    #[error("results CSV: first column must be `time`, got `{got}`")]
    FirstColumn { got: String },
    #[error("results CSV: row {row} has {cells} cells, header has {header}")]
    Cells {
        row: usize,
        cells: usize,
        header: usize,
    },
    #[error("results CSV: row {row}, column `{column}`: not a number: `{cell}`")]
    NotANumber {
        row: usize,
        column: String,
        cell: String,
    },
    #[error("results CSV: row {row}, column `{column}`: not a finite number: {value}")]
    NotFinite {
        row: usize,
        column: String,
        value: f64,
    },
    #[error("results CSV: need at least 2 rows, got {rows}")]
    TooFewRows { rows: usize },
    #[error("results CSV: time is not uniformly sampled (mean step {dt})")]
    NotUniform { dt: f64 },
    #[error("results CSV has no channel `{name}`")]
    NoChannel { name: String },
    #[error("channel `{name}`: cannot tell its axis (x, y, z) from the name; give one")]
    NoAxis { name: String },
    #[error(
        "results CSV: no acceleration channels (names ending in `.acc` with component x, y or z)"
    )]
    NoAccelerationChannels,
    #[error("results CSV: column `{column}`: {what} is {value} (values out of range: max |a| = {max_abs:e})")]
    OutOfRange {
        column: String,
        what: &'static str,
        value: f64,
        max_abs: f64,
    },
    #[error("sample interval must be > 0 s, got {dt}")]
    SampleInterval { dt: f64 },
    #[error("{weighting}: sampling rate {fs} Hz is too low for its {section_hz:.3} Hz section (need > {:.1} Hz)", .section_hz / weighting::MAX_PREWARP_FRACTION)]
    RateTooLow {
        weighting: &'static str,
        fs: f64,
        section_hz: f64,
    },
}

/// A results CSV as columns: the header and one column of numbers per name.
struct Columns {
    header: Vec<String>,
    cols: Vec<Vec<f64>>,
}

impl Columns {
    /// Parse `csv_text`; blank lines are skipped.
    fn parse(csv_text: &str) -> Result<Columns, MetricsError> {
        let mut lines = csv_text.lines().filter(|l| !l.trim().is_empty());
        let header: Vec<String> = lines
            .next()
            .ok_or(MetricsError::Empty)?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        if header.first().map(String::as_str) != Some("time") {
            return Err(MetricsError::FirstColumn {
                got: header.first().cloned().unwrap_or_default(),
            });
        }
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
        for (row, line) in lines.enumerate() {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != header.len() {
                return Err(MetricsError::Cells {
                    row: row + 2,
                    cells: cells.len(),
                    header: header.len(),
                });
            }
            for (c, cell) in cells.iter().enumerate() {
                let v: f64 = cell.trim().parse().map_err(|_| MetricsError::NotANumber {
                    row: row + 2,
                    column: header[c].clone(),
                    cell: cell.trim().to_string(),
                })?;
                cols[c].push(v);
            }
        }
        Ok(Columns { header, cols })
    }

    /// NaN and inf parse as numbers; in the time column or a channel measured they would give
    /// NaN figures (or a refusal of the sampling with a wrong reason).
    fn finite(&self, c: usize) -> Result<(), MetricsError> {
        match self.cols[c].iter().position(|v| !v.is_finite()) {
            Some(r) => Err(MetricsError::NotFinite {
                row: r + 2,
                column: self.header[c].clone(),
                value: self.cols[c][r],
            }),
            None => Ok(()),
        }
    }

    /// The sample interval of the time column, refused unless uniform.
    fn interval(&self) -> Result<f64, MetricsError> {
        self.finite(0)?;
        let t = &self.cols[0];
        if t.len() < 2 {
            return Err(MetricsError::TooFewRows { rows: t.len() });
        }
        let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
        if dt.is_nan()
            || dt <= 0.0
            || t.windows(2).any(|w| {
                ((w[1] - w[0]) - dt).abs() > 1e-6 * dt.max(1e-12) + 1e-12 * t[0].abs().max(1.0)
            })
        {
            return Err(MetricsError::NotUniform { dt });
        }
        Ok(dt)
    }

    /// The columns to measure and their axes: `channels` by name, else every `*.acc` channel
    /// whose axis the name (or `axis`) gives.
    fn select(
        &self,
        channels: Option<&[String]>,
        axis: Option<Axis>,
    ) -> Result<Vec<(usize, Axis)>, MetricsError> {
        let selected: Vec<(usize, Axis)> = match channels {
            Some(names) => names
                .iter()
                .map(|n| {
                    let c = self
                        .header
                        .iter()
                        .position(|h| h == n)
                        .ok_or_else(|| MetricsError::NoChannel { name: n.clone() })?;
                    let ax = axis
                        .or_else(|| axis_of_channel(n))
                        .ok_or_else(|| MetricsError::NoAxis { name: n.clone() })?;
                    Ok((c, ax))
                })
                .collect::<Result<_, MetricsError>>()?,
            None => self
                .header
                .iter()
                .enumerate()
                .skip(1)
                .filter_map(|(c, n)| {
                    axis.or_else(|| axis_of_channel(n))
                        .filter(|_| n.ends_with(".acc"))
                        .map(|a| (c, a))
                })
                .collect(),
        };
        if selected.is_empty() {
            return Err(MetricsError::NoAccelerationChannels);
        }
        Ok(selected)
    }
}

/// Reads a results.csv (first column `time`, header = channel names) and returns a text table of
/// metrics per acceleration channel: those named in `channels`, or every `*.acc` channel whose
/// component is x, y or z. `axis` overrides the axis (and so the default weighting) of every
/// channel, `weighting` the weighting. `unit_to_m`: the model's length unit in m.
pub fn metrics_report(
    csv_text: &str,
    channels: Option<&[String]>,
    axis: Option<Axis>,
    weighting: Option<Weighting>,
    unit_to_m: f64,
) -> Result<String, MetricsError> {
    let table = Columns::parse(csv_text)?;
    let dt = table.interval()?;
    let selected = table.select(channels, axis)?;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# {} samples, dt = {dt} s; SI units (m/s², VDV m/s^1.75); ISO 2631-1 and Sperling Wz",
        table.cols[0].len()
    );
    let _ = writeln!(
        out,
        "{:<28} {:>4} {:>4} {:>13} {:>13} {:>13} {:>13} {:>8} {:>13} {:>8}",
        "channel", "axis", "W", "rms", "max|a|", "a_w", "VDV", "crest", "MTVV", "Wz"
    );
    for &(c, _) in &selected {
        table.finite(c)?;
    }
    for (c, ax) in selected {
        let (name, col) = (&table.header[c], &table.cols[c]);
        let w = weighting.unwrap_or_else(|| ax.weighting());
        let m = channel_metrics_with(col, dt, ax, w, unit_to_m)?;
        // Finite samples can still overflow (a^4 of 1e100 in the VDV): never print inf or NaN.
        let figures = [
            ("rms", m.rms),
            ("max|a|", m.max_abs),
            ("a_w", m.a_w),
            ("VDV", m.vdv),
            ("crest", m.crest_factor),
            ("MTVV", m.mtvv),
            ("Wz", m.wz),
        ];
        if let Some(&(what, value)) = figures.iter().find(|(_, v)| !v.is_finite()) {
            return Err(MetricsError::OutOfRange {
                column: name.clone(),
                what,
                value,
                max_abs: max_abs(col),
            });
        }
        let _ = writeln!(
            out,
            "{:<28} {:>4} {:>4} {:>13.6e} {:>13.6e} {:>13.6e} {:>13.6e} {:>8.5} {:>13.6e} {:>8.5}",
            name,
            format!("{ax:?}").to_lowercase(),
            m.weighting.name(),
            m.rms,
            m.max_abs,
            m.a_w,
            m.vdv,
            m.crest_factor,
            m.mtvv,
            m.wz
        );
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
