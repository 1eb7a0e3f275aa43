//! The film: per-pixel accumulation of radiance samples, tiles that merge exactly, and the
//! finished [`Image`].
//!
//! A pixel's value is the box-filtered mean radiance over the pixel: with samples x₁ … xₙ (linear
//! RGB) taken at uniformly distributed points of the pixel, the estimate is the sample mean
//! x̄ = Σxᵢ / n. The film keeps, per pixel and channel, Σx, Σx² and n, from which it also gives
//! the unbiased sample variance
//!
//! s² = (Σx² − (Σx)² / n) / (n − 1)
//!
//! and the variance of the mean s² / n, the per-pixel standard error squared that the z-test of
//! [`crate::Comparison::z_test`] compares renders with (after Mitsuba 3's render tests).
//!
//! # Why the sums are fixed-point integers
//!
//! Samples and means are `f32` (`Vec3`), but the sums are integers ([`PixelSums`]): per
//! channel, a sample x is rounded to q = round(x · 2³²) (an `i64`), q enters Σx (an `i128`) and
//! round(q² / 2³²) enters Σx² (a `u128`), both in units of 2⁻³². Integer addition is exact and
//! associative, so a pixel's sums are the same bits whatever order and grouping its samples
//! were added in: tiles merged in any order, and films rendered as separate parts of the same
//! samples (on other machines, say) and added, equal the film of one process, bit for bit.
//! Floating-point sums cannot do that: (a + b) + c and a + (b + c) differ in their last bits.
//!
//! - **Precision:** each sample is rounded by at most 2⁻³³ ≈ 1.2 · 10⁻¹⁰ (below an `f32`'s
//!   own rounding for |x| ≥ 2⁻⁹), and x² by about 2|x| · 2⁻³³ + 2⁻³³, far below the noise of any
//!   estimate. The sums are exact beyond that, so the variance's cancellation (Σx² and
//!   (Σx)²/n nearly equal) magnifies only the one rounding of converting them to `f64`:
//!   relative error about 2⁻⁵³ (μ/σ)², where `f64` sums have n times that and `f32` sums are
//!   useless (the test `fixed_point_sums_keep_the_variance_accurate` shows both).
//! - **Range:** |x| < 2³¹ ([`SAMPLE_LIMIT`], about 2.1 · 10⁹) and n < 2³², so the sums
//!   cannot overflow. A NaN sample makes its pixel's channel NaN, and a sample beyond the
//!   limit or infinite makes it ±∞ (NaN if both signs came in), which the error metrics then
//!   report rather than hide.
//! - **Cost:** 112 bytes per pixel (52 with the `f64` sums pbrt-v4's `RGBFilm` keeps), and
//!   per sample and channel a rounding, a 64 × 64-bit product and two 128-bit additions.
//!
//! # Tiles
//!
//! [`Film::tiles`] cuts the film into [`TileRect`]s, row-major from the top-left, the last
//! column and row clipped; a renderer fills one [`FilmTile`] per rectangle (each on its own
//! thread, say) and [`Film::merge`]s it. Merging adds the tile's accumulators to the film's.
//! Integer sums make the film's accumulators bit-identical to adding the same samples to the
//! film directly, whatever order the tiles are merged in (and whether or not they overlap).
//!
//! # Parts
//!
//! A render too large for one machine is split into N [`Part`]s, by pixel sample indices
//! (every part covers the image) or by tiles ([`Split`]); each part's film is rendered in its
//! own process (on its own machine, under a batch scheduler), written as a *partial film*
//! (`strahl_io::part`), and the films are added ([`Film::add`]). The integer sums make the
//! result bit-identical to the film of one process rendering all samples.
//!
//! Conventions: pixel (0, 0) is the top-left pixel, x goes right and y goes down; images are
//! stored row-major, top row first.
//!
//! ```
//! use strahl_scene::{Film, FilmTile};
//! use glam::Vec3;
//!
//! let mut film = Film::new(40, 30);
//! for rect in film.tiles(16) {
//!     let mut tile = FilmTile::new(rect);
//!     for y in rect.y0..rect.y0 + rect.height {
//!         for x in rect.x0..rect.x0 + rect.width {
//!             tile.add_sample(x, y, Vec3::splat(1.0));
//!             tile.add_sample(x, y, Vec3::splat(3.0));
//!         }
//!     }
//!     film.merge(&tile);
//! }
//! assert_eq!(film.mean(39, 29), Vec3::splat(2.0));
//! assert_eq!(film.variance(39, 29), Vec3::splat(2.0)); // ((1 − 2)² + (3 − 2)²) / (2 − 1)
//! let image = film.to_image();
//! assert_eq!(image.mean(), Vec3::splat(2.0));
//! ```

use glam::{DVec3, Vec3};

use crate::image::{Image, SizeError, pixel_count};

mod part;
mod sums;
pub use part::{Part, PartError, Split};
pub use sums::{PixelSums, SAMPLE_LIMIT};

/// The per-pixel accumulators of a film or tile.
#[derive(Clone, Debug, PartialEq)]
struct Sums(Vec<PixelSums>);

impl Sums {
    fn zeros(n: usize) -> Self {
        Self(vec![PixelSums::default(); n])
    }

    #[inline]
    fn add(&mut self, i: usize, radiance: Vec3) {
        self.0[i].add_sample(radiance);
    }

    /// Adds pixel `j` of `other` to pixel `i` of `self`.
    #[inline]
    fn add_from(&mut self, i: usize, other: &Self, j: usize) {
        self.0[i].add(&other.0[j]);
    }

    fn mean(&self, i: usize) -> Vec3 {
        self.0[i].mean()
    }

    fn variance(&self, i: usize) -> DVec3 {
        self.0[i].variance()
    }
}

/// A rectangle of pixels `x0 ≤ x < x0 + width`, `y0 ≤ y < y0 + height` in film coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TileRect {
    /// The leftmost column.
    pub x0: u32,
    /// The top row.
    pub y0: u32,
    /// The number of columns.
    pub width: u32,
    /// The number of rows.
    pub height: u32,
}

impl TileRect {
    /// Whether pixel (x, y) lies in the rectangle.
    #[inline]
    #[must_use]
    pub fn contains(&self, x: u32, y: u32) -> bool {
        x >= self.x0 && y >= self.y0 && x - self.x0 < self.width && y - self.y0 < self.height
    }
}

/// The iterator of [`Film::tiles`]: rectangles of at most `tile_size × tile_size` pixels that
/// partition the film, row-major from the top-left, the last column and row clipped.
///
/// It holds no borrow of the film, so the film can be merged into while iterating.
#[derive(Clone, Debug)]
pub struct Tiles {
    width: u32,
    height: u32,
    size: u32,
    columns: u32,
    next: u32,
    end: u32,
}

impl Iterator for Tiles {
    type Item = TileRect;

    fn next(&mut self) -> Option<TileRect> {
        if self.next == self.end {
            return None;
        }
        let (column, row) = (self.next % self.columns, self.next / self.columns);
        self.next += 1;
        let (x0, y0) = (column * self.size, row * self.size);
        Some(TileRect {
            x0,
            y0,
            width: self.size.min(self.width - x0),
            height: self.size.min(self.height - y0),
        })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = (self.end - self.next) as usize;
        (n, Some(n))
    }
}

impl ExactSizeIterator for Tiles {}
impl std::iter::FusedIterator for Tiles {}

/// The accumulators of one rectangle of a [`Film`], filled independently of the film (on
/// another thread, say) and added to it by [`Film::merge`].
#[derive(Clone, Debug, PartialEq)]
pub struct FilmTile {
    rect: TileRect,
    sums: Sums,
}

impl FilmTile {
    /// An empty tile covering `rect`.
    ///
    /// # Panics
    ///
    /// If `rect` is empty or larger than [`MAX_PIXELS`](crate::MAX_PIXELS).
    #[must_use]
    pub fn new(rect: TileRect) -> Self {
        let n = pixel_count(rect.width, rect.height).unwrap_or_else(|e| panic!("FilmTile: {e}"));
        Self {
            rect,
            sums: Sums::zeros(n),
        }
    }

    /// The rectangle of the film this tile covers.
    #[inline]
    #[must_use]
    pub fn rect(&self) -> TileRect {
        self.rect
    }

    /// Adds one radiance sample to pixel (x, y), in film coordinates.
    ///
    /// # Panics
    ///
    /// If (x, y) lies outside the tile's rectangle, or the pixel already has `u32::MAX`
    /// samples.
    #[inline]
    pub fn add_sample(&mut self, x: u32, y: u32, radiance: Vec3) {
        assert!(
            self.rect.contains(x, y),
            "pixel ({x}, {y}) outside the tile {:?}",
            self.rect
        );
        let i =
            (y - self.rect.y0) as usize * self.rect.width as usize + (x - self.rect.x0) as usize;
        self.sums.add(i, radiance);
    }
}

/// A film of `width × height` pixels accumulating linear RGB radiance samples: per pixel and
/// channel Σx and Σx² (in fixed point, see the [module docs](self)) and the sample count n.
///
/// A NaN sample makes its pixel's mean NaN, an infinite one (or one beyond [`SAMPLE_LIMIT`])
/// infinite, which the error metrics then report rather than hide.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    width: u32,
    height: u32,
    sums: Sums,
}

impl Film {
    /// An empty film of `width × height` pixels.
    ///
    /// # Errors
    ///
    /// [`SizeError`] if the width or height is zero or width · height exceeds [`MAX_PIXELS`](crate::MAX_PIXELS).
    pub fn try_new(width: u32, height: u32) -> Result<Self, SizeError> {
        let n = pixel_count(width, height)?;
        Ok(Self {
            width,
            height,
            sums: Sums::zeros(n),
        })
    }

    /// An empty film of `width × height` pixels.
    ///
    /// # Panics
    ///
    /// If the width or height is zero or width · height exceeds [`MAX_PIXELS`](crate::MAX_PIXELS); see
    /// [`Film::try_new`].
    #[must_use]
    pub fn new(width: u32, height: u32) -> Self {
        Self::try_new(width, height).unwrap_or_else(|e| panic!("Film::new: {e}"))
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
        crate::image::pixel_index(self.width, self.height, x, y, "film")
    }

    /// Adds one radiance sample to pixel (x, y).
    ///
    /// # Panics
    ///
    /// If (x, y) lies outside the film, or the pixel already has `u32::MAX` samples.
    #[inline]
    pub fn add_sample(&mut self, x: u32, y: u32, radiance: Vec3) {
        let i = self.index(x, y);
        self.sums.add(i, radiance);
    }

    /// The mean of pixel (x, y)'s samples, Σx / n; zero if it has none.
    ///
    /// # Panics
    ///
    /// If (x, y) lies outside the film.
    #[must_use]
    pub fn mean(&self, x: u32, y: u32) -> Vec3 {
        self.sums.mean(self.index(x, y))
    }

    /// The number of samples pixel (x, y) has received.
    ///
    /// # Panics
    ///
    /// If (x, y) lies outside the film.
    #[must_use]
    pub fn samples(&self, x: u32, y: u32) -> u32 {
        self.sums.0[self.index(x, y)].count
    }

    /// The unbiased sample variance of pixel (x, y)'s samples, per channel:
    /// s² = (Σx² − (Σx)² / n) / (n − 1), computed in `f64` and clamped to ≥ 0 against rounding;
    /// zero for fewer than two samples.
    ///
    /// # Panics
    ///
    /// If (x, y) lies outside the film.
    #[must_use]
    pub fn variance(&self, x: u32, y: u32) -> Vec3 {
        self.sums.variance(self.index(x, y)).as_vec3()
    }

    /// The estimated variance of pixel (x, y)'s mean, s² / n (the squared standard error);
    /// zero for fewer than two samples.
    ///
    /// # Panics
    ///
    /// If (x, y) lies outside the film.
    #[must_use]
    pub fn variance_of_mean(&self, x: u32, y: u32) -> Vec3 {
        let i = self.index(x, y);
        (self.sums.variance(i) / f64::from(self.sums.0[i].count.max(1))).as_vec3()
    }

    /// The rectangles of at most `tile_size × tile_size` pixels that partition the film,
    /// row-major from the top-left, the last column and row clipped.
    ///
    /// # Panics
    ///
    /// If `tile_size` is zero.
    #[must_use]
    pub fn tiles(&self, tile_size: u32) -> Tiles {
        assert!(tile_size > 0, "Film::tiles: the tile size is zero");
        let columns = self.width.div_ceil(tile_size);
        let rows = self.height.div_ceil(tile_size);
        Tiles {
            width: self.width,
            height: self.height,
            size: tile_size,
            columns,
            next: 0,
            // At most 2²⁸ tiles, as there are at most 2²⁸ pixels.
            end: columns * rows,
        }
    }

    /// Adds a tile's accumulators to the film's pixels it covers. Merging tiles that partition
    /// the film gives, in any order, accumulators bit-identical to adding the same samples to
    /// the film directly (see the [module docs](self)).
    ///
    /// # Panics
    ///
    /// If the tile's rectangle is not inside the film, or a pixel's count would exceed
    /// `u32::MAX`.
    pub fn merge(&mut self, tile: &FilmTile) {
        let r = tile.rect;
        assert!(
            r.x0 < self.width
                && r.y0 < self.height
                && r.width <= self.width - r.x0
                && r.height <= self.height - r.y0,
            "tile {r:?} not inside the {}×{} film",
            self.width,
            self.height
        );
        for row in 0..r.height as usize {
            let film_row = (r.y0 as usize + row) * self.width as usize + r.x0 as usize;
            let tile_row = row * r.width as usize;
            for column in 0..r.width as usize {
                self.sums
                    .add_from(film_row + column, &tile.sums, tile_row + column);
            }
        }
    }

    /// Adds another film's accumulators pixel by pixel: exactly as if its samples had been
    /// added to this film, in any order (see the [module docs](self)).
    ///
    /// # Panics
    ///
    /// If the films differ in size, or a pixel's count would exceed `u32::MAX`.
    pub fn add(&mut self, other: &Film) {
        assert!(
            self.width == other.width && self.height == other.height,
            "Film::add: a {}×{} film added to a {}×{} one",
            other.width,
            other.height,
            self.width,
            self.height
        );
        for i in 0..self.sums.0.len() {
            self.sums.add_from(i, &other.sums, i);
        }
    }

    /// Every pixel's accumulators, row-major from the top-left: what a partial film stores.
    #[must_use]
    pub fn pixel_sums(&self) -> &[PixelSums] {
        &self.sums.0
    }

    /// The film of `width × height` pixels holding `sums` (row-major from the top-left), as
    /// [`Film::pixel_sums`] gives them.
    ///
    /// # Errors
    ///
    /// [`SizeError`] if the width or height is zero or width · height exceeds
    /// [`MAX_PIXELS`](crate::MAX_PIXELS).
    ///
    /// # Panics
    ///
    /// If `sums` does not hold width · height pixels.
    pub fn from_pixel_sums(
        width: u32,
        height: u32,
        sums: Vec<PixelSums>,
    ) -> Result<Self, SizeError> {
        let n = pixel_count(width, height)?;
        assert_eq!(
            sums.len(),
            n,
            "Film::from_pixel_sums: {} pixels for a {width}×{height} film",
            sums.len()
        );
        Ok(Self {
            width,
            height,
            sums: Sums(sums),
        })
    }

    /// The image of the pixel means (zero where a pixel has no samples).
    #[must_use]
    pub fn to_image(&self) -> Image {
        self.image_of(|s, i| s.mean(i))
    }

    /// The image of the per-pixel sample variances s² (see [`Film::variance`]).
    #[must_use]
    pub fn to_variance_image(&self) -> Image {
        self.image_of(|s, i| s.variance(i).as_vec3())
    }

    /// The image of the per-pixel variances of the mean s² / n (see
    /// [`Film::variance_of_mean`]), the test variance [`crate::Comparison::z_test`] takes.
    #[must_use]
    pub fn to_variance_of_mean_image(&self) -> Image {
        self.image_of(|s, i| (s.variance(i) / f64::from(s.0[i].count.max(1))).as_vec3())
    }

    fn image_of(&self, f: impl Fn(&Sums, usize) -> Vec3) -> Image {
        let pixels = (0..self.sums.0.len()).map(|i| f(&self.sums, i)).collect();
        Image::from_pixels(self.width, self.height, pixels)
    }
}

#[cfg(test)]
#[path = "film_tests.rs"]
mod tests;
