//! # strahl
//!
//! Classic global illumination, fast and accurate: Whitted and distributed ray tracing, path
//! tracing, radiosity, the rasterization pipelines of the lecture, and their combination.
//!
//! This facade re-exports each crate of the workspace as a module, and
//! [`glam`](https://docs.rs/glam/0.34), the one vector library they all share. See
//! [`architecture`] for the crate graph, the conventions and the map from lecture terms to
//! names. Every crate's docs name its items by the crate's own name (`strahl_scene::Scene`);
//! through the facade the same item is `strahl::scene::Scene`, and `glam` is `strahl::glam`
//! ([`paths`] has one example per crate written that way). To measure a render's error
//! against a reference, leave out the lights' pixels: [`area_light_pixels`]. To spread a
//! render over machines, render its parts ([`scene::Part`]), write them as partial films
//! ([`io::part`]) and add them up exactly ([`merge`]).
//!
//! | module | crate | what it holds |
//! | --- | --- | --- |
//! | [`geometry`] | `strahl-geometry` | rays, shapes, watertight intersection, the [`geometry::Intersect`] trait |
//! | [`sampling`] | `strahl-sampling` | counter-based random numbers, pixel sample patterns, warps with densities |
//! | [`bvh`] | `strahl-bvh` | BVH acceleration on obvhs, octree, Light Buffer |
//! | [`scene`] | `strahl-scene` | camera, materials, lights, objects, film |
//! | [`io`] | `strahl-io` | TOML, OBJ/MTL and glTF scenes; EXR and PNG images |
//! | [`raster`] | `strahl-raster` | the composable rasterization pipeline |
//! | [`trace`] | `strahl-trace` | Whitted, distributed and path tracing |
//! | [`radiosity`] | `strahl-radiosity` | patches, form factors and solvers |
//!
//! ```
//! use strahl::geometry::{Intersect, Primitive, PrimitiveList, Ray, Sphere};
//! use strahl::glam::Vec3;
//!
//! let scene = PrimitiveList::new(vec![Primitive::Sphere(Sphere::new(Vec3::ZERO, 1.0))]);
//! let hit = scene.intersect(&Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z)).unwrap();
//! assert!((hit.t - 4.0).abs() < 1e-6);
//! ```

pub mod combined;
pub mod merge;
pub mod paths;

pub use glam;
// Inlined, so that the facade's own page documents every crate under the names a user of the
// facade writes (`strahl::scene::Scene`), and its search finds them.
#[doc(inline)]
pub use strahl_bvh as bvh;
#[doc(inline)]
pub use strahl_geometry as geometry;
#[doc(inline)]
pub use strahl_io as io;
#[doc(inline)]
pub use strahl_radiosity as radiosity;
#[doc(inline)]
pub use strahl_raster as raster;
#[doc(inline)]
pub use strahl_sampling as sampling;
#[doc(inline)]
pub use strahl_scene as scene;
#[doc(inline)]
pub use strahl_trace as trace;

/// The architecture: the crate graph, the design rules, and the map from the lecture's terms
/// to strahl's names (the repository's `ARCHITECTURE.md`).
pub mod architecture {
    #![doc = include_str!("../ARCHITECTURE.md")]
}

/// The geometry of `scene` behind the scene-level accelerator (brute force for a handful of
/// primitives, else a BVH; moving primitives bounded by their swept boxes), in the order of
/// [`scene::Scene::primitives`], as the renderers expect.
///
/// ```
/// let scene = strahl::scene::presets::cornell_box();
/// let geometry = strahl::geometry_of(&scene);
/// let render = strahl::trace::Whitted::default().render(&scene.with_resolution(8, 8)?, &geometry);
/// assert_eq!(render.stats.rays.primary, 64);
/// # Ok::<(), strahl::scene::SceneError>(())
/// ```
#[must_use]
pub fn geometry_of(scene: &scene::Scene) -> bvh::Accelerator {
    let (primitives, _, motion) = scene.primitives();
    bvh::Accelerator::with_motion(primitives, &motion)
}

/// The radiosity method on `scene` with `radiosity`'s settings: meshing, a BVH over the
/// patches (the rays of the analytic and ray-cast form factors), form factors and the solve.
/// Render the result with [`radiosity::display::render`] (the lecture's radiosity + Gouraud +
/// z-buffer).
///
/// ```
/// use strahl::radiosity::{Meshing, Radiosity};
/// let scene = strahl::scene::presets::cornell_box();
/// let radiosity = Radiosity { meshing: Meshing::PatchCount(100), ..Radiosity::default() };
/// let solved = strahl::solve_radiosity(&scene, &radiosity)?;
/// assert!(solved.solution.converged);
/// # Ok::<(), strahl::radiosity::RadiosityError>(())
/// ```
///
/// # Errors
/// As [`radiosity::Radiosity::mesh`] and [`radiosity::Radiosity::solve`].
pub fn solve_radiosity(
    scene: &scene::Scene,
    radiosity: &radiosity::Radiosity,
) -> Result<radiosity::Solved, radiosity::RadiosityError> {
    let mesh = radiosity.mesh(scene)?;
    let geometry = bvh::Accelerator::new(mesh.primitives());
    radiosity.solve(mesh, &geometry)
}

/// The pixels whose square an area light of `scene` touches at all (an 8 × 8 grid of eye rays
/// per pixel through the lens centre at shutter open, against the emitters alone, so a light
/// behind another object counts too): the mask that error measurements exclude. A light's
/// pixels are some 10³ times brighter than the rest and their anti-aliased edges differ between
/// any two renderers, so they swamp every metric: on the Cornell box at 256², a Whitted render
/// (1 spp) against a distributed one (16 spp) has an RMSE of 0.142 over all pixels and 0.0062
/// without the light's; at 64², as in the example below, 0.200 and 0.044.
///
/// ```
/// use strahl::scene::{Comparison, presets};
/// use strahl::trace::{Distributed, Whitted};
///
/// let scene = presets::cornell_box().with_resolution(64, 64)?;
/// let geometry = strahl::geometry_of(&scene);
/// let whitted = Whitted::default().render(&scene, &geometry).film.to_image();
/// let distributed = Distributed::default().render(&scene, &geometry).film.to_image();
/// let mask = strahl::area_light_pixels(&scene);
/// let all = Comparison::new(&whitted, &distributed)?;
/// let lit = all.excluding(&mask)?;
/// assert!(lit.rmse() < all.rmse() / 4.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[must_use]
pub fn area_light_pixels(scene: &scene::Scene) -> Vec<bool> {
    let camera = scene.camera();
    let (w, h) = (camera.width() as usize, camera.height() as usize);
    let lights = scene.area_lights();
    let (primitives, owner, _) = scene.primitives();
    let emitters: Vec<geometry::Primitive> = primitives
        .into_iter()
        .zip(owner)
        .filter(|(_, o)| lights.contains(&(*o as usize)))
        .map(|(p, _)| p)
        .collect();
    if emitters.is_empty() {
        return vec![false; w * h];
    }
    let emitters = bvh::Accelerator::new(emitters);
    let lens = glam::Vec2::splat(0.5);
    (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f32, (i / w) as f32);
            (0..64).any(|k| {
                let film = glam::Vec2::new(
                    x + ((k % 8) as f32 + 0.5) / 8.0,
                    y + ((k / 8) as f32 + 0.5) / 8.0,
                );
                geometry::Intersect::intersect(&emitters, &camera.ray(film, lens, 0.0)).is_some()
            })
        })
        .collect()
}

/// The README's Rust examples, run as doctests so that they cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
