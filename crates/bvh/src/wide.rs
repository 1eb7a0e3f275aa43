//! strahl's 8-wide node layout, its conversion from obvhs's binary tree and the scalar kernels
//! (the design is in `crate::bvh`; the traversal loop is in `traverse.rs`).

use obvhs::bvh2::Bvh2;
use strahl_geometry::{Primitive, Ray, WatertightRay, gamma};

/// Children per node.
pub(crate) const WIDTH: usize = 8;
/// Triangles per leaf block.
pub(crate) const LANES: usize = 4;

/// A child code with this bit is a leaf: its low bits index its first block.
const LEAF: u32 = 1 << 31;
/// Bits 27..31 of a leaf's code hold its number of blocks minus one.
const BLOCKS_SHIFT: u32 = 27;
const INDEX: u32 = (1 << BLOCKS_SHIFT) - 1;

/// Eight child boxes in structure-of-arrays form, and the children's codes.
#[derive(Clone, Debug)]
#[repr(C, align(64))]
pub(crate) struct Node {
    /// Per axis and lane: `[min, max]`. Unused lanes hold an empty box (min +∞, max −∞)
    /// that no ray enters.
    pub(crate) planes: [[[f32; WIDTH]; 2]; 3],
    /// Inner child: its node index; leaf: [`LEAF`], the block count and the first block.
    pub(crate) child: [u32; WIDTH],
}

impl Node {
    const EMPTY: Self = Self {
        planes: [[[f32::INFINITY; WIDTH], [f32::NEG_INFINITY; WIDTH]]; 3],
        child: [u32::MAX; WIDTH],
    };
}

/// Up to four primitives of a leaf, consecutive in leaf order; their triangles' vertices in
/// structure-of-arrays form.
#[derive(Clone, Debug)]
#[repr(C, align(64))]
pub(crate) struct Block {
    /// Per lane: `[v0.x, v0.y, v0.z, v1.x, …, v2.z]`; NaN in lanes without a triangle.
    pub(crate) v: [[f32; LANES]; 9],
    /// The caller's index of each primitive.
    pub(crate) id: [u32; LANES],
    /// The first primitive's leaf-order index.
    pub(crate) first: u32,
    /// The number of primitives, 1 to [`LANES`].
    pub(crate) count: u32,
    /// Whether all are static triangles, so that the lane-parallel test applies.
    pub(crate) triangles: bool,
}

/// A binary node as the conversion reads it.
struct Flat {
    /// `[min, max]` per axis, as the nodes store them.
    aabb: [f32; 6],
    /// Half the surface area; −1 for a leaf.
    area: f32,
    /// Inner node: the children's indices.
    children: [u32; 2],
    /// Leaf: its first primitive (leaf order) and their number.
    prims: [u32; 2],
    /// The number of leaves below.
    leaves: u32,
}

/// The wide tree: node 0 is the root; empty when the tree holds no primitive.
#[derive(Clone, Debug, Default)]
pub(crate) struct Wide {
    pub(crate) nodes: Vec<Node>,
    pub(crate) blocks: Vec<Block>,
    /// Whether the traversal prefetches children: only for trees larger than a core's
    /// cache ([`PREFETCH_BYTES`]), where it overlaps their misses; a tree in cache is slowed
    /// by the extra instructions.
    pub(crate) prefetch: bool,
}

/// Trees above this size (a typical L2 cache) are traversed with prefetching.
const PREFETCH_BYTES: usize = 1 << 20;

impl Wide {
    /// Converts `bvh2` (leaves of at most 64 primitives) into 8-wide nodes: each node takes
    /// the binary nodes below it, opening the one of largest surface area until it has eight
    /// children. `primitives` are in leaf order; nothing is tested lane-parallel if `moving`.
    ///
    /// # Panics
    /// If a leaf holds more than 64 primitives or there are more than 2²⁷ blocks.
    ///
    /// Returns the tree and the binary tree's depth.
    pub(crate) fn new(
        bvh2: &Bvh2,
        primitives: &[Primitive],
        ids: &[u32],
        moving: bool,
    ) -> (Self, usize) {
        let mut wide = Self::default();
        if bvh2.nodes.is_empty() {
            return (wide, 0);
        }
        // The binary nodes copied in depth-first order (reinsertion scatters them; the passes
        // below then read them nearly in order): box, children or primitives, and the number
        // of leaves below, summed children before parents.
        let mut flat: Vec<Flat> = Vec::with_capacity(bvh2.nodes.len());
        let mut depth = 0;
        let mut todo = vec![(0usize, u32::MAX, 0usize)];
        while let Some((n, parent, d)) = todo.pop() {
            let node = &bvh2.nodes[n];
            let at = flat.len() as u32;
            if let Some(p) = flat.get_mut(parent as usize) {
                if p.children[0] == u32::MAX {
                    p.children[0] = at;
                } else {
                    p.children[1] = at;
                }
            }
            depth = depth.max(d);
            let leaf = node.is_leaf();
            let e = node.aabb().diagonal();
            flat.push(Flat {
                aabb: {
                    let b = node.aabb();
                    [b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z]
                },
                area: if leaf {
                    -1.0
                } else {
                    e.x * e.y + e.y * e.z + e.z * e.x
                },
                children: [u32::MAX; 2],
                prims: [node.first_index, node.prim_count],
                leaves: 1,
            });
            if !leaf {
                let c = node.first_index as usize;
                // The first child is visited (and numbered) first.
                todo.extend([(c + 1, at, d + 1), (c, at, d + 1)]);
            }
        }
        let mut blocks = 0;
        for n in (0..flat.len()).rev() {
            if flat[n].area >= 0.0 {
                let [a, b] = flat[n].children;
                flat[n].leaves = flat[a as usize].leaves + flat[b as usize].leaves;
            } else {
                blocks += (flat[n].prims[1] as usize).div_ceil(LANES);
            }
        }
        // Reserved once: growing them would copy them several times over.
        wide.blocks.reserve_exact(blocks);
        wide.nodes.reserve(flat[0].leaves as usize / 4 + 1);
        // A lane being filled: the node, its surface area (−1 for a leaf, which cannot be
        // opened) and its leaves.
        let lane = |n: usize| (n, flat[n].area, flat[n].leaves as usize);
        wide.nodes.push(Node::EMPTY);
        let mut todo = vec![(0usize, 0usize)];
        while let Some((src, dst)) = todo.pop() {
            let mut lanes = [(0usize, 0.0f32, 0usize); WIDTH];
            let mut len = 1;
            lanes[0] = lane(src);
            if lanes[0].1 >= 0.0 {
                let [c0, c1] = flat[src].children.map(|c| c as usize);
                lanes[..2].copy_from_slice(&[lane(c0), lane(c1)]);
                len = 2;
                while len < WIDTH {
                    // A subtree whose leaves all fit into the free lanes is opened first (it
                    // would otherwise become a node of few children); else the largest box.
                    let free = WIDTH - len + 1;
                    let (mut fits, mut largest) = (None, None);
                    for (i, &(_, area, leaves)) in lanes[..len].iter().enumerate() {
                        if area < 0.0 {
                            continue;
                        }
                        let better = |k: Option<usize>| k.is_none_or(|k| area > lanes[k].1);
                        if leaves <= free && better(fits) {
                            fits = Some(i);
                        }
                        if better(largest) {
                            largest = Some(i);
                        }
                    }
                    let Some(i) = fits.or(largest) else { break };
                    let [c0, c1] = flat[lanes[i].0].children.map(|c| c as usize);
                    lanes[i] = lane(c0);
                    lanes[len] = lane(c1);
                    len += 1;
                }
            }
            let mut node = Node::EMPTY;
            for (lane, &(n, area, _)) in lanes[..len].iter().enumerate() {
                let b = flat[n].aabb;
                for a in 0..3 {
                    node.planes[a][0][lane] = b[a];
                    node.planes[a][1][lane] = b[a + 3];
                }
                node.child[lane] = if area < 0.0 {
                    let [first, count] = flat[n].prims;
                    wide.leaf(first, count, primitives, ids, moving)
                } else {
                    wide.nodes.push(Node::EMPTY);
                    todo.push((n, wide.nodes.len() - 1));
                    (wide.nodes.len() - 1) as u32
                };
            }
            wide.nodes[dst] = node;
        }
        let bytes =
            std::mem::size_of_val(&wide.nodes[..]) + std::mem::size_of_val(&wide.blocks[..]);
        wide.prefetch = bytes > PREFETCH_BYTES;
        (wide, depth)
    }

    /// The blocks of one leaf; returns its child code.
    fn leaf(
        &mut self,
        first: u32,
        count: u32,
        primitives: &[Primitive],
        ids: &[u32],
        moving: bool,
    ) -> u32 {
        let start = self.blocks.len();
        for at in (first..first + count).step_by(LANES) {
            let n = (first + count - at).min(LANES as u32);
            let mut block = Block {
                v: [[f32::NAN; LANES]; 9],
                id: [u32::MAX; LANES],
                first: at,
                count: n,
                triangles: !moving,
            };
            for lane in 0..n as usize {
                block.id[lane] = ids[at as usize + lane];
                match &primitives[at as usize + lane] {
                    Primitive::Triangle(t) => {
                        for (k, v) in [t.v0, t.v1, t.v2].into_iter().enumerate() {
                            for a in 0..3 {
                                block.v[3 * k + a][lane] = v[a];
                            }
                        }
                    }
                    _ => block.triangles = false,
                }
            }
            self.blocks.push(block);
        }
        let blocks = (self.blocks.len() - start) as u32;
        assert!(blocks <= 16, "a leaf of {count} primitives (at most 64)");
        assert!(start <= INDEX as usize, "more than 2²⁷ leaf blocks");
        LEAF | ((blocks - 1) << BLOCKS_SHIFT) | start as u32
    }
}

/// A ray prepared for the node test: `t = (plane − o) / d` per axis as `(plane − o) · (1/d)`,
/// the near plane chosen by the sign bit of `d` (so −0.0 agrees with its reciprocal −∞).
///
/// Exit distances use the reciprocal widened once per ray, `(1/d)(1 + 2γ₄)` (Ize 2013,
/// "Robust BVH Ray Traversal": one multiplication per plane). With unit roundoff ε, an
/// entry distance is at most `(1 + ε)³` times its exact value and an exit distance at least
/// `(1 − ε)⁴(1 + 2γ₄)` ≥ `(1 + ε)³` times its own, so a ray that meets a box is never found
/// to miss it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NodeRay {
    pub(crate) origin: [f32; 3],
    pub(crate) inv: [f32; 3],
    /// `inv · (1 + 2γ₄)`, for the exit distances.
    pub(crate) inv_far: [f32; 3],
    /// Per axis, which plane of [`Node::planes`] is entered (0: min, 1: max); the other is
    /// left.
    pub(crate) near: [usize; 3],
    pub(crate) t_min: f32,
}

impl NodeRay {
    #[inline(always)]
    pub(crate) fn new(ray: &Ray) -> Self {
        let mut r = Self {
            origin: ray.origin.to_array(),
            inv: [0.0; 3],
            inv_far: [0.0; 3],
            near: [0; 3],
            t_min: ray.t_min,
        };
        // One vector division (per lane exactly `1.0 / d[a]`).
        let inv = glam::Vec3A::ONE / glam::Vec3A::from(ray.direction);
        r.inv = inv.to_array();
        r.inv_far = (inv * (1.0 + 2.0 * gamma(4))).to_array();
        for a in 0..3 {
            r.near[a] = usize::from(ray.direction[a].is_sign_negative());
        }
        r
    }
}

/// A ray prepared for the watertight test, from its `WatertightRay`: `k = [k_x, k_y, k_z]`
/// and `s = [S_x, S_y, S_z]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LeafRay {
    pub(crate) origin: [f32; 3],
    pub(crate) k: [usize; 3],
    pub(crate) s: [f32; 3],
    pub(crate) t_min: f32,
}

impl LeafRay {
    #[inline(always)]
    pub(crate) fn new(ray: &Ray, prepared: &WatertightRay) -> Self {
        Self {
            origin: ray.origin.to_array(),
            k: prepared.axes(),
            s: prepared.coefficients().to_array(),
            t_min: ray.t_min,
        }
    }
}

/// What a block test leaves for the in-order commit of its candidates.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct LaneHits {
    pub(crate) t: [f32; LANES],
    /// `T · sign(det)` and `|det|`, for the exact interval test `T·sign < t_max·|det|`.
    pub(crate) t_signed: [f32; LANES],
    pub(crate) det_abs: [f32; LANES],
    /// The barycentrics `(V, W) / det`.
    pub(crate) b1: [f32; LANES],
    pub(crate) b2: [f32; LANES],
}

/// The node and leaf tests. Every implementation gives bit-identical results (tested).
pub(crate) trait Kernel: Copy {
    /// The mask of lanes whose box the ray enters within `(t_min, t_max)`, and the entry
    /// distances in `dist`.
    fn node(self, node: &Node, ray: &NodeRay, t_max: f32, dist: &mut [f32; WIDTH]) -> u32;
    /// The mask of the block's triangles hit within `(t_min, t_max)`, their data in `out`.
    fn block(self, block: &Block, ray: &LeafRay, t_max: f32, out: &mut LaneHits) -> u32;
    /// Asks for the memory of a child soon to be visited (no effect on results).
    #[inline(always)]
    fn prefetch(self, _wide: &Wide, _code: u32) {}
}

/// `maxps`/`minps` of SSE and AVX: the second operand unless the first is greater (less), so
/// a NaN distance (a ray in a slab's plane, 0 · ∞) never tightens the interval.
#[inline(always)]
fn max_ps(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

#[inline(always)]
fn min_ps(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// The edge functions in f64, for a lane where one rounded to exactly zero (Woop et al.).
#[inline]
pub(crate) fn edges_f64(p: [f32; 6]) -> [f32; 3] {
    let [ax, ay, bx, by, cx, cy] = p.map(f64::from);
    [
        (cx * by - cy * bx) as f32,
        (ax * cy - ay * cx) as f32,
        (bx * ay - by * ax) as f32,
    ]
}

/// The kernels in plain Rust, lane by lane: the reference the SIMD kernels are tested against,
/// and what CPUs without them run (the compiler vectorises the node test for the baseline).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scalar;

impl Kernel for Scalar {
    #[inline(always)]
    fn node(self, node: &Node, r: &NodeRay, t_max: f32, dist: &mut [f32; WIDTH]) -> u32 {
        let mut mask = 0;
        #[allow(clippy::needless_range_loop)] // `lane` indexes the planes too
        for lane in 0..WIDTH {
            let mut near = r.t_min;
            let mut far = t_max;
            for a in 0..3 {
                let side = r.near[a] & 1;
                let tn = (node.planes[a][side][lane] - r.origin[a]) * r.inv[a];
                let tf = (node.planes[a][side ^ 1][lane] - r.origin[a]) * r.inv_far[a];
                near = max_ps(tn, near);
                far = min_ps(tf, far);
            }
            dist[lane] = near;
            mask |= u32::from(near <= far) << lane;
        }
        mask
    }

    #[inline(always)]
    fn block(self, b: &Block, r: &LeafRay, t_max: f32, out: &mut LaneHits) -> u32 {
        let [kx, ky, kz] = r.k;
        let [sx, sy, sz] = r.s;
        let mut mask = 0;
        for i in 0..b.count as usize {
            let rel = |v: usize, k: usize| b.v[3 * v + k][i] - r.origin[k];
            let (az, bz, cz) = (rel(0, kz), rel(1, kz), rel(2, kz));
            let (ax, ay) = (rel(0, kx) - sx * az, rel(0, ky) - sy * az);
            let (bx, by) = (rel(1, kx) - sx * bz, rel(1, ky) - sy * bz);
            let (cx, cy) = (rel(2, kx) - sx * cz, rel(2, ky) - sy * cz);
            let (az, bz, cz) = (sz * az, sz * bz, sz * cz);
            let mut u = cx * by - cy * bx;
            let mut v = ax * cy - ay * cx;
            let mut w = bx * ay - by * ax;
            if u == 0.0 || v == 0.0 || w == 0.0 {
                [u, v, w] = edges_f64([ax, ay, bx, by, cx, cy]);
            }
            let outside = (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0);
            let det = u + v + w;
            let det_abs = det.abs();
            let t_scaled = u * az + v * bz + w * cz;
            let t_signed = t_scaled * det.signum();
            let inv_det = 1.0 / det;
            let t = t_scaled * inv_det;
            let hit = !outside
                && det != 0.0
                && det_abs < f32::INFINITY
                && t_signed > r.t_min * det_abs
                && t_signed < t_max * det_abs
                && t > r.t_min
                && t < t_max;
            out.t[i] = t;
            out.t_signed[i] = t_signed;
            out.det_abs[i] = det_abs;
            out.b1[i] = v * inv_det;
            out.b2[i] = w * inv_det;
            mask |= u32::from(hit) << i;
        }
        mask
    }
}

impl Wide {
    /// The blocks of a leaf's child code, or `None` for an inner node's.
    #[inline(always)]
    pub(crate) fn leaf_blocks(&self, code: u32) -> Option<&[Block]> {
        (code & LEAF != 0).then(|| {
            let first = (code & INDEX) as usize;
            let n = ((code & !LEAF) >> BLOCKS_SHIFT) as usize + 1;
            &self.blocks[first..first + n]
        })
    }

    /// The node or the first block a child code names.
    #[inline(always)]
    pub(crate) fn child(&self, code: u32) -> Result<&Node, &Block> {
        if code & LEAF == 0 {
            Ok(&self.nodes[code as usize])
        } else {
            Err(&self.blocks[(code & INDEX) as usize])
        }
    }
}

#[cfg(test)]
#[path = "wide_tests.rs"]
mod tests;
