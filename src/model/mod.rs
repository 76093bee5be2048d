//! The model file: plain serde types, documented defaults, JSON Schema.
//!
//! A model is one JSON file with APLDYN's input sections (title, nodes, elements, forces,
//! roughness, constraints, options, initial conditions, outputs) plus `guideways` (lines of
//! consecutive spans) and `fmi` (what an exported FMU exposes). An item that does not apply may be
//! left out and gets the default documented on its field. Elements are checked by their own
//! parameter types (see `crate::elements::REGISTRY`); everything else here.

use crate::integrators::Method;
use crate::units::UnitSystem;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::Value;

pub mod check;
pub mod names;
pub mod path;
pub mod plots;
pub mod quantities;
pub mod random;
pub mod table;
pub mod track;
pub mod trains;
pub mod validate;

/// A whole model file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// Title of the run (printed in summaries and plots).
    #[serde(default)]
    pub title: String,
    /// Unit system of every value in the file: "SI" (kg, m, s, N, rad) or "lbf-in-s" (the paper's).
    pub units: UnitSystem,
    /// Nodes: the degrees of freedom.
    pub nodes: Vec<Node>,
    /// Elements (building blocks); each object has a "type" from the element registry and a "name".
    #[serde(default)]
    #[schemars(with = "Vec<serde_json::Map<String, Value>>")]
    pub elements: Vec<Value>,
    /// Guideway lines, each a sequence of consecutive span elements.
    #[serde(default)]
    pub guideways: Vec<GuidewayLine>,
    /// External forces.
    #[serde(default)]
    pub forces: Vec<Force>,
    /// Roughness and prescribed-motion functions, referenced by name from constraints.
    #[serde(default)]
    pub roughness: Vec<Roughness>,
    /// Constraints `Y = C(t) Yc + Y0(t)`.
    #[serde(default)]
    pub constraints: Vec<Constraint>,
    /// Program options.
    #[serde(default)]
    pub options: Options,
    /// Initial conditions (default: all zero).
    #[serde(default)]
    pub initial: Initial,
    /// Output selection.
    #[serde(default)]
    pub outputs: Outputs,
    /// What an exported FMU exposes.
    #[serde(default)]
    pub fmi: Option<FmiSection>,
    /// Moving axle-load trains, expanded into nodes, constraints and forces before typing
    /// (see [`trains`]).
    #[serde(default)]
    pub trains: Vec<trains::Train>,
    /// Curved track: segments, cant and irregularities along the line (see `crate::track`).
    /// Default: straight track without cant.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track: Option<track::TrackSpec>,
}

/// A node: a named set of components, each one DOF.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Node {
    #[schemars(pattern(crate::model::names::NAME_PATTERN))]
    pub name: String,
    /// Components: any of x, y, z, rx, ry, rz, or generalized names (the name rule; not
    /// `vel`, `acc`, `jerk`).
    #[serde(default)]
    #[schemars(inner(pattern(crate::model::names::NAME_PATTERN)))]
    pub components: Vec<String>,
    /// Shorthand for a modal node: adds generalized components q1..qN.
    #[serde(default)]
    pub modes: Option<usize>,
}

/// A guideway line: consecutive spans starting at `start`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GuidewayLine {
    #[schemars(pattern(crate::model::names::NAME_PATTERN))]
    pub name: String,
    /// Position of the first span's left support along the track (length unit). Default 0.
    #[serde(default)]
    pub start: f64,
    /// Names of span elements, in order along the track.
    pub spans: Vec<String>,
    /// Roughness function (of x) of the running surface, added at every contact on this line.
    #[serde(default)]
    pub roughness: Option<String>,
}

/// Where a force acts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Force {
    #[serde(default)]
    #[schemars(pattern(crate::model::names::NAME_PATTERN))]
    pub name: Option<String>,
    /// Node the force acts on.
    pub node: String,
    /// Direction: x, y, z (a force), rx, ry, rz (a moment) or a generalized component.
    pub direction: String,
    /// Point of application relative to the node's reference point (translational forces).
    #[serde(default)]
    pub offset: [f64; 3],
    /// Time history.
    pub history: TimeFunction,
}

/// A node reference with an optional offset of the attachment point from the node's reference
/// point, in body axes (x forward, y left, z up).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Point {
    /// Node name.
    pub node: String,
    /// Offset [x, y, z] of the attachment point from the node's reference point (length unit).
    #[serde(default)]
    pub offset: [f64; 3],
}

/// A scalar function of time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum TimeFunction {
    /// `amplitude * sin(omega t + phase) + mean` (omega in rad/s).
    Sine {
        amplitude: f64,
        omega: f64,
        #[serde(default)]
        phase: f64,
        #[serde(default)]
        mean: f64,
    },
    /// 0 before `time`, `value` from `time` on.
    Step {
        value: f64,
        #[serde(default)]
        time: f64,
    },
    /// 0 before `start`, rising linearly to `value` at `end`, then constant.
    Ramp { value: f64, start: f64, end: f64 },
    /// Constant.
    Constant { value: f64 },
    /// Piecewise-linear table of [t, value] pairs (inline `points` or a CSV `file`).
    Table {
        #[serde(default)]
        points: Vec<[f64; 2]>,
        #[serde(default)]
        file: Option<String>,
    },
}

impl TimeFunction {
    /// Check what the type cannot (a ramp rises over a positive time) and read a table, inline or
    /// from its file (relative to `base_dir`): the checked table, or `None` for a formula.
    pub fn read_table(
        &self,
        base_dir: &std::path::Path,
        file: &str,
        path: &str,
    ) -> Result<Option<table::Table>, crate::error::ModelError> {
        match self {
            TimeFunction::Ramp { start, end, .. }
                if end.partial_cmp(start) != Some(std::cmp::Ordering::Greater) =>
            {
                Err(crate::error::ModelError::new(
                    file,
                    format!("{path}.end"),
                    format!("must be > start ({start}), got {end}"),
                ))
            }
            TimeFunction::Table { points, file: csv } => Ok(Some(table::points_or_file(
                points, csv, base_dir, file, path,
            )?)),
            _ => Ok(None),
        }
    }

    /// Value at `t` of a formula (sine, step, ramp, constant); `None` for a table, which is
    /// evaluated through the [`table::Table`] that [`TimeFunction::read_table`] gives.
    #[inline]
    pub fn formula(&self, t: f64) -> Option<f64> {
        Some(match self {
            TimeFunction::Sine {
                amplitude,
                omega,
                phase,
                mean,
            } => mean + amplitude * (omega * t + phase).sin(),
            TimeFunction::Step { value, time } => {
                if t >= *time {
                    *value
                } else {
                    0.0
                }
            }
            TimeFunction::Ramp { value, start, end } => {
                if t <= *start {
                    0.0
                } else if t >= *end {
                    *value
                } else {
                    value * (t - start) / (end - start)
                }
            }
            TimeFunction::Constant { value } => *value,
            TimeFunction::Table { .. } => return None,
        })
    }

    /// Kinks of a formula: a step's time, a ramp's ends (a table's are its abscissas).
    pub fn formula_breakpoints(&self) -> Vec<f64> {
        match self {
            TimeFunction::Step { time, .. } => vec![*time],
            TimeFunction::Ramp { start, end, .. } => vec![*start, *end],
            _ => vec![],
        }
    }
}

/// The paper's four roughness functions, and prescribed motions; each has a `name`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Roughness {
    /// 1) `y(t) = amplitude sin(omega t + phase)`.
    SineT {
        #[schemars(pattern(crate::model::names::NAME_PATTERN))]
        name: String,
        amplitude: f64,
        omega: f64,
        #[serde(default)]
        phase: f64,
    },
    /// 2) `z(x) = amplitude sin(wavenumber x + phase)` (wavenumber in rad per length unit).
    SineX {
        #[schemars(pattern(crate::model::names::NAME_PATTERN))]
        name: String,
        amplitude: f64,
        wavenumber: f64,
        #[serde(default)]
        phase: f64,
    },
    /// 3) `y(t) = f(t)`, linear interpolation of [t, y] points or a CSV file of two columns.
    TableT {
        #[schemars(pattern(crate::model::names::NAME_PATTERN))]
        name: String,
        #[serde(default)]
        points: Vec<[f64; 2]>,
        #[serde(default)]
        file: Option<String>,
    },
    /// 4) `z(x) = g(x)`, linear interpolation of [x, z] points or a CSV file of two columns.
    TableX {
        #[schemars(pattern(crate::model::names::NAME_PATTERN))]
        name: String,
        #[serde(default)]
        points: Vec<[f64; 2]>,
        #[serde(default)]
        file: Option<String>,
    },
    /// A bump of height `height` over `length` from `start` along x, shaped (1 - cos)/2.
    Bump {
        #[schemars(pattern(crate::model::names::NAME_PATTERN))]
        name: String,
        height: f64,
        length: f64,
        start: f64,
    },
    /// A value set from outside (an FMU input); 0 until set.
    Input {
        #[schemars(pattern(crate::model::names::NAME_PATTERN))]
        name: String,
    },
    /// A random profile synthesized from a standard spectrum with a seed (ISO 8608 road classes,
    /// FRA track classes, German high-speed spectra): a smooth function of x.
    Random(random::RandomSpec),
}

impl Roughness {
    pub fn name(&self) -> &str {
        match self {
            Roughness::SineT { name, .. }
            | Roughness::SineX { name, .. }
            | Roughness::TableT { name, .. }
            | Roughness::TableX { name, .. }
            | Roughness::Bump { name, .. }
            | Roughness::Input { name } => name,
            Roughness::Random(r) => &r.name,
        }
    }
}

/// What a roughness or prescribed-motion function is a function of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arg {
    Time,
    Position,
}

impl Roughness {
    /// Time for the functions of t (and inputs), position along the track for those of x.
    pub fn arg(&self) -> Arg {
        match self {
            Roughness::SineT { .. } | Roughness::TableT { .. } | Roughness::Input { .. } => {
                Arg::Time
            }
            Roughness::SineX { .. }
            | Roughness::TableX { .. }
            | Roughness::Bump { .. }
            | Roughness::Random(_) => Arg::Position,
        }
    }

    /// Value and first two derivatives at `s` (time or position) of a formula (the sines, the
    /// bump); `None` for a table, an input or a random profile, which need what is built from
    /// them (`crate::guideway::profile::Profile`).
    #[inline]
    pub fn formula(&self, s: f64) -> Option<[f64; 3]> {
        match self {
            Roughness::SineT {
                amplitude: a,
                omega: w,
                phase: p,
                ..
            } => Some(sine(*a, *w, *p, s)),
            Roughness::SineX {
                amplitude: a,
                wavenumber: k,
                phase: p,
                ..
            } => Some(sine(*a, *k, *p, s)),
            Roughness::Bump {
                height,
                length,
                start,
                ..
            } => {
                let xi = s - start;
                if xi <= 0.0 || xi >= *length {
                    return Some([0.0, 0.0, 0.0]);
                }
                let k = 2.0 * std::f64::consts::PI / length;
                let (sn, cs) = (k * xi).sin_cos();
                Some([
                    0.5 * height * (1.0 - cs),
                    0.5 * height * k * sn,
                    0.5 * height * k * k * cs,
                ])
            }
            _ => None,
        }
    }

    /// Kinks and ends of a formula in its own argument (the bump's ends).
    pub fn formula_breakpoints(&self) -> Vec<f64> {
        match self {
            Roughness::Bump { length, start, .. } => vec![*start, start + length],
            _ => Vec::new(),
        }
    }
}

/// `a sin(w s + p)` and its first two derivatives.
fn sine(a: f64, w: f64, p: f64, s: f64) -> [f64; 3] {
    let (sn, cs) = (w * s + p).sin_cos();
    [a * sn, a * w * cs, -a * w * w * sn]
}

/// A constraint on one full DOF.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Constraint {
    /// Linear constant constraint: `dof = sum coef_j * dof_j + offset`.
    Linear {
        dof: String,
        terms: Vec<Term>,
        #[serde(default)]
        offset: f64,
    },
    /// Specified displacement `dof = function` (a roughness function of t, or of x = x0 + v t).
    Prescribed {
        dof: String,
        function: String,
        /// Position at t = 0 of the point that reads a function of x (default 0).
        #[serde(default)]
        x0: f64,
        /// Scale factor on the function (default 1).
        #[serde(default = "one")]
        scale: f64,
    },
    /// Linear variable constraint: `dof` follows the guideway line's deflection (plus its
    /// roughness) at the moving position x(t) = x0 + v t; rigid ground off the line's ends.
    Guideway {
        dof: String,
        guideway: String,
        x0: f64,
        /// Extra roughness function of x at this contact only.
        #[serde(default)]
        roughness: Option<String>,
    },
    /// Specified displacement: `dof` follows the track irregularity of one rail at the moving
    /// position x(t) = x0 + s(t) (`track.irregularities`; vertical `v ± c/2`, lateral
    /// `a ± g/2`, + on the left rail), for contact elements riding on that rail.
    Rail {
        dof: String,
        /// `left` or `right`.
        rail: track::RailSide,
        /// `vertical` or `lateral`.
        direction: track::RailDirection,
        /// Position at t = 0 (default 0).
        #[serde(default)]
        x0: f64,
    },
}

fn one() -> f64 {
    1.0
}

/// A term of a linear constraint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Term {
    pub dof: String,
    pub coef: f64,
}

/// Program options.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Options {
    /// Integrator and its parameters. Default rk4.
    #[serde(default)]
    pub integrator: Method,
    /// Time step (fixed-step methods) or largest step (adaptive). Default 1e-3 s.
    #[serde(default = "default_step")]
    pub step: f64,
    /// Start time. Default 0.
    #[serde(default)]
    pub start_time: f64,
    /// End time. Default 1 s.
    #[serde(default = "default_end")]
    pub end_time: f64,
    /// Forward speed of the vehicle frame (length unit/s). Default 0.
    #[serde(default)]
    pub speed: f64,
    /// Speed against time instead of `speed` (which must then be left out or 0): a table of
    /// [t, v] points (or a CSV file), linear between them, constant beyond the ends; its points
    /// are events. Default none (constant `speed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_table: Option<track::SpeedTable>,
    /// Speed as a degree of freedom instead of `speed` or `speed_table`: integrated from a
    /// tractive/braking force and the Davis resistance over the train's mass (see
    /// `track::SpeedDof`). Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_dof: Option<track::SpeedDof>,
    /// Gravity along -z on every mass: `true` (standard gravity, 9.80665 m/s² or
    /// 386.0885827 in/s²), `false`, or g itself in the model's length unit per s² (e.g. 9.81).
    /// Default false.
    #[serde(default)]
    pub gravity: Gravity,
    /// |q| beyond this is reported as divergence. Default 1e6 (length units or rad).
    #[serde(default = "default_limit")]
    pub divergence_limit: f64,
}

/// `options.gravity`: on (standard g), off, or a value of g.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum Gravity {
    /// `true`: standard gravity of the unit system; `false`: none.
    On(bool),
    /// g in the model's length unit per s².
    Value(f64),
}

impl Default for Gravity {
    fn default() -> Self {
        Gravity::On(false)
    }
}

impl Gravity {
    /// The acceleration of gravity (0 when off) in `units`.
    pub fn value(self, units: crate::units::UnitSystem) -> f64 {
        match self {
            Gravity::On(true) => units.gravity(),
            Gravity::On(false) => 0.0,
            Gravity::Value(g) => g,
        }
    }
}

fn default_step() -> f64 {
    1e-3
}
fn default_end() -> f64 {
    1.0
}
fn default_limit() -> f64 {
    1e6
}

impl Default for Options {
    fn default() -> Self {
        Options {
            integrator: Method::default(),
            step: default_step(),
            start_time: 0.0,
            end_time: default_end(),
            speed: 0.0,
            speed_table: None,
            speed_dof: None,
            gravity: Gravity::default(),
            divergence_limit: default_limit(),
        }
    }
}

/// Initial conditions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Initial {
    /// All independent DOFs and velocities zero.
    #[default]
    Zero,
    /// Given displacements and velocities of independent DOFs (others zero).
    Values {
        #[serde(default)]
        displacements: std::collections::BTreeMap<String, f64>,
        #[serde(default)]
        velocities: std::collections::BTreeMap<String, f64>,
    },
    /// Static equilibrium at the start time, solved directly (Newton), velocities zero
    /// (the paper's settling run, done in one solve).
    Static,
    /// A state file written by `guideway simulate --save-state` (the paper's punch option).
    File { file: String },
}

/// Output selection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    /// Sampling interval. Default: the time step.
    #[serde(default)]
    pub interval: Option<f64>,
    /// Channels by name (`body.z`, `body.z.acc`, `front_tire.force`) or ["all"]. Default ["all"].
    #[serde(default = "all")]
    pub channels: Vec<String>,
    /// Guideway points to observe: deflection of a line at a fixed x.
    #[serde(default)]
    pub probes: Vec<Probe>,
    /// Plot groups (one SVG each).
    #[serde(default)]
    pub plots: Vec<Plot>,
    /// Running ride-comfort meters (ISO 2631-1) on acceleration channels. Each adds the
    /// channels `<name>.weighted`, `.aw`, `.aw_running`, `.mtvv`, `.vdv` (CSV columns and FMU
    /// outputs), computed along the integration, so an FMU reports a_w as it runs.
    #[serde(default)]
    pub comfort: Vec<ComfortMeter>,
}

/// A running ride-comfort meter on one acceleration channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ComfortMeter {
    /// Prefix of the meter's channels.
    #[schemars(pattern(crate::model::names::NAME_PATTERN))]
    pub name: String,
    /// An acceleration channel (`body.z.acc`, `seat.y.acc`, a probe's `.z.acc`; angular for We).
    pub channel: String,
    /// ISO 2631-1 weighting. Default: Wk for a z channel, Wd for x and y, We for rotations.
    #[serde(default)]
    pub weighting: Option<crate::metrics::weighting::Weighting>,
    /// Integration time of the running rms and of the MTVV, s (the standard's 1 s).
    #[serde(default = "one_second")]
    pub tau: f64,
}

fn one_second() -> f64 {
    1.0
}

fn all() -> Vec<String> {
    vec!["all".to_string()]
}

impl Default for Outputs {
    fn default() -> Self {
        Outputs {
            interval: None,
            channels: all(),
            probes: vec![],
            plots: vec![],
            comfort: vec![],
        }
    }
}

/// A fixed point on a guideway line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    #[schemars(pattern(crate::model::names::NAME_PATTERN))]
    pub name: String,
    pub guideway: String,
    pub x: f64,
}

/// A plot of several channels against time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Plot {
    pub title: String,
    pub channels: Vec<String>,
    /// File name (without directory); default from the title.
    #[serde(default)]
    pub file: Option<String>,
    /// Plot each channel's change from its initial value (e.g. motion about static equilibrium).
    #[serde(default)]
    pub relative: bool,
}

/// What an exported FMU exposes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(deny_unknown_fields)]
pub struct FmiSection {
    /// Parameters: model values by path.
    #[serde(default)]
    pub parameters: Vec<FmiParameter>,
    /// Inputs.
    #[serde(default)]
    pub inputs: Vec<FmiInput>,
    /// Output channels (default: the model's output channels).
    #[serde(default)]
    pub outputs: Option<Vec<String>>,
}

/// A parameter: any numeric model value by path (`options.speed`, `elements.front_tire.k`,
/// `$.elements[3].k`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FmiParameter {
    #[schemars(pattern(crate::model::names::NAME_PATTERN))]
    pub name: String,
    pub path: String,
    /// Tunable parameters may change between steps; others only before initialization.
    #[serde(default)]
    pub tunable: bool,
    #[serde(default)]
    pub description: Option<String>,
}

/// An input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum FmiInput {
    /// A force (or moment) on a node component, at an optional offset.
    Force {
        #[schemars(pattern(crate::model::names::NAME_PATTERN))]
        name: String,
        node: String,
        direction: String,
        #[serde(default)]
        offset: [f64; 3],
        #[serde(default)]
        description: Option<String>,
    },
    /// An actuator force between two attachment points, positive pushing the ends apart; along
    /// rx, ry or rz a torque between the two nodes, positive turning b against a.
    Actuator {
        #[schemars(pattern(crate::model::names::NAME_PATTERN))]
        name: String,
        #[serde(default)]
        a: Option<Point>,
        #[serde(default)]
        b: Option<Point>,
        direction: String,
        #[serde(default)]
        description: Option<String>,
    },
    /// A prescribed displacement of a DOF (steering angle, wall position); the DOF must not be
    /// otherwise constrained and must carry no mass.
    Displacement {
        #[schemars(pattern(crate::model::names::NAME_PATTERN))]
        name: String,
        dof: String,
        #[serde(default)]
        description: Option<String>,
    },
    /// The value of a roughness function of type "input".
    Roughness {
        #[schemars(pattern(crate::model::names::NAME_PATTERN))]
        name: String,
        roughness: String,
        #[serde(default)]
        description: Option<String>,
    },
}

impl FmiInput {
    pub fn name(&self) -> &str {
        match self {
            FmiInput::Force { name, .. }
            | FmiInput::Actuator { name, .. }
            | FmiInput::Displacement { name, .. }
            | FmiInput::Roughness { name, .. } => name,
        }
    }
}

/// JSON Schema of the model file. `element_types` (type name -> schema of its parameters) comes
/// from the element library, which sits above the model (see `crate::elements::model_schema`).
pub fn schema(element_types: serde_json::Map<String, Value>) -> serde_json::Value {
    let mut root = serde_json::to_value(schemars::schema_for!(Model)).unwrap_or_default();
    if let Some(obj) = root.as_object_mut() {
        obj.insert(
            "x-element-types".into(),
            serde_json::json!({
                "description": "Parameters of each element type; every element object also has \"type\" (one of these keys) and an optional \"name\".",
                "types": element_types,
            }),
        );
    }
    root
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_formulas_match_their_closed_forms() {
        let ramp = TimeFunction::Ramp {
            value: 4.0,
            start: 1.0,
            end: 3.0,
        };
        assert_eq!(ramp.formula(0.5), Some(0.0));
        assert_eq!(ramp.formula(2.0), Some(2.0));
        assert_eq!(ramp.formula(9.0), Some(4.0));
        assert_eq!(ramp.formula_breakpoints(), vec![1.0, 3.0]);
        let sine = TimeFunction::Sine {
            amplitude: 2.0,
            omega: 3.0,
            phase: 0.5,
            mean: 1.0,
        };
        assert_eq!(sine.formula(0.25), Some(1.0 + 2.0 * (0.75f64 + 0.5).sin()));
        let table = TimeFunction::Table {
            points: vec![[0.0, 1.0], [1.0, 3.0]],
            file: None,
        };
        assert_eq!(table.formula(0.5), None);
        let t = table.read_table(std::path::Path::new("."), "m.json", "$.forces[0].history");
        assert_eq!(t.unwrap().unwrap().eval(0.5), (2.0, 2.0));
        let flat = TimeFunction::Ramp {
            value: 1.0,
            start: 2.0,
            end: 2.0,
        };
        let e = flat
            .read_table(std::path::Path::new("."), "m.json", "$.forces[0].history")
            .unwrap_err();
        assert_eq!(e.path, "$.forces[0].history.end");
    }

    #[test]
    fn roughness_formulas_and_their_derivatives() {
        // The bump (1 - cos)/2: its height at the middle, flat there, curvature -h (2 pi/L)^2 / 2.
        let bump = Roughness::Bump {
            name: "b".into(),
            height: 0.02,
            length: 4.0,
            start: 1.0,
        };
        let [z, dz, ddz] = bump.formula(3.0).unwrap();
        let k = 2.0 * std::f64::consts::PI / 4.0;
        assert!((z - 0.02).abs() < 1e-15 && dz.abs() < 1e-15);
        assert!((ddz + 0.01 * k * k).abs() < 1e-15);
        assert_eq!(bump.formula(0.5), Some([0.0; 3]));
        assert_eq!(bump.formula_breakpoints(), vec![1.0, 5.0]);
        assert_eq!(bump.arg(), Arg::Position);
        // A sine of x: derivatives against central differences.
        let s = Roughness::SineX {
            name: "s".into(),
            amplitude: 0.01,
            wavenumber: 2.0,
            phase: 0.3,
        };
        let f = |x: f64| s.formula(x).unwrap();
        let (x, h) = (0.7, 1e-5);
        let d = (f(x + h)[0] - f(x - h)[0]) / (2.0 * h);
        let dd = (f(x + h)[1] - f(x - h)[1]) / (2.0 * h);
        assert!((f(x)[1] - d).abs() < 1e-9 && (f(x)[2] - dd).abs() < 1e-9);
        let input = Roughness::Input { name: "u".into() };
        assert_eq!((input.formula(0.0), input.arg()), (None, Arg::Time));
    }
}
