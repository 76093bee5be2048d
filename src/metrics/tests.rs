use super::sperling::{self, Direction, Method};
use super::weighting::{Weighting, WeightingFilter};
use super::*;
use std::f64::consts::PI;

/// ISO 2631-1:1997 Table 3, weighting factors ×1000 at the 1/3-octave bands 0.1 Hz to 400 Hz, as
/// printed (reproduced in a public script that tabulates Table 3; the number of digits matters).
const WK_TABLE: [&str; 37] = [
    "31.2", "48.6", "79.0", "121", "182", "263", "352", "418", "459", "477", "482", "484", "494",
    "531", "631", "804", "967", "1039", "1054", "1036", "988", "902", "768", "636", "513", "405",
    "314", "246", "186", "132", "88.7", "54.0", "28.5", "15.2", "7.90", "3.98", "1.95",
];
const WD_TABLE: [&str; 37] = [
    "62.4", "97.3", "158", "243", "365", "530", "713", "853", "944", "992", "1011", "1008", "968",
    "890", "776", "642", "512", "409", "323", "253", "212", "161", "125", "100", "80.0", "63.2",
    "49.4", "38.8", "29.5", "21.1", "14.1", "8.63", "4.55", "2.43", "1.26", "0.64", "0.31",
];

/// Nominal 1/3-octave frequencies (the table is computed at these, not at 10^(n/10): at 0.125 Hz
/// the two differ by 0.7 %, which on the f² slope is 1.4 % in the factor).
const NOMINAL: [f64; 37] = [
    0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0,
    5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0,
    200.0, 250.0, 315.0, 400.0,
];

/// Half a unit in the last printed digit of a table entry: the table's own rounding.
fn half_unit(entry: &str) -> f64 {
    let decimals = entry.split('.').nth(1).map_or(0, str::len) as i32;
    0.5 * 10f64.powi(-decimals)
}

/// Each analytic |W| ×1000 at the nominal frequency must round to the printed entry: tolerance
/// half a unit of its last digit plus 0.1 % (Wk at 1.25 Hz is 484.55 against 484: the standard's
/// own evaluation differs in the fourth digit). One entry is excepted and reported: Wd at 10 Hz reads 212 in
/// the reproduction we found, while the definition gives 201.7 (neighbours 253 and 161 fit to
/// 0.05 %); 202 is likely the printed value, so that entry is checked against 202.
#[test]
fn magnitudes_match_iso2631_table3() {
    for (w, table) in [(Weighting::Wk, &WK_TABLE), (Weighting::Wd, &WD_TABLE)] {
        let mut worst = 0.0f64;
        for (i, &entry) in table.iter().enumerate() {
            let t: f64 = if w == Weighting::Wd && i == 20 {
                202.0
            } else {
                entry.parse().unwrap()
            };
            let m = 1000.0 * w.magnitude(NOMINAL[i]);
            assert!(
                (m - t).abs() <= half_unit(entry) + 1e-3 * t,
                "{} at {} Hz: {m:.4} vs table {entry}",
                w.name(),
                NOMINAL[i]
            );
            worst = worst.max((m / t - 1.0).abs());
        }
        eprintln!(
            "{}: worst relative deviation from Table 3 {worst:.2e}",
            w.name()
        );
    }
}

/// Spot values from the definitions' limits: Wk → (ω5/ω6)² = 0.5005 below the upward step and
/// above the high-pass (≈ 0.48 at 1 Hz after the high-pass), Wd → 1 near 1 Hz, Wc/We/Wj finite.
#[test]
fn other_weightings_have_the_right_asymptotes() {
    // Above f4 the a-v transition falls as f4²/(f3 f)·... ~ f3/f: at 50 Hz, Wd ≈ 2/50 · |Hl| .
    let hl = |f: f64| 1.0 / (1.0 + (f / 100.0f64).powi(4)).sqrt();
    assert!((Weighting::Wd.magnitude(50.0) / (2.0 / 50.0 * hl(50.0)) - 1.0).abs() < 0.02);
    assert!((Weighting::Wc.magnitude(50.0) / (8.0 / 50.0 * hl(50.0)) - 1.0).abs() < 0.05);
    assert!((Weighting::We.magnitude(20.0) / (1.0 / 20.0) - 1.0).abs() < 0.01);
    // Wj: step gain (3.75/5.32)² = 0.497 at low frequency, 1 at high.
    assert!(
        (Weighting::Wj.magnitude(1.0)
            / ((3.75f64 / 5.32).powi(2) / (1.0 + (0.4f64).powi(4)).sqrt())
            - 1.0)
            .abs()
            < 0.02
    );
    assert!((Weighting::Wj.magnitude(40.0) - hl(40.0)).abs() < 0.01);
    // Wf peaks near 0.16 Hz with gain about 1.
    assert!((Weighting::Wf.magnitude(0.16) - 1.0).abs() < 0.15);
}

/// Steady-state amplitude of y(t) by least squares on sin and cos over the last `periods`.
fn steady_gain(filter: &WeightingFilter, f: f64, dt: f64, settle: f64) -> f64 {
    let n_settle = (settle / dt) as usize;
    let n_fit = ((10.0 / f) / dt).round() as usize;
    let x: Vec<f64> = (0..n_settle + n_fit)
        .map(|i| (2.0 * PI * f * i as f64 * dt).sin())
        .collect();
    let y = filter.filter(&x);
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (i, &yi) in y.iter().enumerate().skip(n_settle) {
        let (s, c) = (2.0 * PI * f * i as f64 * dt).sin_cos();
        ss += s * s;
        sc += s * c;
        cc += c * c;
        ys += yi * s;
        yc += yi * c;
    }
    let det = ss * cc - sc * sc;
    let (a, b) = ((ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det);
    (a * a + b * b).sqrt()
}

/// Digital steady-state gain vs analog magnitude. The bilinear map with prewarping at ω_p makes
/// the digital response at ω equal to the analog one at ω(1 + δ), δ ≈ (ω² − ω_p²)T²/12; each
/// 2nd-order section's log-magnitude slope is at most 2, so |Δ|H|/|H|| ≤ 2 Σ|δ_i| (+ 1e-3 for
/// the fit over 10 periods after settling).
#[test]
fn digital_filter_gain_matches_analog() {
    for &fs in &[1000.0, 10_000.0] {
        let dt = 1.0 / fs;
        for w in [
            Weighting::Wk,
            Weighting::Wd,
            Weighting::Wc,
            Weighting::We,
            Weighting::Wj,
        ] {
            let filt = WeightingFilter::new(w, dt).unwrap();
            let freqs: &[f64] = if fs > 5000.0 {
                &[1.0, 8.0, 63.0]
            } else {
                &[0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0]
            };
            for &f in freqs {
                let g = steady_gain(&filt, f, dt, 12.0);
                let om = 2.0 * PI * f;
                let delta: f64 = filt
                    .prewarp
                    .iter()
                    .map(|wp| ((om * om - wp * wp) * dt * dt / 12.0).abs())
                    .sum();
                let tol = 2.0 * delta + 1e-3;
                let an = w.magnitude(f);
                assert!(
                    (g / an - 1.0).abs() < tol,
                    "{} fs {fs} f {f}: digital {g} analog {an} tol {tol}",
                    w.name()
                );
            }
        }
    }
}

/// a_w of A sin(2πft) = A/√2 |W(f)|. The record is 60 s; the start from zero state adds a
/// transient that decays within ~2 s (slowest pole: the 0.4 Hz high-pass, τ = 1/(ζω1) = 0.56 s)
/// and changes the mean square by well under 1 %; with the digital error (< 0.3 % at fs = 1 kHz
/// up to 16 Hz) the tolerance is 1 %.
#[test]
fn weighted_rms_of_sinusoids() {
    let dt = 1e-3;
    for (w, f) in [
        (Weighting::Wk, 1.0),
        (Weighting::Wk, 5.0),
        (Weighting::Wk, 16.0),
        (Weighting::Wd, 1.0),
        (Weighting::Wd, 4.0),
    ] {
        let a = 0.7;
        let x: Vec<f64> = (0..60_000)
            .map(|i| a * (2.0 * PI * f * i as f64 * dt).sin())
            .collect();
        let aw = weighted_rms(&x, dt, w).unwrap();
        let expect = a / 2f64.sqrt() * w.magnitude(f);
        assert!(
            (aw / expect - 1.0).abs() < 0.01,
            "{} {f} Hz: {aw} vs {expect}",
            w.name()
        );
    }
}

/// Closed forms for a sinusoid A sin: ∫ A⁴ sin⁴ = 3A⁴T/8, crest √2, running rms → A/√2.
/// Rectangle sums over whole periods are exact for these trigonometric polynomials (to rounding).
#[test]
fn vdv_crest_running_rms_of_sinusoid() {
    let (a, f, dt) = (2.0, 4.0, 1e-3);
    let n = 20_000; // 20 s = 80 periods.
    let x: Vec<f64> = (0..n)
        .map(|i| a * (2.0 * PI * f * i as f64 * dt).sin())
        .collect();
    let t = n as f64 * dt;
    assert!((vdv(&x, dt) / (a * (3.0 * t / 8.0).powf(0.25)) - 1.0).abs() < 1e-9);
    // The largest sample misses the crest by at most half a sample: 1 − cos(π f dt) = 8e-5.
    assert!((crest_factor(&x) - 2f64.sqrt()).abs() < 2e-4);
    assert!((rms(&x) - a / 2f64.sqrt()).abs() < 1e-9);
    // Exponential τ = 1 s on sin²: the mean square ripples by (A²/2)/sqrt(1 + (2ωτ)²) ≈ 2 %
    // at 4 Hz, so the max (MTVV) exceeds A/√2 by ≈ 1 %: allow 2 %.
    let m = mtvv(&x, dt);
    assert!(
        m > a / 2f64.sqrt() && m < 1.02 * a / 2f64.sqrt(),
        "MTVV {m}"
    );
    let lin = running_rms_linear(&x, dt, 1.0);
    assert!(
        (lin[n - 1] - a / 2f64.sqrt()).abs() < 1e-6,
        "linear running rms over 4 whole periods"
    );
    let mut r = RunningRms::new(1.0, dt);
    let last = (0..20_000).map(|_| r.step(-3.0)).last().unwrap();
    assert!((last - 3.0).abs() < 1e-6);
}

/// Sperling for sinusoids: the 1/3-octave spectral form against (a B(f))^0.3; 64 s records, so
/// leakage out of a band (rectangular window, non-integer periods) is < 0.5 % of the energy and
/// Wz ∝ energy^0.15 moves by < 0.1 %: tolerance 0.5 %. The line form on a whole number of periods
/// is exact (tolerance 1e-9).
#[test]
fn sperling_of_sinusoids_matches_closed_form() {
    let dt = 1.0 / 256.0;
    let n = 64 * 256;
    for dir in [Direction::Vertical, Direction::Lateral] {
        for &f in &[0.8, 1.0, 2.5, 4.0, 6.3, 10.0, 20.0] {
            let a = 0.3; // m/s², 30 cm/s²
            let x: Vec<f64> = (0..n)
                .map(|i| a * (2.0 * PI * f * i as f64 * dt).sin())
                .collect();
            let expect = sperling::wz_sinusoid(a * 100.0, f, dir);
            let got = sperling::wz(&x, dt, dir, Method::ThirdOctave);
            assert!(
                (got / expect - 1.0).abs() < 5e-3,
                "{dir:?} {f} Hz: {got} vs {expect}"
            );
        }
        let f = 2.0; // 128 whole periods in 64 s: one FFT line.
        let x: Vec<f64> = (0..n)
            .map(|i| 0.3 * (2.0 * PI * f * i as f64 * dt).sin())
            .collect();
        let lines = sperling::wz(&x, dt, dir, Method::Lines);
        assert!((lines - sperling::wz_sinusoid(30.0, f, dir)).abs() < 1e-9);
    }
}

/// The smooth B form against Sperling's original tabulated F(f) form: two published forms of the
/// same index. The table is a piecewise power-law fit of B³/f, so they differ by up to 6 % in Wz
/// over 0.5 to 20 Hz (worst: lateral at 0.5 Hz, vertical near 20 Hz) and by < 2.5 % on average;
/// a wrong constant in B (the lateral 1.25 alone is 7 % in Wz) fails the average.
#[test]
fn sperling_smooth_form_agrees_with_table_form() {
    for dir in [Direction::Vertical, Direction::Lateral] {
        let mut sum = 0.0;
        for i in 0..=26 {
            let f = 0.5 * 10f64.powf(i as f64 / 16.4); // 0.5 .. 19 Hz
            let (s, t) = (
                sperling::wz_sinusoid(20.0, f, dir),
                sperling::wz_sinusoid_table(20.0, f, dir),
            );
            assert!((s / t - 1.0).abs() < 0.06, "{dir:?} {f:.2} Hz: {s} vs {t}");
            sum += (s / t - 1.0).abs();
        }
        eprintln!(
            "Sperling smooth vs table form, {dir:?}: mean deviation {:.4}",
            sum / 27.0
        );
        assert!(sum / 27.0 < 0.025);
    }
}

/// A model in inches: values in in/s² with unit_to_m = 0.0254 give the same metrics as m/s².
#[test]
fn channel_metrics_converts_units() {
    let dt = 1e-3;
    let x_m: Vec<f64> = (0..10_000)
        .map(|i| 0.5 * (2.0 * PI * 3.0 * i as f64 * dt).sin())
        .collect();
    let x_in: Vec<f64> = x_m.iter().map(|v| v / 0.0254).collect();
    let a = channel_metrics(&x_m, dt, Axis::Z, 1.0).unwrap();
    let b = channel_metrics(&x_in, dt, Axis::Z, 0.0254).unwrap();
    for (p, q) in [
        (a.rms, b.rms),
        (a.a_w, b.a_w),
        (a.vdv, b.vdv),
        (a.wz, b.wz),
        (a.mtvv, b.mtvv),
    ] {
        assert!((p / q - 1.0).abs() < 1e-12);
    }
    assert_eq!(b.weighting, Weighting::Wk);
    assert_eq!(
        channel_metrics(&x_m, dt, Axis::Y, 1.0).unwrap().weighting,
        Weighting::Wd
    );
}

#[test]
fn report_reads_results_csv() {
    let dt = 2e-3;
    let mut csv = String::from("time,body.z,body.z.acc,body.y.acc,span.midspan_acc\n");
    let mut z = Vec::new();
    for i in 0..5000 {
        let t = i as f64 * dt;
        let az = (2.0 * PI * 5.0 * t).sin();
        z.push(az);
        csv.push_str(&format!(
            "{t},{},{az},{},{}\n",
            0.1 * t,
            0.2 * (2.0 * PI * 1.0 * t).sin(),
            0.0
        ));
    }
    let rep = metrics_report(&csv, None, None, None, 1.0).unwrap();
    assert!(
        rep.contains("body.z.acc") && rep.contains("body.y.acc") && !rep.contains("midspan"),
        "{rep}"
    );
    assert!(rep.contains("Wk") && rep.contains("Wd"));
    let m = channel_metrics(&z, dt, Axis::Z, 1.0).unwrap();
    // At least 6 significant digits: enough to check a figure against another program's.
    assert!(rep.contains(&format!("{:.6e}", m.a_w)), "{rep}");
    // Explicit channel with an override, and errors.
    let only = metrics_report(
        &csv,
        Some(&["span.midspan_acc".to_string()]),
        Some(Axis::Z),
        None,
        1.0,
    )
    .unwrap();
    assert!(only.contains("midspan"));
    assert!(
        metrics_report(&csv, Some(&["nope".to_string()]), None, None, 1.0)
            .unwrap_err()
            .to_string()
            .contains("nope")
    );
    assert!(metrics_report(
        &csv,
        Some(&["span.midspan_acc".to_string()]),
        None,
        None,
        1.0
    )
    .is_err());
    assert!(
        metrics_report("t,a.z.acc\n0,1\n1,2\n", None, None, None, 1.0)
            .unwrap_err()
            .to_string()
            .contains("time")
    );
    assert!(
        metrics_report("time,a.z.acc\n0,1\n1,2\n3,2\n", None, None, None, 1.0)
            .unwrap_err()
            .to_string()
            .contains("uniform")
    );
}

#[test]
fn filter_rejects_too_slow_sampling_and_drops_only_the_band_limit() {
    // 100 Hz sampling: the 100 Hz low-pass is left out, the rest kept.
    let f = WeightingFilter::new(Weighting::Wk, 0.01).unwrap();
    assert_eq!(f.sections.len(), 3);
    // 4 Hz sampling cannot realize Wk's 12.5 Hz transition.
    assert!(WeightingFilter::new(Weighting::Wk, 0.25).is_err());
    assert!(WeightingFilter::new(Weighting::Wk, 0.0).is_err());
}

/// `--weighting`: the report's a_w of a sinusoid A sin(2π f t) under each ISO 2631-1 weighting is
/// |W(f)| A/√2, W the analog weighting (whose magnitude the Table 3 tests above tie to the
/// standard), whatever the channel's axis would choose.
#[test]
fn report_weighting_override_matches_the_analog_weighting_of_a_sinusoid() {
    for (w, f, dt, n) in [
        (Weighting::Wk, 4.0, 1e-3, 200_000),
        (Weighting::Wd, 4.0, 1e-3, 200_000),
        (Weighting::Wc, 4.0, 1e-3, 200_000),
        (Weighting::We, 4.0, 1e-3, 200_000),
        (Weighting::Wj, 4.0, 1e-3, 200_000),
        (Weighting::Wf, 0.25, 1e-2, 200_000),
    ] {
        let amp = 0.7;
        let mut csv = String::from("time,body.y.acc\n");
        for i in 0..n {
            let t = i as f64 * dt;
            csv.push_str(&format!("{t},{}\n", amp * (2.0 * PI * f * t).sin()));
        }
        let rep = metrics_report(&csv, None, None, Some(w), 1.0).unwrap();
        let row = rep.lines().find(|l| l.starts_with("body.y.acc")).unwrap();
        let cells: Vec<&str> = row.split_whitespace().collect();
        assert_eq!(cells[2], w.name(), "{rep}");
        let a_w: f64 = cells[5].parse().unwrap();
        let expect = w.magnitude(f) * amp / 2f64.sqrt();
        assert!(
            (a_w / expect - 1.0).abs() < 2e-3,
            "{}: a_w {a_w} vs |W(f)| A/sqrt 2 = {expect}",
            w.name()
        );
    }
}
