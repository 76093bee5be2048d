//! The time loop shared by the CLI and the FMU: advance exactly to a target time, stopping and
//! restarting the method at every known event on the way.

use super::{Dynamics, Integrator, State, Stats};
use crate::error::IntegratorError;

/// Settings of one `advance` call.
#[derive(Debug, Clone, Copy)]
pub struct StepControl {
    /// The configured step (fixed-step methods) or the largest step (adaptive methods).
    pub h: f64,
    /// |q| beyond this is divergence, reported with the DOF's name.
    pub divergence_limit: f64,
}

/// Relative slack under which the remaining interval is taken as one (shortened or slightly
/// stretched) step instead of a full step plus a sliver.
const LANDING_SLACK: f64 = 1e-6;

/// Advance `state` from `state.t` to exactly `t_end`.
///
/// `events` are the known event times (sorted ascending): the step lands on each one in
/// `(state.t, t_end]` and the method restarts there. The last internal step before an event or
/// `t_end` is shortened so that time is never left short. On error, `state` is the last
/// successfully completed step.
pub fn advance<D: Dynamics>(
    sys: &mut D,
    integ: &mut dyn Integrator,
    state: &mut State,
    t_end: f64,
    events: &[f64],
    ctl: StepControl,
    stats: &mut Stats,
) -> Result<(), IntegratorError> {
    advance_observed(
        sys,
        integ,
        state,
        t_end,
        events,
        ctl,
        stats,
        &mut NoObserver,
    )
}

/// What the time loop calls after every accepted internal step, with the new state: the one
/// hook for outputs that integrate along the method's own steps (the comfort meters, through
/// `output::recorder`). An error fails the step: the state goes back to the step's start, as
/// for any other failed step.
pub trait Observer<D: ?Sized> {
    fn accepted(&mut self, sys: &mut D, state: &State) -> Result<(), IntegratorError>;
}

/// Observes nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl<D: ?Sized> Observer<D> for NoObserver {
    fn accepted(&mut self, _: &mut D, _: &State) -> Result<(), IntegratorError> {
        Ok(())
    }
}

/// [`advance`], calling `observer` after every accepted internal step.
#[allow(clippy::too_many_arguments)]
pub fn advance_observed<D: Dynamics>(
    sys: &mut D,
    integ: &mut dyn Integrator,
    state: &mut State,
    t_end: f64,
    events: &[f64],
    ctl: StepControl,
    stats: &mut Stats,
    observer: &mut dyn Observer<D>,
) -> Result<(), IntegratorError> {
    if t_end < state.t {
        return Err(IntegratorError::Backwards {
            t: state.t,
            target: t_end,
        });
    }
    let mut prev = state.clone();
    // First event strictly after the current time.
    let mut ev = events.partition_point(|&e| e <= state.t);
    while state.t < t_end {
        let (t_stop, is_event) = match events.get(ev) {
            Some(&e) if e < t_end => (e, true),
            Some(&e) if e == t_end => (t_end, true),
            _ => (t_end, false),
        };
        while state.t < t_stop {
            let remaining = t_stop - state.t;
            let last = remaining <= ctl.h * (1.0 + LANDING_SLACK);
            let h_max = if last { remaining } else { ctl.h };
            prev.clone_from(state);
            let taken = integ.step(sys, state, h_max, stats)?;
            if state.t <= prev.t {
                // The step is below the resolution of t: time would never advance.
                state.clone_from(&prev);
                return Err(IntegratorError::StepTooSmall {
                    t: state.t,
                    h_min: h_max,
                });
            }
            if taken >= remaining * (1.0 - 1e-14) {
                state.t = t_stop; // land exactly, no drift
            }
            if let Err(e) =
                check_finite(sys, state, ctl, taken).and_then(|_| observer.accepted(sys, state))
            {
                state.clone_from(&prev);
                return Err(e);
            }
        }
        if is_event {
            integ.restart(state);
            stats.restarts += 1;
            ev += 1;
            while events.get(ev).is_some_and(|&e| e <= state.t) {
                ev += 1;
            }
        }
    }
    Ok(())
}

fn check_finite(
    sys: &dyn Dynamics,
    state: &State,
    ctl: StepControl,
    step: f64,
) -> Result<(), IntegratorError> {
    for (i, (&q, &v)) in state.q.iter().zip(&state.v).enumerate() {
        if !q.is_finite() || !v.is_finite() {
            let value = if q.is_finite() { v } else { q };
            return Err(IntegratorError::NonFinite {
                t: state.t,
                dof: sys.dof_name(i),
                value,
                step,
            });
        }
        if q.abs() > ctl.divergence_limit {
            return Err(IntegratorError::Diverged {
                t: state.t,
                dof: sys.dof_name(i),
                value: q,
                step,
            });
        }
    }
    Ok(())
}
