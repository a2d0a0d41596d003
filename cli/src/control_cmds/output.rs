//! Output directories written all at once: everything goes into a hidden temporary directory
//! (a `tempfile` directory) created beside the target, renamed into place only when complete.

use std::fs;
use std::path::{Path, PathBuf};

use super::ControlCmdError;

/// Marker file identifying a directory this tool wrote (only such directories are replaced).
const MARKER: &str = ".symdyn-control-output";

/// A temporary directory that becomes `target` on [`commit`](Self::commit) and is removed if
/// dropped before.
pub struct StagedDir {
    target: PathBuf,
    tmp: tempfile::TempDir,
}

/// An I/O error on `path`.
pub fn io(path: &Path, source: std::io::Error) -> ControlCmdError {
    ControlCmdError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Checks that `target` may be written: absent, an empty directory, or a directory this tool
/// wrote before.
fn check_target(target: &Path) -> Result<(), ControlCmdError> {
    if !target.exists() {
        return Ok(());
    }
    if !target.is_dir() {
        return Err(ControlCmdError::Output(format!(
            "{} exists and is not a directory",
            target.display()
        )));
    }
    let empty = fs::read_dir(target)
        .map_err(|e| io(target, e))?
        .next()
        .is_none();
    if !empty && !target.join(MARKER).exists() {
        return Err(ControlCmdError::Output(format!(
            "{} is a non-empty directory not written by symdyn; refusing to replace it",
            target.display()
        )));
    }
    Ok(())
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
        fs::create_dir_all(&parent).map_err(|e| io(&parent, e))?;
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{name}.tmp-"))
            .tempdir_in(&parent)
            .map_err(|e| io(&parent, e))?;
        let marker = tmp.path().join(MARKER);
        fs::write(&marker, "written by symdyn; safe to replace\n").map_err(|e| io(&marker, e))?;
        Ok(Self {
            target: target.to_path_buf(),
            tmp,
        })
    }

    /// Path of `file` inside the staging directory.
    pub fn path(&self, file: &str) -> PathBuf {
        self.tmp.path().join(file)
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

    /// Moves the finished directory into place (replacing an earlier output).
    pub fn commit(self) -> Result<PathBuf, ControlCmdError> {
        if self.target.exists() {
            fs::remove_dir_all(&self.target).map_err(|e| io(&self.target, e))?;
        }
        fs::rename(self.tmp.path(), &self.target).map_err(|e| io(&self.target, e))?;
        // Renamed away: nothing is left for the TempDir to remove.
        let _ = self.tmp.keep();
        Ok(self.target)
    }
}
