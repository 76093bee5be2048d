//! Validation of the guideway mechanics against closed forms and independently converged
//! solutions: Fryba's moving constant force, a sprung mass crossing a span, a quarter car's
//! frequency response. The moving mass (C' and C'' terms) needs a hook into the system that only
//! unit tests have: src/sim/hook_tests.rs.

use guideway::Simulation;
use serde_json::{json, Value};
use std::f64::consts::PI;

fn sim(model: Value) -> Simulation {
    Simulation::from_json_str(&model.to_string(), std::path::Path::new("."), "test.json").unwrap()
}

/// Run and return (time, channels) sampled at the output interval.
fn run(model: Value) -> guideway::output::csv::Recording {
    sim(model).run(|_| {}).unwrap()
}

#[path = "common/span.rs"]
mod span;
use span::{span_model, EI, L, MPL};

/// Fryba (1999), Vibration of Solids and Structures under Moving Loads, sec. 1.3: an undamped
/// simply supported beam under a constant force P moving at speed v; mode n obeys
/// q'' + w_n^2 q = -(2P/(mL)) sin(W_n t), W_n = n pi v / L, with the closed-form solution
/// q = -(2P/(mL)) / (w_n^2 - W_n^2) (sin W_n t - (W_n/w_n) sin w_n t).
#[test]
fn moving_constant_force_matches_fryba_closed_form() {
    let p = 1.0e5;
    let v = 27.78; // 100 km/h
    let modes = 3;
    let t_cross = L / v;
    let model = {
        let mut m = span_model(
            modes,
            v,
            vec![json!({"name": "load", "components": ["z"]})],
            vec![],
            vec![json!({"type": "guideway", "dof": "load.z", "guideway": "line", "x0": 0.0})],
            t_cross,
            t_cross / 4000.0,
            json!({"method": "rk4"}),
        );
        m["forces"] = json!([{"node": "load", "direction": "z", "history": {"type": "constant", "value": -p}}]);
        m
    };
    let rec = run(model);
    let mid = rec.column("deck.midspan").unwrap();
    let mut worst: f64 = 0.0;
    let mut peak: f64 = 0.0;
    for (k, &t) in rec.time.iter().enumerate() {
        let mut w = 0.0;
        for n in 1..=modes {
            let nf = n as f64;
            let wn = (nf * PI / L).powi(2) * (EI / MPL).sqrt();
            let big = nf * PI * v / L;
            let q = -(2.0 * p / (MPL * L)) / (wn * wn - big * big)
                * ((big * t).sin() - big / wn * (wn * t).sin());
            w += q * (nf * PI / 2.0).sin();
        }
        worst = worst.max((mid[k] - w).abs());
        peak = peak.max(w.abs());
    }
    // RK4 at 4000 steps per crossing: the error is integration error only (same modal
    // truncation as the closed form), far below 1e-6 of the peak.
    assert!(worst < 1e-6 * peak, "max error {worst:e} vs peak {peak:e}");
    // And the peak is of the order of the static midspan deflection P L^3 / (48 EI).
    let stat = p * L.powi(3) / (48.0 * EI);
    assert!(
        peak > stat && peak < 1.7 * stat,
        "peak {peak} vs static {stat}"
    );
}

/// A sprung mass (Yang and Yau 1997's example: L = 25 m, EI = 2.87e9 N m^2, m = 2303 kg/m,
/// Mv = 5750 kg, kv = 1595 kN/m, v = 100 km/h) against the same problem written directly as
/// modal ODEs in this test and converged with a classical RK4 of our own at a tiny step.
#[test]
fn sprung_mass_crossing_matches_independent_modal_solution() {
    let (mv, kv, v) = (5750.0, 1.595e6, 27.78);
    let modes = 3;
    let t_end = L / v;
    let model = span_model(
        modes,
        v,
        vec![
            json!({"name": "car", "components": ["z"]}),
            json!({"name": "wheel", "components": ["z"]}),
        ],
        vec![
            json!({"type": "mass", "name": "car_mass", "node": "car", "mass": mv}),
            json!({"type": "spring", "name": "susp", "a": {"node": "wheel"}, "b": {"node": "car"}, "direction": "z", "k": kv}),
        ],
        vec![json!({"type": "guideway", "dof": "wheel.z", "guideway": "line", "x0": 0.0})],
        t_end,
        t_end / 2000.0,
        json!({"method": "rk4"}),
    );
    let mut m = model;
    m["options"]["gravity"] = json!(true);
    m["outputs"]["channels"] = json!(["deck.midspan", "car.z"]);
    m["initial"] = json!({"type": "static"});
    let rec = run(m);
    // Independent: y = [q1..qn, z, q1'..qn', z'], massless contact w = sum phi_n q_n.
    let g = 9.80665;
    let mm = MPL * L / 2.0;
    let wn: Vec<f64> = (1..=modes)
        .map(|n| (n as f64 * PI / L).powi(2) * (EI / MPL).sqrt())
        .collect();
    let rhs = |t: f64, y: &[f64]| -> Vec<f64> {
        let x = v * t;
        let phi: Vec<f64> = (1..=modes).map(|n| (n as f64 * PI * x / L).sin()).collect();
        let w: f64 = (0..modes).map(|k| phi[k] * y[k]).sum();
        let z = y[modes];
        let f = kv * (z - w); // spring tension pushes deck up when stretched
        let mut d = vec![0.0; y.len()];
        let nn = modes + 1;
        d[..nn].copy_from_slice(&y[nn..2 * nn]);
        for k in 0..modes {
            d[nn + k] = -wn[k] * wn[k] * y[k] + phi[k] * f / mm;
        }
        d[nn + modes] = -f / mv - g;
        d
    };
    let nn = 2 * (modes + 1);
    let mut y = vec![0.0; nn];
    y[modes] = -mv * g / kv; // static on rigid ground at x = 0
    let steps = 200_000;
    let h = t_end / steps as f64;
    let mut ref_mid = vec![0.0; steps + 1];
    for s in 0..steps {
        let t = s as f64 * h;
        let k1 = rhs(t, &y);
        let y2: Vec<f64> = (0..nn).map(|i| y[i] + 0.5 * h * k1[i]).collect();
        let k2 = rhs(t + 0.5 * h, &y2);
        let y3: Vec<f64> = (0..nn).map(|i| y[i] + 0.5 * h * k2[i]).collect();
        let k3 = rhs(t + 0.5 * h, &y3);
        let y4: Vec<f64> = (0..nn).map(|i| y[i] + h * k3[i]).collect();
        let k4 = rhs(t + h, &y4);
        for i in 0..nn {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        ref_mid[s + 1] = (0..modes)
            .map(|k| y[k] * ((k + 1) as f64 * PI / 2.0).sin())
            .sum();
    }
    let mid = rec.column("deck.midspan").unwrap();
    let mut worst: f64 = 0.0;
    let peak = ref_mid.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (k, &t) in rec.time.iter().enumerate() {
        let s = ((t / h).round() as usize).min(steps);
        worst = worst.max((mid[k] - ref_mid[s]).abs());
    }
    // Both are RK4 solutions of the same equations (ours at 2000 steps): 1e-5 of the peak.
    assert!(
        worst < 1e-5 * peak,
        "max difference {worst:e}, peak {peak:e}"
    );
    // Yang and Yau report a midspan dynamic amplification of about 1.2 for this case; the peak
    // must exceed the static deflection under the car's weight.
    let stat = mv * g * L.powi(3) / (48.0 * EI);
    assert!(peak > stat, "peak {peak} vs static {stat}");
}

/// Quarter car on a sine road: steady-state amplitude of the body against the closed-form
/// frequency response of the 2-DOF system, at several frequencies.
#[test]
fn quarter_car_matches_frequency_response() {
    let (ms, mu, ks, cs, kt) = (400.0, 40.0, 20_000.0, 1_500.0, 180_000.0);
    for f in [0.8, 1.5, 4.0, 11.0] {
        let w = 2.0 * PI * f;
        let amp = 0.01;
        let t_end = 12.0 + 10.0 / f; // transients (slowest decay ~ 1 s) die out by then
        let model = json!({
            "units": "SI",
            "nodes": [{"name": "body", "components": ["z"]}, {"name": "axle", "components": ["z"]}, {"name": "road", "components": ["z"]}],
            "elements": [
                {"type": "mass", "name": "mb", "node": "body", "mass": ms},
                {"type": "mass", "name": "ma", "node": "axle", "mass": mu},
                {"type": "spring", "name": "susp", "a": {"node": "axle"}, "b": {"node": "body"}, "direction": "z", "k": ks, "c": cs},
                {"type": "spring", "name": "tire", "a": {"node": "road"}, "b": {"node": "axle"}, "direction": "z", "k": kt}
            ],
            "roughness": [{"name": "sine", "type": "sine_t", "amplitude": amp, "omega": w}],
            "constraints": [{"type": "prescribed", "dof": "road.z", "function": "sine"}],
            "options": {"integrator": {"method": "rk4"}, "step": 1e-4, "end_time": t_end},
            "outputs": {"interval": 1e-3, "channels": ["body.z"]}
        });
        let rec = run(model);
        let z = rec.column("body.z").unwrap();
        // Least-squares fit of a sin + b cos over the last 5 periods.
        let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (k, &t) in rec.time.iter().enumerate() {
            if t < t_end - 5.0 / f {
                continue;
            }
            let (s, c) = (w * t).sin_cos();
            ss += s * s;
            sc += s * c;
            cc += c * c;
            ys += z[k] * s;
            yc += z[k] * c;
        }
        let det = ss * cc - sc * sc;
        let a = (ys * cc - yc * sc) / det;
        let b = (yc * ss - ys * sc) / det;
        let sim_amp = (a * a + b * b).sqrt();
        // Closed form: [ks+kt - w^2 mu + i w cs, -(ks + i w cs); -(ks + i w cs), ks - w^2 ms + i w cs] [Zu; Zs] = [kt A; 0].
        let (kr, ki) = (ks, w * cs);
        let a11 = (ks + kt - w * w * mu, w * cs);
        let a22 = (ks - w * w * ms, w * cs);
        // Zs = kr_c * kt A / (a11 a22 - kc^2) with kc = ks + i w cs.
        let mul = |x: (f64, f64), y: (f64, f64)| (x.0 * y.0 - x.1 * y.1, x.0 * y.1 + x.1 * y.0);
        let kc = (kr, ki);
        let kc2 = mul(kc, kc);
        let a1122 = mul(a11, a22);
        let den = (a1122.0 - kc2.0, a1122.1 - kc2.1);
        let num = mul(kc, (kt * amp, 0.0));
        let exact = ((num.0 * num.0 + num.1 * num.1) / (den.0 * den.0 + den.1 * den.1)).sqrt();
        // RK4 at 1e-4 s is exact to ~1e-8 here; residual transients below 1e-4 relative.
        assert!(
            (sim_amp - exact).abs() < 1e-3 * exact,
            "f = {f} Hz: {sim_amp:e} vs {exact:e}"
        );
    }
}

/// Channels beyond displacement: velocity, acceleration and jerk of a free undamped oscillator
/// against the closed form x = A cos(w t) (jerk comes from a central difference of the
/// acceleration along the trajectory: tolerance 1e-6 relative), and a guideway probe at midspan
/// equal to the span's own midspan channel.
#[test]
fn derived_channels_match_closed_forms() {
    let (m, k, a): (f64, f64, f64) = (2.0, 800.0, 0.01);
    let w = (k / m).sqrt();
    let model = json!({
        "units": "SI",
        "nodes": [{"name": "body", "components": ["z"]}],
        "elements": [{"type": "mass", "name": "mb", "node": "body", "mass": m},
                     {"type": "spring", "name": "s", "a": {"node": "body"}, "direction": "z", "k": k}],
        "options": {"integrator": {"method": "rk4"}, "step": 1e-4, "end_time": 1.0},
        "initial": {"type": "values", "displacements": {"body.z": a}},
        "outputs": {"interval": 1e-2, "channels": ["body.z", "body.z.vel", "body.z.acc", "body.z.jerk", "s.force"]}
    });
    let rec = run(model);
    for (k_, &t) in rec.time.iter().enumerate() {
        let (c, s) = ((w * t).cos(), (w * t).sin());
        // The spring runs from the body (end a) to ground (end b): extension e = -z, tension k e.
        let exact = [
            a * c,
            -a * w * s,
            -a * w * w * c,
            a * w * w * w * s,
            -k * a * c,
        ];
        for (j, e) in exact.iter().enumerate() {
            let scale = [a, a * w, a * w * w, a * w * w * w, k * a][j];
            let got = rec.values[k_][j];
            assert!(
                (got - e).abs() < 1e-6 * scale,
                "{} at t = {t}: {got} vs {e}",
                rec.names[j]
            );
        }
    }
    // Probe at midspan = the span's midspan channel, under a moving load.
    let mut m2 = span_model(
        3,
        30.0,
        vec![json!({"name": "load", "components": ["z"]})],
        vec![],
        vec![json!({"type": "guideway", "dof": "load.z", "guideway": "line", "x0": 0.0})],
        0.8,
        1e-4,
        json!({"method": "rk4"}),
    );
    m2["forces"] =
        json!([{"node": "load", "direction": "z", "history": {"type": "constant", "value": -1e5}}]);
    m2["outputs"]["probes"] = json!([{"name": "mid", "guideway": "line", "x": L / 2.0}]);
    m2["outputs"]["channels"] = json!(["deck.midspan", "mid.z", "deck.midspan_acc", "mid.z.acc"]);
    let r2 = run(m2);
    let (a1, b1) = (
        r2.column("deck.midspan").unwrap(),
        r2.column("mid.z").unwrap(),
    );
    let (a2, b2) = (
        r2.column("deck.midspan_acc").unwrap(),
        r2.column("mid.z.acc").unwrap(),
    );
    let d1 = a1
        .iter()
        .zip(&b1)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    let d2 = a2
        .iter()
        .zip(&b2)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    let (p1, p2) = (
        a1.iter().fold(0.0f64, |m, x| m.max(x.abs())),
        a2.iter().fold(0.0f64, |m, x| m.max(x.abs())),
    );
    // Same modal sum, evaluated by two code paths: round-off only.
    assert!(
        d1 <= 1e-12 * p1 && d2 <= 1e-10 * p2,
        "deflection {d1:e} of {p1:e}, acceleration {d2:e} of {p2:e}"
    );
}

/// A step beyond an explicit method's stability limit gives a warning naming the limit; the same
/// step with an implicit method does not.
#[test]
fn explicit_step_beyond_stability_limit_warns() {
    // One-DOF oscillator at 50 Hz: RK4's limit is w h = 2.83, so h = 1e-2 (w h = 3.14) is beyond.
    let base = |method: Value| {
        json!({
            "units": "SI",
            "nodes": [{"name": "body", "components": ["z"]}],
            "elements": [{"type": "mass", "name": "mb", "node": "body", "mass": 1.0},
                         {"type": "spring", "name": "s", "a": {"node": "body"}, "direction": "z", "k": (2.0 * PI * 50.0f64).powi(2)}],
            "options": {"integrator": method, "step": 1e-2, "end_time": 1.0}
        })
    };
    let s = sim(base(json!({"method": "rk4"})));
    let w = s.warnings().join("\n");
    assert!(
        w.contains("$.options.step") && w.contains("2.828") && w.contains("50.0 Hz"),
        "{w}"
    );
    assert!(sim(base(json!({"method": "newmark"})))
        .warnings()
        .is_empty());
}

/// An FMU-style roughness input drives a road DOF: the road follows the input at once, and a damped
/// quarter car settles on it (closed form: the static offset equals the road offset), and a
/// first-order input derivative extrapolates the road linearly.
#[test]
fn roughness_input_drives_the_road() {
    let model = json!({
        "units": "SI",
        "nodes": [{"name": "body", "components": ["z"]}, {"name": "road", "components": ["z"]}],
        "elements": [{"type": "mass", "name": "mb", "node": "body", "mass": 100.0},
                     {"type": "spring", "name": "s", "a": {"node": "road"}, "b": {"node": "body"}, "direction": "z", "k": 1e4, "c": 800.0}],
        "roughness": [{"name": "ext", "type": "input"}],
        "constraints": [{"type": "prescribed", "dof": "road.z", "function": "ext"}],
        "options": {"integrator": {"method": "rk4"}, "step": 1e-3, "end_time": 10.0},
        "outputs": {"channels": ["body.z", "road.z", "road.z.vel"]},
        "fmi": {"inputs": [{"type": "roughness", "name": "u", "roughness": "ext"}], "outputs": ["body.z", "road.z", "road.z.vel"]}
    });
    let mut s = sim(model);
    let vr = |s: &Simulation, n: &str| s.variables().iter().position(|v| v.name == n).unwrap();
    let (u, bz, rz, rv) = (
        vr(&s, "u"),
        vr(&s, "body.z"),
        vr(&s, "road.z"),
        vr(&s, "road.z.vel"),
    );
    s.initialize(0.0).unwrap();
    s.set_real(u, 0.02).unwrap();
    assert_eq!(s.get_real(rz).unwrap(), 0.02);
    // zeta = 800 / (2 sqrt(1e4 * 100)) = 0.4: after 8 s the transient is below 1e-9 of the offset.
    s.advance_to(8.0).unwrap();
    assert!((s.get_real(bz).unwrap() - 0.02).abs() < 1e-9);
    s.set_input_derivative(u, 1, 0.5).unwrap();
    s.advance_to(8.5).unwrap();
    assert!((s.get_real(rz).unwrap() - (0.02 + 0.5 * 0.5)).abs() < 1e-12);
    assert!((s.get_real(rv).unwrap() - 0.5).abs() < 1e-12);
}
