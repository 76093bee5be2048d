//! The SVG files a model's plots are written to: names checked at load, before anything runs.

use crate::error::ModelError;

/// Longest plot file name, in bytes: what common file systems allow in one name (NAME_MAX).
pub const MAX_FILE_NAME: usize = 255;

/// The SVG file names, inside the output folder, of `outputs.plots` (in order; `plot1.svg` when
/// there are none). A model names only a plain `*.svg` file name: no folder part (nothing
/// written outside `--out`), no leading `.` (the program's temporary files), no name that the
/// program's own `results.csv` / `summary.txt` or another plot has, ignoring case (a
/// case-insensitive file system would merge them).
pub fn plot_files(plots: &[super::Plot], file: &str) -> Result<Vec<String>, ModelError> {
    if plots.is_empty() {
        return Ok(vec!["plot1.svg".into()]);
    }
    let mut names: Vec<String> = Vec::new();
    for (k, p) in plots.iter().enumerate() {
        let path = format!("$.outputs.plots[{k}].file");
        let name = match &p.file {
            Some(f) => {
                let bad = |why: &str| ModelError::new(file, &path, format!("{f:?}: {why}"));
                if f.contains(['/', '\\']) || std::path::Path::new(f).is_absolute() {
                    return Err(bad(
                        "must be a file name without a folder (plots are written into the output folder)",
                    ));
                }
                if f.starts_with('.') {
                    return Err(bad("must not start with '.'"));
                }
                if f.chars().any(|c| c.is_control() || c == ':') {
                    return Err(bad("must not contain control characters or ':'"));
                }
                if !f.to_ascii_lowercase().ends_with(".svg") || f.len() <= 4 {
                    return Err(bad("must be a name ending in .svg"));
                }
                if f.len() > MAX_FILE_NAME {
                    return Err(bad(&format!(
                        "is {} bytes long, longer than a file name can be ({MAX_FILE_NAME})",
                        f.len()
                    )));
                }
                f.clone()
            }
            None => {
                // At most 64 characters of the title: the name stays a legal file name.
                let slug: String = p
                    .title
                    .chars()
                    .take(64)
                    .map(|c| {
                        if c.is_ascii_alphanumeric() {
                            c.to_ascii_lowercase()
                        } else {
                            '_'
                        }
                    })
                    .collect();
                format!("plot{}_{}.svg", k + 1, slug.trim_matches('_'))
            }
        };
        if let Some(j) = names.iter().position(|n| n.eq_ignore_ascii_case(&name)) {
            return Err(ModelError::new(
                file,
                &path,
                format!("plot file \"{name}\" is also the file of $.outputs.plots[{j}]"),
            ));
        }
        names.push(name);
    }
    Ok(names)
}
