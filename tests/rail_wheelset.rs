//! The wheelset element against independent answers (issue 14): Klingel's kinematic wavelength,
//! the textbook suspended wheelset's critical speed and hunting frequency (an eigenvalue analysis
//! written here from the equations of motion, not from guideway's code), steady curving against
//! the quasi-static solution and the pure-rolling shift, Nadal's limit and flange climbing.

use guideway::output::csv::Recording;
use guideway::Simulation;
use nalgebra::{DMatrix, DVector};
use serde_json::{json, Value};

fn run(model: &Value) -> Recording {
    let mut sim =
        Simulation::from_json_str(&model.to_string(), std::path::Path::new("."), "t.json")
            .unwrap_or_else(|e| panic!("{e}"));
    sim.run(|_| {}).unwrap()
}

fn col(r: &Recording, name: &str) -> Vec<f64> {
    r.column(name).unwrap_or_else(|| panic!("no column {name}"))
}

/// Times of the upward zero crossings of `v` (linear interpolation) after time `after`.
fn up_crossings(t: &[f64], v: &[f64], after: f64) -> Vec<f64> {
    (1..v.len())
        .filter(|&k| t[k] > after && v[k - 1] < 0.0 && v[k] >= 0.0)
        .map(|k| t[k - 1] + (t[k] - t[k - 1]) * (-v[k - 1]) / (v[k] - v[k - 1]))
        .collect()
}

/// Textbook parameters (a passenger-coach wheelset in the range of Wickens, Fundamentals of Rail
/// Vehicle Dynamics, 2003, ch. 2: m = 1250 kg, I = 700 kg m², r0 = 0.45 m, l0 = 0.75 m).
#[derive(Clone, Copy)]
struct Case {
    lambda: f64,
    ky: f64,
    kpsi: f64,
    spin: bool,
    grav: bool,
}
const M: f64 = 1250.0;
const IZ: f64 = 700.0;
const R0: f64 = 0.45;
const L0: f64 = 0.75;
const F11: f64 = 1.0e7;
const F22: f64 = 1.0e7;
const F23: f64 = 3.0e4;
const F33: f64 = 1.0e3;
const Q: f64 = 8.0e4;

fn wheelset_model(c: Case, v: f64, end: f64, step: f64, extra: Value) -> Value {
    let mut ws = json!({
        "type": "wheelset", "name": "ws", "node": "ws",
        "conicity": c.lambda, "r0": R0, "l0": L0, "wheel_load": Q,
        "creep_coefficients": [F11, F22, F23, F33],
        "spin_creep": c.spin, "gravitational_stiffness": c.grav, "saturation": "linear"
    });
    for (k, val) in extra.as_object().unwrap() {
        ws[k] = val.clone();
    }
    let mut elements = vec![
        json!({"type": "mass", "node": "ws", "mass": M, "inertia": [0.0, 0.0, IZ]}),
        ws,
    ];
    if c.ky > 0.0 {
        elements.push(json!({"type": "spring", "direction": "y", "k": c.ky, "b": {"node": "ws"}}));
    }
    if c.kpsi > 0.0 {
        elements
            .push(json!({"type": "spring", "direction": "rz", "k": c.kpsi, "b": {"node": "ws"}}));
    }
    json!({
        "units": "SI",
        "nodes": [{"name": "ws", "components": ["y", "rz"]}],
        "elements": elements,
        "options": {"integrator": {"method": "rk4"}, "step": step, "end_time": end, "speed": v},
        "initial": {"type": "values", "displacements": {"ws.y": 1.0e-3}},
        "outputs": {"interval": step, "channels": ["ws.y", "ws.rz"]}
    })
}

/// The state matrix of the textbook wheelset in (y, ψ, y', ψ'), from its equations (Wickens
/// 2003, eqs. 2.33-2.34, with the spin terms of Knothe and Böhm 1999):
///   m y'' + 2 f22 (y'/V - ψ) + 2 f23 φ + (ky + W ε/l0) y = 0,
///   I ψ'' + 2 f11 l0 (l0 ψ'/V + λ y/r0) - 2 f23 (y'/V - ψ) + 2 f33 φ + kψ ψ = 0,
/// with the spin creepage φ = ψ'/V - ε y/(l0 r0) on both wheels (δ = ±ε y/l0, ε = λ), W = 2Q.
fn textbook(c: Case, v: f64) -> DMatrix<f64> {
    let eps = c.lambda;
    let kg = if c.grav { 2.0 * Q * eps / L0 } else { 0.0 };
    let s = if c.spin { 1.0 } else { 0.0 };
    let spin_y = eps / (L0 * R0); // φ = ψ'/V - spin_y y
    let row_y = [
        -(c.ky + kg) + s * 2.0 * F23 * spin_y,
        2.0 * F22,
        -2.0 * F22 / v,
        -s * 2.0 * F23 / v,
    ];
    let row_p = [
        -2.0 * F11 * L0 * c.lambda / R0 + s * 2.0 * F33 * spin_y,
        -c.kpsi - s * 2.0 * F23,
        s * 2.0 * F23 / v,
        -2.0 * F11 * L0 * L0 / v - s * 2.0 * F33 / v,
    ];
    let mut a = DMatrix::zeros(4, 4);
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    for j in 0..4 {
        a[(2, j)] = row_y[j] / M;
        a[(3, j)] = row_p[j] / IZ;
    }
    a
}

/// The least damped eigenvalue (re, im >= 0).
fn dominant(c: Case, v: f64) -> (f64, f64) {
    let ev = textbook(c, v).complex_eigenvalues();
    let z = ev.iter().max_by(|a, b| a.re.total_cmp(&b.re)).unwrap();
    (z.re, z.im.abs())
}

/// The linear critical speed by bisection on the sign of the least damped real part.
fn critical_speed(c: Case) -> f64 {
    let (mut lo, mut hi) = (1.0, 2000.0);
    assert!(dominant(c, hi).0 > 0.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if dominant(c, mid).0 < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Growth rate (from successive peaks of |y|, ln ratio per second) and frequency of y after `after`.
fn growth_and_frequency(r: &Recording, after: f64) -> (f64, f64) {
    let (t, y) = (&r.time, col(r, "ws.y"));
    let ups = up_crossings(t, &y, after);
    assert!(ups.len() >= 4, "too few cycles: {ups:?}");
    let n = ups.len() - 1;
    let period = (ups[n] - ups[0]) / n as f64;
    // Peak of y in the first and the last full cycle.
    let peak = |a: f64, b: f64| {
        t.iter()
            .zip(&y)
            .filter(|(ti, _)| **ti >= a && **ti < b)
            .map(|(_, v)| v.abs())
            .fold(0.0, f64::max)
    };
    let (p0, p1) = (peak(ups[0], ups[1]), peak(ups[n - 1], ups[n]));
    ((p1 / p0).ln() / (ups[n - 1] - ups[0]), 1.0 / period)
}

#[test]
fn klingel_wavelength_of_a_free_conical_wheelset() {
    // A free wheelset (no springs) with large creep coefficients runs on Klingel's kinematic
    // sinusoid, wavelength 2π √(r0 l0/λ) (Klingel 1883), whatever the speed.
    for lambda in [0.05, 0.2] {
        let c = Case {
            lambda,
            ky: 0.0,
            kpsi: 0.0,
            spin: false,
            grav: false,
        };
        let v = 5.0;
        let want = 2.0 * std::f64::consts::PI * (R0 * L0 / lambda).sqrt();
        let end = 2.2 * want / v;
        let r = run(&wheelset_model(c, v, end, 1.0e-4, json!({})));
        let ups = up_crossings(&r.time, &col(&r, "ws.y"), 0.0);
        assert!(ups.len() >= 2, "{ups:?}");
        let got = (ups[1] - ups[0]) * v;
        // The inertia of the wheelset lengthens the wavelength by ~ (m V²/(2 f22)) terms: 1e-4 here.
        assert!(
            (got / want - 1.0).abs() < 2e-3,
            "λ {lambda}: {got} m vs Klingel {want} m"
        );
    }
}

#[test]
fn suspended_wheelset_hunts_above_the_independent_critical_speed() {
    let cases = [
        Case {
            lambda: 0.1,
            ky: 2.0e5,
            kpsi: 1.0e6,
            spin: false,
            grav: false,
        },
        Case {
            lambda: 0.3,
            ky: 2.0e5,
            kpsi: 1.0e6,
            spin: false,
            grav: false,
        },
        Case {
            lambda: 0.3,
            ky: 2.0e5,
            kpsi: 1.0e6,
            spin: true,
            grav: false,
        },
        Case {
            lambda: 0.3,
            ky: 2.0e5,
            kpsi: 1.0e6,
            spin: false,
            grav: true,
        },
        Case {
            lambda: 0.3,
            ky: 2.0e5,
            kpsi: 1.0e6,
            spin: true,
            grav: true,
        },
        Case {
            lambda: 0.15,
            ky: 1.0e5,
            kpsi: 4.0e6,
            spin: true,
            grav: true,
        },
    ];
    for c in cases {
        let vc = critical_speed(c);
        for factor in [0.97, 1.03] {
            let v = vc * factor;
            let (re, im) = dominant(c, v);
            let f = im / (2.0 * std::f64::consts::PI);
            let end = 14.0 / f;
            let r = run(&wheelset_model(c, v, end, 2.0e-4, json!({})));
            let (sigma, freq) = growth_and_frequency(&r, 4.0 / f);
            let tag = format!(
                "λ {} ky {} kψ {} spin {} grav {} at {factor} Vc = {v:.2} m/s",
                c.lambda, c.ky, c.kpsi, c.spin, c.grav
            );
            assert_eq!(
                sigma > 0.0,
                factor > 1.0,
                "{tag}: growth {sigma}, eigenvalue {re}"
            );
            // Growth rate and hunting frequency of the run against the eigenvalue: the peak
            // estimate is good to a few per cent of the rate, the frequency to 0.5 %.
            assert!(
                (sigma - re).abs() < 0.08 * re.abs() + 0.02,
                "{tag}: growth {sigma} vs {re}"
            );
            assert!((freq / f - 1.0).abs() < 5e-3, "{tag}: {freq} Hz vs {f} Hz");
        }
    }
}

/// Last value of a column.
fn last(r: &Recording, name: &str) -> f64 {
    *col(r, name).last().unwrap()
}

#[test]
fn suspended_wheelset_curves_to_the_quasi_static_solution_and_the_rolling_line() {
    // Steady curving without spin creep or cant deficiency (the wheelset's own mass carries no
    // centrifugal load here: the `curvature` parameter bends only the rails). Quasi-static
    // equations (Wickens 2003, sec. 6.2), with ψ relative to the track tangent:
    //   lateral: 2 f22 ψ - ky y = 0;  yaw: -2 f11 l0 (λ y/r0 + l0 κ) - kψ ψ = 0,
    // which tend to the pure-rolling line y = -r0 l0 κ/λ, ψ = 0 as the springs soften.
    let kappa = 1.0 / 600.0;
    for (lambda, ky, kpsi) in [(0.15, 2.0e5, 1.0e6), (0.3, 1.0e4, 1.0e4)] {
        let c = Case {
            lambda,
            ky,
            kpsi,
            spin: false,
            grav: false,
        };
        let a = DMatrix::from_row_slice(
            2,
            2,
            &[-ky, 2.0 * F22, -2.0 * F11 * L0 * lambda / R0, -kpsi],
        );
        let b = DVector::from_row_slice(&[0.0, 2.0 * F11 * L0 * L0 * kappa]);
        let x = a.lu().solve(&b).unwrap();
        // Started at the quasi-static solution, the wheelset stays there: any residual force
        // would set it oscillating about its own equilibrium (an offset of that size).
        let mut m = wheelset_model(c, 10.0, 3.0, 2.0e-4, json!({"curvature": kappa}));
        m["initial"] = json!({"type": "values", "displacements": {"ws.y": x[0], "ws.rz": x[1]}});
        let r = run(&m);
        for (name, want) in [("ws.y", x[0]), ("ws.rz", x[1])] {
            let dev = col(&r, name)
                .iter()
                .map(|v| (v - want).abs())
                .fold(0.0, f64::max);
            assert!(
                dev < 1e-5 * want.abs() + 1e-15,
                "λ {lambda}: {name} strays {dev} from {want}"
            );
        }
        let y = x[0];
        let rolling = -R0 * L0 * kappa / lambda;
        if ky < 1e5 {
            assert!(
                (y / rolling - 1.0).abs() < 0.02,
                "soft: {y} vs pure rolling {rolling}"
            );
        } else {
            assert!(
                y.abs() < rolling.abs(),
                "stiff springs hold it inside the rolling line"
            );
        }
    }
}

#[test]
fn two_axle_bogie_curves_to_the_quasi_static_solution() {
    // A bogie frame (y, ψ) with two wheelsets at x = ±a on primary springs (lateral ky at the
    // axle, yaw kψ), in a left curve of radius 500 m, linear creep, no spin. All y, ψ in the
    // vehicle frame (the tangent at the bogie centre); wheelset i reads its rails at x_i, so
    // relative to them it sits at y_i - κ x_i²/2 with yaw ψ_i - κ x_i. Quasi-static balance:
    //   wheelset: 2 f22 (ψ_i - κ x_i) - ky e_i = 0,
    //             -2 f11 l0 (λ (y_i - κ x_i²/2)/r0 + l0 κ) - kψ (ψ_i - ψ_b) = 0,
    //   bogie:    Σ ky e_i = 0,  Σ (x_i ky e_i + kψ (ψ_i - ψ_b)) = 0,  e_i = y_i - y_b - x_i ψ_b.
    let (kappa, a, lambda, ky, kpsi) = (1.0 / 500.0, 1.25, 0.2, 5.0e6, 2.0e7);
    let xs = [a, -a];
    // Unknowns [y1, ψ1, y2, ψ2, yb, ψb].
    let mut m = DMatrix::<f64>::zeros(6, 6);
    let mut rhs = DVector::<f64>::zeros(6);
    for (i, &x) in xs.iter().enumerate() {
        let (yi, pi) = (2 * i, 2 * i + 1);
        // e_i coefficients.
        let e = |m: &mut DMatrix<f64>, row: usize, s: f64| {
            m[(row, yi)] += s;
            m[(row, 4)] -= s;
            m[(row, 5)] -= s * x;
        };
        m[(yi, pi)] += 2.0 * F22;
        rhs[yi] += 2.0 * F22 * kappa * x;
        e(&mut m, yi, -ky);
        m[(pi, yi)] += -2.0 * F11 * L0 * lambda / R0;
        rhs[pi] +=
            -2.0 * F11 * L0 * lambda / R0 * kappa * x * x / 2.0 + 2.0 * F11 * L0 * L0 * kappa;
        m[(pi, pi)] -= kpsi;
        m[(pi, 5)] += kpsi;
        e(&mut m, 4, ky);
        e(&mut m, 5, ky * x);
        m[(5, pi)] += kpsi;
        m[(5, 5)] -= kpsi;
    }
    let sol = m.lu().solve(&rhs).unwrap();
    let ws = |name: &str, x: f64| {
        json!({"type": "wheelset", "name": format!("{name}_wheels"), "node": name, "position": x,
               "conicity": lambda, "r0": R0, "l0": L0, "wheel_load": Q, "curvature": kappa,
               "creep_coefficients": [F11, F22, F23, F33], "spin_creep": false, "saturation": "linear"})
    };
    let mut elements = vec![
        json!({"type": "mass", "node": "bogie", "mass": 2600.0, "inertia": [0.0, 0.0, 1800.0]}),
    ];
    for (name, x) in [("ws1", a), ("ws2", -a)] {
        elements.push(json!({"type": "mass", "node": name, "mass": M, "inertia": [0.0, 0.0, IZ]}));
        elements.push(ws(name, x));
        elements.push(
            json!({"type": "spring", "direction": "y", "k": ky, "c": 2.0e4,
            "a": {"node": "bogie", "offset": [x, 0.0, 0.0]}, "b": {"node": name}}),
        );
        elements.push(
            json!({"type": "spring", "direction": "rz", "k": kpsi, "c": 1.0e4,
            "a": {"node": "bogie"}, "b": {"node": name}}),
        );
    }
    let model = json!({
        "units": "SI",
        "nodes": [{"name": "bogie", "components": ["y", "rz"]}, {"name": "ws1", "components": ["y", "rz"]},
                  {"name": "ws2", "components": ["y", "rz"]}],
        "elements": elements,
        "options": {"integrator": {"method": "rk4"}, "step": 2.0e-4, "end_time": 6.0, "speed": 15.0},
        "outputs": {"interval": 0.01, "channels": ["ws1.y", "ws1.rz", "ws2.y", "ws2.rz", "bogie.y", "bogie.rz"]}
    });
    let r = run(&model);
    let names = ["ws1.y", "ws1.rz", "ws2.y", "ws2.rz", "bogie.y", "bogie.rz"];
    for (k, n) in names.iter().enumerate() {
        let got = last(&r, n);
        assert!(
            (got - sol[k]).abs() < 1e-4 * sol.abs().max(),
            "{n}: {got} vs {}",
            sol[k]
        );
    }
    // With linear creep and no cant deficiency the two axles' angles of attack (yaw against
    // the local tangent) are equal and opposite, and not zero: the stiff primary yaw springs
    // keep the wheelsets from reaching the radial position.
    let aoa = |k: usize| sol[2 * k + 1] - kappa * xs[k];
    assert!(
        aoa(0).abs() > 1e-4 && (aoa(0) + aoa(1)).abs() < 1e-9 * aoa(0).abs(),
        "{} {}",
        aoa(0),
        aoa(1)
    );
}

const FLANGE_DEG: f64 = 70.0;
const MU: f64 = 0.3;
const WS_MASS: f64 = 1250.0;

/// A wheelset with elastic (Hertz) treads and a flange at 70 degrees, held by a stiff yaw spring
/// at an angle of attack of +20 mrad (heading to the left: every contact's lateral creep
/// saturates and points to the left, on the left flange up the flange), started in its static
/// equilibrium (the creep alone already puts it on the left flange), then pushed to the left by
/// a lateral force at the axle rising linearly to `push` over 1 s and held to 1.5 s.
fn flange_model(push: f64) -> Value {
    json!({
        "units": "SI",
        "nodes": [{"name": "ws", "components": ["y", "z", "rx", "rz"]}],
        "elements": [
            {"type": "mass", "node": "ws", "mass": WS_MASS, "inertia": [700.0, 0.0, 700.0]},
            {"type": "wheelset", "name": "w", "node": "ws", "conicity": 0.05, "r0": 0.45, "l0": 0.75,
             "creep_coefficients": [1.0e7, 1.0e7, 0.0, 0.0], "spin_creep": false, "saturation": "she",
             "friction": MU, "normal_damping": 2.0e5,
             "flange": {"clearance": 0.005, "angle": FLANGE_DEG.to_radians(), "stiffness": 5.0e7}},
            {"type": "spring", "direction": "y", "k": 1.0, "b": {"node": "ws"}},
            {"type": "spring", "direction": "rz", "k": 1.0e8, "c": 1.0e5, "preload": -1.0e8 * 0.02,
             "b": {"node": "ws"}}
        ],
        "forces": [{"node": "ws", "direction": "y",
                    "history": {"type": "ramp", "value": push, "start": 0.0, "end": 1.0}}],
        "options": {"integrator": {"method": "rk4"}, "step": 1.0e-4, "end_time": 1.5, "speed": 20.0,
                    "gravity": true},
        "initial": {"type": "static"},
        "outputs": {"interval": 1.0e-3, "channels": ["ws.y", "ws.z", "w.left_YQ", "w.left_n",
                    "w.left_flange_n", "w.nadal", "w.left_Q", "w.right_Q"]}
    })
}

#[test]
fn a_wheel_climbs_the_flange_above_nadals_limit_and_not_below() {
    // Nadal (1908): a wheel on its flange at angle δ, with the friction up the flange saturated
    // (a positive angle of attack), climbs once Y/Q > (tan δ - μ)/(1 + μ tan δ): 1.342 here.
    let t = FLANGE_DEG.to_radians().tan();
    let nadal = (t - MU) / (1.0 + MU * t);
    let weight = WS_MASS * 9.80665;
    // Below: pushed with 0.6 W. In quasi-static two-point contact the roll balance about the
    // axle (every lateral contact force acts r0 below it, their sum -P) moves r0 P / (2 l0) of
    // load to the left wheel, and the left wheel's Y is the push plus the right tread's
    // saturated creep force μ Q_R (it pulls the axle to the left too):
    //   Q_L = W/2 + r0 P/(2 l0),  Q_R = W/2 - r0 P/(2 l0),  Y_L/Q_L = (P + μ Q_R)/Q_L.
    let push = 0.6 * weight;
    let r = run(&flange_model(push));
    assert!((last(&r, "w.nadal") - nadal).abs() < 1e-12);
    let shift = 0.45 * push / (2.0 * 0.75);
    let (q_l, q_r) = (0.5 * weight + shift, 0.5 * weight - shift);
    let want = (push + MU * q_r) / q_l;
    let yq = last(&r, "w.left_YQ");
    assert!(yq < nadal, "Y/Q {yq} vs Nadal {nadal}");
    assert!(
        (yq / want - 1.0).abs() < 3e-3,
        "Y/Q {yq} vs quasi-static {want}"
    );
    assert!((last(&r, "w.left_Q") / q_l - 1.0).abs() < 3e-3);
    assert!((last(&r, "w.right_Q") / q_r - 1.0).abs() < 3e-3);
    assert!(
        last(&r, "w.left_flange_n") > 0.0 && last(&r, "w.left_n") > 0.0,
        "two-point contact"
    );
    // The wheelset stays on its treads through the hold: z is the Hertz sink (tens of μm).
    let z_max = col(&r, "ws.z").iter().copied().fold(f64::MIN, f64::max);
    assert!(z_max < 0.0, "the wheelset stays down: z up to {z_max}");
    // Above: pushed toward 1.5 W. The left tread unloads as the flange takes the load, and
    // lifts when the wheel's Y/Q reaches Nadal's limit; from there the wheel rides up the
    // flange (z grows by centimetres and keeps growing).
    let r = run(&flange_model(1.5 * weight));
    let (time, z, n_tread, yq) = (
        &r.time,
        col(&r, "ws.z"),
        col(&r, "w.left_n"),
        col(&r, "w.left_YQ"),
    );
    let lift = n_tread
        .iter()
        .position(|n| *n == 0.0)
        .expect("the left tread lifts");
    assert!(
        (yq[lift] / nadal - 1.0).abs() < 0.01,
        "Y/Q at lift-off {} (t = {}) vs Nadal {nadal}",
        yq[lift],
        time[lift]
    );
    assert!(yq[..lift].iter().all(|v| *v < yq[lift]), "Y/Q rises to it");
    assert!(z[lift] < 0.0, "not climbing before: z {}", z[lift]);
    let (z_end, z_before) = (*z.last().unwrap(), z[z.len() - 101]);
    assert!(z_end > 0.01 && z_end > z_before, "climbed: z {z_end}");
}

/// Normal damping acts on the whole approach rate: a wheelset moving to the left into its
/// flange at y' compresses the flange at (sin δf + λ cos δf) y' (the gap (c - y) sin δf closes
/// and the rolling-contact roll λ y/l0 lifts the left wheel by λ y, seen at cos δf), so the
/// flange force is k p + c_n (sin δf + λ cos δf) y' with p = λ y cos δf - (c - y) sin δf.
/// (Before, only the wheel's own heave and roll rates were damped: a flange impact was not.)
#[test]
fn normal_damping_damps_the_flange_closing() {
    let (lambda, clearance, k, c_n, y0, v0) = (0.05, 0.005, 5.0e7, 2.0e5, 0.0055, 0.1);
    let delta: f64 = FLANGE_DEG.to_radians();
    let model = json!({
        "units": "SI",
        "nodes": [{"name": "ws", "components": ["y", "z", "rx", "rz"]}],
        "elements": [
            {"type": "mass", "node": "ws", "mass": WS_MASS, "inertia": [700.0, 0.0, 700.0]},
            {"type": "wheelset", "name": "w", "node": "ws", "conicity": lambda, "r0": 0.45, "l0": 0.75,
             "creep_coefficients": [1.0e7, 1.0e7, 0.0, 0.0], "normal_damping": c_n,
             "flange": {"clearance": clearance, "angle": delta, "stiffness": k}}
        ],
        "options": {"integrator": {"method": "rk4"}, "step": 1.0e-6, "end_time": 1.0e-5, "speed": 20.0},
        "initial": {"type": "values", "displacements": {"ws.y": y0}, "velocities": {"ws.y": v0}},
        "outputs": {"interval": 1.0e-5, "channels": ["w.left_flange_n"]}
    });
    let r = run(&model);
    let p = lambda * y0 * delta.cos() - (clearance - y0) * delta.sin();
    let want = k * p + c_n * (delta.sin() + lambda * delta.cos()) * v0;
    let got = col(&r, "w.left_flange_n")[0];
    assert!((got / want - 1.0).abs() < 1e-6, "{got} vs {want}");
}

/// A free wheelset (y, z, rx, rz and the spin ry, no springs) on Hertz contact with Kalker's
/// creep: the static start sinks it by Hertz's closed form. With the rail's transverse radius
/// equal to the wheel's rolling radius the two curvature sums are equal, a circular contact of
/// a sphere of radius R = r0 on a plane: Q = C_H δ^1.5 with C_H = (4/3) E* √R and
/// E* = E / (2 (1 - ν²)) (Johnson, Contact Mechanics, 1985, eq. 4.22), Q = m g / 2 per wheel.
/// On main the solve failed: at the unloaded start Kalker's coefficients are zero, and the spin
/// angle never has stiffness (a singular Jacobian).
#[test]
fn static_start_sinks_a_wheelset_by_hertz_closed_form() {
    let (m, r0, e, nu): (f64, f64, f64, f64) = (1250.0, 0.45, 2.1e11, 0.28);
    for ry in [false, true] {
        let mut comps = vec!["y", "z", "rx", "rz"];
        if ry {
            comps.push("ry");
        }
        let model = json!({
            "units": "SI",
            "nodes": [{"name": "ws", "components": comps}],
            "elements": [
                {"type": "mass", "node": "ws", "mass": m, "inertia": [700.0, 100.0, 700.0]},
                {"type": "wheelset", "name": "w", "node": "ws", "conicity": 0.1, "r0": r0, "l0": 0.75,
                 "rail_radius": r0, "youngs_modulus": e, "poisson": nu}
            ],
            "options": {"integrator": {"method": "rk4"}, "step": 1.0e-4, "end_time": 0.01,
                        "speed": 20.0, "gravity": true},
            "initial": {"type": "static"},
            "outputs": {"interval": 1.0e-3, "channels": ["ws.z", "ws.y", "w.left_n", "w.right_n"]}
        });
        let r = run(&model);
        let es = e / (2.0 * (1.0 - nu * nu));
        let q = m * 9.80665 / 2.0;
        let delta = (q / (4.0 / 3.0 * es * r0.sqrt())).powf(2.0 / 3.0);
        let z = col(&r, "ws.z")[0];
        assert!(
            (-z / delta - 1.0).abs() < 1e-9,
            "spin DOF {ry}: z {z} vs Hertz -{delta}"
        );
        assert!((col(&r, "w.left_n")[0] / q - 1.0).abs() < 1e-9);
        // And it stays there (the equilibrium is one of the dynamics too).
        let drift = col(&r, "ws.z")
            .iter()
            .map(|v| (v - z).abs())
            .fold(0.0, f64::max);
        assert!(drift < 1e-6 * delta, "drift {drift}");
    }
}

/// A gauge irregularity reaches each wheel: with the gauge narrowed by g (each rail |g|/2
/// closer to the centre) a centred wheelset sits |g|/2 toward the flange on BOTH wheels, so on
/// the linear geometry both rolling radii are r0 + λ |g|/2, both longitudinal creepages
/// -λ |g|/(2 r0), and once |g|/2 passes the clearance c both flanges carry
/// k (λ |g|/2 cos δf - (c - |g|/2) sin δf) (each wheel's rolling-contact roll λ y/l0 lifts it by
/// λ |g|/2). On the profile pair both tread contact points move toward the flange, as the
/// contact table at ±|g|/2 puts them. (Before, the gauge variation was not applied to the
/// wheelset at all.)
#[test]
fn a_gauge_narrowing_moves_both_wheels_toward_their_flanges() {
    let (lambda, c, k, delta) = (0.2, 0.003, 2.0e7, 1.2f64);
    let model = |g: f64, extra: Value| {
        let mut ws = json!({"type": "wheelset", "name": "w", "node": "ws", "conicity": lambda,
            "r0": R0, "l0": L0, "wheel_load": Q, "creep_coefficients": [F11, F22, F23, F33],
            "saturation": "linear", "flange": {"clearance": c, "angle": delta, "stiffness": k}});
        for (key, val) in extra.as_object().unwrap() {
            ws[key] = val.clone();
        }
        json!({
            "units": "SI",
            "nodes": [{"name": "ws", "components": ["y", "rz"]}],
            "elements": [{"type": "mass", "node": "ws", "mass": M, "inertia": [0.0, 0.0, IZ]}, ws],
            "roughness": [{"type": "table_x", "name": "g", "points": [[-1.0e4, g], [1.0e4, g]]}],
            "track": {"segments": [{"type": "tangent", "length": 1.0e4}],
                      "irregularities": {"gauge": "g"}},
            "options": {"integrator": {"method": "rk4"}, "step": 1.0e-4, "end_time": 1.0e-3, "speed": 20.0},
            "outputs": {"interval": 1.0e-3, "channels": ["w.left_radius", "w.right_radius", "w.left_xi",
                        "w.right_xi", "w.left_flange_n", "w.right_flange_n", "w.left_contact_y",
                        "w.right_contact_y"]}
        })
    };
    let first = |r: &Recording, n: &str| col(r, n)[0];
    for g in [-0.004, -0.008] {
        let r = run(&model(g, json!({})));
        let half = -g / 2.0;
        for side in ["left", "right"] {
            let radius = first(&r, &format!("w.{side}_radius"));
            assert!(
                (radius - (R0 + lambda * half)).abs() < 1e-12,
                "{g} {side}: {radius}"
            );
            let xi = first(&r, &format!("w.{side}_xi"));
            assert!(
                (xi + lambda * half / R0).abs() < 1e-12,
                "{g} {side}: ξ {xi}"
            );
            let n = first(&r, &format!("w.{side}_flange_n"));
            let p = lambda * half * delta.cos() - (c - half) * delta.sin();
            let want = if p > 0.0 { k * p } else { 0.0 };
            assert!(
                (n - want).abs() < 1e-6 * (k * c),
                "{g} {side}: flange {n} vs {want}"
            );
        }
    }
    // The profile pair (S1002 on 60E1): each tread point where the table puts a wheelset offset
    // by |g|/2 toward that wheel's flange, both moved inward from the centred position.
    let g = -0.004;
    let centred = run(&model(0.0, json!({"profiles": {}})));
    let narrow = run(&model(g, json!({"profiles": {}})));
    let (l0c, r0c) = (
        first(&centred, "w.left_contact_y"),
        first(&centred, "w.right_contact_y"),
    );
    let (l, r) = (
        first(&narrow, "w.left_contact_y"),
        first(&narrow, "w.right_contact_y"),
    );
    assert!(
        l < l0c - 1e-4 && r > r0c + 1e-4,
        "left {l0c} -> {l}, right {r0c} -> {r}"
    );
    // Offsetting the wheelset itself by +|g|/2 on the nominal gauge puts the left wheel where the
    // narrowing does (relative to its rail, which moved by g/2).
    let mut shifted = model(0.0, json!({"profiles": {}}));
    shifted["initial"] = json!({"type": "values", "displacements": {"ws.y": -g / 2.0}});
    let s = run(&shifted);
    let (a, b) = (first(&s, "w.left_radius"), first(&narrow, "w.left_radius"));
    assert!(
        (a - b).abs() < 1e-12,
        "left wheel: shifted {a} vs narrowed {b}"
    );
}

/// The creepages in a clothoid (dκ/ds = 1/(L R)) of a wheelset at rest in the vehicle frame
/// (y = ψ = 0) a distance x ahead of the frame's origin. The frame turns at V κ0 (κ0 the
/// curvature at the origin, κ1 = κ0 + x/(L R) at the wheelset); the wheelset's rails there are
/// turned by θ = x (κ0 + κ1)/2 and offset by y_r = x² (2 κ0 + κ1)/6 (the exact integrals of a
/// linear curvature). So, each term alone (δ = 0, no spin DOF):
/// - lateral: the wheelset moves across its rails at V κ0 x - V θ and is yawed -θ against
///   them, η = κ0 x (not κ1 x);
/// - spin: the absolute yaw rate over V, φ = κ0;
/// - longitudinal, conicity 0: ξ = -s l0 κ0 (the frame's yaw rate at the contact's lever);
///   conicity λ: also the rolling-radius term -s λ (-y_r)/r0 of the offset.
///
/// (Contact angles held at 0: ε = 0.) Before, κ1 was taken for the frame's rotation, θ = κ1 x and
/// y_r = κ1 x²/2.
#[test]
fn creepages_in_a_transition_follow_the_frames_rotation() {
    let (radius, length, x) = (500.0, 200.0, 10.0);
    // The origin 50 m into the transition.
    let k0 = 50.0 / (length * radius);
    let k1 = (50.0 + x) / (length * radius);
    for lambda in [0.0, 0.2] {
        let model = json!({
            "units": "SI",
            "nodes": [{"name": "ws", "components": ["y", "rz"]}],
            "elements": [
                {"type": "mass", "node": "ws", "mass": M, "inertia": [0.0, 0.0, IZ]},
                {"type": "wheelset", "name": "w", "node": "ws", "conicity": lambda, "r0": R0,
                 "l0": L0, "wheel_load": Q, "creep_coefficients": [F11, F22, F23, F33],
                 "saturation": "linear", "position": x, "contact_angle_parameter": 0.0}
            ],
            "track": {"start": -150.0, "segments": [
                {"type": "tangent", "length": 100.0},
                {"type": "transition", "length": length},
                {"type": "curve", "length": 1000.0, "radius": radius}]},
            "options": {"integrator": {"method": "rk4"}, "step": 1.0e-4, "end_time": 1.0e-3, "speed": 20.0},
            "outputs": {"interval": 1.0e-3, "channels": ["w.left_xi", "w.right_xi", "w.left_eta",
                        "w.right_eta", "w.left_spin", "w.right_spin"]}
        });
        let r = run(&model);
        let first = |n: &str| col(&r, n)[0];
        let y_r = x * x * (2.0 * k0 + k1) / 6.0;
        for (side, s) in [("left", 1.0), ("right", -1.0)] {
            let eta = first(&format!("w.{side}_eta"));
            assert!(
                (eta - k0 * x).abs() < 1e-12,
                "λ {lambda} {side}: η {eta} vs {}",
                k0 * x
            );
            let spin = first(&format!("w.{side}_spin"));
            assert!(
                (spin - k0).abs() < 1e-12,
                "λ {lambda} {side}: φ {spin} vs {k0}"
            );
            let xi = first(&format!("w.{side}_xi"));
            let want = -s * L0 * k0 - s * lambda * (-y_r) / R0;
            assert!(
                (xi - want).abs() < 1e-12,
                "λ {lambda} {side}: ξ {xi} vs {want}"
            );
        }
    }
}
