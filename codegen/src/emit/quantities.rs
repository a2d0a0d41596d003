//! The functions generated for a robot, as specifications: M, C, G, the bias, M⁻¹ and forward
//! dynamics (robots with a regular M), friction, the regressors, kinematics and derivatives,
//! each named after its entry in the runtime's catalogue (`symdyn_runtime::Function`). The
//! robot module ([`super::robot`]) and the batches ([`super::batch`]) both emit from this list.

use symdyn_runtime::Function;

use crate::dynamics::Expansion;

use super::spec::{FnSpec, Input, Output};

/// The function specifications of a robot, with their op counts.
pub fn function_specs(e: &Expansion) -> Vec<FnSpec> {
    let n = e.n;
    let q = Input {
        name: "q",
        first_var: 0,
        len: n,
    };
    let qd = Input {
        name: "qd",
        first_var: n as u32,
        len: n,
    };
    let tau = Input {
        name: "tau",
        first_var: 2 * n as u32,
        len: n,
    };
    let conv = "Matrices are row-major: `m[i][j]` is row i, column j.";
    // A structurally singular M has no inverse: M⁻¹, forward dynamics and `dynamics` (which
    // includes M⁻¹) are not generated for it.
    let regular = !e.minv.is_empty();
    let mut specs = vec![
        FnSpec {
            name: Function::MassMatrix.name().into(),
            doc: vec!["Mass matrix M(q) (kg·m², symmetric positive semi-definite; the drives' armature is on its diagonal).".into(), conv.into()],
            inputs: vec![q.clone()],
            output: Output::Matrix(n),
            roots: e.m.clone(),
        },
        FnSpec {
            name: Function::CoriolisMatrix.name().into(),
            doc: vec![
                "Coriolis matrix C(q, q̇) from Christoffel symbols of the first kind, so that Ṁ − 2C is skew-symmetric.".into(),
                conv.into(),
            ],
            inputs: vec![q.clone(), qd.clone()],
            output: Output::Matrix(n),
            roots: e.c.clone(),
        },
        FnSpec {
            name: Function::Gravity.name().into(),
            doc: vec!["Gravity vector G(q) = ∂V/∂q (N·m or N).".into()],
            inputs: vec![q.clone()],
            output: Output::Vector(n),
            roots: e.g.clone(),
        },
    ];
    specs.push(FnSpec {
        name: Function::Bias.name().into(),
        doc: vec![
            "Bias vector C(q, q̇) q̇ + G(q): the torque that holds the arm at zero acceleration."
                .into(),
        ],
        inputs: vec![q.clone(), qd.clone()],
        output: Output::Vector(n),
        roots: e.bias.clone(),
    });
    if regular {
        let [minv, fd, aba, together] = forward_specs(e, &q, &qd, tau);
        specs.insert(3, minv);
        specs.extend([fd, aba, together]);
    }
    specs.extend(friction_specs(e, &qd));
    specs.extend(super::regressor::specs(e));
    // Kinematics and derivatives (`Kinematics`, `Derivatives`) are generated for robots with
    // forward dynamics: the forward-dynamics derivatives need the LDLᵀ of a regular M.
    if regular {
        specs.extend(super::derived::kinematics_specs(e));
        specs.extend(super::derived::derivative_specs(e));
    }
    specs
}

/// M⁻¹, forward dynamics and `dynamics` (M, C, G and M⁻¹ together): the functions that only a
/// robot with a regular mass matrix has.
fn forward_specs(e: &Expansion, q: &Input, qd: &Input, tau: Input) -> [FnSpec; 4] {
    let n = e.n;
    let conv = "Matrices are row-major: `m[i][j]` is row i, column j.";
    let mut all = e.m.clone();
    all.extend(&e.c);
    all.extend(&e.g);
    all.extend(&e.minv);
    [
        FnSpec {
            name: Function::MassMatrixInverse.name().into(),
            doc: vec![
                "Inverse mass matrix M⁻¹(q), through an unrolled LDLᵀ factorization of M.".into(),
                conv.into(),
            ],
            inputs: vec![q.clone()],
            output: Output::Matrix(n),
            roots: e.minv.clone(),
        },
        FnSpec {
            name: Function::ForwardDynamics.name().into(),
            doc: vec!["Forward dynamics q̈ = M⁻¹(τ − C q̇ − G − F) with joint friction F, solved through the LDLᵀ factors of M.".into()],
            inputs: vec![q.clone(), qd.clone(), tau.clone()],
            output: Output::Vector(n),
            roots: e.qdd.clone(),
        },
        FnSpec {
            name: "forward_dynamics_aba".into(),
            doc: vec!["The same forward dynamics by the articulated-body algorithm (M never formed): the alternative `symdyn bench` times against `forward_dynamics`, which is cheaper on the robots here.".into()],
            inputs: vec![q.clone(), qd.clone(), tau],
            output: Output::Vector(n),
            roots: e.qdd_aba.clone(),
        },
        FnSpec {
            name: Function::Dynamics.name().into(),
            doc: vec!["M, C, G and M⁻¹ together, sharing their common subexpressions.".into()],
            inputs: vec![q.clone(), qd.clone()],
            output: Output::Dynamics(n),
            roots: all,
        },
    ]
}

/// The friction functions (every robot has them, zero for joints without friction).
fn friction_specs(e: &Expansion, qd: &Input) -> [FnSpec; 2] {
    let n = e.n;
    [
        FnSpec {
            name: Function::Friction.name().into(),
            doc: vec!["Joint friction F(q̇) = viscous ⊙ q̇ + coulomb ⊙ sign(q̇), with sign(0) = 0 (N·m or N).".into()],
            inputs: vec![qd.clone()],
            output: Output::Vector(n),
            roots: e.friction.clone(),
        },
        FnSpec {
            name: "friction_smooth".into(),
            doc: vec!["Smooth joint friction viscous ⊙ q̇ + coulomb ⊙ tanh(q̇ / ε), for integrators (N·m or N).".into()],
            inputs: vec![qd.clone()],
            output: Output::Vector(n),
            roots: e.friction_smooth.clone(),
        },
    ]
}
