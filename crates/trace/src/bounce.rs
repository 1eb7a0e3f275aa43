//! The path tracer's step to the next vertex: one lobe and its direction, Russian roulette,
//! the weights of the light the next ray finds; documented on the public
//! [`PathTracer`](crate::PathTracer).

use glam::Vec3;
use strahl_geometry::{Frame, Ray, SurfacePoint};
use strahl_sampling::warp::square_to_phong_lobe;
use strahl_scene::Material;

use crate::light::{Bounce, Lobes, Mis, continuation_weight, mean, positive};
use crate::optics::reflect;
use crate::path::Roulette;
use crate::sampler::Dist;
use crate::stats::RenderStats;
use crate::view::View;

/// A path's state between vertices.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Walk {
    /// The product of the estimator's weights along the path so far (f cos/p, k/P, 1/q).
    pub(crate) throughput: Vec3,
    /// The radiance gathered so far, throughput-weighted.
    pub(crate) sum: Vec3,
    /// How the current ray left its vertex, if by the local model's lobes (its emission and
    /// environment then take multiple importance sampling weights); `None` for the eye ray
    /// and mirror, glass and glossy rays.
    pub(crate) bounce: Option<Bounce>,
}

impl Walk {
    pub(crate) fn new(throughput: Vec3) -> Self {
        Self {
            throughput,
            sum: Vec3::ZERO,
            bounce: None,
        }
    }

    /// The weight of emission that the current ray finds at `y` on scene primitive `p`
    /// along the unit direction `d`.
    #[inline]
    pub(crate) fn emission_weight(&self, view: &View<'_>, p: u32, d: Vec3, y: Vec3) -> f32 {
        let (Some(b), Some(settings)) = (&self.bounce, &view.dist) else {
            return 1.0;
        };
        match view.area.emitter_of(p) {
            Some(j) => continuation_weight(&view.area, settings.direct, b, j, d, y),
            None => 1.0,
        }
    }

    /// The weight of the environment that the current ray sees along the unit direction `d`.
    #[inline]
    pub(crate) fn escape_weight(&self, view: &View<'_>, d: Vec3) -> f32 {
        match (&self.bounce, &view.env) {
            (Some(b), Some(env)) => env.escape_weight(d, b.density, b.env_samples),
            _ => 1.0,
        }
    }
}

/// The probabilities of a vertex's scattering lobes, in proportion to their albedos (the mean
/// channel): the local model's (ρ and kₛ), the mirror's (k_r, with the Fresnel share of k_t)
/// and the transmission's (the rest of k_t).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Choice {
    pub(crate) local: f32,
    pub(crate) mirror: f32,
    pub(crate) transmission: f32,
}

impl Choice {
    /// The lobes of `material` with the reflection and refraction shares `kr` and `kt` (after
    /// Fresnel and total internal reflection); `None` if nothing scatters.
    pub(crate) fn new(material: &Material, kr: Vec3, kt: Vec3) -> Option<Self> {
        let local = mean(material.diffuse) + mean(material.specular);
        let (mirror, transmission) = (mean(kr), mean(kt));
        let total = local + mirror + transmission;
        if !positive(total) {
            return None;
        }
        Some(Self {
            local: local / total,
            mirror: mirror / total,
            transmission: transmission / total,
        })
    }

    /// How many lobes can be chosen.
    fn lobes(&self) -> u32 {
        u32::from(self.local > 0.0)
            + u32::from(self.mirror > 0.0)
            + u32::from(self.transmission > 0.0)
    }

    /// The lobe for the number `u` ∈ [0, 1), never one of probability 0 (whatever the
    /// rounding of the probabilities' sum).
    fn pick(&self, u: f32) -> Lobe {
        if self.local > 0.0 && (u < self.local || self.mirror + self.transmission <= 0.0) {
            Lobe::Local
        } else if self.mirror > 0.0 && (u < self.local + self.mirror || self.transmission <= 0.0) {
            Lobe::Mirror
        } else {
            Lobe::Transmission
        }
    }
}

/// A vertex's scattering lobes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Lobe {
    Local,
    Mirror,
    Transmission,
}

/// The vertex the path continues from.
pub(crate) struct Vertex<'a> {
    pub(crate) at: &'a SurfacePoint,
    /// Where the light samples started (the terminator point).
    pub(crate) lit: &'a SurfacePoint,
    /// Shading and geometric normals toward the viewer, and the unit eye direction.
    pub(crate) n: Vec3,
    pub(crate) g: Vec3,
    pub(crate) d: Vec3,
    pub(crate) material: &'a Material,
    pub(crate) time: f32,
    /// The number of bounces before this vertex.
    pub(crate) depth: u32,
    pub(crate) kr: Vec3,
    pub(crate) kt: Vec3,
    pub(crate) mirror: Vec3,
    pub(crate) refracted: Option<Vec3>,
    /// The local model's lobes.
    pub(crate) lobes: Option<Lobes>,
    /// What the direct light's weights at this vertex depend on.
    pub(crate) mis: Mis,
    /// The environment's light samples at this vertex.
    pub(crate) env_samples: u32,
}

/// Why a path ended at a vertex.
pub(crate) enum End {
    Roulette,
    Absorbed,
}

/// A direction in the cosⁿ lobe around the unit direction `ideal`.
pub(crate) fn glossy(dist: &mut Dist, ideal: Vec3, gloss: f32, stats: &mut RenderStats) -> Vec3 {
    stats.drawn.gloss += 1;
    Frame::from_z(ideal).to_world(square_to_phong_lobe(dist.next_2d(), gloss))
}

/// The path's next ray from `v` (one lobe of `choice`, Russian roulette after
/// `roulette.depth` bounces), with `walk`'s throughput and bounce updated; or why it ends.
/// Inlined into both callers (the path tracer's vertex and the photons' walk): with one
/// caller LLVM inlined it, and a call from the vertex made the path tracer 2 % slower.
#[inline(always)]
pub(crate) fn next(
    v: &Vertex<'_>,
    choice: Choice,
    roulette: Roulette,
    walk: &mut Walk,
    dist: &mut Dist,
    stats: &mut RenderStats,
) -> Result<Ray, End> {
    let plays = v.depth >= roulette.depth;
    // One number picks the lobe and, rescaled, the local model's diffuse or Phong lobe.
    let picks = choice.lobes() > 1 || (choice.local > 0.0 && v.lobes.is_some_and(|l| l.chooses()));
    let (mut u, q_u) = if picks || plays {
        let u = dist.next_2d();
        (u.x, u.y)
    } else {
        (0.5, 0.0)
    };
    stats.drawn.continuation += 1;
    let top = 1.0 - f32::EPSILON / 2.0;
    let m = v.material;
    let lobe = choice.pick(u);
    // Transmission without a refracted direction (total internal reflection) reflects.
    let refracts = lobe == Lobe::Transmission && v.refracted.is_some();
    let (ray, factor, bounce) = if lobe == Lobe::Local {
        // The local model: f cos θ / (P p_B), its direction from the BRDF's lobes.
        u = (u / choice.local).min(top);
        let lobes = v.lobes.ok_or(End::Absorbed)?;
        let dir = lobes.sample(u, dist.next_2d());
        let cos = v.n.dot(dir);
        let p = lobes.pdf(dir);
        if !(cos > 0.0 && v.g.dot(dir) > 0.0 && p > 0.0) {
            return Err(End::Absorbed);
        }
        let f = m.diffuse_brdf() + m.phong_brdf(reflect(v.d, v.n).dot(dir));
        let density = choice.local * p;
        let bounce = Bounce {
            mis: v.mis,
            shininess: m.shininess,
            density,
            env_samples: v.env_samples,
        };
        (v.lit.spawn(dir), f * (cos / density), Some(bounce))
    } else {
        // Mirror or transmission: k / P, the direction ideal or in the glossy lobe.
        let (k, p, ideal) = match v.refracted {
            Some(t) if refracts => (v.kt, choice.transmission, t),
            _ => (v.kr, choice.mirror, v.mirror),
        };
        if !positive(p) {
            return Err(End::Absorbed);
        }
        let dir = if m.gloss > 0.0 {
            let lobe = glossy(dist, ideal, m.gloss, stats);
            // Reflection leaves on the normal's side, refraction on the other.
            if (lobe.dot(v.g) > 0.0) == refracts {
                return Err(End::Absorbed);
            }
            lobe
        } else {
            ideal
        };
        (v.at.spawn(dir), k / p, None)
    };
    let mut throughput = walk.throughput * factor;
    if plays {
        stats.drawn.roulette += 1;
        let q = (throughput.max_element() / roulette.threshold).min(roulette.cap);
        if !positive(q) {
            return Err(End::Absorbed);
        }
        if q_u >= q {
            return Err(End::Roulette);
        }
        throughput /= q;
    }
    if !throughput.is_finite() {
        stats.drawn.dropped += 1;
        return Err(End::Absorbed);
    }
    // The ray is traced: count it by kind.
    match lobe {
        Lobe::Local => stats.rays.indirect += 1,
        _ if refracts => stats.rays.refraction += 1,
        _ => stats.rays.reflection += 1,
    }
    walk.throughput = throughput;
    walk.bounce = bounce;
    Ok(ray.with_time(v.time))
}
