//! A bounding volume hierarchy built by obvhs and traversed by strahl.
//!
//! Kay and Kajiya (1986) and Goldsmith and Salmon (1987): a tree of boxes, each containing its
//! children, turns the brute-force O(rays × objects) into roughly O(rays × log objects). The tree
//! is built by obvhs (Meister and Bittner's PLOC, with optional reinsertion and SAH leaf
//! collapse, Meister et al. 2018 and 2020) and converted into a layout of strahl's own, which
//! strahl traverses with its own loop, because:
//!
//! - the leaf test must be the watertight one (obvhs's Möller–Trumbore leaks at shared edges);
//! - the node test must be conservative (a ray that meets a box never misses it, and a ray
//!   lying in a box's face plane is inside it), where obvhs's loses grazing hits;
//! - rays carry a time for moving primitives, and queries fill [`TraversalStats`].
//!
//! # The wide layout ([`Layout::Wide`], the default)
//!
//! - **Nodes** hold eight child boxes in structure-of-arrays form (per axis, the eight minima,
//!   then the eight maxima: one 256-bit register each) and the eight children's codes. The
//!   conversion from obvhs's binary tree gives each node the binary nodes below it, opening
//!   first a subtree whose leaves all fit into the free lanes (so that few nodes are left
//!   with few children) and otherwise the one of largest surface area.
//! - **Leaves** are blocks of up to four triangles, their vertices in structure-of-arrays form;
//!   the build collapses the binary tree's leaves to at most four primitives (SAH leaf
//!   collapse). Other shapes, and moving primitives, are tested one by one.
//! - **The node test** computes for all eight lanes at once `t = (plane − o) · (1/d)`, entry
//!   planes chosen by the sign bit of `d` (so −0.0 agrees with its reciprocal −∞), exit
//!   distances with the reciprocal widened once per ray, `(1/d)(1 + 2γ₄)` (Ize 2013): with
//!   unit roundoff ε an entry distance is at most `(1 + ε)³` times its exact value and an exit
//!   distance at least `(1 − ε)⁴(1 + 2γ₄) ≥ (1 + ε)³` times its own, so no box a ray meets is
//!   missed. Intervals are combined with `maxps`/`minps`, which return their second operand
//!   when the first is NaN: a ray in a slab's plane (`0 · ∞`) keeps its interval.
//! - **The leaf test** evaluates Woop, Benthin and Wald's watertight test with the arithmetic
//!   of [`WatertightRay`] (lane by lane, operation for operation, no fused multiply–add) on
//!   the four triangles at once; a lane whose edge
//!   function rounds to exactly zero is recomputed in f64 as the scalar test does. Candidates
//!   are then committed in leaf order with the exact interval test against the closest hit so
//!   far, so a hit is bit-identical to brute force's (up to the sign of a zero barycentric).
//! - **Traversal** is front to back for closest hits: of the children a ray enters, the
//!   nearest is visited next and the others are pushed farthest first; popped entries beyond
//!   the closest hit so far are skipped. Occlusion rays take children in lane order and stop at
//!   the first blocker. For trees larger than a core's cache the children to visit are
//!   prefetched together, so their cache misses overlap. The stack lives on the machine stack
//!   (32 entries) and spills to the heap for deeper trees.
//! - **Kernels** ([`Isa`]): AVX2 (eight boxes in one 256-bit test, four triangles in one
//!   128-bit test) when the CPU has it, detected at run time, else the scalar twins, which the
//!   compiler vectorises for the target's baseline. Both give bit-identical answers and
//!   counters (tested), so only the speed depends on the machine. The crate's only `unsafe`
//!   is in its SIMD module (the architecture document's rule).
//!
//! [`Layout::Compressed`] (obvhs's own 8-wide nodes, its node test, strahl's leaf test) and
//! [`Layout::Binary`] (binary nodes, strahl's conservative slab test) stay for comparison;
//! the `bvh` benchmark measures all three against Embree 3.
//!
//! Moving primitives (a displacement `m` over the shutter interval) are bounded by their swept
//! boxes `B ∪ (B + m)`; the leaf test places the primitive at `p + time · m` for the ray's time.

use glam::{UVec2, Vec3, Vec3A};
use obvhs::{BvhBuildParams, aabb::Aabb as ObvhsAabb, bvh2::Bvh2, cwbvh::CwBvh};
use strahl_geometry::{
    Aabb, ClosestHit, Hit, Intersect, Primitive, Ray, TraversalStats, WatertightRay,
};

use crate::Isa;
use crate::build::{Slab, build_tree, tree_depth};
use crate::simd::Avx2;
use crate::traverse;
use crate::visit::{Any, Closest, Visit, WideLeaves};
use crate::wide::{LeafRay, Scalar, Wide};

/// How much effort the build spends on tree quality, mapped onto obvhs's build presets.
///
/// Faster builds give slower traversal; `Fast` is a good default for a render, `Medium` and
/// above pay off when many rays are traced through one tree. The `bvh` benchmark measures each.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Quality {
    /// `fastest_build`: PLOC with the minimum search radius, one primitive per leaf.
    Fastest,
    /// `very_fast_build`: minimal PLOC, a little reinsertion, SAH leaf collapse.
    VeryFast,
    /// `fast_build`: a wider PLOC search, more reinsertion.
    #[default]
    Fast,
    /// `medium_build`: about Embree's build time, with better traversal.
    Medium,
    /// `slow_build`: the widest PLOC search and much reinsertion.
    Slow,
    /// `very_slow_build`: full reinsertion passes.
    VerySlow,
}

impl Quality {
    /// All settings, fastest build first.
    pub const ALL: [Self; 6] = [
        Self::Fastest,
        Self::VeryFast,
        Self::Fast,
        Self::Medium,
        Self::Slow,
        Self::VerySlow,
    ];

    fn params(self) -> BvhBuildParams {
        match self {
            Self::Fastest => BvhBuildParams::fastest_build(),
            Self::VeryFast => BvhBuildParams::very_fast_build(),
            Self::Fast => BvhBuildParams::fast_build(),
            Self::Medium => BvhBuildParams::medium_build(),
            Self::Slow => BvhBuildParams::slow_build(),
            Self::VerySlow => BvhBuildParams::very_slow_build(),
        }
    }
}

/// The node layout a [`Bvh`] is traversed in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Layout {
    /// strahl's own 8-wide nodes with their boxes in structure-of-arrays form and leaves of up
    /// to four triangles, traversed with SIMD node and leaf tests chosen at run time
    /// ([`Isa`]). The fastest layout (see the `bvh` benchmark).
    #[default]
    Wide,
    /// obvhs's compressed 8-wide nodes (Ylitie, Karras and Laine 2017), traversed by obvhs's
    /// node test (SSE2, one ray) with strahl's leaf test: the default before `Wide`, kept for
    /// comparison. Trees too deep for its fixed stack are built `Binary`.
    Compressed,
    /// Binary nodes traversed front to back by strahl's own loop with the conservative slab
    /// test.
    Binary,
}

/// Depth up to which the traversal stack lives on the machine stack.
const STACK: usize = 64;

#[derive(Clone)]
pub(crate) enum Tree {
    Binary(Bvh2),
    Compressed(CwBvh),
    Wide(Wide),
}

/// The compressed traversal's stack (obvhs's) holds 32 node groups; binary trees up to this depth convert to
/// 8-wide trees well within it (each wide level covers about three binary ones).
pub(crate) const WIDE_MAX_BINARY_DEPTH: usize = 60;

/// The relative padding of primitive boxes, 2⁻¹⁶.
const BOX_PAD: f32 = 1.0 / 65536.0;

/// The wide traversal clamps its interval start to 10⁻⁴ (absolute, in units of the direction):
/// its rays start this much earlier, and it sees every `t` shifted by as much.
const WIDE_SHIFT: f32 = 2e-4;

/// A bounding volume hierarchy over [`Primitive`]s, optionally moving.
///
/// Hits report the caller's own primitive indices. Degenerate primitives (zero area, non-finite
/// coordinates) are left out of the tree: they are never hit, as with brute force.
///
/// # Complexity
/// Build O(n log n) (parallel with the `parallel` feature); a query visits O(log n) nodes for
/// well-distributed scenes, O(n) in the worst case.
///
/// ```
/// use strahl_bvh::Bvh;
/// use strahl_geometry::{Intersect, Primitive, Ray, Sphere};
/// use glam::Vec3;
///
/// let spheres: Vec<Primitive> =
///     (0..100).map(|i| Sphere::new(Vec3::new(i as f32 * 3.0, 0.0, 0.0), 1.0).into()).collect();
/// let bvh = Bvh::new(&spheres);
/// let hit = bvh.intersect(&Ray::new(Vec3::new(30.0, 0.0, -5.0), Vec3::Z)).unwrap();
/// assert_eq!((hit.primitive, hit.t), (10, 4.0));
/// ```
#[derive(Clone)]
pub struct Bvh {
    pub(crate) tree: Tree,
    /// The primitives in leaf order: a leaf's range indexes this directly.
    pub(crate) primitives: Vec<Primitive>,
    /// The caller's index of each primitive, in leaf order.
    pub(crate) ids: Vec<u32>,
    /// Displacements over the shutter interval, in leaf order; empty if nothing moves.
    pub(crate) motion: Vec<Vec3>,
    /// The number of primitives given to the build (degenerate ones included).
    len: usize,
    aabb: Aabb,
    depth: usize,
    /// The AVX2 kernels, if this tree uses them.
    avx2: Option<Avx2>,
}

impl std::fmt::Debug for Bvh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Bvh")
            .field("len", &self.len)
            .field("nodes", &self.node_count())
            .field("depth", &self.depth)
            .field("moving", &!self.motion.is_empty())
            .field("aabb", &self.aabb)
            .field("layout", &self.layout())
            .field("isa", &self.isa())
            .finish()
    }
}

impl Bvh {
    /// A BVH over `primitives` with the default [`Quality`].
    ///
    /// # Panics
    /// If there are more than `u32::MAX` primitives.
    #[must_use]
    pub fn new(primitives: &[Primitive]) -> Self {
        Self::build(primitives, &[], Quality::default())
    }

    /// A BVH over `primitives` built with the given effort.
    ///
    /// # Panics
    /// If there are more than `u32::MAX` primitives.
    #[must_use]
    pub fn with_quality(primitives: &[Primitive], quality: Quality) -> Self {
        Self::build(primitives, &[], quality)
    }

    /// A BVH over `primitives` built with the given effort, in the given node layout.
    ///
    /// # Panics
    /// If there are more than `u32::MAX` primitives.
    #[must_use]
    pub fn with_layout(primitives: &[Primitive], quality: Quality, layout: Layout) -> Self {
        Self::build_in(primitives, &[], quality, layout)
    }

    /// A BVH over primitives that move: primitive `i` is displaced by `time · motion[i]` at a
    /// ray's `time` ∈ [0, 1]. Primitives with a non-finite motion are left out.
    ///
    /// # Panics
    /// If `motion.len() != primitives.len()`, or there are more than `u32::MAX` primitives.
    #[must_use]
    pub fn with_motion(primitives: &[Primitive], motion: &[Vec3], quality: Quality) -> Self {
        assert_eq!(
            motion.len(),
            primitives.len(),
            "one displacement per primitive"
        );
        Self::build(primitives, motion, quality)
    }

    fn build(primitives: &[Primitive], motion: &[Vec3], quality: Quality) -> Self {
        Self::build_in(primitives, motion, quality, Layout::default())
    }

    fn build_in(
        primitives: &[Primitive],
        motion: &[Vec3],
        quality: Quality,
        layout: Layout,
    ) -> Self {
        assert!(
            u32::try_from(primitives.len()).is_ok(),
            "at most u32::MAX primitives"
        );
        let moving = motion.iter().any(|m| *m != Vec3::ZERO);
        let swept = |i: usize| {
            let b = primitives[i].aabb();
            match motion.get(i) {
                Some(&m) if moving => b.union(Aabb::new(b.min + m, b.max + m)),
                _ => b,
            }
        };
        let mut keep = Vec::with_capacity(primitives.len());
        let mut boxes = Vec::with_capacity(primitives.len());
        let mut aabb = Aabb::EMPTY;
        for (i, p) in primitives.iter().enumerate() {
            let b = swept(i);
            if p.is_degenerate() || !(b.min.is_finite() && b.max.is_finite()) || b.is_empty() {
                continue;
            }
            // Padded by 2⁻¹⁶ of its magnitude, so that no geometry lies in a face plane of a
            // node box and a ray parallel to a slab stays inside it over t ≤ 128·m (the
            // compressed traversal's node test clamps 1/d to 2²³; see `traverse_compressed`).
            let m = b.min.abs().max(b.max.abs()).max_element();
            let pad = Vec3::splat((m * BOX_PAD).max(f32::MIN_POSITIVE));
            boxes.push(ObvhsAabb::new((b.min - pad).into(), (b.max + pad).into()));
            keep.push(i);
            aabb = aabb.union(b);
        }
        let (tree, depth) = build_tree(&boxes, quality.params(), layout);
        let indices = match &tree {
            Tree::Binary(t) => &t.primitive_indices,
            Tree::Compressed(t) => &t.primitive_indices,
            Tree::Wide(_) => unreachable!("build_tree makes binary or compressed trees"),
        };
        let order = |k: &u32| keep[*k as usize];
        let primitives_laid: Vec<Primitive> =
            indices.iter().map(|k| primitives[order(k)]).collect();
        let ids: Vec<u32> = indices.iter().map(|k| order(k) as u32).collect();
        let motion = if moving {
            indices.iter().map(|k| motion[order(k)]).collect()
        } else {
            Vec::new()
        };
        let (tree, depth) = match (tree, depth) {
            (Tree::Binary(t), None) if layout == Layout::Wide => {
                let (wide, depth) = Wide::new(&t, &primitives_laid, &ids, moving);
                (Tree::Wide(wide), depth)
            }
            (Tree::Binary(t), None) => {
                let depth = tree_depth(&t);
                (Tree::Binary(t), depth)
            }
            (tree, depth) => (tree, depth.unwrap_or(0)),
        };
        Self {
            avx2: (Isa::detect() == Isa::Avx2).then(Avx2::detect).flatten(),
            tree,
            primitives: primitives_laid,
            ids,
            motion,
            len: primitives.len(),
            aabb,
            depth,
        }
    }

    /// The number of primitives the tree was built over (degenerate ones included).
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the tree was built over no primitive.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The bounding box of all (swept) primitives.
    #[must_use]
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }

    /// The number of nodes (binary layout: leaves included; wide layouts: 8-wide nodes).
    #[must_use]
    pub fn node_count(&self) -> usize {
        match &self.tree {
            Tree::Binary(t) => t.nodes.len(),
            Tree::Compressed(t) => t.nodes.len(),
            Tree::Wide(t) => t.nodes.len(),
        }
    }

    /// The node layout the tree is traversed in.
    #[must_use]
    pub fn layout(&self) -> Layout {
        match self.tree {
            Tree::Binary(_) => Layout::Binary,
            Tree::Compressed(_) => Layout::Compressed,
            Tree::Wide(_) => Layout::Wide,
        }
    }

    /// The instruction set of the node and leaf tests ([`Layout::Wide`]; the other layouts
    /// have one traversal each and report [`Isa::Scalar`]).
    #[must_use]
    pub fn isa(&self) -> Isa {
        match (&self.tree, self.avx2) {
            (Tree::Wide(_), Some(_)) => Isa::Avx2,
            _ => Isa::Scalar,
        }
    }

    /// The same tree traversed with the given instruction set (identical answers, another
    /// speed); without effect on layouts other than [`Layout::Wide`].
    ///
    /// # Panics
    /// If this CPU does not run `isa` ([`Isa::is_supported`]).
    #[must_use]
    pub fn with_isa(mut self, isa: Isa) -> Self {
        assert!(isa.is_supported(), "this CPU does not run {isa:?}");
        self.avx2 = match isa {
            Isa::Scalar => None,
            Isa::Avx2 => Avx2::detect(),
        };
        self
    }

    /// The number of binary levels below the root (0 for a single leaf or an empty tree).
    #[must_use]
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// Whether any primitive moves.
    #[must_use]
    pub fn is_moving(&self) -> bool {
        !self.motion.is_empty()
    }

    /// Front-to-back traversal; `visit.leaf(first, count)` tests a leaf's primitives and
    /// returns `false` to stop; `visit.t_max()` is the current end of the ray's interval.
    #[inline(always)]
    fn traverse(&self, ray: &Ray, stats: &mut TraversalStats, visit: &mut impl Visit) {
        match &self.tree {
            Tree::Binary(tree) => self.traverse_binary(tree, ray, stats, visit),
            Tree::Compressed(tree) => self.traverse_compressed(tree, ray, stats, visit),
            Tree::Wide(tree) => {
                let mut leaves = WideLeaves { bvh: self, visit };
                stats.node_visits += match self.avx2 {
                    Some(k) => k.traverse(tree, ray, &mut leaves),
                    None => traverse::traverse(Scalar, tree, ray, &mut leaves),
                };
            }
        }
    }

    /// obvhs's 8-wide traversal (its `traverse!` macro) with strahl's leaves. The ray starts
    /// [`WIDE_SHIFT`] earlier than the caller's, so that the macro's 10⁻⁴ clamp of the interval
    /// start removes nothing in front of the caller's origin; the leaves test the caller's ray.
    /// obvhs replaces direction components below 2⁻²³ by ±2⁻²³ (finite reciprocals for its
    /// node test); a ray parallel to a slab then seems to leave it after `pad / 2⁻²³` =
    /// 128·m, far beyond the scene for rays of unit length, and nodes are conservative for
    /// the caller's ray up to that distance thanks to the primitive boxes' padding.
    #[inline(always)]
    fn traverse_compressed(
        &self,
        tree: &CwBvh,
        ray: &Ray,
        stats: &mut TraversalStats,
        visit: &mut impl Visit,
    ) {
        if tree.nodes.is_empty() {
            return;
        }
        let shifted = |t: f32| (t + WIDE_SHIFT) * (1.0 + 4.0 * f32::EPSILON);
        // −0.0 + 0.0 = +0.0: obvhs takes the octant from `d < 0` but the reciprocal of a zero
        // component from its sign bit (`signum(−0.0) = −1`), which disagree for −0.0 and lose
        // every hit of such a ray.
        let direction = Vec3A::from(ray.direction) + Vec3A::ZERO;
        let origin = Vec3A::from(ray.origin) - WIDE_SHIFT * direction;
        let mut wide_ray = obvhs::ray::Ray::new(origin, direction, 0.0, shifted(visit.t_max()));
        let mut state = tree.new_traversal(wide_ray.direction);
        let mut node;
        let mut visits = 0u64;
        let mut stop = false;
        obvhs::traverse!(
            tree,
            node,
            state,
            {
                visits += 1;
                node.intersect_ray(&wide_ray, state.oct_inv4)
            },
            {
                let i = state.primitive_id as usize;
                if !stop {
                    stop = !visit.leaf(self, i, 1);
                    wide_ray.tmax = shifted(visit.t_max());
                }
                if stop {
                    state.primitive_group.y = 0;
                    state.current_group.y = 0;
                    state.stack.clear();
                }
            }
        );
        stats.node_visits += visits;
    }

    #[inline(always)]
    fn traverse_binary(
        &self,
        tree: &Bvh2,
        ray: &Ray,
        stats: &mut TraversalStats,
        visit: &mut impl Visit,
    ) {
        let nodes = &tree.nodes;
        if nodes.is_empty() {
            return;
        }
        let slab = Slab::new(ray);
        stats.node_visits += 1;
        let root = &nodes[0];
        if slab.enter(root.aabb(), visit.t_max()).is_none() {
            return;
        }
        if root.is_leaf() {
            visit.leaf(self, root.first_index as usize, root.prim_count as usize);
            return;
        }
        let mut small = [(0u32, 0.0f32); STACK];
        let mut large = Vec::new();
        let mut len = 0usize;
        let deep = self.depth >= STACK;
        let mut current = root.first_index;
        loop {
            let (l, r) = (current as usize, current as usize + 1);
            let (left, right) = (&nodes[l], &nodes[r]);
            stats.node_visits += 2;
            let bound = visit.t_max();
            let tl = slab.enter(left.aabb(), bound);
            let tr = slab.enter(right.aabb(), bound);
            // Nearer child first; leaves are tested at once, inner nodes descended or pushed.
            let (near, far) = match (tl, tr) {
                (Some(a), Some(b)) if b < a => (Some((right, b)), Some((left, a))),
                (Some(a), Some(b)) => (Some((left, a)), Some((right, b))),
                (Some(a), None) => (Some((left, a)), None),
                (None, Some(b)) => (Some((right, b)), None),
                (None, None) => (None, None),
            };
            let mut next = None;
            for (node, t) in [near, far].into_iter().flatten() {
                if node.is_leaf() {
                    // The far leaf may have fallen behind a hit in the near one.
                    let count = node.prim_count as usize;
                    if t <= visit.t_max() && !visit.leaf(self, node.first_index as usize, count) {
                        return;
                    }
                } else if next.is_none() {
                    next = Some(node.first_index);
                } else if deep {
                    large.push((node.first_index, t));
                } else {
                    small[len] = (node.first_index, t);
                    len += 1;
                }
            }
            current = match next {
                Some(n) => n,
                None => loop {
                    let popped = if deep {
                        large.pop()
                    } else if len > 0 {
                        len -= 1;
                        Some(small[len])
                    } else {
                        None
                    };
                    match popped {
                        None => return,
                        Some((n, t)) if t <= visit.t_max() => break n,
                        Some(_) => {}
                    }
                },
            };
        }
    }

    #[inline(always)]
    fn closest(&self, ray: &Ray, stats: &mut TraversalStats) -> Option<Hit> {
        stats.rays += 1;
        let hit = ClosestHit::new(ray);
        let mut visit = Closest {
            leaf: LeafRay::new(ray, hit.prepared()),
            hit,
            time: ray.time,
        };
        self.traverse(ray, stats, &mut visit);
        stats.primitive_tests += visit.hit.tests();
        visit.hit.finish()
    }

    #[inline(always)]
    fn any(&self, ray: &Ray, stats: &mut TraversalStats) -> bool {
        stats.shadow_rays += 1;
        let tri = WatertightRay::new(ray);
        let mut visit = Any {
            ray: *ray,
            tri,
            leaf: LeafRay::new(ray, &tri),
            blocked: false,
            tests: 0,
        };
        self.traverse(ray, stats, &mut visit);
        stats.primitive_tests += visit.tests;
        stats.early_exits += u64::from(visit.blocked);
        visit.blocked
    }
}

impl Intersect for Bvh {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.closest(ray, &mut TraversalStats::default())
    }

    fn occluded(&self, ray: &Ray) -> bool {
        self.any(ray, &mut TraversalStats::default())
    }

    fn intersect_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> Option<Hit> {
        self.closest(ray, stats)
    }

    fn occluded_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> bool {
        self.any(ray, stats)
    }
}
