//! The final gather at the display vertices: each vertex's radiosity from its leaf's links by
//! point form factors, the direct light and partly occluded links by shadow rays from it.

use glam::{Vec2, Vec3};
use strahl_geometry::{Intersect, Ray};
use strahl_sampling::Pcg32;
use strahl_sampling::hash::hash4;

use super::element::{Element, NONE, Tree};
use super::gather::Flat;
use super::refine::estimate;
use crate::mesh::PatchMesh;
use crate::raycast::PolygonSampler;

/// Up to this many emitting input polygons, the direct light at a vertex is gathered from each
/// of them whole; with more, from the leaf's links to emitters.
pub(super) const MAX_EMITTERS: usize = 16;

/// What the final gather reads.
pub(super) struct Gather<'a> {
    pub(super) trees: &'a [Tree],
    pub(super) flat: &'a Flat,
    pub(super) geometry: &'a dyn Intersect,
    /// Shadow rays per side from a vertex to each emitter and to the source of each partly
    /// occluded link.
    pub(super) rays: u32,
    pub(super) seed: u64,
}

/// Per vertex of `mesh` (the display mesh, `leaf_of` its patches' leaf numbers): the radiosity
/// `E + ρ (H_direct + H_indirect)` and the indirect irradiance `H_indirect`.
pub(super) fn vertices(g: &Gather<'_>, mesh: &PatchMesh, leaf_of: &[u32]) -> Vec<(Vec3, Vec3)> {
    let mut owner = vec![NONE; mesh.positions.len()];
    for (p, &leaf) in mesh.patches.iter().zip(leaf_of) {
        let n = if p.quad { 4 } else { 3 };
        for &c in &p.corners[..n] {
            if owner[c as usize] == NONE {
                owner[c as usize] = leaf;
            }
        }
    }
    let elements: Vec<(&Element, u32)> = g
        .trees
        .iter()
        .enumerate()
        .flat_map(|(t, tree)| tree.elements.iter().map(move |e| (e, t as u32)))
        .collect();
    let emitters: Vec<u32> = (0..g.trees.len() as u32)
        .filter(|&t| g.trees[t as usize].emission.max_element() > 0.0)
        .collect();
    let one = |v: usize| {
        let k = owner[v];
        if k == NONE {
            return (Vec3::ZERO, Vec3::ZERO);
        }
        point(
            g,
            &elements,
            &emitters,
            k as usize,
            mesh.positions[v],
            v as u64,
        )
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        (0..mesh.positions.len()).into_par_iter().map(one).collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        (0..mesh.positions.len()).map(one).collect()
    }
}

/// The radiosity and indirect irradiance at `at` on leaf number `k`.
fn point(
    g: &Gather<'_>,
    elements: &[(&Element, u32)],
    emitters: &[u32],
    k: usize,
    at: Vec3,
    id: u64,
) -> (Vec3, Vec3) {
    let flat = g.flat;
    let e = flat.leaves[k] as usize;
    let (element, t) = elements[e];
    let tree = &g.trees[t as usize];
    let (b, emission, rho) = (flat.radiosity[e], flat.emission[e], flat.reflectance[e]);
    let range = flat.start[k] as usize..flat.start[k + 1] as usize;
    if range.is_empty() && emission == Vec3::ZERO {
        // Covered: nothing reaches it.
        return (b, Vec3::ZERO);
    }
    // Just inside the leaf, off edges that other polygons stand on.
    let p = at + 1e-3 * (element.centre - at);
    let n = tree.normal;
    let reflected = |s: usize| flat.radiosity[s] - flat.emission[s];
    // Each link's point factor, divided among the source's children by the link's weights.
    let (mut indirect, mut direct) = (Vec3::ZERO, Vec3::ZERO);
    let links_direct = emitters.len() > MAX_EMITTERS;
    for ((&s, w), &v) in flat.source[range.clone()]
        .iter()
        .zip(&flat.weights[range.clone()])
        .zip(&flat.visible[range])
    {
        let s = s as usize;
        let c = flat.children[s];
        let b = if w[0] >= 0.0 && c != NONE {
            (0..4)
                .map(|j| w[j] * reflected((c + j as u32) as usize))
                .sum()
        } else {
            reflected(s)
        };
        let (source, st) = elements[s];
        let f = factor(p, n, source);
        if f <= 0.0 {
            continue;
        }
        // A partly occluded link's visibility, recast from `p`.
        let seen = if v < 1.0 {
            let seed = hash4(g.seed, id, s as u64, 0x7076_6973);
            visible(g, p, n, source, g.trees[st as usize].normal, seed)
        } else {
            1.0
        };
        indirect += seen * f * b;
        if links_direct {
            direct += seen * f * flat.emission[s];
        }
    }
    for &s in emitters.iter().filter(|_| !links_direct) {
        if s == t {
            continue;
        }
        let source = &g.trees[s as usize];
        let root = &source.elements[0];
        let f = factor(p, n, root);
        if f > 0.0 {
            let seed = hash4(g.seed, id, u64::from(s), 0x6761_7468);
            direct += f * visible(g, p, n, root, source.normal, seed) * source.emission;
        }
    }
    (emission + rho * (direct + indirect), indirect)
}

/// The unoccluded point factor from `p` (normal `n`) to `element` (0 where undefined).
fn factor(p: Vec3, n: Vec3, element: &Element) -> f32 {
    let f = estimate(p, n, element.polygon());
    if f.is_finite() { f.max(0.0) } else { 0.0 }
}

/// The visible share of the point factor from `p` to `source`: `k²` stratified shadow rays,
/// each weighted by its kernel `cos θ cos θ' / r²`.
fn visible(g: &Gather<'_>, p: Vec3, n: Vec3, source: &Element, sn: Vec3, seed: u64) -> f32 {
    let sampler = PolygonSampler::new(source.verts, source.quad);
    let k = g.rays.max(1);
    let mut rng = Pcg32::new(seed, 0x5eed);
    let (mut open, mut all) = (0.0_f32, 0.0_f32);
    for c in 0..k * k {
        let u = Vec2::new(
            ((c % k) as f32 + rng.next_f32()) / k as f32,
            ((c / k) as f32 + rng.next_f32()) / k as f32,
        );
        let q = sampler.point(u);
        let d = q - p;
        let r2 = d.length_squared();
        let w = n.dot(d) * sn.dot(-d) / (r2 * r2);
        if w.is_nan() || w <= 0.0 {
            continue;
        }
        all += w;
        if !g.geometry.occluded(&Ray::spawn_between(p, n, q, sn)) {
            open += w;
        }
    }
    if all > 0.0 { open / all } else { 0.0 }
}
