//! Gaussian samples for reproducible measurement noise and perturbed plants, drawn from the
//! runtime's seeded generator ([`SplitMix64`]).

use symdyn_runtime::rng::SplitMix64;

/// The runtime's [`SplitMix64`] with a Box–Muller normal sampler (the second deviate of each
/// pair is kept for the next call).
#[derive(Debug, Clone)]
pub struct Rng {
    bits: SplitMix64,
    spare: Option<f64>,
}

impl Rng {
    /// A generator from a seed (equal seeds give equal streams).
    pub fn new(seed: u64) -> Self {
        Self {
            bits: SplitMix64::new(seed),
            spare: None,
        }
    }

    /// Next 64 random bits (the parameter perturbations of the `numeric` feature draw them).
    #[cfg_attr(not(feature = "numeric"), allow(dead_code))]
    pub fn next_u64(&mut self) -> u64 {
        self.bits.next_u64()
    }

    /// Uniform in (0, 1) ([`SplitMix64::unit_open`]).
    pub fn uniform(&mut self) -> f64 {
        self.bits.unit_open()
    }

    /// Standard normal sample.
    pub fn normal(&mut self) -> f64 {
        if let Some(x) = self.spare.take() {
            return x;
        }
        let r = (-2.0 * self.uniform().ln()).sqrt();
        let phi = 2.0 * std::f64::consts::PI * self.uniform();
        self.spare = Some(r * phi.sin());
        r * phi.cos()
    }
}
