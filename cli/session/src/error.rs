//! Errors of the session library: one variant per cause (the command exits with status 2 on
//! every one, the Python package raises its exception for each).

use std::path::PathBuf;

/// Why a session call failed. The large causes are boxed, so that every `Result` of the session
/// (and of the command built on it) stays small.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A robot description was rejected.
    #[error(transparent)]
    Model(Box<symdyn_model::ModelError>),
    /// Generation failed.
    #[error(transparent)]
    Generate(Box<symdyn_codegen::GenerateError>),
    /// Neither a compiled-in robot nor an existing robot file.
    #[error("unknown robot `{0}`: not a compiled-in robot (see `symdyn robots`) nor a robot file")]
    UnknownRobot(String),
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// An output path that symdyn refuses to write (it would replace an input or a node that
    /// is not a regular file).
    #[error("{}: {why}", path.display())]
    Output {
        /// The path.
        path: PathBuf,
        /// Why it is refused.
        why: String,
    },
    /// An output path that is, by file identity, a file the command read (however it is
    /// spelt: another relative path, an absolute one, a hard link).
    #[error("{}: is an input of this command (the same file as {}); refusing to overwrite it", path.display(), input.display())]
    OutputIsInput {
        /// The output path.
        path: PathBuf,
        /// The input, as its path was given.
        input: PathBuf,
    },
    /// An output folder that holds a file the command read (replacing the folder could remove
    /// it).
    #[error("{}: holds {}, an input of this command; refusing to replace the folder", path.display(), input.display())]
    OutputHoldsInput {
        /// The output folder.
        path: PathBuf,
        /// The input, as its path was given.
        input: PathBuf,
    },
    /// Two outputs of one command at one path (one would be lost).
    #[error("{}: is also the path of {}; give each output its own path", path.display(), other.display())]
    SameOutput {
        /// The later output.
        path: PathBuf,
        /// The output claimed first.
        other: PathBuf,
    },
    /// The manifest of an existing output folder is not one symdyn writes (a line that is not
    /// a plain file name, binary, too large, not a regular file): nothing is replaced.
    #[error("{}: {what}; refusing to replace the folder", path.display())]
    Manifest {
        /// The manifest.
        path: PathBuf,
        /// Which line is wrong and how.
        what: String,
    },
    /// An existing output folder holds an entry its manifest does not list (the user's file).
    #[error("{} was not written by symdyn (not in its .symdyn-manifest); refusing to replace {}", path.display(), folder.display())]
    ForeignEntry {
        /// The entry.
        path: PathBuf,
        /// The output folder.
        folder: PathBuf,
    },
    /// A states file is malformed.
    #[error("{}: {what}", path.display())]
    States {
        /// The file.
        path: PathBuf,
        /// Which element is wrong and how.
        what: String,
    },
    /// Identification failed for a reason other than a bad sample.
    #[error(transparent)]
    Identify(#[from] symdyn_identify::IdentifyError),
    /// An invalid delay, gain, trajectory or simulation setting (boxed: it is the largest
    /// cause, and every call returns this type).
    #[error(transparent)]
    Control(Box<symdyn_controller::ControlError>),
    /// A bad argument combination or value.
    #[error("{0}")]
    Usage(String),
    /// A field asked for by name that this robot or backend cannot give.
    #[error("--only {field}: not available: {why}")]
    FieldUnavailable {
        /// The field.
        field: &'static str,
        /// Why not.
        why: &'static str,
    },
}

impl From<symdyn_controller::ControlError> for Error {
    fn from(e: symdyn_controller::ControlError) -> Self {
        Error::Control(Box::new(e))
    }
}

impl From<symdyn_model::ModelError> for Error {
    fn from(e: symdyn_model::ModelError) -> Self {
        Error::Model(Box::new(e))
    }
}

impl From<symdyn_codegen::GenerateError> for Error {
    fn from(e: symdyn_codegen::GenerateError) -> Self {
        Error::Generate(Box::new(e))
    }
}
