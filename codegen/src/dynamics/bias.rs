//! The bias vector C(q, q̇) q̇ + G(q) by a symbolic recursive Newton–Euler pass with q̈ = 0.
//!
//! C q̇ is the same vector for every admissible factorization of the Coriolis terms, so this
//! O(n) recursion gives exactly the Christoffel matrix's C q̇ at a fraction of the cost of
//! multiplying out C. Spatial quantities are in body coordinates about the body origin:
//! motion `(ω, v)`, force `(n, f)`; gravity enters as an upward acceleration of the base.

use crate::expr::{Graph, Id};
use crate::model::{JointKind, Model};

use super::kinematics::LinkTransform;
use super::mass::SpatialInertia;
use super::spatial::{self, Force, Motion};
use super::sym::{V3, v3_add, v3_const, v3_cross, v3_dot, v3_scale};

/// `I · m = (Ī ω + h × v, m v − h × ω)` as the pair (moment, force).
fn inertia_times(g: &mut Graph, b: &SpatialInertia, m: &Motion) -> (V3, V3) {
    let f = spatial::inertia_times(g, b, m);
    (f.n, f.f)
}

/// `C(q, q̇) q̇ + G(q)` for the bodies' own inertias `own` (about each body origin).
pub fn bias_vector(
    g: &mut Graph,
    model: &Model,
    links: &[LinkTransform],
    own: &[SpatialInertia],
    qd: &[Id],
) -> Vec<Id> {
    newton_euler(g, model, links, own, qd, None)
}

/// Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + G(q)` by the same recursion with the joint
/// accelerations `qdd`: O(n) nodes, so its derivatives stay far smaller than those of M q̈.
pub fn inverse_dynamics(
    g: &mut Graph,
    model: &Model,
    links: &[LinkTransform],
    own: &[SpatialInertia],
    qd: &[Id],
    qdd: &[Id],
) -> Vec<Id> {
    newton_euler(g, model, links, own, qd, Some(qdd))
}

/// The recursive Newton–Euler pass; `qdd = None` is q̈ = 0 (and builds no acceleration terms).
fn newton_euler(
    g: &mut Graph,
    model: &Model,
    links: &[LinkTransform],
    own: &[SpatialInertia],
    qd: &[Id],
    qdd: Option<&[Id]>,
) -> Vec<Id> {
    let n = model.dof();
    let zero = g.zero();
    let z3 = [zero; 3];
    let up = model.gravity().map(|x| -x);
    let mut vel = Motion { w: z3, v: z3 };
    let mut acc = Motion {
        w: z3,
        v: v3_const(g, &up),
    };
    let mut forces: Vec<(V3, V3)> = Vec::with_capacity(n);
    for i in 0..n {
        let x = &links[i];
        let joint = Motion::joint(g, x, qd[i]);
        let vp = vel.in_child(g, x);
        vel = Motion {
            w: v3_add(g, &vp.w, &joint.w),
            v: v3_add(g, &vp.v, &joint.v),
        };
        let ap = acc.in_child(g, x);
        let coriolis = vel.cross(g, &joint);
        acc = Motion {
            w: v3_add(g, &ap.w, &coriolis.w),
            v: v3_add(g, &ap.v, &coriolis.v),
        };
        if let Some(qdd) = qdd {
            // The joint's own acceleration S q̈ (body coordinates, like the axis).
            let sa = v3_scale(g, qdd[i], &x.axis);
            match x.kind {
                JointKind::Revolute => acc.w = v3_add(g, &acc.w, &sa),
                JointKind::Prismatic => acc.v = v3_add(g, &acc.v, &sa),
            }
        }
        // f = I a + v ×* I v, with (ω, v) ×* (n, f) = (ω × n + v × f, ω × f).
        let (ia_n, ia_f) = inertia_times(g, &own[i], &acc);
        let (iv_n, iv_f) = inertia_times(g, &own[i], &vel);
        let wn = v3_cross(g, &vel.w, &iv_n);
        let vf = v3_cross(g, &vel.v, &iv_f);
        let wf = v3_cross(g, &vel.w, &iv_f);
        let gyro_n = v3_add(g, &wn, &vf);
        forces.push((v3_add(g, &ia_n, &gyro_n), v3_add(g, &ia_f, &wf)));
    }
    let mut tau = vec![zero; n];
    for i in (0..n).rev() {
        let x = &links[i];
        let (fn_, ff) = forces[i];
        tau[i] = match x.kind {
            JointKind::Revolute => v3_dot(g, &x.axis, &fn_),
            JointKind::Prismatic => v3_dot(g, &x.axis, &ff),
        };
        if i > 0 {
            let up = Force { n: fn_, f: ff }.in_parent(g, x);
            let (pn, pfo) = forces[i - 1];
            forces[i - 1] = (v3_add(g, &pn, &up.n), v3_add(g, &pfo, &up.f));
        }
    }
    tau
}
