//! What the traversals do at the leaves: the closest hit, or the first blocker.

use glam::{Vec2, Vec3};
use strahl_geometry::{ClosestHit, Hit, Ray, WatertightRay};

use crate::Bvh;
use crate::traverse::Leaves;
use crate::wide::{Block, Kernel, LaneHits, LeafRay};

/// What a traversal does at the leaves.
pub(crate) trait Visit {
    /// Whether the nearest hit is wanted (see [`Leaves::ORDERED`]).
    const ORDERED: bool;
    /// The current end of the ray's interval.
    fn t_max(&self) -> f32;
    /// Tests the primitives `first..first + count` (leaf order); `false` stops the traversal.
    fn leaf(&mut self, bvh: &Bvh, first: usize, count: usize) -> bool;
    /// Tests a block of the wide layout; `false` stops the traversal.
    fn block<K: Kernel>(&mut self, bvh: &Bvh, kernel: K, block: &Block) -> bool;
}

/// A [`Visit`] as the wide traversal sees it.
pub(crate) struct WideLeaves<'a, V> {
    pub(crate) bvh: &'a Bvh,
    pub(crate) visit: &'a mut V,
}

impl<V: Visit> Leaves for WideLeaves<'_, V> {
    const ORDERED: bool = V::ORDERED;

    #[inline(always)]
    fn t_max(&self) -> f32 {
        self.visit.t_max()
    }

    #[inline(always)]
    fn block<K: Kernel>(&mut self, kernel: K, block: &Block) -> bool {
        self.visit.block(self.bvh, kernel, block)
    }
}

/// Closest hit: every leaf the ray reaches before the closest hit so far.
pub(crate) struct Closest {
    pub(crate) hit: ClosestHit,
    pub(crate) leaf: LeafRay,
    pub(crate) time: f32,
}

impl Visit for Closest {
    const ORDERED: bool = true;

    #[inline(always)]
    fn t_max(&self) -> f32 {
        self.hit.t_max()
    }

    #[inline(always)]
    fn leaf(&mut self, bvh: &Bvh, first: usize, count: usize) -> bool {
        for i in first..first + count {
            match bvh.motion.get(i) {
                Some(&m) => self
                    .hit
                    .test_moved(&bvh.primitives[i], bvh.ids[i], self.time * m),
                None => self.hit.test(&bvh.primitives[i], bvh.ids[i]),
            };
        }
        true
    }

    #[inline(always)]
    fn block<K: Kernel>(&mut self, bvh: &Bvh, kernel: K, b: &Block) -> bool {
        let first = b.first as usize;
        if !b.triangles {
            return self.leaf(bvh, first, b.count as usize);
        }
        self.hit.count_tests(u64::from(b.count));
        let mut h = LaneHits::default();
        let mut mask = kernel.block(b, &self.leaf, self.hit.t_max(), &mut h);
        // The candidates passed against the interval at the block's start; in leaf order each
        // must still beat the hits before it, as the one-by-one test would require.
        while mask != 0 {
            let i = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let t_max = self.hit.t_max();
            if h.t_signed[i] < t_max * h.det_abs[i] && h.t[i] < t_max {
                let uv = Vec2::new(h.b1[i], h.b2[i]);
                let hit = Hit {
                    t: h.t[i],
                    primitive: 0,
                    uv,
                };
                self.hit.record_triangle(hit, b.id[i]);
            }
        }
        true
    }
}

/// Occlusion: stop at the first blocker.
pub(crate) struct Any {
    pub(crate) ray: Ray,
    pub(crate) tri: WatertightRay,
    pub(crate) leaf: LeafRay,
    pub(crate) blocked: bool,
    pub(crate) tests: u64,
}

impl Visit for Any {
    const ORDERED: bool = false;

    #[inline(always)]
    fn t_max(&self) -> f32 {
        self.ray.t_max
    }

    #[inline(always)]
    fn leaf(&mut self, bvh: &Bvh, first: usize, count: usize) -> bool {
        for i in first..first + count {
            self.tests += 1;
            let p = &bvh.primitives[i];
            self.blocked = match bvh.motion.get(i) {
                Some(&m) if m != Vec3::ZERO => {
                    let moved = Ray {
                        origin: self.ray.origin - self.ray.time * m,
                        ..self.ray
                    };
                    p.intersect_t(&moved).is_some()
                }
                _ => p.occludes(&self.ray, &self.tri),
            };
            if self.blocked {
                return false;
            }
        }
        true
    }

    #[inline(always)]
    fn block<K: Kernel>(&mut self, bvh: &Bvh, kernel: K, b: &Block) -> bool {
        if !b.triangles {
            return self.leaf(bvh, b.first as usize, b.count as usize);
        }
        self.tests += u64::from(b.count);
        let mut h = LaneHits::default();
        self.blocked = kernel.block(b, &self.leaf, self.ray.t_max, &mut h) != 0;
        !self.blocked
    }
}
