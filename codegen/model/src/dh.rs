//! Denavit–Hartenberg tables, in the standard (distal) and modified (Craig, proximal) conventions,
//! reduced to the canonical joint chain.

use nalgebra::Vector3;

use super::{Drive, Frame, Inertial, Joint, JointKind, Limits};

/// Which Denavit–Hartenberg convention a table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhConvention {
    /// Standard (distal) DH: `T_(i-1),i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)`; joint i moves about
    /// z_(i-1) and frame i sits at the distal end of link i.
    Standard,
    /// Modified (Craig, proximal) DH: `T_(i-1),i = Rx(α_(i-1)) Tx(a_(i-1)) Rz(θ_i) Tz(d_i)`; row i
    /// carries `a_(i-1)` and `α_(i-1)`, and joint i moves about z_i.
    Modified,
}

/// One row of a DH table with the inertial parameters of the link, which are given in DH frame i
/// in both conventions.
#[derive(Debug, Clone, PartialEq)]
pub struct DhLink {
    /// Joint name.
    pub joint: String,
    /// Revolute (θ = q + θ_offset) or prismatic (d = q + d).
    pub kind: JointKind,
    /// Link length a (m); `a_(i-1)` in the modified convention.
    pub a: f64,
    /// Link offset d (m); for a prismatic joint the offset at q = 0.
    pub d: f64,
    /// Link twist α (rad); `α_(i-1)` in the modified convention.
    pub alpha: f64,
    /// Joint angle offset θ_offset (rad); for a prismatic joint the fixed θ.
    pub theta_offset: f64,
    /// Inertial parameters in DH frame i.
    pub body: Inertial,
    /// Joint limits (infinite where the table gives none).
    pub limits: Limits,
    /// Armature and friction of the joint's drive.
    pub drive: Drive,
}

/// The constant transform after the motion of a standard-DH joint, `Tz(d) Tx(a) Rx(α)`
/// (`Tx(a) Rx(α)` for prismatic joints, whose d is before the motion).
fn standard_post(kind: JointKind, a: f64, d: f64, alpha: f64) -> Frame {
    let d = if kind == JointKind::Revolute { d } else { 0.0 };
    Frame::translation(0.0, 0.0, d)
        .then(&Frame::translation(a, 0.0, 0.0))
        .then(&Frame::rot_x(alpha))
        .snapped()
}

/// The tool frame of a DH table: DH frame n seen from the last body frame. In the standard
/// convention the body frame of joint n is the frame right after its motion, so the tool is
/// the last row's `Tz(d) Tx(a) Rx(α)`; in the modified convention DH frame n is the last body
/// frame.
pub fn dh_tool(convention: DhConvention, links: &[DhLink]) -> Frame {
    match (convention, links.last()) {
        (DhConvention::Standard, Some(l)) => standard_post(l.kind, l.a, l.d, l.alpha),
        _ => Frame::identity(),
    }
}

/// Converts a DH table into canonical joints (joint frame axis = z).
///
/// In the standard convention the constant part after the joint motion, `Tz(d) Tx(a) Rx(α)`
/// (`Tx(a) Rx(α)` for prismatic joints), is moved into the next joint's origin, and the link's
/// inertial parameters are re-expressed in the frame just after the motion.
pub fn dh_to_joints(convention: DhConvention, links: &[DhLink]) -> Vec<Joint> {
    let z = Vector3::z();
    let mut joints = Vec::with_capacity(links.len());
    let mut pending = Frame::identity(); // standard DH: constant transform left over from link i-1
    for l in links {
        let (origin, post) = match convention {
            DhConvention::Standard => {
                let (before, after) = match l.kind {
                    // Rz(θoff + q) Tz(d) Tx(a) Rx(α): Rz(θoff) before the motion.
                    JointKind::Revolute => (
                        Frame::rot_z(l.theta_offset),
                        Frame::translation(0.0, 0.0, l.d)
                            .then(&Frame::translation(l.a, 0.0, 0.0))
                            .then(&Frame::rot_x(l.alpha)),
                    ),
                    // Rz(θ) Tz(d + q) Tx(a) Rx(α): Rz(θ) Tz(d) before the motion Tz(q).
                    JointKind::Prismatic => (
                        Frame::rot_z(l.theta_offset).then(&Frame::translation(0.0, 0.0, l.d)),
                        Frame::translation(l.a, 0.0, 0.0).then(&Frame::rot_x(l.alpha)),
                    ),
                };
                (pending.then(&before).snapped(), after.snapped())
            }
            DhConvention::Modified => {
                let before = Frame::rot_x(l.alpha)
                    .then(&Frame::translation(l.a, 0.0, 0.0))
                    .then(&Frame::rot_z(l.theta_offset))
                    .then(&Frame::translation(0.0, 0.0, l.d));
                (before.snapped(), Frame::identity())
            }
        };
        pending = post;
        joints.push(Joint {
            name: l.joint.clone(),
            kind: l.kind,
            origin,
            axis: z,
            body: l.body.transformed(&post),
            limits: l.limits,
            drive: l.drive,
        });
    }
    joints
}
