//! The image loop shared by the tracers: tiles rendered in parallel into a film, each pixel's
//! samples a function of the pixel alone, so the image is bit-identical for any thread count
//! and tile order; progress reported through a callback, and cancellation.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use glam::{UVec2, Vec2, Vec3};
use strahl_geometry::{Intersect, Ray};
use strahl_sampling::PixelPattern;
use strahl_scene::{Film, FilmTile, Image, LightUse, Scene, TileRect};

use crate::recursion::Trace;
use crate::sampler::Dist;
use crate::stats::RenderStats;
use crate::tree::{RayKind, RayTree};
use crate::view::{DistSettings, View};
use crate::whitted::{Adaptive, Whitted};

/// How far a render has come: tiles done out of all.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Tiles finished.
    pub tiles_done: usize,
    /// Tiles in the image.
    pub tiles_total: usize,
}

/// How a caller follows and stops a render. The library never prints.
#[derive(Clone, Copy, Default)]
pub struct Control<'a> {
    /// Called after each finished tile (from the rendering threads).
    pub progress: Option<&'a (dyn Fn(Progress) + Sync)>,
    /// Set to true to stop the render; tiles in flight finish.
    pub cancel: Option<&'a AtomicBool>,
}

impl std::fmt::Debug for Control<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Control")
            .field("progress", &self.progress.is_some())
            .field("cancel", &self.cancel)
            .finish()
    }
}

/// The render was cancelled; what was done so far is in `partial`.
#[derive(Debug)]
pub struct Cancelled {
    /// The tiles finished before the cancellation.
    pub partial: Box<Render>,
}

/// A finished render.
#[derive(Clone, Debug)]
pub struct Render {
    /// The accumulated radiance.
    pub film: Film,
    /// What it took.
    pub stats: RenderStats,
}

impl Render {
    /// The image: each pixel's mean radiance ([`Film::to_image`]). The rasterizer's render
    /// holds its image as a field, `strahl_raster::Render::image`; here the film keeps the
    /// sums (radiance, its square, the count) and the image is made from them.
    #[must_use]
    pub fn image(&self) -> Image {
        self.film.to_image()
    }
}

impl Whitted {
    /// Renders `scene` through `geometry`, which must have been built over
    /// `scene.primitives()` in that order (e.g. `strahl_bvh::Accelerator::new`).
    ///
    /// # Panics
    /// If `samples_per_pixel` is 0.
    #[must_use]
    pub fn render(&self, scene: &Scene, geometry: &dyn Intersect) -> Render {
        match self.render_with(scene, geometry, &Control::default()) {
            Ok(r) => r,
            Err(c) => *c.partial,
        }
    }

    /// [`Whitted::render`] with progress reports and cancellation.
    ///
    /// # Errors
    /// [`Cancelled`] (with the partial film) if `control.cancel` was set.
    ///
    /// # Panics
    /// If `samples_per_pixel` is 0.
    pub fn render_with(
        &self,
        scene: &Scene,
        geometry: &dyn Intersect,
        control: &Control<'_>,
    ) -> Result<Render, Cancelled> {
        self.render_frame(scene, geometry, control, None, None)
    }

    /// [`Whitted::render_with`] with a per-point `ambient` term in place of the scene's
    /// constant one (see [`Ambient`](crate::Ambient)).
    ///
    /// # Errors
    /// [`Cancelled`] (with the partial film) if `control.cancel` was set.
    ///
    /// # Panics
    /// If `samples_per_pixel` is 0.
    pub fn render_with_ambient(
        &self,
        scene: &Scene,
        geometry: &dyn Intersect,
        ambient: &dyn crate::Ambient,
        control: &Control<'_>,
    ) -> Result<Render, Cancelled> {
        self.render_frame(scene, geometry, control, None, Some(ambient))
    }

    /// The image loop of both tracers: `dist` is `Some` for the distributed one.
    pub(crate) fn render_frame(
        &self,
        scene: &Scene,
        geometry: &dyn Intersect,
        control: &Control<'_>,
        dist: Option<DistSettings>,
        ambient: Option<&dyn crate::Ambient>,
    ) -> Result<Render, Cancelled> {
        let start = Instant::now();
        let mut view = View::new(scene, geometry, dist);
        view.ambient = ambient;
        let cam = scene.camera();
        let film = Film::new(cam.width(), cam.height());
        let pattern = PixelPattern::new(self.pattern, self.samples_per_pixel, self.seed);
        let part = self.part;
        let rects: Vec<TileRect> = film
            .tiles(self.tile_size.max(1))
            .enumerate()
            .filter(|&(t, _)| part.has_tile(t))
            .map(|(_, r)| r)
            .collect();
        let samples = part.samples(pattern.samples_per_pixel());
        let width = cam.width() as usize;
        let done = AtomicUsize::new(0);
        let total = rects.len();
        let cancelled = || control.cancel.is_some_and(|c| c.load(Ordering::Relaxed));
        let tile = |rect: &TileRect| -> Option<(FilmTile, RenderStats)> {
            if cancelled() {
                return None;
            }
            let mut out = FilmTile::new(*rect);
            let mut stats = RenderStats::default();
            let mut offsets = vec![Vec2::ZERO; pattern.samples_per_pixel() as usize];
            for y in rect.y0..rect.y0 + rect.height {
                for x in rect.x0..rect.x0 + rect.width {
                    match self.adaptive {
                        None => {
                            pattern.fill(UVec2::new(x, y), &mut offsets);
                            for k in samples.clone() {
                                let px = UVec2::new(x, y);
                                let film = Vec2::new(x as f32, y as f32) + offsets[k as usize];
                                let l = self.sample(&view, film, px, k, &mut stats, None, None);
                                out.add_sample(x, y, l);
                            }
                        }
                        Some(_) if !part.has_pixel(y as usize * width + x as usize) => {}
                        Some(a) => {
                            let l = self.adaptive_pixel(
                                &view,
                                a,
                                Vec2::new(x as f32, y as f32),
                                &mut stats,
                            );
                            out.add_sample(x, y, l);
                        }
                    }
                }
            }
            let k = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(p) = control.progress {
                p(Progress {
                    tiles_done: k,
                    tiles_total: total,
                });
            }
            Some((out, stats))
        };
        // Each tile is added to the film as soon as it is done (the integer sums make the
        // result independent of the order), so at most one tile per thread is held besides
        // the film.
        let sum = std::sync::Mutex::new((film, RenderStats::default(), true));
        let add = |t: Option<(FilmTile, RenderStats)>| {
            let mut sum = sum
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            match t {
                Some((t, s)) => {
                    sum.0.merge(&t);
                    sum.1 += s;
                }
                None => sum.2 = false,
            }
        };
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            rects.par_iter().for_each(|r| add(tile(r)));
        }
        #[cfg(not(feature = "parallel"))]
        rects.iter().for_each(|r| add(tile(r)));
        let (film, mut stats, complete) = sum
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        stats.wall_seconds = start.elapsed().as_secs_f64();
        stats.unlit = scene.unlit(LightUse::All);
        let render = Render { film, stats };
        if complete {
            Ok(render)
        } else {
            Err(Cancelled {
                partial: Box::new(render),
            })
        }
    }

    /// The radiance of one eye ray through film position `film` (pixel units), sample
    /// `index` of pixel `pixel` (which selects the distributed tracer's random numbers); for
    /// photon mapping's camera pass, with the slot for its visible point.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn sample(
        &self,
        view: &View<'_>,
        film: Vec2,
        pixel: UVec2,
        index: u32,
        stats: &mut RenderStats,
        tree: Option<&mut RayTree>,
        visible: Option<&mut Option<crate::photon::Visible>>,
    ) -> Vec3 {
        let camera = view.scene.camera();
        let mut dist = view
            .dist
            .map(|d| Dist::new(pixel, index, self.seed, d.light_samples, d.spp, d.sobol));
        // The lens centre (the concentric map sends (½, ½) to the disk centre) unless sampled.
        let (mut lens, mut time) = (Vec2::splat(0.5), 0.0);
        if let Some(d) = dist.as_mut() {
            if camera.is_thin_lens() {
                lens = d.lens();
                stats.drawn.lens += 1;
            }
            if view.blur {
                time = d.time();
                stats.drawn.time += 1;
            }
        }
        let ray: Ray = view.camera.ray(film, lens, time);
        stats.rays.primary += 1;
        stats.samples += 1;
        let camera_pass = visible.is_some();
        let mut cx = Trace {
            stats,
            tree,
            dist: dist.as_mut(),
            visible,
        };
        let (p, primary) = (Vec3::ONE, RayKind::Primary);
        if camera_pass {
            self.trace::<true, true>(view, &ray, 0, p, primary, None, &mut cx)
        } else if view.dist.is_some_and(|d| d.path.is_some()) {
            self.trace::<true, false>(view, &ray, 0, p, primary, None, &mut cx)
        } else {
            self.trace::<false, false>(view, &ray, 0, p, primary, None, &mut cx)
        }
    }

    /// Adaptive supersampling of the pixel with top-left corner `p`.
    fn adaptive_pixel(
        &self,
        view: &View<'_>,
        a: Adaptive,
        p: Vec2,
        stats: &mut RenderStats,
    ) -> Vec3 {
        let at = |o: Vec2, stats: &mut RenderStats| {
            self.sample(
                view,
                p + o,
                p.as_uvec2(),
                dyadic_index(o),
                stats,
                None,
                None,
            )
        };
        let c = [
            at(Vec2::ZERO, stats),
            at(Vec2::X, stats),
            at(Vec2::Y, stats),
            at(Vec2::ONE, stats),
        ];
        self.refine(view, a, p, Vec2::ZERO, 1.0, c, 0, stats)
    }

    /// The mean over the square at `o` of side `s` (relative to the pixel corner `p`) whose
    /// corner radiances (top-left, top-right, bottom-left, bottom-right) are `c`.
    #[allow(clippy::too_many_arguments)]
    fn refine(
        &self,
        view: &View<'_>,
        a: Adaptive,
        p: Vec2,
        o: Vec2,
        s: f32,
        c: [Vec3; 4],
        level: u32,
        stats: &mut RenderStats,
    ) -> Vec3 {
        let mean = (c[0] + c[1] + c[2] + c[3]) * 0.25;
        let spread = c
            .iter()
            .map(|x| (*x - mean).abs().max_element())
            .fold(0.0f32, f32::max);
        if level >= a.max_level || spread.is_nan() || spread <= a.threshold {
            return mean;
        }
        let h = s * 0.5;
        let at = |q: Vec2, stats: &mut RenderStats| {
            self.sample(
                view,
                p + o + q,
                p.as_uvec2(),
                dyadic_index(o + q),
                stats,
                None,
                None,
            )
        };
        let top = at(Vec2::new(h, 0.0), stats);
        let left = at(Vec2::new(0.0, h), stats);
        let mid = at(Vec2::new(h, h), stats);
        let right = at(Vec2::new(s, h), stats);
        let bottom = at(Vec2::new(h, s), stats);
        let quads = [
            (Vec2::ZERO, [c[0], top, left, mid]),
            (Vec2::new(h, 0.0), [top, c[1], mid, right]),
            (Vec2::new(0.0, h), [left, mid, c[2], bottom]),
            (Vec2::new(h, h), [mid, right, bottom, c[3]]),
        ];
        quads
            .iter()
            .map(|(q, cc)| self.refine(view, a, p, o + *q, h, *cc, level + 1, stats))
            .sum::<Vec3>()
            * 0.25
    }

    /// The ray tree of the eye ray through the centre of pixel (`x`, `y`), with the radiance
    /// it returns.
    #[must_use]
    pub fn ray_tree(
        &self,
        scene: &Scene,
        geometry: &dyn Intersect,
        x: u32,
        y: u32,
    ) -> (RayTree, Vec3) {
        let view = View::new(scene, geometry, None);
        let mut tree = RayTree::default();
        let mut stats = RenderStats::default();
        let film = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
        let l = self.sample(
            &view,
            film,
            UVec2::new(x, y),
            0,
            &mut stats,
            Some(&mut tree),
            None,
        );
        (tree, l)
    }

    /// The radiance along one eye ray through film position `film` (pixel units), for tests
    /// and probes.
    #[must_use]
    pub fn radiance(&self, scene: &Scene, geometry: &dyn Intersect, film: Vec2) -> Vec3 {
        let view = View::new(scene, geometry, None);
        let pixel = film.floor().max(Vec2::ZERO).as_uvec2();
        self.sample(
            &view,
            film,
            pixel,
            0,
            &mut RenderStats::default(),
            None,
            None,
        )
    }
}

/// A sample index for a point of the adaptive grid inside a pixel (offsets are multiples of
/// 2⁻⁸ for up to 8 levels), so that each gets its own random numbers.
fn dyadic_index(o: Vec2) -> u32 {
    let q = (o * 256.0).round().as_uvec2();
    q.x * 257 + q.y
}
