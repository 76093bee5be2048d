//! Tests that need the hooks into the assembled system that only unit tests have
//! ([`Simulation::system_mut`], `System::drop_moving_terms`): moved here from
//! tests/validation_guideway.rs and tests/problems.rs so that the shipped library has neither.

use super::Simulation;
use crate::output::csv::Recording;
use serde_json::{json, Value};
use std::f64::consts::PI;
use std::path::Path;

fn sim(model: Value) -> Simulation {
    Simulation::from_json_str(&model.to_string(), Path::new("."), "test.json").unwrap()
}

/// Run and return (time, channels) sampled at the output interval.
fn run(model: Value) -> Recording {
    sim(model).run(|_| {}).unwrap()
}

fn load(name: &str) -> Simulation {
    Simulation::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("examples")
            .join(name),
    )
    .unwrap()
}

fn col(r: &Recording, c: &str) -> Vec<f64> {
    r.column(c).unwrap_or_else(|| panic!("no channel {c}"))
}

fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |m: f64, x| m.max(x.abs()))
}

// The span fixture of tests/validation_guideway.rs, one file for both.
#[path = "../../tests/common/span.rs"]
mod span;
use span::{span_model, L, MPL};

/// A mass rigidly riding on the deck (a massive contact point: C(t) rows under the mass, so
/// the C' and C'' terms carry the Coriolis and centripetal inertia of the moving mass) against
/// the same mass on a very stiff spring (mass on an independent DOF: no C' or C'' terms reach the
/// mass): the two converge as the spring stiffens. Dropping the C' and C'' terms changes the
/// answer by far more than that difference.
#[test]
fn moving_mass_needs_the_c_dot_terms() {
    let mv = 0.3 * MPL * L; // a heavy moving mass makes the convective terms visible
    let v = 60.0;
    let t_end = L / v;
    let step = t_end / 20000.0;
    let g = 9.80665;
    let rigid = {
        let mut m = span_model(
            3,
            v,
            vec![json!({"name": "car", "components": ["z"]})],
            vec![json!({"type": "mass", "name": "car_mass", "node": "car", "mass": mv})],
            vec![json!({"type": "guideway", "dof": "car.z", "guideway": "line", "x0": 0.0})],
            t_end,
            step,
            json!({"method": "rk4"}),
        );
        m["options"]["gravity"] = json!(true);
        m
    };
    // The stiff spring's own frequency must stay far above the deck's: k = mv * (2 pi 400 Hz)^2.
    let k = mv * (2.0 * PI * 400.0f64).powi(2);
    let sprung = {
        let mut m = span_model(
            3,
            v,
            vec![
                json!({"name": "car", "components": ["z"]}),
                json!({"name": "road", "components": ["z"]}),
            ],
            vec![
                json!({"type": "mass", "name": "car_mass", "node": "car", "mass": mv}),
                json!({"type": "spring", "name": "stiff", "a": {"node": "road"}, "b": {"node": "car"}, "direction": "z", "k": k, "c": 2.0 * 0.7 * (k * mv).sqrt()}),
            ],
            vec![json!({"type": "guideway", "dof": "road.z", "guideway": "line", "x0": 0.0})],
            t_end,
            step / 4.0,
            json!({"method": "rk4"}),
        );
        m["options"]["gravity"] = json!(true);
        m["initial"] = json!({"type": "values", "displacements": {"car.z": -mv * g / k}});
        m
    };
    let a = run(rigid.clone());
    let b = run(sprung);
    let mut s = sim(rigid);
    s.system_mut().drop_moving_terms(true);
    let c = s.run(|_| {}).unwrap();
    let (ma, mb, mc) = (
        a.column("deck.midspan").unwrap(),
        b.column("deck.midspan").unwrap(),
        c.column("deck.midspan").unwrap(),
    );
    let peak = ma.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let d_ab = ma
        .iter()
        .zip(&mb)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    let d_ac = ma
        .iter()
        .zip(&mc)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    // The stiff spring's static compression (mg/k ~ 1.6e-7 of the deck deflection scale) and its
    // fast mode bound the difference: allow 2 % of the peak.
    assert!(
        d_ab < 0.02 * peak,
        "rigid vs stiff-sprung: {d_ab:e}, peak {peak:e}"
    );
    assert!(
        d_ac > 5.0 * d_ab && d_ac > 0.03 * peak,
        "dropping C', C'': {d_ac:e} vs {d_ab:e} (peak {peak:e})"
    );
}

/// The paper: the multistep methods "should be very efficient ... however, some difficulties have
/// been encountered when applying these to moving vehicles on elevated guideways". Their history
/// spans the support crossings, where the contact forces' derivatives jump. Restarting at the known
/// crossing times removes the trouble: with restarts ABM and Nordsieck agree with a converged
/// solution far better than the same methods with the history carried across.
#[test]
fn multistep_methods_restart_at_support_crossings() {
    let base = load("problem2_elevated_guideway.json").model().clone();
    let with = |method: serde_json::Value, step: f64| {
        let mut v = serde_json::to_value(&base).unwrap();
        v["options"]["integrator"] = method;
        v["options"]["step"] = serde_json::json!(step);
        v["outputs"]["channels"] = serde_json::json!(["front_left_road.z", "body.z"]);
        // Its plots name channels left out here (a model error since plots are checked at load).
        v["outputs"]["plots"] = serde_json::json!([]);
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
        Simulation::from_json_str(&v.to_string(), &dir, "p2.json").unwrap()
    };
    let reference = with(serde_json::json!({"method": "rk4"}), 2.5e-5)
        .run(|_| {})
        .unwrap();
    let r = col(&reference, "front_left_road.z");
    let err = |rec: &Recording| {
        max_abs(
            col(rec, "front_left_road.z")
                .iter()
                .zip(&r)
                .map(|(a, b)| a - b),
        )
    };
    for m in [
        serde_json::json!({"method": "abm", "order": 4}),
        serde_json::json!({"method": "nordsieck", "order": 4}),
    ] {
        let restarted = with(m.clone(), 2e-4).run(|_| {}).unwrap();
        let mut carried = with(m.clone(), 2e-4);
        carried.system_mut().clear_events();
        let carried = carried.run(|_| {}).unwrap();
        let (e1, e2) = (err(&restarted), err(&carried));
        assert!(
            e1 * 10.0 < e2,
            "{m}: error {e1:e} with restarts, {e2:e} without"
        );
    }
}
