//! Model-file fuzzing (issue 5): arbitrary inputs and structure-aware mutations of valid seed
//! models go through `Simulation::from_json_str` under `catch_unwind`; the property is "never
//! panic, and every error names the file and the place". Stable Rust only: our own PRNG and
//! mutators, no cargo-fuzz. Shared by the `fuzz_model` binary (long runs, `scripts/fuzz-model`) and
//! `fuzz/tests/fuzz_model.rs` (the short CI pass and the reproducers). A workspace member that is
//! not published: test apparatus, not part of the product.

use guideway::{Error, Simulation};
use serde_json::{json, Map, Number, Value};
use std::collections::BTreeMap;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The file label every case is parsed under; errors must name it.
pub const LABEL: &str = "fuzz-case.json";

/// Name of the thread that runs cases: the panic hook stays quiet on it only.
pub const WORKER: &str = "fuzz-worker";

/// Violations already reported to the lead: (fragment of the violation's message, reproducer test
/// in tests/fuzz_model.rs). A violation matching one is counted as "known" (the short CI pass
/// tolerates those); remove the entry once the fix is merged so that a regression fails again.
pub const KNOWN: &[(&str, &str)] = &[];

/// SplitMix64 (Steele, Lea, Flood 2014): tiny, fast, and the same stream on every platform.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `0..n` (n > 0; 0 gives 0).
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next_u64() % n as u64) as usize
        }
    }
    pub fn chance(&mut self, p: f64) -> bool {
        ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64) < p
    }
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// A valid model to mutate.
#[derive(Debug, Clone)]
pub struct Seed {
    pub name: String,
    pub value: Value,
    /// Every string and key in it: references for cross-linking mutations.
    pub names: Vec<String>,
    /// Where its data files are (the directory of the file it came from).
    pub base_dir: PathBuf,
}

impl Seed {
    pub fn new(name: String, value: Value, base_dir: PathBuf) -> Seed {
        let mut names = Vec::new();
        strings_in(&value, &mut names);
        names.sort();
        names.dedup();
        Seed {
            name,
            value,
            names,
            base_dir,
        }
    }
}

/// Every `*.json` under `examples/` (the problem examples and `examples/elements/` mini
/// examples), plus the models built in the tests, rebuilt here, and a kitchen-sink model that
/// uses every section. Files that are not JSON are skipped; files that are JSON but not a valid
/// model are kept (their mutations still exercise the checks) and listed in `invalid`.
pub fn load_seeds(repo: &Path) -> (Vec<Seed>, Vec<String>) {
    let mut seeds = Vec::new();
    let mut files = Vec::new();
    collect_json(&repo.join("examples"), &mut files);
    files.sort();
    for f in files {
        let Ok(text) = std::fs::read_to_string(&f) else {
            continue;
        };
        let Ok(value) = serde_json::from_str::<Value>(&text) else {
            continue;
        };
        if !value.is_object() {
            continue;
        }
        let base_dir = f
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| repo.to_path_buf());
        let name = f.strip_prefix(repo).unwrap_or(&f).display().to_string();
        seeds.push(Seed::new(name, value, base_dir));
    }
    for (name, value) in builtin_models() {
        seeds.push(Seed::new(
            format!("builtin:{name}"),
            value,
            repo.to_path_buf(),
        ));
    }
    let invalid = seeds
        .iter()
        .filter(|s| Simulation::from_json_str(&s.value.to_string(), &s.base_dir, LABEL).is_err())
        .map(|s| s.name.clone())
        .collect();
    (seeds, invalid)
}

fn collect_json(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            collect_json(&p, out);
        } else if p.extension().is_some_and(|x| x == "json") {
            out.push(p);
        }
    }
}

/// The models of tests/validation_guideway.rs (Fryba's moving force, the moving mass, the sprung
/// mass, the quarter car) and a kitchen-sink model with every section and variant.
pub fn builtin_models() -> Vec<(&'static str, Value)> {
    let span = |contacts: Value, extra_nodes: Vec<Value>, extra_elements: Vec<Value>| {
        let mut nodes = vec![json!({"name": "deck", "modes": 3})];
        nodes.extend(extra_nodes);
        let mut elements = vec![
            json!({"type": "span", "name": "deck", "node": "deck", "length": 25.0, "EI": 2.87e9, "mass_per_length": 2303.0}),
        ];
        elements.extend(extra_elements);
        json!({
            "units": "SI",
            "nodes": nodes,
            "elements": elements,
            "guideways": [{"name": "line", "spans": ["deck"]}],
            "constraints": contacts,
            "options": {"integrator": {"method": "rk4"}, "step": 2.25e-4, "end_time": 0.9, "speed": 27.78},
            "outputs": {"interval": 0.0045, "channels": ["deck.midspan", "deck.q1", "deck.q2", "deck.q3"]}
        })
    };
    let mut fryba = span(
        json!([{"type": "guideway", "dof": "load.z", "guideway": "line", "x0": 0.0}]),
        vec![json!({"name": "load", "components": ["z"]})],
        vec![],
    );
    fryba["forces"] = json!([{"node": "load", "direction": "z", "history": {"type": "constant", "value": -1.0e5}}]);
    let mut moving_mass = span(
        json!([{"type": "guideway", "dof": "car.z", "guideway": "line", "x0": 0.0}]),
        vec![json!({"name": "car", "components": ["z"]})],
        vec![json!({"type": "mass", "name": "car_mass", "node": "car", "mass": 17272.0})],
    );
    moving_mass["options"]["gravity"] = json!(true);
    let mut sprung = span(
        json!([{"type": "guideway", "dof": "wheel.z", "guideway": "line", "x0": 0.0}]),
        vec![
            json!({"name": "car", "components": ["z"]}),
            json!({"name": "wheel", "components": ["z"]}),
        ],
        vec![
            json!({"type": "mass", "name": "car_mass", "node": "car", "mass": 5750.0}),
            json!({"type": "spring", "name": "susp", "a": {"node": "wheel"}, "b": {"node": "car"}, "direction": "z", "k": 1.595e6}),
        ],
    );
    sprung["options"]["gravity"] = json!(true);
    sprung["initial"] = json!({"type": "static"});
    sprung["outputs"]["channels"] = json!(["deck.midspan", "car.z"]);
    let quarter_car = json!({
        "units": "SI",
        "nodes": [{"name": "body", "components": ["z"]}, {"name": "axle", "components": ["z"]}, {"name": "road", "components": ["z"]}],
        "elements": [
            {"type": "mass", "name": "mb", "node": "body", "mass": 400.0},
            {"type": "mass", "name": "ma", "node": "axle", "mass": 40.0},
            {"type": "spring", "name": "susp", "a": {"node": "axle"}, "b": {"node": "body"}, "direction": "z", "k": 20000.0, "c": 1500.0},
            {"type": "spring", "name": "tire", "a": {"node": "road"}, "b": {"node": "axle"}, "direction": "z", "k": 180000.0}
        ],
        "roughness": [{"name": "sine", "type": "sine_t", "amplitude": 0.01, "omega": 9.42}],
        "constraints": [{"type": "prescribed", "dof": "road.z", "function": "sine"}],
        "options": {"integrator": {"method": "rk4"}, "step": 1e-4, "end_time": 13.0},
        "outputs": {"interval": 1e-3, "channels": ["body.z"]}
    });
    vec![
        ("fryba_moving_force", fryba),
        ("moving_mass", moving_mass),
        ("sprung_mass", sprung),
        ("quarter_car", quarter_car),
        ("kitchen_sink", kitchen_sink()),
    ]
}

/// Every section, every time function, roughness and constraint type, every FMI input kind.
fn kitchen_sink() -> Value {
    json!({
        "title": "fuzz kitchen sink",
        "units": "SI",
        "nodes": [
            {"name": "body", "components": ["z", "rx", "ry"]},
            {"name": "axle", "components": ["z"]},
            {"name": "road", "components": ["z"]},
            {"name": "wheel", "components": ["z"]},
            {"name": "contact", "components": ["z"]},
            {"name": "deck", "modes": 2},
            {"name": "link", "components": ["z"]},
            {"name": "wall", "components": ["y"]},
            {"name": "arm", "components": ["y", "g1"]}
        ],
        "elements": [
            {"type": "mass", "name": "body_mass", "node": "body", "mass": 400.0, "inertia": [100.0, 300.0, 0.0]},
            {"type": "mass", "name": "axle_mass", "node": "axle", "mass": 40.0},
            {"type": "mass", "name": "wheel_mass", "node": "wheel", "mass": 20.0},
            {"type": "mass", "name": "arm_mass", "node": "arm", "mass": 5.0},
            {"type": "spring", "name": "susp", "a": {"node": "axle"}, "b": {"node": "body", "offset": [1.0, 0.5, 0.0]}, "direction": "z", "k": 20000.0, "c": 1500.0, "preload": 10.0},
            {"type": "spring", "name": "tire", "a": {"node": "road"}, "b": {"node": "axle"}, "direction": "z", "k": 180000.0},
            {"type": "spring", "name": "wheel_tire", "a": {"node": "contact"}, "b": {"node": "wheel"}, "direction": "z", "k": 150000.0, "c": 50.0},
            {"type": "spring", "name": "wheel_susp", "a": {"node": "wheel"}, "b": {"node": "body", "offset": [-1.0, 0.0, 0.0]}, "direction": "z", "k": 15000.0},
            {"type": "spring", "name": "roll_bar", "b": {"node": "body"}, "direction": "rx", "k": 5000.0},
            {"type": "spring", "name": "pitch", "b": {"node": "body"}, "direction": "ry", "k": 8000.0},
            {"type": "spring", "name": "arm_spring", "a": {"node": "wall"}, "b": {"node": "arm"}, "direction": "y", "k": 1000.0},
            {"type": "spring", "name": "arm_gen", "b": {"node": "arm"}, "direction": "g1", "k": 100.0},
            {"type": "damper", "name": "shock", "a": {"node": "axle"}, "b": {"node": "body"}, "direction": "z", "c": 300.0},
            {"type": "span", "name": "deck", "node": "deck", "length": 20.0, "EI": 2.0e9, "mass_per_length": 2000.0, "damping_ratio": 0.02, "self_weight": true}
        ],
        "guideways": [{"name": "line", "start": -1.0, "spans": ["deck"], "roughness": "waves"}],
        "forces": [
            {"name": "f_sine", "node": "body", "direction": "z", "offset": [0.5, 0.0, 0.0], "history": {"type": "sine", "amplitude": 100.0, "omega": 3.0, "phase": 0.1, "mean": 1.0}},
            {"node": "body", "direction": "z", "history": {"type": "step", "value": 50.0, "time": 0.002}},
            {"node": "axle", "direction": "z", "history": {"type": "ramp", "value": 10.0, "start": 0.0, "end": 0.01}},
            {"node": "body", "direction": "rx", "history": {"type": "constant", "value": 2.0}},
            {"node": "axle", "direction": "z", "history": {"type": "table", "points": [[0.0, 0.0], [0.001, 5.0], [1.0, 5.0]]}}
        ],
        "roughness": [
            {"name": "shake", "type": "sine_t", "amplitude": 0.001, "omega": 20.0, "phase": 0.0},
            {"name": "waves", "type": "sine_x", "amplitude": 0.0005, "wavenumber": 0.5},
            {"name": "tt", "type": "table_t", "points": [[0.0, 0.0], [1.0, 0.01]]},
            {"name": "tx", "type": "table_x", "points": [[-5.0, 0.0], [50.0, 0.0]]},
            {"name": "bump", "type": "bump", "height": 0.01, "length": 0.5, "start": 2.0},
            {"name": "ext", "type": "input"}
        ],
        "constraints": [
            {"type": "prescribed", "dof": "road.z", "function": "shake", "scale": 2.0},
            {"type": "guideway", "dof": "contact.z", "guideway": "line", "x0": 0.0, "roughness": "bump"},
            {"type": "linear", "dof": "link.z", "terms": [{"dof": "axle.z", "coef": 0.5}, {"dof": "body.z", "coef": 0.5}], "offset": 0.01}
        ],
        "options": {"integrator": {"method": "rk4"}, "step": 1e-3, "start_time": 0.0, "end_time": 0.05, "speed": 10.0, "gravity": true, "divergence_limit": 1e4},
        "initial": {"type": "values", "displacements": {"body.z": 0.001}, "velocities": {"axle.z": 0.01}},
        "outputs": {
            "interval": 0.002,
            "channels": ["all"],
            "probes": [{"name": "p_mid", "guideway": "line", "x": 9.0}],
            "plots": [{"title": "body", "channels": ["body.z"], "file": "body.svg"}]
        },
        "fmi": {
            "parameters": [
                {"name": "speed", "path": "options.speed"},
                {"name": "susp_k", "path": "elements.susp.k", "tunable": true, "description": "suspension stiffness"},
                {"name": "m0", "path": "$.elements[0].mass"}
            ],
            "inputs": [
                {"type": "force", "name": "push", "node": "body", "direction": "z", "offset": [0.0, 0.1, 0.0]},
                {"type": "actuator", "name": "act", "a": {"node": "axle"}, "b": {"node": "body"}, "direction": "z"},
                {"type": "displacement", "name": "wall_y", "dof": "wall.y"},
                {"type": "roughness", "name": "ext_in", "roughness": "ext"}
            ],
            "outputs": ["body.z", "susp.force", "p_mid.z", "deck.midspan"]
        }
    })
}

/// Result of one case.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Loaded; `ran` says whether the integrator was driven too (errors there are fine).
    Ok {
        ran: bool,
        run_error: bool,
    },
    /// Refused with a well-formed error.
    Error,
    /// Violations of the property.
    Panic {
        signature: String,
        message: String,
    },
    BadError {
        message: String,
    },
    NaN {
        message: String,
    },
    /// A run that would never end (predicted, not waited for; see [`check_case`]).
    Hang {
        message: String,
    },
    /// A model that loaded but breaks a property of its outputs (see [`check_loaded`]): a plot
    /// outside the output folder or on one of the program's own files, two channels of one
    /// name, a modelDescription.xml that does not parse or alters free text.
    Unsafe {
        message: String,
    },
}

impl Outcome {
    /// Grouping key of a violation (panic location and message with numbers blanked).
    pub fn signature(&self) -> Option<String> {
        match self {
            Outcome::Panic { signature, .. } => Some(signature.clone()),
            Outcome::BadError { message } => {
                Some(format!("bad error: {}", first_words(message, 12)))
            }
            Outcome::NaN { message } => Some(first_words(message, 6)),
            Outcome::Hang { message } => Some(first_words(message, 8)),
            Outcome::Unsafe { message } => Some(first_words(message, 6)),
            _ => None,
        }
    }
}

fn first_words(s: &str, n: usize) -> String {
    blank_numbers(&s.split_whitespace().take(n).collect::<Vec<_>>().join(" "))
}

fn blank_numbers(s: &str) -> String {
    let mut out = String::new();
    let mut last_digit = false;
    for c in s.chars().take(160) {
        if c.is_ascii_digit() {
            if !last_digit {
                out.push('N');
            }
            last_digit = true;
        } else {
            out.push(c);
            last_digit = false;
        }
    }
    out
}

/// Proof that the panic hook is installed; reads what it saw on the calling thread.
///
/// The process has one panic hook. It is installed once and writes into a slot of the thread
/// that panicked, so that tests running in parallel in one binary (each with its own worker)
/// never take each other's panics.
#[derive(Debug, Clone, Copy)]
pub struct PanicSlot(());

thread_local! {
    /// (location, message) of the last panic on this thread, set by the hook.
    static LAST_PANIC: std::cell::RefCell<Option<(String, String)>> =
        const { std::cell::RefCell::new(None) };
}

impl PanicSlot {
    /// What the hook saw last on the calling thread, leaving nothing behind.
    pub fn take(&self) -> Option<(String, String)> {
        LAST_PANIC.with(|s| s.borrow_mut().take())
    }

    fn clear(&self) {
        LAST_PANIC.with(|s| *s.borrow_mut() = None);
    }
}

/// Install (once per process) a panic hook that records (location, message) for panics on
/// threads named [`WORKER`], each in its own thread's slot, and stays quiet there; other threads
/// keep the previous hook (test failures still print).
pub fn install_hook() -> PanicSlot {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let prev = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if std::thread::current().name() != Some(WORKER) {
                prev(info);
                return;
            }
            let loc = info
                .location()
                .map(|l| format!("{}:{}", l.file(), l.line()))
                .unwrap_or_else(|| "?".into());
            let msg = if let Some(s) = info.payload().downcast_ref::<&str>() {
                (*s).to_string()
            } else if let Some(s) = info.payload().downcast_ref::<String>() {
                s.clone()
            } else {
                "non-string panic payload".into()
            };
            // The slot may be gone if the thread is being torn down: then nothing is recorded.
            let _ = LAST_PANIC.try_with(|s| {
                if let Ok(mut g) = s.try_borrow_mut() {
                    *g = Some((loc, msg));
                }
            });
        }));
    });
    PanicSlot(())
}

/// Limits that keep one case cheap.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// Drive the integrator only on models with at most this many independent DOFs.
    pub max_dofs_to_run: usize,
    /// Number of `advance_to` calls per run (each a few steps).
    pub advances: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_dofs_to_run: 200,
            advances: 4,
        }
    }
}

/// Load one text; on success and when `run` is set, initialize and advance a few steps.
/// Must be called on a thread named [`WORKER`] for panics to be reported quietly.
pub fn check_case(
    text: &str,
    base_dir: &Path,
    run: bool,
    limits: Limits,
    slot: &PanicSlot,
) -> Outcome {
    slot.clear();
    let r = panic::catch_unwind(AssertUnwindSafe(|| {
        check_inner(text, base_dir, run, limits)
    }));
    match r {
        Ok(o) => o,
        Err(payload) => {
            let (loc, msg) = slot.take().unwrap_or_else(|| {
                let m = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned());
                ("?".into(), m.unwrap_or_default())
            });
            Outcome::Panic {
                signature: format!("{loc}: {}", blank_numbers(&msg)),
                message: format!("panicked at {loc}: {msg}"),
            }
        }
    }
}

fn check_inner(text: &str, base_dir: &Path, run: bool, limits: Limits) -> Outcome {
    let mut sim = match Simulation::from_json_str(text, base_dir, LABEL) {
        Ok(s) => s,
        Err(e) => return judge_error(&e),
    };
    if let Some(message) = check_loaded(&sim) {
        return Outcome::Unsafe { message };
    }
    if !run || sim.system().nfree() > limits.max_dofs_to_run {
        return Outcome::Ok {
            ran: false,
            run_error: false,
        };
    }
    let o = sim.model().options.clone();
    // The driver loops while t < target, adding h each step: when h is below half an ulp of t,
    // t + h == t and the loop never ends. Predict it rather than wait for the watchdog, so that a
    // long run goes on (the reproducer is `known_step_below_time_resolution_hangs`).
    let t_far = (o.start_time + 2.0 * limits.advances as f64 * o.step).min(o.end_time);
    let t_big = t_far.abs().max(o.start_time.abs());
    if t_far > o.start_time && t_big + o.step == t_big {
        return Outcome::Hang {
            message: format!(
                "hang: step below the resolution of time: step {:e} at t = {:e}",
                o.step, o.start_time
            ),
        };
    }
    if sim.initialize(o.start_time).is_err() {
        return Outcome::Ok {
            ran: true,
            run_error: true,
        };
    }
    match sim.sample() {
        Ok(v) if v.iter().any(|x| x.is_nan()) => {
            return Outcome::NaN {
                message: format!("NaN in sample() after initialize; values {v:?}"),
            }
        }
        Ok(_) => {}
        Err(_) => {
            return Outcome::Ok {
                ran: true,
                run_error: true,
            }
        }
    }
    // A few steps only: targets t0 + 2 k h, never past the end time.
    let mut t = o.start_time;
    for k in 1..=limits.advances {
        let target = (o.start_time + 2.0 * k as f64 * o.step).min(o.end_time);
        if target <= t {
            break;
        }
        if sim.advance_to(target).is_err() {
            return Outcome::Ok {
                ran: true,
                run_error: true,
            };
        }
        t = target;
        match sim.sample() {
            Ok(v) if v.iter().any(|x| x.is_nan()) => {
                return Outcome::NaN {
                    message: format!("NaN in sample() after advance_to, at t = {t}: {v:?}"),
                }
            }
            Ok(_) => {}
            Err(_) => {
                return Outcome::Ok {
                    ran: true,
                    run_error: true,
                }
            }
        }
    }
    Outcome::Ok {
        ran: true,
        run_error: false,
    }
}

/// Properties of a model that loaded, checked here rather than trusted to the loader:
/// (a) every plot file `guideway run` will write is one plain name inside the output folder,
/// none of [`OWN_FILES`], no two the same ignoring case; (b) channel names are unique;
/// (c) the modelDescription.xml built from it parses with `fmi-schema` and carries the title,
/// variable names and descriptions unchanged (XML escaping undone by the parser), characters
/// XML 1.0 forbids replaced by U+FFFD; (d) the run it asks for is within the run-length and
/// output-size limits.
pub fn check_loaded(sim: &Simulation) -> Option<String> {
    let plots = &sim.model().outputs.plots;
    let files = match guideway::model::plots::plot_files(plots, LABEL) {
        Ok(f) => f,
        Err(e) => {
            return Some(format!(
                "plot files of a loaded model refused only at run: {e}"
            ))
        }
    };
    let mut seen: Vec<String> = Vec::new();
    for (k, f) in files.iter().enumerate() {
        if let Some(why) = plot_file_violation(f, &seen) {
            return Some(why);
        }
        if let Some(given) = plots.get(k).and_then(|p| p.file.as_ref()) {
            if given != f {
                return Some(format!("plot file {given:?} written as {f:?}"));
            }
        }
        seen.push(f.to_lowercase());
    }
    // (d) The run it asks for is bounded: steps and recorded samples (the limits' own figures,
    // recomputed here from the options as loaded, trains' passage time included).
    let o = &sim.model().options;
    let span = o.end_time - o.start_time;
    let steps = span / o.step;
    if steps.is_nan() || steps > guideway::limits::MAX_STEPS {
        return Some(format!(
            "run of {steps:e} steps accepted (end_time {:e}, step {:e})",
            o.end_time, o.step
        ));
    }
    let interval = sim.model().outputs.interval.unwrap_or(o.step).max(o.step);
    let bytes = (span / interval + 1.0) * (sim.channels().len() as f64 + 1.0) * 8.0;
    if bytes.is_nan() || bytes > guideway::limits::MAX_OUTPUT_BYTES {
        return Some(format!(
            "recording of {bytes:e} bytes accepted (interval {interval:e}, {} channels)",
            sim.channels().len()
        ));
    }
    if let Some(d) = duplicate(sim.channels().iter().map(|c| c.name.as_str())) {
        return Some(format!("channel name {d:?} used twice"));
    }
    let Ok(md) = guideway::fmu::description::ModelDescription::new(
        sim.title(),
        "{00000000-0000-0000-0000-000000000000}",
        "fuzz",
        sim.units(),
        sim.variables(),
        sim.experiment(),
    ) else {
        return None;
    };
    let xml = md.to_xml();
    let back: fmi_schema::fmi2::Fmi2ModelDescription = match fmi_schema::deserialize(&xml) {
        Ok(b) => b,
        Err(e) => return Some(format!("modelDescription.xml does not parse: {e}")),
    };
    let clean = |s: &str| -> String {
        s.chars()
            .map(|c| if is_xml_char(c) { c } else { '\u{FFFD}' })
            .collect()
    };
    // An empty title gives the model identifier (FMI: modelName is required).
    let want = if sim.title().is_empty() {
        "fuzz".to_string()
    } else {
        clean(sim.title())
    };
    if back.model_name != want {
        return Some(format!(
            "modelDescription.xml modelName {:?}, title {:?}",
            back.model_name,
            sim.title()
        ));
    }
    let vars = &back.model_variables.variables;
    if vars.len() != sim.variables().len() {
        return Some(format!(
            "modelDescription.xml has {} variables, the model {}",
            vars.len(),
            sim.variables().len()
        ));
    }
    for (x, v) in vars.iter().zip(sim.variables()) {
        let d = x.description.clone().unwrap_or_default();
        if x.name != clean(&v.name) || d != clean(&v.description) {
            return Some(format!(
                "modelDescription.xml variable {:?} ({d:?}), model {:?} ({:?})",
                x.name, v.name, v.description
            ));
        }
    }
    None
}

/// Why plot file `f` (one of [`guideway::model::plots::plot_files`]) is unsafe to write into an output
/// folder that already gets `seen` (lower-case) plots, if it is: it must be one plain name inside
/// the folder (resolved lexically: exactly one normal path component), not hidden, no control
/// characters, at most 255 bytes, none of [`OWN_FILES`] and not already written, ignoring case.
pub fn plot_file_violation(f: &str, seen: &[String]) -> Option<String> {
    use std::path::Component;
    let out = Path::new("/fuzz-out");
    let joined = out.join(f);
    let inside = joined.strip_prefix(out).ok().is_some_and(|rest| {
        let c: Vec<_> = rest.components().collect();
        c.len() == 1 && matches!(c[0], Component::Normal(_))
    });
    if !inside || f.contains(['/', '\\']) {
        return Some(format!(
            "plot file {f:?} resolves outside the output folder"
        ));
    }
    if f.starts_with('.') || f.chars().any(char::is_control) || f.len() > 255 {
        return Some(format!(
            "plot file {f:?} is hidden, has control characters or is too long"
        ));
    }
    let lower = f.to_lowercase();
    if OWN_FILES.contains(&lower.as_str()) {
        return Some(format!("plot file {f:?} is one of the program's own files"));
    }
    if seen.contains(&lower) {
        return Some(format!("plot file {f:?} written twice"));
    }
    None
}

/// A name that occurs twice.
pub fn duplicate<'a>(names: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let mut v: Vec<&str> = names.collect();
    v.sort_unstable();
    v.windows(2).find(|w| w[0] == w[1]).map(|w| w[0])
}

/// XML 1.0 section 2.2 `Char`, written out here (not the program's own test of it).
pub fn is_xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}' | '\u{10000}'..)
}

/// A refusal must name the file label and, for model errors, a JSON path (`$...`) or a text
/// position (`line L, column C`) and a non-empty message.
pub fn judge_error(e: &Error) -> Outcome {
    let shown = e.to_string();
    if !shown.contains(LABEL) {
        return Outcome::BadError {
            message: format!("error does not name the file: {shown}"),
        };
    }
    if let Error::Model(m) = e {
        if !(m.path.starts_with('$') || m.path.starts_with("line ")) {
            return Outcome::BadError {
                message: format!(
                    "path \"{}\" is neither a JSON path nor a line: {shown}",
                    m.path
                ),
            };
        }
        if m.message.trim().is_empty() {
            return Outcome::BadError {
                message: format!("empty message: {shown}"),
            };
        }
    }
    Outcome::Error
}

/// Is this violation one of [`KNOWN`]?
pub fn known(o: &Outcome) -> Option<&'static str> {
    let (Outcome::Panic { message, .. }
    | Outcome::BadError { message }
    | Outcome::NaN { message }
    | Outcome::Hang { message }) = o
    else {
        return None;
    };
    KNOWN.iter().find(|(m, _)| message.contains(m)).map(|k| k.1)
}

// ---------------------------------------------------------------------------------------------
// Generators and mutators.

/// Numbers that break arithmetic: JSON has no NaN, so extremes, subnormals and huge integers.
const EXTREME: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1",
    "2",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e-320",
    "5e-324",
    "-5e-324",
    "1e-300",
    "1e20",
    "-1e20",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775808",
    "9007199254740993",
    "4294967296",
    "1e400",
    "-1e400",
    "123456789012345678901234567890",
    "0.5",
    "1e-9",
    "3",
    "4096",
    "1e-3",
    "1e-12",
    "1e9",
];

/// Strings that names and references are checked against; [`string`] adds every element type of
/// the library's registry.
const STRINGS: &[&str] = &[
    "",
    "no_such_name",
    "all",
    ".",
    "a.b.c",
    "body.",
    ".z",
    "body.z",
    "body.vel",
    "q0",
    "q1",
    "x",
    "y",
    "z",
    "rx",
    "ry",
    "rz",
    "vel",
    "acc",
    "jerk",
    "1abc",
    "with space",
    "ünïcödé",
    "\u{0}",
    "../../etc/passwd",
    "/dev/null",
    "nonexistent.csv",
    "$",
    "$.",
    "$.elements[0].k",
    "elements.x.k",
    "[0]",
    "elements[999].k",
    "options.speed",
    "options",
    "midspan",
    "rk4",
    "euler",
    "static",
    "zero",
    "values",
    "file",
    "SI",
    "lbf-in-s",
    "sine",
    "step",
    "ramp",
    "constant",
    "table",
    "sine_t",
    "sine_x",
    "table_t",
    "table_x",
    "bump",
    "input",
    "linear",
    "prescribed",
    "guideway",
    "force",
    "actuator",
    "displacement",
    "roughness",
    "trapezoid",
    "abm",
    "newmark",
    "nordsieck",
    "generalized_alpha",
    "dormand_prince",
    "psd",
    "iso8608",
];

/// One of [`STRINGS`] or an element type from `guideway::elements::REGISTRY` (so that a new
/// element is fuzzed without editing this file), uniformly.
fn string(rng: &mut Rng) -> &'static str {
    let registry = guideway::elements::REGISTRY;
    let k = rng.below(STRINGS.len() + registry.len());
    match STRINGS.get(k) {
        Some(s) => s,
        None => registry[k - STRINGS.len()].0,
    }
}

/// Integrator settings to switch a seed to, valid and not (every method meets every model).
fn integrator(rng: &mut Rng) -> Value {
    let order = *rng.pick(&[0i64, 1, 2, 3, 4, 5, 6, 12, -1, 1000]);
    let x = number(rng.pick::<&str>(EXTREME));
    match rng.below(12) {
        0 => json!({"method": "euler"}),
        1 => json!({"method": "rk4"}),
        2 => json!({"method": "trapezoid"}),
        3 => json!({"method": "abm", "order": order}),
        4 => json!({"method": "nordsieck", "order": order}),
        5 => json!({"method": "newmark"}),
        6 => json!({"method": "newmark", "gamma": x, "beta": 0.25}),
        7 => json!({"method": "generalized_alpha", "rho_inf": x}),
        8 => json!({"method": "generalized_alpha"}),
        9 => json!({"method": "dormand_prince"}),
        10 => {
            json!({"method": "dormand_prince", "rtol": x, "atol": 1e-9, "h_min": number(rng.pick::<&str>(EXTREME))})
        }
        _ => json!({"method": string(rng).to_string()}),
    }
}

/// A path into a JSON value.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Idx(usize),
}

fn all_paths(v: &Value, cur: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    out.push(cur.clone());
    match v {
        Value::Object(m) => {
            for (k, c) in m {
                cur.push(Step::Key(k.clone()));
                all_paths(c, cur, out);
                cur.pop();
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                cur.push(Step::Idx(i));
                all_paths(c, cur, out);
                cur.pop();
            }
        }
        _ => {}
    }
}

fn at_mut<'a>(v: &'a mut Value, path: &[Step]) -> Option<&'a mut Value> {
    let mut cur = v;
    for s in path {
        cur = match (s, cur) {
            (Step::Key(k), Value::Object(m)) => m.get_mut(k)?,
            (Step::Idx(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

fn strings_in(v: &Value, out: &mut Vec<String>) {
    match v {
        Value::String(s) => out.push(s.clone()),
        Value::Array(a) => a.iter().for_each(|c| strings_in(c, out)),
        Value::Object(m) => {
            for (k, c) in m {
                out.push(k.clone());
                strings_in(c, out);
            }
        }
        _ => {}
    }
}

fn number(text: &str) -> Value {
    // Out-of-range literals (1e400) are not representable in a Value: keep them for the text stage
    // by returning a marker string the caller splices in unquoted.
    serde_json::from_str::<Value>(text)
        .unwrap_or_else(|_| Value::String(format!("\u{1}RAW{text}\u{1}")))
}

/// A random JSON value, `depth` levels at most.
pub fn arbitrary_value(rng: &mut Rng, depth: usize) -> Value {
    let k = if depth == 0 {
        rng.below(5)
    } else {
        rng.below(7)
    };
    match k {
        0 => Value::Null,
        1 => Value::Bool(rng.chance(0.5)),
        2 => number(rng.pick::<&str>(EXTREME)),
        3 => Number::from_f64((rng.next_u64() as i64 as f64) / 1e6)
            .map(Value::Number)
            .unwrap_or(Value::Null),
        4 => Value::String(string(rng).to_string()),
        5 => Value::Array(
            (0..rng.below(5))
                .map(|_| arbitrary_value(rng, depth - 1))
                .collect(),
        ),
        _ => {
            let keys = [
                "units",
                "nodes",
                "elements",
                "type",
                "name",
                "node",
                "modes",
                "components",
                "options",
                "step",
                "end_time",
                "k",
                "mass",
            ];
            let mut m = Map::new();
            for _ in 0..rng.below(6) {
                let key = if rng.chance(0.7) {
                    rng.pick(&keys).to_string()
                } else {
                    string(rng).to_string()
                };
                m.insert(key, arbitrary_value(rng, depth - 1));
            }
            Value::Object(m)
        }
    }
}

/// Random bytes biased towards JSON's own characters.
pub fn arbitrary_bytes(rng: &mut Rng) -> Vec<u8> {
    let n = rng.below(200);
    let alphabet = b"{}[]\":,.-+0123456789eEtruefalsn \n\\/u";
    (0..n)
        .map(|_| {
            if rng.chance(0.7) {
                *rng.pick(alphabet)
            } else {
                (rng.next_u64() & 0xff) as u8
            }
        })
        .collect()
}

/// Apply one structure-aware mutation to `v`; `donor` lends subtrees and names.
fn mutate_tree(rng: &mut Rng, v: &mut Value, donor: &Value, names: &[String]) -> &'static str {
    let path = random_path(rng, v);
    let op = rng.below(17);
    if op == 16 {
        if let Some(m) = v.as_object_mut() {
            let opts = m.entry("options").or_insert_with(|| json!({}));
            if let Some(o) = opts.as_object_mut() {
                o.insert("integrator".into(), integrator(rng));
            }
        }
        return "switch integrator";
    }
    let Some(slot) = at_mut(v, &path) else {
        return "none";
    };
    match op {
        0..=3 => to_extreme(rng, slot),
        4 => {
            if let Some(x) = slot.as_f64() {
                let f = [-1.0, 10.0, 0.1, 1e6, 1e-6, -1e-3][rng.below(6)];
                *slot = Number::from_f64(x * f)
                    .map(Value::Number)
                    .unwrap_or(Value::Null);
            }
            "number scale"
        }
        5..=6 => {
            // A string to an unknown name, or to another name of this model (cross-references).
            *slot = Value::String(if rng.chance(0.5) && !names.is_empty() {
                rng.pick(names).clone()
            } else {
                string(rng).to_string()
            });
            "string name"
        }
        7 => delete_at(v, &path),
        8 => duplicate_or_swap(rng, v, &path),
        9 => {
            // Change the type.
            *slot = match rng.below(6) {
                0 => Value::Null,
                1 => Value::String("1.0".into()),
                2 => Value::Array(vec![slot.clone()]),
                3 => json!({"value": slot.clone()}),
                4 => Value::Bool(true),
                _ => json!(1),
            };
            "type change"
        }
        10 => {
            // Empty a container.
            match slot {
                Value::Array(a) => a.clear(),
                Value::Object(m) => m.clear(),
                _ => *slot = Value::Array(vec![]),
            }
            "empty"
        }
        11 => nest_deep(rng, slot),
        12 => {
            // An unknown key, or a known key in the wrong place.
            if let Value::Object(m) = slot {
                let key = if rng.chance(0.5) && !names.is_empty() {
                    rng.pick(names).clone()
                } else {
                    "no_such_key".to_string()
                };
                m.insert(key, arbitrary_value(rng, 2));
            }
            "insert key"
        }
        13 => {
            // Splice a subtree from the donor (another seed or this one).
            let p = random_path(rng, donor);
            if let Some(sub) = at(donor, &p) {
                *slot = sub.clone();
            }
            "splice"
        }
        14 => {
            *slot = arbitrary_value(rng, 3);
            "arbitrary subtree"
        }
        _ => swap_keys(rng, slot),
    }
}

/// [`mutate_tree`]: a number to an extreme (or any scalar, if the slot is not a number).
fn to_extreme(rng: &mut Rng, slot: &mut Value) -> &'static str {
    if slot.is_number() || rng.chance(0.3) {
        *slot = number(rng.pick::<&str>(EXTREME));
        "number extreme"
    } else if let Some(n) = find_number(rng, slot) {
        *n = number(rng.pick::<&str>(EXTREME));
        "nested number extreme"
    } else {
        *slot = number(rng.pick::<&str>(EXTREME));
        "to number"
    }
}

/// [`mutate_tree`]: delete the key or item at `path`.
fn delete_at(v: &mut Value, path: &[Step]) -> &'static str {
    if let Some((last, parent)) = path.split_last() {
        if let Some(p) = at_mut(v, parent) {
            match (p, last) {
                (Value::Object(m), Step::Key(k)) => {
                    m.remove(k);
                }
                (Value::Array(a), Step::Idx(i)) => {
                    a.remove(*i);
                }
                _ => {}
            }
        }
    }
    "delete"
}

/// [`mutate_tree`]: duplicate an array item (duplicate names, double constraints), or swap two;
/// when `path` is not an array, duplicate an item of its parent array.
fn duplicate_or_swap(rng: &mut Rng, v: &mut Value, path: &[Step]) -> &'static str {
    if let Some(Value::Array(a)) = at_mut(v, path) {
        if !a.is_empty() {
            let i = rng.below(a.len());
            if rng.chance(0.5) {
                let item = a[i].clone();
                let j = rng.below(a.len() + 1);
                a.insert(j, item);
            } else {
                let j = rng.below(a.len());
                a.swap(i, j);
            }
        }
    } else if let Some((_, parent)) = path.split_last() {
        if let Some(Value::Array(a)) = at_mut(v, parent) {
            if !a.is_empty() {
                let i = rng.below(a.len());
                let item = a[i].clone();
                a.push(item);
            }
        }
    }
    "duplicate or swap"
}

/// [`mutate_tree`]: deep nesting, below and above serde_json's recursion limit of 128.
fn nest_deep(rng: &mut Rng, slot: &mut Value) -> &'static str {
    let depth = if rng.chance(0.5) {
        rng.below(20) + 1
    } else {
        rng.below(300) + 1
    };
    let mut inner = slot.clone();
    for _ in 0..depth {
        inner = if rng.chance(0.5) {
            Value::Array(vec![inner])
        } else {
            json!({"a": inner})
        };
    }
    *slot = inner;
    "deep nesting"
}

/// [`mutate_tree`]: swap two siblings' values in an object (e.g. a <-> b ends, k <-> c).
fn swap_keys(rng: &mut Rng, slot: &mut Value) -> &'static str {
    if let Value::Object(m) = slot {
        let keys: Vec<String> = m.keys().cloned().collect();
        if keys.len() >= 2 {
            let (a, b) = (rng.pick(&keys).clone(), rng.pick(&keys).clone());
            let va = m.get(&a).cloned().unwrap_or(Value::Null);
            let vb = m.get(&b).cloned().unwrap_or(Value::Null);
            m.insert(a, vb);
            m.insert(b, va);
        }
    }
    "swap keys"
}

fn find_number<'a>(rng: &mut Rng, v: &'a mut Value) -> Option<&'a mut Value> {
    for _ in 0..8 {
        let p = random_path(rng, v);
        if at(v, &p).is_some_and(Value::is_number) {
            return at_mut(v, &p);
        }
    }
    None
}

/// A random node: walk down from the root, stopping at a container with probability 1/5 and
/// always at a leaf (no enumeration of the tree: cases stay cheap on big models).
fn random_path(rng: &mut Rng, v: &Value) -> Vec<Step> {
    let mut path = Vec::new();
    let mut cur = v;
    loop {
        let stop = if path.is_empty() {
            rng.chance(0.02)
        } else {
            rng.chance(0.2)
        };
        match cur {
            Value::Object(m) if !m.is_empty() && !stop => {
                let i = rng.below(m.len());
                let Some((k, c)) = m.iter().nth(i) else { break };
                path.push(Step::Key(k.clone()));
                cur = c;
            }
            Value::Array(a) if !a.is_empty() && !stop => {
                let i = rng.below(a.len());
                path.push(Step::Idx(i));
                cur = &a[i];
            }
            _ => break,
        }
    }
    path
}

fn at<'a>(v: &'a Value, path: &[Step]) -> Option<&'a Value> {
    let mut cur = v;
    for s in path {
        cur = match (s, cur) {
            (Step::Key(k), Value::Object(m)) => m.get(k)?,
            (Step::Idx(i), Value::Array(a)) => a.get(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// Serialize, turning the raw-number markers into unquoted literals (1e400 and friends).
pub fn to_text(v: &Value, pretty: bool) -> String {
    let s = if pretty {
        serde_json::to_string_pretty(v)
    } else {
        serde_json::to_string(v)
    }
    .unwrap_or_default();
    if !s.contains("\\u0001RAW") {
        return s;
    }
    let mut out = String::with_capacity(s.len());
    let mut rest = s.as_str();
    while let Some(i) = rest.find("\"\\u0001RAW") {
        out.push_str(&rest[..i]);
        let after = &rest[i + 10..];
        match after.find("\\u0001\"") {
            Some(j) => {
                out.push_str(&after[..j]);
                rest = &after[j + 7..];
            }
            None => {
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// Text-level damage: truncation, byte flips, inserted tokens, cut or doubled ranges.
fn mutate_text(rng: &mut Rng, text: &str) -> String {
    let mut b = text.as_bytes().to_vec();
    if b.is_empty() {
        return String::new();
    }
    match rng.below(6) {
        0 => b.truncate(rng.below(b.len())),
        1 => {
            for _ in 0..rng.below(8) + 1 {
                let i = rng.below(b.len());
                b[i] ^= 1 << rng.below(8);
            }
        }
        2 => {
            let tok: &[&str] = &[
                "NaN",
                "Infinity",
                "-Infinity",
                "1e999",
                "-",
                "\\u0000",
                "\"\\ud800\"",
                ",",
                "]",
                "}",
                "{",
                "[",
                "null",
                "\"",
                "\u{feff}",
                "//",
                "0x10",
            ];
            let i = rng.below(b.len() + 1);
            let t = rng.pick(tok).as_bytes().to_vec();
            b.splice(i..i, t);
        }
        3 => {
            let i = rng.below(b.len());
            let j = (i + rng.below(64) + 1).min(b.len());
            b.drain(i..j);
        }
        4 => {
            let i = rng.below(b.len());
            let j = (i + rng.below(64) + 1).min(b.len());
            let piece = b[i..j].to_vec();
            let k = rng.below(b.len() + 1);
            b.splice(k..k, piece);
        }
        _ => {
            let i = rng.below(b.len());
            b[i] = (rng.next_u64() & 0xff) as u8;
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// One generated case.
#[derive(Debug, Clone)]
pub struct Case {
    pub text: String,
    pub base_dir: PathBuf,
    /// Drive the integrator if the model loads.
    pub run: bool,
    /// How it was made (seed and mutations), for the report.
    pub how: String,
    /// The attack class ([`CLASSES`]) of a targeted case.
    pub class: Option<&'static str>,
}

/// Make case `i` of a run. Mix: 4 % arbitrary bytes, 4 % arbitrary JSON values, 12 % text
/// damage of a (possibly mutated) seed, 67 % one to four tree mutations of a seed, 13 % one
/// targeted [`attack`]. 15 % of the
/// cases drive the integrator when they load.
pub fn make_case(rng: &mut Rng, seeds: &[Seed], repo: &Path) -> Case {
    let run = rng.chance(0.15);
    let r = rng.below(100);
    if r < 4 || seeds.is_empty() {
        let b = arbitrary_bytes(rng);
        return Case {
            text: String::from_utf8_lossy(&b).into_owned(),
            base_dir: repo.to_path_buf(),
            run,
            how: "bytes".into(),
            class: None,
        };
    }
    if r < 8 {
        let mut v = arbitrary_value(rng, 4);
        if rng.chance(0.5) {
            // Near-models: right top-level shape, arbitrary contents.
            let mut m = Map::new();
            m.insert("units".into(), json!("SI"));
            m.insert("nodes".into(), json!([{"name": "n", "components": ["z"]}]));
            if let Value::Object(extra) = v {
                m.extend(extra);
            }
            v = Value::Object(m);
        }
        return Case {
            text: to_text(&v, false),
            base_dir: repo.to_path_buf(),
            run,
            how: "json value".into(),
            class: None,
        };
    }
    let seed = rng.pick(seeds);
    let other = rng.pick(seeds);
    let donor = &other.value;
    let names = if rng.chance(0.7) {
        &seed.names
    } else {
        &other.names
    };
    let mut v = seed.value.clone();
    let mut how = seed.name.clone();
    if r >= 87 {
        let (class, what) = attack(rng, &mut v);
        how.push_str(&format!(" / {class}: {what}"));
        return Case {
            text: to_text(&v, false),
            base_dir: seed.base_dir.clone(),
            run,
            how,
            class: Some(class),
        };
    }
    let n = if r < 20 {
        rng.below(2)
    } else {
        rng.below(4) + 1
    };
    for _ in 0..n {
        how.push_str(" / ");
        how.push_str(mutate_tree(rng, &mut v, donor, names));
    }
    // Pretty text sometimes, so that truncation and flips land at every kind of place.
    let mut text = to_text(&v, rng.chance(0.2));
    if r < 20 {
        text = mutate_text(rng, &text);
        how.push_str(" / text");
    }
    Case {
        text,
        base_dir: seed.base_dir.clone(),
        run,
        how,
        class: None,
    }
}

// ---------------------------------------------------------------------------------------------
// Minimization.

/// Shrink a violating input while it keeps the same signature: tree reduction for JSON (delete
/// keys and items, hoist children, simplify scalars), then chunk deletion for text.
pub fn minimize(
    text: &str,
    base_dir: &Path,
    run: bool,
    limits: Limits,
    slot: &PanicSlot,
    budget: usize,
) -> String {
    let target = check_case(text, base_dir, run, limits, slot).signature();
    let Some(target) = target else {
        return text.to_string();
    };
    let mut tries = 0usize;
    let same = |t: &str, tries: &mut usize| {
        *tries += 1;
        check_case(t, base_dir, run, limits, slot)
            .signature()
            .as_deref()
            == Some(target.as_str())
    };
    if let Ok(mut v) = serde_json::from_str::<Value>(text) {
        // Passes over the tree, last node first: deleting a node shifts only its later
        // siblings, which a reverse pre-order walk has already visited.
        let mut progress = true;
        while progress && tries < budget {
            progress = false;
            let mut paths = Vec::new();
            all_paths(&v, &mut Vec::new(), &mut paths);
            for p in paths.iter().skip(1).rev() {
                if tries >= budget {
                    break;
                }
                let mut cand = v.clone();
                let Some((last, parent)) = p.split_last() else {
                    continue;
                };
                match (at_mut(&mut cand, parent), last) {
                    (Some(Value::Object(m)), Step::Key(k)) => {
                        if m.remove(k).is_none() {
                            continue;
                        }
                    }
                    (Some(Value::Array(a)), Step::Idx(i)) if *i < a.len() => {
                        a.remove(*i);
                    }
                    _ => continue,
                }
                if same(&to_text(&cand, false), &mut tries) {
                    v = cand;
                    progress = true;
                }
            }
        }
        return to_text(&v, false);
    }
    // Not JSON: delete chunks, halving their size.
    let mut cur: Vec<char> = text.chars().collect();
    let mut chunk = cur.len() / 2;
    while chunk >= 1 && tries < budget {
        let mut i = 0;
        let mut changed = false;
        while i < cur.len() && tries < budget {
            let j = (i + chunk).min(cur.len());
            let mut cand = cur.clone();
            cand.drain(i..j);
            let s: String = cand.iter().collect();
            if same(&s, &mut tries) {
                cur = cand;
                changed = true;
            } else {
                i += chunk;
            }
        }
        if !changed {
            chunk /= 2;
        }
    }
    cur.into_iter().collect()
}

// ---------------------------------------------------------------------------------------------
// A run.

/// A violation group: the first and the smallest input that showed it.
#[derive(Debug, Clone)]
pub struct Finding {
    pub signature: String,
    pub message: String,
    pub count: u64,
    pub known: Option<&'static str>,
    pub smallest: String,
    pub base_dir: PathBuf,
    pub run: bool,
    pub how: String,
}

/// Counters of a run.
#[derive(Debug, Clone, Default)]
pub struct Report {
    pub cases: u64,
    pub ok: u64,
    pub error: u64,
    pub ran: u64,
    pub run_errors: u64,
    pub panics: u64,
    pub other_violations: u64,
    /// Violations (panics or others) matching [`KNOWN`].
    pub known: u64,
    /// Targeted cases per attack class, and how many of them loaded.
    pub classes: BTreeMap<&'static str, (u64, u64)>,
    pub findings: BTreeMap<String, Finding>,
    pub elapsed: Duration,
    /// Time spent making cases (the rest is the library's and the checks').
    pub generating: Duration,
}

impl Report {
    /// Violations not in [`KNOWN`].
    pub fn new_violations(&self) -> u64 {
        self.panics + self.other_violations - self.known
    }
    pub fn cases_per_second(&self) -> f64 {
        self.cases as f64 / self.elapsed.as_secs_f64().max(1e-9)
    }
    pub fn summary(&self, seed: u64) -> String {
        format!(
            "fuzz_model: seed {seed}: {} cases in {:.1} s ({:.0} cases/s; {:.0} % of the time making cases): ok {} (integrated {}, {} of them with a run error), error {}, panic {}, other violations {} ({} of all violations known)",
            self.cases,
            self.elapsed.as_secs_f64(),
            self.cases_per_second(),
            100.0 * self.generating.as_secs_f64() / self.elapsed.as_secs_f64().max(1e-9),
            self.ok,
            self.ran,
            self.run_errors,
            self.error,
            self.panics,
            self.other_violations,
            self.known
        ) + &self
            .classes
            .iter()
            .map(|(c, (n, ok))| format!("; {c} {n} ({ok} loaded)"))
            .collect::<String>()
    }
}

/// Heartbeat for the hang watchdog: the case counter and the current input.
#[derive(Debug, Clone, Default)]
pub struct Heartbeat {
    pub counter: Arc<AtomicU64>,
    pub current: Arc<Mutex<(String, String)>>,
}

/// Spawn a watchdog: if no case finishes within `limit`, print the stuck input (and write it to
/// `dump` when given) and end the process with status 3.
pub fn watchdog(hb: &Heartbeat, limit: Duration, dump: Option<PathBuf>) {
    let hb = hb.clone();
    std::thread::spawn(move || {
        let mut last = hb.counter.load(Ordering::Relaxed);
        let mut since = Instant::now();
        loop {
            std::thread::sleep(Duration::from_millis(250));
            let now = hb.counter.load(Ordering::Relaxed);
            if now != last {
                last = now;
                since = Instant::now();
            } else if since.elapsed() > limit {
                let (how, text) = hb.current.lock().map(|g| g.clone()).unwrap_or_default();
                eprintln!("fuzz_model: HANG: case {now} did not finish within {limit:?} ({how}); input:\n{}", text.chars().take(20_000).collect::<String>());
                if let Some(d) = &dump {
                    let _ = std::fs::write(d, &text);
                    eprintln!("fuzz_model: input written to {}", d.display());
                }
                std::process::exit(3);
            }
        }
    });
}

/// Run `n` cases from `seed` (call on a [`WORKER`] thread). `progress` is called every
/// `every` cases with the report so far.
pub fn run(
    n: u64,
    seed: u64,
    repo: &Path,
    seeds: &[Seed],
    slot: &PanicSlot,
    hb: &Heartbeat,
    mut progress: impl FnMut(&Report),
) -> Report {
    let mut rng = Rng::new(seed);
    let limits = Limits::default();
    let mut rep = Report::default();
    let start = Instant::now();
    for i in 0..n {
        let t0 = Instant::now();
        let case = make_case(&mut rng, seeds, repo);
        rep.generating += t0.elapsed();
        if let Ok(mut g) = hb.current.lock() {
            g.0.clone_from(&case.how);
            g.1.clone_from(&case.text);
        }
        rep.cases += 1;
        let o = check_case(&case.text, &case.base_dir, case.run, limits, slot);
        hb.counter.fetch_add(1, Ordering::Relaxed);
        if let Some(c) = case.class {
            let e = rep.classes.entry(c).or_default();
            e.0 += 1;
            e.1 += matches!(o, Outcome::Ok { .. }) as u64;
        }
        match &o {
            Outcome::Ok { ran, run_error } => {
                rep.ok += 1;
                rep.ran += *ran as u64;
                rep.run_errors += *run_error as u64;
            }
            Outcome::Error => rep.error += 1,
            Outcome::Panic { .. } => rep.panics += 1,
            _ => rep.other_violations += 1,
        }
        if let Some(sig) = o.signature() {
            let k = known(&o);
            if k.is_some() {
                rep.known += 1;
            }
            let msg = match &o {
                Outcome::Panic { message, .. }
                | Outcome::BadError { message }
                | Outcome::NaN { message }
                | Outcome::Hang { message }
                | Outcome::Unsafe { message } => message.clone(),
                _ => String::new(),
            };
            // Non-panic violations have many causes behind one message: keep one per seed model.
            let key = match &o {
                Outcome::Panic { .. } => sig.clone(),
                _ => format!("{sig} [{}]", case.how.split(" / ").next().unwrap_or("")),
            };
            let f = rep.findings.entry(key).or_insert_with(|| Finding {
                signature: sig,
                message: msg,
                count: 0,
                known: k,
                smallest: case.text.clone(),
                base_dir: case.base_dir.clone(),
                run: case.run,
                how: case.how.clone(),
            });
            f.count += 1;
            if case.text.len() < f.smallest.len() {
                f.smallest.clone_from(&case.text);
                f.base_dir.clone_from(&case.base_dir);
                f.run = case.run;
                f.how.clone_from(&case.how);
            }
        }
        if (i + 1) % 10_000 == 0 {
            rep.elapsed = start.elapsed();
            progress(&rep);
        }
    }
    rep.elapsed = start.elapsed();
    rep
}

// ---------------------------------------------------------------------------------------------
// Targeted attacks (issue 11): output paths, giant sizes and run lengths, name collisions,
// XML-forbidden and hostile characters.

/// The attack classes, in the order [`Report::classes`] counts them.
pub const CLASSES: &[&str] = &[
    "output path",
    "giant size",
    "name collision",
    "hostile chars",
];

/// Files the program itself writes into an output folder (`guideway run`: results.csv,
/// summary.txt; `guideway sweep`: cases.csv, summary.txt, journal.jsonl; and the metadata file
/// name the issue names): no plot may be one of them.
pub const OWN_FILES: &[&str] = &[
    "results.csv",
    "summary.txt",
    "results.meta.json",
    "cases.csv",
    "journal.jsonl",
];

/// Plot `file` values that try to leave the output folder or hit the program's own files.
const PLOT_FILES: &[&str] = &[
    "../x.svg",
    "/tmp/x.svg",
    "results.csv",
    "summary.txt",
    "results.meta.json",
    "RESULTS.CSV",
    "a/b.svg",
    "a\\b.svg",
    ".hidden.svg",
    "",
    ".svg",
    "..",
    "plot1.svg",
    "C:x.svg",
    "x\u{0}.svg",
    "x\n.svg",
    "ok.svg",
    "Body.SVG",
];

/// Hostile characters for titles, descriptions and names.
const HOSTILE: &[&str] = &[
    "\u{FFFE}",
    "\u{FFFF}",
    "\u{1}",
    "\u{0}",
    "\n",
    "\t",
    "\r",
    "<",
    "&",
    "]]>",
    "\"",
    "'",
    ",",
    "&amp;",
    "<![CDATA[",
    "\u{7f}",
    "\u{85}",
    "\u{D7FF}",
    "\u{10FFFF}",
];

fn hostile_string(rng: &mut Rng) -> String {
    let mut s = String::from(*rng.pick(&["a", "t", "", "x y"]));
    for _ in 0..rng.below(3) + 1 {
        s.push_str(rng.pick::<&str>(HOSTILE));
        if rng.chance(0.5) {
            s.push('b');
        }
    }
    s
}

fn obj<'a>(v: &'a mut Value, key: &str) -> &'a mut Map<String, Value> {
    if !v.get(key).is_some_and(Value::is_object) {
        v[key] = json!({});
    }
    v[key].as_object_mut().expect("just made an object")
}

fn arr<'a>(v: &'a mut Value, key: &str) -> &'a mut Vec<Value> {
    if !v.get(key).is_some_and(Value::is_array) {
        v[key] = json!([]);
    }
    v[key].as_array_mut().expect("just made an array")
}

fn names_of(v: &Value, key: &str) -> Vec<String> {
    v.get(key)
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .filter_map(|x| x.get("name").and_then(Value::as_str).map(str::to_string))
                .collect()
        })
        .unwrap_or_default()
}

/// A chain of `n` nodes with masses and springs (ground - n0 - n1 - ...), one z each.
pub fn chain(n: usize, initial: &str) -> Value {
    let mut nodes = Vec::with_capacity(n);
    let mut elements = Vec::with_capacity(2 * n);
    for i in 0..n {
        nodes.push(json!({"name": format!("n{i}"), "components": ["z"]}));
        elements.push(
            json!({"type": "mass", "name": format!("m{i}"), "node": format!("n{i}"), "mass": 1.0}),
        );
        let a = if i == 0 {
            json!({"type": "spring", "name": format!("k{i}"), "b": {"node": "n0"}, "direction": "z", "k": 1000.0})
        } else {
            json!({"type": "spring", "name": format!("k{i}"), "a": {"node": format!("n{}", i - 1)}, "b": {"node": format!("n{i}")}, "direction": "z", "k": 1000.0})
        };
        elements.push(a);
    }
    let mut m = json!({
        "title": "chain",
        "units": "SI",
        "nodes": nodes,
        "elements": elements,
        "options": {"step": 1e-3, "end_time": 0.01, "gravity": true},
        "outputs": {"interval": 1e-3, "channels": ["n0.z"]}
    });
    match initial {
        "static" => m["initial"] = json!({"type": "static"}),
        _ => m["options"]["integrator"] = json!({"method": "newmark"}),
    }
    m
}

/// One targeted attack on a copy of a seed; returns its class and a description.
pub fn attack(rng: &mut Rng, v: &mut Value) -> (&'static str, String) {
    let class = rng.below(CLASSES.len());
    match class {
        0 => attack_output_path(rng, v),
        1 => attack_giant_size(rng, v),
        2 => attack_name_collision(rng, v),
        _ => attack_hostile_chars(rng, v),
    }
}

/// [`attack`], output path: a plot file outside the folder, on its own files, too long, or absent.
fn attack_output_path(rng: &mut Rng, v: &mut Value) -> (&'static str, String) {
    let f: Value = match rng.below(10) {
        0 => Value::String("x".repeat(300) + ".svg"),
        1 => Value::String(format!("{}.svg", "a".repeat(251))),
        2 => Value::Null,
        _ => Value::String(rng.pick(PLOT_FILES).to_string()),
    };
    let ch = v
        .pointer("/outputs/channels/0")
        .and_then(Value::as_str)
        .filter(|c| *c != "all")
        .unwrap_or("time")
        .to_string();
    let title = if rng.chance(0.3) {
        "../../etc/x".to_string()
    } else {
        "p".to_string()
    };
    let outputs = obj(v, "outputs");
    let plots = outputs.entry("plots").or_insert_with(|| json!([]));
    if !plots.is_array() {
        *plots = json!([]);
    }
    let plots = plots.as_array_mut().expect("array");
    let mut p = json!({"title": title, "channels": [ch]});
    if !f.is_null() {
        p["file"] = f.clone();
    }
    if plots.is_empty() || rng.chance(0.4) {
        plots.push(p);
    } else {
        let i = rng.below(plots.len());
        if f.is_null() {
            if let Some(o) = plots[i].as_object_mut() {
                o.remove("file");
            }
        } else {
            plots[i]["file"] = f.clone();
        }
    }
    ("output path", format!("plot file {f}"))
}

/// [`attack`], giant size: huge run lengths, tiny steps and intervals, many modes, giant chains.
fn attack_giant_size(rng: &mut Rng, v: &mut Value) -> (&'static str, String) {
    // The 20,000-node chains take about a second each to build and load: rare in a run
    // (about 70 in 10^6 cases); `giant_chains_load_or_are_refused_quickly` always has them.
    let mut k = rng.below(9);
    if (6..=7).contains(&k) && !rng.chance(0.01) {
        k = 8;
    }
    let what = match k {
        0 => {
            obj(v, "options").insert("end_time".into(), json!(1e300));
            "end_time 1e300"
        }
        1 => {
            obj(v, "options").insert("step".into(), json!(1e-300));
            "step 1e-300"
        }
        2 => {
            obj(v, "outputs").insert("interval".into(), json!(5e-324));
            "interval 5e-324"
        }
        3 => {
            obj(v, "options").insert("speed".into(), json!(1e-9));
            if v.get("trains").is_none() {
                if let Some(g) = names_of(v, "guideways").first() {
                    v["trains"] = json!([{"name": "t", "guideway": g, "x0": 0.0, "train": {"type": "hslm", "id": 1}}]);
                }
            }
            "speed 1e-9"
        }
        4 => {
            let g = names_of(v, "guideways").first().cloned();
            let trains = arr(v, "trains");
            match (trains.first_mut(), g) {
                (Some(t), _) => t["until_clear"] = json!(1e300),
                (None, Some(g)) => trains.push(json!({"name": "t", "guideway": g, "x0": 0.0, "train": {"type": "hslm", "id": 1}, "until_clear": 1e300})),
                _ => {}
            }
            "until_clear 1e300"
        }
        5 => {
            let nodes = arr(v, "nodes");
            match nodes.iter_mut().find(|n| n.get("modes").is_some()) {
                Some(n) => n["modes"] = json!(100_000),
                None => nodes.push(json!({"name": "big", "modes": 100_000})),
            }
            "node with 10^5 modes"
        }
        6 => {
            *v = chain(20_000, "static");
            "20,000-node chain, static"
        }
        7 => {
            *v = chain(20_000, "newmark");
            "20,000-node chain, newmark"
        }
        _ => {
            obj(v, "options").insert("step".into(), json!(1e-12));
            obj(v, "options").insert("end_time".into(), json!(1e4));
            "1e16 steps"
        }
    };
    ("giant size", what.to_string())
}

/// [`attack`], name collision: one name for two things (nodes, elements, probes, meters, fmi inputs).
fn attack_name_collision(rng: &mut Rng, v: &mut Value) -> (&'static str, String) {
    let nodes = names_of(v, "nodes");
    let elems: Vec<(String, String)> = v
        .get("elements")
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .filter_map(|e| {
                    Some((
                        e.get("name")?.as_str()?.to_string(),
                        e.get("type")?.as_str()?.to_string(),
                    ))
                })
                .collect()
        })
        .unwrap_or_default();
    let what = match rng.below(5) {
        0 if !elems.is_empty() => {
            // A node named like an element, with a component like its channel suffix.
            let (name, _) = rng.pick(&elems).clone();
            let comp = *rng.pick(&["force", "z", "deflection", "g1"]);
            arr(v, "nodes").push(json!({"name": name, "components": [comp]}));
            format!("node {name} beside element {name}, component {comp}")
        }
        1 if !nodes.is_empty() => {
            let n = rng.pick(&nodes).clone();
            let g = names_of(v, "guideways")
                .first()
                .cloned()
                .unwrap_or("line".into());
            let outputs = obj(v, "outputs");
            let p = outputs.entry("probes").or_insert_with(|| json!([]));
            if let Some(p) = p.as_array_mut() {
                p.push(json!({"name": n, "guideway": g, "x": 1.0}));
            }
            format!("probe named like node {n}")
        }
        2 if !nodes.is_empty() => {
            let n = rng.pick(&nodes).clone();
            let outputs = obj(v, "outputs");
            let c = outputs.entry("comfort").or_insert_with(|| json!([]));
            if let Some(c) = c.as_array_mut() {
                c.push(json!({"name": n, "channel": format!("{n}.z.acc")}));
            }
            format!("meter named like node {n}")
        }
        3 if elems.len() >= 2 => {
            let (a, _) = elems[0].clone();
            let i = 1 + rng.below(elems.len() - 1);
            let els = arr(v, "elements");
            if let Some(e) = els.iter_mut().filter(|e| e.get("name").is_some()).nth(i) {
                e["name"] = json!(a);
            }
            format!("duplicate element name {a}")
        }
        _ => {
            // A name used by two kinds of thing (node / element / probe / meter / fmi).
            let all: Vec<String> = nodes
                .iter()
                .cloned()
                .chain(elems.iter().map(|e| e.0.clone()))
                .collect();
            let n = if all.is_empty() {
                "n".to_string()
            } else {
                rng.pick(&all).clone()
            };
            let fmi = obj(v, "fmi");
            let i = fmi.entry("inputs").or_insert_with(|| json!([]));
            if let Some(i) = i.as_array_mut() {
                i.push(json!({"type": "displacement", "name": n, "dof": format!("{n}.z")}));
            }
            format!("fmi input named {n}")
        }
    };
    ("name collision", what)
}

/// [`attack`], hostile chars: XML-forbidden and awkward characters in free text and names.
fn attack_hostile_chars(rng: &mut Rng, v: &mut Value) -> (&'static str, String) {
    let s = hostile_string(rng);
    // Titles and descriptions (free text) most often: those can load and reach the XML.
    let mut targets: Vec<Vec<Step>> = vec![vec![Step::Key("title".into())]];
    let mut paths = Vec::new();
    all_paths(v, &mut Vec::new(), &mut paths);
    let (free, names): (Vec<_>, Vec<_>) = paths
        .into_iter()
        .filter(|p| {
            matches!(p.last(), Some(Step::Key(k)) if k == "name" || k == "title" || k == "description")
        })
        .partition(|p| !matches!(p.last(), Some(Step::Key(k)) if k == "name"));
    targets.extend(free);
    let p = if rng.chance(0.6) || names.is_empty() {
        rng.pick(&targets).clone()
    } else {
        rng.pick(&names).clone()
    };
    let what = format!("{p:?} = {s:?}");
    if p.len() == 1 {
        if let Some(m) = v.as_object_mut() {
            m.insert("title".into(), Value::String(s));
        }
    } else if let Some(slot) = at_mut(v, &p) {
        *slot = Value::String(s);
    }
    // A description where the fmi section allows one, so the XML sees free text too.
    if rng.chance(0.3) {
        let d = hostile_string(rng);
        if let Some(ps) = v
            .pointer_mut("/fmi/parameters")
            .and_then(Value::as_array_mut)
        {
            if let Some(p) = ps.first_mut() {
                p["description"] = Value::String(d);
            }
        }
    }
    ("hostile chars", what)
}
