//! Spatial vectors and inertias: the algebra of the recursive passes (`bias.rs` and `aba.rs`,
//! in body coordinates, carried between bodies by the joint transforms; `rnea_derivatives.rs`,
//! everything in one frame). Motions are `(ω, v)` with `v` the velocity of the body point at
//! the frame's origin; forces are `(n, f)` with the moment `n` about the origin.
//!
//! In one frame every quantity of a body moves with it, so a joint's rotation acts on all of
//! them by one cross product, and composite quantities are plain sums (no transform between
//! bodies): what makes the analytic derivatives a few dot products per pair of joints.

use crate::expr::{Graph, Id};
use crate::model::JointKind;

use super::kinematics::LinkTransform;
use super::mass::SpatialInertia;
use super::sym::{M3, V3, m3_mul_v3, m3t_mul_v3, v3_add, v3_cross, v3_dot, v3_scale};

/// A spatial motion vector (angular, linear at the origin).
#[derive(Debug, Clone, Copy)]
pub struct Motion {
    /// Angular part ω.
    pub w: V3,
    /// Linear part: the velocity of the point at the origin.
    pub v: V3,
}

/// A spatial force (moment about the origin, force).
#[derive(Debug, Clone, Copy)]
pub struct Force {
    /// Moment about the origin.
    pub n: V3,
    /// Force.
    pub f: V3,
}

/// The time derivative of a rigid body's [`SpatialInertia`] as it moves (its mass is constant):
/// `İ = v ×* I − I v ×`, kept as the derivatives of the first moment and of the rotational
/// inertia about the origin.
#[derive(Debug, Clone, Copy)]
pub struct InertiaRate {
    /// `d(m c)/dt`.
    pub h: V3,
    /// `dĪ_O/dt` (symmetric; symmetric entries are the same node).
    pub inertia: M3,
}

impl Motion {
    /// The zero motion.
    pub fn zero(g: &mut Graph) -> Motion {
        let z = g.zero();
        Motion {
            w: [z; 3],
            v: [z; 3],
        }
    }

    /// The joint's motion subspace `S` scaled by `k` (body coordinates): `(k·axis, 0)` for a
    /// revolute joint, `(0, k·axis)` for a prismatic one.
    pub fn joint(g: &mut Graph, x: &LinkTransform, k: Id) -> Motion {
        let zero = g.zero();
        let s = v3_scale(g, k, &x.axis);
        match x.kind {
            JointKind::Revolute => Motion { w: s, v: [zero; 3] },
            JointKind::Prismatic => Motion { w: [zero; 3], v: s },
        }
    }

    /// The motion in the child body's coordinates, from its parent's: `(Rᵀ ω, Rᵀ (v − p × ω))`
    /// for the joint transform `x` (rotation `R`, origin `p` in the parent).
    pub fn in_child(&self, g: &mut Graph, x: &LinkTransform) -> Motion {
        let pw = v3_cross(g, &x.pos, &self.w);
        let d: V3 = std::array::from_fn(|i| g.sub(self.v[i], pw[i]));
        Motion {
            w: m3t_mul_v3(g, &x.rot, &self.w),
            v: m3t_mul_v3(g, &x.rot, &d),
        }
    }

    /// `self + b`.
    pub fn add(&self, g: &mut Graph, b: &Motion) -> Motion {
        Motion {
            w: v3_add(g, &self.w, &b.w),
            v: v3_add(g, &self.v, &b.v),
        }
    }

    /// `k · self`.
    pub fn scale(&self, g: &mut Graph, k: Id) -> Motion {
        Motion {
            w: v3_scale(g, k, &self.w),
            v: v3_scale(g, k, &self.v),
        }
    }

    /// `self × b` (motion cross motion): `(ω × ω', ω × v' + v × ω')`.
    pub fn cross(&self, g: &mut Graph, b: &Motion) -> Motion {
        let ww = v3_cross(g, &self.w, &b.w);
        let wv = v3_cross(g, &self.w, &b.v);
        let vw = v3_cross(g, &self.v, &b.w);
        Motion {
            w: ww,
            v: v3_add(g, &wv, &vw),
        }
    }

    /// `self ×* f` (motion cross force): `(ω × n + v × f, ω × f)`.
    pub fn cross_force(&self, g: &mut Graph, f: &Force) -> Force {
        let wn = v3_cross(g, &self.w, &f.n);
        let vf = v3_cross(g, &self.v, &f.f);
        Force {
            n: v3_add(g, &wn, &vf),
            f: v3_cross(g, &self.w, &f.f),
        }
    }

    /// The power pairing `self · f = ω · n + v · f` (frame-independent).
    pub fn dot(&self, g: &mut Graph, f: &Force) -> Id {
        let a = v3_dot(g, &self.w, &f.n);
        let b = v3_dot(g, &self.v, &f.f);
        g.add(a, b)
    }
}

impl Force {
    /// The force in the parent's coordinates, from the child body's: `f′ = R f`,
    /// `n′ = R n + p × f′` for the joint transform `x`.
    pub fn in_parent(&self, g: &mut Graph, x: &LinkTransform) -> Force {
        let f = m3_mul_v3(g, &x.rot, &self.f);
        let rn = m3_mul_v3(g, &x.rot, &self.n);
        let pf = v3_cross(g, &x.pos, &f);
        Force {
            n: v3_add(g, &rn, &pf),
            f,
        }
    }

    /// `self + b`.
    pub fn add(&self, g: &mut Graph, b: &Force) -> Force {
        Force {
            n: v3_add(g, &self.n, &b.n),
            f: v3_add(g, &self.f, &b.f),
        }
    }

    /// `self − b`.
    pub fn sub(&self, g: &mut Graph, b: &Force) -> Force {
        Force {
            n: std::array::from_fn(|i| g.sub(self.n[i], b.n[i])),
            f: std::array::from_fn(|i| g.sub(self.f[i], b.f[i])),
        }
    }

    /// `k · self`.
    pub fn scale(&self, g: &mut Graph, k: Id) -> Force {
        Force {
            n: v3_scale(g, k, &self.n),
            f: v3_scale(g, k, &self.f),
        }
    }
}

/// `I m = (Ī ω + h × v, m v − h × ω)`.
pub fn inertia_times(g: &mut Graph, b: &SpatialInertia, m: &Motion) -> Force {
    let iw = m3_mul_v3(g, &b.inertia, &m.w);
    let hv = v3_cross(g, &b.h, &m.v);
    let mv = v3_scale(g, b.mass, &m.v);
    let hw = v3_cross(g, &b.h, &m.w);
    Force {
        n: v3_add(g, &iw, &hv),
        f: std::array::from_fn(|i| g.sub(mv[i], hw[i])),
    }
}

/// `İ m = (dĪ/dt ω + ḣ × v, −ḣ × ω)` (the mass does not change).
pub fn rate_times(g: &mut Graph, r: &InertiaRate, m: &Motion) -> Force {
    let iw = m3_mul_v3(g, &r.inertia, &m.w);
    let hv = v3_cross(g, &r.h, &m.v);
    let wh = v3_cross(g, &m.w, &r.h);
    Force {
        n: v3_add(g, &iw, &hv),
        f: wh,
    }
}

/// The rate of a body's inertia moving with velocity `vel`: `ḣ = ω × h + m v` and
/// `dĪ/dt = [ω]× Ī − Ī [ω]× + 2 (h · v) 1 − v hᵀ − h vᵀ` (the rotation of Ī about the origin
/// plus the parallel-axis term's change as the centre of mass moves with `v`).
pub fn inertia_rate(g: &mut Graph, b: &SpatialInertia, vel: &Motion) -> InertiaRate {
    let (w, v) = (&vel.w, &vel.v);
    let wh = v3_cross(g, w, &b.h);
    let mv = v3_scale(g, b.mass, v);
    let h = v3_add(g, &wh, &mv);
    // A = [ω]× Ī: column c is ω × (column c of Ī); dĪ/dt = A + Aᵀ.
    let cols: [V3; 3] = std::array::from_fn(|c| {
        let col = [b.inertia[0][c], b.inertia[1][c], b.inertia[2][c]];
        v3_cross(g, w, &col)
    });
    let hv = v3_dot(g, &b.h, v);
    let two = g.c(2.0);
    let hv2 = g.mul(two, hv);
    let zero = g.zero();
    let mut inertia = [[zero; 3]; 3];
    for i in 0..3 {
        for j in i..3 {
            let a = g.add(cols[j][i], cols[i][j]);
            let vh = g.mul(v[i], b.h[j]);
            let hv_ = g.mul(b.h[i], v[j]);
            let t = g.add(vh, hv_);
            let mut e = g.sub(a, t);
            if i == j {
                e = g.add(e, hv2);
            }
            inertia[i][j] = e;
            inertia[j][i] = e;
        }
    }
    InertiaRate { h, inertia }
}

/// `a + b` of two inertias (a composite body).
pub fn add_inertia(g: &mut Graph, a: &SpatialInertia, b: &SpatialInertia) -> SpatialInertia {
    SpatialInertia {
        mass: g.add(a.mass, b.mass),
        h: v3_add(g, &a.h, &b.h),
        inertia: std::array::from_fn(|i| {
            std::array::from_fn(|j| g.add(a.inertia[i][j], b.inertia[i][j]))
        }),
    }
}

/// `a + b` of two inertia rates.
pub fn add_rate(g: &mut Graph, a: &InertiaRate, b: &InertiaRate) -> InertiaRate {
    InertiaRate {
        h: v3_add(g, &a.h, &b.h),
        inertia: std::array::from_fn(|i| {
            std::array::from_fn(|j| g.add(a.inertia[i][j], b.inertia[i][j]))
        }),
    }
}
