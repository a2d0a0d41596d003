//! Derivatives of inverse and forward dynamics, and the allocation-free LDLᵀ solves that turn
//! the first into the second.

use crate::{Robot, Scalar};

/// `∂τ/∂q` and `∂τ/∂q̇` of inverse dynamics at one state; `[i][j]` is `∂τᵢ/∂xⱼ`. (`∂τ/∂q̈`
/// is M.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InverseDynamicsDerivatives<const N: usize> {
    /// `∂τᵢ/∂qⱼ`.
    pub dtau_dq: [[f64; N]; N],
    /// `∂τᵢ/∂q̇ⱼ`.
    pub dtau_dqd: [[f64; N]; N],
}

/// Forward dynamics and its derivatives at `(q, q̇, τ)`; `[i][j]` is `∂q̈ᵢ/∂xⱼ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForwardDynamicsDerivatives<const N: usize> {
    /// `q̈ = FD(q, q̇, τ)`, at which the derivatives are taken.
    pub qdd: [f64; N],
    /// `∂q̈ᵢ/∂qⱼ = −(M⁻¹ ∂τ/∂q)ᵢⱼ`.
    pub dqdd_dq: [[f64; N]; N],
    /// `∂q̈ᵢ/∂q̇ⱼ = −(M⁻¹ ∂τ/∂q̇)ᵢⱼ`.
    pub dqdd_dqd: [[f64; N]; N],
    /// `∂q̈ᵢ/∂τⱼ = (M⁻¹)ᵢⱼ`.
    pub dqdd_dtau: [[f64; N]; N],
}

/// Analytic derivatives of the dynamics.
///
/// Beside [`Robot`] because a hand-written robot has no generic way to differentiate its
/// inverse dynamics; every generated robot implements it (generated derivatives). Forward
/// dynamics derivatives have a default composed from the rest, which generated robots replace
/// by one function that reuses the LDLᵀ factors of M.
pub trait Derivatives<const N: usize>: Robot<N> {
    /// `∂τ/∂q` and `∂τ/∂q̇` at `(q, q̇, q̈)`.
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
    ) -> InverseDynamicsDerivatives<N>;

    /// `q̈ = FD(q, q̇, τ)` and `∂q̈/∂q`, `∂q̈/∂q̇`, `∂q̈/∂τ`, through `∂q̈/∂x = −M⁻¹ ∂τ/∂x` at
    /// that q̈. The default composes [`Robot::forward_dynamics`],
    /// [`Derivatives::inverse_dynamics_derivatives`] and [`Robot::mass_matrix_inverse`].
    fn forward_dynamics_derivatives(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> ForwardDynamicsDerivatives<N> {
        let qdd = self.forward_dynamics(q, qd, tau);
        let d = self.inverse_dynamics_derivatives(q, qd, &qdd);
        let minv = self.mass_matrix_inverse(q);
        let times = |a: &[[f64; N]; N]| -> [[f64; N]; N] {
            core::array::from_fn(|i| {
                core::array::from_fn(|j| -(0..N).map(|k| minv[i][k] * a[k][j]).sum::<f64>())
            })
        };
        ForwardDynamicsDerivatives {
            qdd,
            dqdd_dq: times(&d.dtau_dq),
            dqdd_dqd: times(&d.dtau_dqd),
            dqdd_dtau: minv,
        }
    }
}

/// Solves `M X = B` in place for every column of `b`, with M given by its packed LDLᵀ factors
/// (`L` strictly below the diagonal, `1/Dⱼ` on it, as generated code returns them).
///
/// Works on whole rows of `b` (row operations `bᵢ −= Lᵢₖ bₖ`), so all columns are solved at
/// once with contiguous, vectorizable inner loops.
#[inline]
// Index loops: each step reads one row of the factor and updates rows of `b` split apart.
#[allow(clippy::needless_range_loop)]
pub fn ldl_solve<S: Scalar, const N: usize>(factor: &[[S; N]; N], b: &mut [[S; N]; N]) {
    for i in 1..N {
        for k in 0..i {
            let l = factor[i][k];
            let (done, rest) = b.split_at_mut(i);
            for (x, y) in rest[0].iter_mut().zip(&done[k]) {
                *x = *x - l * *y;
            }
        }
    }
    for (i, row) in b.iter_mut().enumerate() {
        let dinv = factor[i][i];
        for x in row.iter_mut() {
            *x = *x * dinv;
        }
    }
    for i in (0..N).rev() {
        for k in i + 1..N {
            let l = factor[k][i];
            let (head, tail) = b.split_at_mut(k);
            for (x, y) in head[i].iter_mut().zip(&tail[0]) {
                *x = *x - l * *y;
            }
        }
    }
}

/// The forward-dynamics derivatives from what one generated function computes together: the
/// packed LDLᵀ factors of M, `q̈ = FD(q, q̇, τ)`, and `∂τ/∂q`, `∂τ/∂q̇` at that q̈.
#[inline]
pub fn forward_dynamics_derivatives_from_ldl<const N: usize>(
    factor: &[[f64; N]; N],
    qdd: [f64; N],
    dtau_dq: [[f64; N]; N],
    dtau_dqd: [[f64; N]; N],
) -> ForwardDynamicsDerivatives<N> {
    let mut out = ForwardDynamicsDerivatives {
        qdd,
        dqdd_dq: dtau_dq,
        dqdd_dqd: dtau_dqd,
        dqdd_dtau: core::array::from_fn(|i| core::array::from_fn(|j| f64::from(i == j))),
    };
    ldl_solve(factor, &mut out.dqdd_dq);
    ldl_solve(factor, &mut out.dqdd_dqd);
    ldl_solve(factor, &mut out.dqdd_dtau);
    for row in out.dqdd_dq.iter_mut().chain(out.dqdd_dqd.iter_mut()) {
        for x in row.iter_mut() {
            *x = -*x;
        }
    }
    out
}

/// Turns one state's `forward_dynamics_derivatives_flat` result, `[factors of M (n²), q̈ (n),
/// ∂τ/∂q (n²), ∂τ/∂q̇ (n²)]`, in place into `[q̈ (n), ∂q̈/∂q (n²), ∂q̈/∂q̇ (n²), ∂q̈/∂τ = M⁻¹
/// (n²)]`, matrices row-major: what the batched `forward_dynamics_derivatives_batch` entry
/// points run on each state after the lanes.
///
/// In f64 it performs the operations of [`forward_dynamics_derivatives_from_ldl`] in the same
/// order, so a batch equals the scalar `forward_dynamics_derivatives` bit for bit.
///
/// # Panics
/// If `flat` does not hold `3 n² + n` values.
#[inline]
pub fn forward_dynamics_derivatives_in_place<S: Scalar, const N: usize>(flat: &mut [S]) {
    let nn = N * N;
    assert_eq!(
        flat.len(),
        3 * nn + N,
        "forward-dynamics derivatives of {N} joints"
    );
    let matrix = |at: usize| -> [[S; N]; N] {
        core::array::from_fn(|i| core::array::from_fn(|j| flat[at + i * N + j]))
    };
    let factor = matrix(0);
    let qdd: [S; N] = core::array::from_fn(|i| flat[nn + i]);
    let mut dq = matrix(nn + N);
    let mut dqd = matrix(2 * nn + N);
    let mut dtau: [[S; N]; N] =
        core::array::from_fn(|i| core::array::from_fn(|j| S::c(f64::from(i == j))));
    ldl_solve(&factor, &mut dq);
    ldl_solve(&factor, &mut dqd);
    ldl_solve(&factor, &mut dtau);
    flat[..N].copy_from_slice(&qdd);
    let blocks = [(&dq, true), (&dqd, true), (&dtau, false)];
    for (b, (m, negate)) in blocks.into_iter().enumerate() {
        let at = N + b * nn;
        for (i, row) in m.iter().enumerate() {
            for (j, &x) in row.iter().enumerate() {
                flat[at + i * N + j] = if negate { -x } else { x };
            }
        }
    }
}

/// [`ldl_solve`] on flat row-major slices for an `n` known only at run time (interpreters):
/// solves `M X = B` in place for the n×n `b`, M given by its packed factors `factor` (n²).
///
/// # Panics
/// If `factor` or `b` is shorter than n².
pub fn ldl_solve_flat(n: usize, factor: &[f64], b: &mut [f64]) {
    for i in 1..n {
        for k in 0..i {
            let l = factor[i * n + k];
            let (done, rest) = b.split_at_mut(i * n);
            for (x, y) in rest[..n].iter_mut().zip(&done[k * n..(k + 1) * n]) {
                *x -= l * y;
            }
        }
    }
    for i in 0..n {
        let dinv = factor[i * n + i];
        for x in &mut b[i * n..(i + 1) * n] {
            *x *= dinv;
        }
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            let l = factor[k * n + i];
            let (head, tail) = b.split_at_mut(k * n);
            for (x, y) in head[i * n..(i + 1) * n].iter_mut().zip(&tail[..n]) {
                *x -= l * y;
            }
        }
    }
}
