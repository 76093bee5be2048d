//! The export layer's errors: `fmu` and `fmu-system` refuse an option, a system description or
//! a model they cannot package, naming the file and the value.

use std::path::PathBuf;
use thiserror::Error;

/// What stops an FMU or an SSP from being written.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ExportError {
    #[error("model identifier {id:?} is not a C identifier ([A-Za-z_][A-Za-z0-9_]*)")]
    NotCIdentifier { id: String },
    #[error("model identifier \"{}...\" is {} bytes long; at most {} (it names the FMU's binary, binaries/{}/<id>.so, and a file name is at most 255 bytes)",
        &.id[..32], .id.len(), super::MAX_IDENTIFIER, super::PLATFORM)]
    IdentifierTooLong { id: String },
    /// A variable the modelDescription cannot declare.
    #[error("{}: variable {variable}: start value {value} is not finite", .model.display())]
    StartNotFinite {
        model: PathBuf,
        variable: String,
        value: f64,
    },
    #[error("{}={} is not a file", super::RUNTIME_ENV, .path.display())]
    RuntimeNotAFile { path: PathBuf },
    #[error("cannot locate the running executable: {message}")]
    NoExecutable { message: String },
    #[error("the FMU runtime library {} is not next to {} (nor set in {}); build it with `cargo build --release --lib`",
        super::RUNTIME_FILE, .exe.display(), super::RUNTIME_ENV)]
    NoRuntime { exe: PathBuf },
    #[error(transparent)]
    Ssp(#[from] SspError),
}

/// What is wrong with an SSP system: its components, connections, parameter values.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SspError {
    #[error("\"{text}\": expected COMPONENT.VARIABLE")]
    Endpoint { text: String },
    #[error("component name {name:?} ({}): use an ASCII letter or '_', then letters, digits and '_' ({})",
        .fmu.display(), crate::model::names::NAME_PATTERN)]
    ComponentName { name: String, fmu: PathBuf },
    #[error("component name \"{name}\" is given twice")]
    ComponentTwice { name: String },
    #[error("{component}.{variable} = {value}: a parameter value must be finite")]
    ParameterNotFinite {
        component: String,
        variable: String,
        value: f64,
    },
    #[error("stop time {}: must be finite and after the start time {start}",
        .stop.map_or("none".to_string(), |t| t.to_string()))]
    StopTime { start: f64, stop: Option<f64> },
    #[error("step size {step}: must be finite and > 0")]
    StepSize { step: f64 },
    #[error("unknown component \"{name}\"")]
    UnknownComponent { name: String },
    #[error("component \"{component}\" ({}) has no variable \"{variable}\"", .fmu.display())]
    NoVariable {
        component: String,
        fmu: PathBuf,
        variable: String,
    },
    #[error("{component}.{variable} is a{} {causality}, not an output",
        if .causality.starts_with(['a', 'e', 'i', 'o', 'u']) { "n" } else { "" })]
    NotAnOutput {
        component: String,
        variable: String,
        causality: String,
    },
    #[error("{component}.{variable} is {causality}, not an input")]
    NotAnInput {
        component: String,
        variable: String,
        causality: String,
    },
    /// `from` and `to` are `COMPONENT.VARIABLE`.
    #[error("{from} ({from_type}) and {to} ({to_type}) have different types")]
    Types {
        from: String,
        from_type: String,
        to: String,
        to_type: String,
    },
    #[error("{component}.{variable} is {causality}: only parameters and inputs take values")]
    NotSettable {
        component: String,
        variable: String,
        causality: String,
    },
    #[error("{component}.{variable} ({ty}) cannot take the value {value}")]
    BadValue {
        component: String,
        variable: String,
        ty: String,
        value: f64,
    },
}

impl From<SspError> for crate::Error {
    fn from(e: SspError) -> Self {
        ExportError::Ssp(e).into()
    }
}
