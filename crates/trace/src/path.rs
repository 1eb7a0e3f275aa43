//! Path tracing: Kajiya, "The Rendering Equation" (SIGGRAPH 1986), made of the distributed
//! tracer's parts. The radiance leaving a surface is its emission plus the light it reflects
//! from every direction,
//!
//! ```text
//! L(x, ω_o) = L_e(x, ω_o) + ∫ f(x, ω, ω_o) L(y(x, ω), −ω) cos θ dω,
//! ```
//!
//! with y(x, ω) the first surface along ω. [`PathTracer`] estimates it along one random path per
//! pixel sample, x₀ (the eye ray's hit), x₁, x₂, …:
//!
//! ```text
//! L ≈ Σₖ Tₖ (w_k L_e(xₖ) + L_d(xₖ)),   T₀ = 1,   Tₖ₊₁ = Tₖ · f cos θ / (P p_B)  (the local model)
//!                                                       or Tₖ · k / P        (mirror, glass)
//!                                                       and / q               (the roulette)
//! ```
//!
//! - **The direct light L_d at each vertex** is the distributed tracer's estimator
//!   ([`DirectLight`](crate::DirectLight)): light samples through the light tree, uniform in
//!   solid angle and cosine-warped, and the environment's. The BRDF sample it is combined with
//!   by multiple importance sampling (Veach and Guibas 1995, the power heuristic) is the
//!   path's continuation itself: the K light samples take w_L = (K p_L)²/((K p_L)² + (P p_B)²),
//!   and emission that the next ray finds, w_k = (P p_B)²/((K p_L)² + (P p_B)²), so that
//!   nothing is counted twice and every bounce's ray serves twice. Where the estimator lets
//!   the light samples carry an emitter alone (a diffuse point under a small light, see
//!   [`Strategy::Mis`](crate::Strategy::Mis)), emission found by the continuation is not
//!   counted (w_k = 0); with [`Strategy::Brdf`](crate::Strategy::Brdf) only the
//!   continuation finds it (w_k = 1). Emission seen by the eye ray, a mirror, glass or a
//!   glossy ray counts whole (w = 1): no light sample covers those directions. Point lights
//!   take one shadow ray each.
//! - **One lobe per vertex.** The surface's lobes — the local model (ρ/π and the normalised
//!   Phong lobe), the mirror k_r and the transmission k_t — are chosen with probabilities P
//!   in proportion to their albedos (the mean channel of ρ + kₛ, k_r, k_t); the local model's
//!   direction from its lobes (cosine-weighted for ρ, the cosⁿ lobe for kₛ, density p_B),
//!   the mirror's and the glass's ideal or, with gloss, in the distributed tracer's glossy
//!   lobe. With [`Whitted::fresnel`](crate::Whitted::fresnel), glass reflects k_r + F k_t
//!   and transmits (1 − F) k_t, so it splits by the Fresnel reflectance F as Mitsuba's
//!   `dielectric` does (total internal reflection sends all of k_t to the mirror). The path
//!   does not branch.
//! - **Russian roulette** (Arvo and Kirk, "Particle Transport and Image Synthesis",
//!   SIGGRAPH 1990) ends paths without a depth cap, so the estimate has no truncation bias:
//!   after [`Roulette::depth`] bounces a path goes on with probability
//!   q = min(maxᶜ Tᶜ / t, q_max) (t the [`Roulette::threshold`], q_max the [`Roulette::cap`])
//!   and its throughput becomes T / q, which leaves the expectation unchanged. t = 1 and
//!   q_max = 0.95 is Mitsuba 3's rule, t = 1, q_max = 1 pbrt-v4's; a smaller t lets paths of
//!   throughput above t go on untouched, and the survivors of those below come back to about
//!   t, not 1: less variance for longer paths. The cap ends every path eventually, even
//!   between perfect mirrors. The default, t = 0.1 from the sixth bounce with Mitsuba's cap,
//!   gave the furnace a third of the RMS error of Mitsuba's rule at equal samples (0.30 %
//!   against 0.84 %, 64 spp), and the Cornell box 4 % less MSE × time for 13 % more time per
//!   sample (3.49 bounces a path against 3.05; `cargo bench --bench path -- settings`).
//!   [`Whitted::max_depth`](crate::Whitted::max_depth) remains as an optional cap on the
//!   bounces (`u32::MAX`, the default: none; a cap is biased, light beyond it is lost: 0 is
//!   the direct light alone, and D is Mitsuba's `max_depth` D + 2); at the last vertex a cap
//!   allows, the direct light is the distributed tracer's estimate, with its own BRDF samples.
//!   The adaptive depth control [`Whitted::min_weight`](crate::Whitted::min_weight) is not
//!   used (the roulette does its work without bias), nor is the scene's ambient term (Whitted's
//!   stand-in for the indirect light traced here).
//!
//! Everything else is the distributed tracer's: the camera's thin lens and shutter, textures,
//! shading normals (cosines about the shading normal, sides by the geometric one: a direction
//! below the geometric surface ends the path), alpha cut-outs, the environment, parts and the
//! film. Each pixel sample's numbers come from the distributed tracer's sampler, in the order
//! the path asks for them: at each vertex the estimators' dimensions as at the distributed
//! tracer's, then one 2-D point for the lobe and the roulette (where either has a choice) and
//! one for the direction. Images are therefore bit-identical for any thread count, tile size
//! and split into parts.

use strahl_geometry::Intersect;
use strahl_scene::Scene;

use crate::distributed::Distributed;
use crate::render::{Cancelled, Control, Render};
use crate::whitted::Whitted;

/// Russian roulette on a path's throughput (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Roulette {
    /// The bounces traced before the roulette plays.
    pub depth: u32,
    /// The throughput t below which a path's survival probability falls (q = max T / t).
    pub threshold: f32,
    /// The largest survival probability q_max ∈ (0, 1]: below 1, every path ends eventually.
    pub cap: f32,
}

impl Roulette {
    /// Mitsuba 3's rule (its `path` integrator): from depth 5, q = min(max T, 0.95).
    pub const MITSUBA: Self = Self {
        depth: 5,
        threshold: 1.0,
        cap: 0.95,
    };
}

impl Default for Roulette {
    /// Mitsuba's depth and cap with a threshold of 0.1: from the sixth bounce on, survival
    /// probability min(max T / 0.1, 0.95).
    fn default() -> Self {
        Self {
            depth: 5,
            threshold: 0.1,
            cap: 0.95,
        }
    }
}

/// The path tracer (Kajiya 1986): the distributed tracer's vertex — its direct-light
/// estimator, sampler, camera and materials — followed from bounce to bounce along one path,
/// ended by Russian roulette. See the [module docs](self).
///
/// ```
/// use strahl_geometry::PrimitiveList;
/// use strahl_trace::PathTracer;
///
/// let scene = strahl_scene::presets::cornell_box().with_resolution(8, 8).unwrap();
/// let render = PathTracer::default().render(&scene, &PrimitiveList::new(scene.primitives().0));
/// // Light reaches the ceiling only by bounces: every path went on past its first hit.
/// assert!(render.stats.rays.indirect > 0 && render.stats.paths() == render.stats.samples);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathTracer {
    /// The distributed tracer's settings: pixel samples, pattern, seed, tiles, part, light
    /// samples and direct light, Fresnel; `base.base.max_depth` caps the bounces (`u32::MAX`:
    /// no cap), `base.base.min_weight` is not used.
    pub base: Distributed,
    /// When paths end.
    pub roulette: Roulette,
}

impl Default for PathTracer {
    /// The distributed tracer's defaults (16 Sobol' samples per pixel) with one light sample
    /// per vertex, no depth cap, [`Roulette::default`]. One light sample, as Mitsuba takes:
    /// on the Cornell box two gave 1 % less RMSE for 28 % more time (MSE × time 7.45·10⁻⁵
    /// against 9.29·10⁻⁵ at 64 spp; `cargo bench --bench path -- mitsuba`).
    fn default() -> Self {
        let d = Distributed::default();
        Self {
            base: Distributed {
                base: Whitted {
                    max_depth: u32::MAX,
                    min_weight: 0.0,
                    ..d.base
                },
                light_samples: 1,
                ..d
            },
            roulette: Roulette::default(),
        }
    }
}

impl PathTracer {
    /// Renders `scene` through `geometry` (built over `scene.primitives()` in order, with the
    /// objects' motion: `strahl::geometry_of`).
    ///
    /// # Panics
    /// If `samples_per_pixel` or `light_samples` is 0, or the roulette's cap is not in
    /// (0, 1] or its threshold not positive.
    #[must_use]
    pub fn render(&self, scene: &Scene, geometry: &dyn Intersect) -> Render {
        match self.render_with(scene, geometry, &Control::default()) {
            Ok(r) => r,
            Err(c) => *c.partial,
        }
    }

    /// [`PathTracer::render`] with progress reports and cancellation.
    ///
    /// # Errors
    /// [`Cancelled`] (with the partial film) if `control.cancel` was set.
    ///
    /// # Panics
    /// As [`PathTracer::render`].
    pub fn render_with(
        &self,
        scene: &Scene,
        geometry: &dyn Intersect,
        control: &Control<'_>,
    ) -> Result<Render, Cancelled> {
        let r = self.roulette;
        assert!(
            r.cap > 0.0 && r.cap <= 1.0,
            "the roulette's cap must be in (0, 1]"
        );
        assert!(
            r.threshold > 0.0 && r.threshold.is_finite(),
            "the roulette's threshold must be positive"
        );
        self.base
            .frame_with(scene, geometry, control, None, Some(self.roulette))
    }
}
