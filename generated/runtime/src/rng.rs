//! A seeded generator for reproducible tests and studies.
//!
//! [`SplitMix64`] (Steele, Lea and Flood's generator, as in `java.util.SplittableRandom`) is
//! small, fast and the same stream on every platform: equal seeds give equal numbers, bit for
//! bit, so a random test, a synthetic measurement or a study's figure is reproducible from its
//! seed. It is not cryptographic. Every symdyn crate that draws random numbers (test states,
//! measurement noise, perturbed plants, excitation restarts, the samples of the generator's base
//! parameters and of the model's singularity check) draws them from this one generator.

/// SplitMix64: a 64-bit state advanced by a fixed odd increment and mixed into each output.
///
/// ```
/// use symdyn_runtime::rng::SplitMix64;
/// let mut a = SplitMix64::new(7);
/// let mut b = SplitMix64::new(7);
/// assert_eq!(a.next_u64(), b.next_u64());
/// let x = a.uniform(-1.0, 2.0);
/// assert!((-1.0..2.0).contains(&x));
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator with the given seed (equal seeds give equal streams).
    pub const fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1): the top 53 bits of [`next_u64`](Self::next_u64) over 2⁵³.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in (0, 1) (never 0 or 1, so that its logarithm is finite): the top 53 bits of
    /// [`next_u64`](Self::next_u64) plus one half, over 2⁵³.
    pub fn unit_open(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi): `lo + (hi − lo) · unit()`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// `N` values uniform in [lo, hi), in order.
    pub fn array<const N: usize>(&mut self, lo: f64, hi: f64) -> [f64; N] {
        core::array::from_fn(|_| self.uniform(lo, hi))
    }
}

#[cfg(test)]
mod tests {
    use super::SplitMix64;

    /// The reference stream of SplitMix64 from seed 0 (as published with the algorithm).
    #[test]
    fn the_stream_is_splitmix64() {
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(r.next_u64(), 0x06C4_5D18_8009_454F);
    }

    #[test]
    fn uniforms_stay_in_range() {
        let mut r = SplitMix64::new(3);
        for _ in 0..10_000 {
            let x = r.uniform(-2.0, 5.0);
            assert!((-2.0..5.0).contains(&x));
            let u = r.unit_open();
            assert!(u > 0.0 && u < 1.0);
        }
    }
}
