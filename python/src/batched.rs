//! The batched entry points of the robots generated with them (`Builder::batched`: Baxter's
//! left arm and the UR5): M, C, G, M⁻¹ together, forward and inverse dynamics, the bias,
//! gravity, M and the base regressor over many states, on the lanes the CPU has,
//! bit-identical to the scalar code.

use crate::arrays::Arg;
use crate::backend::Backend;
use crate::quantity::Quantity;
use crate::robot::RobotData;

/// States per call of `dynamics_batch`: its scratch (64 × 154 values) stays in L2.
const CHUNK: usize = 64;

/// The batched evaluation of `q` for one robot module; whether it ran.
macro_rules! batched {
    ($m:ident, $q:expr, $args:expr, $buffers:expr) => {{
        use symdyn_generated::$m as r;
        const N: usize = r::DOF;
        let args: &[Arg] = $args;
        let st = |i: usize| -> &[[f64; N]] { args[i].values.as_chunks::<N>().0 };
        match ($q, $buffers) {
            (Quantity::ForwardDynamics, [out]) => {
                r::forward_dynamics_batch(st(0), st(1), st(2), out.as_chunks_mut().0).is_ok()
            }
            (Quantity::InverseDynamics, [out]) => {
                r::inverse_dynamics_batch(st(0), st(1), st(2), out.as_chunks_mut().0).is_ok()
            }
            (Quantity::Bias, [out]) => r::bias_batch(st(0), st(1), out.as_chunks_mut().0).is_ok(),
            (Quantity::Gravity, [out]) => r::gravity_batch(st(0), out.as_chunks_mut().0).is_ok(),
            (Quantity::MassMatrix, [out]) => {
                r::mass_matrix_batch(st(0), out.as_chunks_mut().0).is_ok()
            }
            (Quantity::BaseRegressor, [out]) => {
                r::base_regressor_batch(st(0), st(1), st(2), out.as_chunks_mut().0).is_ok()
            }
            (Quantity::Dynamics, [m, c, g, minv]) => {
                // Through a small scratch of CHUNK states (it stays in cache), scattered into
                // the four results: the layout is M (n²), C (n²), G (n), M⁻¹ (n²).
                let nn = N * N;
                let (q, qd) = (st(0), st(1));
                let mut flat = vec![[0.0; r::DYNAMICS_LEN]; CHUNK.min(q.len())];
                for (start, (qc, qdc)) in (0..)
                    .step_by(CHUNK)
                    .zip(q.chunks(CHUNK).zip(qd.chunks(CHUNK)))
                {
                    let scratch = &mut flat[..qc.len()];
                    if r::dynamics_batch(qc, qdc, scratch).is_err() {
                        return false;
                    }
                    for (j, d) in scratch.iter().enumerate() {
                        let i = start + j;
                        m[i * nn..(i + 1) * nn].copy_from_slice(&d[..nn]);
                        c[i * nn..(i + 1) * nn].copy_from_slice(&d[nn..2 * nn]);
                        g[i * N..(i + 1) * N].copy_from_slice(&d[2 * nn..2 * nn + N]);
                        minv[i * nn..(i + 1) * nn].copy_from_slice(&d[2 * nn + N..]);
                    }
                }
                true
            }
            _ => false,
        }
    }};
}

/// Evaluates `q` over the batch through a batched entry point into `buffers`, if the robot has
/// one for it; returns whether it did (else the caller loops over the states).
pub fn try_batched(robot: &RobotData, q: Quantity, args: &[Arg], buffers: &mut [Vec<f64>]) -> bool {
    let Backend::Compiled(r) = robot.backend else {
        return false;
    };
    match r.name() {
        "baxter_left" => batched!(baxter_left, q, args, buffers),
        "ur5" => batched!(ur5, q, args, buffers),
        _ => false,
    }
}
