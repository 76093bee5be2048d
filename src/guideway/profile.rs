//! Roughness and prescribed-motion functions: the paper's four (sine in t, sine in x, tables
//! f(t) and g(x)), a smooth bump, and values set from outside (FMU inputs).

use crate::model::table::Table;

/// What a profile is a function of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arg {
    Time,
    Position,
}

/// A scalar function with its first two derivatives with respect to its argument.
#[derive(Debug, Clone)]
pub enum Profile {
    SineT {
        amplitude: f64,
        omega: f64,
        phase: f64,
    },
    SineX {
        amplitude: f64,
        wavenumber: f64,
        phase: f64,
    },
    TableT(Table),
    TableX(Table),
    /// (1 - cos) bump: height h over [start, start + length].
    Bump {
        height: f64,
        length: f64,
        start: f64,
    },
    /// Value of input `k` (held or extrapolated from its derivative).
    Input(usize),
    /// A random profile from a standard spectrum.
    Random(Box<super::spectra::RandomProfile>),
}

impl Profile {
    pub fn arg(&self) -> Arg {
        match self {
            Profile::SineT { .. } | Profile::TableT(_) | Profile::Input(_) => Arg::Time,
            Profile::SineX { .. }
            | Profile::TableX(_)
            | Profile::Bump { .. }
            | Profile::Random(_) => Arg::Position,
        }
    }

    /// Has a second derivative (a mass may ride on it)?
    pub fn is_smooth(&self) -> bool {
        !matches!(
            self,
            Profile::TableT(_) | Profile::TableX(_) | Profile::Input(_)
        )
    }

    /// Value and derivatives at `s` (time or position); inputs come from `input`.
    pub fn eval(&self, s: f64, input: impl Fn(usize) -> (f64, f64)) -> [f64; 3] {
        match self {
            Profile::SineT {
                amplitude: a,
                omega: w,
                phase: p,
            } => sine(*a, *w, *p, s),
            Profile::SineX {
                amplitude: a,
                wavenumber: k,
                phase: p,
            } => sine(*a, *k, *p, s),
            Profile::TableT(t) | Profile::TableX(t) => {
                let (v, d) = t.eval(s);
                [v, d, 0.0]
            }
            Profile::Bump {
                height,
                length,
                start,
            } => {
                let xi = s - start;
                if xi <= 0.0 || xi >= *length {
                    return [0.0, 0.0, 0.0];
                }
                let k = 2.0 * std::f64::consts::PI / length;
                let (sn, cs) = (k * xi).sin_cos();
                [
                    0.5 * height * (1.0 - cs),
                    0.5 * height * k * sn,
                    0.5 * height * k * k * cs,
                ]
            }
            Profile::Input(k) => {
                let (v, d) = input(*k);
                [v, d, 0.0]
            }
            Profile::Random(r) => r.eval(s),
        }
    }

    /// Kinks and ends in the profile's own argument, where derivatives jump.
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Profile::TableT(t) | Profile::TableX(t) => t.breakpoints().to_vec(),
            Profile::Bump { length, start, .. } => vec![*start, start + length],
            _ => Vec::new(),
        }
    }
}

fn sine(a: f64, w: f64, p: f64, s: f64) -> [f64; 3] {
    let (sn, cs) = (w * s + p).sin_cos();
    [a * sn, a * w * cs, -a * w * w * sn]
}
