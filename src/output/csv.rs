//! Results files, written through [`super::write`] so that a run that fails or is interrupted
//! never leaves a half-written results file behind.

use super::OutputError;
use crate::error::Result;
use std::path::Path;

/// Recorded samples: time and one value per channel.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recording {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    /// `values[k]` is the sample at `time[k]`, one entry per channel.
    pub values: Vec<Vec<f64>>,
}

impl Recording {
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.names.iter().position(|n| n == name)?;
        Some(self.values.iter().map(|r| r[j]).collect())
    }
}

pub use super::write::write_atomic;

/// results.csv: `time` first, one column per channel, values with full precision (shortest
/// representation that round-trips).
pub fn write_csv(path: &Path, rec: &Recording) -> Result<()> {
    write_csv_into(super::write::TempFile::new(path)?, rec)
}

/// [`write_csv`] into a temporary file made beforehand (`simulate` makes it before the run, which
/// shows early that the output folder is writable), renamed into place when complete.
pub fn write_csv_into(tmp: super::write::TempFile, rec: &Recording) -> Result<()> {
    use std::io::Write;
    let mut w = std::io::BufWriter::new(tmp.file());
    let r = (|| -> std::io::Result<()> {
        write!(w, "time")?;
        for n in &rec.names {
            write!(w, ",{n}")?;
        }
        writeln!(w)?;
        for (t, row) in rec.time.iter().zip(&rec.values) {
            write!(w, "{t:?}")?;
            for v in row {
                write!(w, ",{v:?}")?;
            }
            writeln!(w)?;
        }
        w.flush()
    })();
    drop(w);
    r.map_err(|e| crate::error::Error::io(tmp.target(), format!("cannot write: {e}")))?;
    tmp.persist()
}

/// Read a results.csv back (for `guideway metrics` and tests).
pub fn read_csv(text: &str) -> std::result::Result<Recording, OutputError> {
    let mut lines = text.lines();
    let header = lines.next().ok_or(OutputError::Empty)?;
    let mut cols = header.split(',');
    if cols.next() != Some("time") {
        return Err(OutputError::FirstColumn);
    }
    let names: Vec<String> = cols.map(str::to_string).collect();
    let mut rec = Recording {
        names,
        ..Default::default()
    };
    for (ln, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let vals: std::result::Result<Vec<f64>, _> =
            line.split(',').map(|s| s.trim().parse::<f64>()).collect();
        let vals = vals.map_err(|e| OutputError::NotANumber {
            line: ln + 2,
            message: e.to_string(),
        })?;
        if vals.len() != rec.names.len() + 1 {
            return Err(OutputError::Columns {
                line: ln + 2,
                got: vals.len(),
                expected: rec.names.len() + 1,
            });
        }
        rec.time.push(vals[0]);
        rec.values.push(vals[1..].to_vec());
    }
    Ok(rec)
}
