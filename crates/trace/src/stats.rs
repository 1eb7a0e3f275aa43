//! What a render did: rays by kind, why ray-tree branches and paths stopped, how long paths
//! were, and how long it took.

use std::ops::AddAssign;

use strahl_scene::Unlit;

/// Rays traced, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    /// Eye rays through the pixels.
    pub primary: u64,
    /// Rays toward lights.
    pub shadow: u64,
    /// Ideal (or glossy) reflection rays.
    pub reflection: u64,
    /// Ideal (or glossy) refraction rays.
    pub refraction: u64,
    /// The path tracer's bounces sampled from the local model's BRDF (its diffuse and Phong
    /// lobes): the rays that carry indirect light from diffuse and glossy surfaces.
    pub indirect: u64,
}

/// Photon mapping's photons (see [`crate::photon`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PhotonCounts {
    /// The photons' rays, from the lights and at every bounce.
    pub rays: u64,
    /// Photons that left a light (the density estimate's N_e counts every photon shot,
    /// these and those whose sample carried nothing).
    pub emitted: u64,
    /// Photons stored on surfaces (a photon is stored at every surface with a local model
    /// it reaches after its first bounce).
    pub stored: u64,
    /// Stored photons that fell inside a visible point's radius and counted.
    pub gathered: u64,
}

/// Why branches of the ray tree ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StopCounts {
    /// The ray hit nothing (it returned the background).
    pub no_hit: u64,
    /// A reflection or refraction ray was not traced: the maximum depth was reached.
    pub max_depth: u64,
    /// A reflection or refraction ray was not traced: its weight (the product of the
    /// coefficients along its path) was below the minimum weight (adaptive depth control).
    pub min_weight: u64,
    /// The path tracer: a path ended by Russian roulette.
    pub roulette: u64,
    /// The path tracer: a path ended where nothing scatters it on: a surface that neither
    /// reflects nor transmits, or a direction sampled below the surface or on the wrong side.
    pub absorbed: u64,
}

/// How the points on area lights were drawn (see
/// [`EmitterSampling`](crate::EmitterSampling)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LightMethods {
    /// Uniform in a spherical triangle's solid angle (Arvo), possibly cosine-warped.
    pub spherical_triangle: u64,
    /// Uniform in a spherical rectangle's solid angle (Ureña et al.), possibly cosine-warped.
    pub spherical_rectangle: u64,
    /// Uniform in the cone of directions toward a sphere.
    pub sphere_cone: u64,
    /// Uniform in area (by choice, or where the solid angle is too small for the f32 maps).
    pub area: u64,
    /// A rectangle by area, warped by the bilinear interpolation of the geometry term at its
    /// corners (a small or distant light with
    /// [`EmitterSampling::Projected`](crate::EmitterSampling::Projected)).
    pub bilinear_area: u64,
    /// From the receiver's cosine lobe (where the light fills nearly the whole hemisphere).
    pub cosine: u64,
}

impl AddAssign for LightMethods {
    fn add_assign(&mut self, o: Self) {
        self.spherical_triangle += o.spherical_triangle;
        self.spherical_rectangle += o.spherical_rectangle;
        self.sphere_cone += o.sphere_cone;
        self.area += o.area;
        self.bilinear_area += o.bilinear_area;
        self.cosine += o.cosine;
    }
}

/// Random samples drawn by the distributed tracer, by dimension kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SampleCounts {
    /// Points on the lens (only with an aperture).
    pub lens: u64,
    /// Instants in the shutter interval (only with motion and an open shutter).
    pub time: u64,
    /// Light samples for area lights: per shading point, `light_samples` (per emitter that
    /// can light it, with [`LightSelection::All`](crate::LightSelection::All)).
    pub light: u64,
    /// Light samples for which no emitter could light the point (nothing drawn).
    pub no_light: u64,
    /// How the light samples' points were drawn.
    pub light_methods: LightMethods,
    /// Directions drawn from the BRDF for direct light (multiple importance sampling, or
    /// BRDF sampling alone).
    pub brdf: u64,
    /// Light or BRDF samples (and the path tracer's continuations that found an emitter or
    /// the environment) that contributed with a multiple importance sampling weight strictly
    /// between 0 and 1.
    pub mis_weighted: u64,
    /// Samples dropped because their value was not finite (a guard; 0 in every test).
    pub dropped: u64,
    /// Directions in glossy lobes.
    pub gloss: u64,
    /// The path tracer: the vertices whose path continued, one scattering lobe chosen at
    /// each (the local model's BRDF, the mirror or the transmission).
    pub continuation: u64,
    /// The path tracer: the numbers drawn for Russian roulette.
    pub roulette: u64,
}

impl AddAssign for SampleCounts {
    fn add_assign(&mut self, o: Self) {
        self.lens += o.lens;
        self.time += o.time;
        self.light += o.light;
        self.no_light += o.no_light;
        self.light_methods += o.light_methods;
        self.brdf += o.brdf;
        self.mis_weighted += o.mis_weighted;
        self.dropped += o.dropped;
        self.gloss += o.gloss;
        self.continuation += o.continuation;
        self.roulette += o.roulette;
    }
}

/// The number of bins of [`RenderStats::path_lengths`].
pub const PATH_LENGTH_BINS: usize = 32;

/// Statistics of one render; per-thread counters merged with `+=`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderStats {
    /// Rays by kind.
    pub rays: RayCounts,
    /// Ray-tree stop reasons.
    pub stops: StopCounts,
    /// Pixel samples (camera rays, whatever the anti-aliasing).
    pub samples: u64,
    /// Random samples of the distributed dimensions.
    pub drawn: SampleCounts,
    /// The path tracer: paths by their bounces, bin k holding the paths that traced k rays
    /// after the eye ray (the last bin: [`PATH_LENGTH_BINS`] − 1 or more); all zero for the
    /// other tracers.
    pub path_lengths: [u64; PATH_LENGTH_BINS],
    /// Wall-clock seconds of the render.
    pub wall_seconds: f64,
    /// Set when the scene has no light the tracer can use ([`Scene::unlit`]): the image is
    /// black but for emitters and the background.
    ///
    /// [`Scene::unlit`]: strahl_scene::Scene::unlit
    pub unlit: Option<Unlit>,
    /// Photon mapping: photon rays, photons emitted, stored and gathered; zero for the other
    /// tracers.
    pub photons: PhotonCounts,
}

impl AddAssign for RenderStats {
    fn add_assign(&mut self, o: Self) {
        self.rays.primary += o.rays.primary;
        self.rays.shadow += o.rays.shadow;
        self.rays.reflection += o.rays.reflection;
        self.rays.refraction += o.rays.refraction;
        self.rays.indirect += o.rays.indirect;
        self.photons.rays += o.photons.rays;
        self.photons.emitted += o.photons.emitted;
        self.photons.stored += o.photons.stored;
        self.photons.gathered += o.photons.gathered;
        self.stops.no_hit += o.stops.no_hit;
        self.stops.max_depth += o.stops.max_depth;
        self.stops.min_weight += o.stops.min_weight;
        self.stops.roulette += o.stops.roulette;
        self.stops.absorbed += o.stops.absorbed;
        self.samples += o.samples;
        self.drawn += o.drawn;
        for (a, b) in self.path_lengths.iter_mut().zip(o.path_lengths) {
            *a += b;
        }
        self.wall_seconds += o.wall_seconds;
        self.unlit = self.unlit.or(o.unlit);
    }
}

impl RenderStats {
    /// All rays traced.
    #[must_use]
    pub fn total_rays(&self) -> u64 {
        self.rays.primary
            + self.rays.shadow
            + self.rays.reflection
            + self.rays.refraction
            + self.rays.indirect
            + self.photons.rays
    }

    /// The paths traced by the path tracer (the sum of [`RenderStats::path_lengths`]).
    #[must_use]
    pub fn paths(&self) -> u64 {
        self.path_lengths.iter().sum()
    }

    /// The mean number of bounces of the path tracer's paths (the last bin counted at its
    /// lower bound); 0 without paths.
    #[must_use]
    pub fn mean_path_length(&self) -> f64 {
        let n = self.paths();
        if n == 0 {
            return 0.0;
        }
        let sum: f64 = self
            .path_lengths
            .iter()
            .enumerate()
            .map(|(k, &c)| k as f64 * c as f64)
            .sum();
        sum / n as f64
    }

    /// Counts a path that ended after `bounces` rays past the eye ray.
    pub(crate) fn path_ended(&mut self, bounces: u32) {
        let bin = (bounces as usize).min(PATH_LENGTH_BINS - 1);
        self.path_lengths[bin] += 1;
    }

    /// The statistics as a JSON object: `wall_seconds`, `pixel_samples`, `rays` {`primary`,
    /// `shadow`, `reflection`, `refraction`, `indirect`, `photon`, `total`}, `stops` {`no_hit`,
    /// `max_depth`, `min_weight`, `roulette`, `absorbed`}, `samples` {`lens`, `time`, `light`,
    /// `no_light`, `light_methods` {`spherical_triangle`, `spherical_rectangle`,
    /// `sphere_cone`, `area`, `bilinear_area`, `cosine`}, `brdf`, `mis_weighted`, `dropped`,
    /// `gloss`, `continuation`, `roulette`}, `paths` {`count`, `mean_length`, `lengths` (the
    /// histogram [`RenderStats::path_lengths`])}, `photons` {`emitted`, `stored`, `gathered`},
    /// and `unlit` (`null`, `"no_light"` or
    /// `"point_lights_only"`).
    #[must_use]
    pub fn to_json(&self) -> String {
        let d = &self.drawn;
        let m = &d.light_methods;
        format!(
            "{{\"wall_seconds\": {}, \"pixel_samples\": {}, \"rays\": {{\"primary\": {}, \"shadow\": {}, \"reflection\": {}, \"refraction\": {}, \"indirect\": {}, \"photon\": {}, \"total\": {}}}, \"stops\": {{\"no_hit\": {}, \"max_depth\": {}, \"min_weight\": {}, \"roulette\": {}, \"absorbed\": {}}}, \"samples\": {{\"lens\": {}, \"time\": {}, \"light\": {}, \"no_light\": {}, \"light_methods\": {{\"spherical_triangle\": {}, \"spherical_rectangle\": {}, \"sphere_cone\": {}, \"area\": {}, \"bilinear_area\": {}, \"cosine\": {}}}, \"brdf\": {}, \"mis_weighted\": {}, \"dropped\": {}, \"gloss\": {}, \"continuation\": {}, \"roulette\": {}}}, \"paths\": {{\"count\": {}, \"mean_length\": {}, \"lengths\": [{}]}}, \"photons\": {{\"emitted\": {}, \"stored\": {}, \"gathered\": {}}}, \"unlit\": {}}}",
            self.wall_seconds,
            self.samples,
            self.rays.primary,
            self.rays.shadow,
            self.rays.reflection,
            self.rays.refraction,
            self.rays.indirect,
            self.photons.rays,
            self.total_rays(),
            self.stops.no_hit,
            self.stops.max_depth,
            self.stops.min_weight,
            self.stops.roulette,
            self.stops.absorbed,
            d.lens,
            d.time,
            d.light,
            d.no_light,
            m.spherical_triangle,
            m.spherical_rectangle,
            m.sphere_cone,
            m.area,
            m.bilinear_area,
            m.cosine,
            d.brdf,
            d.mis_weighted,
            d.dropped,
            d.gloss,
            d.continuation,
            d.roulette,
            self.paths(),
            self.mean_path_length(),
            self.path_lengths.map(|c| c.to_string()).join(", "),
            self.photons.emitted,
            self.photons.stored,
            self.photons.gathered,
            self.unlit
                .map_or_else(|| "null".to_owned(), |u| format!("\"{}\"", u.name()))
        )
    }
}
