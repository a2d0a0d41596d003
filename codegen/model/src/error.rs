//! Errors from reading and validating robot descriptions.

use std::path::PathBuf;

/// Why a robot description was rejected. Every variant names the file and, where there is one,
/// the element (link, joint) and field at fault.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is not valid TOML, or its keys or value types do not match the robot-file schema.
    #[error("{file}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// The parser's description, with the offending key and position.
        message: String,
    },
    /// A field has a value outside its allowed range.
    #[error("{file}: {element}: field `{field}`: {reason}")]
    Invalid {
        /// The file.
        file: String,
        /// The link, joint or section the field belongs to.
        element: String,
        /// The field.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The description has no moving joints.
    #[error("{file}: the robot has no links/joints; at least one is needed")]
    NoJoints {
        /// The file.
        file: String,
    },
    /// The chain is longer than symdyn generates code for.
    #[error("{file}: {count} joints exceed the supported maximum of {max}")]
    TooManyJoints {
        /// The file.
        file: String,
        /// Joints in the description.
        count: usize,
        /// [`crate::MAX_DOF`].
        max: usize,
    },
    /// A joint moves only massless bodies (or only mass on its own axis), so M(q) is singular.
    #[error(
        "{file}: joint `{joint}` moves no mass or inertia about its axis; the mass matrix would be singular"
    )]
    SingularMassMatrix {
        /// The file.
        file: String,
        /// The joint.
        joint: String,
    },
    /// The URDF is malformed or does not describe a usable serial chain.
    #[error("{file}: {element}: {reason}")]
    Urdf {
        /// The URDF file (or the robot file that points at it).
        file: String,
        /// The URDF element (`link "x"`, `joint "y"`, ...).
        element: String,
        /// What is wrong.
        reason: String,
    },
}

impl ModelError {
    /// Shorthand for [`ModelError::Invalid`].
    pub fn invalid(file: &str, element: &str, field: &str, reason: &str) -> ModelError {
        ModelError::Invalid {
            file: file.to_string(),
            element: element.to_string(),
            field: field.to_string(),
            reason: reason.to_string(),
        }
    }
}
