//! Symbolic expansion of the Euler–Lagrange equations of a [`Model`] into an expression graph.
//!
//! `τ = M(q) q̈ + C(q, q̇) q̇ + G(q)` with
//! - M(q) from the composite-rigid-body form of `Σ mᵢ Jᵥᵢᵀ Jᵥᵢ + Jωᵢᵀ Rᵢ Iᵢ Rᵢᵀ Jωᵢ`
//!   (`mass.rs`; each entry is that sum, grouped by the bodies outboard of both joints);
//! - G(q) = ∂V/∂q by symbolic differentiation of the potential energy (`gravity.rs`);
//! - C(q, q̇) from the Christoffel symbols of the first kind (`coriolis.rs`);
//! - the armature of each drive added to M's diagonal, joint friction F(q̇) and its smooth
//!   variant (`friction.rs`);
//! - M⁻¹ and forward dynamics `M⁻¹(τ − C q̇ − G − F)` through an unrolled LDLᵀ factorization
//!   (`ldl.rs`), only for models whose M is regular ([`Model::has_forward_dynamics`]);
//! - the same forward dynamics by the articulated-body algorithm (`aba.rs`), the measured
//!   alternative to the LDLᵀ solve.
//!
//! All quantities live in one [`Graph`], so they share subexpressions (sin/cos of each joint,
//! rotations, composite inertias).

mod aba;
mod base;
mod bias;
mod coriolis;
mod coupled;
mod derivatives;
mod frames;
mod friction;
mod gravity;
mod kinematics;
mod ldl;
mod mass;
mod regressor;
mod rnea_derivatives;
mod roots;
mod spatial;
mod sym;

pub use base::BaseParameters;
pub use derivatives::{Constructions, DynamicsDerivatives, JacobianConstruction};
pub use frames::ToolKinematics;

use crate::expr::{Graph, Id, Var};
use crate::model::Model;

/// The symbolic dynamics of a model: handles into [`Expansion::graph`].
///
/// Variables: `q_i` is `Var(i)`, `q̇_i` is `Var(n + i)`, `τ_i` is `Var(2n + i)`, and the
/// joint accelerations of inverse dynamics `q̈_i` are `Var(3n + i)`.
#[derive(Debug, Clone)]
pub struct Expansion {
    /// The expression graph holding everything.
    pub graph: Graph,
    /// Degrees of freedom.
    pub n: usize,
    /// Joint positions.
    pub q: Vec<Id>,
    /// Joint velocities.
    pub qd: Vec<Id>,
    /// Joint torques (inputs of forward dynamics).
    pub tau: Vec<Id>,
    /// Mass matrix, row-major n×n (symmetric entries are the same node).
    pub m: Vec<Id>,
    /// Christoffel Coriolis matrix, row-major n×n.
    pub c: Vec<Id>,
    /// Gravity vector.
    pub g: Vec<Id>,
    /// Potential energy V(q).
    pub potential: Id,
    /// Inverse mass matrix, row-major n×n; empty when M is structurally singular.
    pub minv: Vec<Id>,
    /// Bias vector C q̇ + G.
    pub bias: Vec<Id>,
    /// Forward dynamics M⁻¹(τ − C q̇ − G − F) through the LDLᵀ factors of M (`ldl.rs`); empty
    /// when M is structurally singular.
    pub qdd: Vec<Id>,
    /// The same forward dynamics by the articulated-body algorithm (`aba.rs`), M never formed:
    /// the measured alternative (more operations on the robots here, see
    /// docs/src/benchmarks/dynamics.md).
    pub qdd_aba: Vec<Id>,
    /// Joint accelerations (inputs of inverse dynamics and its derivatives).
    pub qdd_in: Vec<Id>,
    /// Poses, tool Jacobian and its drift term.
    pub kinematics: ToolKinematics,
    /// Inverse dynamics, its derivatives, and the parts of the forward-dynamics derivatives.
    pub derivatives: DynamicsDerivatives,
    /// Joint friction F(q̇) = viscous ⊙ q̇ + coulomb ⊙ sign(q̇).
    pub friction: Vec<Id>,
    /// Smooth joint friction viscous ⊙ q̇ + coulomb ⊙ tanh(q̇ / ε).
    pub friction_smooth: Vec<Id>,
    /// Regressor Y(q, q̇, q̈) of the rigid-body torques, row-major n × 10n (`τ − armature ⊙ q̈
    /// = Y π`).
    pub regressor: Vec<Id>,
    /// The base parameters: Y_b is the columns `base.columns` of Y.
    pub base: BaseParameters,
}

/// Variable of `q_i`.
pub fn q_var(i: usize) -> Var {
    Var(i as u32)
}
/// Variable of `q̇_i`.
pub fn qd_var(n: usize, i: usize) -> Var {
    Var((n + i) as u32)
}
/// Variable of `τ_i`.
pub fn tau_var(n: usize, i: usize) -> Var {
    Var((2 * n + i) as u32)
}

/// Variable of `q̈_i` (inverse dynamics).
pub fn qdd_var(n: usize, i: usize) -> Var {
    Var((3 * n + i) as u32)
}

/// The values of the graph's variables at one state, for [`Expansion::evaluate`]: each block
/// is a joint vector, and an empty block stands for zeros (a function that does not read it).
#[derive(Debug, Clone, Copy, Default)]
pub struct GraphInputs<'a> {
    /// Joint positions q.
    pub q: &'a [f64],
    /// Joint velocities q̇.
    pub qd: &'a [f64],
    /// Joint torques τ (forward dynamics and its derivatives).
    pub tau: &'a [f64],
    /// Joint accelerations q̈ (inverse dynamics, its derivatives and the regressors).
    pub qdd: &'a [f64],
}

/// A block of [`GraphInputs`] that is neither empty nor one value per joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("`{block}` has length {found}, the robot needs {expected} (or none)")]
pub struct InputLengthError {
    /// The block: `q`, `qd`, `tau` or `qdd`.
    pub block: &'static str,
    /// Its length.
    pub found: usize,
    /// The robot's joint count.
    pub expected: usize,
}

impl Expansion {
    /// Evaluates `roots` at `inputs` by interpreting the graph: the one place that knows the
    /// interpreter's variable layout `[q | q̇ | τ | q̈]` ([`q_var`], [`qd_var`], [`tau_var`],
    /// [`qdd_var`]). The values are those the emitted code computes, operation for operation.
    pub fn evaluate(
        &self,
        roots: &[Id],
        inputs: &GraphInputs,
    ) -> Result<Vec<f64>, InputLengthError> {
        let n = self.n;
        let mut vars = vec![0.0; 4 * n];
        let blocks = [
            ("q", inputs.q),
            ("qd", inputs.qd),
            ("tau", inputs.tau),
            ("qdd", inputs.qdd),
        ];
        for (k, (block, v)) in blocks.into_iter().enumerate() {
            match v.len() {
                0 => {}
                len if len == n => vars[k * n..(k + 1) * n].copy_from_slice(v),
                found => {
                    return Err(InputLengthError {
                        block,
                        found,
                        expected: n,
                    });
                }
            }
        }
        Ok(self.graph.eval(roots, &vars))
    }
}

impl Expansion {
    /// `(∂τ/∂q, ∂τ/∂q̇)` of `model` (the model this expansion is of) by the analytic
    /// Newton–Euler derivatives with every spatial quantity in body `frame`'s coordinates,
    /// whichever construction `derivatives` holds: for measuring and testing the construction
    /// the generator did not keep. Built on this graph from the chain quantities [`expand`]
    /// built (hash-consing returns their nodes).
    pub fn analytic_jacobians(&mut self, model: &Model, frame: usize) -> (Vec<Id>, Vec<Id>) {
        let g = &mut self.graph;
        let chain = model.chain();
        let qc = coupled::chain_values(g, model, &self.q, true);
        let qdc = coupled::chain_values(g, model, &self.qd, false);
        let qddc = coupled::chain_values(g, model, &self.qdd_in, false);
        let links = kinematics::joint_transforms(g, chain, &qc);
        let own = mass::composite(g, chain, &links).own;
        let at = rnea_derivatives::ChainState {
            chain,
            links: &links,
            own: &own,
            qd: &qdc,
            qdd: &qddc,
        };
        let on_chain = rnea_derivatives::rnea_derivatives(g, &at, frame);
        let d = coupled::jacobians(g, model, on_chain);
        (d.dtau_dq, d.dtau_dqd)
    }
}

/// The LDLᵀ factors of `m`, M⁻¹, and forward dynamics `M⁻¹(τ − bias − friction)` through them.
fn forward_solve(
    g: &mut Graph,
    m: &[Id],
    tau: &[Id],
    bias: &[Id],
    friction: &[Id],
) -> (ldl::Ldl, Vec<Id>, Vec<Id>) {
    let n = tau.len();
    let ldl = ldl::Ldl::factor(g, m, n);
    let minv = ldl.inverse(g);
    let rhs: Vec<Id> = (0..n)
        .map(|i| {
            let t = g.sub(tau[i], bias[i]);
            g.sub(t, friction[i])
        })
        .collect();
    let qdd = ldl.solve(g, &rhs);
    (ldl, minv, qdd)
}

/// Expands the dynamics of `model` symbolically.
pub fn expand(model: &Model) -> Expansion {
    let n = model.dof();
    let mut g = Graph::new();
    let q: Vec<Id> = (0..n).map(|i| g.var(q_var(i))).collect();
    let qd: Vec<Id> = (0..n).map(|i| g.var(qd_var(n, i))).collect();
    let tau: Vec<Id> = (0..n).map(|i| g.var(tau_var(n, i))).collect();

    let qdd_in: Vec<Id> = (0..n).map(|i| g.var(qdd_var(n, i))).collect();
    // The chain (with mimic joints: every moving joint) at its joints' values, each quantity
    // reduced to the coordinates (`coupled`; the identity without mimic joints).
    let chain = model.chain();
    let qc = coupled::chain_values(&mut g, model, &q, true);
    let qdc = coupled::chain_values(&mut g, model, &qd, false);
    let qddc = coupled::chain_values(&mut g, model, &qdd_in, false);
    let links = kinematics::joint_transforms(&mut g, chain, &qc);
    let crba = mass::composite(&mut g, chain, &links);
    let m = friction::with_armature(&mut g, chain, &crba.mass_matrix);
    let m = coupled::congruence(&mut g, model, &m);
    let potential = gravity::potential_energy(&mut g, chain, &links, &crba);
    let gvec = gravity::gravity_vector(&mut g, potential, n);
    let c = coriolis::christoffel_matrix(&mut g, &m, &q, &qd, n);
    let bias = bias::bias_vector(&mut g, chain, &links, &crba.own, &qdc);
    let bias = coupled::forces(&mut g, model, &bias);
    let fr = friction::friction(&mut g, chain, &qdc);
    let fr = coupled::forces(&mut g, model, &fr);
    let friction_smooth = friction::friction_smooth(&mut g, chain, &qdc);
    let friction_smooth = coupled::forces(&mut g, model, &friction_smooth);
    let kin = frames::tool_kinematics(&mut g, model, &links, &qd);
    // τ = M q̈ + C q̇ + G with the armature on M's diagonal (friction is separate, F(q̇)).
    let rigid = bias::inverse_dynamics(&mut g, chain, &links, &crba.own, &qdc, &qddc);
    let tau_id = friction::plus_armature(&mut g, chain, &rigid, &qddc);
    let tau_id = coupled::forces(&mut g, model, &tau_id);
    let regressor = regressor::regressor(&mut g, chain, &links, &qdc, &qddc);
    let cols = regressor.len() / chain.dof();
    let regressor = coupled::rows(&mut g, model, &regressor, cols);
    let base = base::base_parameters(&g, model, &regressor);
    // A singular M has no LDLᵀ factors (a zero pivot would fold into 1/0 constants), so it
    // has no M⁻¹, forward dynamics or their derivatives.
    let (minv, qdd, derivs) = if model.has_forward_dynamics() {
        let (ldl, minv, qdd) = forward_solve(&mut g, &m, &tau, &bias, &fr);
        let at = rnea_derivatives::ChainState {
            chain,
            links: &links,
            own: &crba.own,
            qd: &qdc,
            qdd: &qddc,
        };
        let mut d = derivatives::dynamics_derivatives(&mut g, model, &at, (tau_id, &c), &ldl, &qdd);
        // Forward dynamics sees τ − F: ∂F/∂q̇ = diag(viscous) (Coulomb friction's derivative
        // is zero away from q̇ = 0) joins ∂τ/∂q̇ there.
        friction::add_viscous_diagonal(&mut g, model, &mut d.fd_dtau_dqd);
        (minv, qdd, d)
    } else {
        (
            Vec::new(),
            Vec::new(),
            derivatives::DynamicsDerivatives::only_inverse(tau_id),
        )
    };
    // The articulated-body algorithm needs a joint per coordinate: a chain with mimic joints
    // has no articulated inertias of its own, and its `forward_dynamics_aba` is the LDLᵀ solve.
    let qdd_aba = if !model.has_forward_dynamics() {
        Vec::new()
    } else if model.coupling().is_some() {
        qdd.clone()
    } else {
        aba::forward_dynamics(&mut g, model, &links, &crba.own, &qd, &tau, &fr)
    };

    Expansion {
        graph: g,
        n,
        q,
        qd,
        tau,
        m,
        c,
        g: gvec,
        potential,
        minv,
        bias,
        qdd,
        qdd_aba,
        qdd_in,
        kinematics: kin,
        derivatives: derivs,
        friction: fr,
        friction_smooth,
        regressor,
        base,
    }
}
