//! Sampling the unit square with a bilinear density: a warp applied *before* another map, so
//! that the product of a smooth factor (the cosine at a receiver) and that map's own density
//! is sampled.
//!
//! With weights w₀₀, w₁₀, w₀₁, w₁₁ ≥ 0 at the corners (0, 0), (1, 0), (0, 1), (1, 1) (the
//! array `[w₀₀, w₁₀, w₀₁, w₁₁]`, not all 0), the density on [0, 1]² is the bilinear
//! interpolation of the corners, normalised:
//!
//! p(x, y) = 4 ((1 − x)(1 − y) w₀₀ + x(1 − y) w₁₀ + (1 − x) y w₀₁ + x y w₁₁) / Σw.
//!
//! It factors into the marginal of y, linear between a = w₀₀ + w₁₀ and b = w₀₁ + w₁₁, and the
//! conditional of x given y, linear between (1 − y) w₀₀ + y w₀₁ and (1 − y) w₁₀ + y w₁₁. A
//! linear density p(t) = 2((1 − t) a + t b)/(a + b) has the cumulative distribution
//! F(t) = t((2 − t) a + t b)/(a + b), inverted without cancellation as
//!
//! t = ξ (a + b) / (a + √((1 − ξ) a² + ξ b²)),
//!
//! so the warp is two such inversions and its inverse two evaluations of F.
//!
//! Renderers use it to sample the cosine factor at a receiver: the square is warped by the
//! bilinear interpolation of the cosines at the four points that its corners map to, and then
//! mapped onto the light (a spherical triangle or rectangle); the direction's density is the
//! product of the two densities. This is pbrt-v4's "warp product sampling" (Pharr, Jakob and
//! Humphreys, *Physically Based Rendering*, 4th ed., §A.5.2 and §6.5.4,
//! `SampleBilinear`/`BilinearPDF`), after Hart, Pharr, Müller, Lopes, McGuire and Shirley,
//! "Practical Product Sampling by Fitting and Composing Warps" (EGSR 2020).

use glam::Vec2;

/// The inverse of the cumulative distribution of the linear density between `a` (at 0) and
/// `b` (at 1), a, b ≥ 0 not both 0: t with F(t) = ξ.
#[inline]
fn sample_linear(xi: f32, a: f32, b: f32) -> f32 {
    if a == b {
        return xi;
    }
    if xi == 0.0 {
        return 0.0; // also where a = 0, which would divide 0 by 0 below
    }
    let t = xi * (a + b) / (a + ((1.0 - xi) * a * a + xi * b * b).sqrt());
    t.min(1.0 - f32::EPSILON / 2.0)
}

/// The cumulative distribution F(t) of the linear density between `a` and `b`.
#[inline]
fn invert_linear(t: f32, a: f32, b: f32) -> f32 {
    if a == b {
        return t;
    }
    t * ((2.0 - t) * a + t * b) / (a + b)
}

/// Maps u ∈ [0, 1)² to a point of [0, 1)² distributed with the bilinear density of the corner
/// weights `w = [w₀₀, w₁₀, w₀₁, w₁₁]` (density [`bilinear_pdf`]).
///
/// # Panics
/// In debug builds, if a weight is negative or not finite, or all are 0.
#[must_use]
#[inline]
pub fn square_to_bilinear(u: Vec2, w: [f32; 4]) -> Vec2 {
    debug_assert!(w.iter().all(|x| x.is_finite() && *x >= 0.0) && w.iter().sum::<f32>() > 0.0);
    let y = sample_linear(u.y, w[0] + w[1], w[2] + w[3]);
    let x = sample_linear(
        u.x,
        (1.0 - y) * w[0] + y * w[2],
        (1.0 - y) * w[1] + y * w[3],
    );
    Vec2::new(x, y)
}

/// The density of [`square_to_bilinear`] at `p` ∈ [0, 1]²:
/// 4 ((1 − x)(1 − y) w₀₀ + x(1 − y) w₁₀ + (1 − x) y w₀₁ + x y w₁₁) / Σw; 0 outside the square.
#[must_use]
#[inline]
pub fn bilinear_pdf(p: Vec2, w: [f32; 4]) -> f32 {
    if !(0.0..=1.0).contains(&p.x) || !(0.0..=1.0).contains(&p.y) {
        return 0.0;
    }
    let sum = w[0] + w[1] + w[2] + w[3];
    let (x, y) = (p.x, p.y);
    4.0 * ((1.0 - x) * (1.0 - y) * w[0]
        + x * (1.0 - y) * w[1]
        + (1.0 - x) * y * w[2]
        + x * y * w[3])
        / sum
}

/// The inverse of [`square_to_bilinear`]: the u that maps to `p`.
#[must_use]
#[inline]
pub fn bilinear_inverse(p: Vec2, w: [f32; 4]) -> Vec2 {
    let (x, y) = (p.x, p.y);
    Vec2::new(
        invert_linear(x, (1.0 - y) * w[0] + y * w[2], (1.0 - y) * w[1] + y * w[3]),
        invert_linear(y, w[0] + w[1], w[2] + w[3]),
    )
}
