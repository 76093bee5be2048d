//! Typed errors. Every layer has its own enum; [`Error`] joins them.
//!
//! Model errors carry the file, the JSON path and the offending value so that a user can find the
//! mistake without reading source code: `model.json: $.elements[3].k: must be > 0, got -1200`.

use crate::limits::fmt_num;
use std::path::PathBuf;
use thiserror::Error;

/// The stability hint of a non-finite state; a step of 0 is the static solve, which has none.
fn step_note(step: f64) -> String {
    if step > 0.0 {
        format!(
            " (the step {} s may be beyond the method's stability limit)",
            fmt_num(step)
        )
    } else {
        " (in the static equilibrium solve)".into()
    }
}

/// A problem with a model file: where it is and what is wrong.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{file}: {path}: {message}")]
pub struct ModelError {
    /// The model file (or data file) the problem is in.
    pub file: String,
    /// JSON path of the offending item, `$.elements[3].k`.
    pub path: String,
    /// What is wrong, including the offending value.
    pub message: String,
}

impl ModelError {
    pub fn new(
        file: impl Into<String>,
        path: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        ModelError {
            file: file.into(),
            path: path.into(),
            message: message.into(),
        }
    }
}

/// Failures while integrating.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum IntegratorError {
    #[error("state became non-finite at t = {}: DOF {dof} = {value}{}", fmt_num(*.t), step_note(*.step))]
    NonFinite {
        t: f64,
        dof: String,
        value: f64,
        step: f64,
    },
    #[error("DOF {dof} grew to {} at t = {}: the integration diverged (step {} s)", fmt_num(*.value), fmt_num(*.t), fmt_num(*.step))]
    Diverged {
        t: f64,
        dof: String,
        value: f64,
        step: f64,
    },
    #[error("Newton iterations did not converge at t = {} after {iterations} iterations (residual {residual:e})", fmt_num(*.t))]
    NewtonFailed {
        t: f64,
        iterations: usize,
        residual: f64,
    },
    #[error("adaptive step fell below {h_min:e} at t = {}", fmt_num(*.t))]
    StepTooSmall { t: f64, h_min: f64 },
    #[error("the reduced mass matrix C^T M C is singular in the block of {dofs}: give these DOFs mass or constrain them")]
    SingularMass { dofs: String },
    #[error("singular matrix in {what} at t = {}", fmt_num(*.t))]
    Singular { what: String, t: f64 },
    /// A matrix or a run past a limit of [`crate::limits`]; the message has the figures.
    #[error("{0}")]
    TooLarge(String),
    #[error("cannot go back in time: at t = {}, asked for {}", fmt_num(*.t), fmt_num(*.target))]
    Backwards { t: f64, target: f64 },
}

/// Everything that can go wrong in guideway.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Integrator(#[from] IntegratorError),
    #[error("{path}: {message}")]
    Io { path: PathBuf, message: String },
    #[error("{0}")]
    Usage(String),
}

impl Error {
    pub fn io(path: impl Into<PathBuf>, e: impl std::fmt::Display) -> Self {
        Error::Io {
            path: path.into(),
            message: e.to_string(),
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
