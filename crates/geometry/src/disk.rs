//! Disks.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use crate::{Aabb, Frame};

/// The disk of `radius` around `center` in the plane through it perpendicular to the unit
/// `normal`.
///
/// ```
/// use strahl_geometry::{Disk, Ray};
/// use glam::Vec3;
///
/// let disk = Disk::new(Vec3::ZERO, Vec3::Y, 1.0);
/// assert!(disk.intersect(&Ray::new(Vec3::new(0.5, 1.0, 0.5), -Vec3::Y)).is_some());
/// assert!(disk.intersect(&Ray::new(Vec3::new(0.8, 1.0, 0.8), -Vec3::Y)).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    /// The centre.
    pub center: Vec3,
    /// The unit normal.
    pub normal: Vec3,
    /// The radius, positive.
    pub radius: f32,
}

impl Disk {
    /// The disk of `radius` around `center` facing `normal`, which is normalised here.
    ///
    /// # Panics
    /// In debug builds, if `normal` is zero or not finite.
    #[inline]
    #[must_use]
    pub fn new(center: Vec3, normal: Vec3, radius: f32) -> Self {
        debug_assert!(
            normal.try_normalize().is_some(),
            "Disk::new needs a non-zero normal"
        );
        Self {
            center,
            normal: normal.normalize_or(Vec3::Z),
            radius,
        }
    }

    /// The area `π r²`.
    #[inline]
    #[must_use]
    pub fn area(&self) -> f32 {
        PI * self.radius * self.radius
    }

    /// Whether the radius is not positive and finite, or the centre or normal not finite.
    #[must_use]
    pub fn is_degenerate(&self) -> bool {
        !(self.center.is_finite()
            && self.normal.is_finite()
            && self.radius.is_finite()
            && self.radius > 0.0)
    }

    /// The frame with `z` along the normal in which the uv angle is measured.
    #[inline]
    #[must_use]
    pub fn frame(&self) -> Frame {
        Frame::from_z(self.normal)
    }

    /// The point at polar parameters `uv = (ρ / radius, φ / 2π)`.
    #[inline]
    #[must_use]
    pub fn point(&self, uv: Vec2) -> Vec3 {
        let f = self.frame();
        let (s, c) = (2.0 * PI * uv.y).sin_cos();
        self.center + self.radius * uv.x * (c * f.x + s * f.y)
    }

    /// The tight bounding box: on each axis `center ± radius · √(1 − nᵢ²)`.
    #[inline]
    #[must_use]
    pub fn aabb(&self) -> Aabb {
        let e = self.radius
            * (Vec3::ONE - self.normal * self.normal)
                .max(Vec3::ZERO)
                .sqrt();
        Aabb::new(self.center - e, self.center + e)
    }
}
