//! The model file's `track` section (curved track: segments, cant, irregularities) and
//! `options.speed_table` (speed as a function of time). `crate::track` builds the geometry,
//! `crate::guideway::Motion` the motion.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Track geometry along the line (see `crate::track` for the sign conventions: curvature > 0 to
/// the left, cant > 0 raising the right rail).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(deny_unknown_fields)]
pub struct TrackSpec {
    /// Segments in order along the line from `start`.
    pub segments: Vec<Segment>,
    /// Position along the line of the first segment's start (length unit). Default 0.
    #[serde(default)]
    pub start: f64,
    /// Heading of the first segment in plan (rad, from the plan x axis). Default 0.
    #[serde(default)]
    pub heading: f64,
    /// Cant as its own piecewise-linear table of [s, cant (rad)] points, replacing the
    /// segments' cant (for cant ramps that do not coincide with the transitions). Default: the
    /// segments' cant, ramped linearly over each transition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cant: Option<Vec<[f64; 2]>>,
    /// Distance between the two rails' contact points (length unit), for the cant deficiency
    /// as a height. Default 1.5 m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rail_spacing: Option<f64>,
    /// Track irregularities, each a roughness function of x by name (a `random` spectrum, a
    /// `table_x` of measured values, ...). Default none.
    #[serde(default, skip_serializing_if = "Irregularities::is_empty")]
    pub irregularities: Irregularities,
}

/// One segment of the track.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Segment {
    /// Straight track.
    Tangent {
        /// Length along the line (length unit), > 0.
        length: f64,
        /// Cant (rad). Default 0.
        #[serde(default)]
        cant: f64,
    },
    /// Circular curve.
    Curve {
        /// Length along the line (length unit), > 0.
        length: f64,
        /// Radius (length unit): > 0 curves to the left, < 0 to the right.
        radius: f64,
        /// Cant (rad), > 0 raising the right rail (the outer rail of a left curve). Default 0.
        #[serde(default)]
        cant: f64,
    },
    /// Clothoid transition: curvature (and cant) linear in s from the previous segment's to the
    /// next one's.
    Transition {
        /// Length along the line (length unit), > 0.
        length: f64,
        /// Curvature at the start (1/length); must equal the previous segment's if there is
        /// one. Default: the previous segment's (0 at the track's start).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        curvature_start: Option<f64>,
        /// Curvature at the end (1/length); must equal the next segment's if there is one.
        /// Default: the next segment's (0 at the track's end).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        curvature_end: Option<f64>,
    },
}

impl Segment {
    pub fn length(&self) -> f64 {
        match self {
            Segment::Tangent { length, .. }
            | Segment::Curve { length, .. }
            | Segment::Transition { length, .. } => *length,
        }
    }
}

/// Track irregularities by roughness-function name (functions of x, model length unit). Per
/// rail: vertical `z_left = v + c/2`, `z_right = v - c/2`; lateral `y_left = a + g/2`,
/// `y_right = a - g/2` (y to the left, so a wider gauge g > 0 moves the left rail left).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(deny_unknown_fields)]
pub struct Irregularities {
    /// Vertical profile v (longitudinal level) of the centre line.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical: Option<String>,
    /// Alignment a: lateral displacement of the centre line (+y, left).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alignment: Option<String>,
    /// Cross level c: height of the left rail minus the right one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cross_level: Option<String>,
    /// Gauge variation g: the rails' spacing minus its nominal value (> 0 wider).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gauge: Option<String>,
}

impl Irregularities {
    pub fn is_empty(&self) -> bool {
        self.vertical.is_none()
            && self.alignment.is_none()
            && self.cross_level.is_none()
            && self.gauge.is_none()
    }
    /// (name of the field, function name) of each given irregularity, in a fixed order.
    pub fn named(&self) -> Vec<(&'static str, &str)> {
        [
            ("vertical", &self.vertical),
            ("alignment", &self.alignment),
            ("cross_level", &self.cross_level),
            ("gauge", &self.gauge),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.as_deref().map(|v| (k, v)))
        .collect()
    }
}

/// Which rail a `rail` constraint follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RailSide {
    Left,
    Right,
}

/// Which displacement of the rail a `rail` constraint follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RailDirection {
    /// `v ± c/2` (vertical profile and cross level).
    Vertical,
    /// `a ± g/2` (alignment and gauge).
    Lateral,
}

/// `options.speed_table`: the vehicle frame's speed against time, [t, v] points inline or a CSV
/// file of two columns, linear between points and constant beyond the ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SpeedTable {
    #[serde(default)]
    pub points: Vec<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
}

/// `options.speed_dof`: the vehicle frame's speed as a degree of freedom, `m dv/dt = F - R(v)`,
/// with a tractive (> 0) or braking (< 0) force F (constant, or a table against time or speed)
/// and the Davis running resistance `R = a + b v + c v²` (against the motion); the position is
/// `x0 + ∫ v dt`. The equation does not depend on the vehicle's perturbation DOFs, so it is
/// integrated once at load (RK4, 16 substeps per node) onto nodes `step` apart, with the speed
/// linear between them (like `speed_table`); the speed stays >= 0 (braked to rest, the frame
/// stays at rest while |F| <= a).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SpeedDof {
    /// Speed at `options.start_time` (length unit/s), >= 0.
    pub v0: f64,
    /// Mass the force accelerates (the train's, with its rotating masses' equivalent), > 0.
    pub mass: f64,
    /// Constant tractive (> 0) or braking (< 0) force (force unit), added to the table's.
    /// Default 0.
    #[serde(default)]
    pub force: f64,
    /// Force table instead of (or on top of) `force`. Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_table: Option<ForceTable>,
    /// Davis coefficients [a, b, c] of the running resistance `a + b v + c v²` (force,
    /// force·s/length, force·s²/length²), each >= 0. Default [0, 0, 0].
    #[serde(default)]
    pub davis: [f64; 3],
    /// Time between the nodes of the integrated speed (s), > 0; the nodes are events.
    /// Default 0.01 s.
    #[serde(default = "default_speed_dof_step")]
    pub step: f64,
}

fn default_speed_dof_step() -> f64 {
    0.01
}

/// What a force table's abscissa is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ForceAgainst {
    Time,
    Speed,
}

/// A tractive/braking force table: [x, F] points inline, x time or speed, linear between the
/// points and constant beyond the ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ForceTable {
    pub against: ForceAgainst,
    pub points: Vec<[f64; 2]>,
}
