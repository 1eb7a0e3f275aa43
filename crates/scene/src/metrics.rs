//! Error metrics of a test image against a reference: MSE, RMSE, relative MSE, MAE, PSNR.
//!
//! Every metric is a mean over the compared pixels *and* the three channels, computed in `f64`
//! from the `f32` pixels, with d = x − r the difference of test x and reference r:
//!
//! - MSE = mean d², RMSE = √MSE, MAE = mean |d|;
//! - relative MSE = mean d² / (r² + ε) with ε = 10⁻² ([`RELATIVE_MSE_EPSILON`]), the convention
//!   of Rousselle, Knaus and Zwicker 2011 ("Adaptive sampling and reconstruction using greedy
//!   error minimization") and tools such as tev: ε keeps black reference pixels from
//!   dominating;
//! - PSNR = 10 log₁₀(peak² / MSE) in decibels, +∞ for identical images;
//! - MAE relative to the mean = MAE / mean r, the project's "mean absolute error ≤ 2 % of the
//!   reference mean" criterion.
//!
//! # Exclude the lights
//!
//! A [`Comparison`] can exclude pixels ([`Comparison::excluding`]), and a comparison of two
//! renders should exclude those that show an area light: they are some 10³ times brighter than
//! the rest, and their anti-aliased edges differ between any two renderers, so they swamp every
//! metric. On the Cornell box at 256², a Whitted render (1 spp) against a distributed one
//! (16 spp) has an RMSE of 0.142 over all pixels and 0.0062 without the light's pixels. The
//! facade computes the mask:
//!
//! ```text
//! use strahl::scene::Comparison;
//! let c = Comparison::new(&test, &reference)?.excluding(&strahl::area_light_pixels(&scene))?;
//! ```
//!
//! (`strahl::area_light_pixels`: the pixels whose square an emitter touches; the facade's docs
//! have a runnable example). Every error figure of strahl's benchmarks, `strahl compare` and
//! the README is measured this way.
//!
//! The per-pixel z-test of a render against a reference with variances is
//! [`Comparison::z_test`], in its own module.
//!
//! ```
//! use strahl_scene::{Comparison, Image};
//! use glam::Vec3;
//!
//! let reference = Image::from_pixels(2, 1, vec![Vec3::splat(0.5), Vec3::splat(100.0)]);
//! let test = Image::from_pixels(2, 1, vec![Vec3::splat(0.75), Vec3::splat(90.0)]);
//! let all = Comparison::new(&test, &reference).unwrap();
//! assert_eq!(all.mae(), (0.25 + 10.0) / 2.0);
//! // Leave out the second pixel (the light).
//! let mask = [false, true];
//! let lit = all.excluding(&mask).unwrap();
//! assert_eq!(lit.mse(), 0.0625);
//! assert_eq!(lit.rmse(), 0.25);
//! assert_eq!(lit.mae_relative_to_mean(), 0.5);
//! ```

use glam::DVec3;
use thiserror::Error;

use crate::image::Image;

/// ε of the relative MSE, mean (x − r)² / (r² + ε).
pub const RELATIVE_MSE_EPSILON: f64 = 1e-2;

/// Why two images cannot be compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
pub enum MetricsError {
    /// An image differs in size from the reference.
    #[error(
        "the {which} image is {width}×{height} pixels, the reference {reference_width}×{reference_height}"
    )]
    SizeMismatch {
        /// Which image: "test", "test variance" or "reference variance".
        which: &'static str,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
        /// The reference's width.
        reference_width: u32,
        /// The reference's height.
        reference_height: u32,
    },
    /// The exclusion mask has not one entry per pixel.
    #[error("the mask has {found} entries for {expected} pixels")]
    MaskLength {
        /// The number of pixels.
        expected: usize,
        /// The mask's length.
        found: usize,
    },
    /// The mask excludes every pixel.
    #[error("the mask excludes every pixel: nothing to compare")]
    NothingToCompare,
}

pub(crate) fn check_size(
    which: &'static str,
    image: &Image,
    reference: &Image,
) -> Result<(), MetricsError> {
    if image.width() == reference.width() && image.height() == reference.height() {
        Ok(())
    } else {
        Err(MetricsError::SizeMismatch {
            which,
            width: image.width(),
            height: image.height(),
            reference_width: reference.width(),
            reference_height: reference.height(),
        })
    }
}

/// A test image and a reference of the same size, and optionally the pixels to leave out; its
/// methods are the error metrics (see the [module docs](self) for their definitions). To
/// compare two renders, leave out the pixels of the area lights, which otherwise dominate
/// every metric ([module docs](self#exclude-the-lights); with the facade,
/// `.excluding(&strahl::area_light_pixels(&scene))`).
#[derive(Clone, Copy, Debug)]
pub struct Comparison<'a> {
    pub(crate) test: &'a Image,
    pub(crate) reference: &'a Image,
    pub(crate) excluded: Option<&'a [bool]>,
    pub(crate) pixels: usize,
}

impl<'a> Comparison<'a> {
    /// Compares `test` with `reference` over all pixels.
    ///
    /// # Errors
    ///
    /// [`MetricsError::SizeMismatch`] if the images differ in size.
    pub fn new(test: &'a Image, reference: &'a Image) -> Result<Self, MetricsError> {
        check_size("test", test, reference)?;
        Ok(Self {
            test,
            reference,
            excluded: None,
            pixels: reference.pixels().len(),
        })
    }

    /// The same comparison leaving out the pixels whose entry of `excluded` (row-major, top row
    /// first) is `true`.
    ///
    /// # Errors
    ///
    /// [`MetricsError::MaskLength`] if the mask has not one entry per pixel,
    /// [`MetricsError::NothingToCompare`] if it excludes every pixel.
    pub fn excluding(self, excluded: &'a [bool]) -> Result<Self, MetricsError> {
        let expected = self.reference.pixels().len();
        if excluded.len() != expected {
            return Err(MetricsError::MaskLength {
                expected,
                found: excluded.len(),
            });
        }
        let pixels = excluded.iter().filter(|&&e| !e).count();
        if pixels == 0 {
            return Err(MetricsError::NothingToCompare);
        }
        Ok(Self {
            excluded: Some(excluded),
            pixels,
            ..self
        })
    }

    /// The number of pixels compared (those not excluded).
    #[inline]
    #[must_use]
    pub fn pixel_count(&self) -> usize {
        self.pixels
    }

    /// The compared pixels' indices with their (test, reference) values in `f64`.
    pub(crate) fn pairs(&self) -> impl Iterator<Item = (usize, DVec3, DVec3)> + '_ {
        let excluded = self.excluded;
        self.test
            .pixels()
            .iter()
            .zip(self.reference.pixels())
            .enumerate()
            .filter(move |(i, _)| excluded.is_none_or(|e| !e[*i]))
            .map(|(i, (t, r))| (i, t.as_dvec3(), r.as_dvec3()))
    }

    /// The mean over compared pixels and channels of `f(test, reference)`.
    fn mean_of(&self, f: impl Fn(DVec3, DVec3) -> DVec3) -> f64 {
        let sum: DVec3 = self.pairs().map(|(_, t, r)| f(t, r)).sum();
        sum.element_sum() / (3 * self.pixels) as f64
    }

    /// The mean squared error, mean (x − r)².
    #[must_use]
    pub fn mse(&self) -> f64 {
        self.mean_of(|t, r| (t - r) * (t - r))
    }

    /// The root mean squared error, √MSE.
    #[must_use]
    pub fn rmse(&self) -> f64 {
        self.mse().sqrt()
    }

    /// The relative mean squared error, mean (x − r)² / (r² + ε), ε = [`RELATIVE_MSE_EPSILON`].
    #[must_use]
    pub fn relative_mse(&self) -> f64 {
        self.mean_of(|t, r| (t - r) * (t - r) / (r * r + RELATIVE_MSE_EPSILON))
    }

    /// The mean absolute error, mean |x − r|.
    #[must_use]
    pub fn mae(&self) -> f64 {
        self.mean_of(|t, r| (t - r).abs())
    }

    /// The mean absolute error divided by the reference's mean over the compared pixels and
    /// channels (infinite or NaN where that mean is zero).
    #[must_use]
    pub fn mae_relative_to_mean(&self) -> f64 {
        self.mae() / (self.reference_mean().element_sum() / 3.0)
    }

    /// The peak signal-to-noise ratio in decibels, 10 log₁₀(peak² / MSE); +∞ for identical
    /// images.
    ///
    /// # Panics
    ///
    /// If `peak` is not positive and finite.
    #[must_use]
    pub fn psnr(&self, peak: f32) -> f64 {
        assert!(
            peak > 0.0 && peak.is_finite(),
            "psnr: the peak {peak} is not positive and finite"
        );
        let peak = f64::from(peak);
        10.0 * (peak * peak / self.mse()).log10()
    }

    /// The test image's mean over the compared pixels, per channel.
    #[must_use]
    pub fn test_mean(&self) -> DVec3 {
        self.pairs().map(|(_, t, _)| t).sum::<DVec3>() / self.pixels as f64
    }

    /// The reference's mean over the compared pixels, per channel.
    #[must_use]
    pub fn reference_mean(&self) -> DVec3 {
        self.pairs().map(|(_, _, r)| r).sum::<DVec3>() / self.pixels as f64
    }
}

/// The mean squared error of `test` against `reference` over all pixels and channels.
///
/// # Errors
///
/// [`MetricsError::SizeMismatch`] if the images differ in size.
pub fn mse(test: &Image, reference: &Image) -> Result<f64, MetricsError> {
    Ok(Comparison::new(test, reference)?.mse())
}

/// The root mean squared error of `test` against `reference`; see [`Comparison::rmse`].
///
/// # Errors
///
/// [`MetricsError::SizeMismatch`] if the images differ in size.
pub fn rmse(test: &Image, reference: &Image) -> Result<f64, MetricsError> {
    Ok(Comparison::new(test, reference)?.rmse())
}

/// The relative mean squared error of `test` against `reference`; see
/// [`Comparison::relative_mse`].
///
/// # Errors
///
/// [`MetricsError::SizeMismatch`] if the images differ in size.
pub fn relative_mse(test: &Image, reference: &Image) -> Result<f64, MetricsError> {
    Ok(Comparison::new(test, reference)?.relative_mse())
}

/// The mean absolute error of `test` against `reference`; see [`Comparison::mae`].
///
/// # Errors
///
/// [`MetricsError::SizeMismatch`] if the images differ in size.
pub fn mae(test: &Image, reference: &Image) -> Result<f64, MetricsError> {
    Ok(Comparison::new(test, reference)?.mae())
}

/// The PSNR of `test` against `reference` in decibels; see [`Comparison::psnr`].
///
/// # Errors
///
/// [`MetricsError::SizeMismatch`] if the images differ in size.
///
/// # Panics
///
/// If `peak` is not positive and finite.
pub fn psnr(test: &Image, reference: &Image, peak: f32) -> Result<f64, MetricsError> {
    Ok(Comparison::new(test, reference)?.psnr(peak))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// A 16 × 8 reference with values on the dyadic grid k/64 ∈ [0, 1).
    fn dyadic_reference() -> Image {
        let pixels = (0..128u32)
            .map(|i| {
                Vec3::new(
                    (i % 64) as f32,
                    ((i * 7) % 64) as f32,
                    ((i * 13) % 64) as f32,
                ) / 64.0
            })
            .collect();
        Image::from_pixels(16, 8, pixels)
    }

    #[test]
    fn a_constant_offset_gives_the_closed_form_metrics_exactly() {
        // r + c with c = ±1/8 and r on the 1/64 grid is exact in f32, every d² = 1/64 and
        // |d| = 1/8 is exact in f64, and sums of 384 such terms and the division by 384 are
        // exact: MSE = c², RMSE = MAE = |c| with no rounding at all. PSNR's one rounding is in
        // log₁₀, so it agrees with 10 log₁₀(64) to 1 ulp-ish (stated 10⁻¹³ relative).
        let reference = dyadic_reference();
        for c in [0.125f32, -0.125] {
            let test = reference.map(|r| r + Vec3::splat(c));
            let cmp = Comparison::new(&test, &reference).unwrap();
            let c = f64::from(c);
            assert_eq!(cmp.mse(), c * c);
            assert_eq!(cmp.rmse(), c.abs());
            assert_eq!(cmp.mae(), c.abs());
            let expected = 10.0 * 64f64.log10();
            assert!((cmp.psnr(1.0) - expected).abs() <= 1e-13 * expected);
            // Peak 4: 10 log₁₀(16 · 64).
            assert!((cmp.psnr(4.0) - 10.0 * 1024f64.log10()).abs() <= 1e-13 * 31.0);
            assert_eq!(cmp.test_mean() - cmp.reference_mean(), DVec3::splat(c));
        }
        // Identical images: zero error, infinite PSNR.
        assert_eq!(mse(&reference, &reference), Ok(0.0));
        assert_eq!(psnr(&reference, &reference, 1.0), Ok(f64::INFINITY));
    }

    #[test]
    fn a_non_dyadic_offset_is_within_f32_rounding() {
        // c = 0.1: r + c is rounded to f32, so each d deviates from 0.1 by at most half an
        // ulp of r + c ≤ 1.1, i.e. 2⁻²⁴; hence |RMSE − 0.1| and |MAE − 0.1| ≤ 2⁻²⁴ + the f32
        // rounding of c itself (|0.1f32 − 0.1| < 1.5 · 10⁻⁹).
        let reference = dyadic_reference();
        let test = reference.map(|r| r + Vec3::splat(0.1));
        let cmp = Comparison::new(&test, &reference).unwrap();
        let tol = 2f64.powi(-24) + 1.5e-9;
        assert!((cmp.rmse() - 0.1).abs() <= tol, "{}", cmp.rmse());
        assert!((cmp.mae() - 0.1).abs() <= tol, "{}", cmp.mae());
        // PSNR = −20 log₁₀ RMSE; d(PSNR) = 20/ln 10 · d(RMSE)/RMSE.
        let psnr_tol = 20.0 / std::f64::consts::LN_10 * tol / 0.1;
        assert!(
            (cmp.psnr(1.0) - 20.0).abs() <= psnr_tol,
            "{}",
            cmp.psnr(1.0)
        );
    }

    #[test]
    fn relative_mse_of_a_known_case() {
        // Reference (0, 1, 3), test (0.1, 1.5, 2): terms 0.01/0.01, 0.25/1.01, 1/9.01.
        let reference = Image::from_pixels(1, 1, vec![Vec3::new(0.0, 1.0, 3.0)]);
        let test = Image::from_pixels(1, 1, vec![Vec3::new(0.1, 1.5, 2.0)]);
        let d0 = f64::from(0.1f32);
        let expected = (d0 * d0 / 0.01 + 0.25 / 1.01 + 1.0 / 9.01) / 3.0;
        let got = relative_mse(&test, &reference).unwrap();
        assert!(
            (got - expected).abs() <= 1e-15 * expected,
            "{got} vs {expected}"
        );
    }

    #[test]
    fn the_mask_excludes_pixels() {
        // Pixel 1 (the "light") is off by 1000; excluded, the metrics see only the rest.
        let reference =
            Image::from_pixels(3, 1, vec![Vec3::ONE, Vec3::splat(50.0), Vec3::splat(2.0)]);
        let mut test = reference.map(|r| r + Vec3::splat(0.5));
        test.set(1, 0, Vec3::splat(1050.0));
        let all = Comparison::new(&test, &reference).unwrap();
        assert!(all.mse() > 1e5);
        let mask = [false, true, false];
        let lit = all.excluding(&mask).unwrap();
        assert_eq!(lit.pixel_count(), 2);
        assert_eq!((lit.mse(), lit.rmse(), lit.mae()), (0.25, 0.5, 0.5));
        assert_eq!(lit.reference_mean(), DVec3::splat(1.5));
        assert_eq!(lit.test_mean(), DVec3::splat(2.0));
        assert_eq!(lit.mae_relative_to_mean(), 0.5 / 1.5);
        assert_eq!(
            all.excluding(&[true; 3]).unwrap_err(),
            MetricsError::NothingToCompare
        );
        assert_eq!(
            all.excluding(&[false; 2]).unwrap_err(),
            MetricsError::MaskLength {
                expected: 3,
                found: 2
            }
        );
    }

    #[test]
    fn images_of_different_sizes_are_rejected() {
        let err = mse(&Image::new(2, 3), &Image::new(3, 2)).unwrap_err();
        assert_eq!(
            err,
            MetricsError::SizeMismatch {
                which: "test",
                width: 2,
                height: 3,
                reference_width: 3,
                reference_height: 2
            }
        );
        assert_eq!(
            err.to_string(),
            "the test image is 2×3 pixels, the reference 3×2"
        );
        let image = Image::new(3, 2);
        let err = crate::z_test::z_test(&image, &Image::new(1, 1), &image, None, 0.01).unwrap_err();
        assert!(matches!(
            err,
            MetricsError::SizeMismatch {
                which: "test variance",
                ..
            }
        ));
    }
}
