//! The paper's three example problems: what each must show (section IV of the paper).

use guideway::output::csv::Recording;
use guideway::Simulation;
use std::path::Path;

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

/// Problem 1: "a most significant feature of the results is the rapid damping of the
/// disturbance". After the wall's 1-inch ramp (0.10-0.35 s) the body's offset from the wall and
/// its yaw die out.
#[test]
fn problem1_lateral_transient_decays() {
    let rec = load("problem1_lateral_transient.json").run(|_| {}).unwrap();
    let (t, y, w, rz) = (
        &rec.time,
        col(&rec, "body.y"),
        col(&rec, "wall.y"),
        col(&rec, "body.rz"),
    );
    let window = |a: f64, b: f64, v: &[f64], r: &[f64]| {
        max_abs(
            t.iter()
                .zip(v.iter().zip(r))
                .filter(|(t, _)| **t >= a && **t < b)
                .map(|(_, (v, r))| v - r),
        )
    };
    let zero = vec![0.0; t.len()];
    let early = window(0.35, 1.0, &y, &w);
    let late = window(2.0, 3.0, &y, &w);
    assert!(early > 0.05, "the ramp must disturb the vehicle: {early}");
    // Decay by more than an order of magnitude within two seconds.
    assert!(
        late < 0.05 * early,
        "offset from the wall: {early} early, {late} late"
    );
    let yaw_early = window(0.1, 1.0, &rz, &zero);
    let yaw_late = window(2.0, 3.0, &rz, &zero);
    assert!(
        yaw_late < 0.05 * yaw_early,
        "yaw: {yaw_early} early, {yaw_late} late"
    );
}

/// Share of a signal's variance above `fc` Hz (Hann-windowed periodogram of the mean-removed
/// record; the window keeps the leakage of the large slow motion out of the high band).
fn share_above(x: &[f64], dt: f64, fc: f64) -> f64 {
    use rustfft::{num_complex::Complex, FftPlanner};
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let n = x.len() as f64;
    let hann = |k: usize| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / n).cos();
    let mut buf: Vec<Complex<f64>> = x
        .iter()
        .enumerate()
        .map(|(k, v)| Complex::new((v - mean) * hann(k), 0.0))
        .collect();
    FftPlanner::new()
        .plan_fft_forward(buf.len())
        .process(&mut buf);
    let n = buf.len();
    let (mut hi, mut all) = (0.0, 0.0);
    for (k, c) in buf.iter().enumerate().take(n / 2 + 1).skip(1) {
        let p = c.norm_sqr();
        all += p;
        if k as f64 / (n as f64 * dt) > fc {
            hi += p;
        }
    }
    hi / all
}

/// Problem 2: "the results illustrate the smoothing action of the vehicle's suspension system":
/// the body's heave varies much more slowly than the guideway deflection under the rear tires.
#[test]
fn problem2_body_is_smoother_than_the_guideway_under_it() {
    let mut sim = load("problem2_elevated_guideway.json");
    let dt = sim.output_interval();
    let rec = sim.run(|_| {}).unwrap();
    // Above the body's bounce (1.2 Hz) and the span-crossing rate (1.26 Hz): what the
    // suspension filters out. The guideway under the tires has cusps at the supports and beam
    // vibration at 3.8 Hz and up.
    let body = share_above(&col(&rec, "body.z"), dt, 3.0);
    for c in ["rear_left_road.z", "rear_right_road.z"] {
        let road = share_above(&col(&rec, c), dt, 3.0);
        assert!(
            body < 0.25 * road,
            "share of variance above 3 Hz: body {body:.2e}, {c} {road:.2e}"
        );
    }
    // No roll under symmetric loading (the paper says so too).
    assert!(max_abs(col(&rec, "body.rx")) < 1e-12);
}

/// Problem 3: with the rotor spinning the pitching induces "a roll component nearly twice as
/// large as the pitch"; with the rotor at rest no roll at all; heave about the same in both.
#[test]
fn problem3_flywheel_turns_pitch_into_roll() {
    let mut spinning = load("problem3_flywheel_bump.json");
    let rec = spinning.run(|_| {}).unwrap();
    let (rx, ry, z) = (
        col(&rec, "body.rx"),
        col(&rec, "body.ry"),
        col(&rec, "body.z"),
    );
    let pitch = max_abs(ry.iter().map(|p| p - ry[0]));
    let roll = max_abs(rx.iter().map(|r| r - rx[0]));
    let ratio = roll / pitch;
    assert!(
        (1.6..2.4).contains(&ratio),
        "roll/pitch = {ratio} (roll {roll}, pitch {pitch})"
    );

    let mut still = load("problem3_flywheel_bump.json");
    let vr = still
        .variables()
        .iter()
        .position(|v| v.name == "spin_rpm")
        .unwrap();
    still.set_real(vr, 0.0).unwrap();
    let rec0 = still.run(|_| {}).unwrap();
    let (rx0, ry0, z0) = (
        col(&rec0, "body.rx"),
        col(&rec0, "body.ry"),
        col(&rec0, "body.z"),
    );
    assert!(
        max_abs(rx0.iter().copied()) < 1e-12,
        "roll with the rotor at rest"
    );
    let pitch0 = max_abs(ry0.iter().map(|p| p - ry0[0]));
    assert!(pitch0 > 0.5 * pitch, "the bump pitches the car: {pitch0}");
    let heave = max_abs(z0.iter().map(|v| v - z0[0]));
    let dz = max_abs(z.iter().zip(&z0).map(|(a, b)| a - b));
    assert!(dz < 0.1 * heave, "heave differs by {dz} (heave {heave})");
}

/// The implicit methods go through `System::residual` (C^T M C a - C^T (F - M Ybar'')), a
/// different path from the explicit methods' `accel`: Newmark on problem 2 agrees with RK4.
#[test]
fn implicit_residual_path_agrees_with_explicit_accel_path() {
    let base = load("problem2_elevated_guideway.json").model().clone();
    let run = |method: serde_json::Value, step: f64| {
        let mut v = serde_json::to_value(&base).unwrap();
        v["options"]["integrator"] = method;
        v["options"]["step"] = serde_json::json!(step);
        v["outputs"]["channels"] = serde_json::json!(["body.z", "rear_left_road.z"]);
        // Its plots name channels left out here (a model error since plots are checked at load).
        v["outputs"]["plots"] = serde_json::json!([]);
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
        Simulation::from_json_str(&v.to_string(), &dir, "p2.json")
            .unwrap()
            .run(|_| {})
            .unwrap()
    };
    let a = run(serde_json::json!({"method": "rk4"}), 2e-4);
    let b = run(serde_json::json!({"method": "newmark"}), 1e-4);
    // Newmark is second order: at 1e-4 s its error on body.z is about 1e-7 in (measured 7e-8).
    let d = max_abs(
        col(&a, "body.z")
            .iter()
            .zip(col(&b, "body.z"))
            .map(|(x, y)| x - y),
    );
    assert!(d < 1e-6, "max |newmark - rk4| on body.z = {d:e}");
}
