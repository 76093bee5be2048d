//! ISO 2631-1:1997 frequency weightings: analog definitions, exact magnitude, and a digital
//! realization (bilinear transform with prewarping, cascaded biquads) that runs sample by sample.
//!
//! Each weighting is the product of (ISO 2631-1:1997 Annex A; parameters as in ISO 8041:2005
//! Table, which is the same set):
//!
//! - band limiting high-pass `s² / (s² + ω1/Q1 s + ω1²)` and low-pass
//!   `ω2² / (s² + ω2/Q2 s + ω2²)`, 2nd-order Butterworth (Q1 = Q2 = 1/√2);
//! - acceleration-velocity transition `(s + ω3) ω4² / (ω3 (s² + ω4/Q4 s + ω4²))`
//!   (without the `(s + ω3)/ω3` factor when f3 = ∞, and absent when f3 = f4 = ∞);
//! - upward step `(s² + ω5/Q5 s + ω5²) / (s² + ω6/Q6 s + ω6²)` (absent when f5 = f6 = ∞),
//!   whose gain goes from (ω5/ω6)² at low frequency to 1 at high frequency.
//!
//! | | f1 | f2 | f3 | f4 | Q4 | f5 | Q5 | f6 | Q6 |
//! |---|---|---|---|---|---|---|---|---|---|
//! | Wk | 0.4 | 100 | 12.5 | 12.5 | 0.63 | 2.37 | 0.91 | 3.35 | 0.91 |
//! | Wd | 0.4 | 100 | 2.0 | 2.0 | 0.63 | ∞ | | ∞ | |
//! | Wc | 0.4 | 100 | 8.0 | 8.0 | 0.63 | ∞ | | ∞ | |
//! | We | 0.4 | 100 | 1.0 | 1.0 | 0.63 | ∞ | | ∞ | |
//! | Wj | 0.4 | 100 | ∞ | ∞ | | 3.75 | 0.91 | 5.32 | 0.91 |
//! | Wf | 0.08 | 0.63 | ∞ | 0.25 | 0.86 | 0.0625 | 0.80 | 0.10 | 0.80 |
//!
//! (frequencies in Hz; taken from the ISO 8041 parameter table as reproduced in the Larson Davis
//! HVM200 reference manual, Table 3.1, which also gives the same MATLAB realization.)

use super::MetricsError;
use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, SQRT_2};

/// An ISO 2631-1 frequency weighting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub enum Weighting {
    /// z (vertical) seated, standing, recumbent: health, comfort, perception.
    Wk,
    /// x, y (horizontal).
    Wd,
    /// x on the seat back.
    Wc,
    /// Rotational.
    We,
    /// Vertical under the head, recumbent.
    Wj,
    /// Motion sickness (z, 0.1 to 0.5 Hz).
    Wf,
}

/// Parameters of a weighting (Hz); `None` is ∞ (the factor is absent).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightingParams {
    pub f1: f64,
    pub f2: f64,
    pub f3: Option<f64>,
    pub f4: Option<f64>,
    pub q4: f64,
    pub f5: Option<f64>,
    pub q5: f64,
    pub f6: Option<f64>,
    pub q6: f64,
}

/// Q of the band-limiting Butterworth filters.
const Q_BAND: f64 = std::f64::consts::FRAC_1_SQRT_2;

impl Weighting {
    /// The standard's parameters for this weighting.
    pub fn params(self) -> WeightingParams {
        let p = |f1, f2, f3, f4, q4, f5, q5, f6, q6| WeightingParams {
            f1,
            f2,
            f3,
            f4,
            q4,
            f5,
            q5,
            f6,
            q6,
        };
        match self {
            Weighting::Wk => p(
                0.4,
                100.0,
                Some(12.5),
                Some(12.5),
                0.63,
                Some(2.37),
                0.91,
                Some(3.35),
                0.91,
            ),
            Weighting::Wd => p(0.4, 100.0, Some(2.0), Some(2.0), 0.63, None, 1.0, None, 1.0),
            Weighting::Wc => p(0.4, 100.0, Some(8.0), Some(8.0), 0.63, None, 1.0, None, 1.0),
            Weighting::We => p(0.4, 100.0, Some(1.0), Some(1.0), 0.63, None, 1.0, None, 1.0),
            Weighting::Wj => p(
                0.4,
                100.0,
                None,
                None,
                1.0,
                Some(3.75),
                0.91,
                Some(5.32),
                0.91,
            ),
            Weighting::Wf => p(
                0.08,
                0.63,
                None,
                Some(0.25),
                0.86,
                Some(0.0625),
                0.80,
                Some(0.10),
                0.80,
            ),
        }
    }

    /// Name as the standard writes it.
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::Wc => "Wc",
            Weighting::We => "We",
            Weighting::Wj => "Wj",
            Weighting::Wf => "Wf",
        }
    }

    /// The analog factors as second-order sections (numerator, denominator in ascending powers of
    /// s) with the frequency (rad/s) each is prewarped at in the digital realization.
    pub fn sections(self) -> Vec<AnalogSection> {
        let p = self.params();
        let w = |f: f64| 2.0 * PI * f;
        let (w1, w2) = (w(p.f1), w(p.f2));
        let mut s = vec![
            AnalogSection {
                num: [0.0, 0.0, 1.0],
                den: [w1 * w1, w1 / Q_BAND, 1.0],
                prewarp: w1,
                band_limit_low_pass: false,
            },
            AnalogSection {
                num: [w2 * w2, 0.0, 0.0],
                den: [w2 * w2, w2 / Q_BAND, 1.0],
                prewarp: w2,
                band_limit_low_pass: true,
            },
        ];
        if let Some(f4) = p.f4 {
            let w4 = w(f4);
            let num = match p.f3 {
                Some(f3) => [w4 * w4, w4 * w4 / w(f3), 0.0],
                None => [w4 * w4, 0.0, 0.0],
            };
            s.push(AnalogSection {
                num,
                den: [w4 * w4, w4 / p.q4, 1.0],
                prewarp: w4,
                band_limit_low_pass: false,
            });
        }
        if let (Some(f5), Some(f6)) = (p.f5, p.f6) {
            let (w5, w6) = (w(f5), w(f6));
            s.push(AnalogSection {
                num: [w5 * w5, w5 / p.q5, 1.0],
                den: [w6 * w6, w6 / p.q6, 1.0],
                prewarp: (w5 * w6).sqrt(),
                band_limit_low_pass: false,
            });
        }
        s
    }

    /// Complex response H(j 2π f) of the analog weighting.
    pub fn response(self, f: f64) -> Complex<f64> {
        let s = Complex::new(0.0, 2.0 * PI * f);
        self.sections().iter().map(|sec| sec.eval(s)).product()
    }

    /// Exact magnitude |H(j 2π f)| of the analog weighting.
    pub fn magnitude(self, f: f64) -> f64 {
        self.response(f).norm()
    }
}

/// One analog second-order factor `(n0 + n1 s + n2 s²)/(d0 + d1 s + d2 s²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalogSection {
    pub num: [f64; 3],
    pub den: [f64; 3],
    /// Prewarping frequency, rad/s.
    pub prewarp: f64,
    /// True for the 100 Hz band-limiting low-pass, which the digital filter may leave out.
    pub band_limit_low_pass: bool,
}

impl AnalogSection {
    fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        let n = self.num[0] + s * self.num[1] + s * s * self.num[2];
        let d = self.den[0] + s * self.den[1] + s * s * self.den[2];
        n / d
    }
}

/// A digital biquad in transposed direct form II; its two state values are the filter's memory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Biquad {
    pub b: [f64; 3],
    /// Denominator a1, a2 (a0 = 1).
    pub a: [f64; 2],
    pub state: [f64; 2],
}

impl Biquad {
    /// Bilinear transform `s = c (1 − z⁻¹)/(1 + z⁻¹)`, `c = ω_p / tan(ω_p T/2)`: the digital
    /// response equals the analog one exactly at ω_p.
    fn bilinear(sec: &AnalogSection, dt: f64) -> Biquad {
        let c = sec.prewarp / (sec.prewarp * dt / 2.0).tan();
        let z = |p: &[f64; 3]| {
            let (p0, p1, p2) = (p[0], p[1] * c, p[2] * c * c);
            [p0 + p1 + p2, 2.0 * (p0 - p2), p0 - p1 + p2]
        };
        let (n, d) = (z(&sec.num), z(&sec.den));
        Biquad {
            b: [n[0] / d[0], n[1] / d[0], n[2] / d[0]],
            a: [d[1] / d[0], d[2] / d[0]],
            state: [0.0; 2],
        }
    }

    /// One sample through the section.
    pub fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.state[0];
        self.state[0] = self.b[1] * x - self.a[0] * y + self.state[1];
        self.state[1] = self.b[2] * x - self.a[1] * y;
        y
    }

    /// Digital response at f (Hz) for sample interval dt.
    pub fn response(&self, f: f64, dt: f64) -> Complex<f64> {
        let z1 = Complex::from_polar(1.0, -2.0 * PI * f * dt);
        let n = self.b[0] + z1 * self.b[1] + z1 * z1 * self.b[2];
        let d = 1.0 + z1 * self.a[0] + z1 * z1 * self.a[1];
        n / d
    }
}

/// A weighting as a running digital filter (state is a plain value: clone it to snapshot).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WeightingFilter {
    pub weighting: Weighting,
    pub dt: f64,
    /// Prewarping frequency (rad/s) of each section kept, in order.
    pub prewarp: Vec<f64>,
    pub sections: Vec<Biquad>,
}

/// Sections whose prewarping frequency is above this fraction of the sampling rate cannot be
/// realized by the bilinear transform; only the band-limiting low-pass may be left out for it.
pub(super) const MAX_PREWARP_FRACTION: f64 = 0.45;

impl WeightingFilter {
    /// Designs the filter for sample interval `dt` (s).
    ///
    /// When the sampling rate is below 100 Hz / 0.45 (dt > 4.5 ms for the 100 Hz band limit), the
    /// band-limiting low-pass is left out: it lies above the Nyquist frequency, and below
    /// Nyquist its gain differs from 1 by at most 1 − 1/sqrt(1 + (f_N/f2)⁴), 3 % at 50 Hz.
    pub fn new(weighting: Weighting, dt: f64) -> Result<Self, MetricsError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(MetricsError::SampleInterval { dt });
        }
        let fs = 1.0 / dt;
        let mut sections = Vec::new();
        let mut prewarp = Vec::new();
        for sec in weighting.sections() {
            let fp = sec.prewarp / (2.0 * PI);
            if fp > MAX_PREWARP_FRACTION * fs {
                if sec.band_limit_low_pass {
                    continue;
                }
                return Err(MetricsError::RateTooLow {
                    weighting: weighting.name(),
                    fs,
                    section_hz: fp,
                });
            }
            sections.push(Biquad::bilinear(&sec, dt));
            prewarp.push(sec.prewarp);
        }
        Ok(WeightingFilter {
            weighting,
            dt,
            prewarp,
            sections,
        })
    }

    /// Filters one sample.
    pub fn step(&mut self, x: f64) -> f64 {
        self.sections.iter_mut().fold(x, |v, s| s.step(v))
    }

    /// Zeroes the state.
    pub fn reset(&mut self) {
        for s in &mut self.sections {
            s.state = [0.0; 2];
        }
    }

    /// Filters a whole record from zero state (does not change `self`).
    pub fn filter(&self, values: &[f64]) -> Vec<f64> {
        let mut f = self.clone();
        f.reset();
        values.iter().map(|&v| f.step(v)).collect()
    }

    /// Digital response at f (Hz).
    pub fn response(&self, f: f64) -> Complex<f64> {
        self.sections
            .iter()
            .map(|s| s.response(f, self.dt))
            .product()
    }
}

/// √2, the ratio of a sinusoid's peak to its rms.
pub const PEAK_TO_RMS: f64 = SQRT_2;
