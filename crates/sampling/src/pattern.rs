//! Pixel sample patterns: where in the pixel the n film samples of a pixel go.
//!
//! With n samples per pixel split into an nx × ny grid of strata ([`strata`]), a pattern
//! writes n offsets in [0, 1)²:
//!
//! - [`Pattern::Grid`]: the cell centres ((i + ½)/nx, (j + ½)/ny), the same in every pixel
//!   (regular supersampling; aliases on periodic detail).
//! - [`Pattern::Random`]: n independent uniform points.
//! - [`Pattern::Jittered`]: one uniform point in each stratum, ((i + ξ)/nx, (j + ξ′)/ny)
//!   (Cook 1986, "Stochastic Sampling in Computer Graphics"); variance never exceeds that of
//!   `Random`.
//! - [`Pattern::PoissonDisk`]: a precomputed toroidal Poisson-disk set of n points
//!   ([`PoissonDisk`], built once per render), moved per pixel by a random toroidal shift
//!   x ↦ fract(x + o) (a Cranley–Patterson rotation; Cranley and Patterson 1976). The shift
//!   preserves toroidal distances, so every pixel's points keep the set's minimum distance
//!   (within the pixel; points of neighbouring pixels are not coordinated). This is how an
//!   exact sample count per pixel is obtained from dart throwing, which cannot be stopped at
//!   a prescribed count for a fixed radius.
//! - [`Pattern::Sobol`]: the n points of dimension 0 of the padded Owen-scrambled Sobol'
//!   sampler ([`sobol`](crate::sobol)): a (0, m, 2)-net for n = 2ᵐ, stratified in every
//!   elementary box of area 1/n at once, not only in the grid's. The distributed tracer
//!   then draws its other dimensions (lens, time, light, BRDF) from the same sampler.
//!
//! The per-pixel randomness comes from a PCG32 stream selected by hash(pixel, seed), so a
//! pixel's pattern does not depend on which pixels were filled before or by which thread.

use std::fmt;
use std::str::FromStr;

use glam::{UVec2, Vec2};

use crate::hash::{hash4, mix64};
use crate::poisson::PoissonDisk;
use crate::rng::Pcg32;

/// Tag distinguishing pattern streams from the sampler streams of the same pixel.
const PATTERN_TAG: u64 = 0x5041_5454_4552_4e31; // "PATTERN1"

/// How the samples of a pixel are placed; see the [module documentation](self).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Pattern {
    /// Cell centres of the strata grid.
    Grid,
    /// Independent uniform points.
    Random,
    /// One uniform point per stratum (stratified sampling).
    #[default]
    Jittered,
    /// A toroidal Poisson-disk set, shifted per pixel.
    PoissonDisk,
    /// Owen-scrambled Sobol' points (a scrambled (0, m, 2)-net for 2ᵐ samples).
    Sobol,
}

impl Pattern {
    /// Every pattern, in declaration order.
    pub const ALL: [Self; 5] = [
        Self::Grid,
        Self::Random,
        Self::Jittered,
        Self::PoissonDisk,
        Self::Sobol,
    ];

    /// The short name: `"grid"`, `"random"`, `"jitter"`, `"poisson"` or `"sobol"` (what
    /// [`FromStr`] accepts).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Grid => "grid",
            Self::Random => "random",
            Self::Jittered => "jitter",
            Self::PoissonDisk => "poisson",
            Self::Sobol => "sobol",
        }
    }
}

impl fmt::Display for Pattern {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The error of parsing a [`Pattern`] from a string that is none of its names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParsePatternError {
    input: String,
}

impl ParsePatternError {
    /// The string that failed to parse.
    #[must_use]
    pub fn input(&self) -> &str {
        &self.input
    }
}

impl fmt::Display for ParsePatternError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown pixel pattern `{}` (expected grid, random, jitter, poisson or sobol)",
            self.input
        )
    }
}

impl std::error::Error for ParsePatternError {}

impl FromStr for Pattern {
    type Err = ParsePatternError;

    /// Parses one of the names returned by [`Pattern::name`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| ParsePatternError {
                input: s.to_owned(),
            })
    }
}

/// The stratification of `n` samples: the factorisation n = nx·ny closest to square, with
/// nx ≥ ny, returned as (nx, ny).
///
/// ny is the largest divisor of n not above √n, so a perfect square gives √n × √n, 8 gives
/// 4 × 2 and a prime gives n × 1 (a prime count stratifies in x only).
///
/// # Panics
///
/// If `n == 0`.
#[must_use]
pub fn strata(n: u32) -> UVec2 {
    assert!(n > 0, "strata: n must be positive");
    let mut ny = n.isqrt();
    while !n.is_multiple_of(ny) {
        ny -= 1;
    }
    UVec2::new(n / ny, ny)
}

/// The point (i + u)/n of stratum `i` of `n` along one axis, nudged by an ulp where rounding
/// would put it outside [i/n, (i + 1)/n) (the f64 product x·n of an f32 x and n < 2²⁹ is
/// exact, so the membership test is exact).
#[inline]
fn in_stratum(i: u32, n: u32, u: f32) -> f32 {
    let mut x = (i as f32 + u) / n as f32;
    let (lo, hi, nf) = (f64::from(i), f64::from(i + 1), f64::from(n));
    while f64::from(x) * nf < lo {
        x = x.next_up();
    }
    while f64::from(x) * nf >= hi {
        x = x.next_down();
    }
    x
}

/// 2²⁴: the lattice of [`Pcg32::next_f32`] values.
const LATTICE: f32 = (1u32 << 24) as f32;

/// fract(p + o) per coordinate, exact for coordinates on the 2⁻²⁴ lattice.
#[inline]
fn toroidal_shift(p: Vec2, o: Vec2) -> Vec2 {
    let s = |a: f32, b: f32| {
        let k = (a * LATTICE) as u32 + (b * LATTICE) as u32;
        (k & 0x00ff_ffff) as f32 / LATTICE
    };
    Vec2::new(s(p.x, o.x), s(p.y, o.y))
}

/// A pixel sample pattern for a whole render: the pattern, the count and, for
/// [`Pattern::PoissonDisk`], the precomputed point set.
///
/// ```
/// use glam::{UVec2, Vec2};
/// use strahl_sampling::{Pattern, PixelPattern};
///
/// let pattern = PixelPattern::new(Pattern::Jittered, 16, 42);
/// let mut offsets = [Vec2::ZERO; 16];
/// pattern.fill(UVec2::new(5, 9), &mut offsets);
/// assert!(offsets.iter().all(|o| o.cmpge(Vec2::ZERO).all() && o.cmplt(Vec2::ONE).all()));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PixelPattern {
    pattern: Pattern,
    samples_per_pixel: u32,
    seed: u64,
    strata: UVec2,
    poisson: Option<PoissonDisk>,
}

impl PixelPattern {
    /// Prepares `pattern` with `samples_per_pixel` samples; `seed` selects the per-pixel
    /// randomness (and the Poisson-disk set).
    ///
    /// # Panics
    ///
    /// If `samples_per_pixel == 0`.
    #[must_use]
    pub fn new(pattern: Pattern, samples_per_pixel: u32, seed: u64) -> Self {
        assert!(
            samples_per_pixel > 0,
            "PixelPattern::new: samples_per_pixel must be positive"
        );
        let poisson =
            (pattern == Pattern::PoissonDisk).then(|| PoissonDisk::new(samples_per_pixel, seed));
        Self {
            pattern,
            samples_per_pixel,
            seed,
            strata: strata(samples_per_pixel),
            poisson,
        }
    }

    /// The pattern.
    #[must_use]
    #[inline]
    pub fn pattern(&self) -> Pattern {
        self.pattern
    }

    /// The number of samples per pixel n.
    #[must_use]
    #[inline]
    pub fn samples_per_pixel(&self) -> u32 {
        self.samples_per_pixel
    }

    /// The strata grid (nx, ny) = [`strata`]`(n)` used by `Grid` and `Jittered`.
    #[must_use]
    #[inline]
    pub fn strata(&self) -> UVec2 {
        self.strata
    }

    /// The Poisson-disk set, for [`Pattern::PoissonDisk`].
    #[must_use]
    #[inline]
    pub fn poisson_disk(&self) -> Option<&PoissonDisk> {
        self.poisson.as_ref()
    }

    /// Writes the n film offsets in [0, 1)² of `pixel` into `out`. Grid and jittered points
    /// are in row-major stratum order: `out[j·nx + i]` lies in stratum (i, j).
    ///
    /// Deterministic: the same pixel and seed always give the same offsets. Allocates nothing.
    ///
    /// # Panics
    ///
    /// If `out.len() != samples_per_pixel`.
    pub fn fill(&self, pixel: UVec2, out: &mut [Vec2]) {
        assert_eq!(
            out.len(),
            self.samples_per_pixel as usize,
            "PixelPattern::fill: out.len() must equal samples_per_pixel"
        );
        let h = hash4(
            u64::from(pixel.x),
            u64::from(pixel.y),
            self.seed,
            PATTERN_TAG,
        );
        let mut rng = Pcg32::new(mix64(h), h);
        let UVec2 { x: nx, y: ny } = self.strata;
        match self.pattern {
            Pattern::Grid => {
                let cell = Vec2::ONE / self.strata.as_vec2();
                for (k, o) in out.iter_mut().enumerate() {
                    let (i, j) = (k as u32 % nx, k as u32 / nx);
                    *o = (Vec2::new(i as f32, j as f32) + 0.5) * cell;
                }
            }
            Pattern::Random => {
                for o in out.iter_mut() {
                    let x = rng.next_f32();
                    *o = Vec2::new(x, rng.next_f32());
                }
            }
            Pattern::Jittered => {
                for (k, o) in out.iter_mut().enumerate() {
                    let (i, j) = (k as u32 % nx, k as u32 / nx);
                    let x = in_stratum(i, nx, rng.next_f32());
                    *o = Vec2::new(x, in_stratum(j, ny, rng.next_f32()));
                }
            }
            Pattern::Sobol => {
                let s = crate::sobol::SobolPixel::new(pixel, self.samples_per_pixel, self.seed);
                for (k, o) in out.iter_mut().enumerate() {
                    *o = s.sample_2d(k as u32, 0);
                }
            }
            Pattern::PoissonDisk => {
                let set = self
                    .poisson
                    .as_ref()
                    .expect("PixelPattern: Poisson-disk set is built in new");
                let x = rng.next_f32();
                let shift = Vec2::new(x, rng.next_f32());
                for (o, &p) in out.iter_mut().zip(set.points()) {
                    *o = toroidal_shift(p, shift);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strata_examples() {
        assert_eq!(strata(1), UVec2::new(1, 1));
        assert_eq!(strata(8), UVec2::new(4, 2));
        assert_eq!(strata(12), UVec2::new(4, 3));
        assert_eq!(strata(16), UVec2::new(4, 4));
        assert_eq!(strata(17), UVec2::new(17, 1));
    }

    #[test]
    fn names_round_trip() {
        for p in Pattern::ALL {
            assert_eq!(p.name().parse::<Pattern>(), Ok(p));
        }
        let err = "hex".parse::<Pattern>().unwrap_err();
        assert_eq!(err.input(), "hex");
        assert!(err.to_string().contains("hex"));
        assert_eq!(Pattern::default(), Pattern::Jittered);
    }

    #[test]
    fn in_stratum_bounds() {
        let top = 1.0 - 1.0 / LATTICE;
        for n in [1, 3, 7, 17, 1000] {
            for i in 0..n {
                for u in [0.0, 0.5, top] {
                    let x = in_stratum(i, n, u);
                    let t = f64::from(x) * f64::from(n);
                    assert!(t >= f64::from(i) && t < f64::from(i + 1));
                }
            }
        }
    }

    #[test]
    fn shift_wraps() {
        let p = Vec2::new(0.75, 0.25);
        assert_eq!(
            toroidal_shift(p, Vec2::new(0.5, 0.5)),
            Vec2::new(0.25, 0.75)
        );
    }
}
