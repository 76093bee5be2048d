//! The passenger coach (examples/rail/coach.json, issue 14's performance section): evaluations
//! per second and ms per simulated second natively and through the FMU (the same communication
//! points of 1 ms, runs interleaved), and the cost of the critical-speed searches on
//! examples/rail/coach_tangent.json (the linear one: root locus and bisection; the ramp-down: a
//! few stages, per simulated second).
//!
//! `cargo bench --bench coach [-- --quick]`; needs target/release/libguideway.so
//! (`cargo build --release`).

mod common;

use common::{examples_dir, median, BenchResult, Flags};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use guideway::interface::Causality;
use guideway::modes::ramp::{ramp_down, RampSpec};
use guideway::modes::{locus, Settings, Source};
use guideway::sim::Simulation;
use std::path::PathBuf;
use std::time::Instant;

/// Communication step, s.
const H: f64 = 1e-3;

fn release_dir() -> BenchResult<PathBuf> {
    let exe = std::env::current_exe()?;
    let dir = exe
        .parent()
        .and_then(|p| p.parent())
        .ok_or("bench binary has no target directory")?;
    Ok(dir.to_path_buf())
}

fn main() -> BenchResult<()> {
    let flags = Flags::from_args();
    let (repeats, t_end) = if flags.quick { (1, 0.5) } else { (3, 2.0) };
    let model = examples_dir().join("rail/coach.json");
    let runtime = release_dir()?.join("libguideway.so");
    if !runtime.is_file() {
        return Err(format!("{} missing: run `cargo build --release`", runtime.display()).into());
    }
    let probe = Simulation::from_file(&model)?;
    let ndof = probe.system().nfree();
    let step = probe.model().options.step;
    // The first output (body.y): compared bit for bit between the FMU and the engine.
    let out = probe
        .variables()
        .iter()
        .position(|v| v.causality == Causality::Output)
        .ok_or("the coach has no output")?;
    drop(probe);
    println!(
        "== Coach (examples/rail/coach.json: {ndof} DOFs, Hertz wheels, SHE creep, flanges; rk4 h = {step} s; \
         communication step {} ms, t = 0 .. {t_end} s; median of {repeats})",
        H * 1e3
    );
    let dir = std::env::temp_dir().join(format!("guideway-bench-coach-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let fmu = dir.join("coach.fmu");
    guideway::fmu::export_with_runtime(&model, &fmu, None, &runtime)?;
    let import: Fmi2Import = fmi::import::from_path(&fmu)?;
    let n = (t_end / H).round() as usize;
    let (mut fmu_t, mut nat_t) = (Vec::new(), Vec::new());
    let mut evals = 0;
    let mut check = [0.0f64; 2];
    for _ in 0..repeats {
        let mut inst = import.instantiate_cs("bench", false, false)?;
        inst.setup_experiment(None, 0.0, None)?;
        inst.enter_initialization_mode()?;
        inst.exit_initialization_mode()?;
        let t0 = Instant::now();
        for k in 0..n {
            inst.do_step(k as f64 * H, H, true)?;
        }
        fmu_t.push(t0.elapsed().as_secs_f64());
        let mut v = [0.0];
        inst.get_real(&[out as u32], &mut v)?;
        check[0] = v[0];
        drop(inst);

        let mut sim = Simulation::from_file(&model)?;
        sim.initialize(0.0)?;
        let before = sim.stats().evaluations;
        let t0 = Instant::now();
        for k in 0..n {
            sim.advance_to(k as f64 * H + H)?;
        }
        nat_t.push(t0.elapsed().as_secs_f64());
        evals = sim.stats().evaluations - before;
        check[1] = sim.get_real(out)?;
    }
    let _ = std::fs::remove_dir_all(&dir);
    if check[0].to_bits() != check[1].to_bits() {
        return Err(format!("FMU and engine disagree: {} vs {}", check[0], check[1]).into());
    }
    let (f, e) = (median(fmu_t), median(nat_t));
    println!(
        "native: {:.0} evaluations per second, {:.1} ms per simulated second ({evals} evaluations)",
        evals as f64 / e,
        e / t_end * 1e3
    );
    println!(
        "FMU (fmi2DoStep): {:.0} evaluations per second, {:.1} ms per simulated second; FMI layer {:+.1} %; same value bit for bit",
        evals as f64 / f,
        f / t_end * 1e3,
        100.0 * (f / e - 1.0)
    );
    println!(
        "RESULT coach native_ms_per_sim_s={:.3} fmu_ms_per_sim_s={:.3} evals_per_s={:.0}",
        e / t_end * 1e3,
        f / t_end * 1e3,
        evals as f64 / e
    );

    // The linear critical speed: a root locus over 8 speeds and the bisection to 0.05 m/s.
    let tangent = examples_dir().join("rail/coach_tangent.json");
    let src = Source::read(&tangent)?;
    let s = Settings::default();
    let t0 = Instant::now();
    let speeds = locus::parse_speeds("60:130:8")?;
    let an = locus::locus(&src, &speeds, &s)?;
    let c = locus::critical_speed(&src, &speeds, &an, 0.05, &s)?.ok_or("no crossing")?;
    let lin = t0.elapsed().as_secs_f64();
    println!(
        "linear critical speed {:.2} m/s ({:.2} Hz): {:.2} s for {} linearizations (locus of 8 speeds + {} bisections to 0.05 m/s), {:.0} ms each",
        c.speed,
        c.frequency_hz,
        lin,
        speeds.len() + c.evaluations,
        c.evaluations,
        lin / (speeds.len() + c.evaluations) as f64 * 1e3
    );
    // The ramp-down: a few stages; its cost is per simulated second of the ramp.
    let (stages, stage_time) = if flags.quick { (2, 0.5) } else { (4, 2.0) };
    let spec = RampSpec {
        from: 110.0,
        to: 95.0,
        stages,
        stage_time,
        dof: "w1.y".into(),
        kick: 0.006,
        threshold: 5e-4,
    };
    let t0 = Instant::now();
    let r = ramp_down(&src, &spec)?;
    let ramp = t0.elapsed().as_secs_f64();
    let simulated = r.stages.len() as f64 * stage_time;
    println!(
        "ramp-down: {:.2} s for {} stages of {stage_time} s: {:.0} ms per simulated second (a 15-stage, 5 s ramp: about {:.0} s)",
        ramp,
        r.stages.len(),
        ramp / simulated * 1e3,
        ramp / simulated * 75.0
    );
    println!(
        "RESULT coach_critical linear_s={lin:.3} ramp_ms_per_sim_s={:.3}",
        ramp / simulated * 1e3
    );
    Ok(())
}
