//! The closed set of shapes, and the brute-force list of them.

use glam::Vec3;

use crate::{
    Aabb, ClosestHit, Disk, Hit, Intersect, Quad, Ray, Sphere, SurfacePoint, TraversalStats,
    Triangle, WatertightRay,
};

/// One shape of the closed set strahl intersects. An enum, not a trait: the set is closed, and a
/// `match` in the inner loop is cheaper than a virtual call. Users plug in geometry of their own
/// through [`Intersect`] instead.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primitive {
    /// A triangle (watertight test).
    Triangle(Triangle),
    /// An analytic sphere.
    Sphere(Sphere),
    /// A parallelogram.
    Quad(Quad),
    /// A disk.
    Disk(Disk),
}

impl From<Triangle> for Primitive {
    fn from(t: Triangle) -> Self {
        Self::Triangle(t)
    }
}
impl From<Sphere> for Primitive {
    fn from(s: Sphere) -> Self {
        Self::Sphere(s)
    }
}
impl From<Quad> for Primitive {
    fn from(q: Quad) -> Self {
        Self::Quad(q)
    }
}
impl From<Disk> for Primitive {
    fn from(d: Disk) -> Self {
        Self::Disk(d)
    }
}

impl Primitive {
    /// The hit of `ray` with this shape in its interval; `primitive` of the hit is 0.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        match self {
            Self::Triangle(t) => t.intersect(ray),
            Self::Sphere(s) => s.intersect(ray),
            Self::Quad(q) => q.intersect(ray),
            Self::Disk(d) => d.intersect(ray),
        }
    }

    /// Only the `t` of [`Primitive::intersect`]: cheaper for spheres and disks, whose surface
    /// parameters cost more than the test. Traversals test candidates with this and call
    /// [`Primitive::intersect`] once on the closest (it returns the same `t`, deterministically).
    #[inline]
    #[must_use]
    pub fn intersect_t(&self, ray: &Ray) -> Option<f32> {
        match self {
            Self::Triangle(t) => t.intersect(ray).map(|h| h.t),
            Self::Sphere(s) => s.intersect_t(ray),
            Self::Quad(q) => q.intersect(ray).map(|h| h.t),
            Self::Disk(d) => d.intersect_t(ray),
        }
    }

    /// Whether the shape blocks `ray` (any hit in its interval): the occlusion test of every
    /// structure. `prepared` is `WatertightRay::new(ray)`, made once per ray.
    #[inline]
    #[must_use]
    pub fn occludes(&self, ray: &Ray, prepared: &WatertightRay) -> bool {
        match self {
            Self::Triangle(t) => prepared.intersect(t).is_some(),
            other => other.intersect_t(ray).is_some(),
        }
    }

    /// The same shape moved by `offset`.
    #[inline]
    #[must_use]
    pub fn translated(self, offset: Vec3) -> Self {
        match self {
            Self::Triangle(t) => Triangle::new(t.v0 + offset, t.v1 + offset, t.v2 + offset).into(),
            Self::Sphere(s) => Sphere::new(s.center + offset, s.radius).into(),
            Self::Quad(q) => Quad::new(q.origin + offset, q.edge0, q.edge1).into(),
            Self::Disk(d) => Disk {
                center: d.center + offset,
                ..d
            }
            .into(),
        }
    }

    /// The bounding box.
    #[inline]
    #[must_use]
    pub fn aabb(&self) -> Aabb {
        match self {
            Self::Triangle(t) => t.aabb(),
            Self::Sphere(s) => s.aabb(),
            Self::Quad(q) => q.aabb(),
            Self::Disk(d) => d.aabb(),
        }
    }

    /// The surface area.
    #[inline]
    #[must_use]
    pub fn area(&self) -> f32 {
        match self {
            Self::Triangle(t) => t.area(),
            Self::Sphere(s) => s.area(),
            Self::Quad(q) => q.area(),
            Self::Disk(d) => d.area(),
        }
    }

    /// Whether the shape has zero area or non-finite coordinates; such shapes are never hit.
    #[must_use]
    pub fn is_degenerate(&self) -> bool {
        match self {
            Self::Triangle(t) => t.is_degenerate(),
            Self::Sphere(s) => s.is_degenerate(),
            Self::Quad(q) => q.is_degenerate(),
            Self::Disk(d) => d.is_degenerate(),
        }
    }

    /// The hit point reconstructed on the surface from the hit's parameters (barycentric
    /// interpolation, or projection onto the sphere or the disk's plane) rather than as
    /// `ray.at(t)`: the accurate starting point for secondary rays ([`Primitive::surface`]).
    #[inline]
    #[must_use]
    pub fn surface_point(&self, ray: &Ray, hit: &Hit) -> Vec3 {
        match self {
            Self::Triangle(t) => t.point(hit.barycentrics()),
            Self::Sphere(s) => s.project(ray.at(hit.t)),
            Self::Quad(q) => q.point(hit.uv),
            Self::Disk(d) => {
                let p = ray.at(hit.t);
                p - d.normal * (p - d.center).dot(d.normal)
            }
        }
    }

    /// The largest absolute coordinate of the shape's bounding box: the scale of the rounding
    /// errors of points on it and of tests against it (see [`crate::offset_ray_origin`]).
    #[inline]
    #[must_use]
    pub fn magnitude(&self) -> f32 {
        let b = self.aabb();
        b.min.abs().max(b.max.abs()).max_element()
    }

    /// Where `ray` hit this shape: the point reconstructed on the surface, the geometric normal
    /// and the shape's magnitude, from which secondary rays are spawned.
    #[inline]
    #[must_use]
    pub fn surface(&self, ray: &Ray, hit: &Hit) -> SurfacePoint {
        let point = self.surface_point(ray, hit);
        SurfacePoint {
            point,
            normal: self.normal(point),
            magnitude: self.magnitude(),
        }
    }

    /// The unit geometric normal at the surface point `p` (outward for spheres; along the
    /// winding's normal for triangles and quads).
    #[inline]
    #[must_use]
    pub fn normal(&self, p: Vec3) -> Vec3 {
        match self {
            Self::Triangle(t) => t.normal().unwrap_or(Vec3::Z),
            Self::Sphere(s) => s.normal(p),
            Self::Quad(q) => q.normal().unwrap_or(Vec3::Z),
            Self::Disk(d) => d.normal,
        }
    }
}

/// Brute force: every ray is tested against every primitive, in order.
///
/// The reference the accelerators are checked against, and the fastest choice for a handful of
/// primitives. Of equally close hits the one earliest in the list wins.
///
/// # Complexity
/// O(n) per query; [`Intersect::occluded`] stops at the first blocker.
///
/// ```
/// use strahl_geometry::{Intersect, PrimitiveList, Ray, Sphere, Triangle};
/// use glam::Vec3;
///
/// let list = PrimitiveList::new(vec![
///     Sphere::new(Vec3::new(0.0, 0.0, 5.0), 1.0).into(),
///     Triangle::new(Vec3::new(-1.0, -1.0, 2.0), Vec3::new(1.0, -1.0, 2.0), Vec3::new(0.0, 1.0, 2.0)).into(),
/// ]);
/// let hit = list.intersect(&Ray::new(Vec3::ZERO, Vec3::Z)).unwrap();
/// assert_eq!((hit.primitive, hit.t), (1, 2.0));
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PrimitiveList {
    primitives: Vec<Primitive>,
}

impl PrimitiveList {
    /// The list of `primitives`, numbered by their position.
    ///
    /// # Panics
    /// If there are more than `u32::MAX` primitives.
    #[must_use]
    pub fn new(primitives: Vec<Primitive>) -> Self {
        assert!(
            u32::try_from(primitives.len()).is_ok(),
            "at most u32::MAX primitives"
        );
        Self { primitives }
    }

    /// The primitives, in index order.
    #[inline]
    #[must_use]
    pub fn primitives(&self) -> &[Primitive] {
        &self.primitives
    }

    /// The number of primitives.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.primitives.len()
    }

    /// Whether the list is empty.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.primitives.is_empty()
    }

    /// The bounding box of all primitives.
    #[must_use]
    pub fn aabb(&self) -> Aabb {
        self.primitives
            .iter()
            .fold(Aabb::EMPTY, |b, p| b.union(p.aabb()))
    }
}

impl Intersect for PrimitiveList {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.intersect_counted(ray, &mut TraversalStats::default())
    }

    fn occluded(&self, ray: &Ray) -> bool {
        self.occluded_counted(ray, &mut TraversalStats::default())
    }

    fn intersect_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> Option<Hit> {
        stats.rays += 1;
        let mut closest = ClosestHit::new(ray);
        for (i, p) in self.primitives.iter().enumerate() {
            closest.test(p, i as u32);
        }
        stats.primitive_tests += closest.tests();
        closest.finish()
    }

    fn occluded_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> bool {
        stats.shadow_rays += 1;
        let tri_ray = WatertightRay::new(ray);
        for (i, p) in self.primitives.iter().enumerate() {
            let blocked = p.occludes(ray, &tri_ray);
            if blocked {
                stats.primitive_tests += i as u64 + 1;
                stats.early_exits += u64::from(i + 1 < self.primitives.len());
                return true;
            }
        }
        stats.primitive_tests += self.primitives.len() as u64;
        false
    }
}
