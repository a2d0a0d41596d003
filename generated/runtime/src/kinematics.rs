//! Forward kinematics and the tool Jacobian, for generated robots.

use crate::Robot;

/// A rigid pose as a homogeneous 4×4 matrix, row-major: `[R p; 0 0 0 1]` maps points from the
/// frame to the base frame (`x_base = R x + p`).
pub type Pose = [[f64; 4]; 4];

/// Poses and the geometric Jacobian of an N-joint serial arm.
///
/// A trait of its own, beside [`Robot`], because a hand-written `Robot` (a test arm, a scaled
/// plant) has no generic way to provide kinematics; every generated robot implements it.
///
/// Body frame i is the frame joint i moves (for DH robots, DH frame i); the tool frame is a
/// constant offset from the last body frame (identity for DH robots: DH frame n; for URDF
/// chains, the `tip_link` frame).
pub trait Kinematics<const N: usize>: Robot<N> {
    /// The tool frame's pose in the base frame.
    fn tool_pose(&self, q: &[f64; N]) -> Pose;
    /// Every body frame's pose in the base frame, base to tip.
    fn link_poses(&self, q: &[f64; N]) -> [Pose; N];
    /// Geometric Jacobian of the tool frame's origin, row-major 6×N: rows `vx vy vz ωx ωy ωz`,
    /// all in base-frame axes, the linear rows being the velocity of the tool origin (Pinocchio's
    /// LOCAL_WORLD_ALIGNED), so that `(v, ω) = J q̇`.
    fn tool_jacobian(&self, q: &[f64; N]) -> [[f64; N]; 6];
    /// [`Kinematics::tool_pose`] and [`Kinematics::tool_jacobian`] together; generated robots
    /// compute both in one pass (shared sines, cosines and rotations).
    fn tool_pose_jacobian(&self, q: &[f64; N]) -> (Pose, [[f64; N]; 6]) {
        (self.tool_pose(q), self.tool_jacobian(q))
    }
    /// The drift term `J̇(q, q̇) q̇` (the tool's classical acceleration at q̈ = 0), same rows.
    fn tool_jacobian_dot_qd(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; 6];
}

/// `[[f64; C]; R]` from the first `R · C` values of `flat`, row-major (reshapes generated
/// outputs; the bounds checks vanish once inlined at a call with a fixed-size array).
#[doc(hidden)]
#[inline]
pub fn reshape<const R: usize, const C: usize>(flat: &[f64]) -> [[f64; C]; R] {
    core::array::from_fn(|r| core::array::from_fn(|c| flat[r * C + c]))
}

/// `N` poses from `16 · N` row-major values.
#[doc(hidden)]
#[inline]
pub fn reshape_poses<const N: usize>(flat: &[f64]) -> [Pose; N] {
    core::array::from_fn(|k| reshape::<4, 4>(&flat[16 * k..16 * (k + 1)]))
}
