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

pub mod bounds;
mod coupling;
mod dh;
mod drive;
mod error;
mod files;
mod frame;
mod inertia;
pub mod interned;
mod names;
pub mod numeric;
pub mod parameters;
mod provenance;
mod robot_file;
mod singular;
pub mod urdf;
mod validate;
mod warning;

pub use coupling::{Coordinate, Coupling, Mimic};
pub use dh::dh_tool;
pub use dh::{DhConvention, DhLink};
pub use drive::Drive;
pub use error::{Entries, InvalidReason, ModelError, Reserved, UrdfReason};
pub use files::{Disk, Embedded, Files, MAX_INPUT_BYTES};
pub use frame::Frame;
pub use inertia::Inertial;
pub use names::{BESIDE_MODULES, IN_MODULE, KEYWORDS, PRIMITIVES, type_name};
pub use provenance::{InputFile, InputKind, Provenance, Reduction};
pub use robot_file::{
    load_robot_file, load_robot_file_from, parse_robot_str, parse_robot_str_from,
};
pub use singular::Singularity;
pub use warning::{
    ACKNOWLEDGE_KEY, DegenerateLimit, Warning, WarningCode, WarningCodes, WarningKind,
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
///
/// Every limit is optional in a robot file; a missing one is stored as an infinity
/// (`lower = −∞`, `upper = velocity = effort = +∞`), which bounds nothing. Code that needs a
/// limit tests it with `is_finite()`.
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
    /// Armature and friction of the joint's drive ([`Drive::NONE`] if the description has none).
    pub drive: Drive,
}

/// How [`Model::new_with`] treats what it finds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelOptions {
    /// Turn every [`Warning`] into [`ModelError::Strict`] (robot-file key `strict = true`).
    pub strict: bool,
    /// ε of the smooth Coulomb friction `coulomb ⊙ tanh(q̇/ε)` (rad/s or m/s; robot-file key
    /// `friction_smoothing`).
    pub friction_smoothing: f64,
    /// Warning kinds that are known and documented for this model (robot-file key
    /// `acknowledge_warnings`): their warnings go to [`Model::acknowledged_warnings`], not
    /// [`Model::warnings`], and `strict` does not refuse them.
    pub acknowledge: WarningCodes,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            strict: false,
            friction_smoothing: DEFAULT_FRICTION_SMOOTHING,
            acknowledge: WarningCodes::NONE,
        }
    }
}

/// Default ε of the smooth Coulomb friction (rad/s or m/s): friction reaches 76 % of its
/// Coulomb value at 0.01 rad/s and 99.9 % at 0.04 rad/s.
pub const DEFAULT_FRICTION_SMOOTHING: f64 = 0.01;

/// The parts of a [`Model`] before validation (for [`Model::assemble`]).
pub(crate) struct Parts<'a> {
    /// The robot's name.
    pub name: &'a str,
    /// Gravity in the base frame.
    pub gravity: Vector3<f64>,
    /// The joints from base to tip.
    pub joints: Vec<Joint>,
    /// Where the model came from.
    pub provenance: Provenance,
}

/// A validated serial chain: joints from base to tip, gravity in the base frame.
///
/// A chain with mimic joints ([`Model::coupling`]) has the independent joints as its
/// coordinates: [`Model::joints`] and [`Model::dof`] are theirs, and [`Model::chain`] is the
/// chain with every moving joint, which the dynamics is computed on and reduced from.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    name: String,
    gravity: Vector3<f64>,
    /// The joints of the robot's coordinates (the independent ones of a coupled chain).
    joints: Vec<Joint>,
    /// Of a chain with mimic joints: the whole chain (uncoupled), the map from the coordinates
    /// to its joints and the couplings as written.
    coupled: Option<Box<Coupled>>,
    provenance: Provenance,
    /// From the last body frame to the tool frame (identity unless set with `with_tool`).
    tool: Frame,
    warnings: Vec<Warning>,
    acknowledged: Vec<Warning>,
    singular: Option<Singularity>,
    friction_smoothing: f64,
}

/// What a [`Model`] with mimic joints holds beyond its independent joints.
#[derive(Debug, Clone, PartialEq)]
struct Coupled {
    /// Every moving joint of the chain, each a coordinate of its own.
    chain: Model,
    coupling: Coupling,
    mimics: Vec<Mimic>,
}

impl Model {
    /// Validates the parts of a model and assembles it, with default [`ModelOptions`].
    ///
    /// `context` names where the parts came from (usually the file) and is used in errors.
    pub fn new(
        context: &str,
        name: &str,
        gravity: Vector3<f64>,
        joints: Vec<Joint>,
        provenance: Provenance,
    ) -> Result<Model, ModelError> {
        Model::new_with(
            context,
            name,
            gravity,
            joints,
            provenance,
            &ModelOptions::default(),
        )
    }

    /// Validates the parts of a model and assembles it: impossible figures are errors, unusual
    /// ones [`warnings`](Self::warnings) (errors with `options.strict`), and a structurally
    /// singular mass matrix is detected ([`singularity`](Self::singularity)).
    pub fn new_with(
        context: &str,
        name: &str,
        gravity: Vector3<f64>,
        joints: Vec<Joint>,
        provenance: Provenance,
        options: &ModelOptions,
    ) -> Result<Model, ModelError> {
        let parts = Parts {
            name,
            gravity,
            joints,
            provenance,
        };
        Model::assemble(context, parts, options, Vec::new())
    }

    /// [`Model::new_with`] with the warnings a reader found in figures the model no longer
    /// holds as written (an inertia entry read as 0, a limit read as none): reported,
    /// acknowledged and refused by `strict` like the model's own.
    pub(crate) fn assemble(
        context: &str,
        parts: Parts<'_>,
        options: &ModelOptions,
        prior: Vec<Warning>,
    ) -> Result<Model, ModelError> {
        let Parts {
            name,
            gravity,
            joints,
            provenance,
        } = parts;
        let (acknowledged, warnings) =
            validate::validate(context, name, &gravity, &joints, options, prior)?
                .into_iter()
                .partition(|w| options.acknowledge.contains(w.code()));
        let mut model = Model {
            name: name.to_string(),
            gravity,
            joints,
            coupled: None,
            provenance,
            tool: Frame::identity(),
            warnings,
            acknowledged,
            singular: None,
            friction_smoothing: options.friction_smoothing,
        };
        model.singular = singular::detect(&model);
        Ok(model)
    }

    /// The robot's name (a Rust identifier; generated modules and types are named after it).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Gravity acceleration in the base frame (m/s²).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }
    /// The joints of the robot's coordinates, from base to tip: every moving joint of the chain,
    /// or of a chain with mimic joints the independent ones (see [`Model::chain`]).
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// Number of degrees of freedom (the independent joints).
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
    /// The chain with every moving joint a coordinate of its own, uncoupled: this model itself
    /// unless it has mimic joints. Its dynamics reduced by [`Model::coupling`] is this model's.
    pub fn chain(&self) -> &Model {
        self.coupled.as_ref().map_or(self, |c| &c.chain)
    }
    /// The map from this model's coordinates to the joints of [`Model::chain`], if the chain
    /// has mimic joints.
    pub fn coupling(&self) -> Option<&Coupling> {
        self.coupled.as_ref().map(|c| &c.coupling)
    }
    /// The mimic couplings as the robot description states them (empty without mimic joints).
    pub fn mimics(&self) -> &[Mimic] {
        self.coupled.as_ref().map_or(&[], |c| &c.mimics)
    }

    /// The model in the coordinates of `coupling` of the uncoupled chain `chain`: its joints
    /// are the independent ones, everything else the chain's; the singularity is detected in
    /// the reduced coordinates.
    pub(crate) fn coupled(chain: Model, coupling: Coupling, mimics: Vec<Mimic>) -> Model {
        let mut m = chain.clone();
        m.joints = coupling
            .independent()
            .iter()
            .map(|&k| chain.joints[k].clone())
            .collect();
        m.coupled = Some(Box::new(Coupled {
            chain,
            coupling,
            mimics,
        }));
        m.singular = singular::detect(&m);
        m
    }

    /// Applies `edit` to every joint of the model and, for a coupled chain, of the chain.
    fn edit_all_joints(&mut self, edit: impl Fn(&mut Joint)) {
        self.joints.iter_mut().for_each(&edit);
        if let Some(c) = &mut self.coupled {
            c.chain.joints.iter_mut().for_each(&edit);
        }
    }
    /// Where the model came from and how it was reduced.
    pub fn provenance(&self) -> &Provenance {
        &self.provenance
    }
    /// Unusual figures that were accepted (empty with `strict = true`, which refuses them),
    /// but not those of a kind the robot file acknowledges (`acknowledge_warnings`).
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }
    /// Unusual figures of the kinds the robot file acknowledges (`acknowledge_warnings`): known
    /// and documented, so not reported.
    pub fn acknowledged_warnings(&self) -> &[Warning] {
        &self.acknowledged
    }
    /// Why M(q) is singular at every configuration, or `None` if it is regular. A singular
    /// model gets M, C, G, bias and inverse dynamics, but no M⁻¹ or forward dynamics.
    pub fn singularity(&self) -> Option<&Singularity> {
        self.singular.as_ref()
    }
    /// Whether M(q) is regular, so that M⁻¹ and forward dynamics exist.
    pub fn has_forward_dynamics(&self) -> bool {
        self.singular.is_none()
    }
    /// ε of the smooth Coulomb friction `coulomb ⊙ tanh(q̇/ε)` (rad/s or m/s).
    pub fn friction_smoothing(&self) -> f64 {
        self.friction_smoothing
    }
    /// Whether any joint has armature or friction.
    pub fn has_drive_terms(&self) -> bool {
        // A mimic joint's own drive counts: it acts on the coordinate it follows.
        self.chain().joints.iter().any(|j| !j.drive.is_none())
    }

    /// A copy without armature and friction (for comparisons with rigid-body references).
    pub fn without_drives(&self) -> Model {
        let mut m = self.clone();
        m.edit_all_joints(|j| j.drive = Drive::NONE);
        m.singular = singular::detect(&m);
        m
    }

    /// A copy with `drive` on joint `index` (for tests and studies); the singularity is
    /// re-detected. Panics if `index` is out of range or `drive` has a negative term.
    pub fn with_drive(&self, index: usize, drive: Drive) -> Model {
        assert!(
            drive.armature >= 0.0 && drive.viscous >= 0.0 && drive.coulomb >= 0.0,
            "drive terms must not be negative"
        );
        assert!(index < self.dof(), "joint index out of range");
        let mut m = self.clone();
        m.joints[index].drive = drive;
        if let Some(c) = &mut m.coupled {
            c.chain.joints[c.coupling.independent()[index]].drive = drive;
        }
        m.singular = singular::detect(&m);
        m
    }

    /// A copy with every mass, first moment and inertia scaled by `factor` (for model-mismatch
    /// studies), and the armature with them. M, C and G are linear in these parameters, so they
    /// scale by the same factor.
    pub fn scaled_inertia(&self, factor: f64) -> Model {
        let mut m = self.clone();
        m.edit_all_joints(|j| {
            j.body.mass *= factor;
            j.body.inertia *= factor;
            j.drive.armature *= factor;
        });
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
        if let Some(c) = &mut self.coupled {
            c.chain.tool = tool;
        }
        Ok(self)
    }

    /// A copy with a different gravity vector.
    pub fn with_gravity(&self, gravity: Vector3<f64>) -> Model {
        let mut m = self.clone();
        m.gravity = gravity;
        if let Some(c) = &mut m.coupled {
            c.chain.gravity = gravity;
        }
        m
    }
}
