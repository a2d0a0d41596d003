//! A robot file's symbolic expansion, interpreted: the graph the generated code is emitted
//! from, evaluated node by node ([`Expansion::evaluate`]).

use symdyn_codegen::dynamics::{Expansion, GraphInputs};
use symdyn_generated::{Argument, Function};

use super::{Args, Failure, wrong_outputs};

/// The graph's inputs of `f` at one state.
fn inputs<'a>(f: Function, a: &Args<'a>) -> GraphInputs<'a> {
    let mut g = GraphInputs::default();
    for (arg, v) in f.arguments().iter().zip(a) {
        match arg {
            Argument::Q => g.q = v,
            Argument::Qd => g.qd = v,
            Argument::Tau => g.tau = v,
            Argument::Qdd => g.qdd = v,
        }
    }
    g
}

/// Evaluates `f` of `e` at one state.
pub(super) fn eval(
    e: &Expansion,
    f: Function,
    a: &Args,
    out: &mut [&mut [f64]],
) -> Result<(), Failure> {
    let inputs = inputs(f, a);
    if f == Function::ForwardDynamicsDerivatives {
        return forward_dynamics_derivatives(e, &inputs, out);
    }
    let values = e.evaluate(&e.catalogue_roots(f), &inputs)?;
    if out.iter().map(|o| o.len()).sum::<usize>() != values.len() {
        return Err(wrong_outputs(f));
    }
    let mut at = 0;
    for o in out.iter_mut() {
        o.copy_from_slice(&values[at..at + o.len()]);
        at += o.len();
    }
    Ok(())
}

/// ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ exactly as the generated wrapper computes them: the graph's ∂τ/∂x at
/// q̈ = FD(q, q̇, τ), solved with its LDLᵀ factors.
fn forward_dynamics_derivatives(
    e: &Expansion,
    inputs: &GraphInputs,
    out: &mut [&mut [f64]],
) -> Result<(), Failure> {
    let n = e.n;
    let [dq, dqd, dtau] = out else {
        return Err(wrong_outputs(Function::ForwardDynamicsDerivatives));
    };
    let x = &e.derivatives;
    let factor = e.evaluate(&x.ldl_factor, inputs)?;
    for (o, roots) in [(&mut **dq, &x.fd_dtau_dq), (&mut **dqd, &x.fd_dtau_dqd)] {
        let v = e.evaluate(roots, inputs)?;
        if o.len() != v.len() {
            return Err(wrong_outputs(Function::ForwardDynamicsDerivatives));
        }
        o.copy_from_slice(&v);
        symdyn_generated::ldl_solve_flat(n, &factor, o);
        o.iter_mut().for_each(|v| *v = -*v);
    }
    for (k, v) in dtau.iter_mut().enumerate() {
        *v = f64::from(k / n == k % n);
    }
    symdyn_generated::ldl_solve_flat(n, &factor, dtau);
    Ok(())
}
