//! SplitMix64, the seeded generator behind every random road.
//!
//! `s ← s + 0x9E3779B97F4A7C15`, then
//! `z = (s ⊕ (s ≫ 30)) · 0xBF58476D1CE4E5B9`,
//! `z = (z ⊕ (z ≫ 27)) · 0x94D049BB133111EB`, output `z ⊕ (z ≫ 31)`
//! (G. L. Steele, D. Lea and C. H. Flood, "Fast splittable pseudorandom
//! number generators", OOPSLA 2014; S. Vigna's reference `splitmix64.c`,
//! prng.di.unimi.it). Integer arithmetic only, so a seed gives the same
//! numbers on every machine; it is part of the road's contract and must not
//! change between releases.

/// The generator's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// Seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`: the top 53 bits over `2^53`, exactly.
    pub fn next_unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}
