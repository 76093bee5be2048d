//! The run-length bounds through the FMU: a tunable `options.step` set to 1e-300 by
//! fmi2SetReal is answered with fmi2Error (on main it was accepted, and the next fmi2DoStep
//! never returned), and an ordinary value still goes through.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::fmi2::Fmi2Error;
use guideway::sim::Simulation;
use serde_json::json;
use std::path::PathBuf;

mod common;
use common::runtime;

/// Two masses on springs, with the time step exposed as a tunable parameter.
fn model() -> serde_json::Value {
    json!({
        "title": "step bound",
        "units": "SI",
        "nodes": [{"name": "a", "components": ["z"]}, {"name": "b", "components": ["z"]}],
        "elements": [
            {"type": "mass", "name": "ma", "node": "a", "mass": 1.0},
            {"type": "mass", "name": "mb", "node": "b", "mass": 1.0},
            {"type": "spring", "name": "sa", "b": {"node": "a"}, "direction": "z", "k": 100.0},
            {"type": "spring", "name": "sb", "a": {"node": "a"}, "b": {"node": "b"}, "direction": "z", "k": 100.0}
        ],
        "options": {"step": 1e-3, "end_time": 1.0, "gravity": true},
        "outputs": {"channels": ["b.z"]},
        "fmi": {
            "parameters": [{"name": "h", "path": "options.step", "tunable": true}],
            "outputs": ["b.z"]
        }
    })
}

#[test]
fn a_tunable_step_of_1e_300_is_answered_with_fmi2_error() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("limits_fmu");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("step_bound.json");
    std::fs::write(&file, model().to_string()).unwrap();
    let out = dir.join("step_bound.fmu");
    guideway::fmu::export_with_runtime(&file, &out, None, &runtime()).unwrap();

    let sim = Simulation::from_file(&file).unwrap();
    let vr = sim.variables().iter().position(|v| v.name == "h").unwrap() as u32;

    let import: Fmi2Import = fmi::import::from_path(&out).unwrap();
    let mut inst = import.instantiate_cs("bound", false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.do_step(0.0, 1e-2, true).unwrap();
    // An ordinary change of the tunable step goes through.
    inst.set_real(&[vr], &[5e-4]).unwrap();
    inst.do_step(1e-2, 1e-2, true).unwrap();
    // 1e-300: 1e300 steps to the end time, refused before any is taken.
    let t0 = std::time::Instant::now();
    let r = inst.set_real(&[vr], &[1e-300]);
    assert!(matches!(r, Err(Fmi2Error::Error)), "{r:?}");
    assert!(t0.elapsed().as_secs_f64() < 5.0);
}

/// The engine under the FMU: the same refusal with the figures, the old value kept, and
/// `advance_to` itself refuses a communication step of more than 1e9 steps.
#[test]
fn the_engine_refuses_the_step_and_a_huge_advance_with_the_figures() {
    let mut sim =
        Simulation::from_json_str(&model().to_string(), std::path::Path::new("."), "m.json")
            .unwrap();
    sim.initialize(0.0).unwrap();
    let e = sim.set_real(0, 1e-300).unwrap_err().to_string();
    assert!(
        e.contains("$.options.step") && e.contains("e299 steps of 1e-300 s"),
        "{e}"
    );
    assert_eq!(sim.get_real(0).unwrap(), 1e-3);
    sim.advance_to(1e-2).unwrap();
    let e = sim.advance_to(1e7).unwrap_err().to_string();
    assert!(
        e.contains("to 1e7 s") && e.contains("e9 steps of 0.001 s") && e.contains("limit is 1e9"),
        "{e}"
    );
    assert_eq!(sim.time(), 1e-2);
}
