//! The per-pixel z-test of a Monte Carlo render against a reference, and the normal quantile.
//!
//! After Mitsuba 3's render tests: a Monte Carlo render's pixel mean m has, by the central limit
//! theorem, approximately a normal distribution around its expectation with the variance of the
//! mean v_t = s²/n ([`crate::Film::to_variance_of_mean_image`]). Against a reference mean r with
//! its own variance of the mean v_r (0 for an exact, analytic reference), each pixel and
//! channel gives
//!
//! z = (m − r) / √(v_t + v_r),
//!
//! approximately standard normal if the renderer is unbiased. With k = 3 · (compared pixels)
//! tests at family-wise significance α, the Bonferroni correction tests each at α / k, two-sided:
//! a channel fails if |z| > z* = Φ⁻¹(1 − α / (2k)), and the render passes if none fails; under
//! the null hypothesis the probability of any failure is at most α. (Mitsuba uses the Šidák
//! correction 1 − (1 − α)^(1/k), which differs from α/k by O(α²).) A channel with zero variance
//! on both sides compares exactly: z = 0 if m = r, else |z| = ∞. A NaN anywhere makes |z| = ∞,
//! a failure. The normal approximation needs enough samples per pixel (tens at least; with
//! few, the estimated s² makes z heavier-tailed than normal and the test too strict).
//!
//! Φ⁻¹ is [`inverse_normal_cdf`], Wichura's algorithm AS 241 (PPND16, Applied Statistics 37,
//! 1988), accurate to about 1 part in 10¹⁶.
//!
//! ```
//! use strahl_scene::{Film, Image, z_test};
//! use glam::Vec3;
//!
//! // 64 samples alternating 0 and 2 per pixel: mean 1, s² = 64/63, standard error ≈ 0.126.
//! let mut film = Film::new(4, 4);
//! for y in 0..4 {
//!     for x in 0..4 {
//!         for k in 0..64 {
//!             film.add_sample(x, y, Vec3::splat((k % 2 * 2) as f32));
//!         }
//!     }
//! }
//! let (mean, variance) = (film.to_image(), film.to_variance_of_mean_image());
//! let exact = Image::from_pixels(4, 4, vec![Vec3::ONE; 16]);
//! assert!(z_test(&mean, &variance, &exact, None, 0.01).unwrap().passed());
//! let biased = exact.map(|p| p * 1.8);
//! let result = z_test(&mean, &variance, &biased, None, 0.01).unwrap();
//! assert_eq!(result.failing_pixels, 16);
//! ```

use crate::image::Image;
use crate::metrics::{Comparison, MetricsError, check_size};

impl Comparison<'_> {
    /// The per-pixel z-test of the test image (a render's means) with its variance of the mean
    /// `test_variance` against the reference with its variance of the mean
    /// `reference_variance` (`None` for an exact reference), at family-wise significance
    /// `alpha` with the Bonferroni correction over all compared pixel-channels; see the module
    /// docs.
    ///
    /// # Errors
    ///
    /// [`MetricsError::SizeMismatch`] if a variance image differs in size from the reference.
    ///
    /// # Panics
    ///
    /// Unless 0 < `alpha` < 1.
    pub fn z_test(
        &self,
        test_variance: &Image,
        reference_variance: Option<&Image>,
        alpha: f64,
    ) -> Result<ZTest, MetricsError> {
        assert!(
            alpha > 0.0 && alpha < 1.0,
            "z_test: the significance {alpha} is not in (0, 1)"
        );
        check_size("test variance", test_variance, self.reference)?;
        if let Some(v) = reference_variance {
            check_size("reference variance", v, self.reference)?;
        }
        let tests = 3 * self.pixels;
        // z* = Φ⁻¹(1 − α/(2k)) = −Φ⁻¹(α/(2k)), the latter without rounding 1 − tiny.
        let threshold = -inverse_normal_cdf(alpha / (2 * tests) as f64);
        let mut result = ZTest {
            alpha,
            tests,
            threshold,
            max_abs_z: 0.0,
            worst_pixel: None,
            failing_pixels: 0,
            failing_channels: 0,
        };
        let width = self.reference.width() as usize;
        for (i, m, r) in self.pairs() {
            let mut v = test_variance.pixels()[i].as_dvec3();
            if let Some(vr) = reference_variance {
                v += vr.pixels()[i].as_dvec3();
            }
            let mut failed = false;
            for c in 0..3 {
                let z = if v[c] == 0.0 && m[c] == r[c] {
                    0.0
                } else {
                    ((m[c] - r[c]) / v[c].sqrt()).abs()
                };
                let z = if z.is_nan() { f64::INFINITY } else { z };
                if z > threshold {
                    result.failing_channels += 1;
                    failed = true;
                }
                if result.worst_pixel.is_none() || z > result.max_abs_z {
                    result.max_abs_z = z;
                    result.worst_pixel = Some(((i % width) as u32, (i / width) as u32));
                }
            }
            result.failing_pixels += usize::from(failed);
        }
        Ok(result)
    }
}

/// The outcome of [`Comparison::z_test`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZTest {
    /// The family-wise significance level α.
    pub alpha: f64,
    /// The number of tests k: 3 per compared pixel.
    pub tests: usize,
    /// The two-sided per-test threshold z* = Φ⁻¹(1 − α/(2k)).
    pub threshold: f64,
    /// The largest |z| over all tests.
    pub max_abs_z: f64,
    /// The pixel (x, y) where |z| is largest.
    pub worst_pixel: Option<(u32, u32)>,
    /// The number of pixels with at least one channel over the threshold.
    pub failing_pixels: usize,
    /// The number of pixel-channels over the threshold.
    pub failing_channels: usize,
}

impl ZTest {
    /// Whether no pixel failed: the test image is consistent with the reference at level α.
    #[inline]
    #[must_use]
    pub fn passed(&self) -> bool {
        self.failing_pixels == 0
    }
}

/// The z-test of a render's means `test` with variance of the mean `test_variance` against
/// `reference` (with `reference_variance`, `None` if exact) over all pixels; see
/// [`Comparison::z_test`].
///
/// # Errors
///
/// [`MetricsError::SizeMismatch`] if an image differs in size from the reference.
///
/// # Panics
///
/// Unless 0 < `alpha` < 1.
pub fn z_test(
    test: &Image,
    test_variance: &Image,
    reference: &Image,
    reference_variance: Option<&Image>,
    alpha: f64,
) -> Result<ZTest, MetricsError> {
    Comparison::new(test, reference)?.z_test(test_variance, reference_variance, alpha)
}

/// Φ⁻¹(p), the quantile of the standard normal distribution: Wichura's algorithm AS 241
/// (PPND16, Applied Statistics 37(3), 477–484, 1988), relative error about 10⁻¹⁶. −∞ at 0,
/// +∞ at 1, NaN outside [0, 1].
///
/// For an upper tail probability q, −Φ⁻¹(q) is more accurate than Φ⁻¹(1 − q), which rounds
/// 1 − q first.
#[must_use]
#[allow(
    clippy::excessive_precision,
    reason = "the coefficients as published, digit for digit"
)]
pub fn inverse_normal_cdf(p: f64) -> f64 {
    // Rational minimax approximations with the published coefficients, constant term first.
    const A: [f64; 8] = [
        3.387_132_872_796_366_608,
        1.331_416_678_917_843_774_5e2,
        1.971_590_950_306_551_442_7e3,
        1.373_169_376_550_946_112_5e4,
        4.592_195_393_154_987_145_7e4,
        6.726_577_092_700_870_085_3e4,
        3.343_057_558_358_812_810_5e4,
        2.509_080_928_730_122_672_7e3,
    ];
    const B: [f64; 8] = [
        1.0,
        4.231_333_070_160_091_125_2e1,
        6.871_870_074_920_579_083e2,
        5.394_196_021_424_751_107_7e3,
        2.121_379_430_158_659_586_7e4,
        3.930_789_580_009_271_061e4,
        2.872_908_573_572_194_267_4e4,
        5.226_495_278_852_854_561e3,
    ];
    const C: [f64; 8] = [
        1.423_437_110_749_683_577_34,
        4.630_337_846_156_545_295_9,
        5.769_497_221_460_691_405_5,
        3.647_848_324_763_204_605_04,
        1.270_458_252_452_368_382_58,
        2.417_807_251_774_506_117_7e-1,
        2.272_384_498_926_918_458_33e-2,
        7.745_450_142_783_414_076_4e-4,
    ];
    const D: [f64; 8] = [
        1.0,
        2.053_191_626_637_758_821_87,
        1.676_384_830_183_803_849_4,
        6.897_673_349_851_000_045_5e-1,
        1.481_039_764_274_800_745_9e-1,
        1.519_866_656_361_645_719_66e-2,
        5.475_938_084_995_344_946e-4,
        1.050_750_071_644_416_843_24e-9,
    ];
    const E: [f64; 8] = [
        6.657_904_643_501_103_777_2,
        5.463_784_911_164_114_369_9,
        1.784_826_539_917_291_335_8,
        2.965_605_718_285_048_912_3e-1,
        2.653_218_952_657_612_309_3e-2,
        1.242_660_947_388_078_438_6e-3,
        2.711_555_568_743_487_578_15e-5,
        2.010_334_399_292_288_132_65e-7,
    ];
    const F: [f64; 8] = [
        1.0,
        5.998_322_065_558_879_376_9e-1,
        1.369_298_809_227_358_053_1e-1,
        1.487_536_129_085_061_485_25e-2,
        7.868_691_311_456_132_591e-4,
        1.846_318_317_510_054_681_8e-5,
        1.421_511_758_316_445_888_7e-7,
        2.044_263_103_389_939_785_64e-15,
    ];
    fn ratio(num: &[f64; 8], den: &[f64; 8], x: f64) -> f64 {
        let horner = |c: &[f64; 8]| c.iter().rev().fold(0.0, |acc, &k| acc * x + k);
        horner(num) / horner(den)
    }

    if p.is_nan() || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180_625 - q * q;
        return q * ratio(&A, &B, r);
    }
    let tail = if q < 0.0 { p } else { 1.0 - p };
    if tail == 0.0 {
        return if q < 0.0 {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        };
    }
    let r = (-tail.ln()).sqrt();
    let z = if r <= 5.0 {
        ratio(&C, &D, r - 1.6)
    } else {
        ratio(&E, &F, r - 5.0)
    };
    if q < 0.0 { -z } else { z }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::Film;
    use glam::Vec3;

    #[test]
    #[allow(clippy::excessive_precision, reason = "reference values to 20 digits")]
    fn inverse_normal_cdf_matches_known_quantiles() {
        // Reference values: Φ⁻¹(p) = √2 erf⁻¹(2p − 1) to 20 digits (mpmath, 400 digits of
        // working precision); the familiar 1.959964 (p = 0.975) and 2.575829 (p = 0.995).
        let known = [
            (0.5, 0.0),
            (0.3, -0.524_400_512_708_040_784_04),
            (0.9, 1.281_551_565_544_600_467),
            (0.975, 1.959_963_984_540_054_235_5),
            (0.995, 2.575_829_303_548_900_761),
            (0.999, 3.090_232_306_167_813_541_5),
            (0.075, -1.439_531_470_938_455_915_3),
            (0.01, -2.326_347_874_040_841_100_9),
            (1e-5, -4.264_890_793_922_824_628_5),
            (1e-10, -6.361_340_902_404_056_204_7),
            (1e-20, -9.262_340_089_798_407_573_7),
            (1e-300, -37.047_096_299_361_199_237),
        ];
        for (p, z) in known {
            let got = inverse_normal_cdf(p);
            // 10⁻¹⁴ relative: AS 241's 10⁻¹⁶ plus a few roundings of the argument and Horner.
            assert!(
                (got - z).abs() <= 1e-14 * z.abs().max(1.0),
                "Φ⁻¹({p}) = {got}, not {z}"
            );
            // Symmetry, where 1 − p is representable well enough (its rounding error, about
            // 10⁻¹⁶ / (p φ(z)), is far below 10⁻⁹ for p ≥ 10⁻⁵).
            if p != 0.5 && p >= 1e-5 {
                assert!((inverse_normal_cdf(1.0 - p) + got).abs() <= 1e-9 * got.abs());
            }
        }
        assert_eq!(inverse_normal_cdf(0.0), f64::NEG_INFINITY);
        assert_eq!(inverse_normal_cdf(1.0), f64::INFINITY);
        assert!(inverse_normal_cdf(1.5).is_nan() && inverse_normal_cdf(f64::NAN).is_nan());
    }

    /// SplitMix64 (Steele, Lea and Flood 2014), a uniform in [0, 1) from its top 24 bits.
    fn uniform(state: &mut u64) -> f32 {
        *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32
    }

    /// A 16 × 16 film with 256 uniform samples per pixel and channel, on [0, 1) in red, on
    /// [0, 2) in green and on [1, 4) in blue: exact means 1/2, 1, 5/2, variances 1/12, 1/3, 3/4.
    fn uniform_film() -> Film {
        let mut film = Film::new(16, 16);
        let mut state = 0x5eed;
        for y in 0..16 {
            for x in 0..16 {
                for _ in 0..256 {
                    let u = Vec3::new(
                        uniform(&mut state),
                        uniform(&mut state),
                        uniform(&mut state),
                    );
                    film.add_sample(
                        x,
                        y,
                        u * Vec3::new(1.0, 2.0, 3.0) + Vec3::new(0.0, 0.0, 1.0),
                    );
                }
            }
        }
        film
    }

    #[test]
    fn z_test_passes_against_the_exact_mean() {
        // Under the null hypothesis the Bonferroni-corrected test fails with probability at
        // most α = 0.01 (up to the normal approximation, excellent for means of 256 uniforms):
        // with probability ≥ 0.99 over seeds no pixel fails, and this fixed seed is one of them.
        let film = uniform_film();
        let reference = Image::from_pixels(16, 16, vec![Vec3::new(0.5, 1.0, 2.5); 256]);
        let result = z_test(
            &film.to_image(),
            &film.to_variance_of_mean_image(),
            &reference,
            None,
            0.01,
        )
        .unwrap();
        assert_eq!(result.tests, 768);
        assert!((result.threshold + inverse_normal_cdf(0.01 / 1536.0)).abs() < 1e-12);
        assert!(result.threshold > 4.3 && result.threshold < 4.4);
        assert!(result.passed(), "{result:?}");
        // The largest of 768 |z| is typically about 3.
        assert!(result.max_abs_z > 1.5, "{result:?}");
    }

    #[test]
    fn z_test_fails_against_a_reference_five_standard_errors_off() {
        // r = μ + 5 σ/√n: z ≈ N(−5, 1) per channel, over z* ≈ 4.36 with probability
        // Φ(5 − 4.36) ≈ 0.74; a pixel fails if any of its 3 channels does, probability
        // 1 − 0.26³ ≈ 0.98, so about 251 of 256 pixels fail (standard deviation ≈ 2.2):
        // fewer than 230 has negligible probability.
        let film = uniform_film();
        let sigma = Vec3::new(1.0 / 12.0, 1.0 / 3.0, 0.75).map(f32::sqrt);
        let shifted = Vec3::new(0.5, 1.0, 2.5) + 5.0 * sigma / 16.0;
        let reference = Image::from_pixels(16, 16, vec![shifted; 256]);
        let result = z_test(
            &film.to_image(),
            &film.to_variance_of_mean_image(),
            &reference,
            None,
            0.01,
        )
        .unwrap();
        assert!(!result.passed());
        assert!(result.failing_pixels >= 230, "{result:?}");
        assert!(result.failing_channels > 768 / 2, "{result:?}");
    }

    #[test]
    fn z_test_finds_one_bad_pixel_and_handles_zero_variance() {
        let film = uniform_film();
        let mut mean = film.to_image();
        let variance = film.to_variance_of_mean_image();
        let reference = Image::from_pixels(16, 16, vec![Vec3::new(0.5, 1.0, 2.5); 256]);
        mean.set(3, 11, mean.get(3, 11) + Vec3::new(0.0, 0.5, 0.0));
        let result = z_test(&mean, &variance, &reference, None, 0.01).unwrap();
        assert_eq!((result.failing_pixels, result.failing_channels), (1, 1));
        assert_eq!(result.worst_pixel, Some((3, 11)));
        // Excluding that pixel passes again.
        let mut mask = vec![false; 256];
        mask[11 * 16 + 3] = true;
        let masked = Comparison::new(&mean, &reference)
            .unwrap()
            .excluding(&mask)
            .unwrap();
        let result = masked.z_test(&variance, None, 0.01).unwrap();
        assert!(result.passed() && result.tests == 765);
        // Zero variance on both sides: equal values pass, unequal ones fail, NaN fails.
        let zero = Image::new(2, 1);
        let exact = Image::from_pixels(2, 1, vec![Vec3::ONE, Vec3::new(1.0, 2.0, f32::NAN)]);
        let other = Image::from_pixels(2, 1, vec![Vec3::ONE, Vec3::new(1.0, 2.000_001, 3.0)]);
        let result = z_test(&exact, &zero, &other, Some(&zero), 0.01).unwrap();
        assert_eq!((result.failing_pixels, result.failing_channels), (1, 2));
        assert_eq!(
            (result.max_abs_z, result.worst_pixel),
            (f64::INFINITY, Some((1, 0)))
        );
    }
}
