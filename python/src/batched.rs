//! The batched entry points of the robots generated with them (`Builder::batched`: Baxter's
//! left arm and the UR5): M, C, G, M⁻¹ together, forward and inverse dynamics, the bias,
//! gravity, M, the tool pose and Jacobian, the base regressor and the inverse- and
//! forward-dynamics derivatives over many states, on the lanes the CPU has,
//! bit-identical to the scalar code; and a robot file's JIT lane functions
//! ([`Evaluation::eval_batch`]).

use symdyn_session::{Backend, Evaluation, Evaluator, Function};

use crate::arrays::Arg;

/// States per call of `dynamics_batch`: its scratch (64 × 154 values) stays in L2.
const CHUNK: usize = 64;

/// Runs a batched entry point whose result per state is several blocks (`K` values: block i
/// has `outs[i].0` of them) in chunks of [`CHUNK`] states through a small scratch (it stays in
/// cache), copying each block into its result (`None`: a block the caller did not ask for).
/// Whether every chunk ran.
fn chunked<const K: usize>(
    states: usize,
    outs: &mut [(usize, Option<&mut Vec<f64>>)],
    mut run: impl FnMut(std::ops::Range<usize>, &mut [[f64; K]]) -> bool,
) -> bool {
    let mut flat = vec![[0.0; K]; CHUNK.min(states)];
    for start in (0..states).step_by(CHUNK) {
        let at = start..(start + CHUNK).min(states);
        let scratch = &mut flat[..at.len()];
        if !run(at, scratch) {
            return false;
        }
        for (j, values) in scratch.iter().enumerate() {
            let mut from = 0;
            for (len, out) in outs.iter_mut() {
                if let Some(out) = out {
                    let i = start + j;
                    out[i * *len..(i + 1) * *len].copy_from_slice(&values[from..from + *len]);
                }
                from += *len;
            }
        }
    }
    true
}

/// The batched evaluation of `q` for one robot module; whether it ran.
macro_rules! batched {
    ($m:ident, $q:expr, $args:expr, $buffers:expr) => {{
        use symdyn_generated::$m as r;
        const N: usize = r::DOF;
        let args: &[Arg] = $args;
        let st = |i: usize| -> &[[f64; N]] { args[i].values.as_chunks::<N>().0 };
        match ($q, $buffers) {
            (Function::ForwardDynamics, [out]) => {
                r::forward_dynamics_batch(st(0), st(1), st(2), out.as_chunks_mut().0).is_ok()
            }
            (Function::InverseDynamics, [out]) => {
                r::inverse_dynamics_batch(st(0), st(1), st(2), out.as_chunks_mut().0).is_ok()
            }
            (Function::Bias, [out]) => r::bias_batch(st(0), st(1), out.as_chunks_mut().0).is_ok(),
            (Function::Gravity, [out]) => r::gravity_batch(st(0), out.as_chunks_mut().0).is_ok(),
            (Function::MassMatrix, [out]) => {
                r::mass_matrix_batch(st(0), out.as_chunks_mut().0).is_ok()
            }
            (Function::BaseRegressor, [out]) => {
                r::base_regressor_batch(st(0), st(1), st(2), out.as_chunks_mut().0).is_ok()
            }
            (Function::Dynamics, [m, c, g, minv]) => {
                let (q, qd) = (st(0), st(1));
                let nn = N * N;
                let mut outs = [(nn, Some(m)), (nn, Some(c)), (N, Some(g)), (nn, Some(minv))];
                chunked::<{ r::DYNAMICS_LEN }>(q.len(), &mut outs, |at, flat| {
                    r::dynamics_batch(&q[at.clone()], &qd[at], flat).is_ok()
                })
            }
            (Function::InverseDynamicsDerivatives, [dq, dqd]) => {
                let (q, qd, qdd) = (st(0), st(1), st(2));
                let nn = N * N;
                let mut outs = [(nn, Some(dq)), (nn, Some(dqd))];
                chunked::<{ r::INVERSE_DYNAMICS_DERIVATIVES_LEN }>(
                    q.len(),
                    &mut outs,
                    |at, flat| {
                        let (a, b, c) = (&q[at.clone()], &qd[at.clone()], &qdd[at]);
                        r::inverse_dynamics_derivatives_batch(a, b, c, flat).is_ok()
                    },
                )
            }
            (Function::ForwardDynamicsDerivatives, [dq, dqd, dtau]) => {
                let (q, qd, tau) = (st(0), st(1), st(2));
                let nn = N * N;
                // q̈ leads each state's values; the method returns only the derivatives.
                let mut outs = [(N, None), (nn, Some(dq)), (nn, Some(dqd)), (nn, Some(dtau))];
                chunked::<{ r::FORWARD_DYNAMICS_DERIVATIVES_LEN }>(
                    q.len(),
                    &mut outs,
                    |at, flat| {
                        let (a, b, c) = (&q[at.clone()], &qd[at.clone()], &tau[at]);
                        r::forward_dynamics_derivatives_batch(a, b, c, flat).is_ok()
                    },
                )
            }
            (Function::ToolPose, [pose]) => {
                let q = st(0);
                let mut outs = [(16, Some(pose)), (6 * N, None)];
                chunked::<{ r::TOOL_POSE_JACOBIAN_LEN }>(q.len(), &mut outs, |at, flat| {
                    r::tool_pose_jacobian_batch(&q[at], flat).is_ok()
                })
            }
            (Function::ToolJacobian, [jacobian]) => {
                let q = st(0);
                let mut outs = [(16, None), (6 * N, Some(jacobian))];
                chunked::<{ r::TOOL_POSE_JACOBIAN_LEN }>(q.len(), &mut outs, |at, flat| {
                    r::tool_pose_jacobian_batch(&q[at], flat).is_ok()
                })
            }
            _ => false,
        }
    }};
}

/// Evaluates `q` over the batch through a batched entry point into `buffers`, if the robot has
/// one for it; returns whether it did (else the caller loops over the states).
pub fn try_batched(robot: &Evaluator, f: Function, args: &[Arg], buffers: &mut [Vec<f64>]) -> bool {
    let r = match &robot.backend {
        Backend::Compiled(r) => r,
        // A robot file's JIT: its lane functions (an error falls back to the state-by-state
        // loop, which names the state).
        Backend::Jit(_) => {
            let mut state: [&[f64]; 4] = [&[]; 4];
            for (slot, a) in state.iter_mut().zip(args) {
                *slot = &a.values;
            }
            let mut outs: [&mut [f64]; 4] = Default::default();
            for (slot, b) in outs.iter_mut().zip(buffers.iter_mut()) {
                *slot = b;
            }
            let results = f.outputs().len();
            let (args, outs) = (&state[..args.len()], &mut outs[..results]);
            return matches!(
                Evaluation::new(robot).eval_batch(f, args, outs),
                Some(Ok(()))
            );
        }
        _ => return false,
    };
    match r.name() {
        "baxter_left" => batched!(baxter_left, f, args, buffers),
        "ur5" => batched!(ur5, f, args, buffers),
        _ => false,
    }
}
