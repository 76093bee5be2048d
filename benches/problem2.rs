//! Problem 2 (37 DOFs, twin elevated beams): right-hand-side rate, a work-precision table of every
//! integrator at the full criterion (every channel a user reads within 1e-6 of its peak-to-peak
//! against scipy's converged run of the independent model, checked against guideway's own), the
//! cheapest setting of each method that meets it, and the paper's 24-DOF figure.
//!
//! `cargo bench --bench problem2 [-- --quick] [--reference REF.csv]`, or `-- --once METHOD_JSON
//! STEP T_END` for one timed run (scripts/bench interleaves those with the Python peers). Lines
//! starting with `RESULT ` are read by scripts/bench (key=value pairs).

mod common;

use common::{build, configure, examples_dir, max_abs_diff, median, problem2, BenchResult, Flags};
use guideway::integrators::{Dynamics, Stats};
use guideway::Simulation;
use serde_json::{json, Value};
use std::time::Instant;

/// The criterion (issue 13, item 1): every channel a user of problem 2 reads within this
/// fraction of its peak-to-peak over the run, against a converged reference.
const TARGET: f64 = 1e-6;
/// The channels judged: body heave and pitch, the guideway under each tire, the tire forces.
/// (Roll is left out: the load is symmetric, so body.rx is zero to rounding and has no
/// peak-to-peak to be relative to.)
const CHANNELS: [&str; 10] = [
    "body.z",
    "body.ry",
    "front_left_road.z",
    "front_right_road.z",
    "rear_left_road.z",
    "rear_right_road.z",
    "front_left_tire.force",
    "front_right_tire.force",
    "rear_left_tire.force",
    "rear_right_tire.force",
];
/// Output (and comparison) grid, s: problem 2's own 1 ms. Fixed steps are tried as GRID / k so
/// that each divides it (a shortened step would restart a multistep method at every sample).
const GRID: f64 = 1e-3;

/// Largest step of the adaptive methods in the work-precision search, s.
const ADAPTIVE_MAX_STEP: f64 = 0.05;

/// One run: the channels on the output grid, counters and the wall time of the time loop
/// (initial static equilibrium excluded: it is the same for every method).
struct Run {
    ch: Vec<Vec<f64>>,
    stats: Stats,
    wall: f64,
}

/// The converged solution the criterion is judged against, and each channel's peak-to-peak.
struct Reference {
    ch: Vec<Vec<f64>>,
    ptp: Vec<f64>,
    label: String,
}

impl Reference {
    fn new(ch: Vec<Vec<f64>>, label: String) -> Self {
        let ptp = ch
            .iter()
            .map(|c| {
                let (lo, hi) = c
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                        (l.min(x), h.max(x))
                    });
                hi - lo
            })
            .collect();
        Reference { ch, ptp, label }
    }

    /// The reference written by tests/reference/problem2.py (`time,` then channels by name) on
    /// the same grid; checks the times.
    fn from_csv(path: &str, n: usize) -> BenchResult<Self> {
        let text = std::fs::read_to_string(path)?;
        let mut lines = text.lines();
        let head: Vec<&str> = lines.next().ok_or("empty reference")?.split(',').collect();
        let cols: Vec<usize> = CHANNELS
            .iter()
            .map(|c| {
                head.iter()
                    .position(|h| h == c)
                    .ok_or(format!("{path}: no column {c}"))
            })
            .collect::<Result<_, _>>()?;
        let mut ch = vec![Vec::with_capacity(n); CHANNELS.len()];
        for (i, line) in lines.enumerate() {
            let f: Vec<f64> = line
                .split(',')
                .map(|x| x.parse::<f64>())
                .collect::<Result<_, _>>()?;
            if (f[0] - i as f64 * GRID).abs() > 1e-9 {
                return Err(
                    format!("{path}: row {i} at t = {}, not on the {GRID} s grid", f[0]).into(),
                );
            }
            for (k, &c) in cols.iter().enumerate() {
                ch[k].push(f[c]);
            }
        }
        if ch[0].len() != n {
            return Err(format!("{path}: {} rows, the run has {n}", ch[0].len()).into());
        }
        Ok(Reference::new(
            ch,
            format!("scipy DOP853 rtol 1e-12 ({path})"),
        ))
    }

    /// Each channel's max |difference| over the grid, relative to its peak-to-peak.
    fn errors(&self, r: &[Vec<f64>]) -> Vec<f64> {
        r.iter()
            .zip(&self.ch)
            .zip(&self.ptp)
            .map(|((a, b), p)| max_abs_diff(a, b) / p)
            .collect()
    }
}

/// Largest relative error and its channel.
fn worst(errs: &[f64]) -> (f64, &'static str) {
    errs.iter()
        .zip(CHANNELS)
        .fold((0.0, CHANNELS[0]), |w, (&e, c)| {
            if e > w.0 || e.is_nan() {
                (e, c)
            } else {
                w
            }
        })
}

/// Initialize, then advance over the output grid as `Simulation::run` does (same `t + dt`
/// arithmetic), sampling the channels at every point.
fn run(sim: &mut Simulation) -> BenchResult<Run> {
    let e = sim.experiment();
    sim.initialize(e.start_time)?;
    let dt = sim.output_interval();
    let n = ((e.stop_time - e.start_time) / dt - 1e-9).ceil().max(0.0) as u64;
    let mut ch = vec![Vec::with_capacity(n as usize + 1); CHANNELS.len()];
    let t0 = Instant::now();
    let mut push = |s: &[f64]| ch.iter_mut().zip(s).for_each(|(c, &x)| c.push(x));
    push(&sim.sample()?);
    let mut t = e.start_time;
    for _ in 0..n {
        let target = (t + dt).min(e.stop_time);
        sim.advance_to(target)?;
        t = target;
        push(&sim.sample()?);
    }
    let wall = t0.elapsed().as_secs_f64();
    Ok(Run {
        ch,
        stats: sim.stats(),
        wall,
    })
}

fn model_with(method: &Value, step: f64, t_end: f64) -> BenchResult<Value> {
    let mut m = problem2()?;
    configure(&mut m, method, step, t_end, &CHANNELS);
    m["outputs"]["interval"] = json!(GRID);
    Ok(m)
}

fn run_model(method: &Value, step: f64, t_end: f64) -> BenchResult<Run> {
    let m = model_with(method, step, t_end)?;
    let mut sim = build(&m, "problem2 (bench)")?;
    run(&mut sim)
}

/// A method under test: its name, its model-file configuration, and whether it is adaptive (then
/// the searched parameter is rtol, with atol = rtol * 1e-2 in and the step capped at
/// ADAPTIVE_MAX_STEP).
struct MethodCase {
    label: &'static str,
    json: Value,
    adaptive: bool,
}

fn methods() -> Vec<MethodCase> {
    let fixed = |label, json| MethodCase {
        label,
        json,
        adaptive: false,
    };
    let adaptive = |label, json| MethodCase {
        label,
        json,
        adaptive: true,
    };
    vec![
        fixed("euler", json!({"method": "euler"})),
        fixed("rk4", json!({"method": "rk4"})),
        fixed("abm4", json!({"method": "abm", "order": 4})),
        fixed("abm5", json!({"method": "abm", "order": 5})),
        fixed("nordsieck4", json!({"method": "nordsieck", "order": 4})),
        fixed("trapezoid", json!({"method": "trapezoid"})),
        fixed(
            "newmark",
            json!({"method": "newmark", "gamma": 0.5, "beta": 0.25}),
        ),
        fixed(
            "gen_alpha",
            json!({"method": "generalized_alpha", "rho_inf": 0.8}),
        ),
        adaptive("dp5", json!({"method": "dormand_prince"})),
        adaptive("dop853", json!({"method": "dop853"})),
    ]
}

/// The configuration of a case at parameter `p` (a step, or an rtol), and its step setting.
fn at(case: &MethodCase, p: f64) -> (Value, f64) {
    if case.adaptive {
        let mut j = case.json.clone();
        j["rtol"] = json!(p);
        j["atol"] = json!(p * 1e-2);
        // options.step is an adaptive method's largest step: far above what accuracy allows, so
        // that error control alone chooses it (with dense output the grid does not cap it).
        (j, ADAPTIVE_MAX_STEP)
    } else {
        (case.json.clone(), p)
    }
}

/// One row of the work-precision table: relative errors per channel, wall per simulated
/// second, counters.
struct Row {
    label: &'static str,
    param: f64,
    outcome: Result<(Vec<f64>, f64, Stats), String>,
}

fn probe(
    case: &MethodCase,
    p: f64,
    t_end: f64,
    reference: &Reference,
    rows: &mut Vec<Row>,
) -> Option<(bool, Stats)> {
    let (j, step) = at(case, p);
    let outcome = run_model(&j, step, t_end).map_err(|e| e.to_string());
    match &outcome {
        Ok(r) => {
            let errs = reference.errors(&r.ch);
            let ok = worst(&errs).0 <= TARGET;
            rows.push(Row {
                label: case.label,
                param: p,
                outcome: Ok((errs, r.wall / t_end, r.stats)),
            });
            Some((ok, r.stats))
        }
        Err(e) => {
            rows.push(Row {
                label: case.label,
                param: p,
                outcome: Err(e.lines().next().unwrap_or("").chars().take(60).collect()),
            });
            None
        }
    }
}

/// Largest step (loosest rtol) of a method meeting TARGET. Steps are tried as GRID / k for
/// k = 1, 2, 3, 4, 5, 6, 8, 10, 12, 15, ... (ratio <= 1.25 past k = 4), so that every step divides
/// the output grid: a shortened last step would change h and restart a multistep method or refactor
/// an implicit one at every output point. Rtols go down by sqrt(10) and are then bisected in log
/// space `refinements` times. Gives up when the next probe would cost more than `budget`
/// evaluations.
fn search(
    case: &MethodCase,
    t_end: f64,
    reference: &Reference,
    budget: u64,
    refinements: usize,
    rows: &mut Vec<Row>,
) -> Option<f64> {
    if case.adaptive {
        let factor = 10f64.sqrt();
        let mut p = 1e-1;
        let mut last_fail: Option<f64> = None;
        let mut evals = 0.0f64;
        while p >= 1e-13 {
            // The work grows like rtol^(-1/5) at most: one probe ahead costs at most 1.3 times more.
            if evals * 1.3 > budget as f64 {
                return None;
            }
            match probe(case, p, t_end, reference, rows) {
                Some((true, _)) => {
                    let mut good = p;
                    if let Some(mut bad) = last_fail {
                        for _ in 0..refinements {
                            let mid = (good * bad).sqrt();
                            match probe(case, mid, t_end, reference, rows) {
                                Some((true, _)) => good = mid,
                                _ => bad = mid,
                            }
                        }
                    }
                    return Some(good);
                }
                Some((false, st)) => evals = st.evaluations as f64,
                None => {}
            }
            last_fail = Some(p);
            p /= factor;
        }
        return None;
    }
    let mut k: u64 = 1;
    let mut evals_times_h = 0.0f64;
    while k <= 100_000 {
        let h = GRID / k as f64;
        if evals_times_h / h > budget as f64 {
            return None;
        }
        match probe(case, h, t_end, reference, rows) {
            Some((true, _)) => return Some(h),
            Some((false, st)) => evals_times_h = st.evaluations as f64 * h,
            None => {}
        }
        k = (k + 1).max((k as f64 * 1.25).round() as u64);
    }
    None
}

/// Right-hand-side evaluations per second at the initial (static) state: at one fixed time (the
/// constraint frame C(t) cached) and alternating between two times (C(t) rebuilt every call, as in
/// a Runge-Kutta step whose stages move in time).
fn rhs_rate(calls: usize, repeats: usize) -> BenchResult<(f64, f64, usize)> {
    let mut m = problem2()?;
    configure(&mut m, &json!({"method": "rk4"}), 2e-4, 3.0, &CHANNELS);
    let mut sim = build(&m, "problem2 (bench)")?;
    sim.initialize(0.0)?;
    let q = sim.state().q.clone();
    let v = sim.state().v.clone();
    // Two states alternating, so that System's memo of the last evaluation never answers.
    let q2: Vec<f64> = q.iter().map(|x| x + 1e-9).collect();
    let n = q.len();
    let mut a = vec![0.0; n];
    // A system of its own, built from the same model as the simulation builds its own (which is
    // not public API to mutate).
    let mut sys = guideway::system::System::build(
        sim.model(),
        sim.elements(),
        &examples_dir(),
        "problem2 (bench)",
    )?;
    let mut fixed = Vec::new();
    let mut moving = Vec::new();
    for _ in 0..repeats {
        let t0 = Instant::now();
        for k in 0..calls {
            let qk = if k % 2 == 0 { &q } else { &q2 };
            sys.accel(0.0, qk, &v, &mut a)?;
            std::hint::black_box(&a);
        }
        fixed.push(calls as f64 / t0.elapsed().as_secs_f64());
        let t0 = Instant::now();
        for k in 0..calls {
            let t = if k % 2 == 0 { 1e-4 } else { 2e-4 };
            sys.accel(t, &q, &v, &mut a)?;
            std::hint::black_box(&a);
        }
        moving.push(calls as f64 / t0.elapsed().as_secs_f64());
    }
    Ok((median(fixed), median(moving), n))
}

/// A 24-DOF model for the paper's figure: problem 2's vehicle (7 DOFs) plus a driver's seat
/// (1 DOF: 150 lb on a 4 Hz, 30 % damped mount) on twin beams of 2 spans with 4 modes each
/// (16 DOFs). Twin beams always carry an even number of modes, so the seat makes the count 24.
fn model_24dof(method: &Value, step: f64, t_end: f64) -> BenchResult<Value> {
    let mut m = model_with(method, step, t_end)?;
    let seat_mass = 150.0 / 386.088;
    let w = 2.0 * std::f64::consts::PI * 4.0;
    let k = seat_mass * w * w;
    let c = 2.0 * 0.3 * (k * seat_mass).sqrt();
    let keep = |name: &str| !name.contains("span3");
    let nodes = m["nodes"].as_array().cloned().unwrap_or_default();
    let mut nodes: Vec<Value> = nodes
        .into_iter()
        .filter(|n| keep(n["name"].as_str().unwrap_or("")))
        .map(|mut n| {
            if n.get("modes").is_some() {
                n["modes"] = json!(4);
            }
            n
        })
        .collect();
    nodes.push(json!({"name": "seat", "components": ["z"]}));
    m["nodes"] = Value::Array(nodes);
    let elements = m["elements"].as_array().cloned().unwrap_or_default();
    let mut elements: Vec<Value> = elements
        .into_iter()
        .filter(|e| keep(e["name"].as_str().unwrap_or("")))
        .collect();
    elements.push(json!({"type": "mass", "name": "seat_mass", "node": "seat", "mass": seat_mass}));
    elements.push(json!({
        "type": "spring", "name": "seat_mount",
        "a": {"node": "body", "offset": [40.0, 15.0, 0.0]}, "b": {"node": "seat"},
        "direction": "z", "k": k, "c": c
    }));
    m["elements"] = Value::Array(elements);
    for g in m["guideways"].as_array_mut().into_iter().flatten() {
        if let Some(spans) = g["spans"].as_array_mut() {
            spans.retain(|s| keep(s.as_str().unwrap_or("")));
        }
    }
    if let Some(o) = m.as_object_mut() {
        o.remove("fmi");
    }
    Ok(m)
}

fn print_rows(rows: &[Row]) {
    println!(
        "  {:<11} {:>9} {:>9} {:<22} {:>9} {:>9} {:>9} {:>11} {:>9} {:>8}  meets",
        "method",
        "h | rtol",
        "worst",
        "(channel)",
        "body.z",
        "road.z",
        "force",
        "wall/sim s",
        "evals",
        "steps"
    );
    for r in rows {
        match &r.outcome {
            Ok((errs, wall, st)) => {
                let (w, c) = worst(errs);
                let road = errs[2..6].iter().cloned().fold(0.0, f64::max);
                let force = errs[6..10].iter().cloned().fold(0.0, f64::max);
                println!(
                    "  {:<11} {:>9.3e} {:>9.2e} {:<22} {:>9.2e} {:>9.2e} {:>9.2e} {:>11.3e} {:>9} {:>8}  {}",
                    r.label,
                    r.param,
                    w,
                    c,
                    errs[0],
                    road,
                    force,
                    wall,
                    st.evaluations,
                    st.steps,
                    if w <= TARGET { "yes" } else { "no" }
                )
            }
            Err(e) => println!(
                "  {:<11} {:>9.3e} {:>9} {:<22} {:>9} {:>9} {:>9} {:>11} {:>9} {:>8}  failed: {}",
                r.label, r.param, "-", "", "-", "-", "-", "-", "-", "-", e
            ),
        }
    }
}

/// `--once METHOD_JSON STEP T_END [--reference REF.csv]`: one run of the time loop, for the interleaved timing and
/// the instruction counts of scripts/bench (tests/reference/compare.py): its wall time and
/// counters, nothing else.
fn once(args: &[String]) -> BenchResult<()> {
    let [method, step, t_end, ..] = args else {
        return Err("--once METHOD_JSON STEP T_END".into());
    };
    let method: Value = serde_json::from_str(method)?;
    let (step, t_end): (f64, f64) = (step.parse()?, t_end.parse()?);
    let r = run_model(&method, step, t_end)?;
    // `--reference REF.csv`: also the criterion's error (development aid, not timed).
    if let Some(path) = flag_value(args, "--reference") {
        let reference = Reference::from_csv(&path, r.ch[0].len())?;
        let e = reference.errors(&r.ch);
        let (k, worst) = e
            .iter()
            .enumerate()
            .fold((0, 0.0), |b, (k, &x)| if x > b.1 { (k, x) } else { b });
        println!(
            "RESULT once_error max_rel={worst:e} channel={}",
            CHANNELS[k]
        );
    }
    println!(
        "RESULT once wall_per_sim_s={:e} evals={} steps={} rejected={} restarts={} body_z_end={:e}",
        r.wall / t_end,
        r.stats.evaluations,
        r.stats.steps,
        r.stats.rejected,
        r.stats.restarts,
        r.ch[0].last().copied().unwrap_or(f64::NAN)
    );
    Ok(())
}

/// The value after flag `name`, if given.
fn flag_value(args: &[String], name: &str) -> Option<String> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1).cloned())
}

fn main() -> BenchResult<()> {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--once") {
        return once(&args[i + 1..]);
    }
    let flags = Flags::from_args();
    let (t_end, repeats, budget, refinements, calls) = if flags.quick {
        (1.0, 3, 4e5 as u64, 0, 50_000)
    } else {
        (3.0, 5, 1.5e6 as u64, 2, 200_000)
    };
    println!(
        "== Problem 2: 37 DOFs, twin 3-span beams, 60 mph, t = 0 .. {t_end} s, outputs every {} ms",
        GRID * 1e3
    );

    // 1a. Right-hand side.
    let (fixed, moving, n) = rhs_rate(calls, repeats)?;
    println!(
        "rhs (Dynamics::accel, {n} DOFs) at the static state: {:.3e} evaluations/s at one time \
         ({:.2} us each), {:.3e}/s alternating two times ({:.2} us each)",
        fixed,
        1e6 / fixed,
        moving,
        1e6 / moving
    );
    println!("RESULT rhs_per_s={fixed:.6e} rhs_moving_per_s={moving:.6e} ndof={n}");

    // 1b. Stability bound of each method at the highest frequency.
    let mut sim = build(
        &model_with(&json!({"method": "rk4"}), 2e-4, t_end)?,
        "problem2",
    )?;
    let w_max = sim.highest_frequency().unwrap_or(f64::NAN);
    println!(
        "highest frequency: {:.1} Hz (power iteration on da/dq at rest)",
        w_max / (2.0 * std::f64::consts::PI)
    );
    for case in methods() {
        let integ = case.json.clone();
        let mut m = model_with(&integ, 1e-4, t_end)?;
        m["options"]["integrator"] = integ;
        let s = build(&m, "problem2")?;
        match s.integrator().stability_limit() {
            Some(l) if l > 0.0 => println!(
                "  {:<11} explicit/conditionally stable: omega h <= {l:.3} -> h <= {:.3e} s",
                case.label,
                l / w_max
            ),
            Some(_) => println!(
                "  {:<11} amplifies undamped oscillations at any step (only damping saves it)",
                case.label
            ),
            None => println!(
                "  {:<11} unconditionally stable: step set by accuracy alone",
                case.label
            ),
        }
    }

    // 1c. The reference: scipy's DOP853 at rtol 1e-12 on the independent model
    //     (tests/reference/problem2.py, written by scripts/bench, `--reference PATH`), checked
    //     against guideway's own converged run; without the file, guideway's converged run.
    let (w_own, own) = common::time(|| {
        run_model(
            &json!({"method": "dop853", "rtol": 1e-12, "atol": 1e-14}),
            GRID,
            t_end,
        )
    });
    let own = own?;
    let n = own.ch[0].len();
    let reference = match flag_value(&args, "--reference") {
        Some(path) => {
            let r = Reference::from_csv(&path, n)?;
            let (d, c) = worst(&r.errors(&own.ch));
            println!(
                "reference: {}; guideway dop853 rtol 1e-12 ({w_own:.2} s, {} evaluations) differs from it \
                 by at most {d:.2e} of the peak-to-peak ({c})",
                r.label, own.stats.evaluations
            );
            println!("RESULT reference_check worst={d:e} channel={c}");
            r
        }
        None => {
            println!(
                "reference: guideway dop853 rtol 1e-12 ({w_own:.2} s; no --reference file given)"
            );
            Reference::new(own.ch, "guideway dop853 rtol 1e-12".into())
        }
    };

    // 1d. Work-precision table and the cheapest setting per method.
    println!(
        "work-precision: max |error| over the {} ms output grid / the channel's peak-to-peak, against \
         the reference; criterion: every channel ({}) <= {TARGET:e}; worst = the largest, road.z and force \
         = the largest of the four tires; adaptive: atol = rtol * 1e-2, h <= {ADAPTIVE_MAX_STEP} s",
        GRID * 1e3,
        CHANNELS.join(", ")
    );
    let mut rows = Vec::new();
    let mut chosen = Vec::new();
    for case in methods() {
        let found = search(&case, t_end, &reference, budget, refinements, &mut rows);
        chosen.push((case, found));
    }
    print_rows(&rows);
    for case in methods().iter().filter(|c| !c.adaptive) {
        let diverged = rows
            .iter()
            .filter(|r| r.label == case.label && r.outcome.is_err())
            .map(|r| r.param)
            .fold(f64::NAN, f64::min);
        if diverged.is_finite() {
            println!(
                "  {}: diverged at h = {diverged:.3e} s and above in the probes (omega_max h = {:.2})",
                case.label,
                diverged * w_max
            );
        }
    }

    println!(
        "cost at the criterion (median of {repeats} runs of t = 0 .. {t_end} s; RTF = simulated / wall time):"
    );
    println!(
        "  {:<11} {:>9} {:>11} {:>11} {:>10} {:>9} {:>9}",
        "method", "h | rtol", "worst", "wall/sim s", "RTF", "steps/s", "evals/s"
    );
    let mut best: Option<(&str, f64, f64)> = None;
    for (case, found) in &chosen {
        let Some(p) = *found else {
            println!(
                "  {:<11} target not reached within the search (step >= 1e-7 s, <= {budget} evaluations)",
                case.label
            );
            continue;
        };
        let (j, step) = at(case, p);
        let m = model_with(&j, step, t_end)?;
        // The loop alone (assembly and the static equilibrium excluded), median of the runs.
        let mut last = None;
        let mut walls = Vec::new();
        for _ in 0..repeats {
            let mut sim = build(&m, "problem2")?;
            let r = run(&mut sim)?;
            walls.push(r.wall);
            last = Some(r);
        }
        let Some(r) = last else { continue };
        let wall = median(walls);
        let (ez, _) = worst(&reference.errors(&r.ch));
        let per_s = wall / t_end;
        println!(
            "  {:<11} {:>9.3e} {:>11.2e} {:>11.3e} {:>10.1} {:>9.3e} {:>9.3e}",
            case.label,
            p,
            ez,
            per_s,
            1.0 / per_s,
            r.stats.steps as f64 / wall,
            r.stats.evaluations as f64 / wall
        );
        println!(
            "RESULT target method={} param={p:e} worst={ez:e} wall_per_sim_s={per_s:e} evals={} steps={} json={} step={step:e}",
            case.label, r.stats.evaluations, r.stats.steps, serde_json::to_string(&j)?
        );
        if best.is_none_or(|b: (&str, f64, f64)| per_s < b.2) {
            best = Some((case.label, p, per_s));
        }
    }
    if let Some((label, p, per_s)) = best {
        println!(
            "cheapest at the criterion: {label} ({p:.3e}), {per_s:.3e} s per simulated second"
        );
        println!("RESULT best method={label} param={p:e} wall_per_sim_s={per_s:e} t_end={t_end}");
    }

    // 4. The paper's figure.
    println!("== The paper's figure: about 30 s of IBM 360/91 time per simulated second, 24 DOFs");
    for (label, method, step) in [
        ("rk4 h = 2e-4", json!({"method": "rk4"}), 2e-4),
        (
            "dp5 rtol 1e-6",
            json!({"method": "dormand_prince", "rtol": 1e-6, "atol": 1e-8}),
            GRID,
        ),
        (
            "dop853 rtol 1e-8",
            json!({"method": "dop853", "rtol": 1e-8, "atol": 1e-10}),
            GRID,
        ),
    ] {
        let m = model_24dof(&method, step, 3.0)?;
        let mut walls = Vec::new();
        let mut ndof = 0;
        for _ in 0..repeats {
            let mut sim = build(&m, "24-DOF")?;
            ndof = sim.system().nfree();
            walls.push(run(&mut sim)?.wall);
        }
        let per_s = median(walls) / 3.0;
        println!(
            "  {ndof} DOFs (problem 2's car + seat, 2 spans x 4 modes per beam), {label}: {per_s:.3e} s \
             per simulated second, paper 30 s: {:.0} times less",
            30.0 / per_s
        );
        println!("RESULT paper24 ndof={ndof} config=\"{label}\" wall_per_sim_s={per_s:e}");
    }
    // 5. What a running comfort meter costs: one observation of its channel per internal step
    //    (whose acceleration solve the next step's first stage reuses) and an 8-state filter
    //    step, against the same run without it.
    println!("== Running ISO 2631-1 comfort meter on body.z.acc (rk4, h = 1 ms)");
    let plain = model_with(&json!({"method": "rk4"}), 1e-3, t_end)?;
    let mut metered = plain.clone();
    metered["outputs"]["comfort"] = json!([{"name": "seat", "channel": "body.z.acc"}]);
    let (mut w_plain, mut w_meter) = (Vec::new(), Vec::new());
    for _ in 0..repeats {
        // Interleaved, so that load drifts hit both alike.
        w_plain.push(run(&mut build(&plain, "problem2 (bench)")?)?.wall);
        w_meter.push(run(&mut build(&metered, "problem2 + meter (bench)")?)?.wall);
    }
    let (a, b) = (median(w_plain), median(w_meter));
    println!(
        "  without {:.3e} s, with the meter {:.3e} s per simulated second: +{:.1} %",
        a / t_end,
        b / t_end,
        100.0 * (b / a - 1.0)
    );
    println!("RESULT meter overhead_pct={:.2}", 100.0 * (b / a - 1.0));
    if let Some(mib) = common::peak_rss_mib() {
        println!("peak RSS of this bench process: {mib:.1} MiB");
    }
    Ok(())
}
