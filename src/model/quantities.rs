//! The quantity of every number the model file holds outside its elements (the elements declare
//! their own: `crate::elements::ElementSpec::quantity`). FMU parameters take their unit from here.

use super::{Constraint, Force, Model, Roughness, TimeFunction};
use crate::units::Quantity::{self, *};

/// Is `c` a rotation component?
pub fn is_rotation(c: &str) -> bool {
    matches!(c, "rx" | "ry" | "rz")
}

/// The quantity of the number at `tokens` (a parameter path split by `path::tokens`, outside
/// `elements`), or None when the model declares none there.
pub fn quantity_of(model: &Model, tokens: &[String]) -> Option<Quantity> {
    let key = |i: usize| tokens.get(i).map(String::as_str);
    match key(0)? {
        "options" => match key(1)? {
            "step" | "start_time" | "end_time" => Some(Time),
            "speed" => Some(Velocity),
            "speed_table" if key(2)? == "points" => match key(4)? {
                "[0]" => Some(Time),
                _ => Some(Velocity),
            },
            "speed_dof" => match key(2)? {
                "v0" => Some(Velocity),
                "mass" => Some(Mass),
                "force" => Some(Force),
                "step" => Some(Time),
                "davis" => match key(3)? {
                    "[0]" => Some(Force),
                    "[1]" => Some(Damping),
                    _ => Some(MassPerLength),
                },
                "force_table" => match key(5)? {
                    "[1]" => Some(Force),
                    _ => match model
                        .options
                        .speed_dof
                        .as_ref()?
                        .force_table
                        .as_ref()?
                        .against
                    {
                        super::track::ForceAgainst::Time => Some(Time),
                        super::track::ForceAgainst::Speed => Some(Velocity),
                    },
                },
                _ => None,
            },
            "gravity" => Some(Acceleration),
            "divergence_limit" => Some(Length),
            _ => None,
        },
        "initial" => {
            let rot = is_rotation(tokens.last()?);
            match key(1)? {
                "displacements" => Some(if rot { Angle } else { Length }),
                "velocities" => Some(if rot { AngularVelocity } else { Velocity }),
                _ => None,
            }
        }
        "roughness" => roughness(
            item(&model.roughness, key(1)?, Roughness::name)?,
            &tokens[2..],
        ),
        "forces" => force(
            item(&model.forces, key(1)?, |f| f.name.as_deref().unwrap_or(""))?,
            &tokens[2..],
        ),
        "constraints" => constraint(item(&model.constraints, key(1)?, |_| "")?, key(2)?, key(4)),
        "guideways" if key(2)? == "start" => Some(Length),
        "outputs" => match (key(1)?, key(3)) {
            ("interval", _) => Some(Time),
            ("probes", Some("x")) => Some(Length),
            ("comfort", Some("tau")) => Some(Time),
            _ => None,
        },
        "nodes" if key(2)? == "modes" => Some(Dimensionless),
        "track" => match key(1)? {
            "start" | "rail_spacing" => Some(Length),
            "heading" => Some(Angle),
            "cant" => match key(3)? {
                "[0]" => Some(Length),
                _ => Some(Angle),
            },
            // Curvature (rad per length unit) is a wavenumber's quantity.
            "segments" => match key(3)? {
                "length" | "radius" => Some(Length),
                "cant" => Some(Angle),
                "curvature_start" | "curvature_end" => Some(Wavenumber),
                _ => None,
            },
            _ => None,
        },
        _ => None,
    }
}

/// The item of `list` that a path token names: `[3]` by index, else by name (as `path` does).
fn item<'a, T>(list: &'a [T], token: &str, name: impl Fn(&T) -> &str) -> Option<&'a T> {
    match token.strip_prefix('[').and_then(|t| t.strip_suffix(']')) {
        Some(i) => list.get(i.parse::<usize>().ok()?),
        None => list.iter().find(|x| name(x) == token),
    }
}

/// The column of a `[[a, b], ...]` table path (`points[3][1]` -> 1).
fn column(rest: &[String]) -> Option<&str> {
    rest.get(2).map(String::as_str)
}

fn roughness(r: &Roughness, rest: &[String]) -> Option<Quantity> {
    let key = rest.first()?.as_str();
    match (r, key) {
        (_, "amplitude" | "height" | "length" | "start") => Some(Length),
        (_, "phase") => Some(Angle),
        (Roughness::SineT { .. }, "omega") => Some(AngularVelocity),
        (Roughness::SineX { .. }, "wavenumber") => Some(Wavenumber),
        (Roughness::TableT { .. }, "points") if column(rest)? == "[0]" => Some(Time),
        (Roughness::TableX { .. }, "points") if column(rest)? == "[0]" => Some(Length),
        (Roughness::TableT { .. } | Roughness::TableX { .. }, "points") => Some(Length),
        // Always metres, whatever the model's units (see RandomSpec).
        (Roughness::Random(_), "lambda_min" | "lambda_max") => Some(LengthSi),
        (Roughness::Random(_), "harmonics" | "seed" | "class") => Some(Dimensionless),
        _ => None,
    }
}

fn force(f: &Force, rest: &[String]) -> Option<Quantity> {
    let load = if is_rotation(&f.direction) {
        Moment
    } else {
        Force
    };
    match rest.first()?.as_str() {
        "offset" => Some(Length),
        "history" => {
            let key = rest.get(1)?.as_str();
            match (&f.history, key) {
                (_, "amplitude" | "mean" | "value") => Some(load),
                (_, "omega") => Some(AngularVelocity),
                (_, "phase") => Some(Angle),
                (_, "time" | "start" | "end") => Some(Time),
                (TimeFunction::Table { .. }, "points") if rest.get(3)? == "[0]" => Some(Time),
                (TimeFunction::Table { .. }, "points") => Some(load),
                _ => None,
            }
        }
        _ => None,
    }
}

/// A constraint's numbers: coefficients and scales relate two DOFs (ratios); an offset is a
/// displacement of the constrained DOF.
fn constraint(c: &Constraint, key: &str, term_key: Option<&str>) -> Option<Quantity> {
    let dof = match c {
        Constraint::Linear { dof, .. }
        | Constraint::Prescribed { dof, .. }
        | Constraint::Guideway { dof, .. }
        | Constraint::Rail { dof, .. } => dof,
    };
    let rot = is_rotation(dof.rsplit('.').next().unwrap_or(""));
    match (key, term_key) {
        ("terms", Some("coef")) | ("scale", _) => Some(Dimensionless),
        ("offset", _) => Some(if rot { Angle } else { Length }),
        // A position along the line or the profile.
        ("x0", _) => Some(Length),
        _ => None,
    }
}
