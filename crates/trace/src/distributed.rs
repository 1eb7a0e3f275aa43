//! Distributed ray tracing: Cook, Porter and Carpenter, "Distributed Ray Tracing"
//! (SIGGRAPH 1984). Ideal reflection and refraction look unreal; the rays are distributed over
//! the dimensions that blur, and averaged:
//!
//! - **soft shadows:** each shading point sends `light_samples` shadow rays to points on each
//!   area light, stratified over the light (a `strata(K)` grid of the unit square, jittered,
//!   mapped by area onto its triangles; spheres by the solid angle they subtend). The estimator
//!   is radiometric, the direct illumination
//!
//!   ```text
//!   L_d = ∫_A f(x, ω_y) L_e(y) V(x, y) cos θ_x cos θ_y / |x − y|² dA_y
//!       ≈ (A / K) Σ_k f L_e V cos θ_x cos θ_y / r²          (uniform by area, pdf 1/A)
//!   ```
//!
//!   so a diffuse scene under an area light converges to the exact direct illumination;
//! - **glossy reflection and refraction:** materials with `gloss` n > 0 reflect and refract
//!   one ray per hit into a cosⁿ lobe around the ideal direction (density (n + 1)/(2π) cosⁿ,
//!   so the estimate of `k ∫ p(ω) L(ω) dω` is `k L(ω_sampled)`); a sampled direction on the
//!   wrong side of the surface contributes nothing;
//! - **depth of field:** the camera's thin lens, one lens point per pixel sample;
//! - **motion blur:** one instant of the shutter per pixel sample, when something moves and the
//!   shutter is open over an interval.
//!
//! Each pixel sample draws its numbers from its own [`PixelSampler`] (pixel, sample index,
//! seed): dimensions 0–1 the lens, 2 the time, then one 2-D point per light sample and per
//! glossy bounce, in the order the recursion needs them. Nothing is drawn that a scene does not
//! need: without an aperture no lens samples, without motion no time samples, without gloss
//! only ideal rays, with point lights only one shadow ray per light; without any of these the
//! render is the Whitted render, bit for bit.

use glam::{UVec2, Vec2, Vec3};
use strahl_geometry::{Frame, Intersect, Ray, Sphere, SurfacePoint};
use strahl_sampling::warp::{
    sample_sphere_solid_angle, sphere_solid_angle_pdf, square_to_phong_lobe, square_to_triangle,
};
use strahl_sampling::{Pattern, PixelSampler, strata};
use strahl_scene::{Material, Scene};

use crate::render::{Cancelled, Control, Render};
use crate::stats::RenderStats;
use crate::view::{Emitter, EmitterShape};
use crate::whitted::Whitted;

/// The distributed ray tracer: Whitted's recursion with the blurring dimensions sampled.
///
/// ```
/// use strahl_geometry::PrimitiveList;
/// use strahl_trace::Distributed;
///
/// let scene = strahl_scene::presets::cornell_box();
/// let scene = scene.clone().with_camera(scene.camera().with_resolution(8, 8)).unwrap();
/// let render = Distributed::default().render(&scene, &PrimitiveList::new(scene.primitives().0));
/// assert!(render.stats.drawn.light > 0 && render.stats.drawn.lens == 0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Distributed {
    /// Depth, weights, pixel samples, pattern, seed and tiles, as for [`Whitted`].
    pub base: Whitted,
    /// Shadow rays per shading point and area light.
    pub light_samples: u32,
}

impl Default for Distributed {
    /// 16 jittered samples per pixel, one light sample each.
    fn default() -> Self {
        Self {
            base: Whitted {
                samples_per_pixel: 16,
                pattern: Pattern::Jittered,
                ..Whitted::default()
            },
            light_samples: 1,
        }
    }
}

impl Distributed {
    /// Renders `scene` through `geometry` (built over `scene.primitives()` in order, with the
    /// objects' motion for motion blur: `strahl::geometry_of`).
    ///
    /// # Panics
    /// If `samples_per_pixel` or `light_samples` is 0.
    #[must_use]
    pub fn render(&self, scene: &Scene, geometry: &dyn Intersect) -> Render {
        match self.render_with(scene, geometry, &Control::default()) {
            Ok(r) => r,
            Err(c) => *c.partial,
        }
    }

    /// [`Distributed::render`] with progress reports and cancellation.
    ///
    /// # Errors
    /// [`Cancelled`] (with the partial film) if `control.cancel` was set.
    ///
    /// # Panics
    /// If `samples_per_pixel` or `light_samples` is 0.
    pub fn render_with(
        &self,
        scene: &Scene,
        geometry: &dyn Intersect,
        control: &Control<'_>,
    ) -> Result<Render, Cancelled> {
        assert!(self.light_samples > 0, "light_samples must be at least 1");
        self.base
            .render_frame(scene, geometry, control, Some(self.light_samples))
    }
}

/// A pixel sample's random numbers, drawn only when a dimension is needed.
#[derive(Debug)]
pub(crate) struct Dist {
    pixel: UVec2,
    index: u32,
    seed: u64,
    sampler: Option<PixelSampler>,
    /// Shadow rays per shading point and area light.
    pub(crate) light_samples: u32,
}

impl Dist {
    pub(crate) fn new(pixel: UVec2, index: u32, seed: u64, light_samples: u32) -> Self {
        Self {
            pixel,
            index,
            seed,
            sampler: None,
            light_samples,
        }
    }

    fn sampler(&mut self) -> &mut PixelSampler {
        let (pixel, index, seed) = (self.pixel, self.index, self.seed);
        self.sampler.get_or_insert_with(|| {
            let mut s = PixelSampler::new(pixel, index, seed);
            s.start_dimension(3);
            s
        })
    }

    /// The lens point (dimensions 0 and 1).
    pub(crate) fn lens(&mut self) -> Vec2 {
        let s = self.sampler();
        let keep = s.dimension();
        s.start_dimension(0);
        let u = s.next_2d();
        s.start_dimension(keep);
        u
    }

    /// The shutter instant (dimension 2).
    pub(crate) fn time(&mut self) -> f32 {
        let s = self.sampler();
        let keep = s.dimension();
        s.start_dimension(2);
        let u = s.next_1d();
        s.start_dimension(keep);
        u
    }

    /// The next 2-D point of the recursion's dimensions.
    pub(crate) fn next_2d(&mut self) -> Vec2 {
        self.sampler().next_2d()
    }
}

/// A direction in the cosⁿ lobe around the unit direction `ideal`.
pub(crate) fn glossy(dist: &mut Dist, ideal: Vec3, gloss: f32, stats: &mut RenderStats) -> Vec3 {
    stats.drawn.gloss += 1;
    Frame::from_z(ideal).to_world(square_to_phong_lobe(dist.next_2d(), gloss))
}

/// Direct light from `emitter` at the shading point `at` (normal `n` facing the viewer, eye
/// direction `d`), with `light_samples` stratified shadow rays.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sample_emitter(
    geometry: &dyn Intersect,
    emitter: &Emitter,
    at: &SurfacePoint,
    n: Vec3,
    d: Vec3,
    material: &Material,
    dist: &mut Dist,
    stats: &mut RenderStats,
    time: f32,
) -> Vec3 {
    let k = dist.light_samples;
    // A moving emitter is sampled where it is at the ray's time.
    let shift = time * emitter.motion;
    let grid = strata(k);
    let mut sum = Vec3::ZERO;
    for i in 0..k {
        let u = dist.next_2d();
        let u = Vec2::new(
            ((i % grid.x) as f32 + u.x) / grid.x as f32,
            ((i / grid.x) as f32 + u.y) / grid.y as f32,
        );
        stats.drawn.light += 1;
        let brdf = |l: Vec3| {
            material.diffuse_brdf() + material.phong_brdf(crate::optics::reflect(-l, n).dot(-d))
        };
        match &emitter.shape {
            EmitterShape::Mesh {
                triangles,
                cdf,
                area,
                magnitude,
            } => {
                let t = cdf.partition_point(|&c| c <= u.x).min(cdf.len() - 1);
                let lo = if t == 0 { 0.0 } else { cdf[t - 1] };
                let ux = ((u.x - lo) / (cdf[t] - lo).max(f32::MIN_POSITIVE))
                    .clamp(0.0, 1.0 - f32::EPSILON);
                let tri = &triangles[t];
                let y = tri.point(square_to_triangle(Vec2::new(ux, u.y))) + shift;
                let ny = tri.normal().unwrap_or(Vec3::ZERO);
                let to = y - at.point;
                let r2 = to.length_squared();
                let l = to / r2.sqrt();
                let (cos_x, cos_y) = (n.dot(l), -ny.dot(l));
                if cos_x <= 0.0 || cos_y <= 0.0 || r2 == 0.0 {
                    continue;
                }
                let target = SurfacePoint {
                    point: y,
                    normal: ny,
                    magnitude: *magnitude,
                };
                stats.rays.shadow += 1;
                if !geometry.occluded(&at.spawn_between(&target).with_time(time)) {
                    sum += brdf(l) * emitter.radiance * (cos_x * cos_y / r2 * area);
                }
            }
            EmitterShape::Sphere(s) => {
                let s = &Sphere::new(s.center + shift, s.radius);
                let Some(l) = sample_sphere_solid_angle(u, at.point, s.center, s.radius) else {
                    continue;
                };
                let cos_x = n.dot(l);
                if cos_x <= 0.0 {
                    continue;
                }
                let pdf = sphere_solid_angle_pdf(at.point, s.center, s.radius);
                let probe = Ray::new(at.point, l);
                let Some(t) = s
                    .intersect_roots(&probe)
                    .map(|(t0, t1)| if t0 > 0.0 { t0 } else { t1 })
                else {
                    continue;
                };
                let y = s.project(probe.at(t));
                let target = SurfacePoint {
                    point: y,
                    normal: s.normal(y),
                    magnitude: s.center.abs().max_element() + s.radius,
                };
                stats.rays.shadow += 1;
                if !geometry.occluded(&at.spawn_between(&target).with_time(time)) {
                    sum += brdf(l) * emitter.radiance * (cos_x / pdf);
                }
            }
        }
    }
    sum / k as f32
}
