//! Uniform sampling of the directions within a cone of half-angle θmax around +z.
//!
//! The cone's solid angle is Ω = 2π(1 − cos θmax), so the uniform density is
//!
//! p(ω) = 1 / (2π(1 − cos θmax)) for cos θ ≥ cos θmax, 0 outside,
//!
//! and since dω = d(cos θ) dφ, inversion gives 1 − cos θ = u₀(1 − cos θmax), φ = 2πu₁. The
//! sample is computed from 1 − cos θ and sin θ = √((1 − cos θ)(1 + cos θ)), which stays
//! accurate for narrow cones.
//!
//! Source: pbrt-v4 `SampleUniformCone` (§A.5.4).

use std::f32::consts::TAU;

use glam::{Vec2, Vec3};

use super::cone_direction;

/// Maps u ∈ [0, 1)² to a unit direction uniform in the cone cos θ ≥ `cos_theta_max` around
/// +z (density [`uniform_cone_pdf`]).
#[must_use]
#[inline]
pub fn square_to_uniform_cone(u: Vec2, cos_theta_max: f32) -> Vec3 {
    let w = cone_direction(u, 1.0 - cos_theta_max);
    // When 1 − cos θmax rounds up, u₀ → 1 can put cos θ an ulp below cos θmax: clamp, so
    // that `uniform_cone_pdf_at` is positive at every sample.
    Vec3::new(w.x, w.y, w.z.max(cos_theta_max))
}

/// The solid-angle density inside the cone: p(ω) = 1/(2π(1 − cos θmax)).
///
/// Infinite for a degenerate cone (cos θmax = 1).
#[must_use]
#[inline]
pub fn uniform_cone_pdf(cos_theta_max: f32) -> f32 {
    1.0 / (TAU * (1.0 - cos_theta_max))
}

/// The density of [`square_to_uniform_cone`] at the unit direction `w`:
/// [`uniform_cone_pdf`] if w.z ≥ cos θmax, else 0.
#[must_use]
#[inline]
pub fn uniform_cone_pdf_at(w: Vec3, cos_theta_max: f32) -> f32 {
    if w.z >= cos_theta_max {
        uniform_cone_pdf(cos_theta_max)
    } else {
        0.0
    }
}
