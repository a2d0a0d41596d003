//! Which file a path names, whatever its spelling: the identity that protects a command's
//! inputs ([`Inputs`]) and keeps two outputs apart ([`Outputs`]).

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use symdyn_model::Model;

use crate::Error;
use crate::source::Selected;

/// The identity of a file: its device and inode on Unix, so that `x`, `../dir/x`, `/abs/x`, a
/// path through a symbolic link and a hard link all name one file (comparing names cannot see
/// the last two). Elsewhere, the canonical path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileId(Id);

#[cfg(unix)]
type Id = (u64, u64);
#[cfg(not(unix))]
type Id = PathBuf;

impl FileId {
    /// The file `path` leads to (following symbolic links), if there is one.
    pub fn of(path: &Path) -> Option<FileId> {
        let m = std::fs::metadata(path).ok()?;
        Some(FileId::from_metadata(path, &m))
    }

    /// The node at `path` itself (a symbolic link is not followed), if there is one.
    pub fn of_node(path: &Path) -> Option<FileId> {
        let m = std::fs::symlink_metadata(path).ok()?;
        Some(FileId::from_metadata(path, &m))
    }

    /// The identity of `path`, whose metadata `m` has been read.
    #[cfg(unix)]
    pub(crate) fn from_metadata(_path: &Path, m: &std::fs::Metadata) -> FileId {
        use std::os::unix::fs::MetadataExt;
        FileId((m.dev(), m.ino()))
    }

    /// The identity of `path`, whose metadata `m` has been read.
    #[cfg(not(unix))]
    pub(crate) fn from_metadata(path: &Path, _m: &std::fs::Metadata) -> FileId {
        FileId(std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()))
    }
}

/// The files a command read, by identity: no output may replace one, and no output folder
/// may hold one.
#[derive(Debug, Clone, Default)]
pub struct Inputs {
    files: Vec<(PathBuf, FileId)>,
}

impl Inputs {
    /// No inputs yet.
    pub fn new() -> Inputs {
        Inputs::default()
    }

    /// The files at `paths` (those that exist; a path that names nothing cannot be replaced).
    pub fn from_paths(paths: &[&Path]) -> Inputs {
        let mut inputs = Inputs::new();
        for p in paths {
            inputs.add(p);
        }
        inputs
    }

    /// Adds the file `path` leads to, if there is one.
    pub fn add(&mut self, path: &Path) -> &mut Inputs {
        if let Some(id) = FileId::of(path)
            && !self.files.iter().any(|(_, i)| *i == id)
        {
            self.files.push((path.to_path_buf(), id));
        }
        self
    }

    /// Adds every file `model` was read from: the robot file and the URDF it points at.
    pub fn add_model(&mut self, model: &Model) -> &mut Inputs {
        for input in &model.provenance().inputs {
            self.add(&input.path);
        }
        self
    }

    /// Adds the robot file of `sel` and every file its model was read from.
    pub fn add_selected(&mut self, sel: &Selected) -> &mut Inputs {
        self.add(&sel.path);
        self.add_model(&sel.model)
    }

    /// The input (as its path was given) that is the file `id`, if any.
    pub fn find(&self, id: &FileId) -> Option<&Path> {
        self.files
            .iter()
            .find(|(_, i)| i == id)
            .map(|(p, _)| p.as_path())
    }

    /// The first input that lies inside the folder `dir` (at any depth, however either path is
    /// spelt), if any.
    pub fn under(&self, dir: &Path) -> Option<&Path> {
        let dir = FileId::of(dir)?;
        self.files
            .iter()
            .find(|(p, _)| {
                std::fs::canonicalize(p).is_ok_and(|c| {
                    c.ancestors()
                        .skip(1)
                        .any(|a| FileId::of(a).as_ref() == Some(&dir))
                })
            })
            .map(|(p, _)| p.as_path())
    }
}

/// Where an output goes, by identity: the deepest existing folder on its path and the names
/// below it. Two spellings of one place compare equal, whether the output exists yet or not.
#[derive(Debug, PartialEq, Eq)]
struct Place {
    base: Option<FileId>,
    rest: Vec<OsString>,
}

fn place(path: &Path) -> Place {
    let mut rest = Vec::new();
    let mut p = path;
    loop {
        match (p.parent(), p.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                let parent = if parent.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    parent
                };
                if let Some(id) = FileId::of(parent) {
                    rest.reverse();
                    return Place {
                        base: Some(id),
                        rest,
                    };
                }
                p = parent;
            }
            // `/`, `..` or a path ending in `..`: compared as spelt.
            _ => {
                rest.push(p.as_os_str().to_os_string());
                rest.reverse();
                return Place { base: None, rest };
            }
        }
    }
}

/// The outputs of one command, checked against its inputs and against each other before
/// anything is written.
#[derive(Debug, Default)]
pub struct Outputs {
    inputs: Inputs,
    claimed: Vec<(PathBuf, Place)>,
}

impl Outputs {
    /// The outputs of a command that read `inputs`.
    pub fn new(inputs: Inputs) -> Outputs {
        Outputs {
            inputs,
            claimed: Vec::new(),
        }
    }

    /// The inputs the outputs are checked against.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Checks `path` as an output file ([`check_output_file`](super::check_output_file)) and
    /// claims it: a second output at the same place is refused.
    pub fn file(&mut self, path: &Path) -> Result<(), Error> {
        super::check_output_file(path, &self.inputs)?;
        self.claim(path)
    }

    /// Checks `path` as an output folder ([`check_output_folder`](super::check_output_folder))
    /// and claims it.
    pub fn folder(&mut self, path: &Path) -> Result<(), Error> {
        super::check_output_folder(path, &self.inputs)?;
        self.claim(path)
    }

    fn claim(&mut self, path: &Path) -> Result<(), Error> {
        let here = place(path);
        if let Some((other, _)) = self.claimed.iter().find(|(_, p)| *p == here) {
            return Err(Error::SameOutput {
                path: path.to_path_buf(),
                other: other.clone(),
            });
        }
        self.claimed.push((path.to_path_buf(), here));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_file_under_every_spelling_is_one_file() {
        let d = tempfile::tempdir().unwrap();
        let sub = d.path().join("sub");
        std::fs::create_dir(&sub).unwrap();
        let f = sub.join("x.txt");
        std::fs::write(&f, "x").unwrap();
        let inputs = Inputs::from_paths(&[&f]);
        let dotted = sub.join("../sub/x.txt");
        assert_eq!(
            inputs.find(&FileId::of(&dotted).unwrap()),
            Some(f.as_path())
        );
        #[cfg(unix)]
        {
            let hard = d.path().join("hard.txt");
            std::fs::hard_link(&f, &hard).unwrap();
            assert!(inputs.find(&FileId::of(&hard).unwrap()).is_some());
            let link = d.path().join("link");
            std::os::unix::fs::symlink(&sub, &link).unwrap();
            assert!(
                inputs
                    .find(&FileId::of(&link.join("x.txt")).unwrap())
                    .is_some()
            );
            assert_eq!(inputs.under(&link), Some(f.as_path()));
        }
        assert_eq!(inputs.under(d.path()), Some(f.as_path()));
        assert_eq!(inputs.under(&d.path().join("nothing")), None);
    }

    #[test]
    fn two_spellings_of_one_new_path_are_one_output() {
        let d = tempfile::tempdir().unwrap();
        let mut outs = Outputs::new(Inputs::new());
        let a = d.path().join("new/a.json");
        outs.file(&d.path().join("a.json")).unwrap();
        outs.file(&a).unwrap();
        let again = d.path().join("new/../a.json");
        // `new` does not exist, so `new/..` cannot be resolved: a spelling compared as is.
        let _ = outs.file(&again);
        let e = outs.file(&d.path().join("./a.json")).unwrap_err();
        assert!(matches!(e, Error::SameOutput { .. }), "{e}");
        assert!(e.to_string().contains("a.json"), "{e}");
    }
}
