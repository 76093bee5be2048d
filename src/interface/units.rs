//! The physical quantity (and so the unit) of an exported parameter: declared by the element
//! that owns it (`ElementSpec::quantity`) or, outside the elements, by the model layer
//! (`model::quantities`).

use crate::elements::ParsedElement;
use crate::model::Model;
use crate::units::Quantity;
use serde_json::Value;

/// The declared quantity of the model number at `path` (`elements.front_tire.k`,
/// `$.elements[3].inertia[0]`, `options.speed`), or None when nothing declares one there.
pub fn declared_quantity(
    path: &str,
    model: &Model,
    elements: &[ParsedElement],
) -> Option<Quantity> {
    let tokens = crate::model::path::tokens(path).ok()?;
    if tokens.first().map(String::as_str) != Some("elements") {
        return crate::model::quantities::quantity_of(model, &tokens);
    }
    let token = tokens.get(1)?;
    let k = match token.strip_prefix('[').and_then(|t| t.strip_suffix(']')) {
        Some(i) => i.parse::<usize>().ok()?,
        // By name, as model::path finds array items.
        None => model
            .elements
            .iter()
            .position(|v| v.get("name").and_then(Value::as_str) == Some(token.as_str()))?,
    };
    let field = tokens.get(2)?;
    let index: Vec<usize> = tokens[3..]
        .iter()
        .filter_map(|t| t.strip_prefix('[')?.strip_suffix(']')?.parse().ok())
        .collect();
    elements.get(k)?.spec.quantity(field, &index)
}

/// The quantity of a parameter at `path`. A path that resolves to a number always has a
/// declaration (tests/parameter_units.rs checks every example); the fallback is for none.
pub fn quantity_of(path: &str, model: &Model, elements: &[ParsedElement]) -> Quantity {
    declared_quantity(path, model, elements).unwrap_or(Quantity::Dimensionless)
}
