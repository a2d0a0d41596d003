//! Output folders written all at once: everything goes into a hidden temporary folder (a
//! `tempfile` folder) created beside the target, which becomes the target only when complete.
//!
//! A finished folder carries a manifest, [`MANIFEST`], listing the files symdyn wrote. A rerun
//! may replace a folder only if every line of its manifest is a plain file name (never `../x`,
//! an absolute path or `a/b`: a crafted or corrupted manifest must not reach outside), every
//! entry of the folder is a regular file the manifest lists (the user's `notes.txt`, a
//! directory or a symbolic link is refused, naming it), and no input of the run lies inside.
//! Everything is checked before anything moves. The replacement is two renames, the old folder
//! aside whole and the new one into place (undone if the second fails), and only then are the
//! old folder's listed files removed: a refused or failed rerun leaves the previous output
//! exactly as it was.
//!
//! Parent folders created for the output are removed again if the command fails;
//! [`remove_pending`] removes the staging folders and those parents (the command calls it on
//! SIGINT/SIGTERM).

use std::io::Read;
use std::path::{Component, Path, PathBuf};
use std::sync::Mutex;

use super::Inputs;
use super::identity::FileId;
use crate::Error;

/// The manifest of a folder symdyn wrote: one file name per line.
pub const MANIFEST: &str = ".symdyn-manifest";

/// The largest manifest read (1 MiB; symdyn's own list a few hundred bytes): a device or an
/// endless file put in its place is refused at once instead of filling memory.
pub const MAX_MANIFEST_BYTES: u64 = 1 << 20;

/// Staging folders and created parents (deepest first) to remove if a signal ends the process.
static PENDING: Mutex<Vec<(PathBuf, Vec<PathBuf>)>> = Mutex::new(Vec::new());

fn pending() -> std::sync::MutexGuard<'static, Vec<(PathBuf, Vec<PathBuf>)>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

fn remove_staging(tmp: Option<&Path>, parents: &[PathBuf]) {
    if let Some(tmp) = tmp {
        let _ = std::fs::remove_dir_all(tmp);
    }
    for p in parents {
        // Only if empty: never remove anything that was not ours.
        let _ = std::fs::remove_dir(p);
    }
}

/// Removes every staging folder of this process that is not committed yet, and the parents
/// created for it (those still empty). For a signal handler: the process is about to exit.
pub fn remove_pending() {
    for (tmp, parents) in pending().iter() {
        remove_staging(Some(tmp), parents);
    }
}

fn io(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Whether `line` is a plain file name: one normal path component, spelt as such.
fn plain_name(line: &str) -> bool {
    let mut c = Path::new(line).components();
    matches!((c.next(), c.next()), (Some(Component::Normal(n)), None) if n == line)
}

/// The names the manifest of `dir` lists (none without a manifest). Refuses a manifest that is
/// not a regular file, too large, not UTF-8, or with a line that is not a plain file name.
fn read_manifest(dir: &Path) -> Result<Vec<String>, Error> {
    let path = dir.join(MANIFEST);
    let bad = |what: String| Error::Manifest {
        path: path.clone(),
        what,
    };
    let m = match std::fs::symlink_metadata(&path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io(&path, e)),
        Ok(m) => m,
    };
    if !m.is_file() {
        return Err(bad("is not a regular file".into()));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(&path)
        .and_then(|f| f.take(MAX_MANIFEST_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| io(&path, e))?;
    if bytes.len() as u64 > MAX_MANIFEST_BYTES {
        return Err(bad(format!(
            "larger than {MAX_MANIFEST_BYTES} bytes; not a manifest symdyn wrote"
        )));
    }
    let text = String::from_utf8(bytes).map_err(|_| bad("is not UTF-8 text".into()))?;
    let mut names = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.is_empty() {
            continue;
        }
        if !plain_name(line) {
            return Err(bad(format!(
                "line {}: `{}` is not the name of a file directly in {}",
                i + 1,
                line.escape_debug(),
                dir.display()
            )));
        }
        names.push(line.to_string());
    }
    Ok(names)
}

/// Checks that `target` may become an output folder of a run that read `inputs`: absent, or a
/// real folder (not a symbolic link) holding nothing but its manifest and regular files the
/// manifest lists, none of them an input, and no input below it. Returns the files to remove
/// once a new folder has replaced it (`None`: nothing is there).
fn check_target(target: &Path, inputs: &Inputs) -> Result<Option<Vec<String>>, Error> {
    let refuse = |path: &Path, why: &str| Error::Output {
        path: path.to_path_buf(),
        why: why.to_string(),
    };
    let m = match std::fs::symlink_metadata(target) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io(target, e)),
        Ok(m) => m,
    };
    if m.file_type().is_symlink() {
        return Err(refuse(
            target,
            "is a symbolic link; give the output folder itself",
        ));
    }
    if !m.is_dir() {
        return Err(refuse(target, "exists and is not a directory"));
    }
    if let Some(input) = inputs.under(target) {
        return Err(Error::OutputHoldsInput {
            path: target.to_path_buf(),
            input: input.to_path_buf(),
        });
    }
    let listed = read_manifest(target)?;
    let mut remove = Vec::new();
    for entry in std::fs::read_dir(target).map_err(|e| io(target, e))? {
        let entry = entry.map_err(|e| io(target, e))?;
        let path = entry.path();
        let name = entry.file_name();
        if name == MANIFEST {
            continue;
        }
        let Some(name) = name.to_str().filter(|n| listed.iter().any(|l| l == n)) else {
            return Err(Error::ForeignEntry {
                path,
                folder: target.to_path_buf(),
            });
        };
        // The entry itself, never what a symbolic link points at.
        let kind = entry.file_type().map_err(|e| io(&path, e))?;
        if !kind.is_file() {
            return Err(refuse(
                &path,
                "is listed in the folder's manifest but is not a regular file (symdyn writes only \
                 regular files there); refusing to replace the folder",
            ));
        }
        if let Some(input) = FileId::of_node(&path).and_then(|id| inputs.find(&id)) {
            return Err(Error::OutputHoldsInput {
                path: target.to_path_buf(),
                input: input.to_path_buf(),
            });
        }
        remove.push(name.to_string());
    }
    Ok(Some(remove))
}

/// Refuses `target` as an output folder of a run that read `inputs` unless it is absent or an
/// earlier output of symdyn's that holds none of them (see the module documentation).
pub fn check_output_folder(target: &Path, inputs: &Inputs) -> Result<(), Error> {
    check_target(target, inputs).map(|_| ())
}

/// Creates `dir` and its missing ancestors; returns the ones created, deepest first.
fn create_parents(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut missing = Vec::new();
    let mut p = dir.to_path_buf();
    while !p.as_os_str().is_empty() && std::fs::symlink_metadata(&p).is_err() {
        missing.push(p.clone());
        if !p.pop() {
            break;
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    Ok(missing)
}

/// A folder moved into place.
#[derive(Debug)]
pub struct Committed {
    /// The output folder.
    pub path: PathBuf,
    /// Where the previous output was left, if it could not be removed after the swap: files
    /// symdyn did not write appeared in it while the command ran, and are never removed.
    pub previous_kept: Option<PathBuf>,
}

/// A temporary folder that becomes `target` on [`commit`](Self::commit) and is removed if
/// dropped before, with any parent folders created for it.
#[derive(Debug)]
pub struct StagedDir {
    target: PathBuf,
    parent: PathBuf,
    inputs: Inputs,
    tmp: Option<tempfile::TempDir>,
    created: Vec<PathBuf>,
}

impl StagedDir {
    /// Checks that `target` may be written by a run that read `inputs` and creates the
    /// temporary folder beside it.
    pub fn new(target: &Path, inputs: &Inputs) -> Result<Self, Error> {
        check_target(target, inputs)?;
        let refuse = || Error::Output {
            path: target.to_path_buf(),
            why: "has no folder name".into(),
        };
        let name = target.file_name().ok_or_else(refuse)?.to_string_lossy();
        if matches!(target.components().next_back(), Some(Component::ParentDir)) {
            return Err(refuse());
        }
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
                remove_staging(None, &created);
                return Err(io(&parent, e));
            }
        };
        pending().push((tmp.path().to_path_buf(), created.clone()));
        Ok(Self {
            target: target.to_path_buf(),
            parent,
            inputs: inputs.clone(),
            tmp: Some(tmp),
            created,
        })
    }

    fn tmp_path(&self) -> &Path {
        self.tmp.as_ref().expect("staging folder present").path()
    }

    /// Path of `file` inside the staging folder.
    pub fn path(&self, file: &str) -> PathBuf {
        self.tmp_path().join(file)
    }

    /// Writes `contents` to `file`.
    pub fn write(&self, file: &str, contents: impl AsRef<[u8]>) -> Result<(), Error> {
        let p = self.path(file);
        std::fs::write(&p, contents).map_err(|e| io(&p, e))
    }

    /// Writes `value` as pretty-printed JSON to `file`.
    pub fn write_json(&self, file: &str, value: &impl serde::Serialize) -> Result<(), Error> {
        let text = serde_json::to_string_pretty(value).map_err(|e| Error::Output {
            path: self.target.join(file),
            why: e.to_string(),
        })?;
        self.write(file, text)
    }

    /// Writes the manifest and makes the finished folder the target, replacing an earlier
    /// output only as the module documentation describes.
    pub fn commit(mut self) -> Result<Committed, Error> {
        let tmp = self.tmp_path().to_path_buf();
        let mut names: Vec<String> = std::fs::read_dir(&tmp)
            .map_err(|e| io(&tmp, e))?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        self.write(MANIFEST, names.join("\n") + "\n")?;
        // Checked again: the user may have changed the folder since the command started.
        let previous_kept = match check_target(&self.target, &self.inputs)? {
            None => {
                std::fs::rename(&tmp, &self.target).map_err(|e| io(&self.target, e))?;
                None
            }
            Some(old) => swap(&tmp, &self.target, &self.parent, &old)?,
        };
        // Renamed away: nothing is left for the TempDir to remove, and the parents are in use.
        if let Some(t) = self.tmp.take() {
            let _ = t.keep();
        }
        pending().retain(|(p, _)| p != &tmp);
        self.created.clear();
        Ok(Committed {
            path: self.target.clone(),
            previous_kept,
        })
    }
}

/// Replaces the folder `target` by `new` (both in `parent`): the old folder is moved aside
/// whole, the new one moved in (the old one put back if that fails), and then the old folder's
/// `listed` files, its manifest and the emptied folder are removed. Returns where the old folder
/// was left if something it did not list appeared in it meanwhile.
fn swap(
    new: &Path,
    target: &Path,
    parent: &Path,
    listed: &[String],
) -> Result<Option<PathBuf>, Error> {
    let name = target.file_name().unwrap_or_default().to_string_lossy();
    // An empty folder of a fresh name, which the rename replaces (a rename may replace an
    // empty directory, never a full one).
    let aside = tempfile::Builder::new()
        .prefix(&format!(".{name}.old-"))
        .tempdir_in(parent)
        .map_err(|e| io(parent, e))?
        .keep();
    if let Err(e) = std::fs::rename(target, &aside) {
        let _ = std::fs::remove_dir(&aside);
        return Err(io(target, e));
    }
    if let Err(e) = std::fs::rename(new, target) {
        let _ = std::fs::rename(&aside, target);
        return Err(io(target, e));
    }
    for f in listed.iter().map(String::as_str).chain([MANIFEST]) {
        let p = aside.join(f);
        if std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_file()) {
            let _ = std::fs::remove_file(&p);
        }
    }
    Ok(std::fs::remove_dir(&aside).err().map(|_| aside))
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if let Some(t) = self.tmp.take() {
            let path = t.path().to_path_buf();
            drop(t);
            pending().retain(|(p, _)| p != &path);
        }
        remove_staging(None, &self.created);
    }
}

#[cfg(test)]
mod tests;
