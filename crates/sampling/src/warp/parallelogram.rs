//! Uniform sampling of a parallelogram (a quad light, a pixel footprint).
//!
//! x = o + u₀e₀ + u₁e₁ is an affine map with constant area Jacobian ‖e₀ × e₁‖, so
//!
//! p(x) = 1/‖e₀ × e₁‖ (area measure).
//!
//! Source: P. Shirley, C. Wang and K. Zimmerman, "Monte Carlo Techniques for Direct Lighting
//! Calculations", ACM TOG 15(1), 1996.

use glam::{Vec2, Vec3};

/// Maps u ∈ [0, 1)² to origin + u₀·edge0 + u₁·edge1, uniform in area over the parallelogram
/// (density [`parallelogram_pdf`]).
#[must_use]
#[inline]
pub fn square_to_parallelogram(u: Vec2, origin: Vec3, edge0: Vec3, edge1: Vec3) -> Vec3 {
    origin + u.x * edge0 + u.y * edge1
}

/// The area density of [`square_to_parallelogram`]: p(x) = 1/‖e₀ × e₁‖ (infinite for
/// parallel edges).
#[must_use]
#[inline]
pub fn parallelogram_pdf(edge0: Vec3, edge1: Vec3) -> f32 {
    1.0 / edge0.cross(edge1).length()
}
