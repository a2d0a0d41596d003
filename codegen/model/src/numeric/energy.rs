//! Energies and body poses from the link motion itself (not from M), so that energy identities
//! test M and G.

use super::*;

/// Kinetic energy Σ ½ mᵢ |v_cᵢ|² + ½ ωᵢᵀ Iᵢ ωᵢ + ½ armatureᵢ q̇ᵢ² from the link velocities of
/// forward kinematics and the rotor rates
/// (independent of [`mass_matrix`], so that ½ q̇ᵀ M q̇ = T is a real check).
pub fn kinetic_energy(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
) -> Result<f64, NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    check_len("qd", qd.len(), n)?;
    kinematics(model, &mut ws.bodies, q);
    let mut buf = std::mem::take(&mut ws.bodies.chain.qd);
    let qd = coupled::chain_rates(model, qd, &mut buf);
    let b = &ws.bodies;
    let mut w = Vector3::zeros();
    let mut v = Vector3::zeros(); // velocity of the previous body's origin
    let mut prev = Vector3::zeros();
    let mut energy = 0.0;
    // Every body of the chain, mimic joints' included, at the chain's rates.
    for (i, joint) in model.chain().joints().iter().enumerate() {
        // Carried rigidly by the parent, plus the joint's own rate.
        v += w.cross(&(b.pos[i] - prev));
        match joint.kind {
            JointKind::Revolute => w += b.axis[i] * qd[i],
            JointKind::Prismatic => v += b.axis[i] * qd[i],
        }
        prev = b.pos[i];
        let vc = v + w.cross(&(b.com[i] - b.pos[i]));
        energy += 0.5 * joint.body.mass * vc.norm_squared() + 0.5 * w.dot(&(b.inertia[i] * w));
        // The rotor spinning at the joint rate times the gear ratio: ½ armature q̇².
        energy += 0.5 * joint.drive.armature * qd[i] * qd[i];
    }
    ws.bodies.chain.qd = buf;
    Ok(energy)
}

/// Potential energy V(q) = −Σ mᵢ gᵀ cᵢ in the model's gravity field, with cᵢ the centres of
/// mass in the base frame (zero when every centre of mass is at the base origin).
pub fn potential_energy(model: &Model, ws: &mut Workspace, q: &[f64]) -> Result<f64, NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    kinematics(model, &mut ws.bodies, q);
    let g = model.gravity();
    Ok(model
        .chain()
        .joints()
        .iter()
        .zip(&ws.bodies.com)
        .map(|(j, c)| -j.body.mass * g.dot(c))
        .sum())
}

/// The pose of every body frame in the base frame, `T_0i`, into `poses` (length n; of a chain
/// with mimic joints, the bodies of the independent joints).
pub fn link_poses(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    poses: &mut [Frame],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    check_len("poses", poses.len(), n)?;
    kinematics(model, &mut ws.bodies, q);
    for (i, p) in poses.iter_mut().enumerate() {
        let k = coupled::body_of(model, i);
        *p = Frame {
            rotation: ws.bodies.rot[k],
            translation: ws.bodies.pos[k],
        };
    }
    Ok(())
}

/// Every body's centre of mass in the base frame into `coms` (length n; of a chain with mimic
/// joints, the bodies of the independent joints).
pub fn com_positions(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    coms: &mut [Vector3<f64>],
) -> Result<(), NumericError> {
    let n = dof(model, ws)?;
    check_len("q", q.len(), n)?;
    check_len("coms", coms.len(), n)?;
    kinematics(model, &mut ws.bodies, q);
    for (i, c) in coms.iter_mut().enumerate() {
        *c = ws.bodies.com[coupled::body_of(model, i)];
    }
    Ok(())
}
