//! The compiled-in generated code, through the object-safe [`AnyRobot`].

use symdyn_generated::{AnyRobot, CallError, DimensionError, Function};

use super::Args;

/// Evaluates `f` of `r` at one state.
pub(super) fn eval(
    r: &dyn AnyRobot,
    f: Function,
    a: &Args,
    out: &mut [&mut [f64]],
) -> Result<(), CallError> {
    match (f, out) {
        (Function::MassMatrix, [m]) => r.mass_matrix_into(a[0], m),
        (Function::CoriolisMatrix, [c]) => r.coriolis_matrix_into(a[0], a[1], c),
        (Function::Gravity, [g]) => r.gravity_into(a[0], g),
        (Function::MassMatrixInverse, [m]) => r.mass_matrix_inverse_into(a[0], m),
        (Function::Bias, [b]) => r.bias_into(a[0], a[1], b),
        (Function::Friction, [f]) => r.friction_into(a[0], f),
        (Function::InverseDynamics, [t]) => r.inverse_dynamics_into(a[0], a[1], a[2], t),
        (Function::ForwardDynamics, [x]) => r.forward_dynamics_into(a[0], a[1], a[2], x),
        (Function::Dynamics, [m, c, g, mi]) => r.dynamics_into(a[0], a[1], m, c, g, mi),
        (Function::ToolPose, [p]) => r.tool_pose_into(a[0], p),
        (Function::ToolJacobian, [j]) => r.tool_jacobian_into(a[0], j),
        (Function::ToolPoseJacobian, [p, j]) => {
            r.tool_pose_into(a[0], p)?;
            r.tool_jacobian_into(a[0], j)
        }
        (Function::LinkPoses, [p]) => r.link_poses_into(a[0], p),
        (Function::ToolJacobianDotQd, [o]) => r.tool_jacobian_dot_qd_into(a[0], a[1], o),
        (Function::InverseDynamicsDerivatives, [x, y]) => {
            r.inverse_dynamics_derivatives_into(a[0], a[1], a[2], x, y)
        }
        (Function::ForwardDynamicsDerivatives, [x, y, z]) => {
            r.forward_dynamics_derivatives_into(a[0], a[1], a[2], x, y, z)
        }
        (Function::Regressor, [y]) => r.regressor_into(a[0], a[1], a[2], y),
        (Function::BaseRegressor, [y]) => r.base_regressor_into(a[0], a[1], a[2], y),
        // The caller passes exactly `Function::outputs`; anything else is a length error.
        (_, out) => Err(CallError::Dimension(DimensionError {
            argument: "out",
            expected: f.outputs().len(),
            found: out.len(),
        })),
    }
}
