//! Forward kinematics in the base frame: the pose of every body frame and of the tool frame,
//! the geometric Jacobian of the tool frame's origin and its drift term J̇(q, q̇) q̇.
//!
//! Poses compose the joint transforms of [`super::kinematics`] outward,
//! `T_0i = T_0(i−1) · origin_i · motion(axis_i, q_i)`, then `T_0tool = T_0n · tool`. The
//! Jacobian is the geometric one (each column the twist of one joint at unit rate), with both
//! halves in base-frame axes and the linear half the velocity of the tool origin: Pinocchio's
//! LOCAL_WORLD_ALIGNED. The drift term is the time derivative of `J(q) q̇` along q̇ at q̈ = 0
//! (a directional derivative of the graph), so J̇ itself is never formed.

use crate::expr::{Derivatives, Graph, Id};
use crate::model::{JointKind, Model};

use super::kinematics::LinkTransform;
use super::q_var;
use super::sym::{M3, V3, m3_const, m3_mul, m3_mul_v3, v3_add, v3_const, v3_cross};

/// Handles of the kinematic outputs.
#[derive(Debug, Clone)]
pub struct ToolKinematics {
    /// Homogeneous pose of each body frame in the base frame, n blocks of 16 (row-major 4×4).
    pub link_poses: Vec<Id>,
    /// Homogeneous pose of the tool frame in the base frame, row-major 4×4.
    pub tool_pose: Vec<Id>,
    /// Geometric Jacobian of the tool origin, row-major 6×n: rows vx, vy, vz, ωx, ωy, ωz.
    pub tool_jacobian: Vec<Id>,
    /// `J̇(q, q̇) q̇` (6), the tool's classical acceleration at q̈ = 0.
    pub tool_jacobian_dot_qd: Vec<Id>,
}

/// A pose in the base frame.
#[derive(Debug, Clone, Copy)]
struct Pose {
    rot: M3,
    pos: V3,
}

/// Row-major homogeneous 4×4 of a pose (the bottom row is the constant `0 0 0 1`).
fn homogeneous(g: &mut Graph, p: &Pose) -> Vec<Id> {
    let (zero, one) = (g.zero(), g.one());
    let mut out = Vec::with_capacity(16);
    for r in 0..3 {
        out.extend_from_slice(&p.rot[r]);
        out.push(p.pos[r]);
    }
    out.extend_from_slice(&[zero, zero, zero, one]);
    out
}

/// `T_0i` for every body, base to tip.
fn body_poses(g: &mut Graph, links: &[LinkTransform]) -> Vec<Pose> {
    let mut out: Vec<Pose> = Vec::with_capacity(links.len());
    for x in links {
        let pose = match out.last() {
            None => Pose {
                rot: x.rot,
                pos: x.pos,
            },
            Some(parent) => {
                let moved = m3_mul_v3(g, &parent.rot, &x.pos);
                Pose {
                    rot: m3_mul(g, &parent.rot, &x.rot),
                    pos: v3_add(g, &parent.pos, &moved),
                }
            }
        };
        out.push(pose);
    }
    out
}

/// Column-wise geometric Jacobian `(linear, angular)` of the point `tip` for each joint.
fn jacobian_columns(
    g: &mut Graph,
    links: &[LinkTransform],
    poses: &[Pose],
    tip: &V3,
) -> Vec<(V3, V3)> {
    let zero = g.zero();
    links
        .iter()
        .zip(poses)
        .map(|(x, p)| {
            // The axis is fixed in the body by the joint's own motion, so R_0i · axis is the
            // world axis whatever q_i is.
            let z = m3_mul_v3(g, &p.rot, &x.axis);
            match x.kind {
                JointKind::Revolute => {
                    let r: V3 = std::array::from_fn(|k| g.sub(tip[k], p.pos[k]));
                    (v3_cross(g, &z, &r), z)
                }
                JointKind::Prismatic => (z, [zero; 3]),
            }
        })
        .collect()
}

/// Builds the kinematic outputs of `model` from its joint transforms (those of
/// [`Model::chain`], whose Jacobian is reduced to `model`'s coordinates, of which `qd` holds
/// the rates).
pub fn tool_kinematics(
    g: &mut Graph,
    model: &Model,
    links: &[LinkTransform],
    qd: &[Id],
) -> ToolKinematics {
    let n = model.dof();
    let poses = body_poses(g, links);
    let last = poses[links.len() - 1];
    let tool_rot = m3_const(g, &model.tool().rotation);
    let tool_pos = v3_const(g, &model.tool().translation);
    let offset = m3_mul_v3(g, &last.rot, &tool_pos);
    let tool = Pose {
        rot: m3_mul(g, &last.rot, &tool_rot),
        pos: v3_add(g, &last.pos, &offset),
    };
    let cols = jacobian_columns(g, links, &poses, &tool.pos);
    // Row-major 6×nc: rows 0..3 linear, 3..6 angular; then J A for mimic joints.
    let chain: Vec<Id> = (0..6)
        .flat_map(|r| (0..links.len()).map(move |c| (r, c)))
        .map(|(r, c)| {
            if r < 3 {
                cols[c].0[r]
            } else {
                cols[c].1[r - 3]
            }
        })
        .collect();
    let tool_jacobian = super::coupled::columns(g, model, &chain, 6);
    let velocity: Vec<Id> = (0..6)
        .map(|r| g.dot(&tool_jacobian[r * n..(r + 1) * n], qd))
        .collect();
    // d/dt (J q̇) = J̇ q̇ + J q̈; with q̇ held constant (q̈ = 0) it is Σ_i q̇_i ∂(J q̇)/∂q_i.
    let seeds: Vec<_> = (0..n).map(|i| (q_var(i), qd[i])).collect();
    let mut along = Derivatives::directional(&seeds);
    let tool_jacobian_dot_qd = velocity.iter().map(|&v| along.of(g, v)).collect();
    // One frame per coordinate: a mimic joint's body has none of its own.
    let bodies: Vec<usize> = match model.coupling() {
        None => (0..n).collect(),
        Some(a) => a.independent().to_vec(),
    };
    let link_poses = bodies
        .iter()
        .flat_map(|&k| homogeneous(g, &poses[k]))
        .collect();
    ToolKinematics {
        link_poses,
        tool_pose: homogeneous(g, &tool),
        tool_jacobian,
        tool_jacobian_dot_qd,
    }
}
