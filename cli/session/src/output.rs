//! Writing a result file: the output path is checked first (never an input of the command,
//! never a directory, link or device), and the file is written through a temporary file beside
//! it that is renamed into place only when complete, so that a failure leaves nothing behind
//! and never a half-written file in place of the user's.

use std::io::Write;
use std::path::Path;

use crate::Error;

/// Refuses an output path that would destroy something: an input of the command (the robot
/// file; `generate` reads nothing else of the user's that could be named), or an existing
/// path that is not a regular file (a directory, symlink, FIFO or device node would be
/// replaced by the rename, not written through).
pub fn check_output_path(path: &Path, inputs: &[&Path]) -> Result<(), Error> {
    let refuse = |why: &str| Error::Output {
        path: path.to_path_buf(),
        why: why.to_string(),
    };
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(source) => {
            return Err(Error::Io {
                path: path.to_path_buf(),
                source,
            });
        }
        Ok(m) if m.is_dir() => return Err(refuse("is a directory; give a file name")),
        Ok(m) if m.file_type().is_symlink() => {
            return Err(refuse(
                "is a symbolic link; give the path of a regular file",
            ));
        }
        Ok(m) if !m.is_file() => {
            return Err(refuse(
                "is not a regular file (a FIFO, socket or device); symdyn writes only regular files",
            ));
        }
        Ok(_) => {}
    }
    let target = std::fs::canonicalize(path).ok();
    for input in inputs {
        if target.is_some() && std::fs::canonicalize(input).ok() == target {
            return Err(refuse(
                "is an input of this command; refusing to overwrite it",
            ));
        }
    }
    Ok(())
}

/// Writes `path` through a temporary file beside it (a `tempfile` name, never one of the
/// user's), renamed into place only when `write` has succeeded.
pub fn write_staged(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), Error> {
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
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

/// Writes `bytes` to `path` as [`write_staged`] does.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_staged(path, |w| w.write_all(bytes))
}
