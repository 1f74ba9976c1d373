//! Uniform deviates read from the random stream in blocks.
//!
//! `rng.random::<f64>()` (rand 0.9's `StandardUniform`) takes one `next_u64` and keeps its 53
//! high bits: `(u >> 11) · 2⁻⁵³`. A hot loop that needs several of them with nothing drawn in
//! between (the PSO move's r1, r2, under a boundary rule that draws nothing) reads its words with
//! one `fill_bytes` into a stack buffer instead, and converts them with the same formula. (DE's
//! crossover draws were tried this way and were not faster: they stay one by one.)
//!
//! For rand_core's `BlockRng` (ChaCha8, the default, and every ChaCha generator) and for every
//! generator whose `fill_bytes` is `rand_core::impls::fill_bytes_via_next`, `fill_bytes` of
//! `8·k` bytes gives, little-endian, exactly the `k` words that `k` calls of `next_u64` give,
//! from any position in the block (the tests below check it across block boundaries and after an
//! odd number of `next_u32` draws), so the numbers are the same bits as drawn one by one. For a
//! user's generator whose `fill_bytes` is not its `next_u64` stream the run is still seeded and
//! deterministic (serial and parallel alike), with different numbers.

use crate::handling::BoundaryHandling;
use rand::Rng;

/// Words read per `fill_bytes` (512 bytes of stack).
pub(crate) const WORDS: usize = 64;

/// rand 0.9's `StandardUniform` for `f64`: the 53 high bits of `u`, times 2⁻⁵³, in [0, 1).
#[inline(always)]
pub(crate) fn unit(u: u64) -> f64 {
    // `u >> 11 < 2⁵³`: the conversion is exact, and so is the product by a power of two.
    (u >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A stack buffer of up to [`WORDS`] random words, filled with one `fill_bytes`; one buffer
/// serves a whole generation (it is zeroed once).
#[derive(Debug)]
pub(crate) struct Words {
    words: [[u8; 8]; WORDS],
}

impl Words {
    /// An empty buffer.
    #[inline(always)]
    pub(crate) fn new() -> Self {
        Self {
            words: [[0; 8]; WORDS],
        }
    }

    /// Reads `n ≤ WORDS` words from `rng` (the next `n` values of `next_u64`, for the generators
    /// of the module docs, little-endian: convert each with [`unit_le`]).
    #[inline(always)]
    pub(crate) fn fill<R: Rng + ?Sized>(&mut self, rng: &mut R, n: usize) -> &[[u8; 8]] {
        let words = &mut self.words[..n];
        rng.fill_bytes(words.as_flattened_mut());
        words
    }
}

/// [`unit`] of a little-endian word.
#[inline(always)]
pub(crate) fn unit_le(w: [u8; 8]) -> f64 {
    unit(u64::from_le_bytes(w))
}

/// Whether `rule` draws random numbers (for a coordinate outside the box): a loop that may call
/// it cannot read its uniforms ahead in a block. Exhaustive, so that a new rule must answer.
#[inline(always)]
pub(crate) fn draws(rule: BoundaryHandling) -> bool {
    match rule {
        BoundaryHandling::Clamp | BoundaryHandling::Reflect => false,
        BoundaryHandling::Resample => true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngCore, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// `fill_bytes` of 8·k bytes gives the k words of k `next_u64` calls, from every offset in
    /// ChaCha8's 64-word block (odd ones after a `next_u32`), across block boundaries, for every
    /// k up to 3 blocks' worth; and the conversion is `random::<f64>()`'s bit for bit.
    #[test]
    fn block_reads_are_the_per_draw_stream() {
        for skip in 0..130usize {
            for k in [1usize, 2, 3, 31, 32, 33, 63, 64] {
                let mut a = ChaCha8Rng::seed_from_u64(11);
                for _ in 0..skip {
                    a.next_u32();
                }
                let mut b = a.clone();
                let mut words = Words::new();
                let out = words.fill(&mut a, k);
                assert_eq!(out.len(), k);
                for (t, &w) in out.iter().enumerate() {
                    let (x, y): (f64, f64) = (unit_le(w), b.random());
                    assert_eq!(x.to_bits(), y.to_bits(), "skip {skip}, k {k}, word {t}");
                }
                // Both streams are left at the same position.
                assert_eq!(a.next_u32(), b.next_u32(), "skip {skip}, k {k}");
            }
        }
    }

    /// The conversion's edge values: 0 → 0, all ones → the largest f64 below 1.
    #[test]
    fn unit_edges() {
        assert_eq!(unit(0).to_bits(), 0.0f64.to_bits());
        assert_eq!(
            unit(u64::MAX).to_bits(),
            (1.0 - f64::EPSILON / 2.0).to_bits()
        );
        assert_eq!(unit(1 << 11).to_bits(), 2f64.powi(-53).to_bits());
    }
}
