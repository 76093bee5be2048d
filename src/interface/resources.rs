//! What an FMU packs under `resources/`: the model file and the data files it references.

use crate::model::{Initial, Model};
use std::path::{Path, PathBuf};

/// The model file inside an FMU's `resources` directory.
pub const MODEL_FILE: &str = "model.json";

/// Data files a model references, relative to the model file's directory, sorted.
pub fn data_files_of(model: &Model) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for r in &model.roughness {
        if let crate::model::Roughness::TableT { file: Some(f), .. }
        | crate::model::Roughness::TableX { file: Some(f), .. } = r
        {
            out.push(PathBuf::from(f));
        }
    }
    for f in &model.forces {
        if let crate::model::TimeFunction::Table { file: Some(f), .. } = &f.history {
            out.push(PathBuf::from(f));
        }
    }
    if let Initial::File { file } = &model.initial {
        out.push(PathBuf::from(file));
    }
    if let Some(f) = model
        .options
        .speed_table
        .as_ref()
        .and_then(|t| t.file.as_ref())
    {
        out.push(PathBuf::from(f));
    }
    out.sort();
    out.dedup();
    out
}

/// A data file's path inside `resources/` (forward slashes), or `None` if it would leave it.
pub fn resource_name(rel: &Path) -> Option<String> {
    let mut parts = Vec::new();
    for c in rel.components() {
        match c {
            std::path::Component::Normal(p) => parts.push(p.to_str()?.to_string()),
            std::path::Component::CurDir => {}
            _ => return None,
        }
    }
    (!parts.is_empty()).then(|| parts.join("/"))
}
