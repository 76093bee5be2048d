//! Checks on the model file beyond what the types enforce, each naming its JSON path.

use super::names::{check_name, check_text};
use super::{FmiInput, Model};
use crate::error::ModelError;
use std::collections::HashMap;

/// Validate options and sections; elements validate themselves when built.
pub fn validate(m: &Model, file: &str) -> Result<(), ModelError> {
    let o = &m.options;
    let pos = |path: &str, v: f64| super::check::positive(file, path, v).map(|_| ());
    pos("$.options.step", o.step)?;
    super::check::finite(file, "$.options.start_time", o.start_time)?;
    super::check::finite(file, "$.options.end_time", o.end_time)?;
    if o.end_time <= o.start_time {
        return Err(ModelError::new(
            file,
            "$.options.end_time",
            format!(
                "must be > start_time ({}), got {}",
                crate::limits::fmt_num(o.start_time),
                crate::limits::fmt_num(o.end_time)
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
    super::plots::plot_files(&m.outputs.plots, file)?;
    if m.nodes.is_empty() {
        return Err(ModelError::new(
            file,
            "$.nodes",
            "a model needs at least one node",
        ));
    }
    names(m, file)
}

/// Every named thing follows the one name rule ([`super::names`]); free text holds only
/// characters XML 1.0 can carry. Node components and channel uniqueness are checked where
/// nodes are numbered and channels catalogued.
fn names(m: &Model, file: &str) -> Result<(), ModelError> {
    check_text(file, "$.title", &m.title)?;
    for (k, n) in m.nodes.iter().enumerate() {
        check_name(file, &format!("$.nodes[{k}].name"), "node", &n.name)?;
    }
    for (k, e) in m.elements.iter().enumerate() {
        // A missing name gets a default (`spring3`); a non-string one is refused when built.
        if let Some(name) = e.get("name").and_then(|v| v.as_str()) {
            check_name(file, &format!("$.elements[{k}].name"), "element", name)?;
        }
    }
    let mut lines = HashMap::new();
    for (k, g) in m.guideways.iter().enumerate() {
        let path = format!("$.guideways[{k}].name");
        check_name(file, &path, "guideway", &g.name)?;
        unique(&mut lines, &g.name, path, file, "guideway")?;
    }
    for (k, f) in m.forces.iter().enumerate() {
        if let Some(name) = &f.name {
            check_name(file, &format!("$.forces[{k}].name"), "force", name)?;
        }
    }
    for (k, r) in m.roughness.iter().enumerate() {
        check_name(
            file,
            &format!("$.roughness[{k}].name"),
            "roughness",
            r.name(),
        )?;
    }
    let o = &m.outputs;
    for (k, p) in o.probes.iter().enumerate() {
        check_name(
            file,
            &format!("$.outputs.probes[{k}].name"),
            "probe",
            &p.name,
        )?;
    }
    for (k, c) in o.comfort.iter().enumerate() {
        check_name(
            file,
            &format!("$.outputs.comfort[{k}].name"),
            "comfort meter",
            &c.name,
        )?;
    }
    for (k, p) in o.plots.iter().enumerate() {
        check_text(file, &format!("$.outputs.plots[{k}].title"), &p.title)?;
    }
    for (k, t) in m.trains.iter().enumerate() {
        check_name(file, &format!("$.trains[{k}].name"), "train", &t.name)?;
    }
    if let Some(fmi) = &m.fmi {
        for (k, p) in fmi.parameters.iter().enumerate() {
            let path = format!("$.fmi.parameters[{k}]");
            check_name(file, &format!("{path}.name"), "FMU parameter", &p.name)?;
            if let Some(d) = &p.description {
                check_text(file, &format!("{path}.description"), d)?;
            }
        }
        for (k, i) in fmi.inputs.iter().enumerate() {
            let path = format!("$.fmi.inputs[{k}]");
            check_name(file, &format!("{path}.name"), "FMU input", i.name())?;
            let (FmiInput::Force { description, .. }
            | FmiInput::Actuator { description, .. }
            | FmiInput::Displacement { description, .. }
            | FmiInput::Roughness { description, .. }) = i;
            if let Some(d) = description {
                check_text(file, &format!("{path}.description"), d)?;
            }
        }
    }
    Ok(())
}

/// Refuse a second `name` of the same kind, naming both paths.
fn unique(
    seen: &mut HashMap<String, String>,
    name: &str,
    path: String,
    file: &str,
    what: &str,
) -> Result<(), ModelError> {
    if let Some(first) = seen.get(name) {
        return Err(ModelError::new(
            file,
            &path,
            format!("duplicate {what} name \"{name}\" (first at {first})"),
        ));
    }
    seen.insert(name.to_string(), path);
    Ok(())
}
