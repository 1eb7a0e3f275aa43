//! Traversal counters, the same for every structure.

use std::ops::{Add, AddAssign};

/// What answering queries cost: the counters every [`crate::Intersect`] implementation keeps
/// through [`crate::Intersect::intersect_counted`] and [`crate::Intersect::occluded_counted`].
///
/// Counting is free when not asked for: the plain queries pass a throw-away counter that the
/// optimiser removes. Each caller owns its counter (one per thread), so there are no atomics;
/// merge them with `+=`.
///
/// ```
/// use strahl_geometry::{Intersect, PrimitiveList, Ray, Sphere, TraversalStats};
/// use glam::Vec3;
///
/// let list = PrimitiveList::new(vec![Sphere::new(Vec3::ZERO, 1.0).into(); 3]);
/// let mut stats = TraversalStats::default();
/// list.occluded_counted(&Ray::new(-5.0 * Vec3::Z, Vec3::Z), &mut stats);
/// assert_eq!((stats.shadow_rays, stats.primitive_tests, stats.early_exits), (1, 1, 1));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct TraversalStats {
    /// Closest-hit queries.
    pub rays: u64,
    /// Occlusion (shadow-ray) queries.
    pub shadow_rays: u64,
    /// Interior nodes, octree cells or Light Buffer cells visited.
    pub node_visits: u64,
    /// Ray–primitive tests.
    pub primitive_tests: u64,
    /// Occlusion queries answered before the whole structure was searched: at the first
    /// blocker, or from an empty Light Buffer cell.
    pub early_exits: u64,
}

impl AddAssign for TraversalStats {
    fn add_assign(&mut self, o: Self) {
        self.rays += o.rays;
        self.shadow_rays += o.shadow_rays;
        self.node_visits += o.node_visits;
        self.primitive_tests += o.primitive_tests;
        self.early_exits += o.early_exits;
    }
}

impl Add for TraversalStats {
    type Output = Self;
    fn add(mut self, o: Self) -> Self {
        self += o;
        self
    }
}

impl std::iter::Sum for TraversalStats {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::default(), Add::add)
    }
}
