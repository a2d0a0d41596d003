//! A robot file's symbolic expansion compiled to native code at run time ([`JitRobot`]): the
//! graph the generated code is emitted from, in the emitter's schedule, with the runtime's math.

use symdyn_generated::Function;
use symdyn_jit::JitRobot;

use super::{Args, Failure};

/// Evaluates `f` of `r` at one state.
pub(super) fn eval(
    r: &JitRobot,
    f: Function,
    a: &Args,
    out: &mut [&mut [f64]],
) -> Result<(), Failure> {
    r.eval(f, a, out).map_err(Failure::from)
}

/// Evaluates `f` of `r` at every state of a batch, through the lane functions.
pub(super) fn eval_batch(
    r: &JitRobot,
    f: Function,
    a: &Args,
    out: &mut [&mut [f64]],
) -> Result<(), Failure> {
    r.eval_batch(f, a, out).map_err(Failure::from)
}
