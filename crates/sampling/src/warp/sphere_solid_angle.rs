//! Sampling the solid angle that a sphere subtends from an outside point.
//!
//! Seen from p, a sphere of centre c and radius r < d = ‖c − p‖ fills the cone of directions
//! around w = (c − p)/d of half-angle θmax with
//!
//! sin θmax = r/d, cos θmax = √(1 − r²/d²),
//!
//! and every direction of that cone hits the sphere. Sampling the cone uniformly therefore
//! samples directions towards the sphere with the solid-angle density
//!
//! p(ω) = 1/(2π(1 − cos θmax)),
//!
//! usually far less variance than sampling its area for a distant sphere. For small r/d the
//! subtraction 1 − cos θmax cancels, so it is computed as sin²θmax/(1 + cos θmax).
//!
//! From a point inside or on the sphere every direction hits it; there is no cone, these
//! functions return `None` / 0, and callers sample the sphere by area instead.
//!
//! Sources: P. Shirley, C. Wang and K. Zimmerman, "Monte Carlo Techniques for Direct Lighting
//! Calculations", ACM TOG 15(1), 1996; pbrt-v4 `Sphere::Sample(const ShapeSampleContext&,
//! Point2f)` (§6.2.4).

use std::f32::consts::TAU;

use glam::{Vec2, Vec3};

use super::{cone_direction, orthonormal_basis};

/// The axis w and 1 − cos θmax of the cone, or `None` if `p` is not outside the sphere.
#[inline]
fn cone(p: Vec3, center: Vec3, radius: f32) -> Option<(Vec3, f32)> {
    let to_center = center - p;
    let d2 = to_center.length_squared();
    let r2 = radius * radius;
    // Outside iff r² < d²; the comparison also rejects NaN input.
    if r2.partial_cmp(&d2) != Some(std::cmp::Ordering::Less) {
        return None;
    }
    let sin2 = r2 / d2;
    let cos = (1.0 - sin2).max(0.0).sqrt();
    Some((to_center / d2.sqrt(), sin2 / (1.0 + cos)))
}

/// A unit world-space direction from `p` uniform in the cone of directions that hit the
/// sphere (`center`, `radius`), density [`sphere_solid_angle_pdf`]; `None` if `p` is inside or
/// on the sphere (then sample by area).
#[must_use]
#[inline]
pub fn sample_sphere_solid_angle(u: Vec2, p: Vec3, center: Vec3, radius: f32) -> Option<Vec3> {
    let (w, one_minus_cos_max) = cone(p, center, radius)?;
    let local = cone_direction(u, one_minus_cos_max);
    let (t, b) = orthonormal_basis(w);
    Some(local.x * t + local.y * b + local.z * w)
}

/// The solid-angle density of [`sample_sphere_solid_angle`]: p(ω) = 1/(2π(1 − cos θmax)) with
/// sin θmax = r/‖c − p‖, for any direction ω that hits the sphere; 0 if `p` is inside or on
/// the sphere.
#[must_use]
#[inline]
pub fn sphere_solid_angle_pdf(p: Vec3, center: Vec3, radius: f32) -> f32 {
    match cone(p, center, radius) {
        Some((_, one_minus_cos_max)) => 1.0 / (TAU * one_minus_cos_max),
        None => 0.0,
    }
}
