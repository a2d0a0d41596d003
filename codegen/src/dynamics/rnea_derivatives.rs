//! ∂τ/∂q and ∂τ/∂q̇ by the analytic derivatives of the recursive Newton–Euler algorithm
//! (Carpentier & Mansard, RSS 2018), expanded on the graph: O(n) spatial quantities per joint
//! and one or two dot products per pair of joints, where differentiating the Newton–Euler
//! graph by each qⱼ re-runs the recursion outboard of j.
//!
//! Everything is in one frame about its origin (`spatial.rs`; which frame is free, see
//! [`rnea_derivatives`]). With `Sⱼ` joint j's motion
//! subspace, `vⱼ`, `aⱼ` body j's velocity and acceleration (gravity as an upward base
//! acceleration) and `ψ̇ⱼ = vⱼ₋₁ × Sⱼ`, `ψ̈ⱼ = aⱼ₋₁ × Sⱼ + vⱼ₋₁ × ψ̇ⱼ`, a change of qⱼ turns the
//! bodies k ≥ j about Sⱼ and so
//!
//! - `∂vₖ/∂qⱼ = Sⱼ × vₖ + ψ̇ⱼ`, `∂aₖ/∂qⱼ = Sⱼ × aₖ + ψ̇ⱼ × vₖ + ψ̈ⱼ`, `∂Iₖ/∂qⱼ = Sⱼ ×* Iₖ − Iₖ Sⱼ ×`;
//! - `∂fₖ/∂qⱼ = Sⱼ ×* fₖ + Iₖ ψ̈ⱼ + Bₖ ψ̇ⱼ` for `fₖ = Iₖ aₖ + vₖ ×* hₖ`, with
//!   `Bₖ x = İₖ x + x ×* hₖ` (`hₖ = Iₖ vₖ` the momentum, `İₖ` the inertia's rate);
//! - `∂vₖ/∂q̇ⱼ = Sⱼ`, `∂aₖ/∂q̇ⱼ = 2ψ̇ⱼ + Sⱼ × vₖ`, so `∂fₖ/∂q̇ⱼ = 2 Iₖ ψ̇ⱼ + Bₖ Sⱼ`.
//!
//! Summed over the composite `Cᵢ` of the bodies i..n (plain sums in one frame) and
//! projected by `τᵢ = Sᵢ · f_Cᵢ`, whose `∂Sᵢ/∂qⱼ = Sⱼ × Sᵢ` (j ≤ i) cancels the `Sⱼ ×* f` term:
//!
//! | entry | j ≤ i | j > i |
//! |---|---|---|
//! | `∂τᵢ/∂qⱼ` | `Yᵢ · ψ̈ⱼ + Zᵢ · ψ̇ⱼ` | `Sᵢ · (Sⱼ ×* f_Cⱼ + I_Cⱼ ψ̈ⱼ + B_Cⱼ ψ̇ⱼ)` |
//! | `∂τᵢ/∂q̇ⱼ` | `2 Yᵢ · ψ̇ⱼ + Zᵢ · Sⱼ` | `Sᵢ · (2 I_Cⱼ ψ̇ⱼ + B_Cⱼ Sⱼ)` |
//!
//! with `Yᵢ = I_Cᵢ Sᵢ` and `Zᵢ = B_Cᵢᵀ Sᵢ = İ_Cᵢ Sᵢ − Sᵢ ×* h_Cᵢ` (the transposes put each
//! pair's work in a dot product). The symbolic derivative of the Newton–Euler graph
//! (`derivatives::symbolic_jacobians`) is the test oracle.

use crate::expr::{Graph, Id};
use crate::model::{JointKind, Model};

use super::kinematics::LinkTransform;
use super::mass::{SpatialInertia, to_parent};
use super::spatial::{
    Force, InertiaRate, Motion, add_inertia, add_rate, inertia_rate, inertia_times, rate_times,
};
use super::sym::{M3, V3, m3_mul, m3_mul_v3, v3_add, v3_const, v3_cross};

/// `∂τ/∂q` and `∂τ/∂q̇` of the chain, row-major n×n (`i · n + j` is `∂τᵢ/∂xⱼ`).
#[derive(Debug, Clone)]
pub struct RneaDerivatives {
    /// `∂τᵢ/∂qⱼ`.
    pub dtau_dq: Vec<Id>,
    /// `∂τᵢ/∂q̇ⱼ`.
    pub dtau_dqd: Vec<Id>,
}

/// One joint's quantities of the forward pass, all in one frame.
struct Joint {
    /// Motion subspace Sⱼ.
    s: Motion,
    /// `ψ̇ⱼ = vⱼ₋₁ × Sⱼ` (the rate of Sⱼ).
    psi_d: Motion,
    /// `ψ̈ⱼ = aⱼ₋₁ × Sⱼ + vⱼ₋₁ × ψ̇ⱼ`.
    psi_dd: Motion,
}

/// What the bodies i..n make together (the backward pass's sums).
struct CompositeBody {
    inertia: SpatialInertia,
    rate: InertiaRate,
    momentum: Force,
    force: Force,
}

/// What the Newton–Euler recursion of a chain is built from: its joint transforms, the
/// bodies' own inertias (about each body origin), and the joint rates and accelerations.
#[derive(Debug, Clone, Copy)]
pub struct ChainState<'a> {
    /// The chain (its gravity).
    pub chain: &'a Model,
    /// Each body's pose in its parent's frame.
    pub links: &'a [LinkTransform],
    /// Each body's own inertia about its origin.
    pub own: &'a [SpatialInertia],
    /// Joint rates.
    pub qd: &'a [Id],
    /// Joint accelerations.
    pub qdd: &'a [Id],
}

/// The analytic derivatives, every quantity expressed in body `frame`'s coordinates.
///
/// The dot products are the same in any frame, a moving one included (each entry is a scalar
/// the frame's choice does not change), so the frame is free: the one whose poses fold to the
/// fewest operations. Body 0's makes S₀ and body 0's inertia constant and drops q₀ from every
/// other pose; body 1's also shortens the poses of the bodies beyond it.
///
/// A `frame` past the tip is the tip's.
pub fn rnea_derivatives(g: &mut Graph, at: &ChainState, frame: usize) -> RneaDerivatives {
    let n = at.links.len();
    debug_assert!(n > 0, "a model has at least one joint");
    let (joints, bodies) = forward_pass(g, at, frame.min(n - 1));
    let composites = backward_pass(g, bodies);
    let zero = g.zero();
    let mut dq = vec![zero; n * n];
    let mut dqd = vec![zero; n * n];
    for i in 0..n {
        let c = &composites[i];
        let s = &joints[i].s;
        let y = inertia_times(g, &c.inertia, s);
        let z = rate_times(g, &c.rate, s);
        let sh = s.cross_force(g, &c.momentum);
        let z = z.sub(g, &sh);
        // j ≤ i: the pair's work is in Yᵢ and Zᵢ.
        for (j, jt) in joints.iter().enumerate().take(i + 1) {
            let a = jt.psi_dd.dot(g, &y);
            let b = jt.psi_d.dot(g, &z);
            dq[i * n + j] = g.add(a, b);
            let a = jt.psi_d.dot(g, &y);
            let two = g.c(2.0);
            let a2 = g.mul(two, a);
            let b = jt.s.dot(g, &z);
            dqd[i * n + j] = g.add(a2, b);
        }
        // j = i > k: the joints inboard of i see Sₖ · (what moving joint i does to f_Cᵢ).
        let jt = &joints[i];
        let by_q = {
            let sf = jt.s.cross_force(g, &c.force);
            let ipsi = inertia_times(g, &c.inertia, &jt.psi_dd);
            let bpsi = composite_b(g, c, &jt.psi_d);
            let t = sf.add(g, &ipsi);
            t.add(g, &bpsi)
        };
        let by_qd = {
            let ipsi = inertia_times(g, &c.inertia, &jt.psi_d);
            let two = g.c(2.0);
            let ipsi2 = ipsi.scale(g, two);
            let bs = composite_b(g, c, &jt.s);
            ipsi2.add(g, &bs)
        };
        for k in 0..i {
            let sk = &joints[k].s;
            dq[k * n + i] = sk.dot(g, &by_q);
            dqd[k * n + i] = sk.dot(g, &by_qd);
        }
    }
    RneaDerivatives {
        dtau_dq: dq,
        dtau_dqd: dqd,
    }
}

/// `B_C x = İ_C x + x ×* h_C`.
fn composite_b(g: &mut Graph, c: &CompositeBody, x: &Motion) -> Force {
    let ix = rate_times(g, &c.rate, x);
    let xh = x.cross_force(g, &c.momentum);
    ix.add(g, &xh)
}

/// The forward sweep in body `frame`'s coordinates: each joint's `Sⱼ`, `ψ̇ⱼ` and `ψ̈ⱼ`, and each
/// body's share of the backward pass's sums (inertia, its rate, momentum and
/// `fₖ = Iₖ aₖ + vₖ ×* hₖ`, which is `Iₖ aₖ + İₖ vₖ`).
fn forward_pass(g: &mut Graph, at: &ChainState, frame: usize) -> (Vec<Joint>, Vec<CompositeBody>) {
    let ChainState {
        chain,
        links,
        own,
        qd,
        qdd,
    } = *at;
    let zero = g.zero();
    let z3 = [zero; 3];
    let (poses, base) = poses_in(g, links, frame);
    let mut vel = Motion::zero(g);
    let up = chain.gravity().map(|x| -x);
    let up = v3_const(g, &up);
    let mut acc = Motion {
        w: z3,
        v: m3_mul_v3(g, &base.0, &up),
    };
    let mut joints = Vec::with_capacity(links.len());
    let mut bodies = Vec::with_capacity(links.len());
    for (k, x) in links.iter().enumerate() {
        let (r, p) = poses[k];
        let axis = m3_mul_v3(g, &r, &x.axis);
        let s = match x.kind {
            JointKind::Revolute => Motion {
                w: axis,
                v: v3_cross(g, &p, &axis),
            },
            JointKind::Prismatic => Motion { w: z3, v: axis },
        };
        let psi_d = vel.cross(g, &s);
        let a_s = acc.cross(g, &s);
        let v_psi = vel.cross(g, &psi_d);
        let psi_dd = a_s.add(g, &v_psi);
        let sqd = s.scale(g, qd[k]);
        let sqdd = s.scale(g, qdd[k]);
        let pqd = psi_d.scale(g, qd[k]);
        vel = vel.add(g, &sqd);
        acc = acc.add(g, &sqdd).add(g, &pqd);
        let world = LinkTransform {
            rot: r,
            pos: p,
            axis,
            kind: x.kind,
        };
        let inertia = to_parent(g, &world, &own[k]);
        let rate = inertia_rate(g, &inertia, &vel);
        let momentum = inertia_times(g, &inertia, &vel);
        let ia = inertia_times(g, &inertia, &acc);
        let iv = vel.cross_force(g, &momentum);
        let force = ia.add(g, &iv);
        joints.push(Joint { s, psi_d, psi_dd });
        bodies.push(CompositeBody {
            inertia,
            rate,
            momentum,
            force,
        });
    }
    (joints, bodies)
}

/// The composites i..n, from the tip: plain sums in one frame.
fn backward_pass(g: &mut Graph, mut bodies: Vec<CompositeBody>) -> Vec<CompositeBody> {
    for i in (1..bodies.len()).rev() {
        let (inner, outer) = bodies.split_at_mut(i);
        let (c, o) = (&mut inner[i - 1], &outer[0]);
        c.inertia = add_inertia(g, &c.inertia, &o.inertia);
        c.rate = add_rate(g, &c.rate, &o.rate);
        c.momentum = c.momentum.add(g, &o.momentum);
        c.force = c.force.add(g, &o.force);
    }
    bodies
}

/// The pose `(R, p)` (`x_frame = R x + p`) of every body, and of the base, in body `frame`'s
/// coordinates.
fn poses_in(g: &mut Graph, links: &[LinkTransform], frame: usize) -> (Vec<(M3, V3)>, (M3, V3)) {
    let (one, zero) = (g.one(), g.zero());
    let eye: M3 = std::array::from_fn(|i| std::array::from_fn(|j| if i == j { one } else { zero }));
    let mut poses = vec![(eye, [zero; 3]); links.len()];
    for k in frame + 1..links.len() {
        let (r0, p0) = poses[k - 1];
        let moved = m3_mul_v3(g, &r0, &links[k].pos);
        poses[k] = (m3_mul(g, &r0, &links[k].rot), v3_add(g, &p0, &moved));
    }
    // Inboard: x_k = rot x_{k+1} + pos, so R_k = R_{k+1} rotᵀ and p_k = p_{k+1} − R_k pos.
    let inboard = |g: &mut Graph, (r1, p1): (M3, V3), x: &LinkTransform| {
        let rt: M3 = std::array::from_fn(|i| std::array::from_fn(|j| x.rot[j][i]));
        let r = m3_mul(g, &r1, &rt);
        let moved = m3_mul_v3(g, &r, &x.pos);
        (r, std::array::from_fn(|i| g.sub(p1[i], moved[i])))
    };
    for k in (0..frame).rev() {
        poses[k] = inboard(g, poses[k + 1], &links[k + 1]);
    }
    let base = inboard(g, poses[0], &links[0]);
    (poses, base)
}
