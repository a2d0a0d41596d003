//! Output directories written all at once: everything goes into a hidden temporary directory
//! (a `tempfile` directory) created beside the target, renamed into place only when complete.
//!
//! A finished directory carries a manifest, [`MANIFEST`], listing the files symdyn wrote. A
//! rerun replaces only those: a directory holding anything not in its manifest (the user's
//! `notes.txt`) is refused with an error naming the foreign file. Parent folders created for the
//! output are removed again if the command fails, and the staging folder and those parents are
//! removed on SIGINT/SIGTERM ([`install_signal_cleanup`]).

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::ControlCmdError;

/// The manifest of a directory symdyn wrote: one file name per line.
pub const MANIFEST: &str = ".symdyn-manifest";

/// Staging folders and created parents (deepest first) to remove if a signal ends the process.
static PENDING: Mutex<Vec<(PathBuf, Vec<PathBuf>)>> = Mutex::new(Vec::new());

fn pending() -> std::sync::MutexGuard<'static, Vec<(PathBuf, Vec<PathBuf>)>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

fn remove_pending(tmp: &Path, parents: &[PathBuf]) {
    let _ = fs::remove_dir_all(tmp);
    for p in parents {
        // Only if empty: never remove anything that was not ours.
        let _ = fs::remove_dir(p);
    }
}

/// On SIGINT or SIGTERM, removes every staging folder (and the parents created for it) and
/// exits with status 130. Call once, before the first [`StagedDir`].
pub fn install_signal_cleanup() {
    let _ = ctrlc::set_handler(|| {
        for (tmp, parents) in pending().iter() {
            remove_pending(tmp, parents);
        }
        eprintln!("interrupted; removed the partial output");
        std::process::exit(130);
    });
}

/// A temporary directory that becomes `target` on [`commit`](Self::commit) and is removed if
/// dropped before, with any parent folders created for it.
pub struct StagedDir {
    target: PathBuf,
    tmp: Option<tempfile::TempDir>,
    created: Vec<PathBuf>,
}

/// An I/O error on `path`.
pub fn io(path: &Path, source: std::io::Error) -> ControlCmdError {
    ControlCmdError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn read_manifest(dir: &Path) -> Option<Vec<String>> {
    let text = fs::read_to_string(dir.join(MANIFEST)).ok()?;
    Some(
        text.lines()
            .filter(|l| !l.is_empty())
            .map(str::to_string)
            .collect(),
    )
}

/// Checks that `target` may be written: absent, an empty directory, or a directory whose every
/// entry symdyn wrote (listed in its manifest). Returns the files to remove on replacement.
fn check_target(target: &Path) -> Result<Vec<String>, ControlCmdError> {
    if !target.exists() {
        return Ok(Vec::new());
    }
    if !target.is_dir() {
        return Err(ControlCmdError::Output(format!(
            "{} exists and is not a directory",
            target.display()
        )));
    }
    let listed = read_manifest(target).unwrap_or_default();
    for entry in fs::read_dir(target).map_err(|e| io(target, e))? {
        let entry = entry.map_err(|e| io(target, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name != MANIFEST && !listed.contains(&name) {
            return Err(ControlCmdError::Output(format!(
                "{} was not written by symdyn (not in {}); refusing to replace {}",
                entry.path().display(),
                MANIFEST,
                target.display()
            )));
        }
    }
    Ok(listed)
}

/// Creates `dir` and its missing ancestors; returns the ones created, deepest first.
fn create_parents(dir: &Path) -> Result<Vec<PathBuf>, ControlCmdError> {
    let mut missing = Vec::new();
    let mut p = dir.to_path_buf();
    while !p.as_os_str().is_empty() && !p.exists() {
        missing.push(p.clone());
        if !p.pop() {
            break;
        }
    }
    fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    Ok(missing)
}

impl StagedDir {
    /// Checks that `target` may be written and creates the temporary directory beside it.
    pub fn new(target: &Path) -> Result<Self, ControlCmdError> {
        check_target(target)?;
        let name = target
            .file_name()
            .ok_or_else(|| {
                ControlCmdError::Output(format!("{} has no directory name", target.display()))
            })?
            .to_string_lossy()
            .into_owned();
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let created = create_parents(&parent)?;
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{name}.tmp-"))
            .tempdir_in(&parent);
        let tmp = match tmp {
            Ok(t) => t,
            Err(e) => {
                remove_pending(Path::new(""), &created);
                return Err(io(&parent, e));
            }
        };
        pending().push((tmp.path().to_path_buf(), created.clone()));
        Ok(Self {
            target: target.to_path_buf(),
            tmp: Some(tmp),
            created,
        })
    }

    fn tmp_path(&self) -> &Path {
        self.tmp.as_ref().expect("staging directory present").path()
    }

    /// Path of `file` inside the staging directory.
    pub fn path(&self, file: &str) -> PathBuf {
        self.tmp_path().join(file)
    }

    /// Writes `contents` to `file`.
    pub fn write(&self, file: &str, contents: impl AsRef<[u8]>) -> Result<(), ControlCmdError> {
        let p = self.path(file);
        fs::write(&p, contents).map_err(|e| io(&p, e))
    }

    /// Writes `value` as pretty-printed JSON to `file`.
    pub fn write_json(
        &self,
        file: &str,
        value: &impl serde::Serialize,
    ) -> Result<(), ControlCmdError> {
        self.write(file, serde_json::to_string_pretty(value)?)
    }

    /// Writes the manifest and moves the finished directory into place, replacing an earlier
    /// output (only the files its manifest lists; anything else makes it an error).
    pub fn commit(mut self) -> Result<PathBuf, ControlCmdError> {
        let tmp = self.tmp_path().to_path_buf();
        let mut names: Vec<String> = fs::read_dir(&tmp)
            .map_err(|e| io(&tmp, e))?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        self.write(MANIFEST, names.join("\n") + "\n")?;
        // Checked again: the user may have added a file since the command started.
        let old = check_target(&self.target)?;
        if self.target.exists() {
            for f in old.iter().map(String::as_str).chain([MANIFEST]) {
                let p = self.target.join(f);
                if p.is_file() {
                    fs::remove_file(&p).map_err(|e| io(&p, e))?;
                }
            }
            fs::remove_dir(&self.target).map_err(|e| io(&self.target, e))?;
        }
        fs::rename(&tmp, &self.target).map_err(|e| io(&self.target, e))?;
        // Renamed away: nothing is left for the TempDir to remove, and the parents are in use.
        if let Some(t) = self.tmp.take() {
            let _ = t.keep();
        }
        pending().retain(|(p, _)| p != &tmp);
        self.created.clear();
        Ok(self.target.clone())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if let Some(t) = self.tmp.take() {
            let path = t.path().to_path_buf();
            drop(t);
            pending().retain(|(p, _)| p != &path);
        }
        remove_pending(Path::new(""), &self.created);
    }
}
