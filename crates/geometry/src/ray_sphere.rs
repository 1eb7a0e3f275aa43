//! Ray–sphere intersection in a numerically stable form.
//!
//! The hits solve `a t² + 2 b t + c = 0` with `f = o − center`, `a = d·d`, `b = f·d`,
//! `c = f·f − r²`. The textbook discriminant `b² − a c` cancels catastrophically when the ray
//! starts far away (`b² ≈ a c ≈ |f|⁴`) or grazes the sphere. Following Haines, Günther and
//! Akenine-Möller, "Precision Improvements for Ray/Sphere Intersection" (Ray Tracing Gems,
//! ch. 7, 2019) it is computed from the perpendicular `l = f − (b / a) d` from the centre to
//! the ray's line:
//!
//! ```text
//! b² − a c = a (r² − |l|²)
//! q = −(b + sign(b) √(a (r² − |l|²))),   t₀ = c / q,   t₁ = q / a
//! ```
//!
//! so that the two roots come from sums of like-signed terms (no cancellation in `q`).

use glam::Vec3;

use crate::{Hit, Ray, Sphere};

impl Sphere {
    /// The nearest hit of `ray` with the sphere in `(t_min, t_max)`: the entry point, or the
    /// exit point from inside. The sphere is two-sided.
    ///
    /// # Complexity
    /// O(1); one square root, and `atan2` and `acos` for the uv of a hit.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let t = self.intersect_t(ray)?;
        let n = (ray.at(t) - self.center) / self.radius;
        Some(Hit {
            t,
            primitive: 0,
            uv: Self::uv(n),
        })
    }

    /// The `t` of [`Sphere::intersect`] without the surface parameters (whose `atan2` and
    /// `acos` cost several times the test itself): for traversal, where most hits are
    /// superseded by closer ones.
    #[inline]
    #[must_use]
    pub fn intersect_t(&self, ray: &Ray) -> Option<f32> {
        let (t0, t1) = self.intersect_roots(ray)?;
        if ray.contains(t0) {
            Some(t0)
        } else if ray.contains(t1) {
            Some(t1)
        } else {
            None
        }
    }

    /// Both roots `t₀ ≤ t₁` of the ray's line with the sphere, whatever the ray's interval, or
    /// `None` if the line misses.
    #[inline]
    #[must_use]
    pub fn intersect_roots(&self, ray: &Ray) -> Option<(f32, f32)> {
        let d = ray.direction;
        let f = ray.origin - self.center;
        let a = d.length_squared();
        let b = f.dot(d);
        let c = f.length_squared() - self.radius * self.radius;
        let l: Vec3 = f - (b / a) * d;
        let disc = self.radius * self.radius - l.length_squared();
        if disc.is_nan() || disc < 0.0 {
            return None;
        }
        let q = -(b + b.signum() * (a * disc).sqrt());
        if q == 0.0 {
            // The ray starts at the centre's tangent point with b = 0 and a zero discriminant.
            return Some((0.0, 0.0));
        }
        let (t0, t1) = (c / q, q / a);
        Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
    }
}
