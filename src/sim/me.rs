//! FMI 2.0 Model Exchange access to a simulation: the host integrates, guideway evaluates.
//!
//! The continuous states are the reduced `(Yc, Yc')` of the independent DOFs, interleaved per
//! DOF (`q0, v0, q1, v1, ...`); their derivatives are `(Yc', Yc'')` from
//! [`Dynamics::accel`]. Nothing else is integrated: the elements hold no internal states, and
//! the comfort meters, which integrate along the steps of guideway's own time loop, are not
//! advanced under Model Exchange (their outputs keep their initial values). Time events are the
//! system's known event times (support crossings, table breakpoints); state events are the
//! one-sided elements' switching functions ([`crate::system::System::event_indicators`]).

use super::{SimError, Simulation};
use crate::error::Result;
use crate::integrators::Dynamics;
use crate::units::{rate_of, Quantity};

impl Simulation {
    /// The independent DOFs as Model Exchange states: name and quantity of `Yc`.
    pub fn me_dofs(&self) -> Vec<(String, Quantity)> {
        let dofs = self.sys.dofs();
        self.sys
            .structure()
            .free()
            .iter()
            .map(|&i| {
                let comp = dofs.component(i);
                let q = if crate::dofs::is_rotation(comp) {
                    Quantity::Angle
                } else if crate::dofs::is_translation(comp) {
                    Quantity::Length
                } else {
                    Quantity::Generalized
                };
                (dofs.name(i).to_string(), q)
            })
            .collect()
    }

    /// Number of event indicators (fixed for the model).
    pub fn me_n_event_indicators(&self) -> usize {
        self.sys.n_event_indicators()
    }

    /// Hand the time to the host: the integration state is put at the communication time
    /// with no method history, so that every later value comes from the host's states.
    pub fn me_enter(&mut self) {
        self.rewind();
        self.state.history = Default::default();
        self.state.dense = None;
        self.cache = None;
    }

    /// fmi2SetTime.
    pub fn me_set_time(&mut self, t: f64) {
        self.time = t;
        self.state.t = t;
        self.state.dense = None;
        self.cache = None;
    }

    /// fmi2SetContinuousStates (`x.len() == 2 * nfree`, checked by the caller).
    pub fn me_set_states(&mut self, x: &[f64]) {
        self.ensure_state();
        for (j, p) in x.chunks_exact(2).enumerate() {
            self.state.q[j] = p[0];
            self.state.v[j] = p[1];
        }
        self.state.dense = None;
        self.cache = None;
    }

    /// The states exist once initialized (fmi2GetDerivatives in the Error state after a failed
    /// initialization, for one, finds none).
    fn me_ready(&self) -> Result<()> {
        if self.initialized && self.state.q.len() == self.sys.nfree() {
            Ok(())
        } else {
            Err(SimError::NotInitialized.into())
        }
    }

    /// fmi2GetContinuousStates.
    pub fn me_states(&self, x: &mut [f64]) -> Result<()> {
        self.me_ready()?;
        let (q, v) = self.state_now();
        for (j, p) in x.chunks_exact_mut(2).enumerate() {
            p[0] = q[j];
            p[1] = v[j];
        }
        Ok(())
    }

    /// The reduced accelerations at the current time and state.
    fn me_accel(&mut self) -> Result<Vec<f64>> {
        self.ensure_state();
        let (q, v) = self.state_now();
        let mut a = vec![0.0; q.len()];
        self.sys.accel(self.time, &q, &v, &mut a)?;
        Ok(a)
    }

    /// fmi2GetDerivatives: `(Yc', Yc'')`, interleaved as the states.
    pub fn me_derivatives(&mut self, dx: &mut [f64]) -> Result<()> {
        self.me_ready()?;
        let a = self.me_accel()?;
        let (_, v) = self.state_now();
        for (j, p) in dx.chunks_exact_mut(2).enumerate() {
            p[0] = v[j];
            p[1] = a[j];
        }
        Ok(())
    }

    /// Value of state variable `k`: DOF `k / 3`, its position, velocity or acceleration.
    /// Before initialization the states are zero, as the outputs computed from them.
    pub fn me_state_value(&mut self, k: usize) -> Result<f64> {
        self.ensure_state();
        let j = k / 3;
        let (q, v) = self.state_now();
        Ok(match k % 3 {
            0 => q[j],
            1 => v[j],
            _ => self.me_accel()?[j],
        })
    }

    /// fmi2GetEventIndicators.
    pub fn me_event_indicators(&mut self, z: &mut [f64]) -> Result<()> {
        self.me_ready()?;
        let (q, v) = self.state_now();
        let mut out = Vec::with_capacity(z.len());
        self.sys.event_indicators(self.time, &q, &v, &mut out)?;
        for (zi, o) in z.iter_mut().zip(out) {
            *zi = o;
        }
        Ok(())
    }

    /// The first known event time after `t` (more than the rounding of `t` later).
    pub fn me_next_event(&self, t: f64) -> Option<f64> {
        let tol = 1e-12 * t.abs().max(1.0);
        self.events().iter().copied().find(|&e| e > t + tol)
    }

    /// Which one-sided limit evaluations take ([`Dynamics::approach`]): `Some(t_e)` while the
    /// host's step ends on the event `t_e`, `None` (the right limits) from the event on.
    pub fn me_approach(&mut self, event: Option<f64>) {
        self.sys.approach(event);
        self.cache = None;
    }

    /// The quantities of a state variable triple (position, rate, acceleration).
    pub fn me_quantities(q: Quantity) -> [Quantity; 3] {
        [q, rate_of(q), rate_of(rate_of(q))]
    }
}
