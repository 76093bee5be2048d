//! Checks on the model file beyond what the types enforce, each naming its JSON path.

use super::Model;
use crate::error::ModelError;

/// Validate options and sections; elements validate themselves when built.
pub fn validate(m: &Model, file: &str) -> Result<(), ModelError> {
    let o = &m.options;
    let pos = |path: &str, v: f64| crate::elements::positive(file, path, v).map(|_| ());
    pos("$.options.step", o.step)?;
    crate::elements::finite(file, "$.options.start_time", o.start_time)?;
    crate::elements::finite(file, "$.options.end_time", o.end_time)?;
    if o.end_time <= o.start_time {
        return Err(ModelError::new(
            file,
            "$.options.end_time",
            format!(
                "must be > start_time ({}), got {}",
                o.start_time, o.end_time
            ),
        ));
    }
    pos("$.options.divergence_limit", o.divergence_limit)?;
    if let super::Gravity::Value(g) = o.gravity {
        if !g.is_finite() || g < 0.0 {
            return Err(ModelError::new(
                file,
                "$.options.gravity",
                format!("true, false or g >= 0 (length unit/s2), got {g:e}"),
            ));
        }
    }
    o.integrator
        .check()
        .map_err(|e| ModelError::new(file, "$.options.integrator", e))?;
    if let Some(dt) = m.outputs.interval {
        pos("$.outputs.interval", dt)?;
    }
    // Every plot file stays inside the output folder, clear of the program's own files.
    crate::output::plot_files(&m.outputs.plots, file)?;
    if m.nodes.is_empty() {
        return Err(ModelError::new(
            file,
            "$.nodes",
            "a model needs at least one node",
        ));
    }
    Ok(())
}
