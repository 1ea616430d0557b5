//! A tiny deterministic generator for unit tests: the same stream on every platform and no
//! dependency, for tests that only need numbers spread over an interval.

/// A 64-bit linear congruential generator (Knuth's MMIX constants) seeded by its state.
pub(crate) struct Lcg(pub(crate) u64);

impl Lcg {
    /// The next number, uniform in `[0, 1)` (the state's top 53 bits).
    pub(crate) fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The next number, uniform in `[a, b)`.
    pub(crate) fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}
