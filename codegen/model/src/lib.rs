//! # symdyn-model
//!
//! The validated kinematic and inertial description of a serial arm, the readers that produce
//! it (DH robot files in either convention, URDF chains) and the numeric reference dynamics
//! ([`numeric`]: recursive Newton–Euler, CRBA, Cholesky) that the generated code is held to.
//!
//! This crate emits no code; `symdyn-codegen` builds on it at build time, and the controller,
//! the experiments and the command line use it at run time.
//!
//! Every robot description (a DH robot file in either convention, or a URDF chain) is reduced to
//! the same canonical form: a chain of joints, each with a constant `origin` from the parent
//! body's frame to the joint frame, a unit `axis` in the joint frame, and the inertial parameters
//! of the body the joint moves, expressed in that body's frame. Body `i`'s frame is the joint
//! frame displaced by the joint motion, so the pose of body `i` in the base is
//!
//! ```text
//! T_0i = T_0(i-1) · origin_i · motion(axis_i, q_i)
//! ```
//!
//! where `motion` is a rotation about `axis` (revolute) or a translation along it (prismatic).
//! A [`Model`] can only be obtained through validation ([`Model::new`] or the robot-file parsers),
//! so code generators and the numeric reference may rely on its invariants.

mod dh;
mod error;
mod files;
mod frame;
mod inertia;
mod names;
pub mod numeric;
mod provenance;
mod robot_file;
pub mod urdf;

pub use dh::dh_tool;
pub use dh::{DhConvention, DhLink};
pub use error::{Entries, InvalidReason, ModelError, Reserved, UrdfReason};
pub use files::{Disk, Embedded, Files, MAX_INPUT_BYTES};
pub use frame::Frame;
pub use inertia::Inertial;
pub use names::{BESIDE_MODULES, IN_MODULE, KEYWORDS, PRIMITIVES, type_name};
pub use provenance::{InputFile, InputKind, Provenance, Reduction};
pub use robot_file::{
    load_robot_file, load_robot_file_from, parse_robot_str, parse_robot_str_from,
};

use nalgebra::Vector3;

/// The largest number of joints symdyn generates code for.
///
/// Generation cost grows roughly with n³ (the Christoffel symbols); 16 joints still generate in
/// seconds, and longer chains are refused with [`ModelError::TooManyJoints`] rather than left to
/// run for minutes.
pub const MAX_DOF: usize = 16;

/// Whether a joint rotates about or translates along its axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis by `q` radians.
    Revolute,
    /// Translation along the axis by `q` metres.
    Prismatic,
}

impl JointKind {
    /// The lowercase name used in robot files.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// Joint limits: position range, velocity and effort bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lower position limit (rad or m).
    pub lower: f64,
    /// Upper position limit (rad or m).
    pub upper: f64,
    /// Largest joint speed (rad/s or m/s).
    pub velocity: f64,
    /// Largest joint torque or force (N·m or N).
    pub effort: f64,
}

impl Limits {
    /// Limits that bound nothing, for joints whose description gives none.
    pub const UNBOUNDED: Limits = Limits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: f64::INFINITY,
        effort: f64::INFINITY,
    };
}

/// One joint of the chain and the body it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name, unique in the model.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Constant transform from the parent body's frame to the joint frame at `q = 0`.
    pub origin: Frame,
    /// Unit axis of the joint, in the joint frame.
    pub axis: Vector3<f64>,
    /// Inertial parameters of the body this joint moves, in that body's frame.
    pub body: Inertial,
    /// Position, velocity and effort limits.
    pub limits: Limits,
}

/// A validated serial chain: joints from base to tip, gravity in the base frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    name: String,
    gravity: Vector3<f64>,
    joints: Vec<Joint>,
    provenance: Provenance,
    /// From the last body frame to the tool frame (identity unless set with `with_tool`).
    tool: Frame,
}

impl Model {
    /// Validates the parts of a model and assembles it.
    ///
    /// `context` names where the parts came from (usually the file) and is used in errors.
    pub fn new(
        context: &str,
        name: &str,
        gravity: Vector3<f64>,
        joints: Vec<Joint>,
        provenance: Provenance,
    ) -> Result<Model, ModelError> {
        names::validate_robot_name(context, "name", name)?;
        if joints.is_empty() {
            return Err(ModelError::NoJoints {
                file: context.to_string(),
            });
        }
        if joints.len() > MAX_DOF {
            return Err(ModelError::TooManyJoints {
                file: context.to_string(),
                count: joints.len(),
                max: MAX_DOF,
            });
        }
        if let Some(i) = (0..3).find(|&i| !gravity[i].is_finite()) {
            return Err(ModelError::invalid(
                context,
                "model",
                &format!("gravity[{i}]"),
                InvalidReason::NotFinite,
            ));
        }
        let mut seen = std::collections::HashSet::new();
        for (i, j) in joints.iter().enumerate() {
            let elem = format!("joint {} ({})", i + 1, j.name);
            if j.name.is_empty() {
                return Err(ModelError::invalid(
                    context,
                    &elem,
                    "joint",
                    InvalidReason::EmptyName,
                ));
            }
            if !seen.insert(j.name.clone()) {
                return Err(ModelError::invalid(
                    context,
                    &elem,
                    "joint",
                    InvalidReason::DuplicateJoint,
                ));
            }
            j.origin.validate(context, &elem)?;
            let n = j.axis.norm();
            if !n.is_finite() || (n - 1.0).abs() > 1e-9 {
                return Err(ModelError::invalid(
                    context,
                    &elem,
                    "axis",
                    InvalidReason::NotUnitAxis,
                ));
            }
            j.body.validate(context, &elem)?;
            let l = &j.limits;
            if l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper {
                return Err(ModelError::invalid(
                    context,
                    &elem,
                    "limits.position",
                    InvalidReason::LimitsReversed,
                ));
            }
            if l.velocity.is_nan() || l.velocity <= 0.0 {
                return Err(ModelError::invalid(
                    context,
                    &elem,
                    "limits.velocity",
                    InvalidReason::NotPositive,
                ));
            }
            if l.effort.is_nan() || l.effort <= 0.0 {
                return Err(ModelError::invalid(
                    context,
                    &elem,
                    "limits.effort",
                    InvalidReason::NotPositive,
                ));
            }
        }
        // A joint whose outboard bodies carry no mass or no inertia about its axis makes M singular;
        // that is a modelling error, not something to discover as NaN in generated code.
        for i in 0..joints.len() {
            if !moves_mass(&joints[i..]) {
                return Err(ModelError::SingularMassMatrix {
                    file: context.to_string(),
                    joint: joints[i].name.clone(),
                });
            }
        }
        Ok(Model {
            name: name.to_string(),
            gravity,
            joints,
            provenance,
            tool: Frame::identity(),
        })
    }

    /// The robot's name (a Rust identifier; generated modules and types are named after it).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Gravity acceleration in the base frame (m/s²).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }
    /// The joints from base to tip.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// Number of degrees of freedom.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
    /// Where the model came from and how it was reduced.
    pub fn provenance(&self) -> &Provenance {
        &self.provenance
    }

    /// A copy with every mass, first moment and inertia scaled by `factor` (for model-mismatch
    /// studies). M, C and G are linear in these parameters, so they scale by the same factor.
    pub fn scaled_inertia(&self, factor: f64) -> Model {
        let mut m = self.clone();
        for j in &mut m.joints {
            j.body.mass *= factor;
            j.body.inertia *= factor;
        }
        m
    }

    /// The constant transform from the last body frame (body n) to the tool frame: identity for
    /// DH files (the tool is DH frame n); for URDF chains, the fixed joints between the last
    /// moving joint's child link and `tip_link`.
    pub fn tool(&self) -> &Frame {
        &self.tool
    }

    /// The same model with the tool frame at `tool` (from the last body frame).
    ///
    /// Validated like a joint origin: every entry finite and the rotation orthonormal with
    /// determinant +1; `context` names the source in the error.
    pub fn with_tool(mut self, context: &str, tool: Frame) -> Result<Model, ModelError> {
        let finite = tool
            .rotation
            .iter()
            .chain(tool.translation.iter())
            .all(|v| v.is_finite());
        if !finite {
            return Err(ModelError::invalid(
                context,
                "tool",
                "tool",
                InvalidReason::NotFinite,
            ));
        }
        let err = (tool.rotation.transpose() * tool.rotation - nalgebra::Matrix3::identity())
            .abs()
            .max();
        if err > 1e-9 || tool.rotation.determinant() < 0.0 {
            return Err(ModelError::invalid(
                context,
                "tool",
                "tool",
                InvalidReason::NotOrthonormal,
            ));
        }
        self.tool = tool;
        Ok(self)
    }

    /// A copy with a different gravity vector.
    pub fn with_gravity(&self, gravity: Vector3<f64>) -> Model {
        let mut m = self.clone();
        m.gravity = gravity;
        m
    }
}

/// Whether the bodies `chain[0..]` give joint `chain[0]` something to move: mass for a prismatic
/// joint, and for a revolute joint mass off its axis or rotational inertia about it, checked at
/// the zero configuration and a generic one.
fn moves_mass(chain: &[Joint]) -> bool {
    let total: f64 = chain.iter().map(|j| j.body.mass).sum();
    match chain[0].kind {
        JointKind::Prismatic => total > 0.0,
        JointKind::Revolute => {
            // Inertia about the joint axis of all outboard bodies, at two configurations.
            [0.0, 0.7].iter().any(|&q| {
                let mut rot = nalgebra::Matrix3::identity();
                let mut pos = Vector3::zeros();
                let mut about_axis = 0.0;
                let axis = chain[0].axis;
                for (k, j) in chain.iter().enumerate() {
                    let (r, p) = if k == 0 {
                        (nalgebra::Matrix3::identity(), Vector3::zeros())
                    } else {
                        (j.origin.rotation, j.origin.translation)
                    };
                    pos += rot * p;
                    rot *= r;
                    let qk = q * (k as f64 + 1.0);
                    match j.kind {
                        JointKind::Revolute => {
                            rot *= nalgebra::Rotation3::from_axis_angle(
                                &nalgebra::Unit::new_unchecked(j.axis),
                                qk,
                            )
                            .into_inner()
                        }
                        JointKind::Prismatic => pos += rot * j.axis * qk,
                    }
                    let c = pos + rot * j.body.com;
                    let off = c - axis * axis.dot(&c);
                    let ia = axis.dot(&(rot * j.body.inertia * rot.transpose() * axis));
                    about_axis += j.body.mass * off.norm_squared() + ia;
                }
                about_axis > 1e-12
            })
        }
    }
}
