//! Where a model came from and how its description was reduced to the chain.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::DhConvention;

/// The files a model was read from and the steps that reduced them to the chain; `symdyn stats`
/// prints the steps, build scripts watch the inputs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Provenance {
    /// Every file the model was read from, the robot file first.
    pub inputs: Vec<InputFile>,
    /// How the description was reduced to the chain, in order.
    pub steps: Vec<Reduction>,
}

impl Provenance {
    /// The robot file, if the model was read from one.
    pub fn robot_file(&self) -> Option<&Path> {
        self.inputs
            .iter()
            .find(|i| i.kind == InputKind::RobotFile)
            .map(|i| i.path.as_path())
    }
}

/// A file a model was read from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputFile {
    /// The path, as given (relative paths are relative to the working directory).
    pub path: PathBuf,
    /// What the file is.
    pub kind: InputKind,
}

/// What an [`InputFile`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// A TOML robot file.
    RobotFile,
    /// A URDF a robot file points at.
    Urdf,
}

/// One step of reducing a description to the chain. `Display` gives the line `symdyn stats`
/// prints.
#[derive(Debug, Clone, PartialEq)]
pub enum Reduction {
    /// The chain is a DH table.
    DhTable {
        /// Its convention.
        convention: DhConvention,
        /// Its rows.
        links: usize,
    },
    /// The chain was taken from a URDF, from `base` to `tip`.
    UrdfChain {
        /// The URDF file.
        urdf: PathBuf,
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
    },
    /// A chain joint without `<limit>`: its limits are unbounded.
    Unbounded {
        /// The joint.
        joint: String,
    },
    /// Fixed joints between the base and the first moving joint were folded into its origin.
    FixedFolded {
        /// The base link.
        base: String,
        /// The first moving joint.
        joint: String,
        /// The fixed joints, base first.
        fixed: Vec<String>,
    },
    /// Fixed joints between the last moving joint and `tip_link` make up the tool frame
    /// ([`crate::Model::tool`]).
    ToolFrame {
        /// The tip link: the tool frame.
        tip: String,
        /// The last moving joint, whose body frame the tool frame is fixed in.
        joint: String,
        /// The fixed joints, in chain order.
        fixed: Vec<String>,
    },
    /// A chain joint follows another (`<mimic>`): it has no coordinate of its own.
    Mimic {
        /// The mimicking joint.
        joint: String,
        /// The independent chain joint it follows.
        mimicked: String,
        /// `q_joint = multiplier · q_mimicked + offset`.
        multiplier: f64,
        /// See `multiplier`.
        offset: f64,
    },
    /// A joint off the chain was locked and its child link lumped into a chain body.
    Locked {
        /// The locked joint.
        joint: String,
        /// Its URDF type (`revolute`, `floating`, ...).
        kind: &'static str,
        /// The position it is held at; `None` for joint types held at their origin.
        position: Option<f64>,
        /// The joint it mimics, if any (the mimic is ignored).
        mimic: Option<String>,
        /// Its child link.
        link: String,
        /// The chain joint whose body the link is lumped into.
        body: String,
    },
    /// A `locked` key whose joint does not move with the chain (its subtree is left out).
    LockedIgnored {
        /// The joint.
        joint: String,
    },
    /// The links whose inertials make up one chain body.
    Lumped {
        /// The chain joint that moves the body.
        body: String,
        /// The links, in URDF order.
        links: Vec<String>,
    },
    /// Links that are not part of any moving body.
    LeftOut {
        /// The base link.
        base: String,
        /// The links, in URDF order.
        links: Vec<String>,
    },
    /// Links without `<inertial>`, taken as massless.
    Massless {
        /// The links, in URDF order.
        links: Vec<String>,
    },
}

impl fmt::Display for Reduction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reduction::DhTable { convention, links } => {
                let kind = match convention {
                    DhConvention::Standard => "standard",
                    DhConvention::Modified => "modified",
                };
                write!(f, "{kind} DH table, {links} links")
            }
            Reduction::UrdfChain { urdf, base, tip } => {
                write!(f, "URDF {}: chain {base} -> {tip}", urdf.display())
            }
            Reduction::Unbounded { joint } => write!(
                f,
                "joint {joint} has no <limit>; its range, speed and effort are unbounded"
            ),
            Reduction::FixedFolded { base, joint, fixed } => write!(
                f,
                "fixed joints between {base} and the first moving joint folded into the origin \
                 of {joint}: {}",
                fixed.join(", ")
            ),
            Reduction::ToolFrame { tip, joint, fixed } => write!(
                f,
                "tool frame {tip}: fixed joints after {joint} make up the tool transform: {}",
                fixed.join(", ")
            ),
            Reduction::Locked {
                joint,
                kind,
                position,
                mimic,
                link,
                body,
            } => {
                write!(f, "joint {joint} ({kind}) locked at ")?;
                match position {
                    Some(q) => write!(f, "{q}")?,
                    None => write!(f, "its origin")?,
                }
                if let Some(t) = mimic {
                    write!(f, " (its mimic of {t} is ignored)")?;
                }
                write!(f, "; link {link} lumped into the body of {body}")
            }
            Reduction::Mimic {
                joint,
                mimicked,
                multiplier,
                offset,
            } => write!(
                f,
                "joint {joint} mimics {mimicked}: q = {multiplier} · q({mimicked}) + {offset} \
                 (no coordinate of its own)"
            ),
            Reduction::LockedIgnored { joint } => write!(
                f,
                "locked joint {joint} does not move with the chain (its subtree is left out); \
                 its position is ignored"
            ),
            Reduction::Lumped { body, links } => {
                write!(f, "body of {body} lumps links: {}", links.join(", "))
            }
            Reduction::LeftOut { base, links } => write!(
                f,
                "left out (fixed to the base, or not below {base}): {}",
                links.join(", ")
            ),
            Reduction::Massless { links } => write!(
                f,
                "links without <inertial> (massless, as the URDF spec says): {}",
                links.join(", ")
            ),
        }
    }
}
