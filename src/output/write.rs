//! Writing files safely: every file the program writes goes to a temporary file beside the
//! target, created exclusively (`O_CREAT|O_EXCL`, so a planted symlink or file at that name is
//! never followed nor truncated), and is renamed into place only when complete. A temporary
//! file is removed when its guard drops (error, early return, panic unwinding); for SIGINT and
//! SIGTERM the program calls [`remove_own_temps`] on the folders it writes to, which finds its
//! temporary files by the process id in their names (no process-wide list of paths needed).

use crate::error::{Error, Result};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Marks a temporary file's name: `.<target name>.tmp-<pid>-<random>`.
const TMP_MARK: &str = ".tmp-";

/// The folder a file named by `path` lives in (`.` for a bare name).
fn parent_dir(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Open `path` for writing only if nothing (not even a dangling symlink) is there.
fn create_exclusive(path: &Path) -> std::io::Result<File> {
    OpenOptions::new().write(true).create_new(true).open(path)
}

/// A temporary file that becomes `target` on [`TempFile::persist`] and is removed otherwise.
#[derive(Debug)]
pub struct TempFile {
    path: PathBuf,
    target: PathBuf,
    file: Option<File>,
}

impl TempFile {
    /// A fresh temporary file beside `target`. Refuses a target that exists and is not a
    /// regular file or a symlink (a folder, a device such as /dev/null, a FIFO): renaming over
    /// it would replace it.
    pub fn new(target: &Path) -> Result<TempFile> {
        if let Ok(m) = std::fs::symlink_metadata(target) {
            if !m.file_type().is_file() && !m.file_type().is_symlink() {
                return Err(Error::io(
                    target,
                    "exists and is not a regular file; refusing to replace it",
                ));
            }
        }
        let name = target
            .file_name()
            .ok_or_else(|| Error::io(target, "not a file name"))?
            .to_string_lossy()
            .into_owned();
        let dir = parent_dir(target);
        let mut last = None;
        // A name already taken (by chance, or planted) is skipped, never opened.
        for _ in 0..16 {
            let r = getrandom::u64().map_err(|e| Error::io(target, e))?;
            let path = dir.join(format!(".{name}{TMP_MARK}{}-{r:016x}", std::process::id()));
            match create_exclusive(&path) {
                Ok(f) => {
                    return Ok(TempFile {
                        path,
                        target: target.to_path_buf(),
                        file: Some(f),
                    })
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
                Err(e) => return Err(Error::io(target, format!("cannot write: {e}"))),
            }
        }
        Err(Error::io(
            target,
            format!(
                "cannot create a temporary file beside it: {}",
                last.map(|e| e.to_string()).unwrap_or_default()
            ),
        ))
    }

    /// The temporary file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The file it becomes.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The open file.
    pub fn file(&self) -> &File {
        // Only `persist` (which consumes self) takes it.
        self.file
            .as_ref()
            .expect("temporary file open until persisted")
    }

    /// Flush to disk and rename into place.
    pub fn persist(mut self) -> Result<()> {
        let f = self.file.take().expect("persist once");
        f.sync_all()
            .map_err(|e| Error::io(&self.target, format!("cannot write: {e}")))?;
        drop(f);
        std::fs::rename(&self.path, &self.target)
            .map_err(|e| Error::io(&self.target, format!("cannot rename into place: {e}")))?;
        // Renamed: nothing left to remove.
        self.path = PathBuf::new();
        Ok(())
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if !self.path.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Write `path` atomically through a [`TempFile`].
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    write_into(TempFile::new(path)?, write)
}

/// Write a [`TempFile`] made beforehand and rename it into place.
pub fn write_into(
    tmp: TempFile,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    let mut w = std::io::BufWriter::new(tmp.file());
    write(&mut w)
        .and_then(|_| w.flush())
        .map_err(|e| Error::io(tmp.target(), format!("cannot write: {e}")))?;
    drop(w);
    tmp.persist()
}

/// Remove the temporary files of process `pid` in `dir` (what a signal handler calls before
/// exiting). Returns how many it removed.
pub fn remove_own_temps(dir: &Path, pid: u32) -> usize {
    let mark = format!("{TMP_MARK}{pid}-");
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut n = 0;
    for e in entries.flatten() {
        let name = e.file_name();
        let name = name.to_string_lossy();
        if name.starts_with('.') && name.contains(&mark) && std::fs::remove_file(e.path()).is_ok() {
            n += 1;
        }
    }
    n
}

/// `path` made absolute and free of symlinks, also when the file itself does not exist yet
/// (then its folder is resolved and the name appended).
pub fn resolved(path: &Path) -> Option<PathBuf> {
    if let Ok(p) = path.canonicalize() {
        return Some(p);
    }
    let name = path.file_name()?;
    Some(parent_dir(path).canonicalize().ok()?.join(name))
}

/// Refuse to write `out` if it is one of `inputs` (`(what, path)`: "the model", "FMU 2", ...):
/// a command never overwrites what it reads.
pub fn refuse_overwrite<'a>(
    out: &Path,
    inputs: impl IntoIterator<Item = (&'a str, &'a Path)>,
) -> Result<()> {
    let Some(o) = resolved(out) else {
        return Ok(());
    };
    for (what, p) in inputs {
        if resolved(p).is_some_and(|p| p == o) {
            return Err(Error::io(
                out,
                format!(
                    "is {what} ({}): refusing to overwrite an input",
                    p.display()
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("guideway-write-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[cfg(unix)]
    #[test]
    fn exclusive_creation_does_not_follow_a_planted_symlink() {
        let d = dir("link");
        let victim = d.join("victim.txt");
        std::fs::write(&victim, "keep").unwrap();
        let planted = d.join(".x.tmp-1-0");
        std::os::unix::fs::symlink(&victim, &planted).unwrap();
        let e = create_exclusive(&planted).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::AlreadyExists);
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep");
    }

    #[test]
    fn failed_write_leaves_nothing_and_success_leaves_only_the_target() {
        let d = dir("atomic");
        let t = d.join("a.txt");
        let r = write_atomic(&t, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("disk on fire"))
        });
        assert!(r.unwrap_err().to_string().contains("disk on fire"));
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0);
        write_atomic(&t, |w| w.write_all(b"whole")).unwrap();
        let names: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.txt")]);
        assert_eq!(std::fs::read_to_string(&t).unwrap(), "whole");
    }

    #[test]
    fn own_temps_are_found_by_pid_only() {
        let d = dir("pid");
        let mine = TempFile::new(&d.join("r.csv")).unwrap();
        std::fs::write(d.join(".r.csv.tmp-999999999-00"), "").unwrap();
        assert_eq!(remove_own_temps(&d, std::process::id()), 1);
        assert!(!mine.path().exists());
        assert!(d.join(".r.csv.tmp-999999999-00").exists());
    }

    #[test]
    fn a_device_or_folder_is_never_replaced() {
        let d = dir("dev");
        assert!(TempFile::new(&d).is_err());
        #[cfg(unix)]
        assert!(TempFile::new(Path::new("/dev/null"))
            .unwrap_err()
            .to_string()
            .contains("not a regular file"));
    }

    #[test]
    fn overwriting_an_input_is_refused_through_other_spellings() {
        let d = dir("self");
        let m = d.join("m.json");
        std::fs::write(&m, "{}").unwrap();
        let other = d.join(".").join("m.json");
        let e = refuse_overwrite(&other, [("the model", m.as_path())]).unwrap_err();
        assert!(e.to_string().contains("refusing to overwrite"), "{e}");
        assert!(refuse_overwrite(&d.join("n.json"), [("the model", m.as_path())]).is_ok());
    }
}
