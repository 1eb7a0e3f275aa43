//! 64-bit integer hashing used to derive independent random streams from pixel coordinates,
//! sample indices and seeds.
//!
//! [`mix64`] is the finaliser of splitmix64, which is David Stafford's "Mix13" variant of
//! MurmurHash3's `fmix64`:
//!
//! z ← (z ⊕ (z ≫ 30))·0xbf58476d1ce4e5b9, z ← (z ⊕ (z ≫ 27))·0x94d049bb133111eb, z ← z ⊕ (z ≫ 31).
//!
//! Each step is invertible, so `mix64` is a bijection on `u64` with full avalanche (every
//! input bit flips every output bit with probability ≈ ½).
//!
//! Sources: D. Stafford, "Better Bit Mixing — Improving on MurmurHash3's 64-bit Finalizer"
//! (2011); G. L. Steele, D. Lea and C. H. Flood, "Fast Splittable Pseudorandom Number
//! Generators", OOPSLA 2014 (splitmix64).

/// The 64-bit golden ratio 2⁶⁴/φ, splitmix64's increment.
const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// Stafford's variant 13 of the MurmurHash3 64-bit finaliser (the splitmix64 output function).
///
/// A bijection: distinct inputs give distinct outputs.
///
/// ```
/// use strahl_sampling::hash::mix64;
/// assert_ne!(mix64(1), mix64(2));
/// assert_eq!(mix64(0), 0); // the finaliser fixes 0; `hash4` offsets its inputs
/// ```
#[must_use]
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Hashes four words into one, sensitive to their order.
///
/// The words are absorbed one at a time, h ← mix64(h + x + k·γ) with γ the golden-ratio
/// constant; since `mix64` is a bijection, two calls that differ in exactly one argument
/// always give different results.
#[must_use]
#[inline]
pub fn hash4(a: u64, b: u64, c: u64, d: u64) -> u64 {
    let mut h = mix64(a.wrapping_add(GOLDEN));
    h = mix64(h.wrapping_add(b).wrapping_add(GOLDEN.wrapping_mul(2)));
    h = mix64(h.wrapping_add(c).wrapping_add(GOLDEN.wrapping_mul(3)));
    mix64(h.wrapping_add(d).wrapping_add(GOLDEN.wrapping_mul(4)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mix64_reference() {
        // splitmix64 seeded with 0 outputs mix64(γ) first: 0xe220a8397b1dcdaf (the widely
        // published first value of splitmix64(0)).
        assert_eq!(mix64(GOLDEN), 0xe220_a839_7b1d_cdaf);
    }

    #[test]
    fn hash4_order_sensitive() {
        assert_ne!(hash4(1, 2, 3, 4), hash4(2, 1, 3, 4));
        assert_ne!(hash4(1, 2, 3, 4), hash4(1, 2, 4, 3));
        assert_ne!(hash4(0, 0, 0, 0), hash4(0, 0, 0, 1));
    }
}
