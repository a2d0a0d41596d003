//! Forward dynamics by a symbolic articulated-body pass (Featherstone's ABA), so that neither M
//! nor its factors are formed.
//!
//! Three recursions over the chain, in body coordinates about each body origin like
//! [`super::bias`]:
//! 1. outward: velocities `vᵢ`, the velocity-product accelerations `cᵢ = vᵢ × Sᵢ q̇ᵢ` and the
//!    bias forces `pᵢ = vᵢ ×* Iᵢ vᵢ`;
//! 2. inward: articulated inertias `Iᴬᵢ` and bias forces `pᴬᵢ`, each body's projected
//!    `Iᵃ = Iᴬ − U Uᵀ / D`, `pᵃ = pᴬ + Iᵃ c + U u / D` carried to its parent, with
//!    `U = Iᴬ S`, `D = Sᵀ U + armature` and `u = τ − F − Sᵀ pᴬ`;
//! 3. outward: `a′ᵢ = Xᵢ aᵢ₋₁ + cᵢ`, `q̈ᵢ = (u − Uᵀ a′ᵢ) / D`, `aᵢ = a′ᵢ + S q̈ᵢ`, with gravity as
//!    an upward acceleration of the base.
//!
//! The joint axes and frame origins are constants, so the graph folds `S` to a column pick and
//! the transforms to the nonzero entries of their rotations; the last body's projected inertia
//! is a constant.

use crate::expr::{Graph, Id};
use crate::model::{JointKind, Model};

use super::kinematics::LinkTransform;
use super::mass::SpatialInertia;
use super::spatial::{Force, Motion};
use super::sym::{
    M3, V3, m3_congruence, m3_mul, m3_mul_v3, m3t_mul_v3, v3_add, v3_const, v3_cross,
};

/// A symmetric spatial inertia in 3×3 blocks about a frame origin: the force
/// `(n, f) = (A ω + B v, Bᵀ ω + C v)` of the motion `(ω, v)`. A rigid body has `A = Ī`,
/// `B = [h]×`, `C = m·1`; an articulated one any symmetric positive semi-definite matrix.
#[derive(Debug, Clone, Copy)]
struct Articulated {
    a: M3,
    b: M3,
    c: M3,
}

fn m3_add(g: &mut Graph, x: &M3, y: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| g.add(x[i][j], y[i][j])))
}

fn m3_sub(g: &mut Graph, x: &M3, y: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| g.sub(x[i][j], y[i][j])))
}

fn m3_transpose(x: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| x[j][i]))
}

/// `[p]× · x`, row by row: `([p]× x)ᵢⱼ = (p × x_{·j})ᵢ`.
fn cross_m3(g: &mut Graph, p: &V3, x: &M3) -> M3 {
    let cols: [V3; 3] = std::array::from_fn(|j| {
        let col = [x[0][j], x[1][j], x[2][j]];
        v3_cross(g, p, &col)
    });
    std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i]))
}

/// A rigid body's inertia in block form.
fn rigid(g: &mut Graph, b: &SpatialInertia) -> Articulated {
    let zero = g.zero();
    let h = b.h;
    let nh: V3 = std::array::from_fn(|i| g.neg(h[i]));
    Articulated {
        a: b.inertia,
        b: [
            [zero, nh[2], h[1]],
            [h[2], zero, nh[0]],
            [nh[1], h[0], zero],
        ],
        c: [
            [b.mass, zero, zero],
            [zero, b.mass, zero],
            [zero, zero, b.mass],
        ],
    }
}

/// `I · m`.
fn apply(g: &mut Graph, i: &Articulated, m: &Motion) -> Force {
    let aw = m3_mul_v3(g, &i.a, &m.w);
    let bv = m3_mul_v3(g, &i.b, &m.v);
    let btw = m3t_mul_v3(g, &i.b, &m.w);
    let cv = m3_mul_v3(g, &i.c, &m.v);
    Force {
        n: v3_add(g, &aw, &bv),
        f: v3_add(g, &btw, &cv),
    }
}

/// The inertia expressed in the parent's frame: `Xᵀ I X` for the motion transform `X` of
/// [`super::bias`]. Rotated blocks `A′ = R A Rᵀ` (and so on), then shifted by `P = [p]×`:
/// `A″ = A′ − B′P − (B′P)ᵀ − P C′ P`, `B″ = B′ + P C′`, `C″ = C′`.
fn to_parent(g: &mut Graph, x: &LinkTransform, i: &Articulated) -> Articulated {
    let r = &x.rot;
    let a = m3_congruence(g, r, &i.a);
    let c = m3_congruence(g, r, &i.c);
    let rb = m3_mul(g, r, &i.b);
    let b = m3_mul(g, &rb, &m3_transpose(r));
    let pc = cross_m3(g, &x.pos, &c);
    // B′P = −(P B′ᵀ)ᵀ and P C′ P = −(P (P C′)ᵀ)ᵀ, since Pᵀ = −P.
    let pbt = cross_m3(g, &x.pos, &m3_transpose(&b));
    let ppc = cross_m3(g, &x.pos, &m3_transpose(&pc));
    let mut out = a;
    for row in 0..3 {
        for col in row..3 {
            // A′ + (P B′ᵀ)ᵀ + P B′ᵀ + (P (P C′)ᵀ)ᵀ, symmetric
            let t = g.add(pbt[col][row], pbt[row][col]);
            let s = g.add(a[row][col], t);
            let e = g.add(s, ppc[col][row]);
            out[row][col] = e;
            out[col][row] = e;
        }
    }
    Articulated {
        a: out,
        b: m3_add(g, &b, &pc),
        c,
    }
}

/// `Iᵃ = Iᴬ − U Uᵀ / D` for the force `U` and `k = U / D`.
fn project_out(g: &mut Graph, i: &Articulated, u: &Force, k: &Force) -> Articulated {
    let outer = |g: &mut Graph, x: &V3, y: &V3| -> M3 {
        std::array::from_fn(|r| std::array::from_fn(|c| g.mul(x[r], y[c])))
    };
    let aa = outer(g, &k.n, &u.n);
    let al = outer(g, &k.n, &u.f);
    let ll = outer(g, &k.f, &u.f);
    // The symmetric blocks share their mirrored entries.
    let sym = |g: &mut Graph, m: &M3, o: &M3| -> M3 {
        let mut s = *m;
        for r in 0..3 {
            for c in r..3 {
                let e = g.sub(m[r][c], o[r][c]);
                s[r][c] = e;
                s[c][r] = e;
            }
        }
        s
    };
    Articulated {
        a: sym(g, &i.a, &aa),
        b: m3_sub(g, &i.b, &al),
        c: sym(g, &i.c, &ll),
    }
}

/// Zeroes the row and column of `Iᵃ` along a coordinate joint axis: without armature
/// `Iᵃ S = U − U (Sᵀ U) / D = 0` exactly, which the graph cannot see through the division, so
/// the entries would be rounding residue that costs operations downstream.
fn annihilate(g: &mut Graph, x: &LinkTransform, ia: &mut Articulated) {
    let unit = |g: &Graph, k: usize| g.constant(x.axis[k]).is_some_and(|v| v.abs() == 1.0);
    let Some(k) = (0..3).find(|&k| unit(g, k)) else {
        return;
    };
    if (0..3).any(|j| j != k && g.constant(x.axis[j]) != Some(0.0)) {
        return;
    }
    let zero = g.zero();
    // Iᵃ S = (A s + B s_lin, Bᵀ s + C s_lin) for S = (s, s_lin): a revolute joint zeroes A e_k
    // and Bᵀ e_k (row k of B), a prismatic one B e_k (column k of B) and C e_k.
    let revolute = x.kind == JointKind::Revolute;
    let sym = if revolute { &mut ia.a } else { &mut ia.c };
    sym[k] = [zero; 3];
    for row in sym.iter_mut() {
        row[k] = zero;
    }
    if revolute {
        ia.b[k] = [zero; 3];
    } else {
        for row in ia.b.iter_mut() {
            row[k] = zero;
        }
    }
}

/// The outward velocity pass's results for one body.
struct Moving {
    /// Velocity-product acceleration `c = v × S q̇`.
    coriolis: Motion,
    /// Bias force `p = v ×* I v`.
    bias: Force,
}

/// The per-joint quantities of the inward pass that the outward acceleration pass reuses.
struct Projected {
    /// `U = Iᴬ S`.
    u: Force,
    /// `1 / D`.
    dinv: Id,
    /// `u = τ − F − Sᵀ pᴬ`.
    torque: Id,
}

/// Joint accelerations q̈ = M⁻¹(τ − C q̇ − G − F) for joint torques `tau` and friction `fr`.
pub fn forward_dynamics(
    g: &mut Graph,
    model: &Model,
    links: &[LinkTransform],
    own: &[SpatialInertia],
    qd: &[Id],
    tau: &[Id],
    fr: &[Id],
) -> Vec<Id> {
    let moving = velocities(g, links, own, qd);
    let torque: Vec<Id> = tau.iter().zip(fr).map(|(&t, &f)| g.sub(t, f)).collect();
    let projected = articulated(g, model, links, own, &moving, &torque);
    accelerations(g, model, links, &moving, &projected)
}

/// Pass 1, outward: each body's velocity-product acceleration and bias force.
fn velocities(
    g: &mut Graph,
    links: &[LinkTransform],
    own: &[SpatialInertia],
    qd: &[Id],
) -> Vec<Moving> {
    let mut vel = Motion::zero(g);
    links
        .iter()
        .zip(own.iter().zip(qd))
        .map(|(x, (body, &v))| {
            let sq = Motion::joint(g, x, v);
            let vp = vel.in_child(g, x);
            vel = vp.add(g, &sq);
            let body = rigid(g, body);
            let iv = apply(g, &body, &vel);
            Moving {
                coriolis: vel.cross(g, &sq),
                bias: vel.cross_force(g, &iv),
            }
        })
        .collect()
}

/// Pass 2, inward: articulated inertias and bias forces, each body's projection carried to
/// its parent. `torque` is τ − F.
fn articulated(
    g: &mut Graph,
    model: &Model,
    links: &[LinkTransform],
    own: &[SpatialInertia],
    moving: &[Moving],
    torque: &[Id],
) -> Vec<Projected> {
    let n = links.len();
    let mut inertia: Vec<Articulated> = own.iter().map(|b| rigid(g, b)).collect();
    let mut bias: Vec<Force> = moving.iter().map(|m| m.bias).collect();
    let mut out = Vec::with_capacity(n);
    for i in (0..n).rev() {
        let x = &links[i];
        let one = g.one();
        let s = Motion::joint(g, x, one);
        let u = apply(g, &inertia[i], &s);
        let d = s.dot(g, &u);
        let armature = model.joints()[i].drive.armature;
        let arm = g.c(armature);
        let d = g.add(d, arm);
        let dinv = g.div(one, d);
        let sp = s.dot(g, &bias[i]);
        let ui = g.sub(torque[i], sp);
        if i > 0 {
            let k = u.scale(g, dinv);
            let mut ia = project_out(g, &inertia[i], &u, &k);
            if armature == 0.0 {
                annihilate(g, x, &mut ia);
            }
            // pᵃ = pᴬ + Iᵃ c + U u / D
            let ic = apply(g, &ia, &moving[i].coriolis);
            let ku = k.scale(g, ui);
            let pa = bias[i].add(g, &ic);
            let pa = pa.add(g, &ku);
            let moved = to_parent(g, x, &ia);
            let parent = &inertia[i - 1];
            inertia[i - 1] = Articulated {
                a: m3_add(g, &parent.a, &moved.a),
                b: m3_add(g, &parent.b, &moved.b),
                c: m3_add(g, &parent.c, &moved.c),
            };
            let pf = pa.in_parent(g, x);
            bias[i - 1] = bias[i - 1].add(g, &pf);
        }
        out.push(Projected {
            u,
            dinv,
            torque: ui,
        });
    }
    out.reverse();
    out
}

/// Pass 3, outward: the accelerations, from the base's upward acceleration against gravity.
fn accelerations(
    g: &mut Graph,
    model: &Model,
    links: &[LinkTransform],
    moving: &[Moving],
    projected: &[Projected],
) -> Vec<Id> {
    let zero = g.zero();
    let up = model.gravity().map(|x| -x);
    let mut acc = Motion {
        w: [zero; 3],
        v: v3_const(g, &up),
    };
    links
        .iter()
        .zip(moving.iter().zip(projected))
        .map(|(x, (m, p))| {
            let ap = acc.in_child(g, x);
            let a = ap.add(g, &m.coriolis);
            let ua = a.dot(g, &p.u);
            let r = g.sub(p.torque, ua);
            let qdd = g.mul(r, p.dinv);
            let sa = Motion::joint(g, x, qdd);
            acc = a.add(g, &sa);
            qdd
        })
        .collect()
}
