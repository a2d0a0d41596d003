//! The numeric reference (`symdyn_model::numeric`): RNEA, CRBA and friends on the model,
//! independent of the symbolic expansion.

use symdyn_generated::Function;
use symdyn_model::Model;
use symdyn_model::numeric::{self, Workspace};

use super::{Args, Failure, wrong_outputs};

/// Writes `frame` as a row-major homogeneous 4×4 into `o`.
fn homogeneous(frame: &symdyn_model::Frame, o: &mut [f64]) {
    o.fill(0.0);
    for r in 0..3 {
        for c in 0..3 {
            o[r * 4 + c] = frame.rotation[(r, c)];
        }
        o[r * 4 + 3] = frame.translation[r];
    }
    o[15] = 1.0;
}

/// Evaluates `f` of `m` at one state.
pub(super) fn eval(
    m: &Model,
    ws: &mut Workspace,
    f: Function,
    a: &Args,
    out: &mut [&mut [f64]],
) -> Result<(), Failure> {
    match (f, out) {
        (Function::MassMatrix, [o]) => numeric::mass_matrix(m, ws, a[0], o)?,
        (Function::CoriolisMatrix, [o]) => numeric::coriolis_matrix(m, ws, a[0], a[1], o)?,
        (Function::Gravity, [o]) => numeric::gravity(m, ws, a[0], o)?,
        (Function::MassMatrixInverse, [o]) => numeric::mass_matrix_inverse(m, ws, a[0], o)?,
        (Function::Bias, [o]) => numeric::bias(m, ws, a[0], a[1], o)?,
        (Function::Friction, [o]) => numeric::friction(m, a[0], o)?,
        (Function::InverseDynamics, [o]) => numeric::rnea(m, ws, a[0], a[1], a[2], o)?,
        (Function::ForwardDynamics, [o]) => numeric::forward_dynamics(m, ws, a[0], a[1], a[2], o)?,
        (Function::Dynamics, [mm, c, g, mi]) => {
            numeric::mass_matrix(m, ws, a[0], mm)?;
            numeric::coriolis_matrix(m, ws, a[0], a[1], c)?;
            numeric::gravity(m, ws, a[0], g)?;
            numeric::mass_matrix_inverse(m, ws, a[0], mi)?;
        }
        (Function::ToolPose, [o]) => homogeneous(&numeric::tool_pose(m, ws, a[0])?, o),
        (Function::ToolJacobian, [o]) => numeric::tool_jacobian(m, ws, a[0], o)?,
        (Function::ToolPoseJacobian, [p, j]) => {
            homogeneous(&numeric::tool_pose(m, ws, a[0])?, p);
            numeric::tool_jacobian(m, ws, a[0], j)?;
        }
        (Function::LinkPoses, [o]) => {
            let mut frames = vec![symdyn_model::Frame::identity(); m.dof()];
            numeric::link_poses(m, ws, a[0], &mut frames)?;
            for (frame, block) in frames.iter().zip(o.chunks_exact_mut(16)) {
                homogeneous(frame, block);
            }
        }
        (Function::ToolJacobianDotQd, [o]) => numeric::tool_jacobian_dot_qd(m, ws, a[0], a[1], o)?,
        (Function::InverseDynamicsDerivatives, [x, y]) => {
            numeric::inverse_dynamics_derivatives(m, ws, a[0], a[1], a[2], x, y)?
        }
        (Function::ForwardDynamicsDerivatives, [x, y, z]) => {
            numeric::forward_dynamics_derivatives(m, ws, a[0], a[1], a[2], x, y, z)?
        }
        (Function::Regressor | Function::BaseRegressor, _) => {
            return Err(Failure::NotAvailable(format!(
                "`{}`: the numeric reference has no regressor (use the generated or \
                 interpreted robot)",
                f.name()
            )));
        }
        (_, _) => return Err(wrong_outputs(f)),
    }
    Ok(())
}
