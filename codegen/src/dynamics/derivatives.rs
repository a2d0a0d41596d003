//! Analytic derivatives of inverse dynamics, and what forward dynamics needs for its own.
//!
//! `τ(q, q̇, q̈)` is the symbolic Newton–Euler graph of [`super::bias::inverse_dynamics`]
//! (∂τ/∂q̈ is M itself). ∂τ/∂q and ∂τ/∂q̇ have two constructions, and the generator keeps the
//! one with fewer operations for each robot ([`JacobianConstruction`]):
//!
//! - the analytic Newton–Euler derivatives (`rnea_derivatives.rs`): O(n) spatial quantities
//!   per joint and a dot product or two per pair of joints, reduced to the coordinates by the
//!   mimic coupling (`Aᵀ J A`); the fewer on 7-joint arms (Baxter 4.7k against 6.8k);
//! - [`symbolic_jacobians`]: ∂τ/∂qⱼ as one [`Derivatives`] pass per variable over the
//!   Newton–Euler graph, and ∂τ/∂q̇ as `2 C(q, q̇)` for the Christoffel C (`C(q, q̇) q̇ =
//!   Σ Γᵢₖₗ q̇ₖ q̇ₗ` with Γ symmetric in (k, l), so `∂(C q̇)ᵢ/∂q̇ⱼ = 2 Cᵢⱼ`); the fewer on some
//!   6-joint arms whose DH frames fold the recursion's derivatives (the Puma 560). It is also
//!   the test oracle of the other.
//!
//! Forward dynamics is differentiated through `∂q̈/∂x = −M⁻¹ ∂τ/∂x` at `q̈ = FD(q, q̇, τ)`.
//! Substituting the symbolic q̈ into the *derivatives* (not differentiating through it) adds
//! only the FD graph itself, and M⁻¹ is never expanded: the generated function returns the
//! packed LDLᵀ factors alongside, and the run time solves with them column by column.

use std::collections::HashMap;

use crate::expr::{Derivatives, Graph, Id, Var};

use super::coupled;
use super::ldl::Ldl;
use super::rnea_derivatives::{ChainState, RneaDerivatives, rnea_derivatives};
use super::{q_var, qdd_var};
use crate::model::Model;

/// How a robot's ∂τ/∂q and ∂τ/∂q̇ are built: whichever takes fewer operations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JacobianConstruction {
    /// The analytic Newton–Euler derivatives with every quantity in body `frame`'s coordinates
    /// (0-based).
    Analytic {
        /// The body whose frame the spatial quantities are expressed in.
        frame: usize,
    },
    /// The symbolic derivative of the Newton–Euler graph by each qⱼ, and `2 C`.
    Symbolic,
}

impl std::fmt::Display for JacobianConstruction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            JacobianConstruction::Analytic { frame } => write!(
                f,
                "the analytic Newton–Euler derivatives in body {frame}'s frame"
            ),
            JacobianConstruction::Symbolic => {
                write!(
                    f,
                    "the symbolic derivative of Newton–Euler by q and 2 C(q, q̇)"
                )
            }
        }
    }
}

/// The frames the analytic construction is tried in: every body's. Bodies 0 and 1 are the
/// cheapest on the compiled-in robots, but not everywhere (the 10-joint example arm's is
/// body 2's, the SCARA example's too), and a trial costs a copy of the graph and one pass.
fn frames(joints: usize) -> std::ops::Range<usize> {
    0..joints
}

/// `(∂τ/∂q, ∂τ/∂q̇)` in the coordinates of `model` by whichever construction makes `cost` (the
/// operations of the function they feed, on a graph holding them) smallest: each candidate is
/// built on a copy of the graph and scored, and the cheapest is built on `g` (ties go to the
/// analytic one). `tau` is the Newton–Euler τ on the q̈ variables and `christoffel` the
/// coordinates' C, for the symbolic candidate.
fn cheapest_jacobians(
    g: &mut Graph,
    model: &Model,
    at: &ChainState,
    (tau, christoffel): (&[Id], &[Id]),
    cost: impl Fn(&mut Graph, &RneaDerivatives) -> usize,
) -> (RneaDerivatives, JacobianConstruction) {
    let n = model.dof();
    let build = |g: &mut Graph, how: JacobianConstruction| match how {
        JacobianConstruction::Analytic { frame } => {
            let chain = rnea_derivatives(g, at, frame);
            coupled::jacobians(g, model, chain)
        }
        JacobianConstruction::Symbolic => {
            let (dtau_dq, dtau_dqd) = symbolic_jacobians(g, n, tau, christoffel);
            RneaDerivatives { dtau_dq, dtau_dqd }
        }
    };
    let frames = frames(at.links.len());
    let candidates = frames
        .map(|frame| JacobianConstruction::Analytic { frame })
        .chain([JacobianConstruction::Symbolic]);
    let cheapest = candidates
        .min_by_key(|&how| {
            let mut trial = g.clone();
            let d = build(&mut trial, how);
            cost(&mut trial, &d)
        })
        .expect("the symbolic construction is always a candidate");
    (build(g, cheapest), cheapest)
}

/// Which construction each derivative function was built by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Constructions {
    /// `inverse_dynamics_derivatives`'.
    pub inverse: JacobianConstruction,
    /// `forward_dynamics_derivatives`' (its ∂τ/∂x at q̈ = FD(q, q̇, τ), with the LDLᵀ factors).
    pub forward: JacobianConstruction,
}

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
    /// How each function's ∂τ/∂q and ∂τ/∂q̇ were built (`None` without forward dynamics, which
    /// has neither).
    pub construction: Option<Constructions>,
}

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
            construction: None,
        }
    }
}

/// The n×n Jacobian of `f` with respect to the variables `vars`, row-major.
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

/// The oracle: `(∂τ/∂q, ∂τ/∂q̇)` as the symbolic derivative of the Newton–Euler graph `tau`
/// by each qⱼ and as `2 C` of the `christoffel` matrix (n×n, row-major).
pub fn symbolic_jacobians(
    g: &mut Graph,
    n: usize,
    tau: &[Id],
    christoffel: &[Id],
) -> (Vec<Id>, Vec<Id>) {
    let qs: Vec<Var> = (0..n).map(q_var).collect();
    let dtau_dq = jacobian(g, tau, &qs);
    let two = g.c(2.0);
    let dtau_dqd: Vec<Id> = christoffel.iter().map(|&c| g.mul(two, c)).collect();
    (dtau_dq, dtau_dqd)
}

/// Inverse dynamics `tau` (built on q̈ variables) with its Jacobians, and the forward-dynamics
/// derivatives from the factorization `ldl` of M and the symbolic forward dynamics `fd_qdd`:
/// each function's Jacobians by the construction that takes it the fewest operations (for
/// forward dynamics, counted with the factors and q̈ it returns and the substitution of q̈).
/// `at` is the chain's state for the analytic pass and `christoffel` the coordinates' C for
/// the symbolic one.
pub fn dynamics_derivatives(
    g: &mut Graph,
    model: &Model,
    at: &ChainState,
    (tau, christoffel): (Vec<Id>, &[Id]),
    ldl: &Ldl,
    fd_qdd: &[Id],
) -> DynamicsDerivatives {
    let n = model.dof();
    let ldl_factor = ldl.packed(g);
    let at_fd: HashMap<Var, Id> = (0..n).map(|i| (qdd_var(n, i), fd_qdd[i])).collect();
    let symbolic = (&tau[..], christoffel);
    let (id, inverse) = cheapest_jacobians(g, model, at, symbolic, |g, d| {
        g.count(&[&d.dtau_dq[..], &d.dtau_dqd[..]].concat()).total()
    });
    let (fd, forward) = cheapest_jacobians(g, model, at, symbolic, |g, d| {
        let dq = g.substitute(&d.dtau_dq, &at_fd);
        let dqd = g.substitute(&d.dtau_dqd, &at_fd);
        g.count(&[&ldl_factor[..], fd_qdd, &dq, &dqd].concat())
            .total()
    });
    let fd_dtau_dq = g.substitute(&fd.dtau_dq, &at_fd);
    let fd_dtau_dqd = g.substitute(&fd.dtau_dqd, &at_fd);
    DynamicsDerivatives {
        inverse_dynamics: tau,
        dtau_dq: id.dtau_dq,
        dtau_dqd: id.dtau_dqd,
        ldl_factor,
        fd_dtau_dq,
        fd_dtau_dqd,
        construction: Some(Constructions { inverse, forward }),
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use symdyn_runtime::rng::SplitMix64;

    use super::*;
    use crate::dynamics::{Expansion, GraphInputs, expand};

    /// Every robot file of the repository (compiled-in robots, test fixtures with mimic
    /// couplings, the examples): DH and URDF, revolute and prismatic joints, armature.
    fn robot_files() -> Vec<std::path::PathBuf> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let dirs = [
            "generated/robots",
            "tests/robots",
            "tests/robots/mimic",
            "examples/robots",
        ];
        let mut files: Vec<_> = dirs
            .iter()
            .flat_map(|d| std::fs::read_dir(root.join("..").join(d)).unwrap())
            .map(|entry| entry.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        assert!(files.len() >= 14, "{files:?}");
        files
    }

    /// ∂τ/∂q then ∂τ/∂q̇ by the analytic pass in body `frame`'s coordinates.
    fn analytic(e: &mut Expansion, model: &Model, frame: usize) -> Vec<Id> {
        let (dq, dqd) = e.analytic_jacobians(model, frame);
        [dq, dqd].concat()
    }

    /// The analytic Newton–Euler derivatives, in every body's frame, equal the symbolic
    /// derivative of the Newton–Euler graph (∂τ/∂q) and twice the Christoffel C (∂τ/∂q̇) to
    /// 1e-12 at random states of every robot file with forward dynamics; and each derivative
    /// function is built by the construction its doc names, the one of the tried ones that
    /// takes it the fewest operations.
    #[test]
    fn the_analytic_derivatives_equal_the_symbolic_ones_in_every_frame() {
        let mut rng = SplitMix64::new(0xD7A0);
        let mut checked = 0;
        for file in robot_files() {
            let model = crate::model::load_robot_file(&file).unwrap();
            if !model.has_forward_dynamics() {
                continue;
            }
            let mut e = expand(&model);
            let n = e.n;
            let d = e.derivatives.clone();
            let (dq, dqd) = symbolic_jacobians(&mut e.graph, n, &d.inverse_dynamics, &e.c);
            let oracle = [dq, dqd].concat();
            let frames = model.chain().dof();
            let candidates: Vec<Vec<Id>> =
                (0..frames).map(|f| analytic(&mut e, &model, f)).collect();
            for _ in 0..5 {
                let mut draw = || -> Vec<f64> { (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect() };
                let (q, qd, qdd) = (draw(), draw(), draw());
                let at = GraphInputs {
                    q: &q,
                    qd: &qd,
                    qdd: &qdd,
                    ..GraphInputs::default()
                };
                let o = e.evaluate(&oracle, &at).unwrap();
                assert_eq!(o.len(), 2 * n * n);
                for (frame, roots) in candidates.iter().enumerate() {
                    let a = e.evaluate(roots, &at).unwrap();
                    assert_eq!(a.len(), o.len(), "{file:?}, frame {frame}");
                    for (k, (x, y)) in a.iter().zip(&o).enumerate() {
                        let err = (x - y).abs() / y.abs().max(1.0);
                        assert!(
                            err <= 1e-12,
                            "{file:?}, frame {frame}: entry {k}: {x} against {y}"
                        );
                    }
                }
            }
            check_choice(&mut e, &d, &candidates, &oracle, &file);
            checked += 1;
        }
        assert!(checked >= 12, "{checked} robots with forward dynamics");
    }

    /// The constructions `d` names are the cheapest of those tried, for each function: the
    /// inverse-dynamics derivatives by their own count, the forward-dynamics ones with the LDLᵀ
    /// factors and q̈ they return and q̈ substituted (`candidates[f]` is the analytic pass in
    /// body f's frame, `oracle` the symbolic one; ∂τ/∂q then ∂τ/∂q̇).
    fn check_choice(
        e: &mut Expansion,
        d: &DynamicsDerivatives,
        candidates: &[Vec<Id>],
        oracle: &[Id],
        file: &Path,
    ) {
        let n = e.n;
        let at_fd: HashMap<Var, Id> = (0..n).map(|i| (qdd_var(n, i), e.qdd[i])).collect();
        let tried: Vec<(JacobianConstruction, &[Id])> = frames(candidates.len())
            .map(|frame| {
                (
                    JacobianConstruction::Analytic { frame },
                    &candidates[frame][..],
                )
            })
            .chain([(JacobianConstruction::Symbolic, oracle)])
            .collect();
        let mut inverse = Vec::new();
        let mut forward = Vec::new();
        for &(how, roots) in &tried {
            inverse.push((e.graph.count(roots).total(), how));
            let at = e.graph.substitute(roots, &at_fd);
            let all = [&d.ldl_factor[..], &e.qdd, &at].concat();
            forward.push((e.graph.count(&all).total(), how));
        }
        let cheapest = |c: &[(usize, JacobianConstruction)]| c.iter().map(|x| x.0).min();
        let named =
            |c: &[(usize, JacobianConstruction)], how| c.iter().find(|x| x.1 == how).map(|x| x.0);
        let chosen = d.construction.expect("a robot with forward dynamics");
        assert_eq!(
            named(&inverse, chosen.inverse),
            cheapest(&inverse),
            "{file:?} {inverse:?}"
        );
        assert_eq!(
            named(&forward, chosen.forward),
            cheapest(&forward),
            "{file:?} {forward:?}"
        );
        let kept = [&d.dtau_dq[..], &d.dtau_dqd[..]].concat();
        assert_eq!(
            Some(e.graph.count(&kept).total()),
            cheapest(&inverse),
            "{file:?}"
        );
        let all: Vec<usize> = candidates
            .iter()
            .map(|c| e.graph.count(c).total())
            .collect();
        eprintln!(
            "{file:?}: symbolic {}, analytic by frame {all:?}; kept {chosen:?}",
            e.graph.count(oracle).total()
        );
    }
}
