//! Model-file fuzzing (issue 5): arbitrary and mutated model files never panic, and every
//! refusal names the file and the place.
//!
//! - `short_fuzz_pass`: a few thousand cases of the mutation harness (fuzz/src/lib.rs), fixed
//!   seed, in release well under a minute. Long runs: `scripts/fuzz-model [N] [SEED]`.
//! - proptest: arbitrary strings and arbitrary JSON values straight into the loader.
//! - `known_*`: minimal reproducers of the violations the harness found, ignored until fixed.
//!
//! The property is independent of the code under test: it is the contract of
//! `Simulation::from_json_str` (every error a located `guideway::Error`, never a panic), of
//! `sample()` (no NaN unless an error was returned), and (issue 11) of what a loaded model may
//! ask for: plots inside the output folder and not on the program's own files, unique channel
//! names, a modelDescription.xml that parses with its text intact, a bounded run.

use guideway::Simulation;
use guideway_fuzz as harness;
use proptest::prelude::*;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The repository: the parent of this member's manifest (`fuzz/`).
fn repo() -> PathBuf {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR"));
    fuzz.parent().unwrap_or(fuzz).to_path_buf()
}

/// Short deterministic pass: 8000 cases in release (about 2 s on one core; `cargo test --release
/// --test fuzz_model`), 400 in a debug build (kept to a few seconds); every attack class of
/// issue 11 must be made and some of each must load. FUZZ_CASES raises the
/// count; the seed is fixed (FUZZ_SEED overrides it) so that a failure reproduces.
#[test]
fn short_fuzz_pass() {
    let n: u64 = std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(if cfg!(debug_assertions) { 400 } else { 8000 });
    let seed: u64 = std::env::var("FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5eed_2024);
    let (seeds, invalid) = harness::load_seeds(&repo());
    // Every example and every test model must itself load: a broken seed would make every one of
    // its mutations an early error and the pass would test little.
    assert!(
        invalid.is_empty(),
        "seed models that do not load: {invalid:?}"
    );
    assert!(
        seeds.len() >= 6,
        "expected the examples and the built-in test models, got {}",
        seeds.len()
    );
    let hb = harness::Heartbeat::default();
    harness::watchdog(&hb, Duration::from_secs(60), None);
    let slot = harness::install_hook();
    let root = repo();
    let rep = std::thread::Builder::new()
        .name(harness::WORKER.into())
        .spawn(move || harness::run(n, seed, &root, &seeds, &slot, &hb, |_| {}))
        .expect("spawn the fuzz worker")
        .join()
        .expect("the fuzz worker itself must not fail");
    println!("{}", rep.summary(seed));
    let mut new = Vec::new();
    for f in rep.findings.values() {
        println!(
            "  x{} {} [{}]{}",
            f.count,
            f.signature,
            f.how,
            f.known.map(|k| format!(" known: {k}")).unwrap_or_default()
        );
        if f.known.is_none() {
            new.push(format!(
                "{}\n    {}\n    input: {}",
                f.signature,
                f.message,
                f.smallest.chars().take(3000).collect::<String>()
            ));
        }
    }
    assert_eq!(rep.cases, n);
    // Every attack class of issue 11 is exercised, and some of each load (so that the output,
    // channel and modelDescription checks run on them).
    for c in harness::CLASSES {
        let (made, loaded) = rep.classes.get(c).copied().unwrap_or_default();
        assert!(
            made > 0 && loaded > 0,
            "attack class {c:?}: {made} cases, {loaded} loaded: {}",
            rep.summary(seed)
        );
    }
    // The mix must reach every stage: some cases load, some are refused, some are integrated.
    assert!(
        rep.ok > n / 50 && rep.error > n / 2 && rep.ran > n / 200,
        "poor coverage: {}",
        rep.summary(seed)
    );
    assert!(
        new.is_empty(),
        "{} new violation(s):\n{}",
        new.len(),
        new.join("\n")
    );
}

/// The checks of issue 11 on loaded models can fail: plot files outside the folder or on the
/// program's files, duplicate channel names, characters XML 1.0 forbids.
#[test]
fn output_checks_recognize_violations() {
    for bad in [
        "../x.svg",
        "/tmp/x.svg",
        "a/b.svg",
        "a\\b.svg",
        ".hidden.svg",
        "",
        "..",
        "results.csv",
        "Summary.TXT",
        "results.meta.json",
        "x\n.svg",
    ] {
        assert!(
            harness::plot_file_violation(bad, &[]).is_some(),
            "{bad:?} passed"
        );
    }
    assert!(harness::plot_file_violation(&"x".repeat(300), &[]).is_some());
    assert!(harness::plot_file_violation("ok.svg", &["ok.svg".into()]).is_some());
    assert!(harness::plot_file_violation("OK.svg", &["ok.svg".into()]).is_some());
    assert_eq!(harness::plot_file_violation("ok.svg", &[]), None);
    assert_eq!(
        harness::duplicate(["a.z", "b.z", "a.z"].into_iter()),
        Some("a.z")
    );
    assert_eq!(harness::duplicate(["a.z", "b.z"].into_iter()), None);
    for c in ['\u{0}', '\u{1}', '\u{FFFE}', '\u{FFFF}', '\u{1F}'] {
        assert!(!harness::is_xml_char(c), "{c:?}");
    }
    for c in ['\t', '\n', '<', '&', '\u{FFFD}', '\u{10000}'] {
        assert!(harness::is_xml_char(c), "{c:?}");
    }
    // A model that loads passes all of them, title with XML specials included.
    let m = json!({"title": "a <b> & ]]> \"q\" 'x', \t tab", "units": "SI",
        "nodes": [{"name": "m", "components": ["z"]}],
        "elements": [{"type": "mass", "name": "mm", "node": "m", "mass": 1.0}, {"type": "spring", "name": "k", "b": {"node": "m"}, "direction": "z", "k": 100.0}],
        "options": {"step": 1e-3, "end_time": 0.01},
        "outputs": {"plots": [{"title": "p", "channels": ["m.z"], "file": "p.svg"}]},
        "fmi": {"outputs": ["m.z"], "parameters": [{"name": "kk", "path": "elements.k.k", "description": "d <&> \"x\""}]}});
    let sim = Simulation::from_json_str(&m.to_string(), &repo(), harness::LABEL).expect("loads");
    assert_eq!(harness::check_loaded(&sim), None);
}

/// The giant chains of the attack family (20,000 nodes with masses and springs; static
/// equilibrium, Newmark): each loads or is refused with a located error within 20 s, and when
/// it loads its outputs pass the checks.
#[test]
fn giant_chains_load_or_are_refused_quickly() {
    for init in ["static", "newmark"] {
        let text = harness::chain(20_000, init).to_string();
        let t0 = std::time::Instant::now();
        let o = outcome(&text, true);
        assert!(
            matches!(o, harness::Outcome::Ok { .. } | harness::Outcome::Error),
            "{init}: {o:?}"
        );
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "{init}: {:?}",
            t0.elapsed()
        );
    }
}

/// Found by the long pass of issue 11 (seed 1, 1,000,000 cases): the load-time probe for
/// direct feedthrough (fmi inputs and outputs) met a non-finite output (a 1e308 m span, a
/// subnormal mass) and returned an integrator error without the file or a JSON path.
#[test]
fn feedthrough_probe_error_at_load_is_located() {
    let subnormal_mass = json!({"units": "SI",
        "nodes": [{"name": "body", "components": ["z"]}, {"name": "axle", "components": ["z"]}],
        "elements": [{"type": "mass", "node": "body", "mass": 1e-320}, {"type": "mass", "node": "axle", "mass": 40.0}],
        "fmi": {"inputs": [{"type": "actuator", "name": "u_act", "a": {"node": "axle"}, "direction": "z"}]}});
    let long_span = json!({"units": "SI",
        "nodes": [{"name": "deck", "modes": 2}, {"name": "wall", "components": ["y"]}],
        "elements": [{"type": "span", "name": "deck", "node": "deck", "length": 1e308, "EI": 2e9, "mass_per_length": 2000.0}],
        "fmi": {"inputs": [{"type": "displacement", "name": "wall_y", "dof": "wall.y"}], "outputs": ["deck.midspan"]}});
    for m in [subnormal_mass, long_span] {
        let o = outcome(&m.to_string(), false);
        assert!(
            matches!(o, harness::Outcome::Ok { .. } | harness::Outcome::Error),
            "{o:?}"
        );
    }
}

/// The harness's own check on one text, for the reproducers (on a worker thread, like the pass).
fn outcome(text: &str, run: bool) -> harness::Outcome {
    let slot = harness::install_hook();
    let text = text.to_string();
    std::thread::Builder::new()
        .name(harness::WORKER.into())
        .spawn(move || harness::check_case(&text, &repo(), run, harness::Limits::default(), &slot))
        .expect("spawn")
        .join()
        .expect("join")
}

/// The checker itself: a known-good model passes, and each kind of violation is recognized
/// (a check that cannot fail would prove nothing).
#[test]
fn checker_recognizes_good_and_bad() {
    let good = json!({"units": "SI", "nodes": [{"name": "m", "components": ["z"]}],
        "elements": [{"type": "mass", "node": "m", "mass": 1.0}, {"type": "spring", "b": {"node": "m"}, "direction": "z", "k": 100.0}],
        "options": {"step": 1e-3, "end_time": 0.01}});
    assert_eq!(
        outcome(&good.to_string(), true),
        harness::Outcome::Ok {
            ran: true,
            run_error: false
        }
    );
    assert_eq!(outcome("{", false), harness::Outcome::Error);
    let bad = guideway::Error::io("elsewhere.json", "no file named");
    assert!(matches!(
        harness::judge_error(&bad),
        harness::Outcome::BadError { .. }
    ));
    let unlocated =
        guideway::Error::Model(guideway::ModelError::new(harness::LABEL, "elements", "x"));
    assert!(matches!(
        harness::judge_error(&unlocated),
        harness::Outcome::BadError { .. }
    ));
    // A panic inside a case is caught and located.
    let slot = harness::install_hook();
    let o = std::thread::Builder::new()
        .name(harness::WORKER.into())
        .spawn(move || {
            let _ = &slot;
            let r = std::panic::catch_unwind(|| panic!("boom"));
            (r.is_err(), slot.take())
        })
        .expect("spawn")
        .join()
        .expect("join");
    assert!(o.0);
    let (loc, msg) = o.1.expect("the hook saw the panic");
    assert!(
        loc.contains("fuzz_model.rs") && msg == "boom",
        "{loc}: {msg}"
    );
}

/// Tests of this binary run in parallel, each installing the hook: a second install must not
/// take the panics of the first one's worker (on main the later hook wrote into its own slot,
/// and `checker_recognizes_good_and_bad` failed now and then).
#[test]
fn a_second_install_leaves_the_first_workers_panics_alone() {
    let first = harness::install_hook();
    let second = harness::install_hook();
    let worker = |slot: harness::PanicSlot, what: &'static str| {
        std::thread::Builder::new()
            .name(harness::WORKER.into())
            .spawn(move || {
                let r = std::panic::catch_unwind(|| panic!("{what}"));
                (r.is_err(), slot.take())
            })
            .expect("spawn")
    };
    let (a, b) = (worker(first, "one"), worker(second, "two"));
    let (a, b) = (a.join().expect("join"), b.join().expect("join"));
    assert!(a.0 && b.0);
    assert_eq!(a.1.map(|(_, m)| m).as_deref(), Some("one"));
    assert_eq!(b.1.map(|(_, m)| m).as_deref(), Some("two"));
}

fn assert_located(text: &str) -> Result<(), TestCaseError> {
    match Simulation::from_json_str(text, Path::new("."), harness::LABEL) {
        Ok(_) => Ok(()),
        Err(e) => {
            let o = harness::judge_error(&e);
            prop_assert_eq!(o, harness::Outcome::Error, "{}", e);
            Ok(())
        }
    }
}

/// An arbitrary JSON value, biased towards the model's own keys and awkward numbers.
fn arb_json() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<i64>().prop_map(|i| json!(i)),
        any::<u64>().prop_map(|i| json!(i)),
        prop_oneof![
            any::<f64>(),
            Just(1e308),
            Just(-1e308),
            Just(1e-320),
            Just(0.0),
            Just(-1.0)
        ]
        .prop_map(|f| serde_json::Number::from_f64(f)
            .map(Value::Number)
            .unwrap_or(Value::Null)),
        "[a-z_.$\\[\\]0-9]{0,12}".prop_map(Value::String),
        prop_oneof![
            Just("SI"),
            Just("mass"),
            Just("spring"),
            Just("span"),
            Just("z"),
            Just("n.z"),
            Just("rk4"),
            Just("static")
        ]
        .prop_map(|s| Value::String(s.into())),
    ];
    leaf.prop_recursive(5, 64, 6, |inner| {
        let key = prop_oneof![
            Just("units"),
            Just("nodes"),
            Just("elements"),
            Just("name"),
            Just("type"),
            Just("node"),
            Just("components"),
            Just("modes"),
            Just("options"),
            Just("step"),
            Just("end_time"),
            Just("mass"),
            Just("k"),
            Just("direction"),
            Just("constraints"),
            Just("dof"),
            Just("initial"),
            Just("outputs"),
            Just("fmi"),
            Just("b"),
            Just("x")
        ]
        .prop_map(String::from);
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::btree_map(key, inner, 0..6)
                .prop_map(|m| Value::Object(m.into_iter().collect())),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Arbitrary text (any Unicode) is refused with a located error or loads; never a panic.
    #[test]
    fn arbitrary_text_never_panics(s in ".{0,200}") {
        assert_located(&s)?;
    }

    /// Arbitrary bytes, made text the way a reader of a damaged file would see them.
    #[test]
    fn arbitrary_bytes_never_panic(b in prop::collection::vec(any::<u8>(), 0..300)) {
        assert_located(&String::from_utf8_lossy(&b))?;
    }

    /// Arbitrary JSON values, and the same inside a minimal valid frame (so that the checks past
    /// the top level are reached).
    #[test]
    fn arbitrary_json_never_panics(v in arb_json(), framed in any::<bool>()) {
        let v = if framed {
            let mut m = json!({"units": "SI", "nodes": [{"name": "n", "components": ["z"]}]});
            if let (Some(dst), Value::Object(src)) = (m.as_object_mut(), v.clone()) {
                dst.extend(src);
            }
            m
        } else {
            v
        };
        assert_located(&v.to_string())?;
    }
}

// ---------------------------------------------------------------------------------------------
// Reproducers of what the harness found. Each is minimal (the harness's minimizer, then by hand)
// and states the expected behaviour; remove the #[ignore] once the fix is in, and the matching
// entry of harness::KNOWN.

/// Loading a model with an FMI input runs `find_feedthrough`, which evaluates the accelerations;
/// a DOF without mass gives `IntegratorError::SingularMass`, returned from `from_json_str`
/// without the file name (src/interface/feedthrough.rs via `output::observe`).
#[test]
fn known_singular_mass_error_at_load_names_the_file() {
    let text = r#"{"units":"SI","nodes":[{"name":"body","components":["z"]}],"fmi":{"inputs":[{"type":"force","name":"push","node":"body","direction":"z"}]}}"#;
    let e = Simulation::from_json_str(text, Path::new("."), harness::LABEL)
        .expect_err("a massless DOF must be refused");
    assert!(
        e.to_string().contains(harness::LABEL),
        "error does not name the file: {e}"
    );
}

/// Load, initialize and sample: Ok(values) must hold no NaN (an error is the right answer).
fn sample_after_initialize(model: Value) -> Result<Vec<f64>, guideway::Error> {
    let mut sim = Simulation::from_json_str(&model.to_string(), Path::new("."), harness::LABEL)?;
    let t0 = sim.model().options.start_time;
    sim.initialize(t0)?;
    sim.sample()
}

fn assert_no_nan(model: Value) {
    if let Ok(v) = sample_after_initialize(model) {
        assert!(
            v.iter().all(|x| !x.is_nan()),
            "NaN in sample() without an error: {v:?}"
        );
    }
}

/// A subnormal mass passes `non_negative`/`positive`, and the block mass solver divides by it:
/// the acceleration channel is 0 * inf = NaN at rest, and `sample()` returns it as a value.
#[test]
fn known_nan_from_subnormal_mass() {
    assert_no_nan(
        json!({"units": "SI", "nodes": [{"name": "m", "components": ["z"]}],
        "elements": [{"type": "mass", "node": "m", "mass": 1e-320}, {"type": "spring", "b": {"node": "m"}, "direction": "z", "k": 1.0}]}),
    );
}

/// The same through a span: mass_per_length = 1e-320 makes the modal frequency infinite.
#[test]
fn known_nan_from_subnormal_span_mass() {
    assert_no_nan(
        json!({"units": "SI", "nodes": [{"name": "deck", "modes": 1}],
        "elements": [{"type": "span", "node": "deck", "length": 1.0, "EI": 1.0, "mass_per_length": 1e-320}]}),
    );
}

/// A huge mass under gravity: the weight overflows to inf, the static Newton solve "converges"
/// (its step test `big < 1e-10` uses f64::max, which ignores NaN) and returns a NaN state.
#[test]
fn known_nan_from_static_solve_with_overflowing_weight() {
    assert_no_nan(
        json!({"units": "SI", "nodes": [{"name": "m", "components": ["z"]}],
        "elements": [{"type": "mass", "node": "m", "mass": 1e308}],
        "options": {"gravity": true}, "initial": {"type": "static"}}),
    );
}

/// start_time 1e20 with step 6000: t + h == t in f64 (the ulp of 1e20 is 16384), so the
/// driver's `while state.t < t_stop` loop (src/integrators/driver.rs, `advance`) never ends.
/// Run on a thread and given 10 s (the correct answer, an error or a finished step, takes
/// microseconds); the thread is left behind on failure.
#[test]
fn known_step_below_time_resolution_hangs() {
    let model = json!({"units": "SI", "nodes": [{"name": "m", "components": ["z"]}],
        "elements": [{"type": "mass", "node": "m", "mass": 1.0}, {"type": "spring", "b": {"node": "m"}, "direction": "z", "k": 1.0}],
        "options": {"start_time": 1e20, "end_time": 2e20, "step": 6000.0}});
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let r = Simulation::from_json_str(&model.to_string(), Path::new("."), harness::LABEL)
            .and_then(|mut s| {
                s.initialize(1e20)?;
                s.advance_to(1e20 + 12000.0)
            });
        let _ = tx.send(r.is_ok());
    });
    assert!(
        rx.recv_timeout(Duration::from_secs(10)).is_ok(),
        "advance_to did not return within 10 s"
    );
}

/// `"modes": N` is unbounded: DofMap::new checks duplicate components with `comps[..j].contains`
/// (quadratic: 10^5 modes take about 18 s to load) and allocates N names (10^12 modes: out of
/// memory, an abort). A limit with an error at `$.nodes[0].modes` is the expected answer.
#[test]
fn known_huge_modes_count_is_refused_quickly() {
    let text = r#"{"units":"SI","nodes":[{"name":"deck","modes":1000000000000}]}"#;
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let r = Simulation::from_json_str(text, Path::new("."), harness::LABEL);
        let _ = tx.send(r.err().map(|e| e.to_string()));
    });
    match rx.recv_timeout(Duration::from_secs(10)) {
        Ok(Some(e)) => assert!(e.contains("$.nodes[0].modes"), "{e}"),
        Ok(None) => panic!("10^12 modes accepted"),
        Err(_) => panic!("loading 10^12 modes did not finish within 10 s"),
    }
}
