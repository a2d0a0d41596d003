//! The seeded generator of the tests: the runtime's [`SplitMix64`], with a `Vec` helper.

use symdyn_runtime::rng::SplitMix64;

/// The runtime's [`SplitMix64`] (every method of it through `Deref`), plus
/// [`vec`](Rng::vec): small, seeded, reproducible.
#[derive(Debug, Clone)]
pub struct Rng(SplitMix64);

impl Rng {
    /// A generator with the given seed (equal seeds give equal streams).
    pub fn new(seed: u64) -> Rng {
        Rng(SplitMix64::new(seed))
    }
    /// `n` values uniform in [lo, hi).
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.0.uniform(lo, hi)).collect()
    }
}

impl core::ops::Deref for Rng {
    type Target = SplitMix64;
    fn deref(&self) -> &SplitMix64 {
        &self.0
    }
}

impl core::ops::DerefMut for Rng {
    fn deref_mut(&mut self) -> &mut SplitMix64 {
        &mut self.0
    }
}

#[cfg(test)]
mod tests {
    use super::Rng;

    #[test]
    fn uniform_stays_in_range_and_covers_it() {
        let mut r = Rng::new(3);
        let xs: Vec<f64> = (0..10_000).map(|_| r.uniform(-2.0, 5.0)).collect();
        assert!(xs.iter().all(|&x| (-2.0..5.0).contains(&x)));
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        assert!((mean - 1.5).abs() < 0.1, "mean {mean}");
    }
}
