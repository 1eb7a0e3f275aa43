//! Spawning secondary rays from surfaces without hitting the surface again.
//!
//! A computed hit point lies a little off the true surface, to either side; a secondary ray
//! started there may hit the very surface it leaves ("shadow acne"). The origin is therefore
//! pushed off the surface along the geometric normal, by the method of Wächter and Binder,
//! "A Fast and Robust Method for Avoiding Self-Intersection" (Ray Tracing Gems, ch. 6, 2019):
//!
//! - each coordinate `pᵢ` moves by `⌊256 · nᵢ⌋` units in the last place, as an integer offset of
//!   its bit pattern, so the offset scales with the point's magnitude like its rounding error;
//! - coordinates with `|pᵢ| < 1/32`, where ulps are tiny, move by the absolute `nᵢ / 65536`.
//!
//! This is sufficient when the hit point was reconstructed on the surface (barycentric
//! interpolation for triangles, re-projection for spheres: [`crate::Primitive::surface_point`]),
//! whose error is a few ulps of its coordinates. Every renderer in strahl spawns rays through
//! this module only, so the policy lives in one place.
//!
//! Limits (measured by this crate's `tests/spawn.rs`): two surfaces closer than about 2¹⁰ ulps
//! of their coordinates (≈ 8 units at 10⁵, ≈ 0.06 at 500), or than 2⁻¹⁴ near the origin, are
//! not told apart; shapes smaller than about 10⁻⁴ of their distance from the origin are not
//! resolved by f32 coordinates at all.

use glam::Vec3;

use crate::Ray;

const ORIGIN: f32 = 1.0 / 32.0;
const FLOAT_SCALE: f32 = 1.0 / 65536.0;
const INT_SCALE: f32 = 256.0;

/// The parameter at which a shadow ray toward a target stops: `t_max = 1 − SHADOW_EPSILON` for
/// a direction `target − origin`, so that the target's own surface is not counted as a blocker.
pub const SHADOW_EPSILON: f32 = 1e-4;

/// `p` moved off its surface to the side the unit (or near-unit) normal `n` points to.
///
/// ```
/// use strahl_geometry::offset_ray_origin;
/// use glam::Vec3;
///
/// let p = Vec3::new(1000.0, 0.0, 0.0);
/// let q = offset_ray_origin(p, Vec3::new(0.6, 0.8, 0.0));
/// assert_eq!(q.x.to_bits() - p.x.to_bits(), 153);  // ⌊256 · 0.6⌋ ulps of 1000
/// assert_eq!(q.y, 0.8 / 65536.0);                  // |y| < 1/32: absolute offset
/// assert_eq!(q.z, 0.0);
/// ```
#[inline]
#[must_use]
pub fn offset_ray_origin(p: Vec3, n: Vec3) -> Vec3 {
    let of = (INT_SCALE * n).as_ivec3();
    let shift = |p: f32, of: i32, n: f32| -> f32 {
        if p.abs() < ORIGIN {
            p + FLOAT_SCALE * n
        } else {
            let of = if p < 0.0 { -of } else { of };
            f32::from_bits((p.to_bits() as i32).wrapping_add(of) as u32)
        }
    };
    Vec3::new(
        shift(p.x, of.x, n.x),
        shift(p.y, of.y, n.y),
        shift(p.z, of.z, n.z),
    )
}

impl Ray {
    /// A ray leaving the surface point `p` (geometric normal `n`) in `direction`: the origin is
    /// offset to the side of the surface that `direction` goes to, so reflected rays go out on
    /// the normal's side and refracted ones on the other.
    #[inline]
    #[must_use]
    pub fn spawn(p: Vec3, n: Vec3, direction: Vec3) -> Self {
        let n = if n.dot(direction) < 0.0 { -n } else { n };
        Self::new(offset_ray_origin(p, n), direction)
    }

    /// A shadow ray from the surface point `p` (normal `n`) to a point `target` that is not on a
    /// surface (a point light): direction `target − origin`, `t ∈ (0, 1 − SHADOW_EPSILON)`.
    #[inline]
    #[must_use]
    pub fn spawn_to(p: Vec3, n: Vec3, target: Vec3) -> Self {
        let n = if n.dot(target - p) < 0.0 { -n } else { n };
        let origin = offset_ray_origin(p, n);
        Self::new(origin, target - origin).with_range(0.0, 1.0 - SHADOW_EPSILON)
    }

    /// A shadow ray between two surface points, `p0` (normal `n0`) and `p1` (normal `n1`, e.g. a
    /// point on an area light): both ends are offset off their surfaces toward each other.
    #[inline]
    #[must_use]
    pub fn spawn_between(p0: Vec3, n0: Vec3, p1: Vec3, n1: Vec3) -> Self {
        let d = p1 - p0;
        let n0 = if n0.dot(d) < 0.0 { -n0 } else { n0 };
        let n1 = if n1.dot(d) > 0.0 { -n1 } else { n1 };
        let origin = offset_ray_origin(p0, n0);
        let target = offset_ray_origin(p1, n1);
        Self::new(origin, target - origin).with_range(0.0, 1.0 - SHADOW_EPSILON)
    }
}
