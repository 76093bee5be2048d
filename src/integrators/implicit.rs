//! The implicit structural family shared by Newmark, trapezoid and generalized-alpha.
//!
//! Unknown: the (algorithmic) acceleration `a_{n+1}`. With the Newmark updates
//! `q_{n+1} = q_n + h v_n + h^2 ((1/2 - beta) a_n + beta a_{n+1})`,
//! `v_{n+1} = v_n + h ((1 - gamma) a_n + gamma a_{n+1})`,
//! the equation solved is the residual at the alpha-weighted point (Chung and Hulbert 1993):
//! `R(a_{n+1}) = Mr a_w - f(t_w, q_w, v_w)` with `a_w = (1 - alpha_m) a_{n+1} + alpha_m a_n`,
//! `q_w = (1 - alpha_f) q_{n+1} + alpha_f q_n` (same for v) and `t_w = t_n + (1 - alpha_f) h`,
//! which is exactly [`Dynamics::residual`] called at the weighted arguments. Newmark is
//! `alpha_m = alpha_f = 0`. The mass matrix is taken at the weighted point too (Chung and Hulbert
//! write it for constant M, where it makes no difference).
//!
//! Modified Newton: `J = dR/da_{n+1}` by forward differences (it contains
//! `(1 - alpha_m) Mr + (1 - alpha_f) (gamma h Ct + beta h^2 Kt)` without anyone assembling C and
//! K), factored by LU and reused across iterations and steps. It is refreshed at a start (after
//! events), when the step changes by more than [`JAC_STEP_RTOL`], and when the contraction of the
//! iteration is poor (ratio of successive increments above [`THETA_REFRESH`]). The matrix is
//! part of the history (`History::Implicit`), so a restored run iterates with the same matrix
//! and continues bit-identically.

use super::{Dynamics, History, Integrator, IterationMatrix, State, Stats};
use crate::error::IntegratorError;
use nalgebra::{DMatrix, DVector, LU};

/// Newton converges when `|da|_inf <= NEWTON_RTOL |a|_inf + NEWTON_ATOL`: far below the
/// discretisation error of any useful step, above the rounding noise of the residual.
pub const NEWTON_RTOL: f64 = 1e-10;
/// Absolute floor of the Newton test, m/s^2 (or rad/s^2): for accelerations near zero (static
/// equilibrium), where the relative test would chase rounding noise.
pub const NEWTON_ATOL: f64 = 1e-10;
/// Iterations before [`IntegratorError::NewtonFailed`].
pub const NEWTON_MAX_ITER: usize = 20;
/// Refresh the iteration matrix when an increment is more than this fraction of the previous
/// one (modified Newton with a good matrix contracts by far more per iteration).
pub const THETA_REFRESH: f64 = 0.3;
/// Reuse the iteration matrix for a step within this relative change of the step it was formed
/// for (the `h` and `h^2` terms change by at most 2%; the contraction test catches the rest).
pub const JAC_STEP_RTOL: f64 = 1e-2;

/// Parameters of one member of the family.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    pub gamma: f64,
    pub beta: f64,
    pub alpha_m: f64,
    pub alpha_f: f64,
}

/// A Newmark-family integrator (see the module documentation).
#[derive(Debug)]
pub struct Structural {
    name: &'static str,
    order: u32,
    p: Params,
    stability: Option<f64>,
    // scratch
    a0: Vec<f64>,
    a1: Vec<f64>,
    q1: Vec<f64>,
    v1: Vec<f64>,
    qw: Vec<f64>,
    vw: Vec<f64>,
    aw: Vec<f64>,
    r: Vec<f64>,
    r2: Vec<f64>,
    rhs: DVector<f64>,
    /// The factorization in use and the matrix it was made from (compared with the history's
    /// matrix before reuse).
    lu: Option<(Vec<f64>, LU<f64, nalgebra::Dyn, nalgebra::Dyn>)>,
}

impl Clone for Structural {
    fn clone(&self) -> Self {
        Structural::new(self.name, self.order, self.p, self.stability)
    }
}

impl Structural {
    /// A member of the family with its name, formal order and imaginary-axis stability limit
    /// (`None`: unconditionally stable).
    pub fn new(name: &'static str, order: u32, p: Params, stability: Option<f64>) -> Self {
        Structural {
            name,
            order,
            p,
            stability,
            a0: vec![],
            a1: vec![],
            q1: vec![],
            v1: vec![],
            qw: vec![],
            vw: vec![],
            aw: vec![],
            r: vec![],
            r2: vec![],
            rhs: DVector::zeros(0),
            lu: None,
        }
    }

    /// The method's parameters.
    pub fn params(&self) -> Params {
        self.p
    }

    fn resize(&mut self, n: usize) {
        if self.a1.len() != n {
            for v in [
                &mut self.a0,
                &mut self.a1,
                &mut self.q1,
                &mut self.v1,
                &mut self.qw,
                &mut self.vw,
                &mut self.aw,
                &mut self.r,
                &mut self.r2,
            ] {
                v.resize(n, 0.0);
            }
            self.rhs = DVector::zeros(n);
            self.lu = None;
        }
    }

    /// `out = R(a1)` for the step `(t, q, v, a0) -> t + h` (module documentation).
    #[allow(clippy::too_many_arguments)]
    fn residual(
        &mut self,
        sys: &mut dyn Dynamics,
        t: f64,
        q: &[f64],
        v: &[f64],
        h: f64,
        second: bool,
        stats: &mut Stats,
    ) -> Result<(), IntegratorError> {
        let Params {
            gamma,
            beta,
            alpha_m,
            alpha_f,
        } = self.p;
        for i in 0..q.len() {
            let (a0, a1) = (self.a0[i], self.a1[i]);
            let q1 = q[i] + h * v[i] + h * h * ((0.5 - beta) * a0 + beta * a1);
            let v1 = v[i] + h * ((1.0 - gamma) * a0 + gamma * a1);
            self.q1[i] = q1;
            self.v1[i] = v1;
            self.qw[i] = (1.0 - alpha_f) * q1 + alpha_f * q[i];
            self.vw[i] = (1.0 - alpha_f) * v1 + alpha_f * v[i];
            self.aw[i] = (1.0 - alpha_m) * a1 + alpha_m * a0;
        }
        let out = if second { &mut self.r2 } else { &mut self.r };
        sys.residual(t + (1.0 - alpha_f) * h, &self.qw, &self.vw, &self.aw, out)?;
        stats.evaluations += 1;
        Ok(())
    }

    /// Forward-difference `J = dR/da1` at the current `a1` (with `self.r = R(a1)` already
    /// computed), factored.
    #[allow(clippy::too_many_arguments)]
    fn jacobian(
        &mut self,
        sys: &mut dyn Dynamics,
        t: f64,
        q: &[f64],
        v: &[f64],
        h: f64,
        stats: &mut Stats,
    ) -> Result<IterationMatrix, IntegratorError> {
        let n = q.len();
        // Refused at load for a model this large; checked here too so that no path reaches the
        // n x n allocation.
        crate::limits::check_dense(
            n,
            &format!("the {} iteration matrix", self.name),
            "use an explicit method (rk4, or dormand_prince for an adaptive step)",
        )
        .map_err(IntegratorError::TooLarge)?;
        let scale = self.a1.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1.0);
        let mut data = vec![0.0; n * n];
        for j in 0..n {
            let aj = self.a1[j];
            let delta = f64::EPSILON.sqrt() * aj.abs().max(scale);
            self.a1[j] = aj + delta;
            // The actual increment, as represented in floating point.
            let d = self.a1[j] - aj;
            let r = self.residual(sys, t, q, v, h, true, stats);
            self.a1[j] = aj;
            r?;
            for i in 0..n {
                data[j * n + i] = (self.r2[i] - self.r[i]) / d;
            }
        }
        stats.jacobians += 1;
        let jac = IterationMatrix { h, n, data };
        self.factor(&jac, t)?;
        Ok(jac)
    }

    fn factor(&mut self, jac: &IterationMatrix, t: f64) -> Result<(), IntegratorError> {
        let lu = DMatrix::from_column_slice(jac.n, jac.n, &jac.data).lu();
        if !lu.is_invertible() {
            self.lu = None;
            return Err(IntegratorError::Singular {
                what: format!("{} iteration matrix", self.name),
                t,
            });
        }
        self.lu = Some((jac.data.clone(), lu));
        Ok(())
    }

    /// `self.rhs = -J^{-1} r`.
    fn solve(&mut self) -> Result<(), IntegratorError> {
        let Some((_, lu)) = &self.lu else {
            return Err(IntegratorError::Singular {
                what: format!("{} iteration matrix", self.name),
                t: f64::NAN,
            });
        };
        for (x, r) in self.rhs.iter_mut().zip(&self.r) {
            *x = -r;
        }
        if !lu.solve_mut(&mut self.rhs) {
            return Err(IntegratorError::Singular {
                what: format!("{} iteration matrix", self.name),
                t: f64::NAN,
            });
        }
        Ok(())
    }
}

fn inf_norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

impl Integrator for Structural {
    fn name(&self) -> &'static str {
        self.name
    }
    fn order(&self) -> u32 {
        self.order
    }
    fn is_explicit(&self) -> bool {
        false
    }
    fn stability_limit(&self) -> Option<f64> {
        self.stability
    }
    fn step(
        &mut self,
        sys: &mut dyn Dynamics,
        state: &mut State,
        h: f64,
        stats: &mut Stats,
    ) -> Result<f64, IntegratorError> {
        let n = state.q.len();
        self.resize(n);
        let t = state.t;
        // The acceleration at t_n: from the history, or (start, after events) the physical one.
        // `reuse`: the history's iteration matrix fits this step (it is used in place, not
        // copied); a new one goes to `new_jac` and replaces it at the end.
        let mut reuse = false;
        match &state.history {
            History::Implicit { a, jacobian } if a.len() == n => {
                self.a0.copy_from_slice(a);
                if let Some(j) = jacobian.as_ref().filter(|j| {
                    j.n == n && j.data.len() == n * n && (j.h - h).abs() <= JAC_STEP_RTOL * h
                }) {
                    // Make sure the factorization is of this very matrix.
                    if self.lu.as_ref().is_none_or(|(data, _)| *data != j.data) {
                        self.factor(j, t)?;
                    }
                    reuse = true;
                }
            }
            History::Accel { a } if a.len() == n => self.a0.copy_from_slice(a),
            _ => {
                sys.accel(t, &state.q, &state.v, &mut self.a0)?;
                stats.evaluations += 1;
            }
        }
        let mut new_jac: Option<IterationMatrix> = None;
        // Predictor: a_{n+1} = a_n.
        self.a1.copy_from_slice(&self.a0);
        let (q, v) = (&state.q, &state.v);
        let mut fresh = false;
        let mut prev = f64::INFINITY;
        let mut converged = false;
        let mut iters = 0;
        while iters < NEWTON_MAX_ITER {
            iters += 1;
            self.residual(sys, t, q, v, h, false, stats)?;
            if !reuse && new_jac.is_none() {
                new_jac = Some(self.jacobian(sys, t, q, v, h, stats)?);
                fresh = true;
            }
            self.solve()?;
            for (a, d) in self.a1.iter_mut().zip(self.rhs.iter()) {
                *a += d;
            }
            let norm = self.rhs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let tol = NEWTON_RTOL * inf_norm(&self.a1) + NEWTON_ATOL;
            let theta = norm / prev;
            // Converged: small increment, or (from the second iteration) the contraction
            // predicts that the remaining error is small (Hairer and Wanner II, IV.8).
            if norm <= tol
                || (prev.is_finite() && theta < 1.0 && theta / (1.0 - theta) * norm <= tol)
            {
                converged = true;
                break;
            }
            if theta > THETA_REFRESH && !fresh {
                // Poor contraction with an old matrix: form a new one at the current iterate.
                reuse = false;
                new_jac = None;
                prev = f64::INFINITY;
                continue;
            }
            prev = norm;
        }
        if !converged {
            return Err(IntegratorError::NewtonFailed {
                t: t + h,
                iterations: iters,
                residual: inf_norm(&self.r),
            });
        }
        // Final q, v from the converged a_{n+1}.
        let Params { gamma, beta, .. } = self.p;
        for i in 0..n {
            let (a0, a1) = (self.a0[i], self.a1[i]);
            state.q[i] += h * state.v[i] + h * h * ((0.5 - beta) * a0 + beta * a1);
            state.v[i] += h * ((1.0 - gamma) * a0 + gamma * a1);
        }
        match &mut state.history {
            History::Implicit { a, jacobian } if a.len() == n => {
                a.copy_from_slice(&self.a1);
                if new_jac.is_some() {
                    *jacobian = new_jac;
                }
            }
            other => {
                *other = History::Implicit {
                    a: self.a1.clone(),
                    jacobian: new_jac,
                }
            }
        }
        state.t = t + h;
        stats.steps += 1;
        Ok(h)
    }
}
