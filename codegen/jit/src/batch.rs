//! The slices of a batch ([`crate::JitRobot::eval_batch`]): their lengths checked, each
//! result's length per state, and the inputs of [`LANES`] states gathered into the layout of
//! the lane functions.

use symdyn_runtime::{Argument, CallError, Counts, DimensionError, Function};

use crate::LANES;

/// The most results a catalogue function has.
const MAX_RESULTS: usize = 4;

/// The length per state of each result of a function.
pub(crate) struct Sizes {
    len: usize,
    v: [usize; MAX_RESULTS],
}

impl Sizes {
    /// The lengths of `f`'s results for a robot of counts `c`.
    pub fn of(f: Function, c: Counts) -> Sizes {
        let mut v = [0; MAX_RESULTS];
        let mut len = 0;
        for (slot, o) in v.iter_mut().zip(f.outputs()) {
            *slot = o.shape.dims(c).len();
            len += 1;
        }
        Sizes { len, v }
    }
}

impl std::ops::Deref for Sizes {
    type Target = [usize];
    fn deref(&self) -> &[usize] {
        &self.v[..self.len]
    }
}

fn dim(argument: &'static str, expected: usize, found: usize) -> CallError {
    CallError::Dimension(DimensionError {
        argument,
        expected,
        found,
    })
}

/// The number of states of a batch of `f` for a robot of counts `c`, every slice
/// checked against it (the arguments' count and lengths first, as [`crate::JitRobot::eval`]
/// checks them, then the results').
pub(crate) fn check(
    f: Function,
    c: Counts,
    args: &[&[f64]],
    out: &[&mut [f64]],
) -> Result<usize, CallError> {
    if args.len() != f.arguments().len() {
        return Err(dim("args", f.arguments().len(), args.len()));
    }
    let n = c.joints;
    let sizes = Sizes::of(f, c);
    if out.len() != sizes.len() {
        return Err(dim("out", sizes.len(), out.len()));
    }
    // The states: the first argument's, else (no argument) the first result's.
    let states = match (args.first(), out.first(), sizes.first()) {
        (Some(a), ..) => a.len() / n.max(1),
        (None, Some(o), Some(&len)) => o.len() / len.max(1),
        _ => 0,
    };
    for (a, v) in f.arguments().iter().zip(args) {
        if v.len() != states * n {
            return Err(dim(a.name(), states * n, v.len()));
        }
    }
    for ((o, s), &len) in f.outputs().iter().zip(out).zip(sizes.iter()) {
        if s.len() != states * len {
            return Err(dim(o.name, states * len, s.len()));
        }
    }
    Ok(states)
}

/// Copies the arguments of states `s..s + LANES` into `inputs`: lane `l`'s graph inputs
/// `[q | q̇ | τ | q̈]` at `inputs[l · 4n..][..4n]` (the blocks `f` does not read stay as they
/// are: the lane function does not read them).
pub(crate) fn gather(f: Function, n: usize, args: &[&[f64]], s: usize, inputs: &mut [f64]) {
    for l in 0..LANES {
        let lane = &mut inputs[l * 4 * n..(l + 1) * 4 * n];
        for (a, v) in f.arguments().iter().zip(args) {
            let block = match a {
                Argument::Q => 0,
                Argument::Qd => 1,
                Argument::Tau => 2,
                Argument::Qdd => 3,
            };
            lane[block * n..(block + 1) * n].copy_from_slice(&v[(s + l) * n..(s + l + 1) * n]);
        }
    }
}
