//! The recursions on a chain with mimic joints ([`Model::coupling`]): each runs on the whole
//! chain ([`Model::chain`], every moving joint a coordinate) at `q_chain = A q + b`,
//! `q̇_chain = A q̇`, `q̈_chain = A q̈`, and its result is reduced by A: `τ = Aᵀ τ_chain`,
//! `M = Aᵀ M_chain A` (the armature of a mimic joint with them). A model without mimic joints
//! goes straight to the kernels. The symbolic expansion reduces its own expressions; nothing
//! here is shared with it but the model's map.

use super::kernels;
use super::*;

/// Forward kinematics of every chain body at the chain positions of `q`.
pub(super) fn kinematics(model: &Model, b: &mut Bodies, q: &[f64]) {
    let Some(a) = model.coupling() else {
        return kernels::kinematics(model, b, q);
    };
    let mut qc = std::mem::take(&mut b.chain.q);
    a.positions(q, &mut qc);
    kernels::kinematics(model.chain(), b, &qc);
    b.chain.q = qc;
}

/// Newton–Euler on the kinematics in `b`, the rates carried to the chain and the joint forces
/// reduced to the coordinates.
pub(super) fn newton_euler(
    model: &Model,
    b: &mut Bodies,
    qd: Option<&[f64]>,
    qdd: Option<&[f64]>,
    g: Vector3<f64>,
    tau: &mut [f64],
) {
    let Some(a) = model.coupling() else {
        return kernels::newton_euler(model, b, qd, qdd, g, tau);
    };
    let (mut v, mut acc, mut t) = (
        std::mem::take(&mut b.chain.qd),
        std::mem::take(&mut b.chain.qdd),
        std::mem::take(&mut b.chain.tau),
    );
    qd.inspect(|qd| a.rates(qd, &mut v));
    qdd.inspect(|qdd| a.rates(qdd, &mut acc));
    let chain = model.chain();
    kernels::newton_euler(
        chain,
        b,
        qd.map(|_| &v[..]),
        qdd.map(|_| &acc[..]),
        g,
        &mut t,
    );
    a.forces(&t, tau);
    (b.chain.qd, b.chain.qdd, b.chain.tau) = (v, acc, t);
}

/// The mass matrix on the kinematics in `b`: the chain's, by the CRBA, in the coordinates.
pub(super) fn crba(model: &Model, b: &mut Bodies, m: &mut [f64]) {
    let Some(a) = model.coupling() else {
        return kernels::crba(model, b, m);
    };
    let mut mc = std::mem::take(&mut b.chain.m);
    kernels::crba(model.chain(), b, &mut mc);
    a.congruence(&mc, m);
    b.chain.m = mc;
}

/// The rates of the chain joints: `qd` itself without mimic joints, else `A q̇` written to
/// `buf` (the workspace's chain scratch, taken out while the bodies are read).
pub(super) fn chain_rates<'a>(model: &Model, qd: &'a [f64], buf: &'a mut [f64]) -> &'a [f64] {
    match model.coupling() {
        None => qd,
        Some(a) => {
            a.rates(qd, buf);
            buf
        }
    }
}

/// The Coulomb friction coordinate `j` feels per unit of sign(q̇ⱼ): `Σ |m| coulomb` over the
/// chain joints that follow it (`m coulomb sign(m q̇) = |m| coulomb sign(q̇)`).
pub(super) fn coulomb(model: &Model, j: usize) -> f64 {
    let Some(a) = model.coupling() else {
        return model.joints()[j].drive.coulomb;
    };
    let chain = model.chain().joints();
    a.rows()
        .iter()
        .zip(chain)
        .filter(|(r, _)| r.source == j)
        .map(|(r, c)| r.multiplier.abs() * c.drive.coulomb)
        .sum()
}

/// `Aᵀ F(A q̇)` for the friction law `law(drive, rate)` of one joint, into `out` (no scratch
/// needed: each chain joint adds to the coordinate it follows).
pub(super) fn friction(
    model: &Model,
    qd: &[f64],
    out: &mut [f64],
    law: impl Fn(&crate::Drive, f64) -> f64,
) {
    let Some(a) = model.coupling() else {
        for ((o, j), v) in out.iter_mut().zip(model.joints()).zip(qd) {
            *o = law(&j.drive, *v);
        }
        return;
    };
    out.fill(0.0);
    for (r, j) in a.rows().iter().zip(model.chain().joints()) {
        out[r.source] += r.multiplier * law(&j.drive, r.multiplier * qd[r.source]);
    }
}

/// The chain body that carries coordinate `i`'s frame (itself without mimic joints).
pub(super) fn body_of(model: &Model, i: usize) -> usize {
    model.coupling().map_or(i, |a| a.independent()[i])
}
