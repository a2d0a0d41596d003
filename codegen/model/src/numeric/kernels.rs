//! The recursions every numeric algorithm shares: forward kinematics of the bodies, the
//! Newton–Euler passes, joint twists and the composite-rigid-body algorithm.

use super::*;

/// Forward kinematics: poses, axes, centres of mass and inertias of every body in the base
/// frame, from `T_0i = T_0(i-1) · origin_i · motion(axis_i, q_i)`.
pub(super) fn kinematics(model: &Model, b: &mut Bodies, q: &[f64]) {
    let mut rot = Matrix3::identity();
    let mut pos = Vector3::zeros();
    for (i, j) in model.joints().iter().enumerate() {
        pos += rot * j.origin.translation;
        rot *= j.origin.rotation;
        match j.kind {
            JointKind::Revolute => {
                // The model guarantees a unit axis.
                rot *= Rotation3::from_axis_angle(&Unit::new_unchecked(j.axis), q[i]).into_inner();
            }
            JointKind::Prismatic => pos += rot * j.axis * q[i],
        }
        b.rot[i] = rot;
        b.pos[i] = pos;
        b.axis[i] = rot * j.axis;
        b.com[i] = pos + rot * j.body.com;
        b.inertia[i] = rot * j.body.inertia * rot.transpose();
    }
}

/// Newton–Euler recursions on the kinematics in `b`: τ for joint rates `qd` and accelerations
/// `qdd` (`None` for zero) under gravity `g`.
///
/// Gravity enters as an upward acceleration of the base, so the Newton forces include it and
/// no body needs a separate weight term.
pub(super) fn newton_euler(
    model: &Model,
    b: &mut Bodies,
    qd: Option<&[f64]>,
    qdd: Option<&[f64]>,
    g: Vector3<f64>,
    tau: &mut [f64],
) {
    let joints = model.joints();
    let n = joints.len();
    // Angular velocity and acceleration of the previous body, linear acceleration of its origin.
    let mut w = Vector3::zeros();
    let mut wd = Vector3::zeros();
    let mut a = -g;
    let mut prev = Vector3::zeros();
    for (i, joint) in joints.iter().enumerate() {
        let rate = qd.map_or(0.0, |v| v[i]);
        let accel = qdd.map_or(0.0, |v| v[i]);
        let s = b.axis[i];
        let r = b.pos[i] - prev;
        // Acceleration of the point of the parent body that coincides with this origin.
        a += wd.cross(&r) + w.cross(&w.cross(&r));
        match joint.kind {
            JointKind::Revolute => {
                // The axis turns with the parent: d/dt s = ω_parent × s.
                wd += s * accel + w.cross(&s) * rate;
                w += s * rate;
            }
            JointKind::Prismatic => {
                // Sliding inside the turning parent adds the Coriolis term 2 ω × v_rel.
                a += w.cross(&s) * (2.0 * rate) + s * accel;
            }
        }
        prev = b.pos[i];
        let rc = b.com[i] - b.pos[i];
        let ac = a + wd.cross(&rc) + w.cross(&w.cross(&rc));
        let inertia = b.inertia[i];
        b.force[i] = ac * joint.body.mass;
        b.moment[i] = inertia * wd + w.cross(&(inertia * w));
    }
    // Force and moment (about body i's origin) transmitted through joint i from the parent.
    let mut f = Vector3::zeros();
    let mut nm = Vector3::zeros();
    let mut next = Vector3::zeros(); // origin of body i + 1, where `nm` is taken
    for i in (0..n).rev() {
        let p = b.pos[i];
        nm += (next - p).cross(&f) + b.moment[i] + (b.com[i] - p).cross(&b.force[i]);
        f += b.force[i];
        next = p;
        let rigid = match joints[i].kind {
            JointKind::Revolute => b.axis[i].dot(&nm),
            JointKind::Prismatic => b.axis[i].dot(&f),
        };
        // The rotor's reflected inertia (armature) is driven through the gears, not by the link.
        tau[i] = rigid + joints[i].drive.armature * qdd.map_or(0.0, |v| v[i]);
    }
}

/// The unit-rate twist of joint i in Plücker coordinates at the base origin: angular velocity
/// and the velocity of the (body-fixed) point at the base origin.
pub(super) fn joint_twist(
    kind: JointKind,
    axis: Vector3<f64>,
    origin: Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    match kind {
        JointKind::Revolute => (axis, origin.cross(&axis)),
        JointKind::Prismatic => (Vector3::zeros(), axis),
    }
}

/// Composite-rigid-body algorithm on the kinematics in `b`, into row-major `m`.
///
/// The composite of bodies i..n is accumulated about the base origin (mass, first moment h,
/// rotational inertia J about the origin), so adding a body is a plain sum with no frame
/// shifts. Column i of M is the wrench that accelerates that composite at joint i's unit rate,
/// projected on the twists of joints 0..=i.
pub(super) fn crba(model: &Model, b: &Bodies, m: &mut [f64]) {
    let joints = model.joints();
    let n = joints.len();
    let mut mass = 0.0;
    let mut h = Vector3::zeros();
    let mut jo = Matrix3::zeros();
    for i in (0..n).rev() {
        let mi = joints[i].body.mass;
        let c = b.com[i];
        mass += mi;
        h += c * mi;
        jo += b.inertia[i] + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * mi;
        let (w, v) = joint_twist(joints[i].kind, b.axis[i], b.pos[i]);
        // Rate of change of momentum for unit joint acceleration from rest.
        let f = v * mass + w.cross(&h);
        let torque = jo * w + h.cross(&v);
        for k in 0..=i {
            let (wk, vk) = joint_twist(joints[k].kind, b.axis[k], b.pos[k]);
            let mki = wk.dot(&torque) + vk.dot(&f);
            m[k * n + i] = mki;
            m[i * n + k] = mki;
        }
        m[i * n + i] += joints[i].drive.armature;
    }
}
