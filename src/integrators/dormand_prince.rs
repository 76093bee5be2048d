//! Adaptive Dormand-Prince 5(4) on the first-order form `y = [q, v]`, `y' = [v, a]`: the
//! fifth-order solution is propagated (local extrapolation), the embedded fourth-order one
//! estimates the error. First same as last: the last stage is the derivative at the new point.
//!
//! Error norm and controller as in Hairer, Norsett, Wanner, *Solving ODEs I*, II.4, and Hairer's
//! code dopri5.f: `err = sqrt(1/N sum (e_i / sc_i)^2)`, `sc_i = atol + rtol max(|y0_i|, |y1_i|)`,
//! accepted for `err <= 1`; the step proposed by dopri5.f's stabilized (PI) controller,
//! `h_new = h / (err^(1/5 - 0.75 beta) / err_old^beta / SAFETY)`, beta = 0.07, the factor within
//! `[FAC_MIN, FAC_MAX]` (no growth right after a rejection; a rejected step shrinks by the I part
//! alone). Where the step is limited by stability rather than accuracy, the plain controller
//! (beta = 0) oscillates between too large and rejected steps; the PI term damps that (ibid.
//! IV.2). `err_old` lives in the history, so a restored run steps the same way. At a known event
//! the method keeps its proposal and re-evaluates only its first stage (the right limit).
//! The starting step is Hairer's algorithm (ibid., p. 169), capped by `h_max`: at an exact
//! equilibrium `f = 0` it gives 1e-6 s, and the step then grows by at most `FAC_MAX` per step, so
//! a start from rest does not stride over the first loads; the driver caps every step by the
//! time to the next event.

use super::tableau::Tableau;
use super::{
    adaptive_restart_at_event, default_err_old, scaled_rms, smallest_step, Dynamics, History,
    Integrator, State, Stats,
};
use crate::error::IntegratorError;

/// Safety factor of the step controller (dopri5.f `safe`).
const SAFETY: f64 = 0.9;
/// Largest growth of the step from one step to the next (dopri5.f `fac2`).
const FAC_MAX: f64 = 10.0;
/// Largest reduction (dopri5.f `fac1`).
const FAC_MIN: f64 = 0.2;
/// The PI controller's weight of the previous step's error (dopri5.f `beta`: its default is
/// 0.04, values up to 0.1 are allowed). On problem 2 at the bench's criterion 0.07 needs about
/// 8,800 evaluations for 3 s and 0.04 about 9,600 (rejections: 22 against 150), beta = 0, the
/// plain controller, 10,800 (325 rejections); `benches/problem2 --once ... --reference`.
const BETA: f64 = 0.07;
/// The weight of this step's error: `1/5 - 0.75 beta` (dopri5.f `expo1`).
const EXPO1: f64 = 0.2 - 0.75 * BETA;

/// Adaptive Dormand-Prince 5(4).
#[derive(Debug, Clone)]
pub struct DormandPrince {
    rtol: f64,
    atol: f64,
    h_init: Option<f64>,
    h_min: Option<f64>,
    tab: Tableau,
    /// Stage derivatives `[v; a]` of the first-order form, one row of length 2n per stage, in
    /// one flat vector (the stage sums are axpy loops over whole rows).
    k: Vec<f64>,
    /// The start of the step `[q; v]`, the stage point (the last one: the new point), and the
    /// running stage sum.
    y0: Vec<f64>,
    yt: Vec<f64>,
    acc: Vec<f64>,
}

/// `y += a x`, in order (the stage sums keep the order of the textbook loop, bit for bit).
#[inline]
fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (y, x) in y.iter_mut().zip(x) {
        *y += a * x;
    }
}

impl DormandPrince {
    /// Tolerances, optional first step and smallest step.
    pub fn new(rtol: f64, atol: f64, h_init: Option<f64>, h_min: Option<f64>) -> Self {
        DormandPrince {
            rtol,
            atol,
            h_init,
            h_min,
            tab: Tableau::dormand_prince(),
            k: vec![],
            y0: vec![],
            yt: vec![],
            acc: vec![],
        }
    }

    fn resize(&mut self, n: usize) {
        let s = self.tab.b.len();
        if self.y0.len() != 2 * n || self.k.len() != 2 * n * s {
            self.k = vec![0.0; 2 * n * s];
            self.y0 = vec![0.0; 2 * n];
            self.yt = vec![0.0; 2 * n];
            self.acc = vec![0.0; 2 * n];
        }
    }

    /// Row `i` of the stage derivatives.
    fn row(&self, i: usize) -> &[f64] {
        let m = self.y0.len();
        &self.k[i * m..(i + 1) * m]
    }

    /// The derivative `[v; a]` at the stage point `yt` (time `t`) into row `i`.
    fn eval(
        &mut self,
        sys: &mut dyn Dynamics,
        t: f64,
        i: usize,
        stats: &mut Stats,
    ) -> Result<(), IntegratorError> {
        let m = self.y0.len();
        let n = m / 2;
        let (q, v) = self.yt.split_at(n);
        let (kq, kv) = self.k[i * m..(i + 1) * m].split_at_mut(n);
        kq.copy_from_slice(v);
        sys.accel(t, q, v, kv)?;
        stats.evaluations += 1;
        Ok(())
    }

    /// The error norm of both adaptive methods ([`scaled_rms`]) at this method's tolerances.
    fn norm(&self, y: &[f64], x: &[f64]) -> f64 {
        scaled_rms(y, x, self.atol, self.rtol)
    }

    /// Hairer's starting step (*Solving ODEs I*, II.4, p. 169), with row 0 the derivative at
    /// the start; uses `yt`, `acc` and row 1 as scratch.
    fn initial_step(
        &mut self,
        sys: &mut dyn Dynamics,
        t: f64,
        h_max: f64,
        stats: &mut Stats,
    ) -> Result<f64, IntegratorError> {
        let m = self.y0.len();
        let d0 = self.norm(&self.y0, &self.y0);
        let d1 = self.norm(&self.y0, self.row(0));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        }
        .min(h_max);
        for j in 0..m {
            self.yt[j] = self.y0[j] + h0 * self.k[j];
        }
        self.eval(sys, t + h0, 1, stats)?;
        // Difference of the derivatives over h0: ((tv - v)/h0, (a1 - a0)/h0).
        for j in 0..m {
            self.acc[j] = (self.k[m + j] - self.k[j]) / h0;
        }
        let d2 = self.norm(&self.y0, &self.acc);
        let p = self.tab.order as f64;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(1.0 / (p + 1.0))
        };
        Ok((100.0 * h0).min(h1).min(h_max))
    }

    /// Load the start of the step into `y0` and its derivative into row 0 (first same as last
    /// when the history has it); return the proposed step and the controller's memory.
    fn start(
        &mut self,
        sys: &mut dyn Dynamics,
        state: &State,
        h_max: f64,
        stats: &mut Stats,
    ) -> Result<(f64, f64), IntegratorError> {
        let n = state.q.len();
        self.y0[..n].copy_from_slice(&state.q);
        self.y0[n..].copy_from_slice(&state.v);
        self.k[..n].copy_from_slice(&state.v);
        match &state.history {
            History::Adaptive {
                h,
                fsal: Some(a),
                err_old,
            } if a.len() == n => {
                self.k[n..2 * n].copy_from_slice(a);
                return Ok((*h, *err_old));
            }
            _ => {}
        }
        self.yt.copy_from_slice(&self.y0);
        self.eval(sys, state.t, 0, stats)?;
        Ok(match (&state.history, self.h_init) {
            (History::Adaptive { h, err_old, .. }, _) => (*h, *err_old),
            (_, Some(h)) => (h, default_err_old()),
            _ => (
                self.initial_step(sys, state.t, h_max, stats)?,
                default_err_old(),
            ),
        })
    }

    /// Stages 2..7 of a step of size `h` from `t` into rows 1..7; the last stage point, the
    /// fifth-order solution (first same as last), is left in `yt`.
    fn stages(
        &mut self,
        sys: &mut dyn Dynamics,
        t: f64,
        h: f64,
        stats: &mut Stats,
    ) -> Result<(), IntegratorError> {
        let m = self.y0.len();
        for i in 1..self.tab.b.len() {
            self.acc.fill(0.0);
            for (l, &a) in self.tab.a[i].iter().enumerate() {
                axpy(&mut self.acc, a, &self.k[l * m..(l + 1) * m]);
            }
            for ((yt, y0), s) in self.yt.iter_mut().zip(&self.y0).zip(&self.acc) {
                *yt = y0 + h * s;
            }
            self.eval(sys, t + self.tab.c[i] * h, i, stats)?;
        }
        Ok(())
    }

    /// RMS norm of the embedded error estimate of the step of size `h` just staged, scaled by
    /// the larger of the old and the new point.
    fn error_norm(&mut self, h: f64) -> f64 {
        let m = self.y0.len();
        self.acc.fill(0.0);
        for (i, &e) in self.tab.e.iter().enumerate() {
            axpy(&mut self.acc, e, &self.k[i * m..(i + 1) * m]);
        }
        let n = m / 2;
        let mut sum = 0.0;
        for j in 0..n {
            let sq = self.atol + self.rtol * self.y0[j].abs().max(self.yt[j].abs());
            let sv = self.atol + self.rtol * self.y0[n + j].abs().max(self.yt[n + j].abs());
            sum += (h * self.acc[j] / sq).powi(2) + (h * self.acc[n + j] / sv).powi(2);
        }
        (sum / m.max(1) as f64).sqrt()
    }

    /// Accept the staged step: the new point at `t_new`, the next proposal, the controller's
    /// memory and the derivative there (first same as last).
    fn commit(&self, state: &mut State, t_new: f64, h_next: f64, err: f64) {
        let n = state.q.len();
        state.q.copy_from_slice(&self.yt[..n]);
        state.v.copy_from_slice(&self.yt[n..]);
        state.t = t_new;
        let a_new = &self.row(self.tab.b.len() - 1)[n..];
        match &mut state.history {
            History::Adaptive {
                h: hh,
                fsal: Some(a),
                err_old,
            } if a.len() == n => {
                *hh = h_next;
                *err_old = err;
                a.copy_from_slice(a_new);
            }
            other => {
                *other = History::Adaptive {
                    h: h_next,
                    fsal: Some(a_new.to_vec()),
                    err_old: err,
                }
            }
        }
    }
}

impl Integrator for DormandPrince {
    fn name(&self) -> &'static str {
        "dormand_prince"
    }
    fn order(&self) -> u32 {
        self.tab.order
    }
    fn is_explicit(&self) -> bool {
        true
    }
    fn is_adaptive(&self) -> bool {
        true
    }
    fn stability_limit(&self) -> Option<f64> {
        Some(self.tab.stability_limit)
    }
    fn step(
        &mut self,
        sys: &mut dyn Dynamics,
        state: &mut State,
        h_max: f64,
        stats: &mut Stats,
    ) -> Result<f64, IntegratorError> {
        let n = state.q.len();
        self.resize(n);
        let t = state.t;
        let (h_prop, err_old) = self.start(sys, state, h_max, stats)?;
        let h_min = smallest_step(self.h_min, t);
        let mut h = h_prop.min(h_max);
        let mut rejected = false;
        loop {
            if h < h_min && h < h_max {
                return Err(IntegratorError::StepTooSmall { t, h_min });
            }
            self.stages(sys, t, h, stats)?;
            let err = self.error_norm(h);
            if !err.is_finite() {
                // A stage blew up: shrink hard and retry.
                stats.rejected += 1;
                rejected = true;
                h *= FAC_MIN;
                continue;
            }
            // dopri5.f: fac11 = err^expo1, fac = fac11 / facold^beta, h_new = h / fac with
            // fac / safe in [1 / FAC_MAX, 1 / FAC_MIN].
            let fac11 = err.powf(EXPO1);
            if err <= 1.0 {
                let fac = (fac11 / err_old.powf(BETA) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                let mut h_next = h / fac;
                if rejected {
                    h_next = h_next.min(h);
                }
                // A step cut by h_max (an event, the horizon), not by the error, keeps the
                // earlier proposal and the controller's memory: its error says nothing about
                // the step the controller chose.
                let cut = h >= h_max && h_prop > h;
                let err_next = if cut && !rejected {
                    h_next = h_next.max(h_prop);
                    err_old
                } else {
                    err.max(1e-4)
                };
                self.commit(state, t + h, h_next, err_next);
                stats.steps += 1;
                return Ok(h);
            }
            stats.rejected += 1;
            rejected = true;
            h /= (fac11 / SAFETY).min(1.0 / FAC_MIN);
        }
    }

    fn restart_at_event(
        &mut self,
        sys: &mut dyn Dynamics,
        state: &mut State,
        stats: &mut Stats,
    ) -> Result<(), IntegratorError> {
        adaptive_restart_at_event(sys, state, stats)
    }
}
