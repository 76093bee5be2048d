//! The FMI variable interface, shared by the packager ([`crate::fmu`]) and the runtime
//! ([`crate::fmi2`]): what a variable is (causality, variability, quantity), the value-reference
//! table that maps variables onto the model, which outputs feed through from inputs, the GUID,
//! the packed resources and the log categories.
//!
//! It knows the model, the system and the output channels; it knows nothing of a run's state
//! (that is [`crate::sim`]) or of the C ABI (that is [`crate::fmi2`]).

pub mod feedthrough;
pub mod guid;
pub mod log;
pub mod resources;
pub mod table;
pub mod units;

pub use guid::{model_guid, package_guid};
pub use log::LogCategory;
pub use resources::{data_files_of, resource_name, MODEL_FILE};
pub use table::{VarRef, VarTable};

use crate::units::Quantity;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// FMI causality of an exposed variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    /// Model Exchange state variables (the DOFs' positions, velocities, accelerations): read
    /// only, set through fmi2SetContinuousStates.
    Local,
}

/// FMI variability of an exposed variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Variability {
    Fixed,
    Tunable,
    Continuous,
}

/// One exposed scalar (all are fmi2Real). Value reference = index in the [`VarTable`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    /// Structured, dotted name (`body.z`, `front_tire.force`, `speed`).
    pub name: String,
    pub description: String,
    pub quantity: Quantity,
    pub causality: Causality,
    pub variability: Variability,
    /// Start value (parameters and inputs; for outputs the value at the initial point is computed).
    pub start: f64,
    /// Outputs only: indices (value references) of the inputs this output depends on directly
    /// (a change of the input changes the output at the same instant, without integration).
    pub depends_on: Vec<usize>,
}

/// The model's DefaultExperiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: f64,
    /// The output sampling interval, used as the communication step.
    pub step_size: f64,
    /// Relative tolerance of the adaptive method, when the model uses one.
    pub tolerance: Option<f64>,
}

/// Why a value may not be set on a variable now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Refusal {
    NotFinite(f64),
    /// Outputs are calculated.
    Output,
    /// A fixed parameter after initialization.
    Fixed,
}

impl Refusal {
    /// The message naming the variable; `at` follows the name (`" (vr 3)"` in the FMI layer).
    pub fn message(&self, name: &str, at: &str) -> String {
        match self {
            Refusal::NotFinite(v) => format!("{name}{at}: value {v} is not finite"),
            Refusal::Output => format!("{name}{at} is an output (calculated, not settable)"),
            Refusal::Fixed => format!(
                "{name}{at} is a {:?} parameter and cannot change after initialization",
                Variability::Fixed
            ),
        }
    }
}

/// The FMI rules for setting `value` on `var` (FMI 2.0 table footnotes 1, 3, 6): inputs
/// always, parameters before initialization, after it only tunable ones; never outputs, never
/// a non-finite value.
pub fn check_set(var: &Variable, value: f64, initialized: bool) -> Result<(), Refusal> {
    if !value.is_finite() {
        return Err(Refusal::NotFinite(value));
    }
    match (var.causality, var.variability) {
        (Causality::Output | Causality::Local, _) => Err(Refusal::Output),
        (Causality::Input, _) | (Causality::Parameter, Variability::Tunable) => Ok(()),
        (Causality::Parameter, _) if initialized => Err(Refusal::Fixed),
        (Causality::Parameter, _) => Ok(()),
    }
}

/// A variable used against its kind (by value reference).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum InterfaceError {
    #[error("unknown value reference {vr} (the model has {count} variables)")]
    UnknownVr { vr: usize, count: usize },
    #[error("{}", .refusal.message(.name, ""))]
    Refused { name: String, refusal: Refusal },
    #[error("{name} is not an input")]
    NotAnInput { name: String },
    #[error("{name} is not an output")]
    NotAnOutput { name: String },
    #[error("{what} derivatives of order {order} are not supported (only 1)")]
    DerivativeOrder { what: &'static str, order: u32 },
    #[error("derivative of {name} = {value}: values must be finite")]
    DerivativeNotFinite { name: String, value: f64 },
    #[error("the derivative of {name} is not available")]
    DerivativeUnavailable { name: String },
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(causality: Causality, variability: Variability) -> Variable {
        Variable {
            name: "x".into(),
            description: String::new(),
            quantity: Quantity::Length,
            causality,
            variability,
            start: 0.0,
            depends_on: vec![],
        }
    }

    /// The FMI 2.0 rules row by row (table footnotes 1, 3, 6 of section 4.2.4).
    #[test]
    fn settable_by_causality_variability_and_phase() {
        use Causality::*;
        use Variability::*;
        let rows = [
            (Output, Continuous, false, Err(Refusal::Output)),
            (Output, Continuous, true, Err(Refusal::Output)),
            (Input, Continuous, false, Ok(())),
            (Input, Continuous, true, Ok(())),
            (Parameter, Fixed, false, Ok(())),
            (Parameter, Fixed, true, Err(Refusal::Fixed)),
            (Parameter, Tunable, false, Ok(())),
            (Parameter, Tunable, true, Ok(())),
        ];
        for (c, v, init, want) in rows {
            assert_eq!(check_set(&var(c, v), 1.0, init), want, "{c:?} {v:?} {init}");
        }
        let nan = check_set(&var(Input, Continuous), f64::NAN, false).unwrap_err();
        assert_eq!(
            nan.message("u", " (vr 3)"),
            "u (vr 3): value NaN is not finite"
        );
    }
}
