//! The pieces of [`crate::Bvh`] that are not its traversal loops: the SIMD slab test of the
//! binary layout and the build (obvhs's PLOC, reinsertion, leaf collapse, the compressed layout).

use glam::Vec3A;
use obvhs::{
    BvhBuildParams,
    aabb::Aabb as ObvhsAabb,
    bvh2::{Bvh2, leaf_collapser::collapse, reinsertion::ReinsertionOptimizer},
    cwbvh::bvh2_to_cwbvh::bvh2_to_cwbvh,
    ploc::PlocBuilder,
};
use strahl_geometry::{Ray, gamma};

use crate::bvh::{Layout, Tree, WIDE_MAX_BINARY_DEPTH};

/// The conservative slab test of `strahl_geometry::Aabb::intersect_inv`, on SIMD vectors.
pub(crate) struct Slab {
    origin: Vec3A,
    inv: Vec3A,
    t_min: f32,
}

impl Slab {
    #[inline(always)]
    pub(crate) fn new(ray: &Ray) -> Self {
        Self {
            origin: ray.origin.into(),
            inv: Vec3A::from(ray.direction).recip(),
            t_min: ray.t_min,
        }
    }

    /// The entry distance into `b` if the ray meets it before `t_max`.
    #[inline(always)]
    pub(crate) fn enter(&self, b: &ObvhsAabb, t_max: f32) -> Option<f32> {
        let t0 = (b.min - self.origin) * self.inv;
        let t1 = (b.max - self.origin) * self.inv;
        // In a slab's boundary plane (0 · ∞ = NaN): inside that slab for every t.
        let in_plane = t0.is_nan_mask() | t1.is_nan_mask();
        let near = Vec3A::select(in_plane, Vec3A::NEG_INFINITY, t0.min(t1));
        let far = Vec3A::select(
            in_plane,
            Vec3A::INFINITY,
            t0.max(t1) * (1.0 + 2.0 * gamma(3)),
        );
        let t_near = near.max_element().max(self.t_min);
        let t_far = far.min_element().min(t_max);
        (t_near <= t_far).then_some(t_near)
    }
}

/// Builds the tree over `boxes` (PLOC and reinsertion): the compressed layout if asked for and
/// its depth allows (with that depth), else a binary tree with leaves collapsed for `layout`
/// (its depth left to the caller, which converts it or measures it).
pub(crate) fn build_tree(
    boxes: &[ObvhsAabb],
    p: BvhBuildParams,
    layout: Layout,
) -> (Tree, Option<usize>) {
    if boxes.is_empty() {
        return (Tree::Binary(Bvh2::default()), Some(0));
    }
    let indices = (0..boxes.len() as u32).collect();
    let mut bvh2 = PlocBuilder::with_capacity(boxes.len()).build(
        p.ploc_search_distance,
        boxes,
        indices,
        p.sort_precision,
        p.search_depth_threshold,
    );
    let mut reinsertion = ReinsertionOptimizer::default();
    reinsertion.run(&mut bvh2, p.reinsertion_batch_ratio, None);
    if layout == Layout::Compressed {
        let depth = tree_depth(&bvh2);
        if depth <= WIDE_MAX_BINARY_DEPTH {
            let wide = bvh2_to_cwbvh(&bvh2, p.max_prims_per_leaf.clamp(1, 3), true, false);
            return (Tree::Compressed(wide), Some(depth));
        }
    }
    // As obvhs's `build_bvh2`: SAH leaf collapse and a second reinsertion pass.
    // The wide layout's leaves are blocks of four triangles.
    let max_leaf = match layout {
        Layout::Wide => crate::wide::LANES as u32,
        Layout::Compressed | Layout::Binary => 255,
    };
    collapse(
        &mut bvh2,
        p.max_prims_per_leaf.clamp(1, max_leaf),
        p.collapse_traversal_cost,
    );
    let ratio = p.reinsertion_batch_ratio * p.post_collapse_reinsertion_batch_ratio_multiplier;
    reinsertion.run(&mut bvh2, ratio, None);
    (Tree::Binary(bvh2), None)
}

/// The depth of the tree below its root.
pub(crate) fn tree_depth(tree: &Bvh2) -> usize {
    let mut max = 0;
    let mut todo = Vec::new();
    if let Some(root) = tree.nodes.first() {
        if !root.is_leaf() {
            todo.push((root.first_index as usize, 1));
        }
    }
    while let Some((first, depth)) = todo.pop() {
        max = max.max(depth);
        for child in [first, first + 1] {
            let n = &tree.nodes[child];
            if !n.is_leaf() {
                todo.push((n.first_index as usize, depth + 1));
            }
        }
    }
    max
}
