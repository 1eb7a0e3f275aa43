//! Uniform sampling of a triangle, as barycentric coordinates.
//!
//! Heitz's low-distortion map folds the square onto the triangle without square roots:
//! if u₀ < u₁ then b₀ = u₀/2, b₁ = u₁ − b₀, otherwise b₁ = u₁/2, b₀ = u₀ − b₁; and
//! b₂ = 1 − b₀ − b₁. It is piecewise linear with constant Jacobian, so the point
//! b₀v₀ + b₁v₁ + b₂v₂ is uniform over the triangle:
//!
//! p(x) = 1/A (area measure), A the triangle's area.
//!
//! Source: E. Heitz, "A Low-Distortion Map Between Triangle and Square", Unity Technologies
//! technical report (2019); pbrt-v4 `SampleUniformTriangle`.

use glam::{Vec2, Vec3};

/// Maps u ∈ [0, 1)² to barycentric coordinates (b₀, b₁, b₂), bᵢ ≥ 0, Σbᵢ = 1, uniform over
/// the triangle (density [`triangle_pdf`] in area once mapped to a triangle).
#[must_use]
#[inline]
pub fn square_to_triangle(u: Vec2) -> Vec3 {
    let (b0, b1) = if u.x < u.y {
        let b0 = 0.5 * u.x;
        (b0, u.y - b0)
    } else {
        let b1 = 0.5 * u.y;
        (u.x - b1, b1)
    };
    Vec3::new(b0, b1, (1.0 - b0 - b1).max(0.0))
}

/// The area density of a uniform point on a triangle of area `area`: p(x) = 1/A.
#[must_use]
#[inline]
pub fn triangle_pdf(area: f32) -> f32 {
    1.0 / area
}
