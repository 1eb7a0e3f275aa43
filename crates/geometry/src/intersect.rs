//! The one trait through which renderers see geometry.

use std::sync::Arc;

use crate::{Hit, Ray, TraversalStats};

/// Geometry that rays can be traced against: a brute-force [`crate::PrimitiveList`], a BVH, an
/// octree, or user code.
///
/// One required method (the closest hit); the occlusion query and the counted variants have
/// defaults. The trait is object-safe: renderers take `&dyn Intersect`. Implementations are `Sync`, so one structure is
/// shared by all render threads.
///
/// Both queries consider hits with `ray.t_min < t < ray.t_max` only and honour `ray.time` for
/// moving geometry.
///
/// ```
/// use strahl_geometry::{Hit, Intersect, Ray, Sphere};
///
/// // A user's own geometry: one sphere.
/// struct Ball(Sphere);
/// impl Intersect for Ball {
///     fn intersect(&self, ray: &Ray) -> Option<Hit> {
///         self.0.intersect(ray)
///     }
/// }
///
/// let geometry: &dyn Intersect = &Ball(Sphere::new(glam::Vec3::ZERO, 1.0));
/// assert!(geometry.occluded(&Ray::new(glam::Vec3::new(0.0, 0.0, -3.0), glam::Vec3::Z)));
/// ```
pub trait Intersect: Sync {
    /// The closest hit along `ray` within its interval, or `None`.
    fn intersect(&self, ray: &Ray) -> Option<Hit>;

    /// Whether anything blocks `ray` within its interval (a shadow ray). May stop at the first
    /// blocker found; the default asks for the closest hit.
    fn occluded(&self, ray: &Ray) -> bool {
        self.intersect(ray).is_some()
    }

    /// [`Intersect::intersect`], adding what it cost to `stats`. The default counts the query
    /// only; strahl's structures count nodes and primitive tests too.
    fn intersect_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> Option<Hit> {
        stats.rays += 1;
        self.intersect(ray)
    }

    /// [`Intersect::occluded`], adding what it cost to `stats`.
    fn occluded_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> bool {
        stats.shadow_rays += 1;
        self.occluded(ray)
    }
}

impl<T: Intersect + ?Sized> Intersect for &T {
    #[inline]
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        (**self).intersect(ray)
    }
    #[inline]
    fn occluded(&self, ray: &Ray) -> bool {
        (**self).occluded(ray)
    }
    #[inline]
    fn intersect_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> Option<Hit> {
        (**self).intersect_counted(ray, stats)
    }
    #[inline]
    fn occluded_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> bool {
        (**self).occluded_counted(ray, stats)
    }
}

impl<T: Intersect + ?Sized> Intersect for Box<T> {
    #[inline]
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        (**self).intersect(ray)
    }
    #[inline]
    fn occluded(&self, ray: &Ray) -> bool {
        (**self).occluded(ray)
    }
    #[inline]
    fn intersect_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> Option<Hit> {
        (**self).intersect_counted(ray, stats)
    }
    #[inline]
    fn occluded_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> bool {
        (**self).occluded_counted(ray, stats)
    }
}

impl<T: Intersect + ?Sized + Send> Intersect for Arc<T> {
    #[inline]
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        (**self).intersect(ray)
    }
    #[inline]
    fn occluded(&self, ray: &Ray) -> bool {
        (**self).occluded(ray)
    }
    #[inline]
    fn intersect_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> Option<Hit> {
        (**self).intersect_counted(ray, stats)
    }
    #[inline]
    fn occluded_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> bool {
        (**self).occluded_counted(ray, stats)
    }
}
