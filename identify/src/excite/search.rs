//! Derivative-free local search: compass (coordinate pattern) search.
//!
//! The condition number is not smooth in the coefficients (the largest and smallest singular
//! values switch), so gradient methods stall; compass search needs only comparisons, never
//! leaves a better point for a worse one, and is deterministic.

/// Minimizes `f` from `x` (updated in place) with at most `budget` evaluations, starting with
/// steps of `step` along each coordinate and halving them after a sweep that finds no
/// improvement, down to `min_step`. Returns the best value and the evaluations used.
pub(crate) fn compass(
    f: &mut dyn FnMut(&[f64]) -> f64,
    x: &mut [f64],
    fx: f64,
    step: f64,
    min_step: f64,
    budget: usize,
) -> (f64, usize) {
    let mut best = fx;
    let mut used = 0;
    let mut step = step;
    while step >= min_step && used < budget {
        let mut improved = false;
        for i in 0..x.len() {
            for dir in [1.0, -1.0] {
                if used >= budget {
                    return (best, used);
                }
                let old = x[i];
                x[i] = old + dir * step;
                let v = f(x);
                used += 1;
                if v < best {
                    best = v;
                    improved = true;
                    break;
                }
                x[i] = old;
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    (best, used)
}
