//! The solve over the links: Gauss–Seidel gathering at the leaves, pull between levels.

use std::time::Instant;

use glam::{DVec3, Vec3};

use super::element::{NONE, Tree};
use crate::solve::{Iteration, Settings};

/// Every tree's elements in one numbering (tree by tree, parents before children), the
/// leaves' links as compressed rows.
pub(super) struct Flat {
    pub(super) offsets: Vec<u32>,
    pub(super) parent: Vec<u32>,
    pub(super) children: Vec<u32>,
    pub(super) area: Vec<f32>,
    pub(super) reflectance: Vec<Vec3>,
    pub(super) emission: Vec<Vec3>,
    pub(super) radiosity: Vec<Vec3>,
    pub(super) leaves: Vec<u32>,
    /// Leaf `k`'s links are `start[k]..start[k + 1]`.
    pub(super) start: Vec<u32>,
    pub(super) source: Vec<u32>,
    pub(super) f: Vec<f32>,
    /// Per link, the source's children's shares (negative: the source's mean).
    pub(super) weights: Vec<[f32; 4]>,
    /// Per link, the visible fraction its factor includes.
    pub(super) visible: Vec<f32>,
}

impl Flat {
    pub(super) fn new(trees: &[Tree]) -> Self {
        let mut offsets = Vec::with_capacity(trees.len() + 1);
        let mut n = 0_u32;
        for t in trees {
            offsets.push(n);
            n += t.elements.len() as u32;
        }
        offsets.push(n);
        let mut flat = Self {
            parent: Vec::with_capacity(n as usize),
            children: Vec::with_capacity(n as usize),
            area: Vec::with_capacity(n as usize),
            reflectance: Vec::with_capacity(n as usize),
            emission: Vec::with_capacity(n as usize),
            radiosity: Vec::with_capacity(n as usize),
            leaves: Vec::new(),
            start: vec![0],
            source: Vec::new(),
            f: Vec::new(),
            weights: Vec::new(),
            visible: Vec::new(),
            offsets,
        };
        for (t, tree) in trees.iter().enumerate() {
            let o = flat.offsets[t];
            let shift = |e: u32| if e == NONE { NONE } else { o + e };
            for (e, el) in tree.elements.iter().enumerate() {
                flat.parent.push(shift(el.parent));
                flat.children.push(shift(el.children));
                flat.area.push(el.area);
                flat.reflectance.push(tree.reflectance);
                flat.emission.push(tree.emission);
                flat.radiosity.push(tree.radiosity[e]);
                if el.is_leaf() {
                    flat.leaves.push(o + e as u32);
                    for l in &tree.links[e] {
                        flat.source
                            .push(flat.offsets[l.source.tree as usize] + l.source.element);
                        flat.f.push(l.f);
                        flat.weights.push(l.weights);
                        flat.visible.push(l.visible);
                    }
                    flat.start.push(flat.source.len() as u32);
                }
            }
        }
        flat
    }

    /// Irradiance gathered by leaf number `k` from `b`, and that of reflected light only
    /// (`b − E` of each source).
    pub(super) fn gathered(&self, k: usize, b: &[Vec3]) -> (Vec3, Vec3) {
        let range = self.start[k] as usize..self.start[k + 1] as usize;
        let (mut h, mut reflected) = (DVec3::ZERO, DVec3::ZERO);
        for ((&s, &f), w) in self.source[range.clone()]
            .iter()
            .zip(&self.f[range.clone()])
            .zip(&self.weights[range])
        {
            let c = self.children[s as usize];
            let bs: DVec3 = if w[0] >= 0.0 && c != NONE {
                (0..4)
                    .map(|k| f64::from(w[k]) * b[(c + k as u32) as usize].as_dvec3())
                    .sum()
            } else {
                b[s as usize].as_dvec3()
            };
            let es = self.emission[s as usize].as_dvec3();
            h += f64::from(f) * bs;
            reflected += f64::from(f) * (bs - es);
        }
        (h.as_vec3(), reflected.as_vec3())
    }

    /// Each parent's radiosity as its children's area-weighted mean, from the leaves up.
    pub(super) fn pull(&mut self) {
        for e in (0..self.parent.len()).rev() {
            let c = self.children[e];
            if c == NONE {
                continue;
            }
            let (mut sum, mut area) = (DVec3::ZERO, 0.0_f64);
            for k in c..c + 4 {
                let a = f64::from(self.area[k as usize]);
                sum += a * self.radiosity[k as usize].as_dvec3();
                area += a;
            }
            self.radiosity[e] = if area > 0.0 {
                (sum / area).as_vec3()
            } else {
                Vec3::ZERO
            };
        }
    }

    /// `Σ A ‖B − E − ρ H‖₁ / Σ A ‖E‖₁` over the leaves (0 when nothing emits).
    pub(super) fn residual(&self) -> f32 {
        let (mut r, mut power) = (0.0_f64, 0.0_f64);
        for (k, &e) in self.leaves.iter().enumerate() {
            let e = e as usize;
            let (h, _) = self.gathered(k, &self.radiosity);
            let a = f64::from(self.area[e]);
            let d = self.radiosity[e] - self.emission[e] - self.reflectance[e] * h;
            r += a * f64::from(d.abs().element_sum());
            power += a * f64::from(self.emission[e].element_sum());
        }
        if power > 0.0 { (r / power) as f32 } else { 0.0 }
    }

    /// Gauss–Seidel sweeps over the leaves, each leaf's change pulled into its ancestors at
    /// once, until the residual is at most the tolerance or after `max_iterations` sweeps;
    /// iterations appended to `history` (numbered from its length, entries and seconds
    /// continuing from `entries` and `start`). Returns whether it converged.
    pub(super) fn solve(
        &mut self,
        settings: &Settings,
        history: &mut Vec<Iteration>,
        entries: &mut u64,
        start: Instant,
    ) -> bool {
        let record = |flat: &Self, history: &mut Vec<Iteration>, entries: u64| {
            let residual = flat.residual();
            history.push(Iteration {
                iteration: history.len() as u32,
                residual,
                unshot: residual,
                entries,
                seconds: start.elapsed().as_secs_f64(),
            });
            residual
        };
        let mut residual = record(self, history, *entries);
        for _ in 0..settings.max_iterations {
            if residual <= settings.tolerance {
                return true;
            }
            for k in 0..self.leaves.len() {
                let e = self.leaves[k] as usize;
                let (h, _) = self.gathered(k, &self.radiosity);
                let new = self.emission[e] + self.reflectance[e] * h;
                let change = new - self.radiosity[e];
                self.radiosity[e] = new;
                let (mut child, mut p) = (e, self.parent[e]);
                let mut weight = 1.0_f32;
                while p != NONE {
                    let ratio = self.area[child] / self.area[p as usize].max(f32::MIN_POSITIVE);
                    weight *= ratio;
                    self.radiosity[p as usize] += weight * change;
                    child = p as usize;
                    p = self.parent[child];
                }
            }
            *entries += self.f.len() as u64;
            self.pull();
            residual = record(self, history, *entries);
            if !residual.is_finite() {
                return false;
            }
        }
        residual <= settings.tolerance
    }

    /// Writes the radiosities back into the trees.
    pub(super) fn store(&self, trees: &mut [Tree]) {
        for (t, tree) in trees.iter_mut().enumerate() {
            let o = self.offsets[t] as usize;
            tree.radiosity
                .copy_from_slice(&self.radiosity[o..o + tree.elements.len()]);
        }
    }

    /// Per element, how far its leaves' radiosities lie from its own (the largest channel
    /// difference; 0 for a leaf): what using the element as a source can be off by.
    pub(super) fn spreads(&self, trees: &[Tree]) -> Vec<Vec<f32>> {
        let n = self.parent.len();
        let (mut lo, mut hi) = (self.radiosity.clone(), self.radiosity.clone());
        for e in (0..n).rev() {
            let c = self.children[e];
            if c != NONE {
                for k in c..c + 4 {
                    lo[e] = lo[e].min(lo[k as usize]);
                    hi[e] = hi[e].max(hi[k as usize]);
                }
            }
        }
        trees
            .iter()
            .enumerate()
            .map(|(t, tree)| {
                let o = self.offsets[t] as usize;
                (o..o + tree.elements.len())
                    .map(|e| {
                        let b = self.radiosity[e];
                        (hi[e] - b).max(b - lo[e]).max_element()
                    })
                    .collect()
            })
            .collect()
    }
}
