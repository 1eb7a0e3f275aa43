//! Triangles.

use glam::Vec3;

use crate::{Aabb, Hit, Ray, WatertightRay};

/// A triangle with vertices `v0, v1, v2`. Its geometric normal `(v1 − v0) × (v2 − v0)` follows
/// the counter-clockwise winding; the intersection test itself is two-sided.
///
/// ```
/// use strahl_geometry::{Ray, Triangle};
/// use glam::Vec3;
///
/// let tri = Triangle::new(Vec3::ZERO, Vec3::X, Vec3::Y);
/// assert_eq!(tri.area(), 0.5);
/// let hit = tri.intersect(&Ray::new(Vec3::new(0.25, 0.25, 1.0), -Vec3::Z)).unwrap();
/// assert_eq!(hit.t, 1.0);
/// assert_eq!(tri.point(hit.barycentrics()), Vec3::new(0.25, 0.25, 0.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    /// First vertex.
    pub v0: Vec3,
    /// Second vertex.
    pub v1: Vec3,
    /// Third vertex.
    pub v2: Vec3,
}

impl Triangle {
    /// The triangle `(v0, v1, v2)`.
    #[inline]
    #[must_use]
    pub const fn new(v0: Vec3, v1: Vec3, v2: Vec3) -> Self {
        Self { v0, v1, v2 }
    }

    /// The unnormalised geometric normal `(v1 − v0) × (v2 − v0)`, of length twice the area.
    #[inline]
    #[must_use]
    pub fn cross(&self) -> Vec3 {
        (self.v1 - self.v0).cross(self.v2 - self.v0)
    }

    /// The unit geometric normal, or `None` for a degenerate triangle.
    #[inline]
    #[must_use]
    pub fn normal(&self) -> Option<Vec3> {
        self.cross().try_normalize()
    }

    /// The area `|(v1 − v0) × (v2 − v0)| / 2`.
    #[inline]
    #[must_use]
    pub fn area(&self) -> f32 {
        0.5 * self.cross().length()
    }

    /// Whether the triangle has zero area (collinear or coincident vertices) or a non-finite
    /// vertex. A degenerate triangle is never hit.
    #[must_use]
    pub fn is_degenerate(&self) -> bool {
        let c = self.cross();
        !(self.v0.is_finite() && self.v1.is_finite() && self.v2.is_finite() && c.is_finite())
            || c == Vec3::ZERO
    }

    /// The point with barycentrics `b = (b₀, b₁, b₂)`: `b₀ v0 + b₁ v1 + b₂ v2`.
    ///
    /// This is the accurate way to place a hit point (error a few ulps of the vertices), which
    /// secondary rays rely on ([`crate::SurfacePoint`]); `ray.at(t)` carries the error of `t · |d|`.
    #[inline]
    #[must_use]
    pub fn point(&self, b: Vec3) -> Vec3 {
        b.x * self.v0 + b.y * self.v1 + b.z * self.v2
    }

    /// The centroid `(v0 + v1 + v2) / 3`.
    #[inline]
    #[must_use]
    pub fn centroid(&self) -> Vec3 {
        (self.v0 + self.v1 + self.v2) / 3.0
    }

    /// The bounding box of the three vertices.
    #[inline]
    #[must_use]
    pub fn aabb(&self) -> Aabb {
        Aabb::from_points([self.v0, self.v1, self.v2])
    }

    /// The watertight intersection of `ray` with the triangle; see [`WatertightRay`].
    ///
    /// # Complexity
    /// O(1): the ray's shear is set up here. To test many triangles against one ray, build the
    /// [`WatertightRay`] once and call [`WatertightRay::intersect`].
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        WatertightRay::new(ray).intersect(self)
    }
}
