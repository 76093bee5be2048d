//! The rail FMU (examples/rail/coach_active.json: wheelsets, curved track, torsional and
//! translational actuator inputs) through rust-fmi's `fmi` crate, as tests/fmi_import.rs does
//! for problem 2: stepped with time-varying inputs it is bit-identical to the engine run natively
//! with the same inputs and `advance_to` targets; a state taken mid-run (inputs included) and
//! restored, in the same and in a fresh instance from its serialized copy, continues bit for
//! bit. And the torsional actuator input against closed forms.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiStatus;
use guideway::interface::Causality;
use guideway::sim::Simulation;
use guideway::units::Quantity;
use std::path::{Path, PathBuf};

mod common;
use common::{root, runtime};

const EXAMPLE: &str = "examples/rail/coach_active.json";
/// h-coach's Manchester benchmark coach (3-D wheelsets, cant, irregularities) with its `fmi`
/// section: the same actuator inputs.
const COACH: &str = "examples/rail/coach.json";
const H: f64 = 2e-3;
/// 1.2 s: the leading wheelset enters the transition at 0.64 s (a track event on the way).
const STEPS: usize = 600;

fn fmu() -> &'static Path {
    static FMU: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    FMU.get_or_init(|| export(EXAMPLE))
}

fn export(example: &str) -> PathBuf {
    let name = Path::new(example).file_stem().unwrap().to_string_lossy();
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.fmu"));
    guideway::fmu::export_with_runtime(&root().join(example), &out, None, &runtime()).unwrap();
    out
}

fn vrs(sim: &Simulation, c: Causality) -> Vec<u32> {
    sim.variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == c)
        .map(|(i, _)| i as u32)
        .collect()
}

/// Input j at step k: torques of tens of kN m, forces of kN, different per input and step.
fn input(j: usize, k: usize) -> f64 {
    let t = k as f64 * H;
    (1.0 + j as f64) * 1.0e3 * (7.0 * t + j as f64).sin()
}

#[test]
fn the_coach_fmu_steps_with_inputs_bit_for_bit_like_the_engine() {
    steps_with_inputs_bit_for_bit(fmu(), EXAMPLE, STEPS);
}

/// 0.3 s of the benchmark coach (static initial state, irregularities, 3-D contact).
#[test]
fn the_benchmark_coach_fmu_steps_with_inputs_bit_for_bit_like_the_engine() {
    steps_with_inputs_bit_for_bit(&export(COACH), COACH, 150);
}

fn steps_with_inputs_bit_for_bit(fmu: &Path, example: &str, steps: usize) {
    let import: Fmi2Import = fmi::import::from_path(fmu).unwrap();
    let mut native = Simulation::from_file(&root().join(example)).unwrap();
    let (outs, ins) = (
        vrs(&native, Causality::Output),
        vrs(&native, Causality::Input),
    );
    assert_eq!(ins.len(), 8, "f_lat, t_yaw per bogie, t_steer per wheelset");
    let mut inst = import.instantiate_cs("coach", false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    native.initialize(0.0).unwrap();
    let mut a = vec![0.0; outs.len()];
    let mut moved = 0.0f64;
    for k in 0..steps {
        let u: Vec<f64> = (0..ins.len()).map(|j| input(j, k)).collect();
        inst.set_real(&ins, &u).unwrap();
        for (j, &vr) in ins.iter().enumerate() {
            native.set_real(vr as usize, u[j]).unwrap();
        }
        let t = k as f64 * H;
        inst.do_step(t, H, true).unwrap();
        native.advance_to(t + H).unwrap();
        inst.get_real(&outs, &mut a).unwrap();
        for (j, &vr) in outs.iter().enumerate() {
            let b = native.get_real(vr as usize).unwrap();
            assert_eq!(a[j].to_bits(), b.to_bits(), "t = {}, vr {vr}", t + H);
            moved = moved.max(b.abs());
        }
    }
    assert!(moved > 0.0);
    inst.terminate().unwrap();
}

#[test]
fn the_coach_fmu_state_round_trips_with_its_inputs() {
    let import: Fmi2Import = fmi::import::from_path(fmu()).unwrap();
    let sim = Simulation::from_file(&root().join(EXAMPLE)).unwrap();
    let (outs, ins) = (vrs(&sim, Causality::Output), vrs(&sim, Causality::Input));
    let mut a = import.instantiate_cs("a", false, false).unwrap();
    let mut b = import.instantiate_cs("b", false, false).unwrap();
    for i in [&mut a, &mut b] {
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
    }
    let half = STEPS / 2;
    let u: Vec<f64> = (0..ins.len()).map(|j| input(j, 3)).collect();
    a.set_real(&ins, &u).unwrap();
    for k in 0..half {
        a.do_step(k as f64 * H, H, true).unwrap();
    }
    // The inputs held from here on are part of the state.
    let s = a.get_fmu_state().unwrap();
    let blob = a.serialize_fmu_state(&s).unwrap();
    for k in half..STEPS {
        a.do_step(k as f64 * H, H, true).unwrap();
    }
    let mut ya = vec![0.0; outs.len()];
    a.get_real(&outs, &mut ya).unwrap();
    // Rollback, with the inputs changed in between: the state brings them back.
    a.set_real(&ins, &vec![0.0; ins.len()]).unwrap();
    a.set_fmu_state(&s).ok().unwrap();
    for k in half..STEPS {
        a.do_step(k as f64 * H, H, true).unwrap();
    }
    let mut yr = vec![0.0; outs.len()];
    a.get_real(&outs, &mut yr).unwrap();
    let bits = |y: &[f64]| y.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&ya), bits(&yr));
    // A fresh instance from the serialized copy.
    let sb = b.deserialize_fmu_state(&blob).unwrap();
    b.set_fmu_state(&sb).ok().unwrap();
    for k in half..STEPS {
        b.do_step(k as f64 * H, H, true).unwrap();
    }
    let mut yb = vec![0.0; outs.len()];
    b.get_real(&outs, &mut yb).unwrap();
    assert_eq!(bits(&ya), bits(&yb));
}

/// Two free rotors (inertias J1, J2, yaw only) with a torsional actuator between them: the
/// input T is a torque pair, J2 ψ2'' = T on b and J1 ψ1'' = -T on a, so from rest ψ2 = T t²/2J2,
/// ψ1 = -T t²/2J1; an actuator to ground on a torsional spring k settles at T/k. The input is a
/// moment (N m) in the FMU's variables.
#[test]
fn a_torsional_actuator_input_is_a_torque_pair() {
    let (j1, j2, torque) = (3.0, 5.0, 12.0);
    let model = serde_json::json!({
        "units": "SI",
        "nodes": [{"name": "r1", "components": ["rz"]}, {"name": "r2", "components": ["rz"]},
                  {"name": "r3", "components": ["rz"]}],
        "elements": [
            {"type": "mass", "node": "r1", "mass": 1.0, "inertia": [0.0, 0.0, j1]},
            {"type": "mass", "node": "r2", "mass": 1.0, "inertia": [0.0, 0.0, j2]},
            {"type": "mass", "node": "r3", "mass": 1.0, "inertia": [0.0, 0.0, 2.0]},
            {"type": "spring", "direction": "rz", "k": 400.0, "c": 40.0, "b": {"node": "r3"}}
        ],
        "options": {"integrator": {"method": "rk4"}, "step": 1e-3, "end_time": 2.0},
        "outputs": {"interval": 0.1, "channels": ["r1.rz", "r2.rz", "r3.rz"]},
        "fmi": {"inputs": [
            {"type": "actuator", "name": "t12", "a": {"node": "r1"}, "b": {"node": "r2"}, "direction": "rz"},
            {"type": "actuator", "name": "t3", "b": {"node": "r3"}, "direction": "rz"}
        ]}
    });
    let mut sim =
        Simulation::from_json_str(&model.to_string(), Path::new("."), "rotors.json").unwrap();
    let find = |sim: &Simulation, n: &str| sim.variables().iter().position(|v| v.name == n);
    let (i12, i3) = (find(&sim, "t12").unwrap(), find(&sim, "t3").unwrap());
    assert_eq!(sim.variables()[i12].quantity, Quantity::Moment);
    assert!(
        sim.variables()[i12].description.contains("torque"),
        "{}",
        sim.variables()[i12].description
    );
    sim.initialize(0.0).unwrap();
    sim.set_real(i12, torque).unwrap();
    sim.set_real(i3, torque).unwrap();
    sim.advance_to(2.0).unwrap();
    let get = |sim: &mut Simulation, n: &str| {
        let vr = find(sim, n).unwrap();
        sim.get_real(vr).unwrap()
    };
    let t: f64 = 2.0;
    let (p1, p2) = (get(&mut sim, "r1.rz"), get(&mut sim, "r2.rz"));
    assert!((p2 - torque * t * t / (2.0 * j2)).abs() < 1e-9, "{p2}");
    assert!((p1 + torque * t * t / (2.0 * j1)).abs() < 1e-9, "{p1}");
    // ζ = 40/(2 sqrt(400·2)) = 0.71: settled to 1e-6 after 2 s.
    let p3 = get(&mut sim, "r3.rz");
    assert!(
        (p3 - torque / 400.0).abs() < 1e-6 * torque / 400.0 + 1e-9,
        "{p3}"
    );
}

/// A speed table read from a CSV file travels inside the FMU (it was not packed: the FMU could
/// not be instantiated), and the FMU then runs like the engine.
#[test]
fn a_speed_table_file_is_packed_into_the_fmu() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("v.csv"), "0,10\n5,20\n").unwrap();
    let model = serde_json::json!({
        "units": "SI",
        "nodes": [{"name": "body", "components": ["z"]}, {"name": "road", "components": ["z"]}],
        "elements": [
            {"type": "mass", "node": "body", "mass": 100.0},
            {"type": "spring", "a": {"node": "road"}, "b": {"node": "body"}, "direction": "z", "k": 1.0e4}
        ],
        "roughness": [{"name": "wave", "type": "sine_x", "amplitude": 0.01, "wavenumber": 0.5}],
        "constraints": [{"type": "prescribed", "dof": "road.z", "function": "wave", "x0": 0.0}],
        "options": {"step": 1e-3, "end_time": 1.0, "speed_table": {"file": "v.csv"}},
        "outputs": {"interval": 0.01, "channels": ["road.z", "body.z"]}
    });
    let path = dir.path().join("m.json");
    std::fs::write(&path, model.to_string()).unwrap();
    let out = dir.path().join("m.fmu");
    guideway::fmu::export_with_runtime(&path, &out, None, &runtime()).unwrap();
    let import: Fmi2Import = fmi::import::from_path(&out).unwrap();
    let mut inst = import.instantiate_cs("m", false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut native = Simulation::from_file(&path).unwrap();
    native.initialize(0.0).unwrap();
    let outs = vrs(&native, Causality::Output);
    let mut a = vec![0.0; outs.len()];
    for k in 0..100 {
        inst.do_step(k as f64 * 0.01, 0.01, true).unwrap();
        native.advance_to(k as f64 * 0.01 + 0.01).unwrap();
    }
    inst.get_real(&outs, &mut a).unwrap();
    for (j, &vr) in outs.iter().enumerate() {
        assert_eq!(
            a[j].to_bits(),
            native.get_real(vr as usize).unwrap().to_bits()
        );
    }
    // The road moved as the table says: road.z = 0.01 sin(0.5 x), x = 10 t + t² (v = 10 + 2 t).
    let z = native.get_real(outs[0] as usize).unwrap();
    assert!((z - 0.01 * (0.5f64 * 11.0).sin()).abs() < 1e-12, "{z}");
}
