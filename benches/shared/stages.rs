//! Where a pixel sample's time goes, for a tracer whose inner stages are not public: the
//! render is timed whole, then the stages whose code is public are timed alone on the same
//! work, and what is left is the tracer's own (shading, light and BRDF sampling, the
//! recursion's or the path's bookkeeping):
//!
//! - **camera**: the film offsets of every pixel and its camera rays;
//! - **sampler**: the 2-D numbers the tracer drew per sample (`pairs`: light, BRDF, glossy,
//!   lens and path samples), from the independent sampler or, with [`Pattern::Sobol`], the
//!   padded Sobol' one;
//! - **closest** and **shadow**: the rays the render traced (recorded by a wrapper around
//!   the BVH in a first render), traced again alone;
//! - **film**: adding every sample to the tiles;
//! - **rest**: the render's time minus the above.
//!
//! Each stage is the median of 5 runs; ns per sample = seconds × threads / samples (CPU time
//! per sample, so that 1 and 2 threads compare).

use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;
use strahl::bvh::Accelerator;
use strahl::geometry::{Hit, Intersect, Ray};
use strahl::glam::{UVec2, Vec2, Vec3};
use strahl::sampling::sobol::SobolPixel;
use strahl::sampling::{Pattern, PixelPattern, PixelSampler};
use strahl::scene::{FilmTile, Scene, TileRect};
use strahl::trace::{Render, RenderStats};

use crate::measure::median;

/// The BVH, recording every ray it is asked about.
struct Recorder<'a> {
    inner: &'a Accelerator,
    closest: Mutex<Vec<Ray>>,
    shadow: Mutex<Vec<Ray>>,
}

impl Intersect for Recorder<'_> {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.closest.lock().expect("not poisoned").push(*ray);
        self.inner.intersect(ray)
    }
    fn occluded(&self, ray: &Ray) -> bool {
        self.shadow.lock().expect("not poisoned").push(*ray);
        self.inner.occluded(ray)
    }
}

fn time5(mut f: impl FnMut()) -> f64 {
    median(
        (0..5)
            .map(|_| {
                let s = Instant::now();
                f();
                s.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

/// What a tracer renders, for [`stages`].
pub(crate) struct Work<'a> {
    pub(crate) scene: &'a Scene,
    pub(crate) geometry: &'a Accelerator,
    /// Renders the scene through the given geometry.
    pub(crate) render: &'a (dyn Fn(&dyn Intersect) -> Render + Sync),
    pub(crate) pattern: Pattern,
    pub(crate) spp: u32,
    pub(crate) seed: u64,
    /// The Sobol' sampler's points per dimension of the estimators (spp × light samples).
    pub(crate) points: u32,
    pub(crate) tile_size: u32,
    /// The 2-D numbers a render drew, from its statistics.
    pub(crate) pairs: fn(&RenderStats) -> u64,
}

/// The names of [`stages`]' values.
pub(crate) const COLUMNS: &str = "total | camera | sampler | closest | shadow | film | rest \
                                  | closest rays / sample | shadow rays / sample";

/// The stages' ns per sample on `threads` threads: total, camera, sampler, closest, shadow,
/// film, rest; then closest and shadow rays per sample.
pub(crate) fn stages(w: &Work<'_>, threads: usize) -> Vec<f64> {
    let cam = w.scene.camera();
    let (width, h) = (cam.width(), cam.height());
    let spp = w.spp;
    let recorder = Recorder {
        inner: w.geometry,
        closest: Mutex::new(Vec::new()),
        shadow: Mutex::new(Vec::new()),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    let recorded = pool.install(|| (w.render)(&recorder));
    let (closest, shadow) = (
        recorder.closest.into_inner().expect("not poisoned"),
        recorder.shadow.into_inner().expect("not poisoned"),
    );
    let samples = recorded.stats.samples;
    // The 2-D draws per sample on average; sample s draws ⌊(s + 1)·a⌋ − ⌊s·a⌋ of them.
    let pairs_per_sample = (w.pairs)(&recorded.stats) as f64 / samples.max(1) as f64;
    let pairs = |s: u64| {
        ((s + 1) as f64 * pairs_per_sample).floor() as u32
            - (s as f64 * pairs_per_sample).floor() as u32
    };
    let pattern = PixelPattern::new(w.pattern, spp, w.seed);
    pool.install(|| {
        let total = time5(|| {
            std::hint::black_box((w.render)(w.geometry));
        });
        let rays = cam.rays();
        let camera = time5(|| {
            (0..h).into_par_iter().for_each(|y| {
                let mut offsets = vec![Vec2::ZERO; spp as usize];
                for x in 0..width {
                    pattern.fill(UVec2::new(x, y), &mut offsets);
                    for o in &offsets {
                        let film = Vec2::new(x as f32, y as f32) + *o;
                        std::hint::black_box(rays.ray(film, Vec2::splat(0.5), 0.0));
                    }
                }
            });
        });
        let sobol = w.pattern == Pattern::Sobol;
        let sampler = time5(|| {
            (0..h).into_par_iter().for_each(|y| {
                for x in 0..width {
                    let p = UVec2::new(x, y);
                    for k in 0..spp {
                        let n = pairs(u64::from((y * width + x) * spp + k));
                        if sobol {
                            let s = SobolPixel::new(p, w.points, w.seed);
                            for j in 0..n {
                                std::hint::black_box(s.sample_2d(k, 3 + j));
                            }
                        } else {
                            let mut s = PixelSampler::new(p, k, w.seed);
                            s.start_dimension(3);
                            for _ in 0..n {
                                std::hint::black_box(s.next_2d());
                            }
                        }
                    }
                }
            });
        });
        let trace = |rays: &[Ray], shadow: bool| {
            time5(|| {
                rays.par_chunks(4096).for_each(|c| {
                    for r in c {
                        if shadow {
                            std::hint::black_box(w.geometry.occluded(r));
                        } else {
                            std::hint::black_box(w.geometry.intersect(r));
                        }
                    }
                });
            })
        };
        let (tc, ts) = (trace(&closest, false), trace(&shadow, true));
        let film = time5(|| {
            let rects: Vec<TileRect> = strahl::scene::Film::new(width, h)
                .tiles(w.tile_size)
                .collect();
            rects.par_iter().for_each(|r| {
                let mut t = FilmTile::new(*r);
                for y in r.y0..r.y0 + r.height {
                    for x in r.x0..r.x0 + r.width {
                        for k in 0..spp {
                            t.add_sample(x, y, Vec3::splat(k as f32));
                        }
                    }
                }
                std::hint::black_box(t);
            });
        });
        let parts = [camera, sampler, tc, ts, film];
        let rest = total - parts.iter().sum::<f64>();
        let scale = threads as f64 * 1e9 / samples as f64;
        let mut v = vec![total * scale];
        v.extend(parts.iter().map(|p| p * scale));
        v.push(rest * scale);
        v.push(closest.len() as f64 / samples as f64);
        v.push(shadow.len() as f64 / samples as f64);
        v
    })
}
