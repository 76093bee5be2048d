//! The stability check of an explicit method's step against the highest frequency of the system
//! linearized at rest.

use super::System;
use crate::integrators::{Dynamics, Integrator};

/// Estimate of the highest circular frequency, sqrt(|lambda_max(da/dq)|), at rest at time `t`
/// (power iteration on da/dq, matrix-free).
pub fn highest_frequency(sys: &mut System, t: f64) -> Option<f64> {
    let n = sys.nfree();
    if n == 0 {
        return None;
    }
    let q0 = vec![0.0; n];
    let zero = vec![0.0; n];
    let mut a0 = vec![0.0; n];
    sys.accel(t, &q0, &zero, &mut a0).ok()?;
    let mut x: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * ((i * 37 % 11) as f64)).collect();
    let mut lambda = 0.0;
    let mut a1 = vec![0.0; n];
    for _ in 0..80 {
        let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm == 0.0 || !norm.is_finite() {
            return None;
        }
        let eps = 1e-6;
        let q: Vec<f64> = x.iter().map(|v| eps * v / norm).collect();
        sys.accel(t, &q, &zero, &mut a1).ok()?;
        x = a1.iter().zip(&a0).map(|(a, b)| (a - b) / eps).collect();
        lambda = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    }
    sys.invalidate();
    (lambda.is_finite() && lambda > 0.0).then(|| lambda.sqrt())
}

/// Warn (in `sys.warnings`) when `integ`'s step `h` is beyond its stability limit for the
/// highest frequency at rest at time `t`. `step` is `$.options.step`; `h` is smaller when the
/// output interval caps it.
pub fn check(sys: &mut System, integ: &dyn Integrator, t: f64, step: f64, h: f64) {
    let Some(limit) = integ.stability_limit() else {
        return;
    };
    if limit <= 0.0 {
        return;
    }
    let Some(w) = highest_frequency(sys, t) else {
        return;
    };
    if w * h > limit {
        let what = if h < step {
            format!(
                "$.options.step = {}, capped at the output interval $.outputs.interval = {}",
                crate::limits::fmt_num(step),
                crate::limits::fmt_num(h)
            )
        } else {
            format!("$.options.step = {}", crate::limits::fmt_num(h))
        };
        sys.warn(format!(
            "{what}: beyond the stability limit of {} for the highest mode ({:.1} Hz): omega h = {:.2} > {:.3}; use a step below {:.3e} s or an unconditionally stable method (newmark with 2 beta >= gamma >= 1/2, hht, generalized_alpha, trapezoid)",
            integ.name(),
            w / (2.0 * std::f64::consts::PI),
            w * h,
            limit,
            limit / w
        ));
    }
}
