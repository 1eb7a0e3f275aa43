//! Sampling the unit hemisphere around +z: cosine-weighted and uniform.
//!
//! Cosine-weighted (Malley's method): a point uniform on the unit disk (the concentric map)
//! is lifted to the hemisphere, z = √(1 − x² − y²). Projecting the hemisphere onto the disk
//! has Jacobian cos θ, so the result has the solid-angle density
//!
//! p(ω) = cos θ / π for cos θ ≥ 0, 0 otherwise,
//!
//! which cancels the cosine of Lambert's law in a diffuse estimator.
//!
//! Uniform: z = u₀, φ = 2πu₁; since dω = dz dφ, p(ω) = 1/(2π) on z ≥ 0.
//!
//! Sources: pbrt-v4 `SampleCosineHemisphere`, `SampleUniformHemisphere` (§A.5.3); T. Malley,
//! "A Shading Method for Computer Generated Images", M.Sc. thesis, University of Utah (1988).

use std::f32::consts::{FRAC_1_PI, TAU};

use glam::{Vec2, Vec3};

use super::disk::square_to_disk_concentric;
use super::spherical_direction;

/// Maps u ∈ [0, 1)² to a unit direction with z ≥ 0, cosine-distributed around +z (density
/// [`cosine_hemisphere_pdf`]).
#[must_use]
#[inline]
pub fn square_to_cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = square_to_disk_concentric(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

/// The solid-angle density of [`square_to_cosine_hemisphere`]: p(ω) = max(cos θ, 0)/π with
/// cos θ = ω.z (ω a unit vector).
#[must_use]
#[inline]
pub fn cosine_hemisphere_pdf(w: Vec3) -> f32 {
    w.z.max(0.0) * FRAC_1_PI
}

/// Maps u ∈ [0, 1)² to a unit direction with z ≥ 0, uniform in solid angle (density
/// [`uniform_hemisphere_pdf`]).
#[must_use]
#[inline]
pub fn square_to_uniform_hemisphere(u: Vec2) -> Vec3 {
    let z = u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    spherical_direction(r, z, u.y)
}

/// The solid-angle density of [`square_to_uniform_hemisphere`]: p(ω) = 1/(2π) for ω.z ≥ 0,
/// else 0.
#[must_use]
#[inline]
pub fn uniform_hemisphere_pdf(w: Vec3) -> f32 {
    if w.z >= 0.0 { 1.0 / TAU } else { 0.0 }
}
