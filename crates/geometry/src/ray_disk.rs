//! Ray–disk intersection.
//!
//! The ray meets the disk's plane at `t = ((c − o) · n) / (d · n)`; the hit counts when the
//! point lies within the radius, `|o + t d − c|² ≤ r²`, which is evaluated as
//! `|((o − c) + t d) / r|² ≤ 1` so that a far-away origin does not swamp the offset and tiny or
//! huge disks neither underflow nor overflow.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use crate::{Disk, Hit, Ray};

impl Disk {
    /// The hit of `ray` with the disk in `(t_min, t_max)`; two-sided.
    ///
    /// # Complexity
    /// O(1); `atan2` for the uv of a hit.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let t = self.intersect_t(ray)?;
        Some(Hit {
            t,
            primitive: 0,
            uv: self.uv_at(ray.at(t)),
        })
    }

    /// The polar parameters `(ρ / radius, φ / 2π)` of a point in the disk's plane.
    #[inline]
    #[must_use]
    pub fn uv_at(&self, p: Vec3) -> Vec2 {
        let local = p - self.center;
        let f = self.frame();
        let phi = local.dot(f.y).atan2(local.dot(f.x));
        let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
        Vec2::new(local.length() / self.radius, phi / (2.0 * PI))
    }

    /// The `t` of [`Disk::intersect`] without the surface parameters (no `atan2`).
    #[inline]
    #[must_use]
    pub fn intersect_t(&self, ray: &Ray) -> Option<f32> {
        let denom = ray.direction.dot(self.normal);
        if denom == 0.0 || !denom.is_finite() {
            return None;
        }
        let oc = ray.origin - self.center;
        let t = -oc.dot(self.normal) / denom;
        if !ray.contains(t) {
            return None;
        }
        // In units of the radius, so that tiny disks do not underflow to r² = 0 (at 10⁻³⁰ every
        // ray hit) and huge ones do not overflow.
        let r2 = ((oc + t * ray.direction) / self.radius).length_squared();
        // Written so that a NaN also misses.
        if r2.is_nan() || r2 > 1.0 {
            return None;
        }
        Some(t)
    }
}
