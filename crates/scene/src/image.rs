//! Images: `width × height` linear RGB pixels, row-major, top row first, and the size limits
//! images and films share.
//!
//! Pixel (0, 0) is the top-left pixel, x goes right and y goes down. A rendered image holds the
//! box-filtered mean radiance of each pixel ([`crate::Film::to_image`]); the error metrics of
//! [`crate::Comparison`] and the readers and writers of `strahl-io` take it.
//!
//! ```
//! use strahl_scene::Image;
//! use glam::Vec3;
//!
//! let mut image = Image::new(4, 3);
//! image.set(3, 0, Vec3::new(4.0, 8.0, 12.0)); // the top-right pixel
//! assert_eq!(image.pixels()[3], Vec3::new(4.0, 8.0, 12.0));
//! assert_eq!(image.mean(), Vec3::new(4.0, 8.0, 12.0) / 12.0);
//! ```

use glam::{DVec3, Vec3};
use thiserror::Error;

/// The largest number of pixels a [`Film`](crate::Film) or [`Image`] may have: 2²⁸ (268 435 456, a
/// 16 384 × 16 384 image), about 14 GB of film accumulators.
pub const MAX_PIXELS: u64 = 1 << 28;

/// Why a film or image of the requested size cannot be made.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
pub enum SizeError {
    /// The width or the height is zero.
    #[error("a {width}×{height} image has no pixels")]
    Empty {
        /// The requested width.
        width: u32,
        /// The requested height.
        height: u32,
    },
    /// width · height exceeds [`MAX_PIXELS`].
    #[error("a {width}×{height} image exceeds the limit of 2²⁸ pixels")]
    TooLarge {
        /// The requested width.
        width: u32,
        /// The requested height.
        height: u32,
    },
}

/// Checks a size against the limits and returns its number of pixels.
pub(crate) fn pixel_count(width: u32, height: u32) -> Result<usize, SizeError> {
    if width == 0 || height == 0 {
        return Err(SizeError::Empty { width, height });
    }
    let n = u64::from(width) * u64::from(height);
    if n > MAX_PIXELS {
        return Err(SizeError::TooLarge { width, height });
    }
    // n ≤ 2²⁸ fits every usize of 32 bits or more.
    Ok(n as usize)
}

/// A linear RGB image of `width × height` pixels, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    width: u32,
    height: u32,
    pixels: Vec<Vec3>,
}

impl Image {
    /// A black image of `width × height` pixels.
    ///
    /// # Errors
    ///
    /// [`SizeError`] if the width or height is zero or width · height exceeds [`MAX_PIXELS`].
    pub fn try_new(width: u32, height: u32) -> Result<Self, SizeError> {
        let n = pixel_count(width, height)?;
        Ok(Self {
            width,
            height,
            pixels: vec![Vec3::ZERO; n],
        })
    }

    /// A black image of `width × height` pixels.
    ///
    /// # Panics
    ///
    /// If the width or height is zero or width · height exceeds [`MAX_PIXELS`].
    #[must_use]
    pub fn new(width: u32, height: u32) -> Self {
        Self::try_new(width, height).unwrap_or_else(|e| panic!("Image::new: {e}"))
    }

    /// An image from its pixels, row-major, top row first.
    ///
    /// # Panics
    ///
    /// If `pixels.len() != width · height`, or the size is not allowed (see
    /// [`Image::try_new`]).
    #[must_use]
    pub fn from_pixels(width: u32, height: u32, pixels: Vec<Vec3>) -> Self {
        let n = pixel_count(width, height).unwrap_or_else(|e| panic!("Image::from_pixels: {e}"));
        assert_eq!(
            pixels.len(),
            n,
            "Image::from_pixels: {} pixels for a {width}×{height} image",
            pixels.len()
        );
        Self {
            width,
            height,
            pixels,
        }
    }

    /// The number of columns.
    #[inline]
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// The number of rows.
    #[inline]
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    #[inline]
    fn index(&self, x: u32, y: u32) -> usize {
        pixel_index(self.width, self.height, x, y, "image")
    }

    /// Pixel (x, y).
    ///
    /// # Panics
    ///
    /// If (x, y) lies outside the image.
    #[inline]
    #[must_use]
    pub fn get(&self, x: u32, y: u32) -> Vec3 {
        self.pixels[self.index(x, y)]
    }

    /// Sets pixel (x, y).
    ///
    /// # Panics
    ///
    /// If (x, y) lies outside the image.
    #[inline]
    pub fn set(&mut self, x: u32, y: u32, value: Vec3) {
        let i = self.index(x, y);
        self.pixels[i] = value;
    }

    /// The pixels, row-major, top row first.
    #[inline]
    #[must_use]
    pub fn pixels(&self) -> &[Vec3] {
        &self.pixels
    }

    /// The pixels, mutably, row-major, top row first.
    #[inline]
    #[must_use]
    pub fn pixels_mut(&mut self) -> &mut [Vec3] {
        &mut self.pixels
    }

    /// The pixels, by value.
    #[must_use]
    pub fn into_pixels(self) -> Vec<Vec3> {
        self.pixels
    }

    /// The image with `f` applied to every pixel.
    #[must_use]
    pub fn map(&self, f: impl FnMut(Vec3) -> Vec3) -> Image {
        Image {
            width: self.width,
            height: self.height,
            pixels: self.pixels.iter().copied().map(f).collect(),
        }
    }

    /// The mean pixel value, per channel, summed in `f64`.
    #[must_use]
    pub fn mean(&self) -> Vec3 {
        let sum: DVec3 = self.pixels.iter().map(|p| p.as_dvec3()).sum();
        (sum / self.pixels.len() as f64).as_vec3()
    }
}

/// The row-major index of pixel (x, y) of a `width` × `height` raster (`what` names it in the
/// panic message).
///
/// # Panics
/// If (x, y) lies outside the raster.
#[inline]
pub(crate) fn pixel_index(width: u32, height: u32, x: u32, y: u32, what: &str) -> usize {
    assert!(
        x < width && y < height,
        "pixel ({x}, {y}) outside the {width}×{height} {what}"
    );
    y as usize * width as usize + x as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Film;

    #[test]
    fn sizes_are_checked() {
        assert_eq!(
            Film::try_new(0, 5),
            Err(SizeError::Empty {
                width: 0,
                height: 5
            })
        );
        assert_eq!(
            Film::try_new(1 << 14, (1 << 14) + 1),
            Err(SizeError::TooLarge {
                width: 1 << 14,
                height: (1 << 14) + 1
            })
        );
        assert!(Image::try_new(u32::MAX, u32::MAX).is_err());
    }

    #[test]
    fn image_accessors_are_row_major_top_first() {
        let pixels: Vec<Vec3> = (0..6).map(|i| Vec3::splat(i as f32)).collect();
        let mut image = Image::from_pixels(3, 2, pixels);
        assert_eq!(image.get(2, 0), Vec3::splat(2.0));
        assert_eq!(image.get(0, 1), Vec3::splat(3.0));
        image.set(1, 1, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(image.pixels()[4], Vec3::new(1.0, 2.0, 3.0));
        let doubled = image.map(|p| 2.0 * p);
        assert_eq!(doubled.get(1, 1), Vec3::new(2.0, 4.0, 6.0));
        // (0 + 1 + 2 + 3 + 5) + the (1, 2, 3) pixel, over 6.
        assert_eq!(image.mean(), Vec3::new(12.0 / 6.0, 13.0 / 6.0, 14.0 / 6.0));
    }

    #[test]
    #[should_panic(expected = "5 pixels for a 3×2 image")]
    fn from_pixels_checks_the_length() {
        let _ = Image::from_pixels(3, 2, vec![Vec3::ZERO; 5]);
    }
}
