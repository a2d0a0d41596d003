//! The kinematics and derivative methods of [`crate::AnyRobot`] and of the benchmark runner,
//! for types implementing [`crate::Kinematics`] and [`crate::Derivatives`].

use crate::{Derivatives, Function, Kinematics, Robot};

/// One call of a kinematics or derivative `f` for the benchmark runner; the third state block
/// is τ for forward dynamics and q̈ for inverse dynamics.
#[inline]
pub(crate) fn run_one<const N: usize, R: Robot<N> + Kinematics<N> + Derivatives<N> + ?Sized>(
    r: &R,
    f: Function,
    q: &[f64; N],
    qd: &[f64; N],
    third: &[f64; N],
) -> f64 {
    use core::hint::black_box;
    match f {
        Function::ToolPose => black_box(r.tool_pose(q))[0][3],
        Function::ToolJacobian => black_box(r.tool_jacobian(q))[5][0],
        Function::ToolPoseJacobian => {
            let (pose, jacobian) = black_box(r.tool_pose_jacobian(q));
            pose[0][3] + jacobian[5][0]
        }
        Function::LinkPoses => black_box(r.link_poses(q))[N - 1][0][3],
        Function::ToolJacobianDotQd => black_box(r.tool_jacobian_dot_qd(q, qd))[0],
        Function::InverseDynamics => black_box(r.inverse_dynamics(q, qd, third))[0],
        Function::InverseDynamicsDerivatives => {
            black_box(r.inverse_dynamics_derivatives(q, qd, third)).dtau_dq[N - 1][0]
        }
        Function::ForwardDynamicsDerivatives => {
            black_box(r.forward_dynamics_derivatives(q, qd, third)).dqdd_dq[N - 1][0]
        }
        // The dynamics functions are run by `run_states` itself.
        _ => 0.0,
    }
}

/// Copies a row-major nested matrix into a flat slice of the same length.
#[doc(hidden)]
#[inline]
pub fn copy_rows<const R: usize, const C: usize>(m: &[[f64; C]; R], out: &mut [f64]) {
    for (chunk, row) in out.chunks_exact_mut(C).zip(m) {
        chunk.copy_from_slice(row);
    }
}

/// The [`crate::AnyRobot`] methods for kinematics and derivatives, inside `impl_any_robot!`.
#[doc(hidden)]
#[macro_export]
macro_rules! __impl_any_robot_derived {
    ($ty:ty, $n:expr) => {
        fn tool_pose_into(&self, q: &[f64], pose: &mut [f64]) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            $crate::__check_len("pose", pose, 16)?;
            $crate::__copy_rows(&<$ty as $crate::Kinematics<$n>>::tool_pose(self, q), pose);
            Ok(())
        }
        fn link_poses_into(&self, q: &[f64], poses: &mut [f64]) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            $crate::__check_len("poses", poses, 16 * $n)?;
            let p = <$ty as $crate::Kinematics<$n>>::link_poses(self, q);
            for (out, pose) in poses.chunks_exact_mut(16).zip(&p) {
                $crate::__copy_rows(pose, out);
            }
            Ok(())
        }
        fn tool_jacobian_into(
            &self,
            q: &[f64],
            jacobian: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            $crate::__check_len("jacobian", jacobian, 6 * $n)?;
            $crate::__copy_rows(
                &<$ty as $crate::Kinematics<$n>>::tool_jacobian(self, q),
                jacobian,
            );
            Ok(())
        }
        fn tool_jacobian_dot_qd_into(
            &self,
            q: &[f64],
            qd: &[f64],
            out: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            let qd = $crate::__as_array::<$n>("qd", qd)?;
            $crate::__check_len("out", out, 6)?;
            out.copy_from_slice(&<$ty as $crate::Kinematics<$n>>::tool_jacobian_dot_qd(
                self, q, qd,
            ));
            Ok(())
        }
        fn inverse_dynamics_derivatives_into(
            &self,
            q: &[f64],
            qd: &[f64],
            qdd: &[f64],
            dtau_dq: &mut [f64],
            dtau_dqd: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            let qd = $crate::__as_array::<$n>("qd", qd)?;
            let qdd = $crate::__as_array::<$n>("qdd", qdd)?;
            $crate::__check_len("dtau_dq", dtau_dq, $n * $n)?;
            $crate::__check_len("dtau_dqd", dtau_dqd, $n * $n)?;
            let d =
                <$ty as $crate::Derivatives<$n>>::inverse_dynamics_derivatives(self, q, qd, qdd);
            $crate::__copy_rows(&d.dtau_dq, dtau_dq);
            $crate::__copy_rows(&d.dtau_dqd, dtau_dqd);
            Ok(())
        }
        fn forward_dynamics_derivatives_into(
            &self,
            q: &[f64],
            qd: &[f64],
            tau: &[f64],
            dqdd_dq: &mut [f64],
            dqdd_dqd: &mut [f64],
            dqdd_dtau: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            let qd = $crate::__as_array::<$n>("qd", qd)?;
            let tau = $crate::__as_array::<$n>("tau", tau)?;
            $crate::__check_len("dqdd_dq", dqdd_dq, $n * $n)?;
            $crate::__check_len("dqdd_dqd", dqdd_dqd, $n * $n)?;
            $crate::__check_len("dqdd_dtau", dqdd_dtau, $n * $n)?;
            let d =
                <$ty as $crate::Derivatives<$n>>::forward_dynamics_derivatives(self, q, qd, tau);
            $crate::__copy_rows(&d.dqdd_dq, dqdd_dq);
            $crate::__copy_rows(&d.dqdd_dqd, dqdd_dqd);
            $crate::__copy_rows(&d.dqdd_dtau, dqdd_dtau);
            Ok(())
        }
    };
}

/// The kinematics and derivative methods of [`AnyRobot`](crate::AnyRobot) for a robot without
/// forward dynamics (no generated kinematics or derivatives): each is
/// [`CallError::NoForwardDynamics`](crate::CallError::NoForwardDynamics) (inverse dynamics,
/// which every robot has, is in the common part).
#[doc(hidden)]
#[macro_export]
macro_rules! __impl_any_robot_no_derived {
    ($ty:ty, $n:expr) => {
        fn tool_pose_into(&self, _q: &[f64], _p: &mut [f64]) -> Result<(), $crate::CallError> {
            Err($crate::CallError::NoForwardDynamics {
                robot: <$ty as $crate::InverseDynamics<$n>>::name(self),
            })
        }
        fn link_poses_into(&self, _q: &[f64], _p: &mut [f64]) -> Result<(), $crate::CallError> {
            Err($crate::CallError::NoForwardDynamics {
                robot: <$ty as $crate::InverseDynamics<$n>>::name(self),
            })
        }
        fn tool_jacobian_into(&self, _q: &[f64], _j: &mut [f64]) -> Result<(), $crate::CallError> {
            Err($crate::CallError::NoForwardDynamics {
                robot: <$ty as $crate::InverseDynamics<$n>>::name(self),
            })
        }
        fn tool_jacobian_dot_qd_into(
            &self,
            _q: &[f64],
            _qd: &[f64],
            _o: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            Err($crate::CallError::NoForwardDynamics {
                robot: <$ty as $crate::InverseDynamics<$n>>::name(self),
            })
        }
        fn inverse_dynamics_derivatives_into(
            &self,
            _q: &[f64],
            _qd: &[f64],
            _qdd: &[f64],
            _a: &mut [f64],
            _b: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            Err($crate::CallError::NoForwardDynamics {
                robot: <$ty as $crate::InverseDynamics<$n>>::name(self),
            })
        }
        fn forward_dynamics_derivatives_into(
            &self,
            _q: &[f64],
            _qd: &[f64],
            _tau: &[f64],
            _a: &mut [f64],
            _b: &mut [f64],
            _c: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            Err($crate::CallError::NoForwardDynamics {
                robot: <$ty as $crate::InverseDynamics<$n>>::name(self),
            })
        }
    };
}
