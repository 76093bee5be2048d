//! `examples/elements/`: one small model per element type of the library, each run through
//! `guideway simulate` and, for the linear elements, checked against its closed-form answer.

mod common;
use common::{gw, root, tmp};
use std::f64::consts::PI;

/// Standard gravity (m/s²), what `"gravity": true` means in SI.
const G: f64 = 9.80665;

/// `guideway simulate examples/elements/<name>.json`: time and the named columns of results.csv.
/// `who` names the output folder apart from other tests' runs of the same example.
fn run(name: &str, who: &str, cols: &[&str]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let out = tmp(&format!("{name}-{who}"));
    let model = root()
        .join("examples/elements")
        .join(format!("{name}.json"));
    let r = gw()
        .arg("simulate")
        .arg(&model)
        .arg("-o")
        .arg(&out)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(
        r.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&r.stderr)
    );
    let text = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let at = |c: &str| {
        let k = header
            .iter()
            .position(|h| *h == c)
            .unwrap_or_else(|| panic!("no {c}"));
        rows.iter().map(|r| r[k]).collect::<Vec<f64>>()
    };
    let _ = std::fs::remove_dir_all(&out);
    (at("time"), cols.iter().map(|c| at(c)).collect())
}

/// Largest |got - want(t)| over the samples.
fn max_err(t: &[f64], got: &[f64], want: impl Fn(f64) -> f64) -> f64 {
    t.iter()
        .zip(got)
        .map(|(&t, &g)| (g - want(t)).abs())
        .fold(0.0, f64::max)
}

#[test]
fn every_registered_element_type_has_an_example_that_uses_it_and_runs() {
    for (ty, _, _) in guideway::elements::REGISTRY {
        let p = root().join("examples/elements").join(format!("{ty}.json"));
        let v: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())),
        )
        .unwrap();
        let uses = v["elements"]
            .as_array()
            .unwrap()
            .iter()
            .any(|e| e["type"] == *ty);
        assert!(uses, "{} has no element of type {ty}", p.display());
        let (t, _) = run(ty, "registry", &[]);
        assert!(t.len() > 1, "{ty}");
    }
}

#[test]
fn mass_example_flies_the_free_fall_parabola_and_spins_at_a_constant_rate() {
    // z = v0 t - g t^2 / 2, ry = w0 t: RK4 integrates a constant acceleration exactly.
    let (t, c) = run("mass", "closed_form", &["body.z", "body.z.vel", "body.ry"]);
    assert!(max_err(&t, &c[0], |t| 4.0 * t - G * t * t / 2.0) < 1e-12);
    assert!(max_err(&t, &c[1], |t| 4.0 - G * t) < 1e-12);
    assert!(max_err(&t, &c[2], |t| 2.5 * t) < 1e-12);
}

#[test]
fn spring_example_oscillates_at_sqrt_k_over_m() {
    // z = z0 cos(w t), w = sqrt(k/m), spring force k z. RK4 at w h = 6.3e-3: phase error
    // ~ w t (w h)^4 / 120 = 2e-10 relative after 1 s.
    let (m, k, z0) = (250.0, 40000.0, 0.05);
    let w = f64::sqrt(k / m);
    let (t, c) = run("spring", "closed_form", &["body.z", "coil.force"]);
    assert!(t.len() == 1001 && (t[1000] - 1.0).abs() < 1e-12);
    assert!(max_err(&t, &c[0], |t| z0 * (w * t).cos()) < 1e-8 * z0);
    assert!(max_err(&t, &c[1], |t| k * z0 * (w * t).cos()) < 1e-8 * k * z0);
}

#[test]
fn damper_example_decays_with_the_closed_form_damped_response() {
    // m z'' + c z' + k z = 0 from z0 at rest: z = z0 e^(-zeta w t) (cos wd t + zeta/sqrt(1 -
    // zeta^2) sin wd t), zeta = c / (2 sqrt(k m)) = 0.075; the damper force is c z'.
    let (m, k, c, z0): (f64, f64, f64, f64) = (400.0, 40000.0, 600.0, 0.05);
    let w = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    assert!((zeta - 0.075).abs() < 1e-15);
    let s = (1.0 - zeta * zeta).sqrt();
    let wd = w * s;
    let z = |t: f64| z0 * (-zeta * w * t).exp() * ((wd * t).cos() + zeta / s * (wd * t).sin());
    let zd = |t: f64| -z0 * w / s * (-zeta * w * t).exp() * (wd * t).sin();
    let (t, col) = run("damper", "closed_form", &["body.z", "shock.force"]);
    assert!(max_err(&t, &col[0], z) < 1e-8 * z0);
    assert!(max_err(&t, &col[1], |t| c * zd(t)) < 1e-8 * c * z0 * w);
    // Log decrement: the release (t = 0) and the next peak (t = Td) are both maxima, and
    // ln(z(0) / z(Td)) = 2 pi zeta / sqrt(1 - zeta^2). z(Td) by linear interpolation between
    // samples (error h^2 z'' / 8 ~ 1e-6 relative at a peak).
    let td = 2.0 * PI / wd;
    let j = t.iter().position(|&x| x >= td).unwrap();
    let f = (td - t[j - 1]) / (t[j] - t[j - 1]);
    let peak = col[0][j - 1] + f * (col[0][j] - col[0][j - 1]);
    let decrement = (col[0][0] / peak).ln();
    let exact = 2.0 * PI * zeta / s;
    assert!(
        (decrement - exact).abs() < 1e-4 * exact,
        "{decrement} vs {exact}"
    );
}

#[test]
fn span_example_vibrates_in_its_modes_at_n_pi_over_l_squared_sqrt_ei_over_m() {
    // Released from q1, q3 at rest: q_n = q_n0 cos(w_n t), w_n = (n pi / L)^2 sqrt(EI / m);
    // midspan = q1 sin(pi/2) + q3 sin(3 pi/2) = q1 - q3. RK4 at w_3 h = 0.067 over 0.5 s:
    // ~1e-5 relative error of q3, so 1e-6 m absolute.
    let (l, ei, mpl) = (24.0, 4.2e10, 9000.0);
    let w = |n: f64| (n * PI / l).powi(2) * f64::sqrt(ei / mpl);
    let q1 = |t: f64| 0.01 * (w(1.0) * t).cos();
    let q3 = |t: f64| 0.002 * (w(3.0) * t).cos();
    let (t, c) = run(
        "span",
        "closed_form",
        &["deck_span.midspan", "deck.q1", "deck.q3"],
    );
    assert!(max_err(&t, &c[1], q1) < 1e-8);
    assert!(max_err(&t, &c[2], q3) < 1e-6);
    assert!(max_err(&t, &c[0], |t| q1(t) - q3(t)) < 1e-6);
}
