//! The environment as a light of the distributed tracer: importance sampling of an image by
//! luminance, multiple importance sampling with the BRDF (documented on `Distributed`).

use std::f32::consts::PI;

use glam::{Vec2, Vec3};
use strahl_geometry::Intersect;
use strahl_sampling::warp::square_to_uniform_sphere;
use strahl_scene::Environment;
use strahl_scene::environment::{direction, uv};

use super::brdf::Lobes;
use super::direct::{Shading, power_heuristic};
use super::positive;
use crate::optics::reflect;
use crate::sampler::Dist;
use crate::stats::RenderStats;

/// The share of light samples drawn uniformly over the sphere (a defensive mixture: every
/// direction whose radiance is non-zero has a density, whatever the image's filter).
const UNIFORM_SHARE: f32 = 0.1;

/// An environment prepared for sampling.
pub(crate) struct EnvLight {
    env: Environment,
    /// `[w, h]` of the image; `None` for a uniform environment (sampled by the BRDF alone).
    size: Option<[u32; 2]>,
    /// The rows' cumulative weights (h + 1 entries, from 0 to 1).
    rows: Vec<f32>,
    /// Each row's cumulative weights over its texels (w + 1 entries per row, 0 to 1).
    columns: Vec<f32>,
    /// The texels' densities in (u, v): weight / mean weight, row by row.
    density: Vec<f32>,
}

impl EnvLight {
    pub(crate) fn new(env: &Environment) -> Self {
        let Some(t) = env.texture() else {
            return Self {
                env: env.clone(),
                size: None,
                rows: Vec::new(),
                columns: Vec::new(),
                density: Vec::new(),
            };
        };
        let [w, h] = t.resolution();
        let scale = env.scale();
        // Weight: luminance times sin θ at the row's centre (the texel's solid angle).
        let weight: Vec<f64> = (0..h)
            .flat_map(|j| {
                let sin = (PI * (j as f32 + 0.5) / h as f32).sin();
                (0..w).map(move |i| (i, j, sin))
            })
            .map(|(i, j, sin)| {
                let c = t.texel(0, i64::from(i), i64::from(j)).truncate() * scale;
                f64::from((0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z).max(0.0) * sin)
            })
            .collect();
        let total: f64 = weight.iter().sum();
        let mean = total / weight.len() as f64;
        let mut rows = vec![0.0f32; h as usize + 1];
        let mut columns = vec![0.0f32; (w as usize + 1) * h as usize];
        let mut acc = 0.0f64;
        for j in 0..h as usize {
            let row = &weight[j * w as usize..(j + 1) * w as usize];
            let sum: f64 = row.iter().sum();
            let mut c = 0.0f64;
            let cols = &mut columns[j * (w as usize + 1)..(j + 1) * (w as usize + 1)];
            for (i, x) in row.iter().enumerate() {
                c += x;
                cols[i + 1] = if sum > 0.0 {
                    (c / sum) as f32
                } else {
                    (i + 1) as f32 / w as f32
                };
            }
            acc += sum;
            rows[j + 1] = if total > 0.0 {
                (acc / total) as f32
            } else {
                (j + 1) as f32 / h as f32
            };
        }
        let density = weight
            .iter()
            .map(|x| if mean > 0.0 { (x / mean) as f32 } else { 1.0 })
            .collect();
        Self {
            env: env.clone(),
            size: Some([w, h]),
            rows,
            columns,
            density,
        }
    }

    /// The index `k` with `cdf[k] ≤ x < cdf[k + 1]`, and where `x` lies in that cell.
    fn find(cdf: &[f32], x: f32) -> (usize, f32) {
        let n = cdf.len() - 1;
        let k = cdf.partition_point(|&c| c <= x).clamp(1, n) - 1;
        let width = cdf[k + 1] - cdf[k];
        let t = if width > 0.0 {
            (x - cdf[k]) / width
        } else {
            0.5
        };
        (k, t.clamp(0.0, 1.0 - f32::EPSILON / 2.0))
    }

    /// A direction for the light samples' numbers `u`, or `None` for a uniform environment.
    pub(crate) fn sample(&self, u: Vec2) -> Option<Vec3> {
        let [w, h] = self.size?;
        if u.x < UNIFORM_SHARE {
            return Some(square_to_uniform_sphere(Vec2::new(
                u.x / UNIFORM_SHARE,
                u.y,
            )));
        }
        let ux = ((u.x - UNIFORM_SHARE) / (1.0 - UNIFORM_SHARE)).min(1.0 - f32::EPSILON / 2.0);
        let (j, tv) = Self::find(&self.rows, u.y);
        let row = &self.columns[j * (w as usize + 1)..(j + 1) * (w as usize + 1)];
        let (i, tu) = Self::find(row, ux);
        let st = Vec2::new((i as f32 + tu) / w as f32, (j as f32 + tv) / h as f32);
        Some(direction(st))
    }

    /// The light samples' density of the unit direction `d` (per steradian).
    pub(crate) fn pdf(&self, d: Vec3) -> f32 {
        let Some([w, h]) = self.size else {
            return 0.0;
        };
        let st = uv(d);
        let i = ((st.x * w as f32) as u32).min(w - 1);
        let j = ((st.y * h as f32) as u32).min(h - 1);
        let sin = (PI * st.y).sin();
        let image = if sin > 0.0 {
            self.density[(j * w + i) as usize] / (2.0 * PI * PI * sin)
        } else {
            0.0
        };
        (1.0 - UNIFORM_SHARE) * image + UNIFORM_SHARE / (4.0 * PI)
    }

    /// The environment's direct light at `s`: K light samples and K BRDF samples weighted by
    /// the power heuristic (for an image), or K BRDF samples alone (uniform: the BRDF's
    /// density is then the integrand's shape, up to the specular lobe). With the path
    /// tracer's `continuation` (`Some(P)`, see [`super::direct`]) no BRDF sample is drawn: the
    /// light samples of an image are weighted against the continuation's density P p_B, and a
    /// uniform environment is left to the continuation alone. The light samples taken (K for
    /// an image, else 0) go to `samples`.
    pub(crate) fn direct(
        &self,
        geometry: &dyn Intersect,
        s: &Shading<'_>,
        dist: &mut Dist,
        stats: &mut RenderStats,
        continuation: Option<f32>,
        samples: &mut u32,
    ) -> Vec3 {
        let Some(lobes) = s.lobes.or_else(|| Lobes::new(s.material, s.normal, s.eye)) else {
            return Vec3::ZERO;
        };
        let k = dist.light_samples;
        let n_light = if self.size.is_some() { k } else { 0 };
        // The BRDF samples: drawn (B = K), or the continuation's one of density P p_B.
        let (n_brdf, brdf_scale) = match continuation {
            None => (k, k as f32),
            Some(p) => (0, p),
        };
        *samples = n_light;
        if n_light == 0 && n_brdf == 0 {
            return Vec3::ZERO;
        }
        let m = s.material;
        let brdf = |l: Vec3| m.diffuse_brdf() + m.phong_brdf(reflect(s.eye, s.normal).dot(l));
        let mut sum = Vec3::ZERO;
        let mut add = |dir: Vec3, weight: f32, stats: &mut RenderStats| {
            let cos = s.normal.dot(dir);
            if cos <= 0.0 || s.geometric.dot(dir) <= 0.0 || !positive(weight) {
                return;
            }
            stats.rays.shadow += 1;
            if geometry.occluded(&s.at.spawn(dir).with_time(s.time)) {
                return;
            }
            let c = brdf(dir) * self.env.radiance(dir) * (cos * weight);
            if c.is_finite() {
                sum += c;
            } else {
                stats.drawn.dropped += 1;
            }
        };
        for i in 0..n_light {
            let (_, u) = dist.light(i, s.depth, false);
            stats.drawn.light += 1;
            let Some(dir) = self.sample(u) else { continue };
            let p_light = self.pdf(dir);
            let p_brdf = lobes.pdf(dir);
            let w = power_heuristic(k as f32 * p_light, brdf_scale * p_brdf);
            add(dir, w / (k as f32 * p_light), stats);
        }
        if n_light > 0 {
            dist.next_slot(s.depth);
        }
        for i in 0..n_brdf {
            let (choice, u) = dist.brdf(i, s.depth, lobes.chooses());
            stats.drawn.brdf += 1;
            let dir = lobes.sample(choice, u);
            let p_brdf = lobes.pdf(dir);
            let w = if n_light > 0 {
                power_heuristic(k as f32 * p_brdf, k as f32 * self.pdf(dir))
            } else {
                1.0
            };
            add(dir, w / (k as f32 * p_brdf), stats);
        }
        if n_brdf > 0 {
            dist.next_slot(s.depth);
        }
        sum
    }

    /// The multiple importance sampling weight of the environment's radiance along the unit
    /// direction `d` for a path tracer's continuation of density `density` from a point that
    /// took `samples` light samples of it (1 without any).
    pub(crate) fn escape_weight(&self, d: Vec3, density: f32, samples: u32) -> f32 {
        if samples == 0 {
            return 1.0;
        }
        power_heuristic(density, samples as f32 * self.pdf(d))
    }
}
