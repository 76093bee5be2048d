//! The Model Exchange interface loaded by rust-fmi's `fmi` crate and integrated by this test's
//! own classical Runge-Kutta, stopping on the FMU's time events (fmi2NewDiscreteStates'
//! nextEventTime: the support crossings of problem 2), against the engine run natively.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{Common, ModelExchange};
use fmi::traits::FmiImport;
use fmi::EventFlags;
use guideway::sim::Simulation;
use std::path::PathBuf;

mod common;
use common::{root, runtime};

const EXAMPLE: &str = "examples/problem2_elevated_guideway.json";
/// 0.2 s: the front tires cross onto the first span by then (a time event).
const T_END: f64 = 0.2;
const H: f64 = 1e-4;

#[test]
fn rust_fmi_integrates_the_me_interface_through_its_time_events() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("p2_me.fmu");
    guideway::fmu::export_with_runtime(&root().join(EXAMPLE), &out, None, &runtime()).unwrap();
    let import: Fmi2Import = fmi::import::from_path(&out).unwrap();
    let md = import.model_description();
    let me = md.model_exchange.as_ref().expect("<ModelExchange>");
    assert_eq!(
        me.model_identifier,
        md.co_simulation.as_ref().unwrap().model_identifier
    );
    let mut native = Simulation::from_file(&root().join(EXAMPLE)).unwrap();
    let nx = 2 * native.me_dofs().len();

    let mut inst = import.instantiate_me("p2", false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut flags = EventFlags::default();
    inst.new_discrete_states(&mut flags).unwrap();
    let mut next_event = flags.next_event_time;
    inst.enter_continuous_time_mode().unwrap();

    let mut x = vec![0.0; nx];
    inst.get_continuous_states(&mut x).unwrap();
    let (mut t, mut events) = (0.0_f64, 0);
    let f = |inst: &mut fmi::fmi2::instance::InstanceME, t: f64, x: &[f64]| {
        let mut dx = vec![0.0; x.len()];
        inst.set_time(t).unwrap();
        inst.set_continuous_states(x).unwrap();
        inst.get_derivatives(&mut dx).unwrap();
        dx
    };
    while t < T_END - 1e-12 {
        let mut target = (t + H).min(T_END);
        let hits = next_event.is_some_and(|te| te <= target + 1e-12);
        if hits {
            target = next_event.unwrap();
        }
        let h = target - t;
        let k1 = f(&mut inst, t, &x);
        let y: Vec<f64> = x.iter().zip(&k1).map(|(a, b)| a + 0.5 * h * b).collect();
        let k2 = f(&mut inst, t + 0.5 * h, &y);
        let y: Vec<f64> = x.iter().zip(&k2).map(|(a, b)| a + 0.5 * h * b).collect();
        let k3 = f(&mut inst, t + 0.5 * h, &y);
        let y: Vec<f64> = x.iter().zip(&k3).map(|(a, b)| a + h * b).collect();
        // The step ends on the event: its last stage takes the left limit there.
        let k4 = f(&mut inst, target, &y);
        for i in 0..nx {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t = target;
        inst.set_time(t).unwrap();
        inst.set_continuous_states(&x).unwrap();
        let (mut enter, mut stop) = (false, false);
        inst.completed_integrator_step(true, &mut enter, &mut stop)
            .unwrap();
        assert!(!enter && !stop);
        if hits {
            inst.enter_event_mode().unwrap();
            inst.new_discrete_states(&mut flags).unwrap();
            assert!(!flags.values_of_continuous_states_changed);
            let te = next_event.unwrap();
            next_event = flags.next_event_time;
            assert!(
                next_event.is_none_or(|n| n > te),
                "{next_event:?} after {te}"
            );
            inst.enter_continuous_time_mode().unwrap();
            events += 1;
        }
    }
    assert!(
        events >= 1,
        "problem 2 crosses a support within {T_END} s ({events})"
    );

    native.initialize(0.0).unwrap();
    native.advance_to(T_END).unwrap();
    let (q, v) = native.state_now();
    let scale_q = q.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
    let scale_v = v.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
    for j in 0..q.len() {
        // Two 4th-order methods at steps of 1e-4 (RK4 here) and the model's own: both within
        // 1e-6 of the largest state of each kind.
        assert!(
            (x[2 * j] - q[j]).abs() <= 1e-6 * scale_q,
            "{}: {} vs {}",
            native.me_dofs()[j].0,
            x[2 * j],
            q[j]
        );
        assert!((x[2 * j + 1] - v[j]).abs() <= 1e-6 * scale_v, "{j}");
    }
}
