//! The journal: one JSON line per finished case, appended, flushed and fsync'd as soon as the
//! case finishes, so that an interrupted sweep loses at most the cases that were running.
//!
//! The first line names the sweep (a fingerprint of the model, the cases and the metrics); a
//! journal of another sweep is refused. A last line cut short by an interruption (no newline)
//! is dropped on reading and the file is truncated to its last complete line before appending.

use super::SweepError;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Journal format version.
const VERSION: u32 = 1;

#[derive(Debug, Serialize, Deserialize)]
struct Header {
    guideway_sweep_journal: u32,
    fingerprint: String,
    cases: usize,
}

/// The outcome of one case, as journaled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    pub case: usize,
    pub params: Vec<f64>,
    pub seed: Option<u64>,
    /// One value per metric; `None` when it could not be computed (non-finite or failed).
    pub metrics: Vec<Option<f64>>,
    /// `None` when the case ran to completion.
    pub error: Option<String>,
    /// Wall time of the case (not part of cases.csv: it depends on the machine).
    pub seconds: f64,
}

/// An open journal.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: std::fs::File,
}

impl Journal {
    /// Open (or create) the journal at `path` for the sweep `fingerprint` with `cases` cases;
    /// returns it with the entries already there, by case id.
    pub fn open(
        path: &Path,
        fingerprint: &str,
        cases: usize,
    ) -> Result<(Journal, BTreeMap<usize, Entry>)> {
        let io = |e: std::io::Error| Error::io(path, e);
        let mut done = BTreeMap::new();
        let exists = path.exists();
        if exists {
            let bytes = std::fs::read(path).map_err(io)?;
            // Only complete lines count: an interrupted write leaves a fragment without '\n'.
            let complete = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            let text = std::str::from_utf8(&bytes[..complete])
                .map_err(|e| Error::io(path, format!("not UTF-8: {e}")))?;
            let mut lines = text.lines();
            if let Some(h) = lines.next() {
                {
                    let header: Header = serde_json::from_str(h)
                        .map_err(|e| Error::io(path, format!("not a sweep journal ({e})")))?;
                    if header.guideway_sweep_journal != VERSION
                        || header.fingerprint != fingerprint
                        || header.cases != cases
                    {
                        return Err(SweepError::ForeignJournal {
                            journal: path.to_path_buf(),
                        }
                        .into());
                    }
                }
            }
            for (n, line) in lines.enumerate() {
                if line.trim().is_empty() {
                    continue;
                }
                let e: Entry = serde_json::from_str(line).map_err(|e| {
                    Error::io(path, format!("line {}: broken journal entry: {e}", n + 2))
                })?;
                if e.case >= cases {
                    return Err(Error::io(
                        path,
                        format!(
                            "line {}: case {} is outside this sweep's {cases} cases",
                            n + 2,
                            e.case
                        ),
                    ));
                }
                // A case appears once; should a second copy ever exist, the first one wins.
                done.entry(e.case).or_insert(e);
            }
            if complete < bytes.len() || complete == 0 {
                let f = std::fs::OpenOptions::new()
                    .write(true)
                    .open(path)
                    .map_err(io)?;
                f.set_len(complete as u64).map_err(io)?;
                f.sync_all().map_err(io)?;
            }
        }
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(io)?;
        if file.metadata().map_err(io)?.len() == 0 {
            let h = Header {
                guideway_sweep_journal: VERSION,
                fingerprint: fingerprint.to_string(),
                cases,
            };
            let line =
                serde_json::to_string(&h).map_err(|e| SweepError::JournalLine(e.to_string()))?;
            writeln!(file, "{line}").map_err(io)?;
            file.sync_all().map_err(io)?;
        }
        Ok((
            Journal {
                path: path.to_path_buf(),
                file,
            },
            done,
        ))
    }

    /// Append one entry and make it durable before returning.
    pub fn append(&mut self, e: &Entry) -> Result<()> {
        let mut line =
            serde_json::to_string(e).map_err(|err| SweepError::JournalLine(err.to_string()))?;
        line.push('\n');
        // One write call per line: with O_APPEND the line lands whole at the end.
        self.file
            .write_all(line.as_bytes())
            .map_err(|err| Error::io(&self.path, err))?;
        self.file
            .sync_data()
            .map_err(|err| Error::io(&self.path, err))
    }
}
