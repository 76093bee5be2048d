//! Piecewise-linear tables (force-deflection, force-velocity, roughness, time histories).

use crate::error::ModelError;

/// A table of (x, y) points with strictly increasing x, interpolated linearly and extrapolated
/// along its end segments (a single point is a constant).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl Table {
    /// Check and build; `path` names the points array for errors (`$.elements[2].curve`).
    pub fn new(points: &[[f64; 2]], file: &str, path: &str) -> Result<Table, ModelError> {
        if points.is_empty() {
            return Err(ModelError::new(
                file,
                path,
                "a table needs at least one point",
            ));
        }
        for (k, p) in points.iter().enumerate() {
            if !p[0].is_finite() || !p[1].is_finite() {
                return Err(ModelError::new(
                    file,
                    format!("{path}[{k}]"),
                    format!("must be finite, got [{}, {}]", p[0], p[1]),
                ));
            }
            if k > 0 && p[0] <= points[k - 1][0] {
                return Err(ModelError::new(
                    file,
                    format!("{path}[{k}][0]"),
                    format!(
                        "table is not monotonic: {} follows {} (abscissas must increase strictly)",
                        p[0],
                        points[k - 1][0]
                    ),
                ));
            }
        }
        Ok(Table {
            x: points.iter().map(|p| p[0]).collect(),
            y: points.iter().map(|p| p[1]).collect(),
        })
    }

    /// Value and slope at `x`.
    #[inline]
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let n = self.x.len();
        if n == 1 {
            return (self.y[0], 0.0);
        }
        // Segment k spans x[k]..x[k+1]; ends extrapolate.
        let k = match self.x.partition_point(|&xi| xi <= x) {
            0 => 0,
            p if p >= n => n - 2,
            p => p - 1,
        };
        let s = (self.y[k + 1] - self.y[k]) / (self.x[k + 1] - self.x[k]);
        (self.y[k] + s * (x - self.x[k]), s)
    }

    /// The breakpoints (kinks) of the table.
    pub fn breakpoints(&self) -> &[f64] {
        &self.x
    }
}

/// The table of `points` inline, or of the two-column CSV file `csv` (relative to `base_dir`) when
/// one is given; `path` is the object that holds them (`$.roughness[2]`, `$.forces[0].history`).
pub fn points_or_file(
    points: &[[f64; 2]],
    csv: &Option<String>,
    base_dir: &std::path::Path,
    file: &str,
    path: &str,
) -> Result<Table, ModelError> {
    match csv {
        Some(name) => {
            let pts = read_points(&base_dir.join(name), file, &format!("{path}.file"))?;
            Table::new(&pts, &format!("{file} ({name})"), &format!("{path}.file"))
        }
        None => Table::new(points, file, &format!("{path}.points")),
    }
}

/// Read a two-column CSV file (comments with '#', optional header line) into points.
pub fn read_points(
    path: &std::path::Path,
    file_label: &str,
    json_path: &str,
) -> Result<Vec<[f64; 2]>, ModelError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        ModelError::new(
            file_label,
            json_path,
            format!("cannot read data file \"{}\": {e}", path.display()),
        )
    })?;
    let mut pts = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = line
            .split([',', ';', ' ', '\t'])
            .filter(|c| !c.is_empty())
            .collect();
        let parsed: Option<Vec<f64>> = cols.iter().take(2).map(|c| c.parse::<f64>().ok()).collect();
        match parsed {
            Some(v) if v.len() == 2 => pts.push([v[0], v[1]]),
            _ if pts.is_empty() => continue, // a header line before the data
            _ => {
                return Err(ModelError::new(
                    file_label,
                    json_path,
                    format!(
                        "{}:{}: expected two numbers, got \"{line}\"",
                        path.display(),
                        ln + 1
                    ),
                ))
            }
        }
    }
    Ok(pts)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn interpolates_and_extrapolates() {
        let t = Table::new(&[[0.0, 0.0], [1.0, 2.0], [3.0, 3.0]], "f", "$.t").unwrap();
        assert_eq!(t.eval(0.5), (1.0, 2.0));
        assert_eq!(t.eval(2.0), (2.5, 0.5));
        assert_eq!(t.eval(-1.0), (-2.0, 2.0));
        assert_eq!(t.eval(5.0), (4.0, 0.5));
    }
    #[test]
    fn refuses_non_monotonic() {
        let e = Table::new(
            &[[0.0, 0.0], [1.0, 2.0], [1.0, 3.0]],
            "m.json",
            "$.elements[2].curve",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[2].curve[2][0]");
        assert!(e.message.contains("not monotonic"));
    }
}
