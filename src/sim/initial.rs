//! Initial conditions at the start time (`$.initial`): zero, given values, the static
//! equilibrium, or a state file written by a previous run (`simulate --save-state`).

use crate::error::{ModelError, Result};
use crate::integrators::State;
use crate::model::Initial;
use crate::system::System;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A state file: the independent DOFs by name, (displacement, velocity).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SavedState {
    pub time: f64,
    pub dofs: std::collections::BTreeMap<String, (f64, f64)>,
}

/// Set `state.q` and `state.v` (zero on entry, at `state.t`) from `initial`; data files are
/// found in `base_dir` and errors name `file`.
pub(super) fn apply(
    sys: &mut System,
    initial: &Initial,
    state: &mut State,
    base_dir: &Path,
    file: &str,
) -> Result<()> {
    match initial {
        Initial::Zero => {}
        Initial::Values {
            displacements,
            velocities,
        } => {
            for (which, map, into) in [
                ("displacements", displacements, &mut state.q),
                ("velocities", velocities, &mut state.v),
            ] {
                for (name, &val) in map {
                    let path = format!("$.initial.{which}.{name}");
                    let i = sys.dofs().resolve(name, file, &path)?;
                    let j = sys.free_index(i).ok_or_else(|| {
                        ModelError::new(file, &path, format!("\"{name}\" is constrained: give initial values of independent DOFs only"))
                    })?;
                    into[j] = val;
                }
            }
        }
        Initial::Static => state.q = crate::system::statics::equilibrium(sys, state.t)?,
        Initial::File { file: name } => {
            let saved = read_state_file(base_dir, name, file)?;
            for (name, &(q, v)) in &saved.dofs {
                let j = sys
                    .dofs()
                    .lookup(name)
                    .and_then(|i| sys.free_index(i))
                    .ok_or_else(|| {
                        ModelError::new(
                            file,
                            "$.initial.file",
                            format!(
                                "state file names \"{name}\", not an independent DOF of this model"
                            ),
                        )
                    })?;
                state.q[j] = q;
                state.v[j] = v;
            }
        }
    }
    Ok(())
}

/// Reads the state file `name` (relative to `base_dir`) that `$.initial.file` of `model_file`
/// names.
pub(super) fn read_state_file(
    base_dir: &Path,
    name: &str,
    model_file: &str,
) -> std::result::Result<SavedState, ModelError> {
    let path = base_dir.join(name);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        ModelError::new(
            model_file,
            "$.initial.file",
            format!("cannot read state file \"{}\": {e}", path.display()),
        )
    })?;
    serde_json::from_str(&text).map_err(|e| {
        ModelError::new(
            model_file,
            "$.initial.file",
            format!("\"{}\" is not a state file: {e}", path.display()),
        )
    })
}
