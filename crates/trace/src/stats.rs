//! What a render did: rays by kind, why ray-tree branches stopped, and how long it took.

use std::ops::AddAssign;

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
}

/// Random samples drawn by the distributed tracer, by dimension kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SampleCounts {
    /// Points on the lens (only with an aperture).
    pub lens: u64,
    /// Instants in the shutter interval (only with motion and an open shutter).
    pub time: u64,
    /// Points on area lights (one per shadow ray to an area light).
    pub light: u64,
    /// Directions in glossy lobes.
    pub gloss: u64,
}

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
    /// Wall-clock seconds of the render.
    pub wall_seconds: f64,
}

impl AddAssign for RenderStats {
    fn add_assign(&mut self, o: Self) {
        self.rays.primary += o.rays.primary;
        self.rays.shadow += o.rays.shadow;
        self.rays.reflection += o.rays.reflection;
        self.rays.refraction += o.rays.refraction;
        self.stops.no_hit += o.stops.no_hit;
        self.stops.max_depth += o.stops.max_depth;
        self.stops.min_weight += o.stops.min_weight;
        self.samples += o.samples;
        self.drawn.lens += o.drawn.lens;
        self.drawn.time += o.drawn.time;
        self.drawn.light += o.drawn.light;
        self.drawn.gloss += o.drawn.gloss;
        self.wall_seconds += o.wall_seconds;
    }
}

impl RenderStats {
    /// All rays traced.
    #[must_use]
    pub fn total_rays(&self) -> u64 {
        self.rays.primary + self.rays.shadow + self.rays.reflection + self.rays.refraction
    }

    /// The statistics as a JSON object: `wall_seconds`, `pixel_samples`, `rays` {`primary`,
    /// `shadow`, `reflection`, `refraction`, `total`}, `stops` {`no_hit`, `max_depth`,
    /// `min_weight`} and `samples` {`lens`, `time`, `light`, `gloss`}.
    #[must_use]
    pub fn to_json(&self) -> String {
        format!(
            "{{\"wall_seconds\": {}, \"pixel_samples\": {}, \"rays\": {{\"primary\": {}, \"shadow\": {}, \"reflection\": {}, \"refraction\": {}, \"total\": {}}}, \"stops\": {{\"no_hit\": {}, \"max_depth\": {}, \"min_weight\": {}}}, \"samples\": {{\"lens\": {}, \"time\": {}, \"light\": {}, \"gloss\": {}}}}}",
            self.wall_seconds,
            self.samples,
            self.rays.primary,
            self.rays.shadow,
            self.rays.reflection,
            self.rays.refraction,
            self.total_rays(),
            self.stops.no_hit,
            self.stops.max_depth,
            self.stops.min_weight,
            self.drawn.lens,
            self.drawn.time,
            self.drawn.light,
            self.drawn.gloss
        )
    }
}
