//! The normal deviates behind the random restarts and the synthetic noise, drawn from the
//! runtime's seeded generator ([`SplitMix64`]): the same stream on every platform.

use symdyn_runtime::rng::SplitMix64;

/// The runtime's [`SplitMix64`] with Box–Muller normals.
#[derive(Debug, Clone)]
pub(crate) struct Rng(SplitMix64);

impl Rng {
    /// A generator with the given seed (equal seeds give equal streams).
    pub(crate) fn new(seed: u64) -> Rng {
        Rng(SplitMix64::new(seed))
    }

    /// Uniform in [0, 1).
    pub(crate) fn unit(&mut self) -> f64 {
        self.0.unit()
    }

    /// Uniform in [lo, hi).
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform(lo, hi)
    }

    /// A standard normal deviate (Box–Muller; one of the pair is dropped so that each call
    /// depends only on the stream position, not on a cached half).
    pub(crate) fn normal(&mut self) -> f64 {
        // 1 − u ∈ (0, 1]: the logarithm is finite.
        let u = 1.0 - self.unit();
        let v = self.unit();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}
