//! Sizes and run lengths are bounded up front: `check` refuses, with the figures, what a run
//! could not hold or finish, instead of saying ok and then hanging or aborting; a large model
//! runs where its method allows.

use serde_json::{json, Value};
use std::path::Path;
use std::process::Output;

mod common;
use common::{gw, tmp};

fn example(name: &str) -> Value {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// `guideway check` on `model` (written to a temp dir), with a watchdog: a check that hangs
/// is a failure, not a stuck test.
fn check(name: &str, model: &Value) -> Output {
    let d = tmp(name);
    let f = d.join("model.json");
    std::fs::write(&f, model.to_string()).unwrap();
    let mut child = gw()
        .args(["check", f.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed().as_secs() > 60 {
            let _ = child.kill();
            panic!("check of {name} did not finish in 60 s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// The check fails and its message has every one of `want`.
fn refused(name: &str, model: &Value, want: &[&str]) -> String {
    let o = check(name, model);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(
        !o.status.success(),
        "{name}: check said ok: {}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert_eq!(o.status.code(), Some(1), "{name}: {err}");
    for w in want {
        assert!(err.contains(w), "{name}: {w:?} not in {err}");
    }
    // No number printed as hundreds of digits (shortest round-trip {:e} has at most 17).
    let longest = err
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0);
    assert!(longest <= 17, "{name}: a number in full: {err}");
    err
}

fn problem1_with(f: impl FnOnce(&mut Value)) -> Value {
    let mut m = example("problem1_lateral_transient.json");
    // The model is written elsewhere: point its data files back at examples/.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for r in m["roughness"].as_array_mut().into_iter().flatten() {
        if let Some(file) = r.get("file").and_then(Value::as_str) {
            r["file"] = json!(dir.join(file).to_str().unwrap());
        }
    }
    f(&mut m);
    m
}

#[test]
fn a_huge_end_time_is_refused_with_the_number_of_steps() {
    let m = problem1_with(|m| m["options"]["end_time"] = json!(1e300));
    refused(
        "end",
        &m,
        &[
            "$.options.end_time",
            "1e303 steps",
            "0.001 s",
            "1e9 steps",
            "1e300 s",
        ],
    );
}

#[test]
fn a_tiny_step_is_refused_with_the_number_of_steps() {
    let m = problem1_with(|m| {
        m["options"]["step"] = json!(1e-300);
        m["outputs"]["interval"] = json!(1e-3);
    });
    refused(
        "step",
        &m,
        &["$.options.step", "3e300 steps of 1e-300 s", "1e9 steps"],
    );
}

#[test]
fn a_subnormal_output_interval_is_refused_with_the_samples_and_bytes() {
    let m = problem1_with(|m| m["outputs"]["interval"] = json!(5e-324));
    refused(
        "interval",
        &m,
        &["$.outputs.interval", "inf samples", "5e-324 s", "bytes"],
    );
}

#[test]
fn an_output_table_past_the_memory_limit_is_refused() {
    // 3 s every 1e-8 s into 9 channels: 3e8 samples, 2.9e10 bytes: finite, but far too many.
    let m = problem1_with(|m| {
        m["options"]["step"] = json!(1e-5);
        m["outputs"]["interval"] = json!(1e-8);
    });
    refused(
        "table",
        &m,
        &[
            "$.outputs.interval",
            "e8 samples",
            "9 channels",
            "4.294967296e9 bytes",
        ],
    );
}

fn train(speed: f64, until_clear: f64) -> Value {
    json!({
        "units": "SI",
        "nodes": [{"name": "deck", "modes": 2}],
        "elements": [{"type": "span", "name": "deck", "node": "deck", "length": 20.0, "EI": 1e10, "mass_per_length": 1e4}],
        "guideways": [{"name": "line", "start": 5.0, "spans": ["deck"]}],
        "trains": [{"name": "p", "guideway": "line", "train": {"type": "axles", "positions": [0.0], "loads": [1e5]}, "until_clear": until_clear}],
        "options": {"step": 1e-3, "speed": speed, "end_time": 0.2},
        "outputs": {"channels": ["deck.midspan"]}
    })
}

#[test]
fn a_train_crawling_or_waiting_forever_is_refused() {
    let ok = check("train-ok", &train(50.0, 0.5));
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    refused(
        "crawl",
        &train(1e-9, 0.5),
        &[
            "$.trains[0].until_clear",
            "options.speed = 1e-9",
            "steps",
            "1e9 steps",
        ],
    );
    refused(
        "wait",
        &train(50.0, 1e300),
        &["$.trains[0].until_clear", "1e303 steps", "1e9 steps"],
    );
}

/// A chain of `n` unit masses on unit springs, the first one grounded, each pulled down by
/// gravity; its own output channel only (a small recording).
fn chain(n: usize, initial: &str, method: &str, end_time: f64) -> Value {
    let nodes: Vec<Value> = (0..n)
        .map(|i| json!({"name": format!("n{i}"), "components": ["z"]}))
        .collect();
    let mut elements: Vec<Value> = (0..n)
        .map(|i| json!({"type": "mass", "name": format!("m{i}"), "node": format!("n{i}"), "mass": 1.0}))
        .collect();
    elements.push(
        json!({"type": "spring", "name": "s0", "b": {"node": "n0"}, "direction": "z", "k": 1e4}),
    );
    for i in 1..n {
        elements.push(json!({"type": "spring", "name": format!("s{i}"), "a": {"node": format!("n{}", i - 1)}, "b": {"node": format!("n{i}")}, "direction": "z", "k": 1e4}));
    }
    json!({
        "units": "SI",
        "nodes": nodes,
        "elements": elements,
        "initial": {"type": initial},
        "options": {"integrator": {"method": method}, "step": 1e-3, "end_time": end_time, "gravity": true},
        "outputs": {"channels": [format!("n{}.z", n - 1)]}
    })
}

#[test]
fn a_large_model_with_an_implicit_method_is_refused_at_load_with_the_limit() {
    refused(
        "big-newmark",
        &chain(20_000, "zero", "newmark", 0.01),
        &[
            "$.options.integrator",
            "newmark iteration matrix",
            "20000 x 20000",
            "3.2e9 bytes",
            "8192 DOFs",
            "rk4",
        ],
    );
}

/// A star: `n` unit masses each on a spring to one hub. No ordering makes its Jacobian banded
/// (the hub couples to every DOF), so past the dense limit the static solve is refused.
#[test]
fn a_large_static_model_without_a_band_is_refused_at_load_with_the_limit() {
    let n = 9000;
    let mut m = chain(n, "static", "rk4", 0.01);
    let mut elements: Vec<Value> = (0..n)
        .map(|i| json!({"type": "mass", "name": format!("m{i}"), "node": format!("n{i}"), "mass": 1.0}))
        .collect();
    elements.push(
        json!({"type": "spring", "name": "s0", "b": {"node": "n0"}, "direction": "z", "k": 1e4}),
    );
    for i in 1..n {
        elements.push(json!({"type": "spring", "name": format!("s{i}"), "a": {"node": "n0"}, "b": {"node": format!("n{i}")}, "direction": "z", "k": 1e4}));
    }
    m["elements"] = json!(elements);
    refused(
        "star",
        &m,
        &[
            "$.initial",
            "static equilibrium",
            "9000 DOFs",
            "half bandwidth",
            "bytes",
            "\"initial\": \"zero\"",
        ],
    );
}

/// The chain's static deflection in closed form: spring i carries the weight of masses
/// i..n-1, so the last node is at `-g/k sum_(i<n) (n - i) = -g/k n (n + 1) / 2`.
fn chain_tip(n: usize, g: f64, k: f64) -> f64 {
    -g / k * (n * (n + 1)) as f64 / 2.0
}

#[test]
fn a_large_model_with_static_initial_conditions_runs() {
    // 20,000 DOFs: past the dense limit, solved banded (half bandwidth 1).
    let n = 20_000;
    let o = check("big-static", &chain(n, "static", "rk4", 0.01));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m = chain(n, "static", "rk4", 0.01);
    let mut sim =
        guideway::Simulation::from_json_str(&m.to_string(), Path::new("."), "chain.json").unwrap();
    let t0 = std::time::Instant::now();
    sim.initialize(0.0).unwrap();
    eprintln!(
        "static solve of {n} DOFs: {:.2} s",
        t0.elapsed().as_secs_f64()
    );
    let g = sim.system().gravity();
    let want = chain_tip(n, g, 1e4);
    let got = sim.state().q[n - 1];
    assert!((got - want).abs() <= 1e-8 * want.abs(), "{got} vs {want}");
    // The first node: the whole weight on the grounded spring.
    let first = -g * n as f64 / 1e4;
    assert!((sim.state().q[0] - first).abs() <= 1e-8 * first.abs());
}

/// The banded static solve against the dense one on models small enough for both: the chain
/// (and its closed form), and problem 2 (spans' modes, contact points, tires, mass blocks).
#[test]
fn banded_static_solve_matches_the_dense_one() {
    let m = chain(300, "static", "rk4", 0.01);
    let mut sim =
        guideway::Simulation::from_json_str(&m.to_string(), Path::new("."), "c.json").unwrap();
    let dense = sim.static_solution(false).unwrap();
    let band = sim.static_solution(true).unwrap();
    let want = chain_tip(300, sim.system().gravity(), 1e4);
    assert!((dense[299] - want).abs() <= 1e-9 * want.abs());
    assert!(
        (band[299] - want).abs() <= 1e-9 * want.abs(),
        "{} vs {want}",
        band[299]
    );

    let p2 = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/problem2_elevated_guideway.json");
    let mut sim = guideway::Simulation::from_file(&p2).unwrap();
    let dense = sim.static_solution(false).unwrap();
    let band = sim.static_solution(true).unwrap();
    let scale = dense.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 0.0);
    for (i, (d, b)) in dense.iter().zip(&band).enumerate() {
        assert!(
            (d - b).abs() <= 1e-8 * scale,
            "DOF {i}: dense {d}, banded {b}"
        );
    }
}

#[test]
fn a_large_model_runs_with_an_explicit_method() {
    let d = tmp("big-rk4");
    let f = d.join("model.json");
    std::fs::write(&f, chain(20_000, "zero", "rk4", 0.01).to_string()).unwrap();
    let o = gw()
        .args(["simulate", f.to_str().unwrap(), "--out"])
        .arg(d.join("out"))
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(d.join("out/results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 12); // header + 0..0.01 s at 1 ms
}

/// Values in messages: a negative step of -1e300 or an end time before a start time of 1e300
/// prints in `{:e}` form, not as 301 digits.
#[test]
fn model_errors_print_large_values_in_e_form() {
    let err = |f: &dyn Fn(&mut Value)| {
        let m = problem1_with(|m| f(m));
        match guideway::Simulation::from_json_str(&m.to_string(), Path::new("."), "m.json") {
            Err(e) => e.to_string(),
            Ok(_) => panic!("accepted"),
        }
    };
    let e = err(&|m| m["options"]["step"] = json!(-1e300));
    assert!(e.contains("$.options.step: must be > 0, got -1e300"), "{e}");
    let e = err(&|m| {
        m["options"]["start_time"] = json!(1e300);
        m["options"]["end_time"] = json!(1.0);
    });
    assert!(e.contains("must be > start_time (1e300), got 1"), "{e}");
}
