//! Analytic derivatives of inverse dynamics, and what forward dynamics needs for its own.
//!
//! `τ(q, q̇, q̈)` is the symbolic Newton–Euler graph of [`super::bias::inverse_dynamics`];
//! ∂τ/∂qⱼ is one [`Derivatives`] pass per variable over that one graph, so the passes share
//! every node they have in common through hash-consing (∂τ/∂q̈ is M itself).
//!
//! ∂τ/∂q̇ is `2 C(q, q̇)` for the Christoffel C: `C(q, q̇) q̇ = Σ Γᵢₖₗ q̇ₖ q̇ₗ` with Γ symmetric in
//! (k, l), so `∂(C q̇)ᵢ/∂q̇ⱼ = 2 Σₗ Γᵢⱼₗ q̇ₗ = 2 Cᵢⱼ`. C is already the symbolic derivative of M, and
//! reusing it costs n² multiplications, where differentiating the Newton–Euler graph by q̇ costs
//! more than twice C itself (4.7k against 2.0k operations on Baxter).
//!
//! Forward dynamics is differentiated through `∂q̈/∂x = −M⁻¹ ∂τ/∂x` at `q̈ = FD(q, q̇, τ)`.
//! Substituting the symbolic q̈ into the *derivatives* (not differentiating through it) adds
//! only the FD graph itself, and M⁻¹ is never expanded: the generated function returns the
//! packed LDLᵀ factors alongside, and the run time solves with them column by column.

use std::collections::HashMap;

use crate::expr::{Derivatives, Graph, Id, Var};

use super::ldl::Ldl;
use super::{q_var, qdd_var};

/// Handles of the derivative outputs.
#[derive(Debug, Clone)]
pub struct DynamicsDerivatives {
    /// `τ(q, q̇, q̈)` with q̈ the input variables `qdd_var`.
    pub inverse_dynamics: Vec<Id>,
    /// `∂τᵢ/∂qⱼ` at index `i · n + j`.
    pub dtau_dq: Vec<Id>,
    /// `∂τᵢ/∂q̇ⱼ` at index `i · n + j`.
    pub dtau_dqd: Vec<Id>,
    /// The LDLᵀ factors of M packed row-major: L below the diagonal, 1/Dⱼ on it.
    pub ldl_factor: Vec<Id>,
    /// `∂τ/∂q` at `q̈ = FD(q, q̇, τ)` (a function of q, q̇, τ).
    pub fd_dtau_dq: Vec<Id>,
    /// `∂τ/∂q̇` at `q̈ = FD(q, q̇, τ)`.
    pub fd_dtau_dqd: Vec<Id>,
}

/// The n×n Jacobian of `f` with respect to the variables `vars`, row-major.
impl DynamicsDerivatives {
    /// For a robot without forward dynamics: inverse dynamics only, no derivatives.
    pub fn only_inverse(tau: Vec<Id>) -> DynamicsDerivatives {
        DynamicsDerivatives {
            inverse_dynamics: tau,
            dtau_dq: Vec::new(),
            dtau_dqd: Vec::new(),
            ldl_factor: Vec::new(),
            fd_dtau_dq: Vec::new(),
            fd_dtau_dqd: Vec::new(),
        }
    }
}

fn jacobian(g: &mut Graph, f: &[Id], vars: &[Var]) -> Vec<Id> {
    let n = f.len();
    let zero = g.zero();
    let mut out = vec![zero; n * vars.len()];
    for (j, &v) in vars.iter().enumerate() {
        let mut d = Derivatives::partial(g, v);
        for (i, &fi) in f.iter().enumerate() {
            out[i * vars.len() + j] = d.of(g, fi);
        }
    }
    out
}

/// Differentiates `tau` (built on q̈ variables) and prepares the forward-dynamics derivatives
/// from the factorization `ldl` of M and the symbolic forward dynamics `fd_qdd`.
pub fn dynamics_derivatives(
    g: &mut Graph,
    n: usize,
    tau: Vec<Id>,
    christoffel: &[Id],
    ldl: &Ldl,
    fd_qdd: &[Id],
) -> DynamicsDerivatives {
    let qs: Vec<Var> = (0..n).map(q_var).collect();
    let dtau_dq = jacobian(g, &tau, &qs);
    let two = g.c(2.0);
    let dtau_dqd: Vec<Id> = christoffel.iter().map(|&c| g.mul(two, c)).collect();
    let at_fd: HashMap<Var, Id> = (0..n).map(|i| (qdd_var(n, i), fd_qdd[i])).collect();
    let fd_dtau_dq = g.substitute(&dtau_dq, &at_fd);
    let fd_dtau_dqd = g.substitute(&dtau_dqd, &at_fd);
    DynamicsDerivatives {
        inverse_dynamics: tau,
        dtau_dq,
        dtau_dqd,
        ldl_factor: ldl.packed(g),
        fd_dtau_dq,
        fd_dtau_dqd,
    }
}
