//! The film's per-pixel accumulators in fixed point, so that adding them is exact and
//! associative (see the film's module docs).

use glam::{DVec3, Vec3};

/// The fixed-point scale of the sums: a sample x is rounded to q = round(x · 2³²) (an `i64`),
/// which enters Σx, and q² / 2³² rounded enters Σx² (both in units of 2⁻³²).
const SCALE: f64 = 4_294_967_296.0;

/// Samples of magnitude at least this (2³¹, about 2.1 · 10⁹) do not fit the fixed-point sums;
/// such a sample counts as infinite (with its sign), as an infinite sample does.
pub const SAMPLE_LIMIT: f32 = 2_147_483_648.0;

/// The bits of [`PixelSums::special`] per channel c (0 red, 1 green, 2 blue): bit 3c a NaN
/// sample, bit 3c + 1 a sample ≥ [`SAMPLE_LIMIT`] (or +∞), bit 3c + 2 one ≤ −[`SAMPLE_LIMIT`].
const NAN: u16 = 1;
const POSITIVE: u16 = 2;
const NEGATIVE: u16 = 4;

/// One pixel's accumulators as a [`Film`](crate::Film) keeps them: per channel Σx and Σx² in
/// fixed point (units of 2⁻³²), the sample count n, and which channels received a sample that
/// is not a finite number below [`SAMPLE_LIMIT`] in magnitude. Adding two `PixelSums` is exact
/// integer addition (and a bitwise or), so any grouping and order of the additions gives the
/// same bits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct PixelSums {
    /// Σ q per channel, q = round(x · 2³²).
    pub sum: [i128; 3],
    /// Σ round(q² / 2³²) per channel.
    pub sum_sq: [u128; 3],
    /// The number of samples n.
    pub count: u32,
    /// Per channel three bits: a NaN sample, a sample ≥ [`SAMPLE_LIMIT`], a sample ≤
    /// −[`SAMPLE_LIMIT`] (bits 3c, 3c + 1, 3c + 2 for channel c); bits 9 to 15 are zero.
    pub special: u16,
}

/// round(x · 2³²), halves away from zero (as `f64::round`), for |x| < 2³¹: x · 2³² is exact
/// in `f64` and below 2⁶³ in magnitude, so truncating it to an `i64` and correcting by the
/// exact remainder needs no call to `round` (which baseline x86-64 lacks as an instruction).
#[inline]
fn fixed(x: f32) -> i64 {
    let v = f64::from(x) * SCALE;
    let t = v as i64;
    let r = v - t as f64;
    t + i64::from(r >= 0.5) - i64::from(r <= -0.5)
}

impl PixelSums {
    /// Adds one sample.
    ///
    /// # Panics
    ///
    /// If the pixel already has `u32::MAX` samples.
    #[inline]
    pub fn add_sample(&mut self, radiance: Vec3) {
        for (c, x) in radiance.to_array().into_iter().enumerate() {
            if x.abs() < SAMPLE_LIMIT {
                let q = i128::from(fixed(x));
                self.sum[c] += q;
                self.sum_sq[c] += ((q * q + (1 << 31)) >> 32) as u128;
            } else {
                let bit = if x.is_nan() {
                    NAN
                } else if x > 0.0 {
                    POSITIVE
                } else {
                    NEGATIVE
                };
                self.special |= bit << (3 * c);
            }
        }
        self.count = self
            .count
            .checked_add(1)
            .expect("more than u32::MAX samples in one pixel");
    }

    /// Adds another pixel's accumulators, exactly.
    ///
    /// # Panics
    ///
    /// If the count would exceed `u32::MAX`.
    #[inline]
    pub fn add(&mut self, other: &Self) {
        for c in 0..3 {
            self.sum[c] += other.sum[c];
            self.sum_sq[c] += other.sum_sq[c];
        }
        self.special |= other.special;
        self.count = self
            .count
            .checked_add(other.count)
            .expect("more than u32::MAX samples in one pixel");
    }

    /// What channel `c` holds if it received a special sample: NaN for a NaN sample or
    /// samples of both infinite signs, else ±∞.
    fn special_value(&self, c: usize) -> Option<f64> {
        match (self.special >> (3 * c)) & 7 {
            0 => None,
            POSITIVE => Some(f64::INFINITY),
            NEGATIVE => Some(f64::NEG_INFINITY),
            _ => Some(f64::NAN),
        }
    }

    /// The mean Σx / n (zero without samples; ±∞ or NaN where a special sample came in).
    #[must_use]
    pub fn mean(&self) -> Vec3 {
        if self.count == 0 {
            return Vec3::ZERO;
        }
        let n = f64::from(self.count);
        let channel = |c: usize| {
            self.special_value(c)
                .unwrap_or_else(|| self.sum[c] as f64 / SCALE / n)
        };
        DVec3::new(channel(0), channel(1), channel(2)).as_vec3()
    }

    /// The unbiased sample variance (Σx² − (Σx)²/n) / (n − 1) in `f64`, clamped to ≥ 0
    /// against rounding; zero for fewer than two samples, NaN where a special sample came in.
    #[must_use]
    pub fn variance(&self) -> DVec3 {
        if self.count < 2 {
            return DVec3::ZERO;
        }
        let n = f64::from(self.count);
        let channel = |c: usize| match self.special_value(c) {
            Some(_) => f64::NAN,
            None => {
                let (s, s2) = (self.sum[c] as f64 / SCALE, self.sum_sq[c] as f64 / SCALE);
                ((s2 - s * s / n) / (n - 1.0)).max(0.0)
            }
        };
        DVec3::new(channel(0), channel(1), channel(2))
    }
}
