//! The wide traversal's loop, shared by the scalar and the SIMD kernels: front to back, with a
//! stack on the machine stack that spills to the heap.

use strahl_geometry::Ray;

use crate::wide::{Block, Kernel, NodeRay, WIDTH, Wide};

/// Entries of the traversal stack kept on the machine stack; deeper trees spill to the heap.
const STACK: usize = 32;

/// What a traversal does at the leaves.
pub(crate) trait Leaves {
    /// Whether the nearest hit is wanted, so children are visited front to back; an
    /// occlusion query takes them in lane order and stops at the first blocker.
    const ORDERED: bool;
    /// The current end of the ray's interval.
    fn t_max(&self) -> f32;
    /// Tests a block; `false` stops the traversal.
    fn block<K: Kernel>(&mut self, kernel: K, block: &Block) -> bool;
}

struct Stack {
    small: [(u32, f32); STACK],
    len: usize,
    spill: Vec<(u32, f32)>,
}

impl Stack {
    #[inline(always)]
    fn push(&mut self, code: u32, t: f32) {
        if self.len < STACK {
            self.small[self.len] = (code, t);
        } else {
            self.spill.push((code, t));
        }
        self.len += 1;
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<(u32, f32)> {
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        if self.len < STACK {
            Some(self.small[self.len])
        } else {
            self.spill.pop()
        }
    }
}

/// Front-to-back traversal of `wide` with `kernel`: of the children a ray enters, the nearest
/// is visited next and the others are pushed farthest first; popped entries beyond the
/// current `t_max` are skipped. Returns the number of nodes visited.
#[inline(always)]
pub(crate) fn traverse<K: Kernel, L: Leaves>(
    kernel: K,
    wide: &Wide,
    ray: &Ray,
    leaves: &mut L,
) -> u64 {
    if wide.nodes.is_empty() {
        return 0;
    }
    let mut stack = Stack {
        small: [(0, 0.0); STACK],
        len: 0,
        spill: Vec::new(),
    };
    let r = NodeRay::new(ray);
    let mut visits = 0;
    let mut dist = [0.0f32; WIDTH];
    let mut code = 0u32;
    'outer: loop {
        'descend: {
            if let Some(blocks) = wide.leaf_blocks(code) {
                for block in blocks {
                    if !leaves.block(kernel, block) {
                        return visits;
                    }
                }
                break 'descend;
            }
            let node = &wide.nodes[code as usize];
            visits += 1;
            let mut mask = kernel.node(node, &r, leaves.t_max(), &mut dist);
            if mask == 0 {
                break 'descend;
            }
            // All children to visit are fetched at once, their cache misses overlapping.
            let mut fetch = if wide.prefetch && L::ORDERED { mask } else { 0 };
            while fetch != 0 {
                kernel.prefetch(wide, node.child[fetch.trailing_zeros() as usize]);
                fetch &= fetch - 1;
            }
            let i = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            if mask == 0 {
                code = node.child[i];
                continue 'outer;
            }
            if !L::ORDERED {
                while mask != 0 {
                    let k = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    stack.push(node.child[k], dist[k]);
                }
                code = node.child[i];
                continue 'outer;
            }
            let j = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            if mask == 0 {
                let (near, far) = if dist[j] < dist[i] { (j, i) } else { (i, j) };
                stack.push(node.child[far], dist[far]);
                code = node.child[near];
                continue 'outer;
            }
            // Three or more: sorted farthest first (insertion sort, stable in lane order).
            let mut hits = [(0u32, 0.0f32); WIDTH];
            hits[0] = (node.child[i], dist[i]);
            hits[1] = (node.child[j], dist[j]);
            let mut n = 2;
            while mask != 0 {
                let k = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                hits[n] = (node.child[k], dist[k]);
                n += 1;
            }
            for a in 1..n {
                let mut b = a;
                while b > 0 && hits[b - 1].1 < hits[b].1 {
                    hits.swap(b - 1, b);
                    b -= 1;
                }
            }
            for &(c, t) in &hits[..n - 1] {
                stack.push(c, t);
            }
            code = hits[n - 1].0;
            continue 'outer;
        }
        loop {
            match stack.pop() {
                None => return visits,
                Some((c, t)) if t <= leaves.t_max() => {
                    code = c;
                    break;
                }
                Some(_) => {}
            }
        }
    }
}
