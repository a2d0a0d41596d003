//! The interface every generated robot implements.

/// Position, velocity and effort limits of one joint (rad or m; rad/s or m/s; N·m or N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lower position limit.
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Largest speed.
    pub velocity: f64,
    /// Largest torque or force.
    pub effort: f64,
}

/// M, C, G and M⁻¹ at one state, computed together (shared subexpressions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dynamics<const N: usize> {
    /// Mass matrix M(q), row-major.
    pub m: [[f64; N]; N],
    /// Christoffel Coriolis matrix C(q, q̇), row-major.
    pub c: [[f64; N]; N],
    /// Gravity vector G(q) = ∂V/∂q.
    pub g: [f64; N],
    /// Inverse mass matrix M⁻¹(q), row-major.
    pub minv: [[f64; N]; N],
}

/// The dynamics of an N-joint serial arm: `tau = M(q) q̈ + C(q, q̇) q̇ + G(q)`.
///
/// The required methods are the names, limits, M, C, G and M⁻¹; [`bias`](Self::bias),
/// [`forward_dynamics`](Self::forward_dynamics), [`dynamics`](Self::dynamics) and
/// [`inverse_dynamics`](Self::inverse_dynamics) have default implementations in terms of them,
/// which generated robots override with their shared-subexpression code.
///
/// Implemented by every generated robot (unit types, calls straight into generated code) and by
/// anything else with the same interface (the numeric reference, a plant with scaled
/// parameters), so controllers and simulators can be generic over it.
pub trait Robot<const N: usize>: Sync {
    /// The robot's name (its robot file's stem for generated robots).
    fn name(&self) -> &'static str;
    /// Joint names from base to tip.
    fn joint_names(&self) -> &'static [&'static str; N];
    /// Joint limits from base to tip.
    fn limits(&self) -> &'static [JointLimits; N];
    /// Mass matrix M(q).
    fn mass_matrix(&self, q: &[f64; N]) -> [[f64; N]; N];
    /// Christoffel Coriolis matrix C(q, q̇).
    fn coriolis_matrix(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N];
    /// Gravity vector G(q).
    fn gravity(&self, q: &[f64; N]) -> [f64; N];
    /// Inverse mass matrix M⁻¹(q).
    fn mass_matrix_inverse(&self, q: &[f64; N]) -> [[f64; N]; N];
    /// Bias vector C(q, q̇) q̇ + G(q). Defaults to computing it from
    /// [`coriolis_matrix`](Self::coriolis_matrix) and [`gravity`](Self::gravity).
    fn bias(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let c = self.coriolis_matrix(q, qd);
        let mut b = self.gravity(q);
        for i in 0..N {
            for j in 0..N {
                b[i] += c[i][j] * qd[j];
            }
        }
        b
    }
    /// Forward dynamics q̈ = M⁻¹(τ − C q̇ − G). Defaults to computing it from
    /// [`mass_matrix_inverse`](Self::mass_matrix_inverse) and [`bias`](Self::bias).
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        let minv = self.mass_matrix_inverse(q);
        let b = self.bias(q, qd);
        let mut qdd = [0.0; N];
        for i in 0..N {
            for j in 0..N {
                qdd[i] += minv[i][j] * (tau[j] - b[j]);
            }
        }
        qdd
    }
    /// M, C, G and M⁻¹ together. Defaults to the four separate functions.
    fn dynamics(&self, q: &[f64; N], qd: &[f64; N]) -> Dynamics<N> {
        Dynamics {
            m: self.mass_matrix(q),
            c: self.coriolis_matrix(q, qd),
            g: self.gravity(q),
            minv: self.mass_matrix_inverse(q),
        }
    }
    /// Inverse dynamics τ = M q̈ + C q̇ + G.
    fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N] {
        let m = self.mass_matrix(q);
        let mut tau = self.bias(q, qd);
        for i in 0..N {
            for j in 0..N {
                tau[i] += m[i][j] * qdd[j];
            }
        }
        tau
    }
}

/// A state or output slice had the wrong length for the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DimensionError {
    /// Which argument.
    pub argument: &'static str,
    /// Length expected.
    pub expected: usize,
    /// Length given.
    pub found: usize,
}

impl core::fmt::Display for DimensionError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "`{}` has length {}, the robot needs {}",
            self.argument, self.found, self.expected
        )
    }
}

/// A generated function, for benchmarks that pick functions at run time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    /// [`Robot::mass_matrix`].
    MassMatrix,
    /// [`Robot::coriolis_matrix`].
    CoriolisMatrix,
    /// [`Robot::gravity`].
    Gravity,
    /// [`Robot::mass_matrix_inverse`].
    MassMatrixInverse,
    /// [`Robot::bias`].
    Bias,
    /// [`Robot::forward_dynamics`].
    ForwardDynamics,
    /// [`Robot::dynamics`] (M, C, G and M⁻¹ together).
    All,
    /// [`crate::Kinematics::tool_pose`].
    ToolPose,
    /// [`crate::Kinematics::tool_jacobian`].
    ToolJacobian,
    /// [`crate::Kinematics::tool_pose_jacobian`] (pose and Jacobian in one pass).
    ToolPoseJacobian,
    /// [`crate::Kinematics::link_poses`].
    LinkPoses,
    /// [`crate::Kinematics::tool_jacobian_dot_qd`].
    ToolJacobianDotQd,
    /// [`Robot::inverse_dynamics`] (the state's third block taken as q̈).
    InverseDynamics,
    /// [`crate::Derivatives::inverse_dynamics_derivatives`] (third block as q̈).
    InverseDynamicsDerivatives,
    /// [`crate::Derivatives::forward_dynamics_derivatives`].
    ForwardDynamicsDerivatives,
}

impl Function {
    /// Every function, in report order.
    pub const ALL: [Function; 15] = [
        Function::MassMatrix,
        Function::CoriolisMatrix,
        Function::Gravity,
        Function::MassMatrixInverse,
        Function::Bias,
        Function::ForwardDynamics,
        Function::All,
        Function::ToolPose,
        Function::ToolJacobian,
        Function::ToolPoseJacobian,
        Function::LinkPoses,
        Function::ToolJacobianDotQd,
        Function::InverseDynamics,
        Function::InverseDynamicsDerivatives,
        Function::ForwardDynamicsDerivatives,
    ];

    /// The function's name (`all` for [`Function::All`]).
    pub fn name(self) -> &'static str {
        match self {
            Function::MassMatrix => "mass_matrix",
            Function::CoriolisMatrix => "coriolis_matrix",
            Function::Gravity => "gravity",
            Function::MassMatrixInverse => "mass_matrix_inverse",
            Function::Bias => "bias",
            Function::ForwardDynamics => "forward_dynamics",
            Function::All => "all",
            Function::ToolPose => "tool_pose",
            Function::ToolJacobian => "tool_jacobian",
            Function::ToolPoseJacobian => "tool_pose+tool_jacobian",
            Function::LinkPoses => "link_poses",
            Function::ToolJacobianDotQd => "tool_jacobian_dot_qd",
            Function::InverseDynamics => "inverse_dynamics",
            Function::InverseDynamicsDerivatives => "inverse_dynamics_derivatives",
            Function::ForwardDynamicsDerivatives => "forward_dynamics_derivatives",
        }
    }
}

/// Calls `f` once per state of `states` (consecutive `[q, qd, tau]` blocks of 3N values) and
/// folds one output entry into the returned checksum, so that nothing is optimized away.
#[doc(hidden)]
pub fn run_states<
    const N: usize,
    R: Robot<N> + crate::Kinematics<N> + crate::Derivatives<N> + ?Sized,
>(
    r: &R,
    f: Function,
    states: &[f64],
) -> Result<f64, DimensionError> {
    if !states.len().is_multiple_of(3 * N) {
        return Err(DimensionError {
            argument: "states",
            expected: 3 * N,
            found: states.len() % (3 * N),
        });
    }
    let mut sum = 0.0;
    for s in states.chunks_exact(3 * N) {
        let q: &[f64; N] = s[..N].try_into().map_err(|_| DimensionError {
            argument: "q",
            expected: N,
            found: 0,
        })?;
        let qd: &[f64; N] = s[N..2 * N].try_into().map_err(|_| DimensionError {
            argument: "qd",
            expected: N,
            found: 0,
        })?;
        let tau: &[f64; N] = s[2 * N..].try_into().map_err(|_| DimensionError {
            argument: "tau",
            expected: N,
            found: 0,
        })?;
        let (q, qd, tau) = (
            core::hint::black_box(q),
            core::hint::black_box(qd),
            core::hint::black_box(tau),
        );
        sum += match f {
            Function::MassMatrix => core::hint::black_box(r.mass_matrix(q))[N - 1][0],
            Function::CoriolisMatrix => core::hint::black_box(r.coriolis_matrix(q, qd))[N - 1][0],
            Function::Gravity => core::hint::black_box(r.gravity(q))[0],
            Function::MassMatrixInverse => {
                core::hint::black_box(r.mass_matrix_inverse(q))[N - 1][0]
            }
            Function::Bias => core::hint::black_box(r.bias(q, qd))[0],
            Function::ForwardDynamics => core::hint::black_box(r.forward_dynamics(q, qd, tau))[0],
            Function::All => core::hint::black_box(r.dynamics(q, qd)).minv[N - 1][0],
            _ => crate::any_derived::run_one(r, f, q, qd, tau),
        };
    }
    Ok(sum)
}

/// One input file of a generated robot, embedded in the generated code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SourceFile {
    /// Its path, relative to the generated crate (as [`AnyRobot::source`]).
    pub path: &'static str,
    /// Its text when the code was generated.
    pub text: &'static str,
}

/// The object-safe face of a [`Robot`], on slices, for registries and command-line tools that
/// pick a robot by name at run time. Matrices are flat row-major slices of length n².
pub trait AnyRobot: Sync {
    /// The robot's name.
    fn name(&self) -> &'static str;
    /// Degrees of freedom.
    fn dof(&self) -> usize;
    /// The robot file it was generated from, relative to the generated crate.
    fn source(&self) -> &'static str;
    /// The robot file and every file it points at (a URDF), as they were when the code was
    /// generated: the model can be rebuilt from these with no file at hand.
    fn source_files(&self) -> &'static [SourceFile];
    /// Joint names.
    fn joint_names(&self) -> &'static [&'static str];
    /// Joint limits.
    fn limits(&self) -> &'static [JointLimits];
    /// M, C, G and M⁻¹ into flat row-major outputs.
    fn dynamics_into(
        &self,
        q: &[f64],
        qd: &[f64],
        m: &mut [f64],
        c: &mut [f64],
        g: &mut [f64],
        minv: &mut [f64],
    ) -> Result<(), DimensionError>;
    /// Forward dynamics into `qdd`.
    fn forward_dynamics_into(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), DimensionError>;
    /// The tool pose into `pose` (16, row-major 4×4).
    fn tool_pose_into(&self, q: &[f64], pose: &mut [f64]) -> Result<(), DimensionError>;
    /// Every body frame's pose into `poses` (16 n: n row-major 4×4 blocks, base to tip).
    fn link_poses_into(&self, q: &[f64], poses: &mut [f64]) -> Result<(), DimensionError>;
    /// The tool Jacobian into `jacobian` (6 n, row-major 6×n).
    fn tool_jacobian_into(&self, q: &[f64], jacobian: &mut [f64]) -> Result<(), DimensionError>;
    /// `J̇ q̇` of the tool into `out` (6).
    fn tool_jacobian_dot_qd_into(
        &self,
        q: &[f64],
        qd: &[f64],
        out: &mut [f64],
    ) -> Result<(), DimensionError>;
    /// Inverse dynamics into `tau`.
    fn inverse_dynamics_into(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<(), DimensionError>;
    /// `∂τ/∂q` and `∂τ/∂q̇` (n² each, row-major, `[i * n + j] = ∂τᵢ/∂xⱼ`).
    fn inverse_dynamics_derivatives_into(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) -> Result<(), DimensionError>;
    /// `∂q̈/∂q`, `∂q̈/∂q̇` and `∂q̈/∂τ` at `(q, q̇, τ)` (n² each, row-major).
    fn forward_dynamics_derivatives_into(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        dqdd_dq: &mut [f64],
        dqdd_dqd: &mut [f64],
        dqdd_dtau: &mut [f64],
    ) -> Result<(), DimensionError>;
    /// Runs `function` once per state (consecutive `[q, qd, tau]` blocks); for benchmarks.
    fn run_states(&self, function: Function, states: &[f64]) -> Result<f64, DimensionError>;
}

/// Checks a slice length and turns it into an array reference.
#[doc(hidden)]
pub fn as_array<'a, const N: usize>(
    argument: &'static str,
    s: &'a [f64],
) -> Result<&'a [f64; N], DimensionError> {
    s.try_into().map_err(|_| DimensionError {
        argument,
        expected: N,
        found: s.len(),
    })
}

#[doc(hidden)]
pub fn check_len(argument: &'static str, s: &[f64], expected: usize) -> Result<(), DimensionError> {
    if s.len() == expected {
        Ok(())
    } else {
        Err(DimensionError {
            argument,
            expected,
            found: s.len(),
        })
    }
}

/// Implements [`AnyRobot`] for a type implementing [`Robot<N>`].
#[doc(hidden)]
#[macro_export]
macro_rules! impl_any_robot {
    ($ty:ty, $n:expr, $source:expr, $files:expr) => {
        impl $crate::AnyRobot for $ty {
            fn name(&self) -> &'static str {
                <$ty as $crate::Robot<$n>>::name(self)
            }
            fn dof(&self) -> usize {
                $n
            }
            fn source(&self) -> &'static str {
                $source
            }
            fn source_files(&self) -> &'static [$crate::SourceFile] {
                $files
            }
            fn joint_names(&self) -> &'static [&'static str] {
                <$ty as $crate::Robot<$n>>::joint_names(self)
            }
            fn limits(&self) -> &'static [$crate::JointLimits] {
                <$ty as $crate::Robot<$n>>::limits(self)
            }
            fn dynamics_into(
                &self,
                q: &[f64],
                qd: &[f64],
                m: &mut [f64],
                c: &mut [f64],
                g: &mut [f64],
                minv: &mut [f64],
            ) -> Result<(), $crate::DimensionError> {
                let q = $crate::__as_array::<$n>("q", q)?;
                let qd = $crate::__as_array::<$n>("qd", qd)?;
                $crate::__check_len("m", m, $n * $n)?;
                $crate::__check_len("c", c, $n * $n)?;
                $crate::__check_len("g", g, $n)?;
                $crate::__check_len("minv", minv, $n * $n)?;
                let d = <$ty as $crate::Robot<$n>>::dynamics(self, q, qd);
                for i in 0..$n {
                    g[i] = d.g[i];
                    for j in 0..$n {
                        m[i * $n + j] = d.m[i][j];
                        c[i * $n + j] = d.c[i][j];
                        minv[i * $n + j] = d.minv[i][j];
                    }
                }
                Ok(())
            }
            fn forward_dynamics_into(
                &self,
                q: &[f64],
                qd: &[f64],
                tau: &[f64],
                qdd: &mut [f64],
            ) -> Result<(), $crate::DimensionError> {
                let q = $crate::__as_array::<$n>("q", q)?;
                let qd = $crate::__as_array::<$n>("qd", qd)?;
                let tau = $crate::__as_array::<$n>("tau", tau)?;
                $crate::__check_len("qdd", qdd, $n)?;
                qdd.copy_from_slice(&<$ty as $crate::Robot<$n>>::forward_dynamics(
                    self, q, qd, tau,
                ));
                Ok(())
            }
            $crate::__impl_any_robot_derived!($ty, $n);
            fn run_states(
                &self,
                function: $crate::Function,
                states: &[f64],
            ) -> Result<f64, $crate::DimensionError> {
                $crate::__run_states::<$n, $ty>(self, function, states)
            }
        }
    };
}

/// nalgebra wrappers (column-major `SMatrix`/`SVector`) around the plain-array functions.
#[cfg(feature = "nalgebra")]
pub trait RobotNalgebra<const N: usize>: Robot<N> {
    /// M(q) as an `SMatrix`.
    fn mass_matrix_na(&self, q: &nalgebra::SVector<f64, N>) -> nalgebra::SMatrix<f64, N, N> {
        let m = self.mass_matrix(&(*q).into());
        nalgebra::SMatrix::from_fn(|i, j| m[i][j])
    }
    /// C(q, q̇) as an `SMatrix`.
    fn coriolis_matrix_na(
        &self,
        q: &nalgebra::SVector<f64, N>,
        qd: &nalgebra::SVector<f64, N>,
    ) -> nalgebra::SMatrix<f64, N, N> {
        let c = self.coriolis_matrix(&(*q).into(), &(*qd).into());
        nalgebra::SMatrix::from_fn(|i, j| c[i][j])
    }
    /// G(q) as an `SVector`.
    fn gravity_na(&self, q: &nalgebra::SVector<f64, N>) -> nalgebra::SVector<f64, N> {
        self.gravity(&(*q).into()).into()
    }
    /// M⁻¹(q) as an `SMatrix`.
    fn mass_matrix_inverse_na(
        &self,
        q: &nalgebra::SVector<f64, N>,
    ) -> nalgebra::SMatrix<f64, N, N> {
        let m = self.mass_matrix_inverse(&(*q).into());
        nalgebra::SMatrix::from_fn(|i, j| m[i][j])
    }
    /// Forward dynamics as an `SVector`.
    fn forward_dynamics_na(
        &self,
        q: &nalgebra::SVector<f64, N>,
        qd: &nalgebra::SVector<f64, N>,
        tau: &nalgebra::SVector<f64, N>,
    ) -> nalgebra::SVector<f64, N> {
        self.forward_dynamics(&(*q).into(), &(*qd).into(), &(*tau).into())
            .into()
    }
}

#[cfg(feature = "nalgebra")]
impl<const N: usize, R: Robot<N> + ?Sized> RobotNalgebra<N> for R {}
