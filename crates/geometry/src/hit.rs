//! The record of a ray–primitive intersection.

use glam::{Vec2, Vec3};

/// Where a ray hit a primitive: the ray parameter, the primitive and the surface parameters.
///
/// Kept small (16 bytes) so that traversal can carry it in registers. Normals, points and
/// materials are looked up from the primitive afterwards.
///
/// `uv` depends on the shape:
///
/// | shape | `uv` |
/// | --- | --- |
/// | [`crate::Triangle`] | barycentrics `(b₁, b₂)` of `v1` and `v2`; `b₀ = 1 − b₁ − b₂` |
/// | [`crate::Quad`] | `(u, v)` with `p = origin + u · edge0 + v · edge1` |
/// | [`crate::Sphere`] | `(φ / 2π, θ / π)`: longitude around +z, colatitude from +z |
/// | [`crate::Disk`] | `(ρ / radius, φ / 2π)` in the disk's [`crate::Frame`] |
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// The ray parameter of the hit.
    pub t: f32,
    /// The index of the primitive that was hit, in the caller's numbering. A single shape's own
    /// `intersect` reports 0; collections report their index.
    pub primitive: u32,
    /// Surface parameters, see the table above.
    pub uv: Vec2,
}

impl Hit {
    /// The same hit attributed to another primitive index.
    #[inline]
    #[must_use]
    pub const fn with_primitive(self, primitive: u32) -> Self {
        Self { primitive, ..self }
    }

    /// The triangle barycentrics `(b₀, b₁, b₂)` of a triangle hit.
    #[inline]
    #[must_use]
    pub fn barycentrics(&self) -> Vec3 {
        Vec3::new(1.0 - self.uv.x - self.uv.y, self.uv.x, self.uv.y)
    }
}
