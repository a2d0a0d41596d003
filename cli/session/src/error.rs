//! Errors of the session library: one variant per cause (the command exits with status 2 on
//! every one, the Python package raises its exception for each).

use std::path::PathBuf;

/// Why a session call failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A robot description was rejected.
    #[error(transparent)]
    Model(#[from] symdyn_model::ModelError),
    /// Generation failed.
    #[error(transparent)]
    Generate(#[from] symdyn_codegen::GenerateError),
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
    /// An invalid delay, gain, trajectory or simulation setting.
    #[error(transparent)]
    Control(#[from] symdyn_controller::ControlError),
    /// A bad argument combination or value.
    #[error("{0}")]
    Usage(String),
}
