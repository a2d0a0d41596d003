//! The mass matrix through composite rigid bodies.
//!
//! `M = Σᵢ mᵢ Jᵥᵢᵀ Jᵥᵢ + Jωᵢᵀ Rᵢ Iᵢ Rᵢᵀ Jωᵢ`: entry (j, k) sums over the bodies i ≥ max(j, k)
//! that both joints move. Grouping those bodies into the composite body i..n (mass, first
//! moment and inertia about body i's origin, in body i's frame) turns each entry into one
//! spatial force of the composite, carried back to joint j: far fewer operations than
//! expanding the Jacobian products, and the same polynomial in sin/cos.

use nalgebra::Matrix3;

use crate::expr::{Graph, Id};
use crate::model::{JointKind, Model};

use super::kinematics::LinkTransform;
use super::spatial::{Force, add_inertia};
use super::sym::{
    M3, V3, m3_congruence, m3_const, m3_mul_v3, v3_add, v3_const, v3_cross, v3_dot, v3_scale,
};

/// Inertia of a rigid body (or a rigid group of bodies) about a frame's origin.
#[derive(Debug, Clone)]
pub struct SpatialInertia {
    /// Mass.
    pub mass: Id,
    /// First moment `m · c` (mass times centre of mass).
    pub h: V3,
    /// Rotational inertia about the frame origin.
    pub inertia: M3,
}

/// Composite inertias and the mass matrix.
#[derive(Debug, Clone)]
pub struct Composite {
    /// Each body's own inertia about its frame origin.
    pub own: Vec<SpatialInertia>,
    /// The composite of all bodies in the base frame.
    pub base: SpatialInertia,
    /// Mass matrix, row-major, symmetric entries shared.
    pub mass_matrix: Vec<Id>,
}

/// Expresses a body's inertia in its parent's frame: `Ī' = R Ī Rᵀ + m(|p|²1 − ppᵀ) + 2(p·u)1 − upᵀ − puᵀ`
/// with `u = R h`, `h' = u + m p`.
pub fn to_parent(g: &mut Graph, x: &LinkTransform, b: &SpatialInertia) -> SpatialInertia {
    let u = m3_mul_v3(g, &x.rot, &b.h);
    let p = x.pos;
    let mp = v3_scale(g, b.mass, &p);
    let h = v3_add(g, &u, &mp);
    let rot = m3_congruence(g, &x.rot, &b.inertia);
    let pp = v3_dot(g, &p, &p);
    let pu = v3_dot(g, &p, &u);
    let two = g.c(2.0);
    let pu2 = g.mul(two, pu);
    let mut inertia = rot;
    for i in 0..3 {
        for j in i..3 {
            // m(δ|p|² − pᵢpⱼ) + δ·2(p·u) − uᵢpⱼ − pᵢuⱼ
            let pipj = g.mul(p[i], p[j]);
            let geo = if i == j { g.sub(pp, pipj) } else { g.neg(pipj) };
            let mgeo = g.mul(b.mass, geo);
            let up = g.mul(u[i], p[j]);
            let pu_ = g.mul(p[i], u[j]);
            let cross = g.add(up, pu_);
            let mut e = g.sub(mgeo, cross);
            if i == j {
                e = g.add(e, pu2);
            }
            let e = g.add(rot[i][j], e);
            inertia[i][j] = e;
            inertia[j][i] = e;
        }
    }
    SpatialInertia {
        mass: b.mass,
        h,
        inertia,
    }
}

/// The generalized force a joint feels from a spatial force in its body's frame: `sᵀ w`.
fn project(g: &mut Graph, x: &LinkTransform, w: &Force) -> Id {
    match x.kind {
        JointKind::Revolute => v3_dot(g, &x.axis, &w.n),
        JointKind::Prismatic => v3_dot(g, &x.axis, &w.f),
    }
}

/// Composite inertias and M(q).
pub fn composite(g: &mut Graph, model: &Model, links: &[LinkTransform]) -> Composite {
    let n = model.dof();
    // Each body's own inertia about its frame origin (constant).
    let own: Vec<SpatialInertia> = model
        .joints()
        .iter()
        .map(|j| {
            let b = &j.body;
            let c = b.com;
            let about_origin =
                b.inertia + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * b.mass;
            SpatialInertia {
                mass: g.c(b.mass),
                h: v3_const(g, &(c * b.mass)),
                inertia: m3_const(g, &about_origin),
            }
        })
        .collect();
    let mut bodies = own.clone();
    for i in (1..n).rev() {
        let moved = to_parent(g, &links[i], &bodies[i]);
        bodies[i - 1] = add_inertia(g, &own[i - 1], &moved);
    }
    let base = to_parent(g, &links[0], &bodies[0]);

    let zero = g.zero();
    let mut m = vec![zero; n * n];
    for i in 0..n {
        let b = &bodies[i];
        let x = &links[i];
        // Spatial force of the composite i..n moving with joint i's unit motion.
        let mut w = match x.kind {
            JointKind::Revolute => Force {
                n: m3_mul_v3(g, &b.inertia, &x.axis),
                f: v3_cross(g, &x.axis, &b.h),
            },
            JointKind::Prismatic => Force {
                n: v3_cross(g, &b.h, &x.axis),
                f: v3_scale(g, b.mass, &x.axis),
            },
        };
        m[i * n + i] = project(g, x, &w);
        for j in (0..i).rev() {
            w = w.in_parent(g, &links[j + 1]);
            let e = project(g, &links[j], &w);
            m[j * n + i] = e;
            m[i * n + j] = e;
        }
    }
    Composite {
        own,
        base,
        mass_matrix: m,
    }
}
