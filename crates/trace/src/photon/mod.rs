//! Photon mapping: stochastic progressive photon mapping (Hachisuka and Jensen, "Stochastic
//! Progressive Photon Mapping", SIGGRAPH Asia 2009), the renderer of caustics, and the caustic
//! photon map of Jensen's multi-pass method ("Global Illumination using Photon Maps", 1996).
//!
//! [`Sppm`] renders in passes p = 1 … N. Each pass has two halves:
//!
//! - **The camera pass.** One camera path per pixel (the path tracer's vertex and sampler,
//!   pixel sample p of the Sobol' sequence) through mirrors, glass and glossy lobes to its
//!   first vertex that chooses the local model (ρ/π and the Phong lobe; at a surface that
//!   also reflects or transmits, the local model is chosen with probability P, its albedo's
//!   share, and the path's weight divided by it), the **visible point** x with the path's
//!   weight β. The emission the path sees and the direct light at each of its vertices are
//!   the direct-light estimator's ([`DirectLight`](crate::DirectLight)), summed into L_d.
//! - **The photon pass.** M photons from the lights: an emitter chosen in proportion to its
//!   power Φ_j (area lights π L A, point lights 4π I, the environment through a disk of the
//!   scene's bounding sphere, 4π² R² L̄), a point uniform on it, a cosine-distributed
//!   direction (uniform for point lights; the environment's own importance for it), so that
//!   each carries the flux Φ/p. A photon is traced through every material as the path
//!   tracer's paths are (one lobe per bounce, Russian roulette on its throughput) and
//!   stored at each surface with a local model it reaches **after its first bounce** (the
//!   light a surface receives straight from a light is the estimator's). The photons go in a
//!   hash grid whose cells are as wide as the pixels' mean diameter.
//!
//! Each pixel keeps a radius r, a photon count n and a flux τ. The photons within r of its
//! visible point, of which only those arriving on the side the camera sees are counted (a
//! photon on the far side of a thin wall, or one that reached the back of the surface, is
//! not: the test pbrt-v4 and Mitsuba 0.6 leave out), give φ = Σ f(x, ω_o, ω_p) Φ_p over
//! the m of them, and
//!
//! ```text
//! n' = n + α m,    r' = r √(n' / (n + m)),    τ' = (τ + β φ) (r' / r)²      (m > 0)
//!
//! L = L_d / N + τ / (N M π r²)
//! ```
//!
//! with α ∈ (0, 1) ([`Sppm::alpha`], 2/3 by default). The radius shrinks so that the
//! density estimate's bias and variance both vanish: the estimate is consistent, its mean
//! squared error falling as N^(−2/3) for α = 2/3 (Knaus and Zwicker 2011 show the
//! per-pass error, and so the rate, of the equivalent radius schedule
//! r²ₚ ∝ p^(α−1)).
//!
//! **Exact and deterministic.** Photon i of pass p is a pure function of (p, i, seed); the
//! photons of a pass are stored in order of i, the grid is a counting sort of them, and each
//! pixel sums its photons in the grid's order, so images are bit-identical for any thread
//! count. Pixels share nothing but the photons, so a render split into parts by pixels or
//! tiles ([`Part`]) is exact: each part traces every photon and
//! gathers at its own pixels; split by samples, pixel j goes to part j mod K (the passes
//! of one pixel form a chain and cannot be split). Memory: the pixels' state and one pass's
//! photons, nothing that grows with the passes.
//!
//! The film holds one sample per pixel, the estimate L; [`SppmRender::passes`] keeps each
//! pass's photons and radii.

mod emit;
mod grid;
mod map;
mod walk;

use std::sync::atomic::Ordering;
use std::time::Instant;

use glam::{DVec3, UVec2, Vec3};
use strahl_geometry::Intersect;
use strahl_sampling::sobol::SobolPixel;
use strahl_scene::{Film, LightUse, Material, Part, Scene, Split};

use crate::optics::reflect;
use crate::path::PathTracer;
use crate::render::{Cancelled, Control, Progress, Render};
use crate::stats::RenderStats;
use crate::view::{DistSettings, View};

pub use map::PhotonMap;
pub use walk::{LightKind, Photon, Photons};

use walk::Tracer;

use emit::Sources;
use grid::Grid;

/// The initial radius, as a share of the scene's bounding-box diagonal, when none is given.
pub const AUTO_RADIUS: f32 = 0.01;

/// Photons traced per work item of the photon pass.
const CHUNK: u32 = 4096;

/// Stochastic progressive photon mapping (see the [module docs](self)).
///
/// ```
/// use strahl_geometry::PrimitiveList;
/// use strahl_trace::Sppm;
///
/// let scene = strahl_scene::presets::cornell_box().with_resolution(8, 8).unwrap();
/// let sppm = Sppm { photons: Some(2000), ..Sppm::default() }.with_passes(4);
/// let out = sppm.render(&scene, &PrimitiveList::new(scene.primitives().0));
/// assert_eq!(out.passes.len(), 4);
/// assert!(out.render.stats.photons.stored > 0 && out.render.image().mean().x > 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sppm {
    /// The camera paths' and photons' settings: `samples_per_pixel` is the number of passes,
    /// and the seed, part, Fresnel weighting, light samples, direct light, roulette and depth
    /// cap are the path tracer's. The camera's film positions are the Sobol' sampler's
    /// whatever the pattern; tiles and adaptive supersampling are not used.
    pub base: PathTracer,
    /// Photons shot per pass (M); `None`: as many as the image has pixels (pbrt-v4's
    /// default too).
    pub photons: Option<u32>,
    /// The share α ∈ (0, 1) of a pass's photons each pixel keeps.
    pub alpha: f32,
    /// The initial radius r₁ in scene units; `None`: [`AUTO_RADIUS`] times the diagonal of
    /// the scene's bounding box.
    pub radius: Option<f32>,
}

impl Default for Sppm {
    /// The path tracer's defaults with 64 passes (pbrt-v4's default too), a photon per pixel
    /// per pass, α = 2/3, the automatic radius ([`AUTO_RADIUS`]).
    ///
    /// Chosen by `cargo bench --bench photon -- settings` on the caustic scene (128², 16 384
    /// pixels, 64 and 256 passes): ½ and 1 photon per pixel gave the same MSE × s within the
    /// seeds' noise, ¼ and 2 more; the radius at 0.5, 0.75, 1.5 and 2 times the automatic
    /// one more over the caustic (a small radius is noisy, a large one blurs it); α = 0.8
    /// less over the whole image and more over the caustic.
    fn default() -> Self {
        Self {
            base: PathTracer::default(),
            photons: None,
            alpha: 2.0 / 3.0,
            radius: None,
        }
        .with_passes(64)
    }
}

/// One pass of [`Sppm`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pass {
    /// Photons that left a light.
    pub emitted: u64,
    /// Photons stored.
    pub stored: u64,
    /// The mean radius over the pixels with a visible point, after the pass.
    pub mean_radius: f64,
    /// The largest radius over the pixels with a visible point, after the pass.
    pub max_radius: f32,
    /// Wall-clock seconds of the pass, and of its stages: the camera paths (with the direct
    /// light), the photons, the grid and the gathering.
    pub seconds: f64,
    /// The camera paths' seconds.
    pub camera_seconds: f64,
    /// The photons' seconds.
    pub photon_seconds: f64,
    /// The grid's and the gathering's seconds.
    pub gather_seconds: f64,
}

/// A finished photon-mapping render.
#[derive(Clone, Debug)]
pub struct SppmRender {
    /// The film (one sample per pixel: the estimate) and the statistics.
    pub render: Render,
    /// Each pass's photons and radii.
    pub passes: Vec<Pass>,
}

/// The slot a camera path leaves its visible point in.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Visible {
    pub(crate) point: Vec3,
    /// The shading and geometric normals toward the viewer, the unit eye direction.
    pub(crate) n: Vec3,
    pub(crate) g: Vec3,
    pub(crate) d: Vec3,
    /// The local model there (ρ, kₛ and n of the material; nothing else of it).
    pub(crate) local: Material,
    /// The camera path's weight β (over the local model's probability).
    pub(crate) weight: Vec3,
}

/// A pixel's state across passes.
#[derive(Clone, Copy, Debug, Default)]
struct Pixel {
    /// Σ L_d over the passes.
    direct: DVec3,
    tau: DVec3,
    n: f64,
    r: f64,
    visible: Option<Visible>,
    /// Whether this part renders the pixel.
    mine: bool,
}

impl Sppm {
    /// These settings with `passes` passes.
    #[must_use]
    pub fn with_passes(mut self, passes: u32) -> Self {
        self.base.base.base.samples_per_pixel = passes;
        self
    }

    /// The photons per pass for `scene`.
    #[must_use]
    pub fn photons_for(&self, scene: &Scene) -> u32 {
        let cam = scene.camera();
        self.photons
            .unwrap_or_else(|| cam.width().saturating_mul(cam.height()))
    }

    /// The initial radius for `scene`.
    #[must_use]
    pub fn initial_radius(&self, scene: &Scene) -> f32 {
        self.radius.unwrap_or_else(|| {
            let b = scene.bounds();
            AUTO_RADIUS * (b.max - b.min).length()
        })
    }

    /// Renders `scene` through `geometry` (built over `scene.primitives()` in order).
    ///
    /// # Panics
    /// If the passes (`samples_per_pixel`), the photons per pass or `light_samples` is 0, `alpha` is
    /// not in (0, 1), the radius is not positive and finite, or the roulette's settings are
    /// out of range (as for [`PathTracer::render`]).
    #[must_use]
    pub fn render(&self, scene: &Scene, geometry: &dyn Intersect) -> SppmRender {
        match self.render_with(scene, geometry, &Control::default()) {
            Ok(r) => r,
            Err(c) => SppmRender {
                render: *c.partial,
                passes: Vec::new(),
            },
        }
    }

    /// [`Sppm::render`] with progress reports (one per pass: `tiles_done` counts passes) and
    /// cancellation (checked between passes; the partial film is the estimate so far).
    ///
    /// # Errors
    /// [`Cancelled`] if `control.cancel` was set.
    ///
    /// # Panics
    /// As [`Sppm::render`].
    pub fn render_with(
        &self,
        scene: &Scene,
        geometry: &dyn Intersect,
        control: &Control<'_>,
    ) -> Result<SppmRender, Cancelled> {
        let start = Instant::now();
        let dist = &self.base.base;
        let whitted = &dist.base;
        let passes = whitted.samples_per_pixel;
        assert!(passes > 0, "SPPM needs at least one pass");
        let per_pass = self.photons_for(scene);
        assert!(per_pass > 0, "SPPM needs at least one photon per pass");
        assert!(dist.light_samples > 0, "light_samples must be at least 1");
        assert!(
            self.alpha > 0.0 && self.alpha < 1.0,
            "alpha must be in (0, 1)"
        );
        let r0 = self.initial_radius(scene);
        assert!(r0 > 0.0 && r0.is_finite(), "the radius must be positive");
        let roulette = self.base.roulette;
        assert!(roulette.cap > 0.0 && roulette.cap <= 1.0 && roulette.threshold > 0.0);
        let settings = DistSettings {
            light_samples: dist.light_samples,
            spp: 0,
            sobol: Some(passes),
            direct: dist.direct,
            path: Some(roulette),
        };
        let view = View::new(scene, geometry, Some(settings));
        let sources = Sources::new(&view);
        let tracer = Tracer {
            whitted,
            sources: &sources,
            roulette,
            seed: whitted.seed,
            keep: Photons::Indirect,
        };
        let cam = scene.camera();
        let (width, height) = (cam.width(), cam.height());
        let mut pixels: Vec<Pixel> = (0..width as usize * height as usize)
            .map(|j| Pixel {
                r: f64::from(r0),
                mine: in_part(whitted.part, whitted.tile_size, width, j),
                ..Pixel::default()
            })
            .collect();
        let mut stats = RenderStats::default();
        let mut log = Vec::with_capacity(passes as usize);
        let mut complete = true;
        let mut grid = Grid::new();
        for pass in 0..passes {
            if control.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                complete = false;
                break;
            }
            let t = Instant::now();
            stats += rows(&mut pixels, width as usize, |y, row| {
                let mut s = RenderStats::default();
                for (x, px) in row.iter_mut().enumerate() {
                    px.visible = None;
                    if !px.mine {
                        continue;
                    }
                    let at = UVec2::new(x as u32, y as u32);
                    let film =
                        at.as_vec2() + SobolPixel::new(at, passes, whitted.seed).sample_2d(pass, 0);
                    let l =
                        whitted.sample(&view, film, at, pass, &mut s, None, Some(&mut px.visible));
                    px.direct += l.as_dvec3();
                }
                s
            });
            let camera_seconds = t.elapsed().as_secs_f64();
            let (photons, shot) = if sources.is_empty() {
                (Vec::new(), RenderStats::default())
            } else {
                shoot(&tracer, &view, pass, per_pass)
            };
            let (emitted, stored) = (shot.photons.emitted, shot.photons.stored);
            stats += shot;
            let photon_seconds = t.elapsed().as_secs_f64() - camera_seconds;
            // Cells of the mean diameter (a ball of the mean radius touches at most 8): the
            // few pixels whose radius stays large (where photons rarely come) visit more.
            let cell = (2.0 * radii(&pixels).1) as f32;
            if !photons.is_empty() && cell > 0.0 {
                grid.build(&photons, cell);
                let alpha = f64::from(self.alpha);
                stats += rows(&mut pixels, width as usize, |_, row| {
                    let mut s = RenderStats::default();
                    let mut found = Vec::new();
                    for px in row.iter_mut() {
                        if let Some(v) = px.visible {
                            s.photons.gathered += gather(px, &v, &grid, alpha, &mut found);
                        }
                    }
                    s
                });
            }
            let (max_radius, mean_radius) = radii(&pixels);
            log.push(Pass {
                emitted,
                stored,
                mean_radius,
                max_radius: max_radius as f32,
                seconds: t.elapsed().as_secs_f64(),
                camera_seconds,
                photon_seconds,
                gather_seconds: t.elapsed().as_secs_f64() - camera_seconds - photon_seconds,
            });
            if let Some(p) = control.progress {
                p(Progress {
                    tiles_done: pass as usize + 1,
                    tiles_total: passes as usize,
                });
            }
        }
        let done = log.len() as f64;
        let shot = done * f64::from(per_pass);
        let mut film = Film::new(width, height);
        for (j, px) in pixels.iter().enumerate() {
            if !px.mine || done == 0.0 {
                continue;
            }
            let l = px.direct / done + px.tau / (shot * std::f64::consts::PI * px.r * px.r);
            film.add_sample(j as u32 % width, j as u32 / width, l.as_vec3());
        }
        stats.wall_seconds = start.elapsed().as_secs_f64();
        stats.unlit = scene.unlit(LightUse::All);
        let render = Render { film, stats };
        if complete {
            Ok(SppmRender {
                render,
                passes: log,
            })
        } else {
            Err(Cancelled {
                partial: Box::new(render),
            })
        }
    }
}

/// The largest and the mean radius over the pixels with a visible point (0 without any).
fn radii(pixels: &[Pixel]) -> (f64, f64) {
    let (mut max, mut sum, mut n) = (0.0f64, 0.0f64, 0usize);
    for p in pixels.iter().filter(|p| p.visible.is_some()) {
        max = max.max(p.r);
        sum += p.r;
        n += 1;
    }
    (max, sum / n.max(1) as f64)
}

/// Whether part `part` renders pixel `j` (row-major) of an image `width` wide in tiles of
/// `tile`: by tiles as the tracers deal them out, by samples pixel j mod K.
fn in_part(part: Part, tile: u32, width: u32, j: usize) -> bool {
    match part.split() {
        Split::Samples => part.has_pixel(j),
        Split::Tiles => {
            let tile = tile.max(1) as usize;
            let (x, y) = (j % width as usize, j / width as usize);
            let columns = (width as usize).div_ceil(tile);
            part.has_tile((y / tile) * columns + x / tile)
        }
    }
}

/// The photons at pixel `px`'s visible point `v`: its state updated; returns how many counted.
/// `found` is scratch space.
fn gather(
    px: &mut Pixel,
    v: &Visible,
    grid: &Grid,
    alpha: f64,
    found: &mut Vec<(u32, Vec3)>,
) -> u64 {
    let r = px.r as f32;
    let r2 = r * r;
    let mirror = reflect(v.d, v.n);
    found.clear();
    grid.visit(v.point, r, |i, p| {
        // Inside the radius, and arriving on the side the camera sees.
        if p.point.distance_squared(v.point) >= r2 || p.from.dot(v.g) <= 0.0 {
            return;
        }
        let f = v.local.diffuse_brdf() + v.local.phong_brdf(mirror.dot(p.from));
        found.push((i, f * p.flux));
    });
    // Summed in the order shot: the same whatever the grid's cells (which follow the radii of
    // the part's own pixels).
    found.sort_unstable_by_key(|f| f.0);
    let phi: Vec3 = found.iter().map(|f| f.1).sum();
    let m = found.len() as u64;
    if m > 0 {
        let (n, mf) = (px.n, m as f64);
        let n_new = n + alpha * mf;
        let r_new = px.r * (n_new / (n + mf)).sqrt();
        let scale = (r_new / px.r).powi(2);
        px.tau = (px.tau + (v.weight * phi).as_dvec3()) * scale;
        px.n = n_new;
        px.r = r_new;
    }
    m
}

/// Pass `pass`'s `count` photons, in order of their index, and what tracing them took.
fn shoot(
    tracer: &Tracer<'_>,
    view: &View<'_>,
    pass: u32,
    count: u32,
) -> (Vec<Photon>, RenderStats) {
    let chunk = |c: u32| {
        let mut out = Vec::new();
        let mut s = RenderStats::default();
        for i in c * CHUNK..((c + 1) * CHUNK).min(count) {
            tracer.trace(view, pass, i, &mut out, &mut s);
        }
        (out, s)
    };
    let chunks = count.div_ceil(CHUNK);
    #[cfg(feature = "parallel")]
    let parts: Vec<(Vec<Photon>, RenderStats)> = {
        use rayon::prelude::*;
        (0..chunks).into_par_iter().map(chunk).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let parts: Vec<(Vec<Photon>, RenderStats)> = (0..chunks).map(chunk).collect();
    let mut stats = RenderStats::default();
    let mut photons = Vec::with_capacity(parts.iter().map(|p| p.0.len()).sum());
    for (p, s) in parts {
        photons.extend(p);
        stats += s;
    }
    (photons, stats)
}

/// Runs `f` on each row of `pixels` (rows of `width`), in parallel with the `parallel`
/// feature, and adds up the statistics each returns.
fn rows(
    pixels: &mut [Pixel],
    width: usize,
    f: impl Fn(usize, &mut [Pixel]) -> RenderStats + Sync + Send,
) -> RenderStats {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        pixels
            .par_chunks_mut(width)
            .enumerate()
            .map(|(y, row)| f(y, row))
            .reduce(RenderStats::default, |mut a, b| {
                a += b;
                a
            })
    }
    #[cfg(not(feature = "parallel"))]
    {
        let mut s = RenderStats::default();
        for (y, row) in pixels.chunks_mut(width).enumerate() {
            s += f(y, row);
        }
        s
    }
}
