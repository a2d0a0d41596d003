//! The batched entry points of the robots generated with them (`Builder::batched`: Baxter's
//! left arm): M, C, G, M⁻¹ together and forward dynamics over many states, on the lanes the CPU
//! has, bit-identical to the scalar code.

use symdyn_generated::baxter_left;

use crate::arrays::Arg;
use crate::backend::Backend;
use crate::quantity::Quantity;
use crate::robot::RobotData;

const N: usize = 7;

/// An argument's states as joint arrays.
fn states(a: &Arg) -> &[[f64; N]] {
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
            let k = g.len() / N;
            let mut flat = vec![[0.0; baxter_left::DYNAMICS_LEN]; k];
            if baxter_left::dynamics_batch(states(&args[0]), states(&args[1]), &mut flat).is_err() {
                return false;
            }
            // dynamics_flat's layout: M (n²), C (n²), G (n), M⁻¹ (n²).
            let nn = N * N;
            for (i, d) in flat.iter().enumerate() {
                m[i * nn..(i + 1) * nn].copy_from_slice(&d[..nn]);
                c[i * nn..(i + 1) * nn].copy_from_slice(&d[nn..2 * nn]);
                g[i * N..(i + 1) * N].copy_from_slice(&d[2 * nn..2 * nn + N]);
                minv[i * nn..(i + 1) * nn].copy_from_slice(&d[2 * nn + N..]);
            }
            true
        }
        _ => false,
    }
}
