//! O'Neill's PCG32 random number generator (PCG-XSH-RR with 64-bit state).
//!
//! The state advances by a 64-bit linear congruential step
//!
//! sₖ₊₁ = a·sₖ + c (mod 2⁶⁴), a = 6364136223846793005, c odd (the *stream*),
//!
//! and each output is a permutation of the old state: an xorshift of the high bits followed
//! by a random rotation (XSH RR) chosen by the top five bits. The period is 2⁶⁴ for every one
//! of the 2⁶³ streams.
//!
//! Because the step is affine, k steps compose into one affine map sₖ = Aₖ·s₀ + Cₖ with
//! Aₖ = aᵏ and Cₖ = c·(aᵏ − 1)/(a − 1), which [`Pcg32::advance`] evaluates by repeated
//! squaring in O(log k) (Brown's jump-ahead). This is what makes counter-based sampling
//! possible: the value at position k of a stream is reachable without generating the k − 1
//! values before it.
//!
//! Sources: M. E. O'Neill, "PCG: A Family of Simple Fast Space-Efficient Statistically Good
//! Algorithms for Random Number Generation", HMC-CS-2014-0905 (2014), and the reference
//! implementation `pcg32_random_r` / `pcg32_srandom_r` in pcg-c-basic; F. B. Brown, "Random
//! Number Generation with Arbitrary Strides", Trans. Am. Nucl. Soc. 71 (1994); pbrt-v4's
//! `RNG::Advance` (Pharr, Jakob and Humphreys, *Physically Based Rendering*, 4th ed., §B.2).

/// The LCG multiplier a.
const MULT: u64 = 6_364_136_223_846_793_005;
/// The reference implementation's default state (`PCG32_INITIALIZER`).
const DEFAULT_STATE: u64 = 0x853c_49e6_748f_ea9b;
/// The reference implementation's default increment (`PCG32_INITIALIZER`).
const DEFAULT_INC: u64 = 0xda3e_39cb_94b9_5bdb;
/// 2⁻²⁴, the spacing of the floats returned by [`Pcg32::next_f32`].
const F32_UNIT: f32 = 1.0 / (1u32 << 24) as f32;

/// O'Neill's PCG32 (XSH RR, 64-bit state, selectable stream).
///
/// Bit-compatible with `pcg32_srandom_r` / `pcg32_random_r` of the reference pcg-c-basic
/// implementation: `Pcg32::new(42, 54)` yields `0xa15c02b7, 0x7b47f409, 0xba1d3330, …`.
///
/// ```
/// use strahl_sampling::Pcg32;
///
/// let mut rng = Pcg32::new(42, 54);
/// assert_eq!(rng.next_u32(), 0xa15c_02b7);
///
/// // Jump ahead: skipping 1000 values equals drawing them.
/// let mut a = Pcg32::new(7, 3);
/// let mut b = a.clone();
/// a.advance(1000);
/// for _ in 0..1000 {
///     b.next_u32();
/// }
/// assert_eq!(a, b);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pcg32 {
    state: u64,
    inc: u64,
}

impl Default for Pcg32 {
    /// The reference implementation's `PCG32_INITIALIZER` state and stream.
    fn default() -> Self {
        Self {
            state: DEFAULT_STATE,
            inc: DEFAULT_INC,
        }
    }
}

impl Pcg32 {
    /// A generator at the start of stream `stream` seeded with `seed`, exactly as the
    /// reference `pcg32_srandom_r(rng, seed, stream)`.
    ///
    /// Only the low 63 bits of `stream` select the stream (the increment is `2·stream + 1`).
    #[must_use]
    #[inline]
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = Self {
            state: 0,
            inc: (stream << 1) | 1,
        };
        rng.step();
        rng.state = rng.state.wrapping_add(seed);
        rng.step();
        rng
    }

    #[inline]
    fn step(&mut self) {
        self.state = self.state.wrapping_mul(MULT).wrapping_add(self.inc);
    }

    /// The next uniformly distributed 32-bit value.
    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.step();
        // Truncation to the low 32 bits is the XSH step of the reference implementation.
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// The next float uniformly distributed in [0, 1): the 24 high bits of
    /// [`next_u32`](Self::next_u32) times 2⁻²⁴.
    ///
    /// Every result is a multiple of 2⁻²⁴, exactly representable, and at most 1 − 2⁻²⁴, so
    /// 1.0 is never returned.
    #[inline]
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * F32_UNIT
    }

    /// Skips `delta` outputs in O(log delta) time: afterwards the generator is in the same state
    /// as after `delta` calls of [`next_u32`](Self::next_u32).
    ///
    /// Since the period is 2⁶⁴, `advance(delta.wrapping_neg())` steps back by `delta`.
    pub fn advance(&mut self, mut delta: u64) {
        // Accumulate the affine map s ↦ acc_mult·s + acc_plus of `delta` steps by squaring the
        // one-step map cur_mult·s + cur_plus.
        let mut cur_mult = MULT;
        let mut cur_plus = self.inc;
        let mut acc_mult = 1u64;
        let mut acc_plus = 0u64;
        while delta > 0 {
            if delta & 1 == 1 {
                acc_mult = acc_mult.wrapping_mul(cur_mult);
                acc_plus = acc_plus.wrapping_mul(cur_mult).wrapping_add(cur_plus);
            }
            cur_plus = cur_mult.wrapping_add(1).wrapping_mul(cur_plus);
            cur_mult = cur_mult.wrapping_mul(cur_mult);
            delta >>= 1;
        }
        self.state = acc_mult.wrapping_mul(self.state).wrapping_add(acc_plus);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_f32_extremes() {
        // A state whose next output is u32::MAX would give the largest float: check the
        // arithmetic directly.
        assert_eq!((u32::MAX >> 8) as f32 * F32_UNIT, 1.0 - F32_UNIT);
        assert!((u32::MAX >> 8) as f32 * F32_UNIT < 1.0);
        assert_eq!(0.0 * F32_UNIT, 0.0);
    }

    #[test]
    fn advance_backwards() {
        let mut a = Pcg32::new(1, 2);
        let b = a.clone();
        a.advance(12345);
        a.advance(12345u64.wrapping_neg());
        assert_eq!(a, b);
    }
}
