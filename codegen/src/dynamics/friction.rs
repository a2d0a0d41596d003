//! The drive terms: armature on the mass matrix's diagonal, and joint friction.
//!
//! Friction is branch-free in the generated code: `sign` and `tanh` are graph nodes that emit
//! calls to the runtime's `math::sign` (comparisons turned into numbers, sign(0) = 0) and
//! `math::tanh`. A joint without Coulomb friction gets no sign node at all, and one without any
//! friction a constant zero, so robots without drive terms pay nothing.

use crate::expr::{Graph, Id};
use crate::model::Model;

/// `m` (row-major, symmetric entries shared) with each joint's armature added to its diagonal.
pub fn with_armature(g: &mut Graph, model: &Model, m: &[Id]) -> Vec<Id> {
    let n = model.dof();
    let mut out = m.to_vec();
    for (i, j) in model.joints().iter().enumerate() {
        if j.drive.armature != 0.0 {
            let a = g.c(j.drive.armature);
            out[i * n + i] = g.add(m[i * n + i], a);
        }
    }
    out
}

/// `τ + armature ⊙ q̈`: inverse dynamics with the rotors' reflected inertia.
pub fn plus_armature(g: &mut Graph, model: &Model, tau: &[Id], qdd: &[Id]) -> Vec<Id> {
    model
        .joints()
        .iter()
        .zip(tau.iter().zip(qdd))
        .map(|(j, (&t, &a))| {
            if j.drive.armature == 0.0 {
                return t;
            }
            let k = g.c(j.drive.armature);
            let ka = g.mul(k, a);
            g.add(t, ka)
        })
        .collect()
}

/// Adds `viscous` to the diagonal of the n×n row-major `m` (∂F/∂q̇ away from q̇ = 0; with
/// mimic joints, `Aᵀ diag(viscous) A`, which is diagonal too).
pub fn add_viscous_diagonal(g: &mut Graph, model: &Model, m: &mut [Id]) {
    let n = model.dof();
    for (i, v) in super::coupled::viscous(model).into_iter().enumerate() {
        if v != 0.0 {
            let b = g.c(v);
            m[i * n + i] = g.add(m[i * n + i], b);
        }
    }
}

/// F(q̇) = viscous ⊙ q̇ + coulomb ⊙ sign(q̇).
pub fn friction(g: &mut Graph, model: &Model, qd: &[Id]) -> Vec<Id> {
    per_joint(g, model, qd, |g, v| g.sign(v))
}

/// viscous ⊙ q̇ + coulomb ⊙ tanh(q̇ / ε), ε = [`Model::friction_smoothing`].
pub fn friction_smooth(g: &mut Graph, model: &Model, qd: &[Id]) -> Vec<Id> {
    let inv_eps = 1.0 / model.friction_smoothing();
    per_joint(g, model, qd, |g, v| {
        let k = g.c(inv_eps);
        let x = g.mul(k, v);
        g.tanh(x)
    })
}

/// viscous · q̇ + coulomb · shape(q̇) for each joint, skipping zero terms.
fn per_joint(
    g: &mut Graph,
    model: &Model,
    qd: &[Id],
    shape: impl Fn(&mut Graph, Id) -> Id,
) -> Vec<Id> {
    model
        .joints()
        .iter()
        .zip(qd)
        .map(|(j, &v)| {
            let mut f = g.c(0.0);
            if j.drive.viscous != 0.0 {
                let b = g.c(j.drive.viscous);
                let t = g.mul(b, v);
                f = g.add(f, t);
            }
            if j.drive.coulomb != 0.0 {
                let c = g.c(j.drive.coulomb);
                let s = shape(g, v);
                let t = g.mul(c, s);
                f = g.add(f, t);
            }
            f
        })
        .collect()
}
