//! The model file's spec of a random roughness profile (`"type": "random"`): spectrum, class, band,
//! seed. [`crate::guideway::spectra`] checks it against the spectra and synthesizes the profile.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Spectrum family of a random profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SpectrumName {
    /// ISO 8608 road classes A to H (vertical only).
    Iso8608,
    /// US FRA track classes 1 to 6.
    Fra,
    /// German high-speed track, `low` or `high` disturbance.
    German,
}

/// Which irregularity of the guideway a profile describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum Component {
    /// Vertical profile (surface, longitudinal level).
    #[default]
    Vertical,
    /// Lateral alignment.
    Alignment,
    /// Cross-level: height of the left rail minus the right one (length).
    CrossLevel,
}

/// Which side of a twin guideway a profile is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// One profile, no twin construction.
    #[default]
    None,
    /// `v + c/2`.
    Left,
    /// `v − c/2`.
    Right,
}

/// How the harmonics' wavenumbers are spread over the band (see the module notes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum Spacing {
    /// Equal bands in Ω; the profile repeats every 2π/ΔΩ.
    #[default]
    Linear,
    /// Equal ratios in Ω; never repeats, sparse at short waves.
    Log,
}

/// What is random in the harmonics (see the module notes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum Synthesis {
    /// Random phases, fixed amplitudes: every seed has exactly the target mean square over a
    /// whole period; not a Gaussian process across seeds.
    #[default]
    RandomPhase,
    /// Random phases and Rayleigh amplitudes (complex Gaussian coefficients): a Gaussian process,
    /// whose mean square over a period scatters across seeds as a real road's would.
    Gaussian,
}

impl Synthesis {
    fn is_default(&self) -> bool {
        *self == Synthesis::default()
    }
}

/// A class as written in the file: `"A"`..`"H"`, `1`..`6` (or `"1"`), `"low"`/`"high"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum ClassValue {
    Number(i64),
    Text(String),
}

impl std::fmt::Display for ClassValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ClassValue::Number(n) => write!(f, "{n}"),
            ClassValue::Text(s) => write!(f, "\"{s}\""),
        }
    }
}

fn default_harmonics() -> usize {
    2000
}

/// Model-file payload of a random roughness profile (`"type": "random"` in the roughness list).
///
/// Example: `{"type": "random", "name": "track", "spectrum": "german", "class": "low",
/// "component": "vertical", "lambda_min": 1.0, "lambda_max": 80.0, "seed": 7}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RandomSpec {
    /// Name by which constraints and guideway lines refer to the profile.
    pub name: String,
    /// Spectrum family.
    pub spectrum: SpectrumName,
    /// Class: ISO 8608 `"A"`..`"H"`, FRA `1`..`6`, German `"low"`/`"high"`.
    pub class: ClassValue,
    /// Irregularity described (default vertical). ISO 8608 has only vertical.
    #[serde(default)]
    pub component: Component,
    /// Shortest wavelength in the band, m (always metres, whatever the model's units).
    pub lambda_min: f64,
    /// Longest wavelength in the band, m.
    pub lambda_max: f64,
    /// Number of harmonics (default 2000).
    #[serde(default = "default_harmonics")]
    pub harmonics: usize,
    /// Wavenumber spacing (default linear).
    #[serde(default)]
    pub spacing: Spacing,
    /// Seed of the random phases (and amplitudes).
    pub seed: u64,
    /// Twin construction: `"left"`/`"right"` give `v ± c/2` (default `"none"`).
    #[serde(default)]
    pub side: Side,
    /// `"random_phase"` (default: fixed amplitudes) or `"gaussian"` (Rayleigh amplitudes too).
    /// Left out of the serialized form when default, so existing models hash as before.
    #[serde(default, skip_serializing_if = "Synthesis::is_default")]
    pub synthesis: Synthesis,
}
