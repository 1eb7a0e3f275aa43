//! Spheres.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use crate::Aabb;

/// A sphere of `radius` around `center`.
///
/// ```
/// use strahl_geometry::{Ray, Sphere};
/// use glam::Vec3;
///
/// let s = Sphere::new(Vec3::ZERO, 2.0);
/// let hit = s.intersect(&Ray::new(Vec3::new(0.0, 0.0, -10.0), Vec3::Z)).unwrap();
/// assert_eq!(hit.t, 8.0);
/// assert_eq!(s.normal(Vec3::new(0.0, 0.0, -2.0)), -Vec3::Z);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// The centre.
    pub center: Vec3,
    /// The radius, positive.
    pub radius: f32,
}

impl Sphere {
    /// The sphere of `radius` around `center`.
    #[inline]
    #[must_use]
    pub const fn new(center: Vec3, radius: f32) -> Self {
        Self { center, radius }
    }

    /// The surface area `4π r²`.
    #[inline]
    #[must_use]
    pub fn area(&self) -> f32 {
        4.0 * PI * self.radius * self.radius
    }

    /// Whether the radius is not positive and finite or the centre not finite.
    #[must_use]
    pub fn is_degenerate(&self) -> bool {
        !(self.center.is_finite() && self.radius.is_finite() && self.radius > 0.0)
    }

    /// The bounding box `center ± radius`.
    #[inline]
    #[must_use]
    pub fn aabb(&self) -> Aabb {
        Aabb::new(self.center - self.radius, self.center + self.radius)
    }

    /// The outward unit normal at a point `p` on (or near) the sphere.
    #[inline]
    #[must_use]
    pub fn normal(&self, p: Vec3) -> Vec3 {
        (p - self.center).normalize_or(Vec3::Z)
    }

    /// `p` moved radially onto the sphere: `center + r · normalize(p − center)`. Removes most
    /// of the error of a hit point computed as `o + t d` far from the ray's origin (pbrt-v4
    /// §6.8.5 re-projects the same way).
    #[inline]
    #[must_use]
    pub fn project(&self, p: Vec3) -> Vec3 {
        self.center + self.radius * self.normal(p)
    }

    /// The surface parameters `(φ / 2π, θ / π)` of the point in direction `n` from the centre:
    /// φ ∈ [0, 2π) the longitude around +z from +x, θ ∈ [0, π] the colatitude from +z.
    #[inline]
    #[must_use]
    pub fn uv(n: Vec3) -> Vec2 {
        let phi = n.y.atan2(n.x);
        let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
        Vec2::new(phi / (2.0 * PI), n.z.clamp(-1.0, 1.0).acos() / PI)
    }
}
