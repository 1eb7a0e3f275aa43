//! Photon emission: every light of the scene as a photon source, chosen in proportion to its
//! power; documented on the public [`photon`](crate::photon) module.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};
use strahl_geometry::{Frame, Ray, SurfacePoint};
use strahl_sampling::warp::{
    square_to_cosine_hemisphere, square_to_disk_concentric, square_to_triangle,
    square_to_uniform_sphere,
};
use strahl_scene::Light;

use super::walk::LightKind;
use crate::light::{Shape, mean, positive};
use crate::sampler::Dist;
use crate::view::View;

/// One light as a photon source.
#[derive(Clone, Copy, Debug)]
enum Source {
    /// Area emitter `j` of the view's [`Lights`](crate::light::Lights).
    Area(u32),
    /// An isotropic point light.
    Point { position: Vec3, intensity: Vec3 },
    /// The environment, through a disk of radius `radius` facing the scene's bounding
    /// sphere (centre `center`).
    Environment { center: Vec3, radius: f32 },
}

/// The scene's photon sources and the cumulative distribution of their powers.
#[derive(Clone, Debug, Default)]
pub(crate) struct Sources {
    sources: Vec<Source>,
    cdf: Vec<f32>,
    /// The pmf of each source.
    pmf: Vec<f32>,
    /// Σ Φ (the mean channel's flux of all sources).
    pub(crate) power: f64,
}

/// A photon leaving its light: the ray and the flux it carries, Φ / (p_j · p(x, ω)) · L cos θ.
pub(crate) struct Emitted {
    pub(crate) ray: Ray,
    pub(crate) flux: Vec3,
    pub(crate) light: LightKind,
}

impl Sources {
    /// The lights of `view` (its area lights, the scene's point lights, the environment).
    pub(crate) fn new(view: &View<'_>) -> Self {
        let mut sources = Vec::new();
        let mut power = Vec::new();
        for (j, e) in view.area.emitters.iter().enumerate() {
            // A one-sided Lambertian emitter sends Φ = π L A (a sphere from every point).
            sources.push(Source::Area(j as u32));
            power.push(f64::from(PI * mean(e.radiance) * e.area));
        }
        for light in view.scene.lights() {
            let Light::Point {
                position,
                intensity,
            } = *light;
            sources.push(Source::Point {
                position,
                intensity,
            });
            power.push(f64::from(4.0 * PI * mean(intensity)));
        }
        if let Some(env) = view.environment {
            let b = view.scene.bounds();
            let center = (b.min + b.max) * 0.5;
            let radius = ((b.max - b.min).length() * 0.5).max(f32::MIN_POSITIVE) * 1.01;
            sources.push(Source::Environment { center, radius });
            // π R² through the disk from every direction: π R² ∫ L dω = 4π² R² L̄.
            power.push(f64::from(
                4.0 * PI * PI * radius * radius * mean(env.mean_radiance()),
            ));
        }
        let total: f64 = power.iter().sum();
        let mut acc = 0.0;
        let (mut cdf, mut pmf) = (Vec::new(), Vec::new());
        for p in &power {
            acc += p;
            cdf.push(if total > 0.0 {
                (acc / total) as f32
            } else {
                0.0
            });
            pmf.push(if total > 0.0 { (p / total) as f32 } else { 0.0 });
        }
        Self {
            sources,
            cdf,
            pmf,
            power: total,
        }
    }

    /// Whether no light sends any photon.
    pub(crate) fn is_empty(&self) -> bool {
        !positive(self.power as f32)
    }

    /// A photon from the lights: source by power, point and direction by the source's
    /// emission; `None` where the sample carries nothing.
    pub(crate) fn emit(&self, view: &View<'_>, dist: &mut Dist) -> Option<Emitted> {
        let u = dist.next_2d();
        let k = self
            .cdf
            .partition_point(|&c| c <= u.x)
            .min(self.sources.len().checked_sub(1)?);
        let p = self.pmf[k];
        if !positive(p) {
            return None;
        }
        let time = if view.blur { dist.time() } else { 0.0 };
        let (a, b) = (dist.next_2d(), dist.next_2d());
        let emitted = match self.sources[k] {
            Source::Area(j) => {
                let e = &view.area.emitters[j as usize];
                let (point, normal) = area_point(&e.shape, a);
                let point = point + time * e.motion;
                let normal = if normal == Vec3::ZERO {
                    e.normal
                } else {
                    normal
                };
                let dir = Frame::from_z(normal).to_world(square_to_cosine_hemisphere(b));
                let at = SurfacePoint {
                    point,
                    normal,
                    magnitude: e.magnitude,
                };
                // L cos θ / (p_j · 1/A · cos θ/π) = π L A / p_j.
                Emitted {
                    ray: at.spawn(dir),
                    flux: e.radiance * (PI * e.area / p),
                    light: LightKind::Area,
                }
            }
            Source::Point {
                position,
                intensity,
            } => Emitted {
                ray: Ray::new(position, square_to_uniform_sphere(a)),
                flux: intensity * (4.0 * PI / p),
                light: LightKind::Point,
            },
            Source::Environment { center, radius } => {
                let env = view.env.as_ref()?;
                // The image's importance (mixed with the uniform share) for a map, uniform
                // over the sphere for a constant environment.
                let (w, pdf) = match env.sample(a) {
                    Some(d) => (d, env.pdf(d)),
                    None => (square_to_uniform_sphere(a), 1.0 / (4.0 * PI)),
                };
                if !positive(pdf) {
                    return None;
                }
                let disk = square_to_disk_concentric(b) * radius;
                let frame = Frame::from_z(-w);
                let origin = center + w * radius + frame.to_world(disk.extend(0.0));
                let l = view.scene.escaped(w);
                Emitted {
                    ray: Ray::new(origin, -w),
                    flux: l * (PI * radius * radius / (p * pdf)),
                    light: LightKind::Environment,
                }
            }
        };
        Some(Emitted {
            ray: emitted.ray.with_time(time),
            ..emitted
        })
    }
}

/// A point uniform in area on an emitter's shape, with its outward normal (zero for a planar
/// shape: the emitter's normal applies).
fn area_point(shape: &Shape, u: Vec2) -> (Vec3, Vec3) {
    match *shape {
        Shape::Triangle(t) => {
            let b = square_to_triangle(u);
            (b.x * t.v0 + b.y * t.v1 + b.z * t.v2, Vec3::ZERO)
        }
        Shape::Rectangle {
            corner,
            edge0,
            edge1,
        } => (corner + u.x * edge0 + u.y * edge1, Vec3::ZERO),
        Shape::Sphere(s) => {
            let n = square_to_uniform_sphere(u);
            (s.center + s.radius * n, n)
        }
    }
}
