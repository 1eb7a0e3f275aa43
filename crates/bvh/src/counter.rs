//! The counters a traversal keeps, or not.

use strahl_geometry::TraversalStats;

/// What a traversal counts (octree, Light Buffer); the uncounted instance [`NoCount`] compiles to nothing.
pub(crate) trait Counter {
    fn visit(&mut self);
    fn tests(&mut self, n: u64);
    fn early(&mut self);
}

pub(crate) struct NoCount;

impl Counter for NoCount {
    #[inline(always)]
    fn visit(&mut self) {}
    #[inline(always)]
    fn tests(&mut self, _: u64) {}
    #[inline(always)]
    fn early(&mut self) {}
}

impl Counter for TraversalStats {
    #[inline(always)]
    fn visit(&mut self) {
        self.node_visits += 1;
    }
    #[inline(always)]
    fn tests(&mut self, n: u64) {
        self.primitive_tests += n;
    }
    #[inline(always)]
    fn early(&mut self) {
        self.early_exits += 1;
    }
}
