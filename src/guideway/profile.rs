//! Roughness and prescribed-motion functions as the assembled system evaluates them: the paper's
//! four (sine in t, sine in x, tables f(t) and g(x)), a smooth bump, random profiles and values
//! set from outside (FMU inputs). A formula is the model's [`Roughness`] itself; the others hold
//! what is built from it (a checked table, an input slot, the harmonics).

use super::spectra::RandomProfile;
use crate::error::ModelError;
use crate::model::table::{self, Table};
use crate::model::Arg;
use crate::model::Roughness;

/// A scalar function with its first two derivatives with respect to its argument.
#[derive(Debug, Clone)]
pub enum Profile {
    /// Sine in t, sine in x or a bump: the model's function as written.
    Formula(Roughness),
    TableT(Table),
    TableX(Table),
    /// Value of input `k` (held or extrapolated from its derivative).
    Input(usize),
    /// A random profile from a standard spectrum.
    Random(Box<RandomProfile>),
}

impl Profile {
    /// Build the profile of `spec` (at `path` in `file`; data files relative to `base_dir`).
    /// `input` is the FMU input slot of an `input` function; `per_metre` the model's length
    /// units per metre (random profiles are specified in metres).
    pub fn new(
        spec: &Roughness,
        input: usize,
        per_metre: f64,
        base_dir: &std::path::Path,
        file: &str,
        path: &str,
    ) -> Result<Profile, ModelError> {
        Ok(match spec {
            Roughness::SineT { .. } | Roughness::SineX { .. } => Profile::Formula(spec.clone()),
            Roughness::Bump { length, .. } => {
                crate::model::check::positive(file, &format!("{path}.length"), *length)?;
                Profile::Formula(spec.clone())
            }
            Roughness::TableT {
                points, file: csv, ..
            } => Profile::TableT(table::points_or_file(points, csv, base_dir, file, path)?),
            Roughness::TableX {
                points, file: csv, ..
            } => Profile::TableX(table::points_or_file(points, csv, base_dir, file, path)?),
            Roughness::Random(r) => Profile::Random(Box::new(RandomProfile::from_spec(
                r, per_metre, file, path,
            )?)),
            Roughness::Input { .. } => Profile::Input(input),
        })
    }

    pub fn arg(&self) -> Arg {
        match self {
            Profile::Formula(r) => r.arg(),
            Profile::TableT(_) | Profile::Input(_) => Arg::Time,
            Profile::TableX(_) | Profile::Random(_) => Arg::Position,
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
            // `new` holds only formulas here.
            Profile::Formula(r) => r.formula(s).unwrap_or([f64::NAN; 3]),
            Profile::TableT(t) | Profile::TableX(t) => {
                let (v, d) = t.eval(s);
                [v, d, 0.0]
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
            Profile::Formula(r) => r.formula_breakpoints(),
            _ => Vec::new(),
        }
    }
}
