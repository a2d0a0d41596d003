//! The functions a `Robot` offers from Python: their arguments and the shape of each result
//! per state.

/// One function of the robot (a Python method).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// M(q).
    MassMatrix,
    /// C(q, q̇).
    CoriolisMatrix,
    /// G(q).
    Gravity,
    /// M⁻¹(q).
    MassMatrixInverse,
    /// C(q, q̇) q̇ + G(q).
    Bias,
    /// F(q̇).
    Friction,
    /// τ(q, q̇, q̈).
    InverseDynamics,
    /// q̈(q, q̇, τ).
    ForwardDynamics,
    /// M, C, G, M⁻¹ together.
    Dynamics,
    /// The tool pose, 4 × 4.
    ToolPose,
    /// The tool Jacobian, 6 × n.
    ToolJacobian,
    /// J̇ q̇, 6.
    ToolJacobianDotQd,
    /// ∂τ/∂q, ∂τ/∂q̇.
    InverseDynamicsDerivatives,
    /// ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ.
    ForwardDynamicsDerivatives,
    /// Y(q, q̇, q̈), n × 10n.
    Regressor,
    /// Y_b(q, q̇, q̈), n × b.
    BaseRegressor,
}

impl Quantity {
    /// The Python method's name.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::MassMatrix => "mass_matrix",
            Quantity::CoriolisMatrix => "coriolis_matrix",
            Quantity::Gravity => "gravity",
            Quantity::MassMatrixInverse => "mass_matrix_inverse",
            Quantity::Bias => "bias",
            Quantity::Friction => "friction",
            Quantity::InverseDynamics => "inverse_dynamics",
            Quantity::ForwardDynamics => "forward_dynamics",
            Quantity::Dynamics => "dynamics",
            Quantity::ToolPose => "tool_pose",
            Quantity::ToolJacobian => "tool_jacobian",
            Quantity::ToolJacobianDotQd => "tool_jacobian_dot_qd",
            Quantity::InverseDynamicsDerivatives => "inverse_dynamics_derivatives",
            Quantity::ForwardDynamicsDerivatives => "forward_dynamics_derivatives",
            Quantity::Regressor => "regressor",
            Quantity::BaseRegressor => "base_regressor",
        }
    }

    /// Every quantity, for lookups by name.
    pub const ALL: [Quantity; 16] = [
        Quantity::MassMatrix,
        Quantity::CoriolisMatrix,
        Quantity::Gravity,
        Quantity::MassMatrixInverse,
        Quantity::Bias,
        Quantity::Friction,
        Quantity::InverseDynamics,
        Quantity::ForwardDynamics,
        Quantity::Dynamics,
        Quantity::ToolPose,
        Quantity::ToolJacobian,
        Quantity::ToolJacobianDotQd,
        Quantity::InverseDynamicsDerivatives,
        Quantity::ForwardDynamicsDerivatives,
        Quantity::Regressor,
        Quantity::BaseRegressor,
    ];

    /// The quantity of a method name.
    pub fn from_name(name: &str) -> Option<Quantity> {
        Quantity::ALL.into_iter().find(|q| q.name() == name)
    }

    /// The arguments, each one joint vector per state.
    pub fn arguments(self) -> &'static [&'static str] {
        match self {
            Quantity::MassMatrix
            | Quantity::Gravity
            | Quantity::MassMatrixInverse
            | Quantity::ToolPose
            | Quantity::ToolJacobian => &["q"],
            Quantity::Friction => &["qd"],
            Quantity::CoriolisMatrix
            | Quantity::Bias
            | Quantity::Dynamics
            | Quantity::ToolJacobianDotQd => &["q", "qd"],
            Quantity::InverseDynamics
            | Quantity::InverseDynamicsDerivatives
            | Quantity::Regressor
            | Quantity::BaseRegressor => &["q", "qd", "qdd"],
            Quantity::ForwardDynamics | Quantity::ForwardDynamicsDerivatives => &["q", "qd", "tau"],
        }
    }

    /// The results per state: `(name, shape)` for an `n`-joint robot with `b` base parameters
    /// (the names are those of `symdyn eval`'s fields).
    pub fn results(self, n: usize, b: usize) -> Vec<(&'static str, Vec<usize>)> {
        let sq = || vec![n, n];
        match self {
            Quantity::MassMatrix => vec![("M", sq())],
            Quantity::CoriolisMatrix => vec![("C", sq())],
            Quantity::Gravity => vec![("G", vec![n])],
            Quantity::MassMatrixInverse => vec![("Minv", sq())],
            Quantity::Bias => vec![("bias", vec![n])],
            Quantity::Friction => vec![("F", vec![n])],
            Quantity::InverseDynamics => vec![("tau", vec![n])],
            Quantity::ForwardDynamics => vec![("qdd", vec![n])],
            Quantity::Dynamics => vec![("M", sq()), ("C", sq()), ("G", vec![n]), ("Minv", sq())],
            Quantity::ToolPose => vec![("T_tip", vec![4, 4])],
            Quantity::ToolJacobian => vec![("J_tip", vec![6, n])],
            Quantity::ToolJacobianDotQd => vec![("Jdot_qd", vec![6])],
            Quantity::InverseDynamicsDerivatives => vec![("dtau_dq", sq()), ("dtau_dqd", sq())],
            Quantity::ForwardDynamicsDerivatives => {
                vec![("dqdd_dq", sq()), ("dqdd_dqd", sq()), ("dqdd_dtau", sq())]
            }
            Quantity::Regressor => vec![("Y", vec![n, 10 * n])],
            Quantity::BaseRegressor => vec![("Yb", vec![n, b])],
        }
    }

    /// Whether it needs a regular mass matrix (M⁻¹, forward dynamics, and the kinematics and
    /// derivatives, which are generated only for such robots).
    pub fn needs_forward_dynamics(self) -> bool {
        matches!(
            self,
            Quantity::MassMatrixInverse
                | Quantity::ForwardDynamics
                | Quantity::Dynamics
                | Quantity::ToolPose
                | Quantity::ToolJacobian
                | Quantity::ToolJacobianDotQd
                | Quantity::InverseDynamicsDerivatives
                | Quantity::ForwardDynamicsDerivatives
        )
    }
}
