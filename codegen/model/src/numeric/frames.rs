//! Forward kinematics of the tool frame, its geometric Jacobian and the drift term J̇ q̇,
//! numerically from the chain (independent of the symbolic expansion).
//!
//! The Jacobian is assembled column by column from the joint axes in the base frame (the
//! textbook `zᵢ × (p − oᵢ)`, `zᵢ`), and J̇ q̇ by propagating the classical accelerations of the
//! body origins outward with q̈ = 0, as the forward pass of RNEA does.

use nalgebra::Vector3;

use super::coupled::chain_rates;
use super::{NumericError, Workspace, check_len, dof, kinematics};
use crate::{Frame, JointKind, Model};

/// The tool frame's pose in the base frame: `T_0n · tool`.
pub fn tool_pose(model: &Model, ws: &mut Workspace, q: &[f64]) -> Result<Frame, NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    kinematics(model, &mut ws.bodies, q);
    Ok(last_pose(ws).then(model.tool()))
}

/// The pose of the chain's last body (the tool frame's parent).
fn last_pose(ws: &Workspace) -> Frame {
    Frame {
        rotation: ws.bodies.rot[ws.nc - 1],
        translation: ws.bodies.pos[ws.nc - 1],
    }
}

/// Geometric Jacobian of the tool origin, row-major 6×n into `jacobian`: rows vx, vy, vz, ωx,
/// ωy, ωz in base-frame axes (Pinocchio's LOCAL_WORLD_ALIGNED).
pub fn tool_jacobian(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    jacobian: &mut [f64],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    check_len("jacobian", jacobian.len(), 6 * n)?;
    kinematics(model, &mut ws.bodies, q);
    let tip = last_pose(ws).then(model.tool()).translation;
    // The chain's Jacobian, reduced by A for a chain with mimic joints (J A).
    let Some(a) = model.coupling() else {
        chain_jacobian(model, ws, tip, jacobian);
        return Ok(());
    };
    let mut full = std::mem::take(&mut ws.bodies.chain.jacobian);
    chain_jacobian(model.chain(), ws, tip, &mut full);
    a.columns(&full, 6, jacobian);
    ws.bodies.chain.jacobian = full;
    Ok(())
}

/// The Jacobian of the point `tip` with one column per joint of `chain` (6 × nc).
fn chain_jacobian(chain: &Model, ws: &Workspace, tip: Vector3<f64>, jacobian: &mut [f64]) {
    let nc = chain.dof();
    for (i, joint) in chain.joints().iter().enumerate() {
        let z = ws.bodies.axis[i];
        let (lin, ang) = match joint.kind {
            JointKind::Revolute => (z.cross(&(tip - ws.bodies.pos[i])), z),
            JointKind::Prismatic => (z, Vector3::zeros()),
        };
        for r in 0..3 {
            jacobian[r * nc + i] = lin[r];
            jacobian[(r + 3) * nc + i] = ang[r];
        }
    }
}

/// `J̇(q, q̇) q̇` of the tool origin into `out` (6; same rows as [`tool_jacobian`]): the classical
/// acceleration (p̈, ω̇) of the tool at q̈ = 0.
pub fn tool_jacobian_dot_qd(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    out: &mut [f64],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    check_len("qd", qd.len(), n)?;
    check_len("out", out.len(), 6)?;
    kinematics(model, &mut ws.bodies, q);
    let mut buf = std::mem::take(&mut ws.bodies.chain.qd);
    let qd = chain_rates(model, qd, &mut buf);
    let b = &ws.bodies;
    // Angular velocity and acceleration of the previous body, acceleration of its origin.
    let (mut w, mut wd, mut a) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    let mut prev = Vector3::zeros();
    for (i, joint) in model.chain().joints().iter().enumerate() {
        let (s, r) = (b.axis[i], b.pos[i] - prev);
        a += wd.cross(&r) + w.cross(&w.cross(&r));
        match joint.kind {
            // The axis turns with the parent, so the joint rate adds ω_parent × s q̇.
            JointKind::Revolute => {
                wd += w.cross(&s) * qd[i];
                w += s * qd[i];
            }
            // Sliding inside the turning parent: the Coriolis term 2 ω × s q̇.
            JointKind::Prismatic => a += w.cross(&s) * (2.0 * qd[i]),
        }
        prev = b.pos[i];
    }
    ws.bodies.chain.qd = buf;
    let tip = last_pose(ws).then(model.tool()).translation;
    let r = tip - prev;
    let a_tip = a + wd.cross(&r) + w.cross(&w.cross(&r));
    out[..3].copy_from_slice(a_tip.as_slice());
    out[3..].copy_from_slice(wd.as_slice());
    Ok(())
}
