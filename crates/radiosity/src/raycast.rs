//! Ray-cast form factors: Malley's method, cosine-distributed rays from stratified points of
//! the patch (as in Wallace, Elmquist and Haines 1989's ray-traced form factors, here
//! hemisphere to area).
//!
//! With `x` uniform on patch `i` and `ω` cosine-distributed about its normal, the first patch
//! hit from its front, `j(x, ω)`, has the probability
//!
//! ```text
//! P(j) = (1/Aᵢ) ∫_{Aᵢ} ∫_{Ω} V(x, ω, j) cos θ / π dω dA = Fᵢⱼ,
//! ```
//!
//! visibility included, so `F̂ᵢⱼ = nⱼ / K` over `K` rays is unbiased with variance
//! `Fᵢⱼ (1 − Fᵢⱼ) / K` (less with stratification). Positions are jittered over `√K × √K`
//! strata of the patch and directions over strata of the disk, paired by a random permutation
//! (Latin-hypercube pairing), so both marginals stay stratified. Rays leaving the scene or
//! hitting a patch's back are counted in no `Fᵢⱼ`: the row sum is the fraction that reached a
//! front, 1 in a closed enclosure up to the estimator's noise.
//!
//! # Cost
//! `K` closest-hit rays per row: O(K log n) with a BVH.

use glam::{Vec2, Vec3};
use strahl_geometry::{Frame, Intersect, Ray, offset_ray_origin};
use strahl_sampling::hash::hash4;
use strahl_sampling::warp::{square_to_cosine_hemisphere, square_to_triangle};
use strahl_sampling::{Pcg32, strata};

use crate::mesh::PatchMesh;

/// A point of patch `i` for `u` ∈ [0, 1)², uniform in area: a quad picks one of its two
/// triangles by area with `u.x` (rescaled), a triangle maps `u` directly.
#[must_use]
pub fn patch_point(mesh: &PatchMesh, i: usize, u: Vec2) -> Vec3 {
    let p = &mesh.patches[i];
    polygon_point(p.corners.map(|c| mesh.positions[c as usize]), p.quad, u)
}

/// [`patch_point`] for the corners of a triangle (the fourth ignored) or quad.
pub(crate) fn polygon_point(v: [Vec3; 4], quad: bool, u: Vec2) -> Vec3 {
    PolygonSampler::new(v, quad).point(u)
}

/// Points uniform in area on a triangle or quad, its two triangles' split precomputed.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PolygonSampler {
    first: [Vec3; 3],
    second: [Vec3; 3],
    /// The first triangle's share of the area (1 for a triangle).
    split: f32,
}

impl PolygonSampler {
    pub(crate) fn new(v: [Vec3; 4], quad: bool) -> Self {
        let [a, b, c, d] = v;
        if !quad {
            return Self {
                first: [a, b, c],
                second: [a, b, c],
                split: 1.0,
            };
        }
        let a0 = (b - a).cross(c - a).length();
        let a1 = (c - a).cross(d - a).length();
        Self {
            first: [a, b, c],
            second: [a, c, d],
            split: a0 / (a0 + a1).max(f32::MIN_POSITIVE),
        }
    }

    /// The point for `u` ∈ [0, 1)²: the triangle by `u.x` (rescaled), then `u` mapped onto it.
    pub(crate) fn point(&self, u: Vec2) -> Vec3 {
        let (tri, u) = if u.x < self.split {
            (&self.first, Vec2::new(u.x / self.split, u.y))
        } else {
            (
                &self.second,
                Vec2::new((u.x - self.split) / (1.0 - self.split), u.y),
            )
        };
        let w = square_to_triangle(u.min(Vec2::splat(1.0 - f32::EPSILON)));
        w.x * tri[0] + w.y * tri[1] + w.z * tri[2]
    }
}

/// Row `i` of the form-factor matrix by `rays` rays through `geometry`, whose primitive ids
/// index `owner` (the patch of each triangle, [`PatchMesh::triangles`]). The row's randomness
/// is seeded by `(seed, i)`, so rows are the same in any order or thread. Entries are
/// `(j, F̂ᵢⱼ)` in increasing `j`, zeros left out. Hits on patches `j` with `skip[j]` count
/// for nothing (their entries are computed otherwise).
#[must_use]
pub fn row(
    mesh: &PatchMesh,
    geometry: &dyn Intersect,
    owner: &[u32],
    i: usize,
    rays: u32,
    seed: u64,
    skip: Option<&[bool]>,
) -> Vec<(u32, f32)> {
    let patch = &mesh.patches[i];
    if patch.area <= 0.0 || rays == 0 {
        return Vec::new();
    }
    let mut rng = Pcg32::new(hash4(seed, i as u64, 0x5261_7963, 0), 0xf0f0);
    let grid = strata(rays);
    let n = (grid.x * grid.y) as usize;
    let mut perm: Vec<u32> = (0..n as u32).collect();
    for k in (1..n).rev() {
        let j = (rng.next_u32() as usize) % (k + 1);
        perm.swap(k, j);
    }
    let frame = Frame::from_z(patch.normal);
    let magnitude = mesh
        .polygon(i)
        .iter()
        .fold(0.0_f32, |m, p| m.max(p.abs().max_element()));
    let mut hits: Vec<u32> = Vec::new();
    let cell = |s: usize, rng: &mut Pcg32| {
        let (sx, sy) = ((s as u32 % grid.x) as f32, (s as u32 / grid.x) as f32);
        Vec2::new(
            (sx + rng.next_f32()) / grid.x as f32,
            (sy + rng.next_f32()) / grid.y as f32,
        )
    };
    for (s, &d) in perm.iter().enumerate() {
        let x = patch_point(mesh, i, cell(s, &mut rng));
        let w = frame.to_world(square_to_cosine_hemisphere(cell(d as usize, &mut rng)));
        let ray = Ray::new(offset_ray_origin(x, patch.normal, magnitude), w);
        let Some(hit) = geometry.intersect(&ray) else {
            continue;
        };
        let j = owner[hit.primitive as usize];
        if j as usize == i
            || mesh.patches[j as usize].normal.dot(w) >= 0.0
            || skip.is_some_and(|s| s[j as usize])
        {
            continue;
        }
        hits.push(j);
    }
    hits.sort_unstable();
    let inv = 1.0 / n as f32;
    hits.chunk_by(|a, b| a == b)
        .map(|run| (run[0], run.len() as f32 * inv))
        .collect()
}
