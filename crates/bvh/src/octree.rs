//! The octree: the lecture's example of a spatial hierarchy, as a second [`Intersect`]
//! implementation to compare the BVH with.
//!
//! Glassner, "Space Subdivision for Fast Ray Tracing", IEEE CG&A 4(10), 1984: the scene's
//! bounding cube is split at its centre into eight octants, recursively, until a cell holds few
//! primitives or a depth limit is reached. A primitive is referenced from every leaf cell it
//! overlaps, so one primitive can sit in several cells.
//!
//! - Build. Cell `C` with corners `min, max` and centre `c = (min + max) / 2` has the children
//!   `Cⱼ = [selectⱼ(min, c), selectⱼ(c, max)]`, `j = 0 … 7` (bit `k` of `j` picks the upper half
//!   on axis `k`). A triangle goes into `Cⱼ` only if it overlaps `Cⱼ` by the separating-axis
//!   test of Akenine-Möller ("Fast 3D Triangle-Box Overlap Testing", JGT 6(1), 2001): the 13
//!   axes `eᵢ × fₖ` (box axes × triangle edges), the three box normals and the triangle normal
//!   `n`, with the box projecting onto axis `a` as `r = Σₖ hₖ |aₖ|`. Parallelograms are two
//!   triangles; a sphere's surface meets a box iff `d_min ≤ r ≤ d_max` (nearest and farthest
//!   box point from the centre, Arvo 1990); a disk must meet the box's slab along its normal
//!   (`|n · (p − c)| ≤ Σₖ hₖ |nₖ|`) and lie within its radius of the box. The tests run in f64
//!   on the cell grown by a margin `δ = 2⁻¹⁴ · edge(root) + 2⁻¹⁹ · max|coordinate|`, so that a
//!   hit that the f32 primitive tests report a few ulps outside a shape is still inside a cell
//!   that lists it. Subdivision stops at [`OctreeParams::max_depth`], at
//!   [`OctreeParams::max_primitives_per_leaf`], or when a split does not reduce the
//!   references: no child gets fewer than the cell, while the children together get at least
//!   twice as many (`max nⱼ = n` and `Σⱼ nⱼ ≥ 2n`). That is the case of coplanar primitives
//!   (every child the plane crosses gets all of them) and of primitives that cross one
//!   another, which would otherwise be split down to the depth limit along their common plane
//!   or line; a cluster inside one octant is still split, so that its cell shrinks.
//! - Traversal. Front to back: the children a ray enters are ordered by their entry parameter
//!   `t_in` (the conservative slab test [`Aabb::intersect_inv`]) and pushed on a fixed-size
//!   stack, nearest on top. Because a primitive may extend beyond the leaf it was found in, a
//!   hit in one leaf does not end the search; a cell is skipped only when `t_in > t_best`, the
//!   closest hit so far ([`ClosestHit::t_max`]). Leaves test through [`ClosestHit`], exactly as
//!   brute force ([`strahl_geometry::PrimitiveList`]) does, so the two agree hit for hit except
//!   for exact ties in `t`. Occlusion queries stop at the first blocker.
//!
//! Counting ([`Intersect::intersect_counted`]) and not counting share one traversal, generic
//! over a private counter whose uncounted instance is empty: the plain queries cost nothing
//! extra.

use glam::{DVec3, Vec3};
use strahl_geometry::{
    Aabb, ClosestHit, Hit, Intersect, Primitive, Ray, TraversalStats, WatertightRay,
};

use crate::counter::{Counter, NoCount};

/// Build parameters of an [`Octree`].
///
/// ```
/// use strahl_bvh::OctreeParams;
/// let p = OctreeParams::default();
/// assert_eq!((p.max_depth, p.max_primitives_per_leaf), (10, 8));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct OctreeParams {
    /// The deepest level a cell may have (the root is level 0); at most 20 is used.
    pub max_depth: u32,
    /// A cell with at most this many primitive references is not split.
    pub max_primitives_per_leaf: u32,
}

impl Default for OctreeParams {
    fn default() -> Self {
        Self {
            max_depth: 10,
            max_primitives_per_leaf: 8,
        }
    }
}

/// The deepest level the octree builds, whatever [`OctreeParams::max_depth`] asks for: the
/// traversal stack is sized for it, and f32 cells 2⁻²⁰ of the root are near f32 resolution.
const MAX_DEPTH: u32 = 20;
/// Each interior cell pops one entry and pushes at most eight.
const STACK: usize = 7 * MAX_DEPTH as usize + 2;
/// The `count` of an interior node.
const INTERIOR: u32 = u32::MAX;

/// A cell: interior (`count == INTERIOR`, children at `first .. first + 8`) or a leaf
/// (references `refs[first .. first + count]`).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Node {
    aabb: Aabb,
    first: u32,
    count: u32,
}

/// An octree over primitives: the scene's bounding cube split recursively into octants.
///
/// # Complexity
/// Build: O(n · d) overlap tests for `n` primitives and depth `d`, more where primitives span
/// many cells. Query: proportional to the cells a ray passes before its closest hit, and to
/// the references in them; memory O(cells + references).
///
/// ```
/// use strahl_bvh::Octree;
/// use strahl_geometry::{Intersect, Primitive, PrimitiveList, Ray, Sphere};
/// use glam::Vec3;
///
/// let spheres: Vec<Primitive> = (0..100)
///     .map(|i| Sphere::new(Vec3::new(i as f32, 0.0, 0.0), 0.4).into())
///     .collect();
/// let octree = Octree::new(spheres.clone());
/// let brute = PrimitiveList::new(spheres);
/// let ray = Ray::new(Vec3::new(41.0, 0.0, -5.0), Vec3::Z);
/// assert_eq!(octree.intersect(&ray), brute.intersect(&ray));
/// assert_eq!(octree.intersect(&ray).unwrap().primitive, 41);
/// assert!(octree.node_count() > 1 && octree.references() >= 100);
/// ```
#[derive(Clone, Debug)]
pub struct Octree {
    primitives: Vec<Primitive>,
    nodes: Vec<Node>,
    refs: Vec<u32>,
    bounds: Aabb,
    depth: u32,
}

impl Octree {
    /// The octree of `primitives` with [`OctreeParams::default`]; hits name primitives by
    /// their index in `primitives`.
    ///
    /// # Panics
    /// If there are more than `u32::MAX` primitives.
    #[must_use]
    pub fn new(primitives: Vec<Primitive>) -> Self {
        Self::with_params(primitives, OctreeParams::default())
    }

    /// The octree of `primitives` built with `params`.
    ///
    /// # Panics
    /// If there are more than `u32::MAX` primitives.
    #[must_use]
    pub fn with_params(primitives: Vec<Primitive>, params: OctreeParams) -> Self {
        assert!(
            u32::try_from(primitives.len()).is_ok(),
            "at most u32::MAX primitives"
        );
        let ids: Vec<u32> = (0..primitives.len() as u32)
            .filter(|&i| !primitives[i as usize].is_degenerate())
            .collect();
        let bounds = ids
            .iter()
            .fold(Aabb::EMPTY, |b, &i| b.union(primitives[i as usize].aabb()));
        let (root, splittable) = root_cube(bounds);
        let max_abs = f64::from(root.min.abs().max(root.max.abs()).max_element());
        let edge = f64::from((root.max - root.min).max_element());
        let mut builder = Builder {
            primitives: &primitives,
            nodes: vec![Node {
                aabb: root,
                first: 0,
                count: 0,
            }],
            refs: Vec::new(),
            margin: edge * 2f64.powi(-14) + max_abs * 2f64.powi(-19),
            max_depth: if splittable {
                params.max_depth.min(MAX_DEPTH)
            } else {
                0
            },
            max_leaf: params.max_primitives_per_leaf as usize,
            depth: 0,
        };
        if !ids.is_empty() {
            builder.build(0, ids, 0);
        }
        let (nodes, refs, depth) = (builder.nodes, builder.refs, builder.depth);
        Self {
            primitives,
            nodes,
            refs,
            bounds,
            depth,
        }
    }

    /// The primitives, in index order (degenerate ones included; they are never hit).
    #[inline]
    #[must_use]
    pub fn primitives(&self) -> &[Primitive] {
        &self.primitives
    }

    /// The number of primitives given to [`Octree::new`], degenerate ones included.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.primitives.len()
    }

    /// Whether no primitives were given.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.primitives.is_empty()
    }

    /// The bounding box of the non-degenerate primitives ([`Aabb::EMPTY`] if there are none).
    #[inline]
    #[must_use]
    pub fn aabb(&self) -> Aabb {
        self.bounds
    }

    /// The number of cells, interior and leaf (empty leaves included).
    #[inline]
    #[must_use]
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The deepest level of a cell (0: the root is a leaf).
    #[inline]
    #[must_use]
    pub fn depth(&self) -> u32 {
        self.depth
    }

    /// The total number of primitive references in the leaves (at least the number of
    /// non-degenerate primitives; more where primitives span several cells).
    #[inline]
    #[must_use]
    pub fn references(&self) -> usize {
        self.refs.len()
    }

    /// The closest hit, counting through `c`.
    #[inline]
    fn closest<C: Counter>(&self, ray: &Ray, c: &mut C) -> Option<Hit> {
        let mut closest = ClosestHit::new(ray);
        if !self.refs.is_empty() {
            let inv = ray.direction.recip();
            let mut stack = Stack::new();
            self.push_root(ray, inv, &mut stack);
            while let Some((t_in, n)) = stack.pop() {
                if t_in > closest.t_max() {
                    continue;
                }
                c.visit();
                let node = self.nodes[n as usize];
                if node.count == INTERIOR {
                    self.push_children(&node, ray, inv, closest.t_max(), &mut stack);
                } else {
                    for &i in &self.refs[node.first as usize..(node.first + node.count) as usize] {
                        closest.test(&self.primitives[i as usize], i);
                    }
                }
            }
        }
        c.tests(closest.tests());
        closest.finish()
    }

    /// Whether anything blocks `ray`, counting through `c`.
    #[inline]
    fn any<C: Counter>(&self, ray: &Ray, c: &mut C) -> bool {
        if self.refs.is_empty() {
            return false;
        }
        let tri = WatertightRay::new(ray);
        let inv = ray.direction.recip();
        let mut stack = Stack::new();
        self.push_root(ray, inv, &mut stack);
        let mut tests = 0u64;
        while let Some((_, n)) = stack.pop() {
            c.visit();
            let node = self.nodes[n as usize];
            if node.count == INTERIOR {
                self.push_children(&node, ray, inv, ray.t_max, &mut stack);
                continue;
            }
            let list = &self.refs[node.first as usize..(node.first + node.count) as usize];
            for (k, &i) in list.iter().enumerate() {
                tests += 1;
                if self.primitives[i as usize].occludes(ray, &tri) {
                    c.tests(tests);
                    if k + 1 < list.len() || !stack.is_empty() {
                        c.early();
                    }
                    return true;
                }
            }
        }
        c.tests(tests);
        false
    }

    #[inline]
    fn push_root(&self, ray: &Ray, inv: Vec3, stack: &mut Stack) {
        if let Some((t_in, _)) = self.nodes[0]
            .aabb
            .intersect_inv(ray.origin, inv, ray.t_min, ray.t_max)
        {
            stack.push(t_in, 0);
        }
    }

    /// Pushes the non-empty children of `node` that the ray enters before `t_max`, farthest
    /// first, so that the nearest is popped first.
    #[inline]
    fn push_children(&self, node: &Node, ray: &Ray, inv: Vec3, t_max: f32, stack: &mut Stack) {
        let mut hit = [(0.0f32, 0u32); 8];
        let mut k = 0;
        for ch in node.first..node.first + 8 {
            let child = &self.nodes[ch as usize];
            if child.count == 0 {
                continue;
            }
            if let Some((t_in, _)) = child.aabb.intersect_inv(ray.origin, inv, ray.t_min, t_max) {
                // Insertion sort, descending in t_in.
                let mut j = k;
                while j > 0 && hit[j - 1].0 < t_in {
                    hit[j] = hit[j - 1];
                    j -= 1;
                }
                hit[j] = (t_in, ch);
                k += 1;
            }
        }
        for &(t_in, ch) in &hit[..k] {
            stack.push(t_in, ch);
        }
    }
}

impl Intersect for Octree {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.closest(ray, &mut NoCount)
    }

    fn occluded(&self, ray: &Ray) -> bool {
        self.any(ray, &mut NoCount)
    }

    fn intersect_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> Option<Hit> {
        stats.rays += 1;
        self.closest(ray, stats)
    }

    fn occluded_counted(&self, ray: &Ray, stats: &mut TraversalStats) -> bool {
        stats.shadow_rays += 1;
        self.any(ray, stats)
    }
}

/// The traversal stack: `(t_in, node)` pairs, no allocation.
struct Stack {
    items: [(f32, u32); STACK],
    len: usize,
}

impl Stack {
    #[inline]
    fn new() -> Self {
        Self {
            items: [(0.0, 0); STACK],
            len: 0,
        }
    }
    #[inline]
    fn push(&mut self, t: f32, n: u32) {
        self.items[self.len] = (t, n);
        self.len += 1;
    }
    #[inline]
    fn pop(&mut self) -> Option<(f32, u32)> {
        self.len = self.len.checked_sub(1)?;
        Some(self.items[self.len])
    }
    #[inline]
    fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// The root cell: `bounds` made cubic about its centre and enlarged by 2⁻⁸ of its edge, and
/// whether it can be split (its corners and edge are finite).
fn root_cube(bounds: Aabb) -> (Aabb, bool) {
    if bounds.is_empty() {
        return (Aabb::new(Vec3::ZERO, Vec3::ZERO), false);
    }
    let (lo, hi) = (bounds.min.as_dvec3(), bounds.max.as_dvec3());
    let c = 0.5 * (lo + hi);
    let half = 0.5 * (hi - lo).max_element() * (1.0 + 2f64.powi(-8)) + f64::MIN_POSITIVE;
    let cube = Aabb::new(
        (c - half).as_vec3().min(bounds.min),
        (c + half).as_vec3().max(bounds.max),
    );
    let ok = cube.min.is_finite() && cube.max.is_finite() && (cube.max - cube.min).is_finite();
    if ok { (cube, true) } else { (bounds, false) }
}

struct Builder<'a> {
    primitives: &'a [Primitive],
    nodes: Vec<Node>,
    refs: Vec<u32>,
    margin: f64,
    max_depth: u32,
    max_leaf: usize,
    depth: u32,
}

impl Builder<'_> {
    fn build(&mut self, node: usize, ids: Vec<u32>, depth: u32) {
        self.depth = self.depth.max(depth);
        let aabb = self.nodes[node].aabb;
        if ids.len() <= self.max_leaf || depth >= self.max_depth {
            return self.leaf(node, &ids);
        }
        let (lo, hi) = (aabb.min, aabb.max);
        let c = lo + 0.5 * (hi - lo);
        let children: [Aabb; 8] = std::array::from_fn(|j| {
            let upper = glam::BVec3::new(j & 1 != 0, j & 2 != 0, j & 4 != 0);
            Aabb::new(Vec3::select(upper, c, lo), Vec3::select(upper, hi, c))
        });
        let lists: [Vec<u32>; 8] = std::array::from_fn(|j| {
            let (c, h) = center_half(&children[j], self.margin);
            ids.iter()
                .copied()
                .filter(|&i| overlaps(&self.primitives[i as usize], c, h))
                .collect()
        });
        // No child is smaller than the cell while the split at least doubles the references:
        // coplanar or crossing primitives, which would otherwise be split to the depth limit
        // along their common plane or line.
        let largest = lists.iter().map(Vec::len).max().unwrap_or(0);
        let refs: usize = lists.iter().map(Vec::len).sum();
        if largest == ids.len() && refs >= 2 * ids.len() {
            return self.leaf(node, &ids);
        }
        drop(ids);
        let first = self.nodes.len();
        self.nodes.extend(children.iter().map(|&aabb| Node {
            aabb,
            first: 0,
            count: 0,
        }));
        self.nodes[node] = Node {
            aabb,
            first: first as u32,
            count: INTERIOR,
        };
        for (j, list) in lists.into_iter().enumerate() {
            if !list.is_empty() {
                self.build(first + j, list, depth + 1);
            }
        }
    }

    fn leaf(&mut self, node: usize, ids: &[u32]) {
        self.nodes[node].first = self.refs.len() as u32;
        self.nodes[node].count = ids.len() as u32;
        self.refs.extend_from_slice(ids);
    }
}

/// The centre and half-extent of `b` grown by `margin`, in f64.
fn center_half(b: &Aabb, margin: f64) -> (DVec3, DVec3) {
    let (lo, hi) = (b.min.as_dvec3(), b.max.as_dvec3());
    (0.5 * (lo + hi), 0.5 * (hi - lo) + margin)
}

/// Whether `p` may overlap the box of centre `c` and half-extent `h` (f64, conservative).
fn overlaps(p: &Primitive, c: DVec3, h: DVec3) -> bool {
    let b = p.aabb();
    let (lo, hi) = (b.min.as_dvec3(), b.max.as_dvec3());
    if (lo - c).cmpgt(h).any() || (c - hi).cmpgt(h).any() {
        return false;
    }
    match p {
        Primitive::Triangle(t) => {
            triangle_box([t.v0.as_dvec3(), t.v1.as_dvec3(), t.v2.as_dvec3()], c, h)
        }
        Primitive::Quad(q) => {
            let [a, b, cc, d] = q.corners().map(|v| v.as_dvec3());
            triangle_box([a, b, cc], c, h) || triangle_box([a, cc, d], c, h)
        }
        Primitive::Sphere(s) => {
            let d = s.center.as_dvec3() - c;
            let near = (d.abs() - h).max(DVec3::ZERO).length();
            let far = (d.abs() + h).length();
            let r = f64::from(s.radius);
            near <= r && far >= r
        }
        Primitive::Disk(dk) => {
            let n = dk.normal.as_dvec3();
            let d = dk.center.as_dvec3() - c;
            let near = (d.abs() - h).max(DVec3::ZERO).length();
            n.dot(d).abs() <= h.dot(n.abs()) && near <= f64::from(dk.radius)
        }
    }
}

/// Akenine-Möller's triangle–box overlap test: no separating axis among the box normals, the
/// triangle normal and the nine cross products of box axes with triangle edges.
fn triangle_box(v: [DVec3; 3], c: DVec3, h: DVec3) -> bool {
    let [a, b, cc] = v.map(|p| p - c);
    let separated = |axis: DVec3| {
        let (pa, pb, pc) = (axis.dot(a), axis.dot(b), axis.dot(cc));
        let r = h.dot(axis.abs());
        pa.min(pb).min(pc) > r || pa.max(pb).max(pc) < -r
    };
    let edges = [b - a, cc - b, a - cc];
    for e in edges {
        for axis in [DVec3::X, DVec3::Y, DVec3::Z] {
            if separated(axis.cross(e)) {
                return false;
            }
        }
    }
    !separated(edges[0].cross(edges[1]))
}
