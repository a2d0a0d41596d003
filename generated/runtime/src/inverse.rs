//! Robots with inverse dynamics only: what every robot has, including those whose mass matrix
//! is structurally singular (a joint that moves no inertia), which have no M⁻¹ and no forward
//! dynamics.

use crate::Function;
use crate::robot::{DimensionError, JointLimits};

/// Inverse dynamics of an N-joint serial arm: M, C, G, the bias, friction and
/// `τ = M q̈ + C q̇ + G` (M including the drives' armature; friction F is a separate term).
///
/// Implemented by every robot: [`Robot<N>`](crate::Robot) is its subtrait (M⁻¹ and forward
/// dynamics added), and the generated robots whose M(q) is singular for every q implement this
/// trait only. Generic code that only needs inverse dynamics (computed torque, identification)
/// should be generic over this trait.
pub trait InverseDynamics<const N: usize>: Sync {
    /// The robot's name.
    fn name(&self) -> &'static str;
    /// Joint names from base to tip.
    fn joint_names(&self) -> &'static [&'static str; N];
    /// Joint limits from base to tip (infinite where the description gives none).
    fn limits(&self) -> &'static [JointLimits; N];
    /// Mass matrix M(q) (positive semi-definite; singular for some robots).
    fn mass_matrix(&self, q: &[f64; N]) -> [[f64; N]; N];
    /// Christoffel Coriolis matrix C(q, q̇).
    fn coriolis_matrix(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N];
    /// Gravity vector G(q).
    fn gravity(&self, q: &[f64; N]) -> [f64; N];
    /// Bias vector C(q, q̇) q̇ + G(q); defaults to computing it from C and G.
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
    /// Joint friction F(q̇) = viscous ⊙ q̇ + coulomb ⊙ sign(q̇); defaults to zero.
    fn friction(&self, qd: &[f64; N]) -> [f64; N] {
        let _ = qd;
        [0.0; N]
    }
    /// Smooth joint friction viscous ⊙ q̇ + coulomb ⊙ tanh(q̇ / ε); defaults to zero.
    fn friction_smooth(&self, qd: &[f64; N]) -> [f64; N] {
        let _ = qd;
        [0.0; N]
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

/// [`crate::robot::run_states`] for a robot with inverse dynamics only: the functions that need
/// M⁻¹ are refused.
#[doc(hidden)]
pub fn run_inverse_states<const N: usize, R: InverseDynamics<N> + ?Sized>(
    r: &R,
    f: Function,
    states: &[f64],
) -> Result<f64, crate::CallError> {
    if f.needs_forward_dynamics() {
        return Err(crate::CallError::NoForwardDynamics { robot: r.name() });
    }
    if !states.len().is_multiple_of(3 * N) {
        return Err(DimensionError {
            argument: "states",
            expected: 3 * N,
            found: states.len() % (3 * N),
        }
        .into());
    }
    let mut sum = 0.0;
    for s in states.chunks_exact(3 * N) {
        let q: &[f64; N] = crate::any::as_array("q", &s[..N])?;
        let qd: &[f64; N] = crate::any::as_array("qd", &s[N..2 * N])?;
        let (q, qd) = (core::hint::black_box(q), core::hint::black_box(qd));
        sum += match f {
            Function::MassMatrix => core::hint::black_box(r.mass_matrix(q))[N - 1][0],
            Function::CoriolisMatrix => core::hint::black_box(r.coriolis_matrix(q, qd))[N - 1][0],
            Function::Gravity => core::hint::black_box(r.gravity(q))[0],
            Function::Bias => core::hint::black_box(r.bias(q, qd))[0],
            Function::Friction => core::hint::black_box(r.friction(qd))[0],
            _ => 0.0, // refused above
        };
    }
    Ok(sum)
}
