//! The interface every generated robot implements.

use crate::{Function, InverseDynamics};

/// Position, velocity and effort limits of one joint (rad or m; rad/s or m/s; N·m or N).
///
/// Every limit is optional in a robot file; a missing one is an infinity (`lower = −∞`,
/// `upper`, `velocity`, `effort` = +∞), which bounds nothing. Code that needs a limit checks it
/// with [`JointLimits::missing`] or `is_finite()`.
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

impl JointLimits {
    /// The names of the limits this joint's description does not give (infinite ones), in the
    /// order `position`, `velocity`, `effort`.
    pub fn missing(&self) -> impl Iterator<Item = &'static str> + '_ {
        [
            ("position", self.lower.is_finite() && self.upper.is_finite()),
            ("velocity", self.velocity.is_finite()),
            ("effort", self.effort.is_finite()),
        ]
        .into_iter()
        .filter(|(_, given)| !given)
        .map(|(name, _)| name)
    }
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

/// The dynamics of an N-joint serial arm with forward dynamics (a regular mass matrix):
/// `tau = M(q) q̈ + C(q, q̇) q̇ + G(q)`, and `q̈ = M⁻¹(τ − C q̇ − G − F)` with joint friction F.
///
/// Also exported as [`ForwardDynamics`](crate::ForwardDynamics). A `Robot<N>` is an
/// [`InverseDynamics<N>`] with M⁻¹ and forward dynamics added: the names, limits, M, C, G, the
/// bias, friction and inverse dynamics are that trait's methods. Robots whose mass matrix is
/// structurally singular implement only [`InverseDynamics<N>`], so that M⁻¹ and forward
/// dynamics cannot be called on them:
///
/// ```compile_fail
/// use symdyn_runtime::{InverseDynamics, JointLimits, Robot};
/// struct Singular;
/// impl InverseDynamics<1> for Singular {
///     fn name(&self) -> &'static str { "singular" }
///     fn joint_names(&self) -> &'static [&'static str; 1] { &["j"] }
///     fn limits(&self) -> &'static [JointLimits; 1] {
///         &[JointLimits { lower: -1.0, upper: 1.0, velocity: 1.0, effort: 1.0 }]
///     }
///     fn mass_matrix(&self, _: &[f64; 1]) -> [[f64; 1]; 1] { [[0.0]] }
///     fn coriolis_matrix(&self, _: &[f64; 1], _: &[f64; 1]) -> [[f64; 1]; 1] { [[0.0]] }
///     fn gravity(&self, _: &[f64; 1]) -> [f64; 1] { [0.0] }
/// }
/// fn simulate<R: Robot<1>>(r: &R) -> [f64; 1] { r.forward_dynamics(&[0.0], &[0.0], &[1.0]) }
/// simulate(&Singular); // error: `Singular` has no forward dynamics
/// ```
///
/// A robot with forward dynamics implements both traits: [`InverseDynamics<N>`] (names,
/// limits, M, C, G; the bias, friction and inverse dynamics have defaults) and this one, whose
/// one required method is M⁻¹; [`forward_dynamics`](Self::forward_dynamics) and
/// [`dynamics`](Self::dynamics) have default implementations in terms of them, which generated
/// robots override with their shared-subexpression code:
///
/// ```
/// use symdyn_runtime::{InverseDynamics, JointLimits, Robot};
/// /// A unit point mass on a prismatic joint, without gravity.
/// struct Slider;
/// impl InverseDynamics<1> for Slider {
///     fn name(&self) -> &'static str { "slider" }
///     fn joint_names(&self) -> &'static [&'static str; 1] { &["x"] }
///     fn limits(&self) -> &'static [JointLimits; 1] {
///         &[JointLimits { lower: -1.0, upper: 1.0, velocity: 1.0, effort: 1.0 }]
///     }
///     fn mass_matrix(&self, _: &[f64; 1]) -> [[f64; 1]; 1] { [[1.0]] }
///     fn coriolis_matrix(&self, _: &[f64; 1], _: &[f64; 1]) -> [[f64; 1]; 1] { [[0.0]] }
///     fn gravity(&self, _: &[f64; 1]) -> [f64; 1] { [0.0] }
/// }
/// impl Robot<1> for Slider {
///     fn mass_matrix_inverse(&self, _: &[f64; 1]) -> [[f64; 1]; 1] { [[1.0]] }
/// }
/// assert_eq!(Slider.forward_dynamics(&[0.0], &[0.0], &[2.0]), [2.0]);
/// assert_eq!(Slider.inverse_dynamics(&[0.0], &[0.0], &[2.0]), [2.0]);
/// ```
///
/// Calling M, C, G (the [`InverseDynamics`] methods) on a concrete type needs that trait in
/// scope too (`use symdyn_runtime::{InverseDynamics, Robot};`); in code generic over
/// `R: Robot<N>` the bound brings them.
///
/// Implemented by every generated robot with a regular M (unit types, calls straight into
/// generated code) and by anything else with the same interface (the numeric reference, a
/// plant with scaled parameters), so controllers and simulators can be generic over it.
pub trait Robot<const N: usize>: InverseDynamics<N> {
    /// Inverse mass matrix M⁻¹(q).
    fn mass_matrix_inverse(&self, q: &[f64; N]) -> [[f64; N]; N];
    /// Forward dynamics q̈ = M⁻¹(τ − C q̇ − G − F). Defaults to computing it from
    /// [`mass_matrix_inverse`](Self::mass_matrix_inverse), [`bias`](InverseDynamics::bias) and
    /// [`friction`](InverseDynamics::friction).
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        let minv = self.mass_matrix_inverse(q);
        let b = self.bias(q, qd);
        let f = self.friction(qd);
        let mut qdd = [0.0; N];
        for i in 0..N {
            for j in 0..N {
                qdd[i] += minv[i][j] * (tau[j] - b[j] - f[j]);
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
            Function::Dynamics => core::hint::black_box(r.dynamics(q, qd)).minv[N - 1][0],
            Function::Friction => core::hint::black_box(r.friction(qd))[0],
            _ => crate::any_derived::run_one(r, f, q, qd, tau),
        };
    }
    Ok(sum)
}

/// One input file of a generated robot, embedded in the generated code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SourceFile {
    /// Its path, relative to the generated crate (as [`AnyRobot::source`](crate::AnyRobot::source)).
    pub path: &'static str,
    /// Its text when the code was generated.
    pub text: &'static str,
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
