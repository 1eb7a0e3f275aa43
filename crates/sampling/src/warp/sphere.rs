//! Uniform sampling of the unit sphere.
//!
//! Archimedes' hat-box theorem: z = cos θ is uniform on [−1, 1] for a uniform point on the
//! sphere, because dω = dz dφ. Hence z = 1 − 2u₀, φ = 2πu₁ and
//!
//! p(ω) = 1/(4π).
//!
//! Source: pbrt-v4 `SampleUniformSphere` (§A.5.3).

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use super::spherical_direction;

/// Maps u ∈ [0, 1)² to a unit direction uniform on the sphere (density
/// [`uniform_sphere_pdf`]).
#[must_use]
#[inline]
pub fn square_to_uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    spherical_direction(r, z, u.y)
}

/// The solid-angle density of [`square_to_uniform_sphere`]: p(ω) = 1/(4π).
#[must_use]
#[inline]
pub fn uniform_sphere_pdf() -> f32 {
    1.0 / (4.0 * PI)
}
