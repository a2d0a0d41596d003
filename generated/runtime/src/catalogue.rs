//! The catalogue of generated functions: the one list of what a symdyn robot computes, with each
//! function's name, arguments, results and availability.
//!
//! Everything that offers the functions by name is derived from this list: the generator's
//! function specifications (`symdyn-codegen` names each emitted function after its entry
//! here), the evaluator of the session library (compiled, interpreted and numeric robots), the
//! fields of `symdyn eval`, and the methods of the Python package. A test of `symdyn-tests`
//! (`catalogue`) fails when a function is added to one of them and not to this list.

/// One argument of a generated function: a joint vector per state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Argument {
    /// Joint positions q.
    Q,
    /// Joint velocities q̇.
    Qd,
    /// Joint accelerations q̈.
    Qdd,
    /// Joint torques τ.
    Tau,
}

impl Argument {
    /// The argument's name, as the generated functions and the Python methods spell it.
    pub const fn name(self) -> &'static str {
        match self {
            Argument::Q => "q",
            Argument::Qd => "qd",
            Argument::Qdd => "qdd",
            Argument::Tau => "tau",
        }
    }
}

/// What the shapes of a robot's results depend on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Counts {
    /// Degrees of freedom n (the independent coordinates).
    pub joints: usize,
    /// Moving bodies of the chain: n, or more when mimic joints follow others (the regressor has
    /// ten columns per body, so it is not square in n).
    pub bodies: usize,
    /// Base parameters b.
    pub base_parameters: usize,
}

/// The shape of one result per state, for a robot of [`Counts`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Shape {
    /// A joint vector, `n`.
    Joints,
    /// A joint-space matrix, `n × n`.
    JointMatrix,
    /// A homogeneous transform, `4 × 4`.
    Pose,
    /// A spatial vector (linear then angular), `6`.
    Spatial,
    /// A geometric Jacobian, `6 × n`.
    Jacobian,
    /// One pose per link, `n × 4 × 4`.
    LinkPoses,
    /// The regressor, `n × 10·bodies` (`n × 10n` without mimic joints).
    Regressor,
    /// The base regressor, `n × b`.
    BaseRegressor,
}

impl Shape {
    /// The dimensions, outermost first; the result is their product of values, row-major.
    pub fn dims(self, c: Counts) -> Dims {
        let (n, b) = (c.joints, c.base_parameters);
        match self {
            Shape::Joints => Dims::new(&[n]),
            Shape::JointMatrix => Dims::new(&[n, n]),
            Shape::Pose => Dims::new(&[4, 4]),
            Shape::Spatial => Dims::new(&[6]),
            Shape::Jacobian => Dims::new(&[6, n]),
            Shape::LinkPoses => Dims::new(&[n, 4, 4]),
            Shape::Regressor => Dims::new(&[n, 10 * c.bodies]),
            Shape::BaseRegressor => Dims::new(&[n, b]),
        }
    }
}

/// Up to three dimensions, without allocating.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Dims {
    dims: [usize; 3],
    rank: usize,
}

impl Dims {
    fn new(d: &[usize]) -> Dims {
        let mut dims = [0; 3];
        dims[..d.len()].copy_from_slice(d);
        Dims {
            dims,
            rank: d.len(),
        }
    }

    /// The dimensions, outermost first.
    pub fn as_slice(&self) -> &[usize] {
        &self.dims[..self.rank]
    }

    /// The number of values.
    pub fn len(&self) -> usize {
        self.as_slice().iter().product()
    }

    /// Whether there are no values (a robot without base parameters has an empty `Y_b`).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One result of a generated function: its name (the field name of `symdyn eval` and the key of
/// the Python package's dicts) and shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Output {
    /// The result's name: `M`, `C`, `G`, `Minv`, `tau`, `T_tip`, …
    pub name: &'static str,
    /// Its shape per state.
    pub shape: Shape,
}

/// An [`Output`] as a literal, so that the lists below are promoted to statics.
macro_rules! out {
    ($name:literal, $shape:ident) => {
        Output {
            name: $name,
            shape: Shape::$shape,
        }
    };
}

/// Which robots have a function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Availability {
    /// Every robot.
    Every,
    /// Robots whose mass matrix is regular (M⁻¹, forward dynamics, and the kinematics and
    /// derivatives, which the generator emits only for those: the forward-dynamics derivatives
    /// need the LDLᵀ factors of a regular M).
    RegularMass,
}

/// A generated function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Function {
    /// [`InverseDynamics::mass_matrix`](crate::InverseDynamics::mass_matrix).
    MassMatrix,
    /// [`InverseDynamics::coriolis_matrix`](crate::InverseDynamics::coriolis_matrix).
    CoriolisMatrix,
    /// [`InverseDynamics::gravity`](crate::InverseDynamics::gravity).
    Gravity,
    /// [`Robot::mass_matrix_inverse`](crate::Robot::mass_matrix_inverse).
    MassMatrixInverse,
    /// [`InverseDynamics::bias`](crate::InverseDynamics::bias).
    Bias,
    /// [`Robot::forward_dynamics`](crate::Robot::forward_dynamics).
    ForwardDynamics,
    /// [`Robot::dynamics`](crate::Robot::dynamics): M, C, G and M⁻¹ together.
    Dynamics,
    /// [`crate::Kinematics::tool_pose`].
    ToolPose,
    /// [`crate::Kinematics::tool_jacobian`].
    ToolJacobian,
    /// [`crate::Kinematics::tool_pose_jacobian`] (pose and Jacobian in one pass).
    ToolPoseJacobian,
    /// [`crate::Kinematics::link_poses`].
    LinkPoses,
    /// [`crate::Kinematics::tool_jacobian_dot_qd`].
    ToolJacobianDotQd,
    /// [`InverseDynamics::inverse_dynamics`](crate::InverseDynamics::inverse_dynamics).
    InverseDynamics,
    /// [`crate::Derivatives::inverse_dynamics_derivatives`].
    InverseDynamicsDerivatives,
    /// [`crate::Derivatives::forward_dynamics_derivatives`].
    ForwardDynamicsDerivatives,
    /// [`InverseDynamics::friction`](crate::InverseDynamics::friction).
    Friction,
    /// The regressor Y(q, q̇, q̈) of τ = Y π ([`crate::AnyRobot::regressor_into`]).
    Regressor,
    /// The base regressor Y_b(q, q̇, q̈) of τ = Y_b π_b
    /// ([`crate::AnyRobot::base_regressor_into`]).
    BaseRegressor,
}

#[allow(non_upper_case_globals)]
impl Function {
    /// The name this entry had before the catalogue: [`Function::Dynamics`].
    #[deprecated(note = "use Function::Dynamics")]
    pub const All: Function = Function::Dynamics;

    /// Every function, in report order.
    pub const ALL: [Function; 18] = [
        Function::MassMatrix,
        Function::CoriolisMatrix,
        Function::Gravity,
        Function::MassMatrixInverse,
        Function::Bias,
        Function::ForwardDynamics,
        Function::Dynamics,
        Function::ToolPose,
        Function::ToolJacobian,
        Function::ToolPoseJacobian,
        Function::LinkPoses,
        Function::ToolJacobianDotQd,
        Function::InverseDynamics,
        Function::InverseDynamicsDerivatives,
        Function::ForwardDynamicsDerivatives,
        Function::Friction,
        Function::Regressor,
        Function::BaseRegressor,
    ];

    /// The function's name: the generated function, the [`crate::AnyRobot`] method (less
    /// `_into`) and the Python method.
    pub const fn name(self) -> &'static str {
        match self {
            Function::MassMatrix => "mass_matrix",
            Function::CoriolisMatrix => "coriolis_matrix",
            Function::Gravity => "gravity",
            Function::MassMatrixInverse => "mass_matrix_inverse",
            Function::Bias => "bias",
            Function::ForwardDynamics => "forward_dynamics",
            Function::Dynamics => "dynamics",
            Function::ToolPose => "tool_pose",
            Function::ToolJacobian => "tool_jacobian",
            Function::ToolPoseJacobian => "tool_pose_jacobian",
            Function::LinkPoses => "link_poses",
            Function::ToolJacobianDotQd => "tool_jacobian_dot_qd",
            Function::InverseDynamics => "inverse_dynamics",
            Function::InverseDynamicsDerivatives => "inverse_dynamics_derivatives",
            Function::ForwardDynamicsDerivatives => "forward_dynamics_derivatives",
            Function::Friction => "friction",
            Function::Regressor => "regressor",
            Function::BaseRegressor => "base_regressor",
        }
    }

    /// The function of a name ([`Function::name`]).
    pub fn from_name(name: &str) -> Option<Function> {
        Function::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The row name of `symdyn bench`, kept from before the catalogue so that published tables
    /// stay comparable: `all` for [`Function::Dynamics`], `tool_pose+tool_jacobian` for
    /// [`Function::ToolPoseJacobian`], else [`Function::name`].
    pub const fn bench_row(self) -> &'static str {
        match self {
            Function::Dynamics => "all",
            Function::ToolPoseJacobian => "tool_pose+tool_jacobian",
            f => f.name(),
        }
    }

    /// The arguments, in call order.
    pub const fn arguments(self) -> &'static [Argument] {
        use Argument::*;
        match self {
            Function::MassMatrix
            | Function::Gravity
            | Function::MassMatrixInverse
            | Function::ToolPose
            | Function::ToolJacobian
            | Function::ToolPoseJacobian
            | Function::LinkPoses => &[Q],
            Function::Friction => &[Qd],
            Function::CoriolisMatrix
            | Function::Bias
            | Function::Dynamics
            | Function::ToolJacobianDotQd => &[Q, Qd],
            Function::InverseDynamics
            | Function::InverseDynamicsDerivatives
            | Function::Regressor
            | Function::BaseRegressor => &[Q, Qd, Qdd],
            Function::ForwardDynamics | Function::ForwardDynamicsDerivatives => &[Q, Qd, Tau],
        }
    }

    /// The results, in output order.
    pub const fn outputs(self) -> &'static [Output] {
        match self {
            Function::MassMatrix => &[out!("M", JointMatrix)],
            Function::CoriolisMatrix => &[out!("C", JointMatrix)],
            Function::Gravity => &[out!("G", Joints)],
            Function::MassMatrixInverse => &[out!("Minv", JointMatrix)],
            Function::Bias => &[out!("bias", Joints)],
            Function::ForwardDynamics => &[out!("qdd", Joints)],
            Function::Dynamics => &[
                out!("M", JointMatrix),
                out!("C", JointMatrix),
                out!("G", Joints),
                out!("Minv", JointMatrix),
            ],
            Function::ToolPose => &[out!("T_tip", Pose)],
            Function::ToolJacobian => &[out!("J_tip", Jacobian)],
            Function::ToolPoseJacobian => &[out!("T_tip", Pose), out!("J_tip", Jacobian)],
            Function::LinkPoses => &[out!("T_links", LinkPoses)],
            Function::ToolJacobianDotQd => &[out!("Jdot_qd", Spatial)],
            Function::InverseDynamics => &[out!("tau", Joints)],
            Function::InverseDynamicsDerivatives => {
                &[out!("dtau_dq", JointMatrix), out!("dtau_dqd", JointMatrix)]
            }
            Function::ForwardDynamicsDerivatives => &[
                out!("dqdd_dq", JointMatrix),
                out!("dqdd_dqd", JointMatrix),
                out!("dqdd_dtau", JointMatrix),
            ],
            Function::Friction => &[out!("F", Joints)],
            Function::Regressor => &[out!("Y", Regressor)],
            Function::BaseRegressor => &[out!("Yb", BaseRegressor)],
        }
    }

    /// Which robots have it.
    pub const fn availability(self) -> Availability {
        match self {
            Function::MassMatrix
            | Function::CoriolisMatrix
            | Function::Gravity
            | Function::Bias
            | Function::InverseDynamics
            | Function::Friction
            | Function::Regressor
            | Function::BaseRegressor => Availability::Every,
            _ => Availability::RegularMass,
        }
    }

    /// Whether the function needs a regular mass matrix ([`Availability::RegularMass`]).
    pub const fn needs_forward_dynamics(self) -> bool {
        matches!(self.availability(), Availability::RegularMass)
    }

    /// Whether `symdyn bench` and [`crate::AnyRobot::run_states`] time it (the regressors are
    /// identification's, timed by their batched rows).
    pub const fn is_timed(self) -> bool {
        !matches!(self, Function::Regressor | Function::BaseRegressor)
    }
}
