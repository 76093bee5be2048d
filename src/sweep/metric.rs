//! Scalar metrics of a case's output channels: `max_abs(deck.midspan_acc)`, `rms(body.z.acc)`.
//!
//! One function per row of [`FUNCTIONS`] (ISO 2631 `aw` and Sperling's `wz` among them, from
//! `crate::metrics`): adding one is one line there.

use super::{MetricError, SweepError};
use crate::error::{Error, Result};

/// What a metric function sees besides the samples: the channel and the model's length unit.
#[derive(Debug, Clone, Copy)]
pub struct MetricCtx<'a> {
    pub channel: &'a str,
    /// Metres per model length unit (1 for SI, 0.0254 for lbf-in-s).
    pub unit_to_m: f64,
}

/// A metric function: (context, time, samples) -> value, or why it cannot be computed.
pub type MetricFn = fn(&MetricCtx, &[f64], &[f64]) -> std::result::Result<f64, MetricError>;

/// Every metric function: name, implementation, description.
pub const FUNCTIONS: &[(&str, MetricFn, &str)] = &[
    ("max_abs", max_abs, "largest absolute value"),
    ("max", max, "largest value"),
    ("min", min, "smallest value"),
    ("rms", rms, "root mean square over the samples"),
    ("mean", mean, "mean over the samples"),
    ("final", last, "value at the end time"),
    (
        "aw",
        aw,
        "ISO 2631-1 frequency-weighted rms acceleration in m/s2 (Wk for z channels, Wd for x, y)",
    ),
    (
        "wz",
        wz,
        "Sperling's ride index Wz (vertical for z channels, lateral for x, y)",
    ),
];

/// A parsed metric: `func(channel)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Metric {
    /// As written (`max_abs(deck.midspan_acc)`): the column name in cases.csv.
    pub text: String,
    pub func: String,
    pub channel: String,
}

impl Metric {
    /// Parse `func(channel)`; unknown functions are refused with the list of known ones.
    pub fn parse(text: &str) -> Result<Metric> {
        let t = text.trim();
        let usage = |m: &str| {
            Error::from(SweepError::Option {
                option: "--metric",
                text: text.to_string(),
                message: m.to_string(),
            })
        };
        let (func, rest) = t
            .split_once('(')
            .ok_or_else(|| usage("expected <function>(<channel>)"))?;
        let channel = rest
            .strip_suffix(')')
            .ok_or_else(|| usage("missing ')'"))?
            .trim();
        let func = func.trim();
        if channel.is_empty() {
            return Err(usage("empty channel name"));
        }
        if !FUNCTIONS.iter().any(|(n, _, _)| *n == func) {
            let known: Vec<&str> = FUNCTIONS.iter().map(|(n, _, _)| *n).collect();
            return Err(usage(&format!(
                "unknown function \"{func}\"; known: {}",
                known.join(", ")
            )));
        }
        Ok(Metric {
            text: format!("{func}({channel})"),
            func: func.to_string(),
            channel: channel.to_string(),
        })
    }

    /// Evaluate on a channel's samples.
    pub fn eval(&self, time: &[f64], y: &[f64]) -> std::result::Result<f64, MetricError> {
        self.eval_in(time, y, 1.0)
    }

    /// Evaluate with the model's length unit (metres per unit) for the ride-comfort metrics.
    pub fn eval_in(
        &self,
        time: &[f64],
        y: &[f64],
        unit_to_m: f64,
    ) -> std::result::Result<f64, MetricError> {
        let ctx = MetricCtx {
            channel: &self.channel,
            unit_to_m,
        };
        let f = FUNCTIONS
            .iter()
            .find(|(n, _, _)| *n == self.func)
            .map(|e| e.1)
            .ok_or_else(|| MetricError::UnknownFunction(self.func.clone()))?;
        f(&ctx, time, y).map_err(|e| MetricError::In {
            metric: self.text.clone(),
            source: Box::new(e),
        })
    }
}

fn nonempty(y: &[f64]) -> std::result::Result<(), MetricError> {
    if y.is_empty() {
        Err(MetricError::NoSamples)
    } else {
        Ok(())
    }
}
fn max_abs(_c: &MetricCtx, _t: &[f64], y: &[f64]) -> std::result::Result<f64, MetricError> {
    nonempty(y)?;
    Ok(y.iter().fold(0.0f64, |m, v| m.max(v.abs())))
}
fn max(_c: &MetricCtx, _t: &[f64], y: &[f64]) -> std::result::Result<f64, MetricError> {
    nonempty(y)?;
    Ok(y.iter().copied().fold(f64::NEG_INFINITY, f64::max))
}
fn min(_c: &MetricCtx, _t: &[f64], y: &[f64]) -> std::result::Result<f64, MetricError> {
    nonempty(y)?;
    Ok(y.iter().copied().fold(f64::INFINITY, f64::min))
}
fn rms(_c: &MetricCtx, _t: &[f64], y: &[f64]) -> std::result::Result<f64, MetricError> {
    nonempty(y)?;
    Ok((y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt())
}
fn mean(_c: &MetricCtx, _t: &[f64], y: &[f64]) -> std::result::Result<f64, MetricError> {
    nonempty(y)?;
    Ok(y.iter().sum::<f64>() / y.len() as f64)
}
fn last(_c: &MetricCtx, _t: &[f64], y: &[f64]) -> std::result::Result<f64, MetricError> {
    y.last().copied().ok_or(MetricError::NoSamples)
}
/// The axis of an acceleration channel from its component (`body.z.acc` -> z).
fn axis(c: &MetricCtx) -> std::result::Result<crate::metrics::Axis, MetricError> {
    let base = c.channel.strip_suffix(".acc").unwrap_or(c.channel);
    match base.rsplit('.').next() {
        Some("x") => Ok(crate::metrics::Axis::X),
        Some("y") => Ok(crate::metrics::Axis::Y),
        Some("z") | Some("midspan_acc") => Ok(crate::metrics::Axis::Z),
        _ => Err(MetricError::UnknownAxis(c.channel.to_string())),
    }
}
fn step(t: &[f64]) -> std::result::Result<f64, MetricError> {
    if t.len() < 2 {
        return Err(MetricError::TooFewSamples);
    }
    Ok((t[t.len() - 1] - t[0]) / (t.len() - 1) as f64)
}
fn aw(c: &MetricCtx, t: &[f64], y: &[f64]) -> std::result::Result<f64, MetricError> {
    crate::metrics::channel_metrics(y, step(t)?, axis(c)?, c.unit_to_m)
        .map(|m| m.a_w)
        .map_err(|e| MetricError::Comfort(e.to_string()))
}
fn wz(c: &MetricCtx, t: &[f64], y: &[f64]) -> std::result::Result<f64, MetricError> {
    crate::metrics::channel_metrics(y, step(t)?, axis(c)?, c.unit_to_m)
        .map(|m| m.wz)
        .map_err(|e| MetricError::Comfort(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn parse_and_eval() {
        let m = Metric::parse(" max_abs( deck.midspan_acc ) ").unwrap();
        assert_eq!(m.text, "max_abs(deck.midspan_acc)");
        let t = [0.0, 1.0, 2.0];
        assert_eq!(m.eval(&t, &[1.0, -3.0, 2.0]).unwrap(), 3.0);
        assert_eq!(
            Metric::parse("rms(x)")
                .unwrap()
                .eval(&t, &[3.0, 4.0, 0.0])
                .unwrap(),
            (25.0f64 / 3.0).sqrt()
        );
        assert_eq!(
            Metric::parse("final(x)")
                .unwrap()
                .eval(&t, &[3.0, 4.0, 0.5])
                .unwrap(),
            0.5
        );
        assert!(Metric::parse("peak(x)").is_err());
        assert!(Metric::parse("max(x").is_err());
    }
}
