//! Parallelograms.

use glam::{Vec2, Vec3};

use crate::Aabb;

/// The parallelogram `{ origin + u · edge0 + v · edge1 : u, v ∈ [0, 1] }` (a rectangle when the
/// edges are orthogonal). Its geometric normal is `edge0 × edge1`.
///
/// ```
/// use strahl_geometry::{Quad, Ray};
/// use glam::{Vec2, Vec3};
///
/// let q = Quad::new(Vec3::ZERO, Vec3::X * 2.0, Vec3::Y);
/// assert_eq!(q.area(), 2.0);
/// let hit = q.intersect(&Ray::new(Vec3::new(1.0, 0.25, 3.0), -Vec3::Z)).unwrap();
/// assert_eq!((hit.t, hit.uv), (3.0, Vec2::new(0.5, 0.25)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quad {
    /// The corner at `u = v = 0`.
    pub origin: Vec3,
    /// The edge along `u`.
    pub edge0: Vec3,
    /// The edge along `v`.
    pub edge1: Vec3,
}

impl Quad {
    /// The parallelogram spanned by `edge0` and `edge1` from `origin`.
    #[inline]
    #[must_use]
    pub const fn new(origin: Vec3, edge0: Vec3, edge1: Vec3) -> Self {
        Self {
            origin,
            edge0,
            edge1,
        }
    }

    /// The unnormalised normal `edge0 × edge1`, of length the area.
    #[inline]
    #[must_use]
    pub fn cross(&self) -> Vec3 {
        self.edge0.cross(self.edge1)
    }

    /// The unit normal, or `None` for a degenerate parallelogram.
    #[inline]
    #[must_use]
    pub fn normal(&self) -> Option<Vec3> {
        self.cross().try_normalize()
    }

    /// The area `|edge0 × edge1|`.
    #[inline]
    #[must_use]
    pub fn area(&self) -> f32 {
        self.cross().length()
    }

    /// Whether the area is zero or a coordinate is not finite. A degenerate quad is never hit.
    #[must_use]
    pub fn is_degenerate(&self) -> bool {
        let c = self.cross();
        !(self.origin.is_finite() && c.is_finite()) || c == Vec3::ZERO
    }

    /// The point with parameters `uv`.
    #[inline]
    #[must_use]
    pub fn point(&self, uv: Vec2) -> Vec3 {
        self.origin + uv.x * self.edge0 + uv.y * self.edge1
    }

    /// The four corners, counter-clockwise around the normal.
    #[inline]
    #[must_use]
    pub fn corners(&self) -> [Vec3; 4] {
        let o = self.origin;
        [
            o,
            o + self.edge0,
            o + self.edge0 + self.edge1,
            o + self.edge1,
        ]
    }

    /// The bounding box of the four corners.
    #[inline]
    #[must_use]
    pub fn aabb(&self) -> Aabb {
        Aabb::from_points(self.corners())
    }
}
