//! Issue 13 item 3: no allocation in the integrators' steps and the time loop once warmed up.
//! A counting global allocator (this test binary's own) counts the allocations of the thread
//! that runs the loop; the system side here is a small linear oscillator chain that allocates
//! nothing (the real system's evaluation is h-rhs's to show).

use guideway::error::IntegratorError;
use guideway::integrators::driver::{Driver, NoObserver, StepControl};
use guideway::integrators::{Dynamics, Method, State, Stats};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

struct Counting;

// SAFETY: forwards to the system allocator; the counter is a thread-local Cell with a const
// initializer (no allocation, no lazy initialization).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        COUNT.with(|c| c.set(c.get() + 1));
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        COUNT.with(|c| c.set(c.get() + 1));
        // SAFETY: the caller's contract, passed on.
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static A: Counting = Counting;

fn allocations() -> u64 {
    COUNT.with(|c| c.get())
}

/// A chain of three masses on springs and dampers, forced: `a = -K q - C v + f(t)`.
struct Chain;

impl Dynamics for Chain {
    fn len(&self) -> usize {
        3
    }
    fn accel(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> Result<(), IntegratorError> {
        let k = [
            [200.0, -100.0, 0.0],
            [-100.0, 200.0, -100.0],
            [0.0, -100.0, 100.0],
        ];
        for i in 0..3 {
            let mut s = (5.0 * t).sin() * if i == 0 { 1.0 } else { 0.0 };
            for j in 0..3 {
                s -= k[i][j] * q[j] + 0.02 * k[i][j] * v[j];
            }
            a[i] = s;
        }
        Ok(())
    }
    fn residual(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        r: &mut [f64],
    ) -> Result<(), IntegratorError> {
        let mut f = [0.0; 3];
        self.accel(t, q, v, &mut f)?;
        for i in 0..3 {
            r[i] = a[i] - f[i];
        }
        Ok(())
    }
}

fn methods() -> Vec<Method> {
    let mut v = vec![
        Method::Euler,
        Method::Rk4,
        Method::Trapezoid,
        Method::Newmark {
            gamma: 0.5,
            beta: 0.25,
        },
        Method::GeneralizedAlpha { rho_inf: 0.8 },
        Method::Hht { alpha: -0.05 },
        Method::CentralDifference,
        Method::DormandPrince {
            rtol: 1e-6,
            atol: 1e-9,
            h_init: None,
            h_min: None,
        },
        Method::Dop853 {
            rtol: 1e-6,
            atol: 1e-9,
            h_init: None,
            h_min: None,
        },
    ];
    for order in 1..=5 {
        v.push(Method::Abm { order });
        v.push(Method::Nordsieck { order });
    }
    v
}

#[test]
fn the_time_loop_does_not_allocate_once_warmed_up() {
    let mut failures = Vec::new();
    for m in methods() {
        let mut integ = m.build();
        let integ_adaptive = integ.is_adaptive();
        let mut state = State {
            t: 0.0,
            q: vec![0.01, 0.0, -0.01],
            v: vec![0.0; 3],
            ..Default::default()
        };
        let mut stats = Stats::default();
        let mut driver = Driver::default();
        let mut sys = Chain;
        // Output points every 1 ms that the 0.3 ms step does not divide: the loop passes them
        // and reads them from the dense output, as `Simulation::run` does.
        let ctl = StepControl {
            h: 3e-4,
            divergence_limit: 1e6,
            horizon: 10.0,
        };
        let mut t = 0.0;
        // The adaptive methods also restart at events (every 7 ms) on the way: the restart
        // re-evaluates the first stage in place.
        let events: Vec<f64> = if integ.is_adaptive() {
            (1..=100).map(|k| 7e-3 * k as f64).collect()
        } else {
            vec![]
        };
        let mut step = |t_end: f64, driver: &mut Driver, state: &mut State, stats: &mut Stats| {
            driver
                .advance_observed(
                    &mut sys,
                    integ.as_mut(),
                    state,
                    t_end,
                    &events,
                    ctl,
                    stats,
                    &mut NoObserver,
                )
                .unwrap();
        };
        for _ in 0..100 {
            t += 1e-3;
            step(t, &mut driver, &mut state, &mut stats);
        }
        let before = allocations();
        let steps = stats.steps;
        for _ in 0..500 {
            t += 1e-3;
            step(t, &mut driver, &mut state, &mut stats);
        }
        let n = allocations() - before;
        let min_steps = if integ_adaptive { 100 } else { 1000 };
        assert!(stats.steps - steps > min_steps, "{m:?}: the loop ran");
        if n != 0 {
            failures.push(format!(
                "{m:?}: {n} allocations in {} steps",
                stats.steps - steps
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
