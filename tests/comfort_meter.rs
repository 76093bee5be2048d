//! The running ride-comfort meters (`outputs.comfort`): ISO 2631-1 quantities computed along the
//! integration, checked against closed forms for sinusoids (from the weighting's analog
//! definition), against the post-processing of the recorded acceleration, for independence
//! from the communication step, for exact restarts from a saved state, and for bad input.

use guideway::metrics::weighting::Weighting;
use guideway::Simulation;
use serde_json::{json, Value};
use std::f64::consts::PI;

fn sim(model: &Value) -> Simulation {
    Simulation::from_json_str(&model.to_string(), std::path::Path::new("."), "test.json").unwrap()
}

fn column(rec: &guideway::output::csv::Recording, name: &str) -> Vec<f64> {
    rec.column(name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// A free unit mass under `sin(ωt)` along `dir`: its acceleration is exactly sin(ωt) at every
/// step, whatever the integrator.
fn sine_model(f: f64, dir: &str, end: f64, step: f64, interval: f64) -> Value {
    json!({
        "units": "SI",
        "nodes": [{"name": "m", "components": [dir]}],
        "elements": [{"type": "mass", "name": "mass", "node": "m", "mass": 1.0}],
        "forces": [{"node": "m", "direction": dir,
                    "history": {"type": "sine", "amplitude": 1.0, "omega": 2.0 * PI * f}}],
        "options": {"integrator": {"method": "rk4"}, "step": step, "end_time": end},
        "outputs": {"interval": interval, "channels": [format!("m.{dir}.acc"), "all"],
                    "comfort": [{"name": "seat", "channel": format!("m.{dir}.acc")}]}
    })
}

/// For a_w = |W| sin(ωt + φ) in steady state: the windowed mean square and fourth-power
/// integral over [t1, t2], the exponential running mean square at t, and its largest value.
struct Closed {
    amp: f64,
    phase: f64,
    om: f64,
    tau: f64,
}

impl Closed {
    fn new(w: Weighting, f: f64, tau: f64) -> Closed {
        let r = w.response(f);
        Closed {
            amp: r.norm(),
            phase: r.arg(),
            om: 2.0 * PI * f,
            tau,
        }
    }
    fn weighted(&self, t: f64) -> f64 {
        self.amp * (self.om * t + self.phase).sin()
    }
    /// (1/(t2-t1)) ∫ a_w² dt.
    fn window_mean_square(&self, t1: f64, t2: f64) -> f64 {
        let s = |t: f64| (2.0 * (self.om * t + self.phase)).sin();
        self.amp.powi(2) * (0.5 - (s(t2) - s(t1)) / (4.0 * self.om * (t2 - t1)))
    }
    /// ∫ a_w⁴ dt over [t1, t2]: ∫ sin⁴θ dθ = 3θ/8 − sin 2θ/4 + sin 4θ/32.
    fn window_fourth(&self, t1: f64, t2: f64) -> f64 {
        let g = |t: f64| {
            let th = self.om * t + self.phase;
            3.0 * th / 8.0 - (2.0 * th).sin() / 4.0 + (4.0 * th).sin() / 32.0
        };
        self.amp.powi(4) * (g(t2) - g(t1)) / self.om
    }
    /// ∫ (1/τ) e^((s − t)/τ) a_w²(s) ds = |W|² (1/2 − 1/2 Re[e^(2i(ωt+φ)) / (1 + 2iωτ)]).
    fn running_mean_square(&self, t: f64) -> f64 {
        let th = 2.0 * (self.om * t + self.phase);
        let wt = 2.0 * self.om * self.tau;
        let re = (th.cos() + wt * th.sin()) / (1.0 + wt * wt);
        self.amp.powi(2) * (0.5 - 0.5 * re)
    }
    fn mtvv(&self) -> f64 {
        let wt = 2.0 * self.om * self.tau;
        self.amp * (0.5 + 0.5 / (1.0 + wt * wt).sqrt()).sqrt()
    }
}

#[test]
fn sinusoids_give_the_closed_form_iso_2631_quantities() {
    let (end, t1, h) = (40.0, 20.0, 1e-3);
    for (f, dir, w) in [
        (1.0, "z", Weighting::Wk),
        (4.0, "z", Weighting::Wk),
        (8.0, "z", Weighting::Wk),
        (16.0, "z", Weighting::Wk),
        (1.0, "y", Weighting::Wd),
        (2.0, "x", Weighting::Wd),
    ] {
        let rec = sim(&sine_model(f, dir, end, h, 0.01)).run(|_| {}).unwrap();
        let c = Closed::new(w, f, 1.0);
        let (time, aw, vdv) = (&rec.time, column(&rec, "seat.aw"), column(&rec, "seat.vdv"));
        let k1 = time.iter().position(|&t| (t - t1).abs() < 1e-9).unwrap();
        let last = time.len() - 1;
        let t2 = time[last];
        // The linear hold over a step of a sinusoid loses (ωh)²/12 of its amplitude; the
        // integrals follow the filter's trajectory (error O((ωh)⁴)): to leading order, mean
        // squares are low by 2 (ωh)²/12, fourth powers by 4 (ωh)²/12, the weighted signal and
        // MTVV by 1 (plus the sampling of its maximum at the steps: 1.13 at 1 Hz). Bounds:
        // those, 5-10 % over.
        let hold = (c.om * h).powi(2) / 12.0;
        let rel = |got: f64, want: f64| (got - want).abs() / want;

        // Windowed quantities from the cumulative outputs (the start transient is before t1).
        let ms = (aw[last].powi(2) * t2 - aw[k1].powi(2) * t1) / (t2 - t1);
        let e = rel(ms, c.window_mean_square(t1, t2));
        assert!(e < 2.1 * hold, "{f} Hz {dir}: mean square off by {e:e}");
        let q = vdv[last].powi(4) - vdv[k1].powi(4);
        let e = rel(q, c.window_fourth(t1, t2));
        assert!(e < 4.2 * hold, "{f} Hz {dir}: fourth power off by {e:e}");

        // Instantaneous values at every sample of the window.
        let weighted = column(&rec, "seat.weighted");
        let running = column(&rec, "seat.aw_running");
        for k in k1..=last {
            let e = (weighted[k] - c.weighted(time[k])).abs() / c.amp;
            assert!(
                e < 1.1 * hold,
                "{f} Hz {dir} t = {}: weighted off by {e:e}",
                time[k]
            );
            let e = rel(running[k].powi(2), c.running_mean_square(time[k]));
            assert!(
                e < 2.1 * hold,
                "{f} Hz {dir} t = {}: running ms off by {e:e}",
                time[k]
            );
        }
        let mtvv = column(&rec, "seat.mtvv")[last];
        let e = rel(mtvv, c.mtvv());
        assert!(
            e < 1.25 * hold,
            "{f} Hz {dir}: MTVV {mtvv} vs {}: {e:e}",
            c.mtvv()
        );
    }
}

/// The documented error of a_w (and VDV): the hold's (ωh)²/12, low, and not twice that. At 20
/// and 80 Hz with h = 1e-4 the windowed rms and the fourth root of the windowed fourth-power
/// integral are low by (ωh)²/12 within 5 % of it (the next terms are O((ωh)⁴), 1e-4 of it).
#[test]
fn a_w_and_vdv_carry_the_hold_error_and_no_more() {
    let (end, t1, h) = (20.0, 10.0, 1e-4);
    for f in [20.0, 80.0] {
        let rec = sim(&sine_model(f, "z", end, h, 0.01)).run(|_| {}).unwrap();
        let c = Closed::new(Weighting::Wk, f, 1.0);
        let (time, aw, vdv) = (&rec.time, column(&rec, "seat.aw"), column(&rec, "seat.vdv"));
        let k1 = time.iter().position(|&t| (t - t1).abs() < 1e-9).unwrap();
        let last = time.len() - 1;
        let t2 = time[last];
        let hold = (c.om * h).powi(2) / 12.0;
        let rms = ((aw[last].powi(2) * t2 - aw[k1].powi(2) * t1) / (t2 - t1)).sqrt();
        let e_rms = rms / c.window_mean_square(t1, t2).sqrt() - 1.0;
        let q = vdv[last].powi(4) - vdv[k1].powi(4);
        let e_vdv = (q / c.window_fourth(t1, t2)).powf(0.25) - 1.0;
        eprintln!(
            "{f} Hz: rms error {:.4} x (wh)^2/12, fourth-root error {:.4} x",
            e_rms / hold,
            e_vdv / hold
        );
        for (what, e) in [("a_w", e_rms), ("VDV", e_vdv)] {
            assert!(
                (e / hold + 1.0).abs() < 0.05,
                "{f} Hz: {what} off by {e:e}, the hold's error is -{hold:e}"
            );
        }
    }
}

fn quarter_car(interval: f64, step: f64) -> Value {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/quarter_car_iso8608.json"),
    )
    .unwrap();
    let mut m: Value = serde_json::from_str(&text).unwrap();
    m["options"]["step"] = json!(step);
    m["outputs"]["interval"] = json!(interval);
    m["outputs"]["channels"] = json!(["body.z.acc", "seat.aw", "seat.vdv", "seat.mtvv"]);
    m["outputs"]["comfort"] = json!([{"name": "seat", "channel": "body.z.acc"}]);
    m["outputs"]["plots"] = json!([]);
    m
}

fn last(rec: &guideway::output::csv::Recording, name: &str) -> f64 {
    *column(rec, name).last().unwrap()
}

#[test]
fn meter_agrees_with_post_processing_of_the_recorded_acceleration() {
    // The same a_w by another method: the digital (bilinear, prewarped) filter of
    // `guideway metrics` over the acceleration recorded at 1 kHz.
    let rec = sim(&quarter_car(1e-3, 5e-4)).run(|_| {}).unwrap();
    let acc = column(&rec, "body.z.acc");
    let post =
        guideway::metrics::channel_metrics(&acc, 1e-3, guideway::metrics::Axis::Z, 1.0).unwrap();
    let (aw, vdv) = (last(&rec, "seat.aw"), last(&rec, "seat.vdv"));
    assert!(post.a_w > 0.5, "a_w {} too small to compare", post.a_w);
    assert!(
        (aw - post.a_w).abs() < 1e-3 * post.a_w,
        "a_w: meter {aw}, post-processing {}",
        post.a_w
    );
    assert!(
        (vdv - post.vdv).abs() < 1e-3 * post.vdv,
        "VDV: meter {vdv}, post-processing {}",
        post.vdv
    );
    let mtvv = last(&rec, "seat.mtvv");
    assert!(
        (mtvv - post.mtvv).abs() < 1e-3 * post.mtvv,
        "MTVV: meter {mtvv}, post-processing {}",
        post.mtvv
    );
}

#[test]
fn communication_step_changes_the_meter_only_by_the_hold() {
    // An FMU master's step decides where the integrator shortens its steps; the meter follows
    // the integrator's steps, so its result moves only at the level of the hold error.
    // Bound: the rms hold error, (ωh)²/12, at 16 Hz (Wk's weight is at 4-16 Hz).
    let h = 5e-4;
    let bound = (2.0 * PI * 16.0 * h).powi(2) / 12.0;
    let a = sim(&quarter_car(2e-3, h)).run(|_| {}).unwrap();
    let b = sim(&quarter_car(1.7e-3, h)).run(|_| {}).unwrap();
    let (x, y) = (last(&a, "seat.aw"), last(&b, "seat.aw"));
    assert!(x != y, "the two runs should step differently");
    assert!(
        (x - y).abs() < bound * x,
        "a_w {x} vs {y} (bound {bound:e})"
    );
    let (x, y) = (last(&a, "seat.vdv"), last(&b, "seat.vdv"));
    assert!((x - y).abs() < 2.0 * bound * x, "VDV {x} vs {y}");
}

#[test]
fn a_saved_state_continues_the_meter_bit_for_bit() {
    let model = quarter_car(2e-3, 5e-4);
    let names = [
        "seat.weighted",
        "seat.aw",
        "seat.aw_running",
        "seat.mtvv",
        "seat.vdv",
    ];
    let outputs = |s: &mut Simulation| -> Vec<f64> {
        let vars = s.variables().to_vec();
        names
            .iter()
            .map(|n| {
                let vr = vars.iter().position(|v| &v.name == n).unwrap();
                s.get_real(vr).unwrap()
            })
            .collect()
    };
    let mut m = model.clone();
    m["fmi"]["outputs"] = json!(names);
    let mut a = sim(&m);
    a.initialize(0.0).unwrap();
    a.advance_to(3.0).unwrap();
    let saved = a.save_state();
    a.advance_to(6.0).unwrap();
    let straight = outputs(&mut a);
    let mut b = sim(&m);
    b.load_state(&saved).unwrap();
    b.advance_to(6.0).unwrap();
    assert_eq!(outputs(&mut b), straight);
    assert!(straight[1] > 0.0);
}

fn error_of(model: &Value) -> String {
    Simulation::from_json_str(&model.to_string(), std::path::Path::new("."), "m.json")
        .expect_err("the model should be refused")
        .to_string()
}

#[test]
fn bad_meters_are_refused_with_their_json_path() {
    let base = sine_model(1.0, "z", 1.0, 1e-3, 0.01);
    let with = |comfort: Value| {
        let mut m = base.clone();
        m["outputs"]["comfort"] = comfort;
        m
    };
    for (comfort, path, what) in [
        (
            json!([{"name": "s", "channel": "m.z"}]),
            "$.outputs.comfort[0].channel",
            "acceleration",
        ),
        (
            json!([{"name": "s", "channel": "m.q.acc"}]),
            "$.outputs.comfort[0].channel",
            "unknown channel",
        ),
        (
            json!([{"name": "s", "channel": "m.z.acc", "tau": 0.0}]),
            "$.outputs.comfort[0].tau",
            "> 0",
        ),
        (
            json!([{"name": "s", "channel": "m.z.acc"}, {"name": "s", "channel": "m.z.acc"}]),
            "$.outputs.comfort[1].name",
            "used twice",
        ),
        (
            json!([{"name": "s", "channel": "m.z.acc", "weighting": "Wx"}]),
            "$.outputs.comfort[0].weighting",
            "Wx",
        ),
    ] {
        let e = error_of(&with(comfort.clone()));
        assert!(e.contains("m.json"), "{comfort}: {e}");
        assert!(e.contains(path), "{comfort}: {e}");
        assert!(e.contains(what), "{comfort}: {e}");
    }
    // A meter's channel name that a DOF already has (node "seat", generalized component "aw").
    let mut m = with(json!([{"name": "seat", "channel": "m.z.acc"}]));
    m["nodes"] =
        json!([{"name": "m", "components": ["z"]}, {"name": "seat", "components": ["aw"]}]);
    m["elements"] = json!([
        {"type": "mass", "name": "mass", "node": "m", "mass": 1.0},
        {"type": "mass", "name": "seat_mass", "node": "seat", "mass": 1.0}
    ]);
    let e = error_of(&m);
    assert!(
        e.contains("$.outputs.comfort[0].name") && e.contains("seat.aw"),
        "{e}"
    );
}

#[test]
fn output_derivatives_are_the_rates_of_the_meter_values() {
    // (v(t + δ) − v(t)) / δ against the mean of the reported rates at both ends: O(δ²) apart.
    let names = [
        "seat.weighted",
        "seat.aw",
        "seat.aw_running",
        "seat.mtvv",
        "seat.vdv",
    ];
    let mut m = quarter_car(2e-3, 5e-4);
    m["fmi"]["outputs"] = json!(names);
    let mut s = sim(&m);
    s.initialize(0.0).unwrap();
    let vrs: Vec<usize> = names
        .iter()
        .map(|n| s.variables().iter().position(|v| &v.name == n).unwrap())
        .collect();
    let mut checked = 0;
    for t in [2.0, 5.0, 8.0] {
        s.advance_to(t).unwrap();
        let v0: Vec<f64> = vrs.iter().map(|&vr| s.get_real(vr).unwrap()).collect();
        let d0: Vec<f64> = vrs
            .iter()
            .map(|&vr| s.output_derivative(vr, 1).unwrap())
            .collect();
        let dt = 2e-4;
        s.advance_to(t + dt).unwrap();
        let v1: Vec<f64> = vrs.iter().map(|&vr| s.get_real(vr).unwrap()).collect();
        let d1: Vec<f64> = vrs
            .iter()
            .map(|&vr| s.output_derivative(vr, 1).unwrap())
            .collect();
        for k in 0..names.len() {
            let fd = (v1[k] - v0[k]) / dt;
            let mean = 0.5 * (d0[k] + d1[k]);
            let scale = d0[k].abs().max(d1[k].abs()).max(1e-3 * v0[k].abs());
            assert!(
                (fd - mean).abs() <= 2e-2 * scale + 1e-12,
                "{} at {t}: difference quotient {fd}, rates {} {}",
                names[k],
                d0[k],
                d1[k]
            );
            if mean != 0.0 {
                checked += 1;
            }
        }
    }
    assert!(checked >= 10, "too few non-zero rates compared: {checked}");
}

#[test]
fn the_meter_is_the_same_in_inches() {
    // The weightings are defined on frequency alone: a model in lbf-in-s with an acceleration
    // of sin(ωt) in/s² meters exactly what the SI model does in m/s².
    let si = sine_model(4.0, "z", 5.0, 1e-3, 0.01);
    let mut inch = si.clone();
    inch["units"] = json!("lbf-in-s");
    let a = sim(&si).run(|_| {}).unwrap();
    let b = sim(&inch).run(|_| {}).unwrap();
    for n in ["seat.aw", "seat.vdv", "seat.mtvv"] {
        assert_eq!(column(&a, n), column(&b, n), "{n}");
    }
    assert!(last(&a, "seat.aw") > 0.1);
}

#[test]
fn a_meter_does_not_change_the_integration() {
    // The meter observes; with it the System also keeps its last evaluation for the next
    // stage. Neither may change a bit of the trajectory.
    let mut with = quarter_car(2e-3, 5e-4);
    with["options"]["end_time"] = json!(3.0);
    with["outputs"]["channels"] = json!(["body.z", "axle.z", "body.z.acc", "tire.force"]);
    with["fmi"]["outputs"] = json!(["body.z"]);
    let mut without = with.clone();
    without["outputs"]["comfort"] = json!([]);
    let a = sim(&with).run(|_| {}).unwrap();
    let b = sim(&without).run(|_| {}).unwrap();
    assert_eq!(a.names, b.names);
    assert_eq!(a.values, b.values);
}
