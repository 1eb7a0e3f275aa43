//! Ray–parallelogram intersection.
//!
//! Solves `o + t d = p + u e₀ + v e₁` by Cramer's rule, in the arrangement of Möller and
//! Trumbore (1997) with the triangle's constraint `u + v ≤ 1` replaced by `u, v ∈ [0, 1]`:
//!
//! ```text
//! P = d × e₁,  det = e₀ · P,  s = o − p,  Q = s × e₀
//! u = (s · P) / det,  v = (d · Q) / det,  t = (e₁ · Q) / det
//! ```
//!
//! `s = o − p` is formed first, so the test keeps its accuracy for rays that start far from the
//! origin of the coordinates. Rays parallel to the plane (`det = 0`) miss.

use glam::Vec2;

use crate::{Hit, Quad, Ray};

impl Quad {
    /// The hit of `ray` with the parallelogram in `(t_min, t_max)`; two-sided.
    ///
    /// # Complexity
    /// O(1): two cross products and four dot products.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let p = ray.direction.cross(self.edge1);
        let det = self.edge0.dot(p);
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let inv_det = 1.0 / det;
        let s = ray.origin - self.origin;
        let u = s.dot(p) * inv_det;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(self.edge0);
        let v = ray.direction.dot(q) * inv_det;
        if !(0.0..=1.0).contains(&v) {
            return None;
        }
        let t = self.edge1.dot(q) * inv_det;
        ray.contains(t).then_some(Hit {
            t,
            primitive: 0,
            uv: Vec2::new(u, v),
        })
    }
}
