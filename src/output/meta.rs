//! `results.meta.json`, the sidecar of a results.csv: the unit system, each channel's unit, the
//! model (path and SHA-256) and the program that wrote it, so that `guideway metrics` and
//! `guideway plot` never have to guess the units of a file (a model in inches read as SI gives
//! a_w 39 times too large).

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The model a result came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelOrigin {
    pub path: String,
    /// SHA-256 of the model file's bytes (hex), when it was read from a file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sha256: Option<String>,
}

/// The sidecar's content.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResultsMeta {
    /// `SI` or `lbf-in-s`.
    pub units: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelOrigin>,
    /// The program and version that wrote the results (`guideway 0.1.0`, `fmpy 0.3.20`).
    pub created_by: String,
    /// The command line.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub command: Option<String>,
    /// Unit of every channel (`m`, `m/s2`, `N`).
    #[serde(default)]
    pub channels: BTreeMap<String, String>,
}

/// `DIR/results.csv` -> `DIR/results.meta.json` (any `X.csv` -> `X.meta.json`).
pub fn sidecar_path(results: &Path) -> PathBuf {
    let stem = results
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "results".into());
    results.with_file_name(format!("{stem}.meta.json"))
}

/// SHA-256 of `bytes`, hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Writes the sidecar of `results` (through the same atomic writer as the results).
pub fn write_meta(results: &Path, meta: &ResultsMeta) -> Result<PathBuf> {
    let path = sidecar_path(results);
    let text = serde_json::to_string_pretty(meta).map_err(|e| super::OutputError::Meta {
        path: path.clone(),
        message: e.to_string(),
    })?;
    super::csv::write_atomic(&path, |w| {
        w.write_all(text.as_bytes())?;
        w.write_all(b"\n")
    })?;
    Ok(path)
}

/// Reads the sidecar of `results`: `Ok(None)` when there is none, an error naming the file when
/// it is there but unreadable.
pub fn read_meta(results: &Path) -> Result<Option<ResultsMeta>> {
    let path = sidecar_path(results);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(Error::io(&path, e)),
    };
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| Error::io(&path, format!("not a results sidecar: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sidecar_sits_beside_the_results() {
        assert_eq!(
            sidecar_path(Path::new("runs/p2/results.csv")),
            Path::new("runs/p2/results.meta.json")
        );
    }

    #[test]
    fn round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("results.csv");
        assert_eq!(read_meta(&csv).unwrap(), None);
        let m = ResultsMeta {
            units: "lbf-in-s".into(),
            model: Some(ModelOrigin {
                path: "p2.json".into(),
                sha256: Some(sha256_hex(b"abc")),
            }),
            created_by: "guideway 0.1.0".into(),
            command: None,
            channels: [("a.z".to_string(), "in".to_string())].into(),
        };
        write_meta(&csv, &m).unwrap();
        assert_eq!(read_meta(&csv).unwrap(), Some(m));
        // The published SHA-256 of "abc" (FIPS 180-2, appendix B.1).
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
