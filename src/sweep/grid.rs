//! The cases of a sweep: a cartesian grid of parameter ranges, or a list file with one case per
//! row; each grid point repeated for every seed.

use super::SweepError;
use crate::error::{Error, Result};

/// One swept parameter: a model value by path and the values it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    /// Path into the model (`options.speed`, `elements.deck.EI`, `$.elements[3].k`).
    pub path: String,
    pub values: Vec<f64>,
}

/// Largest number of cases one sweep may have (grid points x seeds, or list rows x 1), and so
/// also of values one range may expand to (a typo like `0:1e9:1` is refused). Every case is
/// held in memory (about 100 bytes each plus its values) and is a line of the journal and of
/// cases.csv; a bigger study is split into several sweeps.
pub const MAX_CASES: usize = 1_000_000;
const MAX_VALUES: usize = MAX_CASES;

impl ParamSpec {
    /// Parse `path=start:stop:step`, `path=v1,v2,...` or `path=v`. A range includes `stop` when
    /// it lies on the grid (within 1e-9 of a step, so that decimal steps are not lost to rounding);
    /// value i is computed as `start + i * step`, never by accumulation.
    pub fn parse(text: &str) -> Result<ParamSpec> {
        let usage = |message: String| {
            Error::from(SweepError::Option {
                option: "--param",
                text: text.to_string(),
                message,
            })
        };
        let (path, spec) = text.split_once('=').ok_or_else(|| {
            usage("expected <path>=<start>:<stop>:<step> or <path>=<v1>,<v2>,...".into())
        })?;
        let path = path.trim();
        if path.is_empty() {
            return Err(usage("empty path".into()));
        }
        let num = |s: &str| -> Result<f64> {
            let v: f64 = s
                .trim()
                .parse()
                .map_err(|_| usage(format!("\"{s}\" is not a number")))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(usage(format!("{v} is not finite")))
            }
        };
        let values = if spec.contains(':') {
            let parts: Vec<&str> = spec.split(':').collect();
            let [a, b, h] = parts[..] else {
                return Err(usage("a range is <start>:<stop>:<step>".into()));
            };
            let (a, b, h) = (num(a)?, num(b)?, num(h)?);
            if h <= 0.0 {
                return Err(usage(format!("step must be > 0, got {h}")));
            }
            if b < a {
                return Err(usage(format!("stop {b} is below start {a}")));
            }
            let n = ((b - a) / h + 1e-9).floor();
            if n >= MAX_VALUES as f64 {
                return Err(usage(format!(
                    "{:e} values: more than {MAX_VALUES:e}",
                    n + 1.0
                )));
            }
            (0..=n as usize).map(|i| a + i as f64 * h).collect()
        } else {
            spec.split(',').map(num).collect::<Result<Vec<f64>>>()?
        };
        if values.is_empty() {
            return Err(usage("no values".into()));
        }
        Ok(ParamSpec {
            path: path.to_string(),
            values,
        })
    }
}

/// Where the cases come from.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseSource {
    /// Cartesian product; the last parameter varies fastest.
    Grid(Vec<ParamSpec>),
    /// Rows of a list file: `paths` are its columns, `rows` one case each; `seeds` is the
    /// `seed` column when the file has one.
    List {
        paths: Vec<String>,
        rows: Vec<Vec<f64>>,
        seeds: Option<Vec<u64>>,
    },
}

/// How many seeds per grid point, from which base.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Seeds {
    pub count: usize,
    pub base: u64,
}

/// One case: its stable id (index in the sweep), parameter values and seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub id: usize,
    /// Index of its grid point (cases of one point differ only in the seed).
    pub point: usize,
    pub values: Vec<f64>,
    pub seed: Option<u64>,
}

impl CaseSource {
    /// Parameter paths, in column order.
    pub fn paths(&self) -> Vec<String> {
        match self {
            CaseSource::Grid(p) => p.iter().map(|p| p.path.clone()).collect(),
            CaseSource::List { paths, .. } => paths.clone(),
        }
    }

    /// Read a list file: a header of parameter paths (and optionally `seed`), then one row of
    /// numbers per case. Blank lines and lines starting with '#' are skipped.
    pub fn read_list(text: &str, label: &str) -> Result<CaseSource> {
        let bad = |line: usize, message: String| {
            Error::from(SweepError::ListLine {
                file: label.to_string(),
                line,
                message,
            })
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (hl, header) = lines.next().ok_or_else(|| SweepError::EmptyList {
            file: label.to_string(),
        })?;
        let cols: Vec<String> = header
            .split(',')
            .map(|c| c.trim().trim_matches('"').to_string())
            .collect();
        let seed_col = cols.iter().position(|c| c == "seed");
        if cols.iter().any(String::is_empty) {
            return Err(bad(hl + 1, "empty column name".into()));
        }
        // A repeated column would set one model value twice: the last would silently win.
        for (j, c) in cols.iter().enumerate() {
            if let Some(k) = cols[..j].iter().position(|x| x == c) {
                return Err(bad(
                    hl + 1,
                    format!(
                        "column \"{c}\" appears twice (columns {} and {})",
                        k + 1,
                        j + 1
                    ),
                ));
            }
        }
        let paths: Vec<String> = cols.iter().filter(|c| *c != "seed").cloned().collect();
        // A `seed` column alone is a list of Monte Carlo cases (what `--seeds` alone prints).
        if paths.is_empty() && seed_col.is_none() {
            return Err(bad(
                hl + 1,
                "no parameter columns and no seed column".into(),
            ));
        }
        let mut rows = Vec::new();
        let mut seeds = Vec::new();
        for (ln, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != cols.len() {
                return Err(bad(
                    ln + 1,
                    format!("{} values, the header has {}", cells.len(), cols.len()),
                ));
            }
            let mut row = Vec::new();
            for (j, c) in cells.iter().enumerate() {
                if Some(j) == seed_col {
                    seeds.push(c.parse::<u64>().map_err(|_| {
                        bad(
                            ln + 1,
                            format!("seed \"{c}\" is not a non-negative integer"),
                        )
                    })?);
                } else {
                    let v: f64 = c
                        .parse()
                        .map_err(|_| bad(ln + 1, format!("\"{c}\" is not a number")))?;
                    if !v.is_finite() {
                        return Err(bad(ln + 1, format!("{v} is not finite")));
                    }
                    row.push(v);
                }
            }
            rows.push(row);
        }
        if rows.is_empty() {
            return Err(SweepError::NoCases {
                file: label.to_string(),
            }
            .into());
        }
        Ok(CaseSource::List {
            paths,
            rows,
            seeds: seed_col.map(|_| seeds),
        })
    }

    /// Number of grid points (rows of a list), computed without expanding anything; `None`
    /// when it overflows `usize`.
    pub fn points(&self) -> Option<usize> {
        match self {
            CaseSource::Grid(params) => params
                .iter()
                .try_fold(1usize, |n, p| n.checked_mul(p.values.len())),
            CaseSource::List { rows, .. } => Some(rows.len()),
        }
    }

    /// Number of cases (points x seeds per point), checked against [`MAX_CASES`] before
    /// anything is allocated.
    pub fn count(&self, seeds: Option<Seeds>) -> Result<usize> {
        let per = seeds.map_or(1, |s| s.count);
        if per == 0 {
            return Err(SweepError::NoSeeds.into());
        }
        let points = self.points();
        let total = points.and_then(|n| n.checked_mul(per));
        match total {
            Some(n) if n <= MAX_CASES => Ok(n),
            _ => {
                // Counts in full when short, else in {:e} form; "more than" when usize overflows.
                let show = |n: Option<usize>| match n {
                    Some(n) if n < 10_000 => n.to_string(),
                    Some(n) => format!("{:e}", n as f64),
                    None => format!("more than {:e}", usize::MAX as f64),
                };
                let (points, total) = (show(points), show(total));
                let per = show(Some(per));
                Err(SweepError::TooManyCases {
                    points,
                    per,
                    total,
                    max: MAX_CASES,
                }
                .into())
            }
        }
    }

    /// Every case, in id order. With `seeds`, each grid point is repeated `count` times with
    /// seeds `base, base + 1, ...` (case id = point * count + k).
    pub fn cases(&self, seeds: Option<Seeds>) -> Result<Vec<Case>> {
        if let (CaseSource::List { seeds: Some(_), .. }, Some(_)) = (self, seeds) {
            return Err(SweepError::SeedColumnAndSeeds.into());
        }
        let paths = self.paths();
        for (j, p) in paths.iter().enumerate() {
            if paths[..j].contains(p) {
                return Err(SweepError::ParamTwice { path: p.clone() }.into());
            }
        }
        // The bound first: nothing below allocates more than MAX_CASES cases.
        let total = self.count(seeds)?;
        let per = seeds.map_or(1, |s| s.count);
        if let Some(s) = seeds {
            if s.base.checked_add(per as u64 - 1).is_none() {
                return Err(SweepError::SeedOverflow { base: s.base, per }.into());
            }
        }
        let points: Vec<(Vec<f64>, Option<u64>)> = match self {
            CaseSource::Grid(params) => (0..total / per)
                .map(|mut i| {
                    let mut v = vec![0.0; params.len()];
                    for (j, p) in params.iter().enumerate().rev() {
                        v[j] = p.values[i % p.values.len()];
                        i /= p.values.len();
                    }
                    (v, None)
                })
                .collect(),
            CaseSource::List { rows, seeds: s, .. } => rows
                .iter()
                .enumerate()
                .map(|(i, r)| (r.clone(), s.as_ref().map(|s| s[i])))
                .collect(),
        };
        let mut out = Vec::with_capacity(total);
        for (p, (values, seed)) in points.into_iter().enumerate() {
            for k in 0..per {
                out.push(Case {
                    id: out.len(),
                    point: p,
                    values: values.clone(),
                    // Cannot overflow: the last seed was checked above.
                    seed: seeds.map(|s| s.base + k as u64).or(seed),
                });
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn ranges_lists_and_products() {
        let p = ParamSpec::parse("options.speed=10:20:2.5").unwrap();
        assert_eq!(p.values, vec![10.0, 12.5, 15.0, 17.5, 20.0]);
        // 0.1 steps: 0.3 / 0.1 = 2.9999999999999996 must still include the stop.
        assert_eq!(ParamSpec::parse("a=0:0.3:0.1").unwrap().values.len(), 4);
        assert_eq!(
            ParamSpec::parse("a=1,2,5").unwrap().values,
            vec![1.0, 2.0, 5.0]
        );
        assert!(ParamSpec::parse("a=1:0:1").is_err());
        assert!(ParamSpec::parse("a=0:1:0").is_err());
        assert!(ParamSpec::parse("a").is_err());
        let g = CaseSource::Grid(vec![
            ParamSpec::parse("a=1,2").unwrap(),
            ParamSpec::parse("b=5,6,7").unwrap(),
        ]);
        let c = g.cases(Some(Seeds { count: 2, base: 10 })).unwrap();
        assert_eq!(c.len(), 12);
        assert_eq!((c[0].values.clone(), c[0].seed), (vec![1.0, 5.0], Some(10)));
        assert_eq!(
            (c[3].values.clone(), c[3].seed, c[3].point),
            (vec![1.0, 6.0], Some(11), 1)
        );
        assert_eq!(c[11].values, vec![2.0, 7.0]);
    }
    #[test]
    fn list_file() {
        let l = CaseSource::read_list("options.speed, seed\n# comment\n10, 3\n20, 4\n", "l.csv")
            .unwrap();
        let c = l.cases(None).unwrap();
        assert_eq!(c[1].values, vec![20.0]);
        assert_eq!(c[1].seed, Some(4));
        assert!(CaseSource::read_list("a,b\n1\n", "l.csv").is_err());
        let l = CaseSource::read_list("seed\n7\n9\n", "l.csv").unwrap();
        let c = l.cases(None).unwrap();
        assert_eq!((c[1].values.len(), c[1].seed), (0, Some(9)));
    }
}
