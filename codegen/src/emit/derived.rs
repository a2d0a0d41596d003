//! The kinematics and derivative functions of a robot module: their specifications, the
//! public wrappers that give flat generated results their nested shapes, and the
//! `Kinematics` / `Derivatives` implementations.
//!
//! Functions whose result is not a vector or a square matrix are generated flat (`*_flat`,
//! one `[f64; k]`) and reshaped by a wrapper, so that the function emitter needs no new shapes.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

use crate::dynamics::{Expansion, JacobianConstruction};
use crate::expr::Id;

use super::spec::{FnSpec, Input, Output};

/// The suffix of generated functions that a wrapper reshapes.
pub const FLAT: &str = "_flat";

fn inputs(n: usize) -> [Input; 4] {
    let input = |name, block: usize| Input {
        name,
        first_var: (block * n) as u32,
        len: n,
    };
    [
        input("q", 0),
        input("qd", 1),
        input("tau", 2),
        input("qdd", 3),
    ]
}

use super::catalogue::flat;
use symdyn_runtime::Function;

fn spec(name: &str, doc: &[&str], inputs: &[&Input], output: Output, roots: Vec<Id>) -> FnSpec {
    FnSpec {
        name: name.into(),
        doc: doc
            .iter()
            .filter(|d| !d.is_empty())
            .map(|d| (*d).to_string())
            .collect(),
        inputs: inputs.iter().map(|i| (*i).clone()).collect(),
        output,
        roots,
    }
}

/// Specifications of the kinematics functions.
pub fn kinematics_specs(e: &Expansion) -> Vec<FnSpec> {
    let n = e.n;
    let [q, qd, _, _] = inputs(n);
    let k = &e.kinematics;
    vec![
        spec(
            Function::ToolPose.name(),
            &["Pose of the tool frame in the base frame, homogeneous 4×4, row-major."],
            &[&q],
            Output::Matrix(4),
            k.tool_pose.clone(),
        ),
        spec(
            &flat(Function::LinkPoses),
            &[
                "Poses of the body frames in the base frame: n row-major 4×4 blocks (see `link_poses`).",
            ],
            &[&q],
            Output::Vector(16 * n),
            k.link_poses.clone(),
        ),
        spec(
            &flat(Function::ToolJacobian),
            &["Geometric Jacobian of the tool origin, row-major 6×n (see `tool_jacobian`)."],
            &[&q],
            Output::Vector(6 * n),
            k.tool_jacobian.clone(),
        ),
        spec(
            &flat(Function::ToolPoseJacobian),
            &[
                "Tool pose (16, row-major) then tool Jacobian (6n, row-major), sharing their work (see `tool_pose_jacobian`).",
            ],
            &[&q],
            Output::Vector(16 + 6 * n),
            k.tool_pose
                .iter()
                .chain(&k.tool_jacobian)
                .copied()
                .collect(),
        ),
        spec(
            Function::ToolJacobianDotQd.name(),
            &[
                "Drift term J̇(q, q̇) q̇ of the tool Jacobian (vx, vy, vz, ωx, ωy, ωz; base axes): the tool's",
                "classical acceleration at q̈ = 0, from the time derivative of J q̇ (J̇ is never formed).",
            ],
            &[&q, &qd],
            Output::Vector(6),
            k.tool_jacobian_dot_qd.clone(),
        ),
    ]
}

/// Specifications of inverse dynamics and the derivative functions.
pub fn derivative_specs(e: &Expansion) -> Vec<FnSpec> {
    let n = e.n;
    let [q, qd, tau, qdd] = inputs(n);
    let d = &e.derivatives;
    let mut idd = d.dtau_dq.clone();
    idd.extend(&d.dtau_dqd);
    let mut fdd = d.ldl_factor.clone();
    fdd.extend(&e.qdd);
    fdd.extend(&d.fd_dtau_dq);
    fdd.extend(&d.fd_dtau_dqd);
    // Which construction of ∂τ/∂q and ∂τ/∂q̇ the generator kept (an empty line is dropped).
    let how = |c: Option<JacobianConstruction>| match c {
        Some(c) => format!("Built by {c}: of the constructions tried, the fewest operations here."),
        None => String::new(),
    };
    let (how_id, how_fd) = (
        how(d.construction.map(|c| c.inverse)),
        how(d.construction.map(|c| c.forward)),
    );
    vec![
        spec(
            Function::InverseDynamics.name(),
            &[
                "Inverse dynamics τ = M(q) q̈ + C(q, q̇) q̇ + G(q), by symbolic recursive Newton–Euler.",
            ],
            &[&q, &qd, &qdd],
            Output::Vector(n),
            d.inverse_dynamics.clone(),
        ),
        spec(
            &flat(Function::InverseDynamicsDerivatives),
            &[
                "∂τ/∂q then ∂τ/∂q̇, each row-major n×n (see `inverse_dynamics_derivatives`).",
                &how_id,
            ],
            &[&q, &qd, &qdd],
            Output::Vector(2 * n * n),
            idd,
        ),
        spec(
            &flat(Function::ForwardDynamicsDerivatives),
            &[
                "The packed LDLᵀ factors of M (n²), q̈ = FD(q, q̇, τ) (n), and ∂τ/∂q, ∂τ/∂q̇ at that q̈",
                "(n² each): what `forward_dynamics_derivatives` solves with.",
                &how_fd,
            ],
            &[&q, &qd, &tau],
            Output::Vector(3 * n * n + n),
            fdd,
        ),
    ]
}

/// The public wrappers around the flat functions.
pub fn wrappers(n: usize, rt: &TokenStream) -> TokenStream {
    let nl = Literal::usize_unsuffixed(n);
    let nn = Literal::usize_unsuffixed(n * n);
    let nn_n = Literal::usize_unsuffixed(n * n + n);
    let nn2_n = Literal::usize_unsuffixed(2 * n * n + n);
    quote! {
        /// Pose of every body frame in the base frame (homogeneous 4×4, row-major), base to tip.
        #[inline]
        pub fn link_poses(q: &[f64; #nl]) -> [#rt::Pose; #nl] {
            #rt::__reshape_poses::<#nl>(&link_poses_flat(q))
        }
        /// Geometric Jacobian of the tool origin: rows vx, vy, vz, ωx, ωy, ωz in base-frame axes
        /// (Pinocchio's LOCAL_WORLD_ALIGNED), so `(v, ω) = J q̇`.
        #[inline]
        pub fn tool_jacobian(q: &[f64; #nl]) -> [[f64; #nl]; 6] {
            #rt::__reshape::<6, #nl>(&tool_jacobian_flat(q))
        }
        /// The tool pose and the tool Jacobian together (one pass over the chain).
        #[inline]
        pub fn tool_pose_jacobian(q: &[f64; #nl]) -> (#rt::Pose, [[f64; #nl]; 6]) {
            let f = tool_pose_jacobian_flat(q);
            (#rt::__reshape::<4, 4>(&f[..16]), #rt::__reshape::<6, #nl>(&f[16..]))
        }
        /// ∂τ/∂q and ∂τ/∂q̇ at (q, q̇, q̈); `[i][j]` is ∂τᵢ/∂xⱼ (∂τ/∂q̈ is the mass matrix).
        /// `inverse_dynamics_derivatives_flat` says which construction the generator kept for
        /// this robot (the analytic Newton–Euler derivatives or the symbolic ones).
        #[inline]
        pub fn inverse_dynamics_derivatives(
            q: &[f64; #nl],
            qd: &[f64; #nl],
            qdd: &[f64; #nl],
        ) -> #rt::InverseDynamicsDerivatives<#nl> {
            let f = inverse_dynamics_derivatives_flat(q, qd, qdd);
            #rt::InverseDynamicsDerivatives {
                dtau_dq: #rt::__reshape::<#nl, #nl>(&f[..#nn]),
                dtau_dqd: #rt::__reshape::<#nl, #nl>(&f[#nn..]),
            }
        }
        /// q̈ = FD(q, q̇, τ) with ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ = M⁻¹, from ∂q̈/∂x = −M⁻¹ ∂τ/∂x at that
        /// q̈, solved column by column with the LDLᵀ factors of M (no inverse is formed).
        #[inline]
        pub fn forward_dynamics_derivatives(
            q: &[f64; #nl],
            qd: &[f64; #nl],
            tau: &[f64; #nl],
        ) -> #rt::ForwardDynamicsDerivatives<#nl> {
            let f = forward_dynamics_derivatives_flat(q, qd, tau);
            let factor = #rt::__reshape::<#nl, #nl>(&f[..#nn]);
            let qdd: [f64; #nl] = core::array::from_fn(|i| f[#nn + i]);
            #rt::forward_dynamics_derivatives_from_ldl(
                &factor,
                qdd,
                #rt::__reshape::<#nl, #nl>(&f[#nn_n..#nn2_n]),
                #rt::__reshape::<#nl, #nl>(&f[#nn2_n..]),
            )
        }
    }
}

/// `impl Kinematics` and `impl Derivatives` for the robot type.
pub fn impls(ty: &Ident, n: usize, rt: &TokenStream) -> TokenStream {
    let nl = Literal::usize_unsuffixed(n);
    quote! {
        impl #rt::Kinematics<#nl> for #ty {
            fn tool_pose(&self, q: &[f64; #nl]) -> #rt::Pose { tool_pose(q) }
            fn link_poses(&self, q: &[f64; #nl]) -> [#rt::Pose; #nl] { link_poses(q) }
            fn tool_jacobian(&self, q: &[f64; #nl]) -> [[f64; #nl]; 6] { tool_jacobian(q) }
            fn tool_pose_jacobian(&self, q: &[f64; #nl]) -> (#rt::Pose, [[f64; #nl]; 6]) {
                tool_pose_jacobian(q)
            }
            fn tool_jacobian_dot_qd(&self, q: &[f64; #nl], qd: &[f64; #nl]) -> [f64; 6] {
                tool_jacobian_dot_qd(q, qd)
            }
        }

        impl #rt::Derivatives<#nl> for #ty {
            fn inverse_dynamics_derivatives(
                &self,
                q: &[f64; #nl],
                qd: &[f64; #nl],
                qdd: &[f64; #nl],
            ) -> #rt::InverseDynamicsDerivatives<#nl> {
                inverse_dynamics_derivatives(q, qd, qdd)
            }
            fn forward_dynamics_derivatives(
                &self,
                q: &[f64; #nl],
                qd: &[f64; #nl],
                tau: &[f64; #nl],
            ) -> #rt::ForwardDynamicsDerivatives<#nl> {
                forward_dynamics_derivatives(q, qd, tau)
            }
        }
    }
}
