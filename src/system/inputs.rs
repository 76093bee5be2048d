//! Values set from outside (FMU inputs): what the assembled system reads at time t.

use serde::{Deserialize, Serialize};

/// An input's value, held or extrapolated linearly from the time it was set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct InputValue {
    pub value: f64,
    pub derivative: f64,
    pub t_set: f64,
}
