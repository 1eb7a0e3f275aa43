//! Distributed ray tracing: Cook, Porter and Carpenter, "Distributed Ray Tracing"
//! (SIGGRAPH 1984). Ideal reflection and refraction look unreal; the rays are distributed over
//! the dimensions that blur, and averaged:
//!
//! - **soft shadows:** each shading point estimates the direct light of the area lights by
//!   `light_samples` light samples (each choosing one emitter through the light tree, and a
//!   point on it uniformly in solid angle, warped by the cosine at the point), combined by
//!   multiple importance sampling with as many BRDF samples where those pay; see
//!   [`DirectLight`] for the estimator, its settings and the papers. The estimate is of the
//!   radiometric direct illumination
//!
//!   ```text
//!   L_d = ∫ f(x, ω) L_e V cos θ_x dω = ∫_A f L_e V cos θ_x cos θ_y / |x − y|² dA_y,
//!   ```
//!
//!   unbiased, with bounded weights next to a light (where sampling by area, 1/r², is not);
//! - **glossy reflection and refraction:** materials with `gloss` n > 0 reflect and refract
//!   one ray per hit into a cosⁿ lobe around the ideal direction (density (n + 1)/(2π) cosⁿ,
//!   so the estimate of `k ∫ p(ω) L(ω) dω` is `k L(ω_sampled)`); a sampled direction on the
//!   wrong side of the surface contributes nothing;
//! - **depth of field:** the camera's thin lens, one lens point per pixel sample;
//! - **motion blur:** one instant of the shutter per pixel sample, when something moves and the
//!   shutter is open over an interval;
//! - **the environment** ([`strahl_scene::Environment`]): light from far away, estimated at
//!   each shading point by `light_samples` directions drawn from the image in proportion to
//!   luminance × sin θ (piecewise constant per texel, mixed with 10 % uniform directions so
//!   every direction that carries light has a density) and as many BRDF samples, weighted by
//!   the power heuristic; a uniform environment by the BRDF samples alone (for a Lambertian
//!   point they are exact: `f L cos θ / p = ρ L`). Shadow rays go to infinity. Rays that escape
//!   see the environment in place of the background.
//!
//! Shading normals, textures, vertex colours and alpha cut-outs follow the scene
//! ([`strahl_scene::mesh`], [`strahl_scene::material`]): the shading normal gives the cosines,
//! the BRDF and the ideal directions, the geometric normal decides the sides (no light below
//! the geometric surface, a mirror or refracted direction on the wrong side taken about the
//! geometric normal), and textures are looked up with the footprint of the camera ray's cone
//! (Akenine-Möller et al., "Texture Level of Detail Strategies for Real-Time Ray Tracing",
//! Ray Tracing Gems, ch. 20, 2019: the distance times the angle of one camera sample, the
//! pixel's divided by √spp, over the cosine; deeper rays take level 0). The Whitted tracer
//! does the same, with the environment as an unoccluded ambient term (its irradiance E(n)/π
//! by spherical harmonics).
//!
//! Each pixel sample draws its numbers from the padded Owen-scrambled Sobol' sampler (with
//! [`Pattern::Sobol`], the default; `strahl_sampling::sobol`), or from its own independent
//! `PixelSampler` (pixel, sample index, seed), stratified across the pixel's samples (the
//! other patterns, see [`Distributed::stratified`]): the lens, the time, then the numbers of
//! each light sample, BRDF sample and glossy bounce, in the order the recursion needs them. Nothing is drawn that a
//! scene does not need: without an aperture no lens samples, without motion no time samples,
//! without gloss only ideal rays, with point lights only one shadow ray per light, without a
//! Phong lobe or large lights no BRDF samples, with one area light no choice among lights;
//! without any of these the render is the Whitted render, bit for bit.

use strahl_geometry::Intersect;
use strahl_sampling::Pattern;
use strahl_scene::Scene;

use crate::light::DirectLight;
use crate::path::Roulette;
use crate::render::{Cancelled, Control, Render};
use crate::view::DistSettings;
use crate::whitted::Whitted;

/// The distributed ray tracer (Cook, Porter and Carpenter 1984): Whitted's recursion with the
/// blurring dimensions sampled — soft shadows (the direct light of area lights, see
/// [`DirectLight`]), glossy reflection and refraction, depth of field, motion blur.
///
/// ```
/// use strahl_geometry::PrimitiveList;
/// use strahl_trace::Distributed;
///
/// let scene = strahl_scene::presets::cornell_box();
/// let scene = scene.clone().with_resolution(8, 8).unwrap();
/// let render = Distributed::default().render(&scene, &PrimitiveList::new(scene.primitives().0));
/// assert!(render.stats.drawn.light > 0 && render.stats.drawn.lens == 0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Distributed {
    /// Depth, weights, pixel samples, pattern, seed and tiles, as for [`Whitted`].
    pub base: Whitted,
    /// Light samples K per shading point (each choosing one area light, or K per area light
    /// with [`LightSelection::All`](crate::LightSelection::All)), and as many BRDF samples
    /// where multiple importance sampling uses them.
    pub light_samples: u32,
    /// Stratify the light and BRDF samples of the eye rays' hits across the pixel's samples:
    /// the `spp · light_samples` points of a pixel go one to each cell of a
    /// `strata(spp · K)` grid, pixel sample i taking the cells of a per-pixel random
    /// permutation π(i) (Kensler 2013, "Correlated Multi-Jittered Sampling"), and the 1-D
    /// choices (which light, which lobe) to the spp · K intervals of [0, 1) under another,
    /// so that film position, choice and point stay independent and the estimate unbiased.
    /// Deeper bounces and adaptive supersampling draw independent points. `false`: every
    /// sample independent (the plain Monte Carlo estimator, error ∝ 1/√spp).
    ///
    /// With [`Pattern::Sobol`] (the default) this field has no effect: every dimension, at
    /// every depth, is one of the Sobol' sampler's, whose spp (times K for the light and
    /// BRDF samples) points per pixel and dimension are a scrambled (0, m, 2)-net. Its
    /// dimensions: 0 the film position (the pattern's), 1 the lens, 2 the time, then one per
    /// 2-D draw of the recursion (a glossy bounce) and two per estimator (its points and its
    /// 1-D choices of light or lobe), in the order the recursion asks for them; the K samples
    /// of an estimator in pixel sample i are points i·K + k of their dimension's spp·K.
    pub stratified: bool,
    /// How the direct light of area lights is estimated: strategy, emitter selection, point
    /// sampling (see [`DirectLight`]).
    pub direct: DirectLight,
}

impl Default for Distributed {
    /// 16 samples per pixel from the padded Owen-scrambled Sobol' sampler
    /// ([`Pattern::Sobol`]), two light samples each.
    ///
    /// Chosen by `cargo bench --bench distributed` (AMD EPYC, AVX2, 2 threads), MSE × time
    /// against the jittered pattern with one light sample (the default until 2026-12): on the
    /// Cornell box's direct light 0.35–0.57 of it from 16 to 1024 spp and 0.36–0.64 of
    /// Mitsuba 3's (0.5 or less up to 256 spp); on a glossy floor 0.32–0.38; through a thin
    /// lens, where the lens and not the light carries the error, 0.75–0.90 (one light
    /// sample: 0.61–0.66).
    fn default() -> Self {
        Self {
            base: Whitted {
                samples_per_pixel: 16,
                pattern: Pattern::Sobol,
                ..Whitted::default()
            },
            light_samples: 2,
            stratified: true,
            direct: DirectLight::default(),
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
        self.frame(scene, geometry, control, None)
    }

    fn frame(
        &self,
        scene: &Scene,
        geometry: &dyn Intersect,
        control: &Control<'_>,
        ambient: Option<&dyn crate::Ambient>,
    ) -> Result<Render, Cancelled> {
        self.frame_with(scene, geometry, control, ambient, None)
    }

    /// The distributed tracer's frame, or with `path` the path tracer's.
    pub(crate) fn frame_with(
        &self,
        scene: &Scene,
        geometry: &dyn Intersect,
        control: &Control<'_>,
        ambient: Option<&dyn crate::Ambient>,
        path: Option<Roulette>,
    ) -> Result<Render, Cancelled> {
        assert!(self.light_samples > 0, "light_samples must be at least 1");
        let stratified = self.stratified && self.base.adaptive.is_none();
        let spp = if stratified {
            self.base.samples_per_pixel
        } else {
            0
        };
        let sobol = (self.base.pattern == Pattern::Sobol && self.base.adaptive.is_none())
            .then_some(self.base.samples_per_pixel);
        let dist = DistSettings {
            light_samples: self.light_samples,
            spp,
            sobol,
            direct: self.direct,
            path,
        };
        self.base
            .render_frame(scene, geometry, control, Some(dist), ambient)
    }

    /// [`Distributed::render_with`] with a per-point `ambient` term in place of the scene's
    /// constant one (see [`Ambient`](crate::Ambient)).
    ///
    /// # Errors
    /// [`Cancelled`] (with the partial film) if `control.cancel` was set.
    ///
    /// # Panics
    /// If `samples_per_pixel` or `light_samples` is 0.
    pub fn render_with_ambient(
        &self,
        scene: &Scene,
        geometry: &dyn Intersect,
        ambient: &dyn crate::Ambient,
        control: &Control<'_>,
    ) -> Result<Render, Cancelled> {
        self.frame(scene, geometry, control, Some(ambient))
    }
}
