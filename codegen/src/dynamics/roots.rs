//! The graph's results of each function of the runtime's catalogue: what the JIT compiles and
//! the interpreter evaluates for a [`Function`] (the emitter names its output after the same
//! catalogue).

use symdyn_runtime::Function;

use super::Expansion;
use crate::expr::Id;

impl Expansion {
    /// The roots of `f`'s results, concatenated in output order: the graph's results of the
    /// generated function (the base regressor cut from the regressor's). For the
    /// forward-dynamics derivatives they are the graph's ∂τ/∂q, ∂τ/∂q̇ at q̈ = FD(q, q̇, τ) and
    /// the packed LDLᵀ factors of M, which the caller solves with as the generated wrapper
    /// does. Empty for a function the expansion does not have (M⁻¹ of a singular M).
    pub fn catalogue_roots(&self, f: Function) -> Vec<Id> {
        let (e, k, d) = (self, &self.kinematics, &self.derivatives);
        match f {
            Function::MassMatrix => e.m.clone(),
            Function::CoriolisMatrix => e.c.clone(),
            Function::Gravity => e.g.clone(),
            Function::MassMatrixInverse => e.minv.clone(),
            Function::Bias => e.bias.clone(),
            Function::Friction => e.friction.clone(),
            Function::InverseDynamics => d.inverse_dynamics.clone(),
            Function::ForwardDynamics => e.qdd.clone(),
            Function::Dynamics => [&e.m[..], &e.c, &e.g, &e.minv].concat(),
            Function::ToolPose => k.tool_pose.clone(),
            Function::ToolJacobian => k.tool_jacobian.clone(),
            Function::ToolPoseJacobian => [&k.tool_pose[..], &k.tool_jacobian].concat(),
            Function::LinkPoses => k.link_poses.clone(),
            Function::ToolJacobianDotQd => k.tool_jacobian_dot_qd.clone(),
            Function::InverseDynamicsDerivatives => [&d.dtau_dq[..], &d.dtau_dqd].concat(),
            Function::ForwardDynamicsDerivatives => {
                [&d.fd_dtau_dq[..], &d.fd_dtau_dqd, &d.ldl_factor].concat()
            }
            Function::Regressor => e.regressor.clone(),
            // Ten columns per body: per chain body with mimic joints.
            Function::BaseRegressor => (0..e.n)
                .flat_map(|j| {
                    let cols = e.regressor.len() / e.n;
                    e.base
                        .columns
                        .iter()
                        .map(move |&c| e.regressor[j * cols + c])
                })
                .collect(),
        }
    }
}
