//! Sampling a Phong lobe cosⁿθ around +z.
//!
//! The normalised lobe has the solid-angle density
//!
//! p(ω) = (n + 1)/(2π) · cosⁿθ for cos θ > 0, 0 otherwise,
//!
//! since ∫₀^{2π}∫₀^{π/2} cosⁿθ sin θ dθ dφ = 2π/(n + 1). Its marginal cumulative distribution in
//! cos θ is cosⁿ⁺¹θ, so inversion gives cos θ = u₀^{1/(n+1)}, and φ = 2πu₁.
//!
//! The lobe axis is +z; a caller sampling a Phong specular lobe rotates the result into a
//! frame around the ideal reflection direction (directions below the surface then have to be
//! rejected by the caller).
//!
//! Sources: E. P. Lafortune and Y. D. Willems, "Using the Modified Phong Reflectance Model for
//! Physically Based Rendering", KU Leuven CW 197 (1994); P. Shirley, "Monte Carlo Methods in
//! Rendering", SIGGRAPH course notes (1994).

use std::f32::consts::TAU;

use glam::{Vec2, Vec3};

use super::spherical_direction;

/// Maps u ∈ [0, 1)² to a unit direction distributed as cosⁿθ around +z, n = `exponent` ≥ 0
/// (density [`phong_lobe_pdf`]).
#[must_use]
#[inline]
pub fn square_to_phong_lobe(u: Vec2, exponent: f32) -> Vec3 {
    let cos_theta = u.x.powf(1.0 / (exponent + 1.0));
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    spherical_direction(sin_theta, cos_theta, u.y)
}

/// The solid-angle density of [`square_to_phong_lobe`]: p(ω) = (n + 1)/(2π)·cosⁿθ for
/// cos θ = ω.z > 0, else 0.
#[must_use]
#[inline]
pub fn phong_lobe_pdf(w: Vec3, exponent: f32) -> f32 {
    if w.z > 0.0 {
        (exponent + 1.0) / TAU * w.z.powf(exponent)
    } else {
        0.0
    }
}
