//! Issue 13 item 2: the adaptive methods waste no evaluations on their own control. Through the
//! public time loop: at a known event dormand_prince and dop853 keep their step proposal and pay
//! one evaluation (the right limit) and no fresh starting-step estimate; where the step is
//! limited by stability, dormand_prince's PI controller (dopri5.f's stabilized control) does not
//! oscillate between rejected and accepted steps.

use guideway::error::IntegratorError;
use guideway::integrators::driver::{Driver, Observer, StepControl};
use guideway::integrators::{Dynamics, Method, State, Stats};

/// `q'' + 2 zeta w q' + w^2 q = sin(t)` per DOF, the DOFs uncoupled, counting its evaluations.
struct Oscillators {
    w: Vec<f64>,
    zeta: f64,
    calls: u64,
}

impl Dynamics for Oscillators {
    fn len(&self) -> usize {
        self.w.len()
    }
    fn accel(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> Result<(), IntegratorError> {
        self.calls += 1;
        for (i, &w) in self.w.iter().enumerate() {
            a[i] = t.sin() - 2.0 * self.zeta * w * v[i] - w * w * q[i];
        }
        Ok(())
    }
    fn residual(
        &mut self,
        _: f64,
        _: &[f64],
        _: &[f64],
        _: &[f64],
        _: &mut [f64],
    ) -> Result<(), IntegratorError> {
        unreachable!("explicit methods only")
    }
}

/// (time, evaluations so far) after every accepted step.
#[derive(Default)]
struct Log(Vec<(f64, u64)>);

impl Observer<Oscillators> for Log {
    fn accepted(&mut self, sys: &mut Oscillators, s: &State) -> Result<(), IntegratorError> {
        self.0.push((s.t, sys.calls));
        Ok(())
    }
}

fn adaptive(dop853: bool, rtol: f64) -> Method {
    let (atol, h_init, h_min) = (rtol * 1e-2, None, None);
    if dop853 {
        Method::Dop853 {
            rtol,
            atol,
            h_init,
            h_min,
        }
    } else {
        Method::DormandPrince {
            rtol,
            atol,
            h_init,
            h_min,
        }
    }
}

fn run(sys: &mut Oscillators, m: &Method, t_end: f64, events: &[f64]) -> (Log, Stats) {
    let mut integ = m.build();
    let mut state = State {
        q: vec![0.0; sys.w.len()],
        v: vec![0.0; sys.w.len()],
        ..Default::default()
    };
    let (mut stats, mut log) = (Stats::default(), Log::default());
    let ctl = StepControl::landing(1.0, 1e9);
    Driver::default()
        .advance_observed(
            sys,
            integ.as_mut(),
            &mut state,
            t_end,
            events,
            ctl,
            &mut stats,
            &mut log,
        )
        .unwrap();
    (log, stats)
}

/// The step after an event that the right-hand side does not even notice: one evaluation for
/// the right limit plus the stages of one step (dormand_prince 6, dop853 12), and the step as
/// long as the ones before the event (the proposal kept). A fresh start would pay Hairer's
/// starting-step estimate (one evaluation more) and restart from its guess.
#[test]
fn an_event_costs_one_evaluation_and_keeps_the_step() {
    for (dop853, stages) in [(false, 6), (true, 12)] {
        let mut sys = Oscillators {
            w: vec![3.0, 7.0],
            zeta: 0.05,
            calls: 0,
        };
        let t_e = 2.03;
        let (log, stats) = run(&mut sys, &adaptive(dop853, 1e-6), 4.0, &[t_e]);
        assert_eq!(stats.restarts, 1);
        let k = log
            .0
            .iter()
            .position(|&(t, _)| t == t_e)
            .expect("lands on the event");
        let (t0, _) = log.0[k - 2];
        let (t1, _) = log.0[k - 1];
        let (_, c_e) = log.0[k];
        let (t2, c2) = log.0[k + 1];
        assert_eq!(
            c2 - c_e,
            1 + stages,
            "dop853 = {dop853}: evaluations for the first step after the event"
        );
        let (before, after) = (t1 - t0, t2 - t_e);
        assert!(
            after >= 0.5 * before,
            "dop853 = {dop853}: step {after:e} after the event, {before:e} before it"
        );
    }
}

/// A stiff mode (w = 2000 rad/s, lightly damped, hardly excited) beside a slow one: at a loose
/// tolerance dormand_prince's step sits on its stability limit, not on accuracy, where the plain
/// controller (dopri5.f with beta = 0) rejects more than a quarter of its steps (613 of 2,149
/// measured with beta = 0) and the PI controller under a tenth (187 of 2,190), which saves 14 %
/// of the evaluations (Hairer, Wanner, *Solving ODEs II*, IV.2, on the stabilized control).
#[test]
fn dormand_prince_does_not_oscillate_on_its_stability_limit() {
    let mut sys = Oscillators {
        w: vec![1.0, 2000.0],
        zeta: 0.01,
        calls: 0,
    };
    let (_, stats) = run(&mut sys, &adaptive(false, 1e-3), 2.0, &[]);
    // The step is about 1 / w: accuracy alone would allow far fewer than 2,000 steps.
    assert!(stats.steps > 2000, "{stats:?}");
    let ratio = stats.rejected as f64 / stats.steps as f64;
    assert!(
        ratio < 0.15,
        "{} rejected of {} steps",
        stats.rejected,
        stats.steps
    );
}
