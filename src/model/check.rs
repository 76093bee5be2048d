//! Checkers of model-file values: each error names the file, the JSON path and the value.

use crate::error::ModelError;
use serde::de::DeserializeOwned;
use serde_json::Value;

/// Deserialize parameters with JSON-path errors (`$.elements[3].k: invalid type ...`).
pub fn parse<T: DeserializeOwned>(value: &Value, file: &str, path: &str) -> Result<T, ModelError> {
    let de = value.clone();
    serde_path_to_error::deserialize(de).map_err(|e| {
        let inner = e.path().to_string();
        let p = if inner == "." || inner.is_empty() {
            path.to_string()
        } else {
            join_path(path, &inner)
        };
        ModelError::new(file, p, e.into_inner().to_string())
    })
}

/// Join a JSON path prefix and a serde_path_to_error path (`a.b[2]`).
pub fn join_path(prefix: &str, inner: &str) -> String {
    if inner.starts_with('[') {
        format!("{prefix}{inner}")
    } else {
        format!("{prefix}.{inner}")
    }
}

/// Check that a parameter is finite and positive.
pub fn positive(file: &str, path: &str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::new(
            file,
            path,
            format!("must be > 0, got {}", crate::limits::fmt_num(value)),
        ))
    }
}

/// Check that a parameter is finite and not negative.
pub fn non_negative(file: &str, path: &str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::new(
            file,
            path,
            format!("must be >= 0, got {}", crate::limits::fmt_num(value)),
        ))
    }
}

/// Check that a parameter is finite.
pub fn finite(file: &str, path: &str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::new(
            file,
            path,
            format!(
                "must be a finite number, got {}",
                crate::limits::fmt_num(value)
            ),
        ))
    }
}
