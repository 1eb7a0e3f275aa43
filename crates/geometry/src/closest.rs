//! The leaf loop shared by every traversal: the closest hit over candidate primitives.

use glam::Vec3;

use crate::{Hit, Primitive, Ray, WatertightRay};

/// Accumulates the closest hit of one ray over candidate primitives, shrinking the ray's
/// interval as closer hits are found. Brute force, BVH, octree and Light Buffer all test their
/// leaves through it, so they agree hit for hit.
///
/// Triangles and parallelograms keep their surface parameters as they are found; for spheres
/// and disks only `t` is computed per candidate and the parameters once, in
/// [`ClosestHit::finish`].
///
/// ```
/// use strahl_geometry::{ClosestHit, Primitive, Ray, Sphere, Triangle};
/// use glam::Vec3;
///
/// let prims: Vec<Primitive> = vec![
///     Sphere::new(Vec3::new(0.0, 0.0, 5.0), 1.0).into(),
///     Triangle::new(Vec3::new(-1.0, -1.0, 2.0), Vec3::new(1.0, -1.0, 2.0), Vec3::Y + 2.0 * Vec3::Z).into(),
/// ];
/// let ray = Ray::new(Vec3::ZERO, Vec3::Z);
/// let mut closest = ClosestHit::new(&ray);
/// for (i, p) in prims.iter().enumerate() {
///     closest.test(p, i as u32);
/// }
/// assert_eq!(closest.finish().map(|h| h.primitive), Some(1));
/// ```
#[derive(Clone, Debug)]
pub struct ClosestHit {
    ray: Ray,
    tri: WatertightRay,
    best: Option<Best>,
    tests: u64,
}

#[derive(Clone, Copy, Debug)]
struct Best {
    hit: Hit,
    /// The sphere or disk whose `uv` is still to be computed, if any.
    deferred: Option<Primitive>,
    /// The ray origin's shift that placed a moving primitive at the ray's time.
    shift: Vec3,
}

impl ClosestHit {
    /// Starts the search along `ray` within its interval.
    #[inline]
    #[must_use]
    pub fn new(ray: &Ray) -> Self {
        Self {
            ray: *ray,
            tri: WatertightRay::new(ray),
            best: None,
            tests: 0,
        }
    }

    /// The current end of the interval: the closest hit's `t`, or the ray's `t_max`.
    #[inline]
    #[must_use]
    pub fn t_max(&self) -> f32 {
        self.ray.t_max
    }

    /// The ray prepared for triangle tests, with the current interval.
    #[inline]
    #[must_use]
    pub fn prepared(&self) -> &WatertightRay {
        &self.tri
    }

    /// The number of primitive tests made so far.
    #[inline]
    #[must_use]
    pub fn tests(&self) -> u64 {
        self.tests
    }

    /// Tests `primitive` (numbered `index` in the caller's numbering); returns whether it is
    /// the closest hit so far.
    #[inline]
    pub fn test(&mut self, primitive: &Primitive, index: u32) -> bool {
        self.tests += 1;
        let found = match primitive {
            Primitive::Triangle(t) => self.tri.intersect(t),
            Primitive::Quad(q) => q.intersect(&self.ray),
            other => other.intersect_t(&self.ray).map(deferred),
        };
        self.record(found, primitive, index, Vec3::ZERO)
    }

    /// Tests `primitive` displaced by `offset` (a moving primitive placed at the ray's time):
    /// equivalently, the ray with its origin moved by `−offset`.
    #[inline]
    pub fn test_moved(&mut self, primitive: &Primitive, index: u32, offset: Vec3) -> bool {
        if offset == Vec3::ZERO {
            return self.test(primitive, index);
        }
        self.tests += 1;
        let moved = Ray {
            origin: self.ray.origin - offset,
            ..self.ray
        };
        let found = match primitive {
            Primitive::Triangle(t) => WatertightRay::new(&moved).intersect(t),
            Primitive::Quad(q) => q.intersect(&moved),
            other => other.intersect_t(&moved).map(deferred),
        };
        self.record(found, primitive, index, offset)
    }

    /// Counts `n` primitive tests made by the caller's own leaf test.
    #[inline]
    pub fn count_tests(&mut self, n: u64) {
        self.tests += n;
    }

    /// Records the hit of a triangle that the caller tested itself with the arithmetic of
    /// [`WatertightRay::intersect`] (a SIMD leaf test of several triangles at once, say), as
    /// [`ClosestHit::test`] would have. The hit's `t` must lie in the current interval
    /// `(t_min, t_max())`; `index` is the triangle's number in the caller's numbering.
    #[inline]
    pub fn record_triangle(&mut self, hit: Hit, index: u32) {
        debug_assert!(hit.t > self.ray.t_min && hit.t < self.ray.t_max);
        self.ray.t_max = hit.t;
        self.tri = self.tri.with_t_max(hit.t);
        self.best = Some(Best {
            hit: hit.with_primitive(index),
            deferred: None,
            shift: Vec3::ZERO,
        });
    }

    #[inline]
    fn record(
        &mut self,
        found: Option<Hit>,
        primitive: &Primitive,
        index: u32,
        shift: Vec3,
    ) -> bool {
        let Some(hit) = found else { return false };
        self.ray.t_max = hit.t;
        self.tri = self.tri.with_t_max(hit.t);
        let deferred =
            matches!(primitive, Primitive::Sphere(_) | Primitive::Disk(_)).then_some(*primitive);
        self.best = Some(Best {
            hit: hit.with_primitive(index),
            deferred,
            shift,
        });
        true
    }

    /// The closest hit, with its surface parameters.
    #[inline]
    #[must_use]
    pub fn finish(self) -> Option<Hit> {
        let best = self.best?;
        let Some(primitive) = best.deferred else {
            return Some(best.hit);
        };
        // The parameters of the winner only, from its hit point.
        let p = self.ray.origin - best.shift + best.hit.t * self.ray.direction;
        let uv = match primitive {
            Primitive::Sphere(s) => crate::Sphere::uv(s.normal(p)),
            Primitive::Disk(d) => d.uv_at(p),
            _ => best.hit.uv,
        };
        Some(Hit { uv, ..best.hit })
    }
}

/// A hit whose surface parameters are computed in [`ClosestHit::finish`].
#[inline]
fn deferred(t: f32) -> Hit {
    Hit {
        t,
        primitive: 0,
        uv: glam::Vec2::ZERO,
    }
}
