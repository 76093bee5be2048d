//! `options.speed_dof`: the frame's speed integrated from a tractive/braking force and the
//! Davis resistance, against the closed forms of m v' = F - a - b v - c v². The frame's position
//! is read where a model sees it: a DOF prescribed from a roughness function of x that is x
//! itself (`table_x` through the origin with slope 1), so road.z = x0 + ∫ v dt and its
//! velocity channel is v.
//!
//! Between the nodes (`step` apart, 0.01 s by default) the speed is linear, as in a
//! `speed_table`: exact at the nodes, off by at most Δ² max|v''|/8 between them, and the position
//! by at most t Δ² max|v''|/12 (the trapezoid rule); the tests use those bounds.

use guideway::Simulation;
use serde_json::{json, Value};
use std::path::Path;

const M: f64 = 4.0e4; // kg

fn model(speed_dof: Value, end: f64) -> Value {
    json!({
        "units": "SI",
        "nodes": [{"name": "body", "components": ["z"]}, {"name": "road", "components": ["z"]}],
        "elements": [
            {"type": "mass", "node": "body", "mass": 100.0},
            {"type": "spring", "a": {"node": "road"}, "b": {"node": "body"}, "direction": "z", "k": 1.0e4, "c": 100.0}
        ],
        "roughness": [{"name": "x", "type": "table_x", "points": [[-1.0e5, -1.0e5], [1.0e5, 1.0e5]]}],
        "constraints": [{"type": "prescribed", "dof": "road.z", "function": "x", "x0": 0.0}],
        "options": {"integrator": {"method": "rk4"}, "step": 1.0e-3, "end_time": end, "speed_dof": speed_dof},
        "outputs": {"interval": 0.05, "channels": ["road.z", "road.z.vel"]}
    })
}

/// (t, x, v) at the output points.
fn run(speed_dof: Value, end: f64) -> Vec<(f64, f64, f64)> {
    let m = model(speed_dof, end);
    let mut sim = Simulation::from_json_str(&m.to_string(), Path::new("."), "dof.json").unwrap();
    let rec = sim.run(|_| {}).unwrap();
    let (x, v) = (
        rec.column("road.z").unwrap(),
        rec.column("road.z.vel").unwrap(),
    );
    rec.time
        .iter()
        .enumerate()
        .map(|(i, &t)| (t, x[i], v[i]))
        .collect()
}

fn error(speed_dof: Value, end: f64) -> guideway::ModelError {
    let m = model(speed_dof, end);
    match Simulation::from_json_str(&m.to_string(), Path::new("."), "dof.json") {
        Err(guideway::Error::Model(e)) => e,
        other => panic!("expected a model error, got {:?}", other.err()),
    }
}

fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol * want.abs().max(1.0),
        "{what}: {got} vs {want}"
    );
}

/// Constant force, no resistance: v = v0 + F t/m, x = v0 t + F t²/2m.
#[test]
fn a_constant_force_accelerates_uniformly() {
    let (v0, f) = (10.0, 2.0e4);
    let rows = run(json!({"v0": v0, "mass": M, "force": f}), 20.0);
    assert!(rows.len() > 300);
    for &(t, x, v) in &rows {
        close(v, v0 + f * t / M, 1e-12, "v");
        // The table_x reading x carries rounding at its 1e5 m ends: 2e-11 m.
        assert!(
            (x - (v0 * t + f * t * t / (2.0 * M))).abs() < 1e-10,
            "x at {t}"
        );
    }
}

/// Linear resistance only: v = v0 e^(-bt/m), x = v0 m/b (1 - e^(-bt/m)); second order in the
/// node step (v'' = (b/m)² v).
#[test]
fn linear_resistance_decays_exponentially() {
    let (v0, b) = (40.0, 2.0e3);
    for step in [0.01, 0.005] {
        let rows = run(
            json!({"v0": v0, "mass": M, "davis": [0.0, b, 0.0], "step": step}),
            30.0,
        );
        let vpp = (b / M) * (b / M) * v0;
        let mut worst: f64 = 0.0;
        for &(t, x, v) in &rows {
            let e = (-b * t / M).exp();
            let ex = x - v0 * M / b * (1.0 - e);
            assert!(
                (v - v0 * e).abs() <= step * step * vpp / 8.0 + 1e-12,
                "v at {t}"
            );
            assert!(
                ex.abs() <= t * step * step * vpp / 12.0 + 1e-9,
                "x at {t}: {ex:e}"
            );
            worst = worst.max(ex.abs());
        }
        // Not vacuous: the trapezoid error is there, at about the bound's size.
        assert!(
            worst > 0.3 * 30.0 * step * step * vpp / 12.0 * (-b * 30.0 / M).exp(),
            "{worst:e}"
        );
    }
}

/// Constant force against a + c v² from rest: v = V tanh(c V t/m), x = (m/c) ln cosh(c V t/m),
/// V = sqrt((F - a)/c) the terminal speed, reached to 1e-6 after 10 time constants.
#[test]
fn tractive_force_against_davis_resistance_reaches_the_terminal_speed() {
    let (f, a, c): (f64, f64, f64) = (6.0e4, 4.0e3, 10.0);
    let vt = ((f - a) / c).sqrt();
    let tau = M / (c * vt);
    let rows = run(
        json!({"v0": 0.0, "mass": M, "force": f, "davis": [a, 0.0, c]}),
        10.0 * tau,
    );
    for &(t, x, v) in &rows {
        let u = c * vt * t / M;
        // |v''| = 2 V (cV/m)² sech² tanh <= 0.77 c² V³/m²; the bounds of the module doc at Δ = 0.01 s.
        let vpp = 0.77 * c * c * vt.powi(3) / (M * M);
        assert!(
            (v - vt * u.tanh()).abs() <= 1e-4 * vpp / 8.0 + 1e-12,
            "v at {t}"
        );
        assert!(
            (x - M / c * u.cosh().ln()).abs() <= t * 1e-4 * vpp / 12.0 + 1e-9,
            "x at {t}"
        );
    }
    close(rows.last().unwrap().2, vt, 1e-6, "terminal speed");
    // With all three Davis terms the terminal speed is the root of c v² + b v + a = F.
    let b: f64 = 500.0;
    let vt = (-b + (b * b + 4.0 * c * (f - a)).sqrt()) / (2.0 * c);
    let rows = run(
        json!({"v0": 0.0, "mass": M, "force": f, "davis": [a, b, c]}),
        12.0 * tau,
    );
    close(
        rows.last().unwrap().2,
        vt,
        1e-6,
        "terminal speed, a + b v + c v²",
    );
}

/// Braking to rest: v = v0 - B t/m until t_s = m v0/B, then the frame stays at rest at
/// x = m v0²/2B: at rest a braking force does not push the frame backwards.
#[test]
fn braking_stops_the_frame_and_it_stays_stopped() {
    let (v0, brake) = (30.0, 6.0e4);
    let ts = M * v0 / brake;
    let rows = run(
        json!({"v0": v0, "mass": M, "force_table": {"against": "time", "points": [[0.0, -brake], [100.0, -brake]]}}),
        ts + 5.0,
    );
    for &(t, x, v) in &rows {
        if t < ts - 0.02 {
            close(v, v0 - brake * t / M, 1e-9, "v");
            close(x, v0 * t - brake * t * t / (2.0 * M), 1e-9, "x");
        } else if t > ts + 0.02 {
            assert_eq!(v, 0.0, "at rest at t = {t}");
            // The stop falls inside one node interval, where the speed is linear between the
            // nodes: the position is off by at most (node step) × (speed change) / 8.
            close(x, M * v0 * v0 / (2.0 * brake), 1e-5, "stopping distance");
        }
    }
}

/// A force table against time: its breakpoints are nodes (and events), and the speed is the
/// integral of the piecewise-linear force.
#[test]
fn a_force_table_against_time_is_integrated_piece_by_piece() {
    // F = 0 until 1 s, ramps to 4e4 N at 3 s, constant after: v = v0 + ∫F/m.
    let pts = json!([[1.0, 0.0], [3.0, 4.0e4]]);
    let v0 = 5.0;
    let rows = run(
        json!({"v0": v0, "mass": M, "step": 0.3, "force_table": {"against": "time", "points": pts}}),
        6.0,
    );
    let want = |t: f64| {
        let k = 4.0e4 / 2.0 / M; // slope of F/m
        if t <= 1.0 {
            v0
        } else if t <= 3.0 {
            v0 + 0.5 * k * (t - 1.0) * (t - 1.0)
        } else {
            v0 + 2.0 * k + 4.0e4 / M * (t - 3.0)
        }
    };
    for &(t, _, v) in &rows {
        let node = [1.0, 3.0].contains(&t) || ((t / 0.3).round() * 0.3 - t).abs() < 1e-9;
        // Exact at the nodes; between them off by at most Δ² max|v''|/8, v'' = F'/m = 0.5.
        let tol = if node {
            1e-12
        } else {
            0.3 * 0.3 * 0.5 / 8.0 + 1e-12
        };
        assert!((v - want(t)).abs() <= tol, "v at {t}: {v} vs {}", want(t));
    }
    let m = model(
        json!({"v0": v0, "mass": M, "step": 0.3, "force_table": {"against": "time", "points": pts}}),
        6.0,
    );
    let sim = Simulation::from_json_str(&m.to_string(), Path::new("."), "dof.json").unwrap();
    for b in [1.0, 3.0, 0.3, 0.6] {
        assert!(
            sim.events().iter().any(|&e| (e - b).abs() < 1e-12),
            "{b} in {:?}",
            sim.events()
        );
    }
}

#[test]
fn bad_speed_dofs_are_refused_with_path_and_value() {
    let e = error(json!({"v0": 10.0, "mass": -5.0}), 1.0);
    assert_eq!(e.path, "$.options.speed_dof.mass");
    assert!(e.to_string().contains("-5"), "{e}");
    let e = error(
        json!({"v0": 10.0, "mass": M, "davis": [0.0, -1.0, 0.0]}),
        1.0,
    );
    assert_eq!(e.path, "$.options.speed_dof.davis[1]");
    let e = error(json!({"v0": -1.0, "mass": M}), 1.0);
    assert_eq!(e.path, "$.options.speed_dof.v0");
    let e = error(
        json!({"v0": 1.0, "mass": M, "force_table": {"against": "speed", "points": [[2.0, 1.0], [1.0, 0.0]]}}),
        1.0,
    );
    assert_eq!(e.path, "$.options.speed_dof.force_table.points[1][0]");
    // A run length that would allocate too many nodes is refused before anything is built.
    let e = error(json!({"v0": 1.0, "mass": M, "step": 1e-9}), 1.0);
    assert_eq!(e.path, "$.options.speed_dof.step");
    assert!(e.to_string().contains("limit"), "{e}");
    // Not with a speed or a speed table.
    let mut m = model(json!({"v0": 1.0, "mass": M}), 1.0);
    m["options"]["speed"] = json!(3.0);
    let e = Simulation::from_json_str(&m.to_string(), Path::new("."), "dof.json")
        .err()
        .unwrap();
    assert!(e.to_string().contains("$.options.speed"), "{e}");
    m["options"]["speed"] = json!(0.0);
    m["options"]["speed_table"] = json!({"points": [[0.0, 1.0]]});
    let e = Simulation::from_json_str(&m.to_string(), Path::new("."), "dof.json")
        .err()
        .unwrap();
    assert!(e.to_string().contains("$.options.speed_dof"), "{e}");
}

/// The curved track sees the same motion: in a curve of radius R the uncompensated lateral
/// acceleration of a mass is v(t)² / R with v = v0 + F t/m from the speed DOF.
#[test]
fn the_track_follows_the_speed_dof() {
    let (v0, f, r) = (20.0, 2.0e4, 800.0);
    let m = json!({
        "units": "SI",
        "nodes": [{"name": "body", "components": ["y"]}],
        "elements": [
            {"type": "mass", "name": "car", "node": "body", "mass": 1000.0},
            {"type": "spring", "b": {"node": "body"}, "direction": "y", "k": 1.0e6, "c": 1.0e4}
        ],
        "track": {"segments": [{"type": "curve", "length": 1.0e4, "radius": r}]},
        "options": {"integrator": {"method": "rk4"}, "step": 1.0e-3, "end_time": 10.0,
                    "speed_dof": {"v0": v0, "mass": M, "force": f}},
        "outputs": {"interval": 0.1, "channels": ["car.lateral_acc"]}
    });
    let mut sim = Simulation::from_json_str(&m.to_string(), Path::new("."), "dof.json").unwrap();
    let rec = sim.run(|_| {}).unwrap();
    let a = rec.column("car.lateral_acc").unwrap();
    for (i, &t) in rec.time.iter().enumerate() {
        let v: f64 = v0 + f * t / M;
        close(a[i], v * v / r, 1e-12, "lateral_acc");
    }
}
