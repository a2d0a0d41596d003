//! The batched entry points of the robots generated with them (`Builder::batched`: Baxter's
//! left arm): M, C, G, M⁻¹ together and forward dynamics over many states, on the lanes the CPU
//! has, bit-identical to the scalar code.

use symdyn_generated::baxter_left;

use crate::arrays::Arg;
use crate::backend::Backend;
use crate::quantity::Quantity;
use crate::robot::RobotData;

const N: usize = 7;

/// States per call of `dynamics_batch`: its scratch (64 × 154 values) stays in L2.
const CHUNK: usize = 64;

/// An argument's states as joint arrays.
fn states<'a>(a: &'a Arg<'_>) -> &'a [[f64; N]] {
    a.values.as_chunks::<N>().0
}

/// Evaluates `q` over the batch through a batched entry point into `buffers`, if the robot has
/// one for it; returns whether it did (else the caller loops over the states).
pub fn try_batched(robot: &RobotData, q: Quantity, args: &[Arg], buffers: &mut [Vec<f64>]) -> bool {
    let Backend::Compiled(r) = robot.backend else {
        return false;
    };
    if r.name() != "baxter_left" {
        return false;
    }
    match (q, buffers) {
        (Quantity::ForwardDynamics, [qdd]) => {
            let out = qdd.as_chunks_mut::<N>().0;
            baxter_left::forward_dynamics_batch(
                states(&args[0]),
                states(&args[1]),
                states(&args[2]),
                out,
            )
            .is_ok()
        }
        (Quantity::Dynamics, [m, c, g, minv]) => {
            // Through a small scratch of CHUNK states (it stays in cache), scattered into the
            // four results: dynamics_flat's layout is M (n²), C (n²), G (n), M⁻¹ (n²).
            let nn = N * N;
            let (q, qd) = (states(&args[0]), states(&args[1]));
            let mut flat = vec![[0.0; baxter_left::DYNAMICS_LEN]; CHUNK.min(q.len())];
            for (start, (qc, qdc)) in (0..)
                .step_by(CHUNK)
                .zip(q.chunks(CHUNK).zip(qd.chunks(CHUNK)))
            {
                let scratch = &mut flat[..qc.len()];
                if baxter_left::dynamics_batch(qc, qdc, scratch).is_err() {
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
}
