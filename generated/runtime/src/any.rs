//! The object-safe face of the robots, on slices, for registries and command-line tools.

use crate::Function;
use crate::robot::{DimensionError, JointLimits};

/// Why a call through [`AnyRobot`] was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CallError {
    /// A state or output slice had the wrong length.
    Dimension(DimensionError),
    /// M⁻¹ or forward dynamics of a robot whose mass matrix is structurally singular.
    NoForwardDynamics {
        /// The robot.
        robot: &'static str,
    },
}

impl CallError {
    /// The length error, if that is what this is.
    pub fn dimension(self) -> Option<DimensionError> {
        match self {
            CallError::Dimension(d) => Some(d),
            CallError::NoForwardDynamics { .. } => None,
        }
    }
}

impl From<DimensionError> for CallError {
    fn from(e: DimensionError) -> Self {
        CallError::Dimension(e)
    }
}

impl core::fmt::Display for CallError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CallError::Dimension(d) => d.fmt(f),
            CallError::NoForwardDynamics { robot } => write!(
                f,
                "robot `{robot}` has no M⁻¹ or forward dynamics: its mass matrix is singular at \
                 every configuration (add armature to the joints that move no inertia)"
            ),
        }
    }
}

/// The object-safe face of a [`Robot`](crate::Robot) or an
/// [`InverseDynamics`](crate::InverseDynamics)-only robot, on slices, for registries and
/// command-line tools that pick a robot by name at run time. Matrices are flat row-major slices
/// of length n².
pub trait AnyRobot: Sync {
    /// The robot's name.
    fn name(&self) -> &'static str;
    /// Degrees of freedom.
    fn dof(&self) -> usize;
    /// The robot file it was generated from, relative to the generated crate.
    fn source(&self) -> &'static str;
    /// The robot file and every file it points at (a URDF), as they were when the code was
    /// generated: the model can be rebuilt from these with no file at hand.
    fn source_files(&self) -> &'static [crate::SourceFile];
    /// Joint names.
    fn joint_names(&self) -> &'static [&'static str];
    /// Joint limits (infinite where the description gives none).
    fn limits(&self) -> &'static [JointLimits];
    /// Whether the robot has M⁻¹ and forward dynamics (its mass matrix is regular). Without
    /// them, [`dynamics_into`](Self::dynamics_into) and
    /// [`forward_dynamics_into`](Self::forward_dynamics_into) return
    /// [`CallError::NoForwardDynamics`].
    fn has_forward_dynamics(&self) -> bool;
    /// The robot file's standard and base inertial parameters.
    fn inertial_parameters(&self) -> &'static crate::InertialParameters;
    /// The regressor Y(q, q̇, q̈), flat row-major n × 10n: `τ − armature ⊙ q̈ = Y π`.
    fn regressor_into(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64],
    ) -> Result<(), CallError>;
    /// The base regressor Y_b(q, q̇, q̈), flat row-major n × b: `Y π = Y_b π_b`.
    fn base_regressor_into(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        yb: &mut [f64],
    ) -> Result<(), CallError>;
    /// M, C, G and M⁻¹ into flat row-major outputs.
    fn dynamics_into(
        &self,
        q: &[f64],
        qd: &[f64],
        m: &mut [f64],
        c: &mut [f64],
        g: &mut [f64],
        minv: &mut [f64],
    ) -> Result<(), CallError>;
    /// M, C and G into flat row-major outputs (every robot has them).
    fn mass_coriolis_gravity_into(
        &self,
        q: &[f64],
        qd: &[f64],
        m: &mut [f64],
        c: &mut [f64],
        g: &mut [f64],
    ) -> Result<(), CallError>;
    /// The mass matrix M(q) alone into `m` (n², row-major; every robot has it).
    fn mass_matrix_into(&self, q: &[f64], m: &mut [f64]) -> Result<(), CallError>;
    /// The Coriolis matrix C(q, q̇) alone into `c` (n², row-major).
    fn coriolis_matrix_into(&self, q: &[f64], qd: &[f64], c: &mut [f64]) -> Result<(), CallError>;
    /// The gravity vector G(q) alone into `g`.
    fn gravity_into(&self, q: &[f64], g: &mut [f64]) -> Result<(), CallError>;
    /// The bias vector C(q, q̇) q̇ + G(q) into `b` (the generated Newton–Euler pass).
    fn bias_into(&self, q: &[f64], qd: &[f64], b: &mut [f64]) -> Result<(), CallError>;
    /// The inverse mass matrix M⁻¹(q) alone into `minv` (n², row-major);
    /// [`CallError::NoForwardDynamics`] for a singular robot.
    fn mass_matrix_inverse_into(&self, q: &[f64], minv: &mut [f64]) -> Result<(), CallError>;
    /// Joint friction F(q̇) into `f`.
    fn friction_into(&self, qd: &[f64], f: &mut [f64]) -> Result<(), CallError>;
    /// Forward dynamics into `qdd`.
    fn forward_dynamics_into(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), CallError>;
    /// The tool pose into `pose` (16, row-major 4×4). Robots without forward dynamics have no
    /// generated kinematics: [`CallError::NoForwardDynamics`].
    fn tool_pose_into(&self, q: &[f64], pose: &mut [f64]) -> Result<(), CallError>;
    /// Every body frame's pose into `poses` (16 n: n row-major 4×4 blocks, base to tip).
    fn link_poses_into(&self, q: &[f64], poses: &mut [f64]) -> Result<(), CallError>;
    /// The tool Jacobian into `jacobian` (6 n, row-major 6×n).
    fn tool_jacobian_into(&self, q: &[f64], jacobian: &mut [f64]) -> Result<(), CallError>;
    /// `J̇ q̇` of the tool into `out` (6).
    fn tool_jacobian_dot_qd_into(
        &self,
        q: &[f64],
        qd: &[f64],
        out: &mut [f64],
    ) -> Result<(), CallError>;
    /// Inverse dynamics τ = M q̈ + C q̇ + G into `tau`.
    fn inverse_dynamics_into(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<(), CallError>;
    /// `∂τ/∂q` and `∂τ/∂q̇` (n² each, row-major, `[i * n + j] = ∂τᵢ/∂xⱼ`).
    fn inverse_dynamics_derivatives_into(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) -> Result<(), CallError>;
    /// `∂q̈/∂q`, `∂q̈/∂q̇` and `∂q̈/∂τ` at `(q, q̇, τ)` (n² each, row-major).
    #[allow(clippy::too_many_arguments)]
    fn forward_dynamics_derivatives_into(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        dqdd_dq: &mut [f64],
        dqdd_dqd: &mut [f64],
        dqdd_dtau: &mut [f64],
    ) -> Result<(), CallError>;
    /// Runs `function` once per state (consecutive `[q, qd, tau]` blocks); for benchmarks.
    fn run_states(&self, function: Function, states: &[f64]) -> Result<f64, CallError>;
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

/// Implements [`AnyRobot`] for a generated robot type: `impl_any_robot!(Ty, n, source, files,
/// parameters, regressor, base_regressor)` for a type implementing [`Robot<N>`](crate::Robot)
/// (and `Kinematics<N>`, `Derivatives<N>`), `impl_any_robot!(inverse: Ty, …)` for a type
/// implementing only [`InverseDynamics<N>`](crate::InverseDynamics) (a singular mass matrix),
/// whose M⁻¹, forward dynamics, kinematics and derivatives return
/// [`CallError::NoForwardDynamics`]. The arms beginning with `@` are internal: `@common` (what
/// every robot has, through its `InverseDynamics`) and `@forward` (the forward-dynamics part,
/// `yes` or `no`).
#[doc(hidden)]
#[macro_export]
macro_rules! impl_any_robot {
    (@common $ty:ty, $n:expr, $source:expr, $files:expr, $params:expr, $regressor:path, $base_regressor:path) => {
        fn inertial_parameters(&self) -> &'static $crate::InertialParameters {
            $params
        }
        fn regressor_into(
            &self,
            q: &[f64],
            qd: &[f64],
            qdd: &[f64],
            y: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            let qd = $crate::__as_array::<$n>("qd", qd)?;
            let qdd = $crate::__as_array::<$n>("qdd", qdd)?;
            $crate::__check_len("y", y, 10 * $n * $n)?;
            y.copy_from_slice(&$regressor(q, qd, qdd));
            Ok(())
        }
        fn base_regressor_into(
            &self,
            q: &[f64],
            qd: &[f64],
            qdd: &[f64],
            yb: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            let qd = $crate::__as_array::<$n>("qd", qd)?;
            let qdd = $crate::__as_array::<$n>("qdd", qdd)?;
            $crate::__check_len("yb", yb, $n * ($params).base_count())?;
            yb.copy_from_slice(&$base_regressor(q, qd, qdd));
            Ok(())
        }
        fn name(&self) -> &'static str {
            <$ty as $crate::InverseDynamics<$n>>::name(self)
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
            <$ty as $crate::InverseDynamics<$n>>::joint_names(self)
        }
        fn limits(&self) -> &'static [$crate::JointLimits] {
            <$ty as $crate::InverseDynamics<$n>>::limits(self)
        }
        fn mass_coriolis_gravity_into(
            &self,
            q: &[f64],
            qd: &[f64],
            m: &mut [f64],
            c: &mut [f64],
            g: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            let qd = $crate::__as_array::<$n>("qd", qd)?;
            $crate::__check_len("m", m, $n * $n)?;
            $crate::__check_len("c", c, $n * $n)?;
            $crate::__check_len("g", g, $n)?;
            let mm = <$ty as $crate::InverseDynamics<$n>>::mass_matrix(self, q);
            let cc = <$ty as $crate::InverseDynamics<$n>>::coriolis_matrix(self, q, qd);
            g.copy_from_slice(&<$ty as $crate::InverseDynamics<$n>>::gravity(self, q));
            m.copy_from_slice(mm.as_flattened());
            c.copy_from_slice(cc.as_flattened());
            Ok(())
        }
        fn inverse_dynamics_into(
            &self,
            q: &[f64],
            qd: &[f64],
            qdd: &[f64],
            tau: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            let qd = $crate::__as_array::<$n>("qd", qd)?;
            let qdd = $crate::__as_array::<$n>("qdd", qdd)?;
            $crate::__check_len("tau", tau, $n)?;
            tau.copy_from_slice(&<$ty as $crate::InverseDynamics<$n>>::inverse_dynamics(
                self, q, qd, qdd,
            ));
            Ok(())
        }
        fn mass_matrix_into(&self, q: &[f64], m: &mut [f64]) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            $crate::__check_len("m", m, $n * $n)?;
            let mm = <$ty as $crate::InverseDynamics<$n>>::mass_matrix(self, q);
            m.copy_from_slice(mm.as_flattened());
            Ok(())
        }
        fn coriolis_matrix_into(
            &self,
            q: &[f64],
            qd: &[f64],
            c: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            let qd = $crate::__as_array::<$n>("qd", qd)?;
            $crate::__check_len("c", c, $n * $n)?;
            let cc = <$ty as $crate::InverseDynamics<$n>>::coriolis_matrix(self, q, qd);
            c.copy_from_slice(cc.as_flattened());
            Ok(())
        }
        fn gravity_into(&self, q: &[f64], g: &mut [f64]) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            $crate::__check_len("g", g, $n)?;
            g.copy_from_slice(&<$ty as $crate::InverseDynamics<$n>>::gravity(self, q));
            Ok(())
        }
        fn bias_into(&self, q: &[f64], qd: &[f64], b: &mut [f64]) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            let qd = $crate::__as_array::<$n>("qd", qd)?;
            $crate::__check_len("b", b, $n)?;
            b.copy_from_slice(&<$ty as $crate::InverseDynamics<$n>>::bias(self, q, qd));
            Ok(())
        }
        fn friction_into(&self, qd: &[f64], f: &mut [f64]) -> Result<(), $crate::CallError> {
            let qd = $crate::__as_array::<$n>("qd", qd)?;
            $crate::__check_len("f", f, $n)?;
            f.copy_from_slice(&<$ty as $crate::InverseDynamics<$n>>::friction(self, qd));
            Ok(())
        }
    };
    (@forward yes $ty:ty, $n:expr) => {
        $crate::__impl_any_robot_derived!($ty, $n);
        fn has_forward_dynamics(&self) -> bool {
            true
        }
        fn mass_matrix_inverse_into(
            &self,
            q: &[f64],
            minv: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            $crate::__check_len("minv", minv, $n * $n)?;
            let m = <$ty as $crate::Robot<$n>>::mass_matrix_inverse(self, q);
            minv.copy_from_slice(m.as_flattened());
            Ok(())
        }
        fn dynamics_into(
            &self,
            q: &[f64],
            qd: &[f64],
            m: &mut [f64],
            c: &mut [f64],
            g: &mut [f64],
            minv: &mut [f64],
        ) -> Result<(), $crate::CallError> {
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
        ) -> Result<(), $crate::CallError> {
            let q = $crate::__as_array::<$n>("q", q)?;
            let qd = $crate::__as_array::<$n>("qd", qd)?;
            let tau = $crate::__as_array::<$n>("tau", tau)?;
            $crate::__check_len("qdd", qdd, $n)?;
            qdd.copy_from_slice(&<$ty as $crate::Robot<$n>>::forward_dynamics(
                self, q, qd, tau,
            ));
            Ok(())
        }
        fn run_states(
            &self,
            function: $crate::Function,
            states: &[f64],
        ) -> Result<f64, $crate::CallError> {
            Ok($crate::__run_states::<$n, $ty>(self, function, states)?)
        }
    };
    (@forward no $ty:ty, $n:expr) => {
        $crate::__impl_any_robot_no_derived!($ty, $n);
        fn has_forward_dynamics(&self) -> bool {
            false
        }
        fn mass_matrix_inverse_into(
            &self,
            _q: &[f64],
            _minv: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            Err($crate::CallError::NoForwardDynamics {
                robot: <$ty as $crate::InverseDynamics<$n>>::name(self),
            })
        }
        fn dynamics_into(
            &self,
            _q: &[f64],
            _qd: &[f64],
            _m: &mut [f64],
            _c: &mut [f64],
            _g: &mut [f64],
            _minv: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            Err($crate::CallError::NoForwardDynamics {
                robot: <$ty as $crate::InverseDynamics<$n>>::name(self),
            })
        }
        fn forward_dynamics_into(
            &self,
            _q: &[f64],
            _qd: &[f64],
            _tau: &[f64],
            _qdd: &mut [f64],
        ) -> Result<(), $crate::CallError> {
            Err($crate::CallError::NoForwardDynamics {
                robot: <$ty as $crate::InverseDynamics<$n>>::name(self),
            })
        }
        fn run_states(
            &self,
            function: $crate::Function,
            states: &[f64],
        ) -> Result<f64, $crate::CallError> {
            $crate::__run_inverse_states::<$n, $ty>(self, function, states)
        }
    };
    (inverse: $ty:ty, $n:expr, $source:expr, $files:expr, $params:expr, $regressor:path, $base_regressor:path) => {
        impl $crate::AnyRobot for $ty {
            $crate::impl_any_robot!(@common $ty, $n, $source, $files, $params, $regressor, $base_regressor);
            $crate::impl_any_robot!(@forward no $ty, $n);
        }
    };
    ($ty:ty, $n:expr, $source:expr, $files:expr, $params:expr, $regressor:path, $base_regressor:path) => {
        impl $crate::AnyRobot for $ty {
            $crate::impl_any_robot!(@common $ty, $n, $source, $files, $params, $regressor, $base_regressor);
            $crate::impl_any_robot!(@forward yes $ty, $n);
        }
    };
}
