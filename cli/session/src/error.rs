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
