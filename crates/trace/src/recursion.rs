//! The vertex all tracers share (Whitted 1980; Cook et al. 1984; Kajiya 1986), configured by
//! [`Whitted`] (whose docs give the formula): the recursion of Whitted and distributed ray
//! tracing, the path tracer's loop ([`PathTracer`](crate::PathTracer)).

use glam::Vec3;
use strahl_geometry::{Intersect, Ray, SurfacePoint};

use crate::bounce::{self, Choice, End, Vertex, Walk, glossy};
use crate::cutout::Cutouts;
use strahl_scene::PointSource;

use crate::light::{self, Lobes, Mis, Shading};
use crate::optics::{fresnel_dielectric, reflect, refract};
use crate::photon::Visible;
use crate::sampler::Dist;
use crate::stats::RenderStats;
use crate::tree::{RayKind, RayNode, RayTree, Stop};
use crate::view::{View, facing};
use crate::whitted::Whitted;

/// What a vertex leads to.
pub(crate) enum Step {
    /// The path goes on along this ray.
    Next(Ray),
    /// The radiance along the ray that hit the vertex (for the path tracer: the path's
    /// whole estimate).
    Done(Vec3),
}

/// The recursion's per-ray context.
pub(crate) struct Trace<'r> {
    pub(crate) stats: &'r mut RenderStats,
    pub(crate) tree: Option<&'r mut RayTree>,
    /// The distributed tracer's sampler; `None` for Whitted's ideal rays.
    pub(crate) dist: Option<&'r mut Dist>,
    /// Photon mapping's camera pass: the path ends at its first vertex that chooses the
    /// local model, recorded here (see [`crate::photon`]).
    pub(crate) visible: Option<&'r mut Option<Visible>>,
}

impl Whitted {
    #[allow(clippy::too_many_arguments)]
    /// The radiance along `ray` (a ray of `kind` at `depth` with path weight `weight`),
    /// recording into the tree when one is given. `parent` is the spawning node.
    ///
    /// Whitted and distributed (`PATH` false): one [`Whitted::vertex`], whose reflection and
    /// refraction rays recurse. The path tracer (`PATH` true, with the view's roulette): the
    /// same vertex in a loop, from vertex to vertex along one path, `weight` its throughput.
    /// Photon mapping's camera paths (`VISIBLE` true, with `cx.visible`): the path tracer's
    /// loop up to the visible point (a parameter of its own, so that the other tracers'
    /// vertices carry none of its code).
    pub(crate) fn trace<const PATH: bool, const VISIBLE: bool>(
        &self,
        view: &View<'_>,
        ray: &Ray,
        depth: u32,
        weight: Vec3,
        kind: RayKind,
        parent: Option<usize>,
        cx: &mut Trace<'_>,
    ) -> Vec3 {
        let mut walk = Walk::new(weight);
        if !PATH {
            return match self
                .vertex::<false, false>(view, ray, depth, weight, kind, parent, cx, &mut walk)
            {
                Step::Next(_) => unreachable!("only paths go on"),
                Step::Done(l) => l,
            };
        }
        let (mut ray, mut depth) = (*ray, depth);
        loop {
            match self
                .vertex::<true, VISIBLE>(view, &ray, depth, weight, kind, parent, cx, &mut walk)
            {
                Step::Next(next) => {
                    ray = next;
                    depth += 1;
                }
                Step::Done(l) => return l,
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    /// One vertex: the hit along `ray`, its emission and local model (the direct light), and
    /// then for Whitted and distributed the reflection and refraction rays (by recursion:
    /// [`Step::Done`] with the radiance), for the path tracer one lobe on ([`Step::Next`]
    /// with the next ray, `walk` updated) or the end of the path ([`Step::Done`] with all it
    /// gathered).
    #[inline(always)]
    fn vertex<const PATH: bool, const VISIBLE: bool>(
        &self,
        view: &View<'_>,
        ray: &Ray,
        depth: u32,
        weight: Vec3,
        kind: RayKind,
        parent: Option<usize>,
        cx: &mut Trace<'_>,
        walk: &mut Walk,
    ) -> Step {
        let roulette = if PATH {
            view.dist.as_ref().and_then(|d| d.path)
        } else {
            None
        };
        let node = cx.tree.as_deref_mut().map(|t| {
            t.nodes.push(RayNode {
                kind,
                depth,
                parent,
                origin: ray.origin,
                direction: ray.direction,
                hit: None,
                object: None,
                weight,
                radiance: Vec3::ZERO,
                contribution: Vec3::ZERO,
                stop: Stop::Hit,
            });
            t.nodes.len() - 1
        });
        // With alpha cut-outs every query skips the cut points.
        let masked = Cutouts(view);
        let geometry: &dyn Intersect = if view.cutouts { &masked } else { view.geometry };
        let Some(hit) = geometry.intersect(ray) else {
            cx.stats.stops.no_hit += 1;
            let background = view.scene.escaped(ray.direction);
            if roulette.is_some() {
                cx.stats.path_ended(depth);
                let w = walk.escape_weight(view, ray.direction.normalize());
                cx.stats.drawn.mis_weighted += u64::from(w > 0.0 && w < 1.0);
                return Step::Done(walk.sum + walk.throughput * (background * w));
            }
            self.finish(cx, node, None, None, background, weight, Stop::NoHit);
            return Step::Done(background);
        };
        let prim = &view.primitives[hit.primitive as usize];
        // A moving primitive is where it is at the ray's time.
        let shift = match view.motion.get(hit.primitive as usize) {
            Some(&m) if m != Vec3::ZERO => ray.time * m,
            _ => Vec3::ZERO,
        };
        let at = if shift == Vec3::ZERO {
            prim.surface(ray, &hit)
        } else {
            prim.translated(shift).surface(ray, &hit)
        };
        let d = ray.direction.normalize();
        let (material, shading, lit) = view.surface(&hit, &at, shift, ray, depth);
        let (front, g, n) = facing(at.normal, shading, d);
        // Shadow rays start on the curved surface of the vertex normals (the terminator),
        // seen from the front; otherwise at the hit.
        let smooth = shading.is_some();
        let lit = if smooth && front && lit != at.point {
            SurfacePoint { point: lit, ..at }
        } else {
            at
        };
        let mut radiance = if front { material.emission } else { Vec3::ZERO };
        if roulette.is_some() && front && walk.bounce.is_some() && material.is_emissive() {
            let w = walk.emission_weight(view, hit.primitive, d, at.point);
            cx.stats.drawn.mis_weighted += u64::from(w > 0.0 && w < 1.0);
            radiance *= w;
        }
        // The ambient term stands in for indirect light, which the path tracer traces.
        if roulette.is_none() {
            radiance += self.ambient(view, &material, at.point, n, hit.primitive, cx);
        }
        // The path tracer needs the shares before the local model (whether its next ray
        // may sample the local model's lobes); the others after it.
        let shares = PATH.then(|| self.shares(&material, d, n, g, front, smooth));
        let choice = shares.and_then(|(kr, kt, ..)| Choice::new(&material, kr, kt));
        // Photon mapping's camera paths do not continue from the local model: its direct
        // light takes its own BRDF samples.
        let sppm = VISIBLE && cx.visible.is_some();
        let continuation = choice
            .filter(|c| !sppm && c.local > 0.0 && depth < self.max_depth)
            .map(|c| c.local);
        let mut mis = Mis::default();
        let mut env_samples = 0;
        let mut lobes = None;

        // The local model, at every light that is visible: point lights (and, for
        // Whitted, area lights as points) by one shadow ray each, area lights of the
        // distributed tracer by the direct-light estimator.
        if material.diffuse != Vec3::ZERO || material.specular != Vec3::ZERO {
            let sampled = cx.dist.is_some();
            for light in &view.lights {
                if sampled && matches!(light, PointSource::Emitter { .. }) {
                    continue;
                }
                let to = light.position() - lit.point;
                let r2 = to.length_squared();
                let l = to / r2.sqrt();
                let cos = n.dot(l);
                // Lit by the shading normal's cosine, but only from the geometric surface's
                // own side: no light leaks through.
                if cos.is_nan() || cos <= 0.0 || (smooth && g.dot(l) <= 0.0) {
                    continue;
                }
                let shadow = match light {
                    PointSource::Emitter { at: lat, .. } => lit.spawn_between(lat),
                    PointSource::Point { position, .. } => lit.spawn_to(*position),
                }
                .with_time(ray.time);
                cx.stats.rays.shadow += 1;
                let blocked = geometry.occluded(&shadow);
                let brdf = material.diffuse_brdf() + material.phong_brdf(reflect(-l, n).dot(-d));
                let contribution = if blocked {
                    Vec3::ZERO
                } else {
                    brdf * light.intensity(-l) * cos / r2
                };
                radiance += contribution;
                if let Some(t) = cx.tree.as_deref_mut() {
                    t.nodes.push(RayNode {
                        kind: RayKind::Shadow,
                        depth: depth + 1,
                        parent: node,
                        origin: shadow.origin,
                        direction: shadow.direction,
                        hit: Some(light.position()),
                        object: None,
                        weight,
                        radiance: contribution,
                        contribution: weight * contribution,
                        stop: if blocked {
                            Stop::Blocked
                        } else {
                            Stop::Visible
                        },
                    });
                }
            }
            if let (Some(dist), Some(settings)) = (cx.dist.as_deref_mut(), view.dist.as_ref()) {
                // The path tracer's continuation samples them too: computed once here. (The
                // estimators compute their own for the distributed tracer, which measured
                // 1.4 % faster so.)
                if PATH {
                    lobes = Lobes::new(&material, n, d);
                }
                let shading = Shading {
                    at: &lit,
                    normal: n,
                    geometric: g,
                    eye: d,
                    material: &material,
                    primitive: hit.primitive,
                    time: ray.time,
                    depth,
                    lobes,
                };
                if let Some(env) = &view.env {
                    radiance += env.direct(
                        geometry,
                        &shading,
                        dist,
                        cx.stats,
                        continuation,
                        &mut env_samples,
                    );
                }
                if !view.area.is_empty() {
                    radiance += light::direct(
                        &view.area,
                        settings.direct,
                        geometry,
                        &shading,
                        dist,
                        cx.stats,
                        continuation.map(|p| (p, &mut mis)),
                    );
                }
            }
        }

        let (kr, kt, mirror, refracted) =
            shares.unwrap_or_else(|| self.shares(&material, d, n, g, front, smooth));
        // The path tracer: one lobe on, or the end of the path.
        if let (Some(roulette), Some(dist)) = (roulette, cx.dist.as_deref_mut()) {
            walk.sum += walk.throughput * radiance;
            let Some(mut choice) = choice else {
                cx.stats.stops.absorbed += 1;
                cx.stats.path_ended(depth);
                return Step::Done(walk.sum);
            };
            if depth >= self.max_depth {
                cx.stats.stops.max_depth += 1;
                cx.stats.path_ended(depth);
                return Step::Done(walk.sum);
            }
            // Photon mapping: the local model, chosen with probability P, makes this the
            // visible point (weight T / P); the mirror and the glass go on (weight 1 / (1 − P)).
            if let Some(slot) = cx.visible.as_deref_mut().filter(|_| VISIBLE) {
                let c = &mut choice;
                if c.local > 0.0 {
                    let on = c.mirror + c.transmission;
                    if on <= 0.0 || dist.next_2d().x < c.local {
                        *slot = Some(Visible {
                            point: at.point,
                            n,
                            g,
                            d,
                            local: strahl_scene::Material {
                                diffuse: material.diffuse,
                                specular: material.specular,
                                shininess: material.shininess,
                                ..strahl_scene::Material::default()
                            },
                            weight: walk.throughput / c.local,
                        });
                        cx.stats.path_ended(depth);
                        return Step::Done(walk.sum);
                    }
                    walk.throughput /= on;
                    *c = Choice {
                        local: 0.0,
                        mirror: c.mirror / on,
                        transmission: c.transmission / on,
                    };
                }
            }
            let v = Vertex {
                at: &at,
                lit: &lit,
                n,
                g,
                d,
                material: &material,
                time: ray.time,
                depth,
                kr,
                kt,
                mirror,
                refracted,
                lobes,
                mis,
                env_samples,
            };
            return match bounce::next(&v, choice, roulette, walk, dist, cx.stats) {
                Ok(next) => Step::Next(next),
                Err(end) => {
                    match end {
                        End::Roulette => cx.stats.stops.roulette += 1,
                        End::Absorbed => cx.stats.stops.absorbed += 1,
                    }
                    cx.stats.path_ended(depth);
                    Step::Done(walk.sum)
                }
            };
        }

        // Whitted and distributed: the reflection and refraction rays.
        for (k, dir, kind) in [
            (kr, Some(mirror), RayKind::Reflection),
            (kt, refracted, RayKind::Refraction),
        ] {
            let Some(dir) = dir else { continue };
            if k == Vec3::ZERO {
                continue;
            }
            let dir = match cx.dist.as_deref_mut() {
                Some(dist) if material.gloss > 0.0 => {
                    let lobe = glossy(dist, dir, material.gloss, cx.stats);
                    // Reflection leaves on the normal's side, refraction on the other.
                    let outside = lobe.dot(g) > 0.0;
                    if outside != (kind == RayKind::Reflection) {
                        continue;
                    }
                    lobe
                }
                _ => dir,
            };
            let w = weight * k;
            let stop = if depth + 1 > self.max_depth {
                cx.stats.stops.max_depth += 1;
                Some(Stop::MaxDepth)
            } else if w.max_element() < self.min_weight {
                cx.stats.stops.min_weight += 1;
                Some(Stop::MinWeight)
            } else {
                None
            };
            if let Some(stop) = stop {
                if let Some(t) = cx.tree.as_deref_mut() {
                    t.nodes.push(RayNode {
                        kind,
                        depth: depth + 1,
                        parent: node,
                        origin: at.point,
                        direction: dir,
                        hit: None,
                        object: None,
                        weight: w,
                        radiance: Vec3::ZERO,
                        contribution: Vec3::ZERO,
                        stop,
                    });
                }
                continue;
            }
            match kind {
                RayKind::Reflection => cx.stats.rays.reflection += 1,
                _ => cx.stats.rays.refraction += 1,
            }
            let next = at.spawn(dir).with_time(ray.time);
            radiance += k * self.trace::<PATH, false>(view, &next, depth + 1, w, kind, node, cx);
        }
        let object = cx
            .tree
            .is_some()
            .then(|| view.object_name(hit.primitive).to_string());
        self.finish(
            cx,
            node,
            Some(at.point),
            object,
            radiance,
            weight,
            Stop::Hit,
        );
        Step::Done(radiance)
    }

    /// The ambient term at a hit: the per-point [`Ambient`](crate::Ambient) or the scene's
    /// constant, and for Whitted the environment's unoccluded irradiance E(n)/π (the
    /// distributed tracer samples the environment instead), times ρ.
    #[inline(always)]
    fn ambient(
        &self,
        view: &View<'_>,
        material: &strahl_scene::Material,
        point: Vec3,
        n: Vec3,
        primitive: u32,
        cx: &Trace<'_>,
    ) -> Vec3 {
        let ambient = match view.ambient {
            Some(a) if material.diffuse != Vec3::ZERO => a.ambient(point, n, primitive),
            Some(_) => Vec3::ZERO,
            None => view.scene.ambient(),
        };
        // Whitted's approximation of the environment: its unoccluded irradiance E(n)/π as an
        // ambient term (the distributed tracer samples it instead).
        let ambient = match view.environment {
            Some(e) if cx.dist.is_none() && material.diffuse != Vec3::ZERO => {
                ambient + e.irradiance(n) / std::f32::consts::PI
            }
            _ => ambient,
        };
        ambient * material.diffuse
    }

    /// The reflection and refraction shares (k_r, k_t), the mirror direction and the
    /// refracted one (`None` for total internal reflection or without transmission), for the
    /// unit eye direction `d` at a point of shading normal `n` and geometric normal `g`
    /// (both toward the viewer).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(crate) fn shares(
        &self,
        material: &strahl_scene::Material,
        d: Vec3,
        n: Vec3,
        g: Vec3,
        front: bool,
        smooth: bool,
    ) -> (Vec3, Vec3, Vec3, Option<Vec3>) {
        let mut kr = material.mirror;
        let mut kt = material.transmission;
        let mut refracted = None;
        if kt != Vec3::ZERO {
            let (eta_i, eta_t) = if front {
                (1.0, material.ior)
            } else {
                (material.ior, 1.0)
            };
            // About the shading normal, unless that sends the ray back to the viewer's side
            // of the geometric surface: then about the geometric normal.
            let eta = eta_i / eta_t;
            let (n, bent) = match refract(d, n, eta) {
                Some(t) if smooth && t.dot(g) >= 0.0 => (g, refract(d, g, eta)),
                t => (n, t),
            };
            match bent {
                None => {
                    kr += kt;
                    kt = Vec3::ZERO;
                }
                Some(dir) => {
                    if self.fresnel {
                        let f = fresnel_dielectric(-d.dot(n), eta_i, eta_t);
                        kr += f * kt;
                        kt *= 1.0 - f;
                    }
                    refracted = Some(dir);
                }
            }
        }
        // The mirror direction about the shading normal, unless it goes below the geometric
        // surface: then about the geometric normal.
        let mirror = match reflect(d, n) {
            r if smooth && r.dot(g) <= 0.0 => reflect(d, g),
            r => r,
        };
        (kr, kt, mirror, refracted)
    }

    #[allow(clippy::too_many_arguments)]
    fn finish(
        &self,
        cx: &mut Trace<'_>,
        node: Option<usize>,
        hit: Option<Vec3>,
        object: Option<String>,
        radiance: Vec3,
        weight: Vec3,
        stop: Stop,
    ) {
        if let (Some(t), Some(i)) = (cx.tree.as_deref_mut(), node) {
            let n = &mut t.nodes[i];
            n.hit = hit;
            n.object = object;
            n.radiance = radiance;
            n.contribution = weight * radiance;
            n.stop = stop;
        }
    }
}
