//! A counter-based per-pixel sampler: the value of every sample dimension is a pure function
//! of (pixel, sample index, dimension, seed), computed in O(1).
//!
//! Each pixel sample owns a 64-bit key, k = mix64(hash(p, seed) + (i + 1)·γ), and the value of
//! dimension d is the top 24 bits of
//!
//! mix64(k + (d + 1)·γ) · 2⁻²⁴,
//!
//! with γ = 2⁶⁴/φ and [`mix64`] the splitmix64 finaliser: the output at position d of a
//! splitmix64 generator seeded with k (Steele, Lea and Flood 2014; it passes BigCrush on
//! sequential counters). Reaching a dimension costs one hash, whatever came before: no
//! state is carried from sample to sample, so nothing depends on which pixels were sampled
//! before, by which thread, or in which tile order, and a render is bit-identical for any
//! thread count.
//!
//! This is the contract of pbrt-v4's `IndependentSampler` (Pharr, Jakob and Humphreys,
//! *Physically Based Rendering*, 4th ed., §8.3), which reaches sample i, dimension d of a
//! PCG32 stream by an O(log n) jump-ahead; a hash per value does the same in O(1)
//! (strahl did the jump until 2026-12: it cost 6 % of a distributed render).
//!
//! Dimensions are consumed one per [`PixelSampler::next_1d`] and two per
//! [`PixelSampler::next_2d`]; a sample has 2³² of them.

use glam::{UVec2, Vec2};

use crate::hash::{hash4, mix64};

/// Tag distinguishing the sampler's streams from the pattern streams of the same pixel.
const SAMPLER_TAG: u64 = 0x5341_4d50_4c45_5232; // "SAMPLER2"

/// 2⁶⁴/φ, splitmix64's increment.
const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// 2⁻²⁴: the spacing of the values.
const UNIT: f32 = 1.0 / (1u32 << 24) as f32;

/// The key of sample `sample_index` of `pixel`.
#[inline]
fn sample_key(pixel: UVec2, sample_index: u32, seed: u64) -> u64 {
    let stream = hash4(u64::from(pixel.x), u64::from(pixel.y), seed, SAMPLER_TAG);
    mix64(stream.wrapping_add(u64::from(sample_index).wrapping_add(1).wrapping_mul(GOLDEN)))
}

/// The value of dimension `d` for a sample key.
#[inline]
fn value(key: u64, d: u32) -> f32 {
    let h = mix64(key.wrapping_add(u64::from(d).wrapping_add(1).wrapping_mul(GOLDEN)));
    (h >> 40) as f32 * UNIT
}

/// Independent uniform samples for one (pixel, sample index), addressable by dimension.
///
/// ```
/// use glam::UVec2;
/// use strahl_sampling::{PixelSampler, sample_1d};
///
/// let pixel = UVec2::new(10, 20);
/// let mut s = PixelSampler::new(pixel, 3, 7);
/// let a = s.next_1d(); // dimension 0
/// let b = s.next_2d(); // dimensions 1 and 2
/// assert_eq!(s.dimension(), 3);
/// assert_eq!(a, sample_1d(pixel, 3, 0, 7));
/// assert_eq!(b.y, sample_1d(pixel, 3, 2, 7));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PixelSampler {
    key: u64,
    dimension: u32,
}

impl PixelSampler {
    /// The sampler for sample `sample_index` of `pixel`, at dimension 0.
    ///
    /// `seed` selects an independent family of streams (a different image noise).
    #[must_use]
    #[inline]
    pub fn new(pixel: UVec2, sample_index: u32, seed: u64) -> Self {
        Self {
            key: sample_key(pixel, sample_index, seed),
            dimension: 0,
        }
    }

    /// Moves to `dimension`: the next value drawn is the one of that dimension, whatever was
    /// drawn before.
    #[inline]
    pub fn start_dimension(&mut self, dimension: u32) {
        self.dimension = dimension;
    }

    /// The dimension that the next [`next_1d`](Self::next_1d) will read.
    #[must_use]
    #[inline]
    pub fn dimension(&self) -> u32 {
        self.dimension
    }

    /// A uniform value in [0, 1) for the current dimension (a multiple of 2⁻²⁴, at most
    /// 1 − 2⁻²⁴); consumes one dimension.
    #[inline]
    pub fn next_1d(&mut self) -> f32 {
        let v = value(self.key, self.dimension);
        self.dimension = self.dimension.wrapping_add(1);
        v
    }

    /// A uniform point in [0, 1)² for the current dimension d (x) and d + 1 (y); consumes two
    /// dimensions.
    #[inline]
    pub fn next_2d(&mut self) -> Vec2 {
        let x = self.next_1d();
        let y = self.next_1d();
        Vec2::new(x, y)
    }
}

/// The value in [0, 1) that a [`PixelSampler`] for (`pixel`, `sample_index`, `seed`) returns at
/// `dimension`, computed directly.
#[must_use]
#[inline]
pub fn sample_1d(pixel: UVec2, sample_index: u32, dimension: u32, seed: u64) -> f32 {
    value(sample_key(pixel, sample_index, seed), dimension)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_dimension_rewinds() {
        let mut s = PixelSampler::new(UVec2::new(1, 2), 5, 9);
        let first = s.next_2d();
        s.next_1d();
        s.start_dimension(0);
        assert_eq!(s.dimension(), 0);
        assert_eq!(s.next_2d(), first);
    }

    /// The values of 2¹⁶ (pixel, sample, dimension) triples are uniform: χ² over 64 bins
    /// (63 degrees of freedom; 110 is beyond its 99.99 % quantile), and the mean and the
    /// lag-1 correlation along dimensions and along samples are within 4.5 standard errors.
    #[test]
    fn uniform_and_uncorrelated() {
        let n = 1usize << 16;
        let mut bins = [0u32; 64];
        let (mut sum, mut dim_pairs, mut sample_pairs) = (0.0f64, 0.0f64, 0.0f64);
        for k in 0..n as u32 {
            let pixel = UVec2::new(k % 37, k / 37 % 29);
            let (i, d) = (k / 1073, k % 7);
            let v = sample_1d(pixel, i, d, 3);
            assert!((0.0..1.0).contains(&v));
            bins[(v * 64.0) as usize] += 1;
            sum += f64::from(v);
            dim_pairs += f64::from(v - 0.5) * f64::from(sample_1d(pixel, i, d + 1, 3) - 0.5);
            sample_pairs += f64::from(v - 0.5) * f64::from(sample_1d(pixel, i + 1, d, 3) - 0.5);
        }
        let expected = n as f64 / 64.0;
        let chi2: f64 = bins
            .iter()
            .map(|&b| (f64::from(b) - expected).powi(2) / expected)
            .sum();
        assert!(chi2 < 110.0, "χ² = {chi2}");
        let nf = n as f64;
        // Var(u) = 1/12, Var((u − ½)(v − ½)) = 1/144.
        assert!((sum / nf - 0.5).abs() < 4.5 * (1.0 / 12.0 / nf).sqrt());
        for c in [dim_pairs, sample_pairs] {
            assert!((c / nf).abs() < 4.5 * (1.0 / 144.0 / nf).sqrt(), "{c}");
        }
    }
}
