//! Results carry their units (results.meta.json), `check` validates what `simulate` does, a
//! restart from a state file continues at the file's time, the step actually used is reported.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn gw() -> Command {
    Command::new(env!("CARGO_BIN_EXE_guideway"))
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("guideway-cc-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    gw().args(args).output().unwrap()
}

fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The a_w column of `guideway metrics` for `channel`.
fn a_w(report: &str, channel: &str) -> f64 {
    let row = report
        .lines()
        .find(|l| l.starts_with(channel))
        .unwrap_or_else(|| panic!("{report}"));
    row.split_whitespace().nth(5).unwrap().parse().unwrap()
}

#[test]
fn metrics_reads_the_units_from_the_results_sidecar() {
    // Problem 2 is in lbf-in-s: read as SI, a_w would be 39.37 times too large (issue 10: 4.82
    // instead of 0.1225).
    let dir = tmp("units");
    let out = dir.join("p2");
    ok(&run(&[
        "simulate",
        example("problem2_elevated_guideway.json").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]));
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.meta.json")).unwrap())
            .unwrap();
    assert_eq!(meta["units"], "lbf-in-s");
    assert_eq!(meta["channels"]["body.z.acc"], "in/s2");
    assert_eq!(meta["model"]["sha256"].as_str().unwrap().len(), 64);
    let csv = out.join("results.csv");
    let csv = csv.to_str().unwrap();
    let bare = ok(&run(&["metrics", csv]));
    let given = ok(&run(&["metrics", csv, "--units", "lbf-in-s"]));
    assert_eq!(bare, given);
    let aw = a_w(&bare, "body.z.acc");
    assert!((aw - 0.1225).abs() < 5e-5, "a_w {aw}");
    // A contradicting --units wins, with a warning naming both.
    let o = run(&["metrics", csv, "--units", "SI"]);
    let si = ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("warning") && err.contains("contradicts") && err.contains("lbf-in-s"),
        "{err}"
    );
    assert!((a_w(&si, "body.z.acc") / aw * 0.0254 - 1.0).abs() < 1e-5);
    // `si` is accepted for SI.
    assert_eq!(ok(&run(&["metrics", csv, "--units", "si"])), si);
    // Without a sidecar the units are unknown: refused, not guessed.
    let lone = dir.join("lone.csv");
    std::fs::copy(csv, &lone).unwrap();
    let o = run(&["metrics", lone.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--units") && err.contains("lone.meta.json"),
        "{err}"
    );
    ok(&run(&[
        "metrics",
        lone.to_str().unwrap(),
        "--units",
        "lbf-in-s",
    ]));
}

#[test]
fn metrics_weighting_option() {
    let dir = tmp("weighting");
    // A 4 Hz sinusoid of amplitude 1 m/s², 100 s at 1 kHz, labelled SI.
    let mut csv = String::from("time,seat.x.acc\n");
    for i in 0..100_000 {
        let t = i as f64 * 1e-3;
        csv.push_str(&format!(
            "{t},{}\n",
            (2.0 * std::f64::consts::PI * 4.0 * t).sin()
        ));
    }
    let p = dir.join("r.csv");
    std::fs::write(&p, csv).unwrap();
    let p = p.to_str().unwrap();
    let wd = ok(&run(&["metrics", p, "--units", "SI"]));
    let wc = ok(&run(&["metrics", p, "--units", "SI", "--weighting", "Wc"]));
    assert!(wc.contains(" Wc "), "{wc}");
    // a_w = |W(4 Hz)| / sqrt 2; Wd at 4 Hz is 0.512 in ISO 2631-1 Table 3, Wc from the
    // standard's formula (Annex A: f1 0.4, f2 100, f3 = f4 = 8 Hz, Q4 0.63).
    let (d, c) = (a_w(&wd, "seat.x.acc"), a_w(&wc, "seat.x.acc"));
    let s2 = std::f64::consts::FRAC_1_SQRT_2;
    assert!((d / (0.512 * s2) - 1.0).abs() < 2e-3, "Wd a_w {d}");
    let wc4 = iso_transition(4.0, 0.4, 100.0, 8.0, 8.0, 0.63);
    assert!(
        (c / (wc4 * s2) - 1.0).abs() < 2e-3,
        "Wc a_w {c} vs {}",
        wc4 * s2
    );
    let o = run(&["metrics", p, "--units", "SI", "--weighting", "Wx"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("Wf"));
}

/// |H(j 2 pi f)| of ISO 2631-1 Annex A's band limit (Butterworth high-pass f1, low-pass f2, Q =
/// 1/sqrt 2) times the acceleration-velocity transition (f3, f4, Q4), by hand.
fn iso_transition(f: f64, f1: f64, f2: f64, f3: f64, f4: f64, q4: f64) -> f64 {
    let q = std::f64::consts::FRAC_1_SQRT_2;
    // |second-order section| with s = j w: (re, im) of the denominator w0^2 - w^2 + j w w0/Q.
    let den = |w0: f64, w: f64, qq: f64| ((w0 * w0 - w * w).powi(2) + (w * w0 / qq).powi(2)).sqrt();
    let w = 2.0 * std::f64::consts::PI * f;
    let (w1, w2, w3, w4) = [f1, f2, f3, f4]
        .map(|x| 2.0 * std::f64::consts::PI * x)
        .into();
    let high = w * w / den(w1, w, q);
    let low = w2 * w2 / den(w2, w, q);
    let trans = (1.0 + (w / w3).powi(2)).sqrt() * w4 * w4 / den(w4, w, q4);
    high * low * trans
}
