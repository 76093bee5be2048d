//! The element library: one file per building block, all behind [`Element`].
//!
//! Adding a building block means one new file here and one line in [`REGISTRY`]. An element maps
//! its local DOFs onto global ones by index lists (the paper's 0/1 connection matrix C_i of eq. 6,
//! stored sparse), contributes a constant mass matrix (eq. 9) and adds its forces, linear or not
//! (eq. 10), into the full force vector: the cost of a right-hand side is linear in model size.

use crate::dofs::DofMap;
use crate::error::ModelError;
use crate::units::{Quantity, UnitSystem};
// The model layer's checkers, tables and attachment points, under the names elements use.
pub use crate::model::check::{finite, join_path, non_negative, parse, positive};
pub use crate::model::{table, Point};
use serde_json::Value;

pub mod beam;
pub mod bump_stop;
pub mod connector;
pub mod contact;
pub mod damper;
pub mod mass;
pub mod nonlinear_damper;
pub mod nonlinear_spring;
pub mod rotor;
pub mod span;
pub mod spring;
pub mod tire;
pub mod torsion_rod;

/// What an element sees while forces are evaluated.
#[derive(Debug, Clone, Copy)]
pub struct EvalCtx {
    pub t: f64,
    /// Forward speed of the vehicle frame at t (tire side-slip, moving elements).
    pub speed: f64,
    /// Gravity acceleration (0 when gravity is off), acting along -z.
    pub gravity: f64,
}

/// What an element sees while it is built.
#[derive(Debug, Clone, Copy)]
pub struct BuildCtx<'a> {
    pub dofs: &'a DofMap,
    pub units: UnitSystem,
    /// The model file, for error messages.
    pub file: &'a str,
}

/// One output channel of an element: suffix (`force`) and quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelSpec {
    pub suffix: String,
    pub quantity: Quantity,
    pub description: String,
}

/// A building block.
pub trait Element: Send + Sync + std::fmt::Debug {
    /// Name from the model file (channel prefix).
    fn name(&self) -> &str;
    /// Full DOFs this element touches.
    fn dofs(&self) -> Vec<usize>;
    /// Constant mass-matrix entries `(i, j, m_ij)` over full DOF indices (eq. 9, `C_i^T m_i C_i`).
    fn mass(&self, _out: &mut Vec<(usize, usize, f64)>) {}
    /// Add this element's generalized forces at `(Y, Y')` to `f` (full DOF vector). Linear
    /// elements add `-d_i y' - k_i y`, nonlinear ones `g_i(t, y, y')` (eqs. 4, 10).
    fn add_forces(&self, ctx: &EvalCtx, y: &[f64], yd: &[f64], f: &mut [f64]);
    /// Output channels beyond the node components.
    fn channels(&self) -> Vec<ChannelSpec> {
        Vec::new()
    }
    /// Values and time derivatives of [`Element::channels`] at `(Y, Y', Y'')`. A rate that needs
    /// more than Y'' is NaN; the caller then differentiates numerically.
    fn channel_values(
        &self,
        _ctx: &EvalCtx,
        _y: &[f64],
        _yd: &[f64],
        _ydd: &[f64],
        _out: &mut Vec<(f64, f64)>,
    ) {
    }
    /// Known event times of the element itself (breakpoints of time tables).
    fn events(&self, _t_end: f64) -> Vec<f64> {
        Vec::new()
    }
    /// Spans describe themselves to the guideway lines that use them.
    fn span(&self) -> Option<SpanInfo> {
        None
    }
}

/// Geometry of a modal span: what a guideway line needs to place contact points on it.
#[derive(Debug, Clone, PartialEq)]
pub struct SpanInfo {
    pub length: f64,
    /// Full DOFs of the modal coordinates q1..qN, in order.
    pub modes: Vec<usize>,
}

/// Builder signature: parameters (without `type` and `name`), name, build context, JSON path.
pub type Builder = fn(&Value, &str, &BuildCtx, &str) -> Result<Box<dyn Element>, ModelError>;
/// JSON Schema of an element's parameters.
pub type SchemaFn = fn() -> schemars::Schema;

/// Every element type: `"type"` in the model file -> builder and schema.
pub const REGISTRY: &[(&str, Builder, SchemaFn)] = &[
    ("mass", mass::build, mass::schema),
    ("spring", spring::build, spring::schema),
    ("damper", damper::build, damper::schema),
    ("span", span::build, span::schema),
    (
        "nonlinear_spring",
        nonlinear_spring::build,
        nonlinear_spring::schema,
    ),
    (
        "nonlinear_damper",
        nonlinear_damper::build,
        nonlinear_damper::schema,
    ),
    ("contact", contact::build, contact::schema),
    ("bump_stop", bump_stop::build, bump_stop::schema),
    ("tire_side_slip", tire::build, tire::schema),
    ("rotor", rotor::build, rotor::schema),
    ("beam", beam::build, beam::schema),
    ("torsion_rod", torsion_rod::build, torsion_rod::schema),
];

/// JSON Schema of the model file, with every element type's parameters (`guideway schema`).
pub fn model_schema() -> Value {
    let types = REGISTRY
        .iter()
        .map(|(name, _, schema)| {
            (
                name.to_string(),
                serde_json::to_value(schema()).unwrap_or_default(),
            )
        })
        .collect();
    crate::model::schema(types)
}

/// Build one element from its JSON object at `path` (`$.elements[3]`).
pub fn build(
    value: &Value,
    index: usize,
    ctx: &BuildCtx,
    path: &str,
) -> Result<Box<dyn Element>, ModelError> {
    let obj = value.as_object().ok_or_else(|| {
        ModelError::new(
            ctx.file,
            path,
            format!("an element must be an object, got {value}"),
        )
    })?;
    let ty = match obj.get("type") {
        Some(Value::String(s)) => s.as_str(),
        Some(other) => {
            return Err(ModelError::new(
                ctx.file,
                format!("{path}.type"),
                format!("must be a string, got {other}"),
            ))
        }
        None => return Err(ModelError::new(ctx.file, path, "missing \"type\"")),
    };
    let name = match obj.get("name") {
        Some(Value::String(s)) => s.clone(),
        Some(other) => {
            return Err(ModelError::new(
                ctx.file,
                format!("{path}.name"),
                format!("must be a string, got {other}"),
            ))
        }
        None => format!("{ty}{index}"),
    };
    let Some((_, builder, _)) = REGISTRY.iter().find(|(t, _, _)| *t == ty) else {
        let known: Vec<&str> = REGISTRY.iter().map(|(t, _, _)| *t).collect();
        return Err(ModelError::new(
            ctx.file,
            format!("{path}.type"),
            format!(
                "unknown element type \"{ty}\"{}; known types: {}",
                crate::model::names::hint(ty, known.iter().copied()),
                known.join(", ")
            ),
        ));
    };
    let mut params = obj.clone();
    params.remove("type");
    params.remove("name");
    builder(&Value::Object(params), &name, ctx, path)
}

/// Two-node elements (beam, torsion rod): at least one end, and two different nodes.
/// `what` names the element in the message ("a beam").
pub fn distinct_ends(
    file: &str,
    path: &str,
    a: &Option<String>,
    b: &Option<String>,
    what: &str,
) -> Result<(), ModelError> {
    if a.is_none() && b.is_none() {
        return Err(ModelError::new(
            file,
            path,
            "both ends are ground: give \"a\", \"b\" or both",
        ));
    }
    if a.is_some() && a == b {
        return Err(ModelError::new(
            file,
            format!("{path}.b"),
            format!(
                "both ends are node \"{}\": {what} joins two different nodes",
                b.as_deref().unwrap_or("")
            ),
        ));
    }
    Ok(())
}

/// Schema helper for element parameter structs.
pub fn schema_of<T: schemars::JsonSchema>() -> schemars::Schema {
    schemars::schema_for!(T)
}
