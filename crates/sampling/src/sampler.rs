//! A counter-based per-pixel sampler: the value of every sample dimension is a pure function
//! of (pixel, sample index, dimension, seed).
//!
//! Each pixel p owns one PCG32 stream, selected by h = hash(p, seed). Sample i, dimension d
//! reads the output at position
//!
//! k = i·2¹⁶ + d
//!
//! of that stream, reached by jump-ahead ([`Pcg32::advance`], O(log k)) rather than by
//! drawing the values before it. Nothing depends on which pixels were sampled before, by
//! which thread, or in which tile order, so a render is bit-identical for any thread count.
//!
//! This is pbrt-v4's `IndependentSampler` (Pharr, Jakob and Humphreys, *Physically Based
//! Rendering*, 4th ed., §8.3): `StartPixelSample` calls `SetSequence(Hash(p, seed))` and then
//! `Advance(sampleIndex·65536 + dimension)`.
//!
//! Dimensions are consumed one per [`PixelSampler::next_1d`] and two per
//! [`PixelSampler::next_2d`]. Each sample index has 2¹⁶ dimensions; a sample that uses more
//! reads the values of the next sample index (correct in distribution only while the two
//! samples are not used together).

use glam::{UVec2, Vec2};

use crate::hash::{hash4, mix64};
use crate::rng::Pcg32;

/// Tag distinguishing the sampler's streams from the pattern streams of the same pixel.
const SAMPLER_TAG: u64 = 0x5341_4d50_4c45_5231; // "SAMPLER1"

/// Number of stream positions reserved for each sample index: 2¹⁶ dimensions.
const DIMENSIONS_PER_SAMPLE: u64 = 1 << 16;

/// The generator of `pixel`'s stream, positioned at sample `sample_index`, dimension 0.
#[inline]
fn sample_rng(pixel: UVec2, sample_index: u32, seed: u64) -> Pcg32 {
    let stream = hash4(u64::from(pixel.x), u64::from(pixel.y), seed, SAMPLER_TAG);
    let mut rng = Pcg32::new(mix64(stream), stream);
    rng.advance(u64::from(sample_index) * DIMENSIONS_PER_SAMPLE);
    rng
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
    /// The stream positioned at dimension 0 of this sample.
    base: Pcg32,
    /// The stream positioned at `dimension`.
    rng: Pcg32,
    dimension: u32,
}

impl PixelSampler {
    /// The sampler for sample `sample_index` of `pixel`, at dimension 0.
    ///
    /// `seed` selects an independent family of streams (a different image noise).
    #[must_use]
    #[inline]
    pub fn new(pixel: UVec2, sample_index: u32, seed: u64) -> Self {
        let base = sample_rng(pixel, sample_index, seed);
        Self {
            rng: base.clone(),
            base,
            dimension: 0,
        }
    }

    /// Moves to `dimension`: the next value drawn is the one of that dimension, whatever was
    /// drawn before. Costs one O(log dimension) jump.
    #[inline]
    pub fn start_dimension(&mut self, dimension: u32) {
        self.rng = self.base.clone();
        self.rng.advance(u64::from(dimension));
        self.dimension = dimension;
    }

    /// The dimension that the next [`next_1d`](Self::next_1d) will read.
    #[must_use]
    #[inline]
    pub fn dimension(&self) -> u32 {
        self.dimension
    }

    /// A uniform value in [0, 1) for the current dimension; consumes one dimension.
    #[inline]
    pub fn next_1d(&mut self) -> f32 {
        self.dimension = self.dimension.wrapping_add(1);
        self.rng.next_f32()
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
    let mut rng = sample_rng(pixel, sample_index, seed);
    rng.advance(u64::from(dimension));
    rng.next_f32()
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
}
