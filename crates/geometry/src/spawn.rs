//! Spawning secondary rays from surfaces without hitting the surface again.
//!
//! A computed hit point lies a little off the true surface, to either side, and the next ray's
//! own test rounds too; a secondary ray started at the point may hit the very surface it leaves
//! ("shadow acne"). The origin is therefore pushed off the surface along the geometric normal
//! by a distance proportional to the size of the coordinates involved:
//!
//! ```text
//! o = p + n · m · 2⁻¹⁵,   m = max(|pₓ|, |p_y|, |p_z|, magnitude of the primitive)
//! ```
//!
//! 2⁻¹⁵ m is 256 ulps of m. Both the reconstruction error of `p` (barycentric interpolation of
//! vertices of size ≤ m, pbrt-v4 §6.8) and the rounding of the next intersection test (which
//! subtracts the origin from vertices of size ≤ m) are a few ulps of m, so the offset clears
//! them with a wide margin, whatever the scale or the distance from the origin of coordinates.
//! It follows the integer-ulp offset of Wächter and Binder, "A Fast and Robust Method for
//! Avoiding Self-Intersection" (Ray Tracing Gems, ch. 6, 2019), with one difference: their
//! offset is per coordinate (and absolute below 1/32), which fails for a point near a
//! coordinate plane whose other coordinates are large (a Cornell box wall at x = 0, where the
//! x offset of 2⁻¹⁶ is below the rounding error of y and z of 500); here all three coordinates
//! use the largest magnitude.
//!
//! [`SurfacePoint`] (from [`crate::Primitive::surface`]) carries the point, normal and magnitude;
//! every renderer in strahl spawns rays through it, so the policy lives in one place.
//!
//! Limits (measured by this crate's `tests/spawn.rs`): two surfaces closer than about 2⁻¹⁴ m
//! (≈ 0.03 at m = 500) are not told apart, and shapes smaller than about 10⁻⁴ of their distance
//! from the origin are not resolved by f32 coordinates at all.

use glam::Vec3;

use crate::Ray;

/// The offset per unit magnitude, 2⁻¹⁵: 256 ulps.
const OFFSET_SCALE: f32 = 1.0 / 32768.0;

/// The parameter at which a shadow ray toward a target stops: `t_max = 1 − SHADOW_EPSILON` for
/// a direction `target − origin`, so that the target's own surface is not counted as a blocker.
pub const SHADOW_EPSILON: f32 = 1e-4;

/// `p` moved off its surface to the side the unit normal `n` points to, by 2⁻¹⁵ times the
/// larger of `p`'s largest coordinate and `magnitude` (the largest coordinate of the primitive,
/// [`crate::Primitive::magnitude`]).
///
/// ```
/// use strahl_geometry::offset_ray_origin;
/// use glam::Vec3;
///
/// // On a wall at x = 0 of a box 500 units large: moved by 500 · 2⁻¹⁵ along x.
/// let p = Vec3::new(0.0, 250.0, 500.0);
/// let q = offset_ray_origin(p, Vec3::X, 556.0);
/// assert_eq!(q, Vec3::new(556.0 / 32768.0, 250.0, 500.0));
/// ```
#[inline]
#[must_use]
pub fn offset_ray_origin(p: Vec3, n: Vec3, magnitude: f32) -> Vec3 {
    let m = p.abs().max_element().max(magnitude);
    p + n * (m * OFFSET_SCALE)
}

/// A point on a surface, its unit geometric normal, and the magnitude of the coordinates of the
/// primitive it lies on: where secondary rays start.
///
/// ```
/// use strahl_geometry::{Intersect, Primitive, PrimitiveList, Quad, Ray};
/// use glam::Vec3;
///
/// let floor: Primitive = Quad::new(Vec3::new(-5.0, 0.0, 5.0), 10.0 * Vec3::X, -10.0 * Vec3::Z).into();
/// let eye = Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.3, -1.0, 0.2));
/// let hit = floor.intersect(&eye).unwrap();
/// let at = floor.surface(&eye, &hit);
/// let scene = PrimitiveList::new(vec![floor]);
/// // Reflected up, or refracted down: the origin is on that side, and the floor is not hit.
/// let up = at.spawn(Vec3::new(0.3, 1.0, 0.2));
/// let down = at.spawn(Vec3::new(0.3, -1.0, 0.2));
/// assert!(up.origin.y > 0.0 && down.origin.y < 0.0);
/// assert!(!scene.occluded(&up) && !scene.occluded(&down));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The point, reconstructed on the surface.
    pub point: Vec3,
    /// The unit geometric normal.
    pub normal: Vec3,
    /// The largest absolute coordinate of the primitive (see [`offset_ray_origin`]).
    pub magnitude: f32,
}

impl SurfacePoint {
    /// The origin offset toward the side of the surface that `toward` points to.
    #[inline]
    #[must_use]
    pub fn offset(&self, toward: Vec3) -> Vec3 {
        let n = if self.normal.dot(toward) < 0.0 {
            -self.normal
        } else {
            self.normal
        };
        offset_ray_origin(self.point, n, self.magnitude)
    }

    /// A ray leaving the surface in `direction`: offset to the side that `direction` goes to,
    /// so reflected rays leave on the normal's side and refracted ones on the other.
    #[inline]
    #[must_use]
    pub fn spawn(&self, direction: Vec3) -> Ray {
        Ray::new(self.offset(direction), direction)
    }

    /// A shadow ray toward a point that is not on a surface (a point light): direction
    /// `target − origin`, `t ∈ (0, 1 − SHADOW_EPSILON)`.
    #[inline]
    #[must_use]
    pub fn spawn_to(&self, target: Vec3) -> Ray {
        let origin = self.offset(target - self.point);
        Ray::new(origin, target - origin).with_range(0.0, 1.0 - SHADOW_EPSILON)
    }

    /// A shadow ray to another surface point (e.g. on an area light), both ends offset off
    /// their surfaces toward each other.
    #[inline]
    #[must_use]
    pub fn spawn_between(&self, other: &Self) -> Ray {
        let origin = self.offset(other.point - self.point);
        let target = other.offset(self.point - other.point);
        Ray::new(origin, target - origin).with_range(0.0, 1.0 - SHADOW_EPSILON)
    }
}

impl Ray {
    /// [`SurfacePoint::spawn`] for a point `p` with normal `n`, the magnitude taken from `p`
    /// alone. Prefer [`crate::Primitive::surface`], which knows the primitive's magnitude (a
    /// point near the origin on a large triangle needs it).
    #[inline]
    #[must_use]
    pub fn spawn(p: Vec3, n: Vec3, direction: Vec3) -> Self {
        SurfacePoint {
            point: p,
            normal: n,
            magnitude: 0.0,
        }
        .spawn(direction)
    }

    /// [`SurfacePoint::spawn_to`] for a point `p` with normal `n`; see [`Ray::spawn`].
    #[inline]
    #[must_use]
    pub fn spawn_to(p: Vec3, n: Vec3, target: Vec3) -> Self {
        SurfacePoint {
            point: p,
            normal: n,
            magnitude: 0.0,
        }
        .spawn_to(target)
    }

    /// [`SurfacePoint::spawn_between`] for two points and normals; see [`Ray::spawn`].
    #[inline]
    #[must_use]
    pub fn spawn_between(p0: Vec3, n0: Vec3, p1: Vec3, n1: Vec3) -> Self {
        let a = SurfacePoint {
            point: p0,
            normal: n0,
            magnitude: 0.0,
        };
        a.spawn_between(&SurfacePoint {
            point: p1,
            normal: n1,
            magnitude: 0.0,
        })
    }
}
