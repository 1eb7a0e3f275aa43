//! Ray–box intersection by the slab method, made conservative.
//!
//! Kay and Kajiya (1986): the ray meets the slab `min.x ≤ x ≤ max.x` over
//! `t ∈ [(min.x − o.x)/d.x, (max.x − o.x)/d.x]` (ordered), and the box where all three slabs'
//! intervals overlap. Rounding may make the computed interval miss a box that the ray grazes;
//! as in pbrt-v4 (§6.8.2) the far end of each slab is scaled by `1 + 2γ₃` (γₙ = nε/(1 − nε),
//! ε = 2⁻²⁴), so that no box that the exact ray meets is rejected. Division by a zero
//! direction component gives ±∞, which the comparisons handle; a ray parallel to a slab and
//! lying in its boundary plane gives `0 · ∞ = NaN` there, and that slab is then treated as
//! containing the whole ray, so the test stays conservative.

use glam::Vec3;

use crate::{Aabb, Ray};

/// `γₙ = nε / (1 − nε)` for f32 with ε = 2⁻²⁴ (half an ulp of 1): the relative bound on the
/// rounding error of `n` chained floating-point operations (Higham; pbrt-v4 §6.8.1).
#[inline]
#[must_use]
pub const fn gamma(n: u32) -> f32 {
    let ne = n as f32 * (f32::EPSILON * 0.5);
    ne / (1.0 - ne)
}

impl Aabb {
    /// The parameter interval `(t_near, t_far)` over which `ray` is inside the box, clipped to
    /// the ray's own interval, or `None` if they do not overlap.
    ///
    /// # Complexity
    /// Six multiply-adds and a few comparisons; `1 / direction` is computed here. In a loop over
    /// many boxes, compute it once and call [`Aabb::intersect_inv`].
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<(f32, f32)> {
        self.intersect_inv(ray.origin, ray.direction.recip(), ray.t_min, ray.t_max)
    }

    /// [`Aabb::intersect`] with a precomputed `inv_direction = 1 / direction`.
    #[inline]
    #[must_use]
    pub fn intersect_inv(
        &self,
        origin: Vec3,
        inv_direction: Vec3,
        t_min: f32,
        t_max: f32,
    ) -> Option<(f32, f32)> {
        let t0 = (self.min - origin) * inv_direction;
        let t1 = (self.max - origin) * inv_direction;
        // A ray lying in a slab's boundary plane gives 0 · ∞ = NaN there: it is inside that
        // slab for every t, so the slab does not constrain it.
        let in_plane = t0.is_nan_mask() | t1.is_nan_mask();
        let near = Vec3::select(in_plane, Vec3::NEG_INFINITY, t0.min(t1));
        let far = Vec3::select(
            in_plane,
            Vec3::INFINITY,
            t0.max(t1) * (1.0 + 2.0 * gamma(3)),
        );
        let t_near = near.max_element().max(t_min);
        let t_far = far.min_element().min(t_max);
        (t_near <= t_far).then_some((t_near, t_far))
    }
}
