//! Errors from reading and validating robot descriptions.
//!
//! Every cause has its own variant: [`Invalid`] (a robot-file or model field) carries an
//! [`InvalidReason`], [`Urdf`] (the URDF or the robot-file keys that point into it) a
//! [`UrdfReason`]. Their `Display` gives the human-readable message.
//!
//! [`Invalid`]: ModelError::Invalid
//! [`Urdf`]: ModelError::Urdf

use std::path::PathBuf;

mod urdf;

pub use urdf::UrdfReason;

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
    /// The file is larger than symdyn reads ([`crate::MAX_INPUT_BYTES`]).
    #[error("{}: larger than the limit of {limit} bytes for robot files and URDFs", file.display())]
    TooLarge {
        /// The file.
        file: PathBuf,
        /// The limit in bytes.
        limit: u64,
    },
    /// The file is not valid TOML, or its keys or value types do not match the robot-file schema
    /// (the toml crate's own message).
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
        reason: InvalidReason,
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
    /// No body has mass or rotational inertia: nothing moves, every quantity would be zero.
    #[error("{file}: no body has mass or rotational inertia; the robot moves nothing")]
    NoMovingMass {
        /// The file.
        file: String,
    },
    /// A warning, refused because the robot file sets `strict = true`.
    #[error("{0} (refused: the robot file sets `strict = true`)")]
    Strict(crate::Warning),
    /// The URDF is malformed or does not describe a usable serial chain.
    #[error("{file}: {element}: {reason}")]
    Urdf {
        /// The URDF file (or the robot file that points at it).
        file: String,
        /// The URDF element (`link "x"`, `joint "y"`, ...) or robot-file key (`locked "x"`).
        element: String,
        /// What is wrong.
        reason: UrdfReason,
    },
}

impl ModelError {
    /// Shorthand for [`ModelError::Invalid`].
    pub fn invalid(file: &str, element: &str, field: &str, reason: InvalidReason) -> ModelError {
        ModelError::Invalid {
            file: file.to_string(),
            element: element.to_string(),
            field: field.to_string(),
            reason,
        }
    }

    /// Shorthand for [`ModelError::Urdf`].
    pub fn urdf(file: &str, element: &str, reason: UrdfReason) -> ModelError {
        ModelError::Urdf {
            file: file.to_string(),
            element: element.to_string(),
            reason,
        }
    }
}

/// What is wrong with a robot-file or model field ([`ModelError::Invalid`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InvalidReason {
    /// Infinite or NaN where a finite number is needed.
    #[error("must be finite")]
    NotFinite,
    /// NaN where a number (possibly infinite) is needed.
    #[error("must be a number")]
    NotANumber,
    /// A negative mass.
    #[error("must not be negative")]
    NegativeMass,
    /// A drive term (armature, friction) that is negative.
    #[error("must not be negative")]
    Negative,
    /// A finite number beyond the documented magnitude bound (`docs/src/reference/limits.md`,
    /// [`crate::bounds`]).
    #[error("magnitude {value:e} exceeds the bound {max:e} (see docs/src/reference/limits.md)")]
    TooLarge {
        /// The value in the file.
        value: f64,
        /// The bound.
        max: f64,
    },
    /// A number outside its allowed range.
    #[error("{value:e} is outside [{min:e}, {max:e}] (see docs/src/reference/limits.md)")]
    OutOfRange {
        /// The value in the file.
        value: f64,
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
    },
    /// A velocity or effort limit that is zero or negative.
    #[error("must be positive")]
    NotPositive,
    /// A fixed-length array with the wrong number of entries.
    #[error("expected {expected} {what}, found {found}{}", line_suffix(*line))]
    WrongLength {
        /// Entries the field needs.
        expected: usize,
        /// Entries the file gives.
        found: usize,
        /// What the entries are.
        what: Entries,
        /// 1-based line of the value in the file, if known.
        line: Option<u32>,
    },
    /// An inertia tensor that is not symmetric.
    #[error("not symmetric: [{row}][{col}] = {upper} but [{col}][{row}] = {lower}")]
    NotSymmetric {
        /// Row of the upper entry.
        row: usize,
        /// Column of the upper entry.
        col: usize,
        /// `inertia[row][col]`.
        upper: f64,
        /// `inertia[col][row]`.
        lower: f64,
    },
    /// An inertia tensor with a negative principal moment.
    #[error(
        "not positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e})",
        moments[0], moments[1], moments[2]
    )]
    NotPositiveSemiDefinite {
        /// The principal moments.
        moments: [f64; 3],
    },
    /// `limits.position` with lower > upper (or NaN).
    #[error("lower limit must not exceed the upper limit")]
    LimitsReversed,
    /// A joint axis that is not a finite unit vector.
    #[error("must be a finite unit vector")]
    NotUnitAxis,
    /// A joint origin whose rotation is not a rotation.
    #[error("rotation is not orthonormal")]
    NotOrthonormal,
    /// A joint with an empty name.
    #[error("joint name is empty")]
    EmptyName,
    /// Two joints with the same name.
    #[error("duplicate joint name")]
    DuplicateJoint,
    /// A robot name that is not a Rust identifier.
    #[error("`{name}` is not an identifier (letters, digits and `_`, not starting with a digit)")]
    NotIdentifier {
        /// The name.
        name: String,
    },
    /// A robot name that is an identifier but cannot name a generated module or type.
    #[error("`{name}` cannot name a generated robot: {}", why.describe(name))]
    ReservedName {
        /// The name.
        name: String,
        /// What it clashes with.
        why: Reserved,
    },
    /// A `convention` other than `standard` or `modified`.
    #[error("unknown DH convention `{found}`; expected \"standard\" or \"modified\"")]
    UnknownConvention {
        /// The value in the file.
        found: String,
    },
    /// A name in `acknowledge_warnings` that is not a warning kind ([`crate::WarningCode`]).
    #[error(
        "unknown warning kind `{found}`; expected one of {}",
        crate::WarningCode::ALL.map(|c| format!("\"{c}\"")).join(", ")
    )]
    UnknownWarningKind {
        /// The value in the file.
        found: String,
    },
    /// A joint `type` other than `revolute` or `prismatic`.
    #[error("unsupported joint type `{found}`; expected \"revolute\" or \"prismatic\"")]
    UnsupportedJointType {
        /// The value in the file.
        found: String,
    },
}

fn line_suffix(line: Option<u32>) -> String {
    line.map(|l| format!(" (line {l})")).unwrap_or_default()
}

/// The entries of a fixed-length array ([`InvalidReason::WrongLength`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum Entries {
    /// Numbers.
    #[error("values")]
    Values,
    /// Rows of a matrix.
    #[error("rows")]
    Rows,
}

/// What a reserved robot name clashes with ([`InvalidReason::ReservedName`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reserved {
    /// A Rust keyword (strict, reserved or `_`), which cannot name a module
    /// ([`crate::KEYWORDS`]).
    Keyword,
    /// A primitive type name, which a module of that name would shadow ([`crate::PRIMITIVES`]).
    Primitive,
    /// An item generated beside the robot modules: `robots.rs` and the runtime re-exports
    /// ([`crate::BESIDE_MODULES`]).
    BesideModules,
    /// The robot's type name (`my_arm` → `MyArm`, see [`crate::type_name`]) equals an item
    /// generated inside its module ([`crate::IN_MODULE`]) or beside it.
    TypeName,
}

impl Reserved {
    /// Why robot `name` clashes, as a clause.
    fn describe(self, name: &str) -> String {
        match self {
            Reserved::Keyword => "it is a Rust keyword".into(),
            Reserved::Primitive => format!("it would shadow the primitive type `{name}`"),
            Reserved::BesideModules => {
                format!("it collides with the generated item `{name}` beside the robot modules")
            }
            Reserved::TypeName => {
                let ty = crate::type_name(name);
                format!("its type name `{ty}` collides with the generated item `{ty}`")
            }
        }
    }
}
