//! Where a robot description's files are read from: the disk (with a size limit), or files
//! embedded in a binary at build time (so that a compiled-in robot's model never depends on
//! the robot files present at run time).

use std::io::Read;
use std::path::{Component, Path, PathBuf};

use crate::ModelError;

/// The largest robot file or URDF symdyn reads (64 MiB): real URDFs are well under 1 MiB, and
/// a device or endless pipe (`urdf = "/dev/zero"`) is stopped with a clear error instead of
/// filling memory.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// A source of input files by path.
pub trait Files {
    /// The text of the file at `path`; errors name the file.
    fn read(&self, path: &Path) -> Result<String, ModelError>;
}

/// The file system, each file read up to [`MAX_INPUT_BYTES`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Disk;

impl Files for Disk {
    fn read(&self, path: &Path) -> Result<String, ModelError> {
        let io = |source| ModelError::Io {
            file: path.to_path_buf(),
            source,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let mut bytes = Vec::new();
        file.take(MAX_INPUT_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(io)?;
        if bytes.len() as u64 > MAX_INPUT_BYTES {
            return Err(ModelError::TooLarge {
                file: path.to_path_buf(),
                limit: MAX_INPUT_BYTES,
            });
        }
        String::from_utf8(bytes).map_err(|e| {
            io(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("not UTF-8 text: {e}"),
            ))
        })
    }
}

/// Files held in memory as `(path, text)` pairs, e.g. the `SOURCE_FILES` a generated robot
/// embeds. Paths are compared after removing `.` components, so `robots/./arm.urdf` finds
/// `robots/arm.urdf`.
#[derive(Debug, Clone, Copy)]
pub struct Embedded<'a>(pub &'a [(&'a str, &'a str)]);

fn normal(path: &Path) -> PathBuf {
    path.components()
        .filter(|c| !matches!(c, Component::CurDir))
        .collect()
}

impl Files for Embedded<'_> {
    fn read(&self, path: &Path) -> Result<String, ModelError> {
        let want = normal(path);
        self.0
            .iter()
            .find(|(p, _)| normal(Path::new(p)) == want)
            .map(|(_, text)| (*text).to_string())
            .ok_or_else(|| ModelError::Io {
                file: path.to_path_buf(),
                source: std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    "not among the files embedded at build time",
                ),
            })
    }
}
