//! The physical quantity (and so the unit) of an exported parameter.

use crate::units::Quantity;

/// The quantity of a model value, guessed from the last key of its path. A stopgap: the
/// quantity should come from the element that owns the value; this one function is what a
/// declared quantity replaces.
pub fn quantity_of_path(path: &str) -> Quantity {
    use Quantity::*;
    let key = path
        .rsplit('.')
        .next()
        .unwrap_or("")
        .split('[')
        .next()
        .unwrap_or("");
    match key {
        "speed" => Velocity,
        "mass" => Mass,
        "inertia" | "polar_inertia" => Inertia,
        "k" => Stiffness,
        "c" => Damping,
        "length" | "x0" | "start" | "gap" | "amplitude" | "height" => Length,
        "EI" => BendingStiffness,
        "mass_per_length" => MassPerLength,
        "spin" | "omega" => AngularVelocity,
        "cornering_stiffness" | "value" | "preload" => Force,
        "step" | "end_time" | "start_time" | "time" => Time,
        _ => Dimensionless,
    }
}
