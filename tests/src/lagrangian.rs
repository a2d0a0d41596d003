//! Inverse dynamics straight from the Lagrangian, by finite differences: a third
//! implementation, sharing nothing with the symbolic expansion or the numeric Newton–Euler but
//! the validated model.
//!
//! L(q, q̇) = T − V with T = Σᵢ ½ mᵢ |v_cᵢ|² + ½ ωᵢᵀ Iᵢ ωᵢ + ½ armatureᵢ q̇ᵢ² (the drives'
//! rotors) and V = −Σᵢ mᵢ gᵀ cᵢ, where the centre of
//! mass velocity and the angular velocity of each body come from the product rule applied to
//! the chain of poses (no Jacobians, no spatial algebra), ∂L/∂q̇ exactly by polarization of the
//! quadratic T, and τ = d/dt ∂L/∂q̇ − ∂L/∂q by central differences with steps of 1e-5. The
//! result agrees with exact dynamics to about 1e-10 relative: enough to catch any wrong term,
//! by a route independent of the other two implementations.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use symdyn_model::{JointKind, Model};

/// Rotation, centre of mass, and their time derivatives along q̇ for every body, by
/// differentiating the chain product `T_0i = T_0(i-1) · origin_i · motion(axis_i, q_i)` with
/// the product rule (d/dq Rot(a, q) = [a]× Rot(a, q)).
struct Motion {
    rot: Matrix3<f64>,
    rot_dot: Matrix3<f64>,
    com: Vector3<f64>,
    com_dot: Vector3<f64>,
}

fn motions(model: &Model, q: &[f64], qd: &[f64]) -> Vec<Motion> {
    let (mut rot, mut rot_dot) = (Matrix3::identity(), Matrix3::zeros());
    let (mut pos, mut pos_dot) = (Vector3::zeros(), Vector3::zeros());
    let mut out = Vec::with_capacity(q.len());
    for ((j, &qi), &vi) in model.joints().iter().zip(q).zip(qd) {
        pos += rot * j.origin.translation;
        pos_dot += rot_dot * j.origin.translation;
        rot_dot *= j.origin.rotation;
        rot *= j.origin.rotation;
        match j.kind {
            JointKind::Revolute => {
                let r = Rotation3::from_axis_angle(&Unit::new_normalize(j.axis), qi).into_inner();
                let dr = j.axis.cross_matrix() * r * vi;
                rot_dot = rot_dot * r + rot * dr;
                rot *= r;
            }
            JointKind::Prismatic => {
                pos_dot += rot_dot * j.axis * qi + rot * j.axis * vi;
                pos += rot * j.axis * qi;
            }
        }
        out.push(Motion {
            rot,
            rot_dot,
            com: pos + rot * j.body.com,
            com_dot: pos_dot + rot_dot * j.body.com,
        });
    }
    out
}

fn axpy(a: f64, x: &[f64], y: &[f64]) -> Vec<f64> {
    x.iter().zip(y).map(|(x, y)| y + a * x).collect()
}

/// Kinetic and potential energy at (q, q̇).
fn energies(model: &Model, q: &[f64], qd: &[f64]) -> (f64, f64) {
    let g = model.gravity();
    let (mut t, mut v) = (0.0, 0.0);
    for ((j, m), rate) in model.joints().iter().zip(motions(model, q, qd)).zip(qd) {
        let b = &j.body;
        // ω× = Ṙ Rᵀ.
        let w = m.rot_dot * m.rot.transpose();
        let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        let inertia = m.rot * b.inertia * m.rot.transpose();
        t += 0.5 * b.mass * m.com_dot.norm_squared() + 0.5 * omega.dot(&(inertia * omega));
        v -= b.mass * g.dot(&m.com);
        // The drive's rotor, spinning at the joint rate times the gear ratio: ½ armature q̇².
        t += 0.5 * j.drive.armature * rate * rate;
    }
    (t, v)
}

/// L(q, q̇) = T − V.
pub fn lagrangian(model: &Model, q: &[f64], qd: &[f64]) -> f64 {
    let (t, v) = energies(model, q, qd);
    t - v
}

/// ∂L/∂q̇ = ∂T/∂q̇, exactly: T is a quadratic form in q̇, so its polarization
/// (T(q̇ + eᵢ) − T(q̇ − eᵢ)) / 2 is (M q̇)ᵢ with no truncation error.
fn momentum(model: &Model, q: &[f64], qd: &[f64]) -> Vec<f64> {
    (0..q.len())
        .map(|i| {
            let mut a = qd.to_vec();
            let mut b = qd.to_vec();
            a[i] += 1.0;
            b[i] -= 1.0;
            (energies(model, q, &a).0 - energies(model, q, &b).0) / 2.0
        })
        .collect()
}

/// τ = d/dt ∂L/∂q̇ − ∂L/∂q at (q, q̇, q̈).
pub fn inverse_dynamics(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let n = q.len();
    let (h, dt) = (1e-5, 1e-5);
    // d/dt along the trajectory through (q, q̇) with acceleration q̈.
    let fwd = momentum(model, &axpy(dt, qd, q), &axpy(dt, qdd, qd));
    let back = momentum(model, &axpy(-dt, qd, q), &axpy(-dt, qdd, qd));
    (0..n)
        .map(|i| {
            let mut a = q.to_vec();
            let mut b = q.to_vec();
            a[i] += h;
            b[i] -= h;
            let dl_dq = (lagrangian(model, &a, qd) - lagrangian(model, &b, qd)) / (2.0 * h);
            (fwd[i] - back[i]) / (2.0 * dt) - dl_dq
        })
        .collect()
}
