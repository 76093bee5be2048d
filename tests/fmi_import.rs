//! An exported FMU loaded the way users load it from Rust: rust-fmi's `fmi` crate unzips it,
//! parses modelDescription.xml with its strict parser (fmi-schema), loads the shared library and
//! drives a Co-Simulation instance. The results are compared with the engine run natively
//! through the same `advance_to` targets: they must agree bit for bit, because the FMU is the
//! same engine behind a C ABI (any difference would be state lost or changed at the boundary).

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiStatus};
use guideway::interface::Causality;
use guideway::sim::Simulation;
use std::path::{Path, PathBuf};

mod common;
use common::{root, runtime};

const EXAMPLE: &str = "examples/problem2_elevated_guideway.json";

/// One export shared by the tests: deflating the debug-build library is the slow part.
fn fmu() -> &'static Path {
    static FMU: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    FMU.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
        let out = dir.join("p2.fmu");
        let r = guideway::fmu::export_with_runtime(&root().join(EXAMPLE), &out, None, &runtime())
            .unwrap();
        eprintln!(
            "export: {} files, {} bytes, {:.1} ms",
            r.files.len(),
            r.bytes,
            r.elapsed.as_secs_f64() * 1e3
        );
        out
    })
}

fn output_vrs(sim: &Simulation) -> Vec<u32> {
    sim.variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i as u32)
        .collect()
}

/// Communication step and number of steps: 0.2 s of the crossing keeps the debug-build test
/// short while the rear tires are already on the first span (events included).
const H: f64 = 1e-3;
const STEPS: usize = 200;

#[test]
fn rust_fmi_loads_steps_and_matches_the_native_engine_bit_for_bit() {
    let import: Fmi2Import = fmi::import::from_path(fmu()).unwrap();
    let md = import.model_description();
    assert_eq!(md.fmi_version, "2.0");
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "problem2_elevated_guideway");

    let native_sim = Simulation::from_file(&root().join(EXAMPLE)).unwrap();
    let vrs = output_vrs(&native_sim);
    // The model's variables, then three Model Exchange state variables per independent DOF.
    assert_eq!(
        md.model_variables.variables.len(),
        native_sim.variables().len() + 3 * native_sim.me_dofs().len()
    );
    for (sv, v) in md
        .model_variables
        .variables
        .iter()
        .zip(native_sim.variables())
    {
        assert_eq!(sv.name, v.name);
    }

    let t0 = std::time::Instant::now();
    let mut inst = import.instantiate_cs("p2", false, true).unwrap();
    eprintln!("instantiate: {:.2} ms", t0.elapsed().as_secs_f64() * 1e3);
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();

    let mut native = native_sim;
    native.initialize(0.0).unwrap();
    let mut a = vec![0.0; vrs.len()];
    let t_step = std::time::Instant::now();
    for k in 0..STEPS {
        let t = k as f64 * H;
        inst.do_step(t, H, true).unwrap();
        native.advance_to(t + H).unwrap();
        inst.get_real(&vrs, &mut a).unwrap();
        for (j, &vr) in vrs.iter().enumerate() {
            let b = native.get_real(vr as usize).unwrap();
            assert_eq!(
                a[j].to_bits(),
                b.to_bits(),
                "t = {}, vr {vr}: {} vs {b}",
                t + H,
                a[j]
            );
        }
    }
    eprintln!(
        "{STEPS} steps through the FMU: {:.1} ms",
        t_step.elapsed().as_secs_f64() * 1e3
    );
    inst.terminate().unwrap();
}

#[test]
fn rust_fmi_state_round_trip_and_second_instance() {
    let import: Fmi2Import = fmi::import::from_path(fmu()).unwrap();
    let sim = Simulation::from_file(&root().join(EXAMPLE)).unwrap();
    let vrs = output_vrs(&sim);
    let mut a = import.instantiate_cs("a", false, false).unwrap();
    let mut b = import.instantiate_cs("b", false, false).unwrap();
    for i in [&mut a, &mut b] {
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
    }
    for k in 0..50 {
        a.do_step(k as f64 * H, H, true).unwrap();
    }
    let s = a.get_fmu_state().unwrap();
    let blob = a.serialize_fmu_state(&s).unwrap();
    for k in 50..100 {
        a.do_step(k as f64 * H, H, true).unwrap();
    }
    let mut ya = vec![0.0; vrs.len()];
    a.get_real(&vrs, &mut ya).unwrap();

    // Instance b jumps to a's state at t = 0.05 from a serialized copy and continues.
    let sb = b.deserialize_fmu_state(&blob).unwrap();
    b.set_fmu_state(&sb).ok().unwrap();
    for k in 50..100 {
        b.do_step(k as f64 * H, H, true).unwrap();
    }
    let mut yb = vec![0.0; vrs.len()];
    b.get_real(&vrs, &mut yb).unwrap();
    assert_eq!(
        ya.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        yb.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );

    // Rollback in a itself.
    a.set_fmu_state(&s).ok().unwrap();
    for k in 50..100 {
        a.do_step(k as f64 * H, H, true).unwrap();
    }
    let mut yr = vec![0.0; vrs.len()];
    a.get_real(&vrs, &mut yr).unwrap();
    assert_eq!(ya, yr);
    assert!((a.last_successful_time().unwrap() - 0.1).abs() < 1e-12);

    // A corrupted blob is refused.
    let mut bad = blob.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 0x10;
    assert!(b.deserialize_fmu_state(&bad).is_err());
}

#[test]
fn packed_model_description_parses_and_info_checks_it() {
    let dir = tempfile::tempdir().unwrap();
    let text = guideway::fmu::info(fmu()).unwrap();
    assert!(text.contains("GUID matches"), "{text}");
    assert!(
        text.contains("binaries/linux64/problem2_elevated_guideway.so present"),
        "{text}"
    );
    assert!(text.contains("resources/model.json"));
    // The DefaultExperiment read back from the packed description is the model's.
    let e = guideway::Simulation::from_file(&root().join(EXAMPLE))
        .unwrap()
        .experiment();
    let want = format!(
        "t = {} .. {} s, step {} s",
        e.start_time, e.stop_time, e.step_size
    );
    assert!(text.contains(&want), "{want} not in {text}");
    // A bad identifier is refused before anything is written.
    let e = guideway::fmu::export_with_runtime(
        &root().join(EXAMPLE),
        &dir.path().join("x.fmu"),
        Some("1bad"),
        &runtime(),
    );
    assert!(e.is_err());
    assert!(!dir.path().join("x.fmu").exists());
    // A missing runtime names the command that builds it.
    let e = guideway::fmu::export_with_runtime(
        &root().join(EXAMPLE),
        &dir.path().join("y.fmu"),
        None,
        Path::new("/nonexistent/libguideway.so"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("cargo build --release --lib"), "{e}");
}

/// Per-call cost of the FMI boundary, measured without Python in the way. Run in release:
/// `cargo test --release --test fmi_import -- --ignored --nocapture`.
#[test]
#[ignore]
fn fmi_call_overhead() {
    let model = r#"{"title": "msd", "units": "SI", "nodes": [{"name": "body", "components": ["z"]}],
      "elements": [{"type": "mass", "name": "m", "node": "body", "mass": 2.0},
                   {"type": "spring", "name": "s", "b": {"node": "body"}, "direction": "z", "k": 200.0}],
      "options": {"integrator": {"method": "rk4"}, "step": 0.001, "end_time": 2.0, "gravity": false},
      "initial": {"type": "values", "displacements": {"body.z": 0.01}},
      "outputs": {"interval": 0.01, "channels": ["body.z"]}}"#;
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let path = dir.join("overhead.json");
    std::fs::write(&path, model).unwrap();
    let out = dir.join("overhead.fmu");
    let r = guideway::fmu::export_with_runtime(&path, &out, None, &runtime()).unwrap();
    eprintln!("export {:.1} ms", r.elapsed.as_secs_f64() * 1e3);
    let import: Fmi2Import = fmi::import::from_path(&out).unwrap();
    let t0 = std::time::Instant::now();
    let mut inst = import.instantiate_cs("o", false, false).unwrap();
    eprintln!("instantiate {:.3} ms", t0.elapsed().as_secs_f64() * 1e3);
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut native = Simulation::from_file(&path).unwrap();
    native.initialize(0.0).unwrap();
    let n = 200_000;
    let vr = [0u32];
    let mut v = [0.0];
    let t0 = std::time::Instant::now();
    for _ in 0..n {
        inst.get_real(&vr, &mut v).unwrap();
    }
    let fmu_get = t0.elapsed().as_secs_f64() / n as f64;
    let t0 = std::time::Instant::now();
    let mut acc = 0.0;
    for _ in 0..n {
        acc += native.get_real(0).unwrap();
    }
    let nat_get = t0.elapsed().as_secs_f64() / n as f64;
    assert!(acc.is_finite());
    let h = 1e-3;
    let t0 = std::time::Instant::now();
    for k in 0..n {
        inst.do_step(k as f64 * h, h, true).unwrap();
    }
    let fmu_step = t0.elapsed().as_secs_f64() / n as f64;
    let t0 = std::time::Instant::now();
    for k in 0..n {
        native.advance_to((k + 1) as f64 * h).unwrap();
    }
    let nat_step = t0.elapsed().as_secs_f64() / n as f64;
    eprintln!(
        "fmi2GetReal {:.3} us (native get_real {:.3} us); fmi2DoStep of one internal step {:.3} us (native advance_to {:.3} us)",
        fmu_get * 1e6,
        nat_get * 1e6,
        fmu_step * 1e6,
        nat_step * 1e6
    );
}
