//! Output files: the path is checked first (never an input of the command, by identity; never
//! a directory, link or device), and the file is written whole to a temporary file beside it
//! that is renamed into place only on [`StagedFile::commit`], so that a failure (of the command,
//! or of its report on a full standard output) leaves nothing behind and never a half-written
//! file in place of the user's.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::Inputs;
use super::identity::FileId;
use crate::Error;

/// Refuses an output path that would destroy something: any of `inputs` (by identity: another
/// spelling, a symbolic link to its folder or a hard link is the same file), or an existing
/// path that is not a regular file (a directory, symlink, FIFO or device node would be replaced
/// by the rename, not written through).
pub fn check_output_file(path: &Path, inputs: &Inputs) -> Result<(), Error> {
    let refuse = |why: &str| Error::Output {
        path: path.to_path_buf(),
        why: why.to_string(),
    };
    let m = match std::fs::symlink_metadata(path) {
        // Nothing there, so no input is there either.
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(source) => {
            return Err(Error::Io {
                path: path.to_path_buf(),
                source,
            });
        }
        Ok(m) => m,
    };
    if m.is_dir() {
        return Err(refuse("is a directory; give a file name"));
    }
    if m.file_type().is_symlink() {
        return Err(refuse(
            "is a symbolic link; give the path of a regular file",
        ));
    }
    if !m.is_file() {
        return Err(refuse(
            "is not a regular file (a FIFO, socket or device); symdyn writes only regular files",
        ));
    }
    if let Some(input) = inputs.find(&FileId::from_metadata(path, &m)) {
        return Err(Error::OutputIsInput {
            path: path.to_path_buf(),
            input: input.to_path_buf(),
        });
    }
    Ok(())
}

/// [`check_output_file`] against the files at `inputs`.
pub fn check_output_path(path: &Path, inputs: &[&Path]) -> Result<(), Error> {
    check_output_file(path, &Inputs::from_paths(inputs))
}

/// A finished output file waiting beside its target: [`commit`](Self::commit) renames it
/// into place; dropped instead, it is removed and the target is untouched.
#[derive(Debug)]
pub struct StagedFile {
    path: PathBuf,
    tmp: tempfile::NamedTempFile,
    inputs: Inputs,
}

impl StagedFile {
    /// The target path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Renames the file into place, after checking the target again (the user may have put
    /// something there while the command ran).
    pub fn commit(self) -> Result<(), Error> {
        check_output_file(&self.path, &self.inputs)?;
        self.tmp.persist(&self.path).map_err(|e| Error::Io {
            path: self.path.clone(),
            source: e.error,
        })?;
        Ok(())
    }
}

/// Checks `path` against `inputs` and writes it through a temporary file beside it (a
/// `tempfile` name, never one of the user's); nothing is at `path` until the commit.
pub fn stage(
    path: &Path,
    inputs: &Inputs,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<StagedFile, Error> {
    check_output_file(path, inputs)?;
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let tmp = tempfile::NamedTempFile::new_in(dir).map_err(io)?;
    let mut w = std::io::BufWriter::new(tmp);
    write(&mut w).map_err(io)?;
    let tmp = w.into_inner().map_err(|e| io(e.into_error()))?;
    Ok(StagedFile {
        path: path.to_path_buf(),
        tmp,
        inputs: inputs.clone(),
    })
}

/// Writes `path` as [`stage`] does (with no inputs to protect) and commits it at once.
pub fn write_staged(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), Error> {
    stage(path, &Inputs::new(), write)?.commit()
}

/// Writes `bytes` to `path` as [`write_staged`] does.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_staged(path, |w| w.write_all(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dropped_stage_leaves_the_target_untouched_and_nothing_beside_it() {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("out.csv");
        std::fs::write(&out, "previous").unwrap();
        let staged = stage(&out, &Inputs::new(), |w| w.write_all(b"new")).unwrap();
        drop(staged);
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous");
        assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 1);
        stage(&out, &Inputs::new(), |w| w.write_all(b"new"))
            .unwrap()
            .commit()
            .unwrap();
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "new");
    }

    #[cfg(unix)]
    #[test]
    fn a_hard_link_to_an_input_is_the_input() {
        let d = tempfile::tempdir().unwrap();
        let input = d.path().join("in.csv");
        std::fs::write(&input, "data").unwrap();
        let link = d.path().join("out.csv");
        std::fs::hard_link(&input, &link).unwrap();
        let e = stage(&link, &Inputs::from_paths(&[&input]), |w| w.write_all(b"x")).unwrap_err();
        assert!(matches!(e, Error::OutputIsInput { .. }), "{e}");
        assert!(e.to_string().contains("in.csv"), "{e}");
        assert_eq!(std::fs::read_to_string(&input).unwrap(), "data");
    }
}
