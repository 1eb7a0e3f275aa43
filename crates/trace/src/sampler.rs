//! The distributed tracer's random numbers for one pixel sample: the padded Sobol' sampler's,
//! or independent values stratified across the pixel's samples; documented on the public
//! [`Distributed::stratified`](crate::Distributed::stratified).

use glam::{UVec2, Vec2};
use strahl_sampling::hash::hash4;
use strahl_sampling::sobol::{SobolPixel, permutation_element};
use strahl_sampling::{PixelSampler, strata};

/// The permutations' tags: light samples, BRDF samples.
const LIGHT_TAG: u64 = 0x4c49_4748_5400;
const BRDF_TAG: u64 = 0x4252_4446_0000;

/// A pixel sample's random numbers.
#[derive(Debug)]
pub(crate) struct Dist {
    pixel: UVec2,
    index: u32,
    seed: u64,
    sampler: Option<PixelSampler>,
    /// The pixel's padded Sobol' sampler, if it is used, and the one of its spp·K points
    /// for the estimators.
    sobol: Option<(SobolPixel, SobolPixel)>,
    /// The next Sobol' dimension, and the current estimator's two.
    next_dimension: u32,
    estimator: (u32, u32),
    /// Samples per shading point of each estimator (light samples per emitter, BRDF
    /// samples).
    pub(crate) light_samples: u32,
    /// Samples per pixel for stratification across them (0: no stratification).
    spp: u32,
    /// Estimators evaluated so far at the eye ray's hit (each gets its own permutations).
    slot: u32,
    /// The last stratum grid: (cells, `strata(cells)`).
    grid: (u32, UVec2),
}

impl Dist {
    pub(crate) fn new(
        pixel: UVec2,
        index: u32,
        seed: u64,
        light_samples: u32,
        spp: u32,
        sobol: Option<u32>,
    ) -> Self {
        Self {
            pixel,
            index,
            seed,
            sampler: None,
            sobol: sobol.map(|n| {
                let s = SobolPixel::new(pixel, n, seed);
                (s, s.with_points(n.saturating_mul(light_samples)))
            }),
            next_dimension: 3,
            estimator: (0, 0),
            light_samples,
            spp,
            slot: 0,
            grid: (1, UVec2::ONE),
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

    /// The lens point (dimensions 0 and 1; Sobol' dimension 1).
    pub(crate) fn lens(&mut self) -> Vec2 {
        if let Some((s, _)) = self.sobol {
            return s.sample_2d(self.index, 1);
        }
        let s = self.sampler();
        let keep = s.dimension();
        s.start_dimension(0);
        let u = s.next_2d();
        s.start_dimension(keep);
        u
    }

    /// The shutter instant (dimension 2).
    pub(crate) fn time(&mut self) -> f32 {
        if let Some((s, _)) = self.sobol {
            return s.sample_1d(self.index, 2);
        }
        let s = self.sampler();
        let keep = s.dimension();
        s.start_dimension(2);
        let u = s.next_1d();
        s.start_dimension(keep);
        u
    }

    /// The next 2-D point of the recursion's dimensions.
    pub(crate) fn next_2d(&mut self) -> Vec2 {
        if let Some((s, _)) = self.sobol {
            let d = self.next_dimension;
            self.next_dimension += 1;
            return s.sample_2d(self.index, d);
        }
        self.sampler().next_2d()
    }

    /// [`Dist::stratified`] from the pixel's Sobol' sampler `s` of spp·K points: the
    /// estimator's K samples are points i·K + k.
    fn sobol_estimator(&mut self, s: SobolPixel, k: u32, choice: bool) -> (f32, Vec2) {
        if k == 0 {
            self.estimator = (self.next_dimension, self.next_dimension + 1);
            self.next_dimension += 2;
        }
        let j = self.index.wrapping_mul(self.light_samples).wrapping_add(k);
        let point = s.sample_2d(j, self.estimator.0);
        let one = if choice {
            s.sample_1d(j, self.estimator.1)
        } else {
            0.0
        };
        (one, point)
    }

    /// The 1-D and 2-D numbers of sample `k` of a `light_samples`-sample estimator at a hit
    /// of depth `depth` (see [`Distributed::stratified`](crate::Distributed::stratified)); `tag` tells estimators apart. Without `choice`,
    /// no 1-D number is drawn (0 is returned).
    fn stratified(&mut self, k: u32, depth: u32, tag: u64, choice: bool) -> (f32, Vec2) {
        if let Some((_, s)) = self.sobol {
            return self.sobol_estimator(s, k, choice);
        }
        let big_k = self.light_samples;
        let jitter = self.next_2d();
        let jitter_1d = if choice {
            self.sampler().next_1d()
        } else {
            0.0
        };
        let across = depth == 0 && self.spp > 0 && self.index < self.spp;
        let n = if across { self.spp * big_k } else { big_k };
        let cell = |me: &Self, t: u64| {
            if !across {
                return k;
            }
            let salt = hash4(
                u64::from(me.pixel.x),
                u64::from(me.pixel.y),
                me.seed,
                t + 2 * u64::from(me.slot),
            ) as u32;
            permutation_element(me.index, me.spp, salt) * big_k + k
        };
        let top = 1.0 - f32::EPSILON / 2.0;
        if self.grid.0 != n {
            self.grid = (n, strata(n));
        }
        let grid = self.grid.1;
        let c = cell(self, tag);
        let point = Vec2::new(
            ((c % grid.x) as f32 + jitter.x) / grid.x as f32,
            ((c / grid.x) as f32 + jitter.y) / grid.y as f32,
        )
        .min(Vec2::splat(top));
        let one = if choice {
            ((cell(self, tag + 1) as f32 + jitter_1d) / n as f32).min(top)
        } else {
            0.0
        };
        (one, point)
    }

    /// The numbers of light sample `k`: which emitter (if `choice`), where on it.
    pub(crate) fn light(&mut self, k: u32, depth: u32, choice: bool) -> (f32, Vec2) {
        self.stratified(k, depth, LIGHT_TAG, choice)
    }

    /// The numbers of BRDF sample `k` (which lobe if `choice`, where in it).
    pub(crate) fn brdf(&mut self, k: u32, depth: u32, choice: bool) -> (f32, Vec2) {
        self.stratified(k, depth, BRDF_TAG, choice)
    }

    /// Moves to the next estimator's permutations (after each emitter with
    /// [`LightSelection::All`](crate::LightSelection::All), after each shading point's
    /// direct light).
    pub(crate) fn next_slot(&mut self, depth: u32) {
        if depth == 0 {
            self.slot += 1;
        }
    }
}
