//! The central difference method in its explicit (velocity-Verlet) form: Newmark with
//! gamma = 1/2, beta = 0, solved by inverting the mass matrix only (one [`Dynamics::accel`] per
//! step, no Newton iteration, no Jacobian):
//! `q_{n+1} = q_n + h v_n + h^2/2 a_n`,
//! `a_{n+1} = Mr^-1 f(t_{n+1}, q_{n+1}, v_n + h a_n)`,
//! `v_{n+1} = v_n + h/2 (a_n + a_{n+1})`.
//!
//! For forces independent of the velocity this is exactly Newmark's beta = 0 (and the classical
//! `q_{n+1} - 2 q_n + q_{n-1} = h^2 a_n`). Newmark's own equations evaluate the forces at
//! `v_{n+1}`, which needs a solve with `Mr + h/2 C` (that is `newmark` with `beta = 0`); here the
//! velocity in the forces is predicted, `v_n + h a_n`, which differs from `v_{n+1}` by O(h^2),
//! so the method stays second order with damping. Stable for undamped oscillations up to
//! `omega h = 2` (Hughes, *The Finite Element Method*, 2000, sec. 9.1.2). The history is the
//! acceleration `a_n` the last step computed (`History::Accel`); a start or restart takes the
//! physical one from `Dynamics::accel`.

use super::{Dynamics, History, Integrator, State, Stats};
use crate::error::IntegratorError;

/// Explicit central difference (see the module documentation).
#[derive(Debug, Clone, Default)]
pub struct CentralDifference {
    // scratch
    a0: Vec<f64>,
    a1: Vec<f64>,
    q1: Vec<f64>,
    vp: Vec<f64>,
}

impl Integrator for CentralDifference {
    fn name(&self) -> &'static str {
        "central_difference"
    }
    fn order(&self) -> u32 {
        2
    }
    fn is_explicit(&self) -> bool {
        true
    }
    fn stability_limit(&self) -> Option<f64> {
        Some(2.0)
    }
    fn step(
        &mut self,
        sys: &mut dyn Dynamics,
        state: &mut State,
        h: f64,
        stats: &mut Stats,
    ) -> Result<f64, IntegratorError> {
        let n = state.q.len();
        for v in [&mut self.a0, &mut self.a1, &mut self.q1, &mut self.vp] {
            v.resize(n, 0.0);
        }
        match &state.history {
            History::Accel { a } if a.len() == n => self.a0.copy_from_slice(a),
            _ => {
                sys.accel(state.t, &state.q, &state.v, &mut self.a0)?;
                stats.evaluations += 1;
            }
        }
        for i in 0..n {
            let (q, v, a) = (state.q[i], state.v[i], self.a0[i]);
            self.q1[i] = q + h * v + 0.5 * h * h * a;
            self.vp[i] = v + h * a;
        }
        sys.accel(state.t + h, &self.q1, &self.vp, &mut self.a1)?;
        stats.evaluations += 1;
        // Only now the state changes: on error it is as before the call.
        for i in 0..n {
            state.v[i] += 0.5 * h * (self.a0[i] + self.a1[i]);
        }
        state.q.copy_from_slice(&self.q1);
        match &mut state.history {
            History::Accel { a } if a.len() == n => a.copy_from_slice(&self.a1),
            other => *other = History::Accel { a: self.a1.clone() },
        }
        state.t += h;
        stats.steps += 1;
        Ok(h)
    }
}
