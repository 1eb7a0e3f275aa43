//! The recursion both tracers share (Whitted 1980; Cook, Porter and Carpenter 1984), configured
//! by [`Whitted`] (whose docs give the formula) and, for the distributed tracer, a sampler.

use glam::Vec3;
use strahl_geometry::{Frame, Intersect, Ray, SurfacePoint};

use crate::cutout::Cutouts;
use strahl_sampling::warp::square_to_phong_lobe;
use strahl_scene::PointSource;

use crate::light::{self, Shading};
use crate::optics::{fresnel_dielectric, reflect, refract};
use crate::sampler::Dist;
use crate::stats::RenderStats;
use crate::tree::{RayKind, RayNode, RayTree, Stop};
use crate::view::View;
use crate::whitted::Whitted;

/// The recursion's per-ray context.
pub(crate) struct Trace<'r> {
    pub(crate) stats: &'r mut RenderStats,
    pub(crate) tree: Option<&'r mut RayTree>,
    /// The distributed tracer's sampler; `None` for Whitted's ideal rays.
    pub(crate) dist: Option<&'r mut Dist>,
}

/// A direction in the cosⁿ lobe around the unit direction `ideal`.
fn glossy(dist: &mut Dist, ideal: Vec3, gloss: f32, stats: &mut RenderStats) -> Vec3 {
    stats.drawn.gloss += 1;
    Frame::from_z(ideal).to_world(square_to_phong_lobe(dist.next_2d(), gloss))
}

impl Whitted {
    #[allow(clippy::too_many_arguments)]
    /// The radiance along `ray` (a ray of `kind` at `depth` with path weight `weight`),
    /// recording into the tree when one is given. `parent` is the spawning node.
    pub(crate) fn trace(
        &self,
        view: &View<'_>,
        ray: &Ray,
        depth: u32,
        weight: Vec3,
        kind: RayKind,
        parent: Option<usize>,
        cx: &mut Trace<'_>,
    ) -> Vec3 {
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
            self.finish(cx, node, None, None, background, weight, Stop::NoHit);
            return background;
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
        let front = at.normal.dot(d) < 0.0;
        // `g` decides sides (the geometric normal, toward the viewer), `n` shades: the shading
        // normal turned the same way, unless it faces away from the viewer.
        let g = if front { at.normal } else { -at.normal };
        let n = match shading {
            Some(s) => {
                let s = if front { s } else { -s };
                if s.dot(d) < 0.0 { s } else { g }
            }
            None => g,
        };
        // Shadow rays start on the curved surface of the vertex normals (the terminator),
        // seen from the front; otherwise at the hit.
        let smooth = shading.is_some();
        let lit = if smooth && front && lit != at.point {
            SurfacePoint { point: lit, ..at }
        } else {
            at
        };
        let mut radiance = if front { material.emission } else { Vec3::ZERO };
        let ambient = match view.ambient {
            Some(a) if material.diffuse != Vec3::ZERO => a.ambient(at.point, n, hit.primitive),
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
        radiance += ambient * material.diffuse;

        // The local model, at every light that is visible: point lights (and, for Whitted,
        // area lights as points) by one shadow ray each, area lights of the distributed
        // tracer by the direct-light estimator.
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
                if let Some(env) = &view.env {
                    let shading = Shading {
                        at: &lit,
                        normal: n,
                        geometric: g,
                        eye: d,
                        material: &material,
                        primitive: hit.primitive,
                        time: ray.time,
                        depth,
                    };
                    radiance += env.direct(geometry, &shading, dist, cx.stats);
                }
                if !view.area.is_empty() {
                    let shading = Shading {
                        at: &lit,
                        normal: n,
                        geometric: g,
                        eye: d,
                        material: &material,
                        primitive: hit.primitive,
                        time: ray.time,
                        depth,
                    };
                    radiance += light::direct(
                        &view.area,
                        settings.direct,
                        geometry,
                        &shading,
                        dist,
                        cx.stats,
                    );
                }
            }
        }

        // Reflection and refraction shares.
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
            radiance += k * self.trace(view, &next, depth + 1, w, kind, node, cx);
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
        radiance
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
