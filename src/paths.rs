//! How the facade names each crate, with one example per crate written as a crate that
//! depends on `strahl` alone writes it.
//!
//! Each crate's own docs name its items by the crate (`strahl_scene::Scene`, `glam::Vec3`):
//! those paths compile in a crate that depends on `strahl-scene` and `glam`. Through the facade
//! the crates are modules and `glam` is re-exported:
//!
//! | crate | through the facade |
//! | --- | --- |
//! | `strahl_geometry` | [`strahl::geometry`](crate::geometry) |
//! | `strahl_sampling` | [`strahl::sampling`](crate::sampling) |
//! | `strahl_bvh` | [`strahl::bvh`](crate::bvh) |
//! | `strahl_scene` | [`strahl::scene`](crate::scene) |
//! | `strahl_io` | [`strahl::io`](crate::io) |
//! | `strahl_raster` | [`strahl::raster`](crate::raster) |
//! | `strahl_trace` | [`strahl::trace`](crate::trace) |
//! | `strahl_radiosity` | [`strahl::radiosity`](crate::radiosity) |
//! | `glam` | `strahl::glam` (re-exported, [documented on docs.rs](https://docs.rs/glam/0.34)) |
//!
//! Writing `strahl_scene::…` in a crate that depends on `strahl` only fails with E0432 (and
//! rustc then suggests adding `strahl_scene`, which would work but is not needed). The
//! examples below are the crates' own, in facade paths; they run as the facade's doctests.
//!
//! **geometry**: a watertight ray–triangle hit.
//!
//! ```
//! use strahl::geometry::{Intersect, Primitive, PrimitiveList, Ray, Triangle};
//! use strahl::glam::Vec3;
//!
//! let t = Triangle::new(Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0));
//! let list = PrimitiveList::new(vec![Primitive::Triangle(t)]);
//! let hit = list.intersect(&Ray::new(Vec3::new(0.0, 0.0, -2.0), Vec3::Z)).unwrap();
//! assert!((hit.t - 2.0).abs() < 1e-6);
//! ```
//!
//! **sampling**: a pixel's jittered samples and a warp with its density.
//!
//! ```
//! use strahl::glam::{UVec2, Vec2};
//! use strahl::sampling::{Pattern, PixelPattern, PixelSampler, warp};
//!
//! let pixel = UVec2::new(12, 34);
//! let mut offsets = [Vec2::ZERO; 4];
//! PixelPattern::new(Pattern::Jittered, 4, 7).fill(pixel, &mut offsets);
//! assert!(offsets.iter().all(|o| o.x >= 0.0 && o.x < 1.0));
//! let w = warp::square_to_cosine_hemisphere(PixelSampler::new(pixel, 0, 7).next_2d());
//! assert!((warp::cosine_hemisphere_pdf(w) - w.z / std::f32::consts::PI).abs() < 1e-6);
//! ```
//!
//! **bvh**: the accelerator agrees with brute force.
//!
//! ```
//! use strahl::bvh::Accelerator;
//! use strahl::geometry::{Intersect, PrimitiveList, Ray};
//! use strahl::glam::Vec3;
//!
//! let (primitives, _, _) = strahl::scene::presets::cornell_box().primitives();
//! let bvh = Accelerator::new(primitives.clone());
//! let brute = PrimitiveList::new(primitives);
//! let ray = Ray::new(Vec3::new(278.0, 273.0, -800.0), Vec3::new(0.1, -0.05, 1.0).normalize());
//! assert_eq!(bvh.intersect(&ray).map(|h| h.primitive), brute.intersect(&ray).map(|h| h.primitive));
//! ```
//!
//! **scene**: a scene built, resized and checked for light.
//!
//! ```
//! use strahl::glam::Vec3;
//! use strahl::scene::{Camera, Light, LightUse, Material, ObjectDesc, Scene};
//!
//! let scene = Scene::builder()
//!     .camera(Camera::new(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y, 40.0, 32, 24))
//!     .material("grey", Material::diffuse(Vec3::splat(0.5)))
//!     .object(ObjectDesc::sphere("ball", Vec3::ZERO, 0.5, "grey"))
//!     .light(Light::point(Vec3::new(1.0, 1.0, 3.0), Vec3::splat(10.0)))
//!     .build()?
//!     .with_resolution(64, 48)?;
//! assert_eq!(scene.camera().width(), 64);
//! assert_eq!(scene.unlit(LightUse::All), None);
//! # Ok::<(), strahl::scene::SceneError>(())
//! ```
//!
//! **io**: a TOML scene parsed; bad values are errors naming the table and key.
//!
//! ```
//! let text = "[camera]\nposition = [0, 0, -5]\nlook_at = [0, 0, 0]\nup = [0, 1, 0]\n\
//!             vertical_fov_degrees = 40\nresolution = [64, 64]\n\n[material.grey]\n\
//!             diffuse = [0.5, 0.5, 0.5]\n\n[[object]]\nname = \"ball\"\n\
//!             sphere = { center = [0, 0, 0], radius = 1 }\nmaterial = \"grey\"\n";
//! let scene = strahl::io::parse_toml(text, "inline.toml")?;
//! assert_eq!(scene.primitive_count(), 1);
//! let bad = text.replace("0.5, 0.5, 0.5", "1.0, 0.5, 0.5");
//! let err = strahl::io::parse_toml(&bad, "inline.toml").unwrap_err();
//! assert!(err.to_string().contains("[material.grey] diffuse"));
//! # Ok::<(), strahl::io::LoadError>(())
//! ```
//!
//! **raster**: the Cornell box by Gouraud shading, lit by its area light as a point.
//!
//! ```
//! use strahl::raster::Pipeline;
//!
//! let scene = strahl::scene::presets::cornell_box().with_resolution(32, 32)?;
//! let render = Pipeline::gouraud().render(&scene)?;
//! let lit = render.image.pixels().iter().filter(|p| p.max_element() > 0.0).count();
//! assert!(lit > 32 * 32 / 2); // all but the ceiling, which the light does not face
//! assert_eq!(render.stats.unlit, None);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! **trace**: a Whitted render through the accelerator.
//!
//! ```
//! use strahl::trace::Whitted;
//!
//! let scene = strahl::scene::presets::cornell_box().with_resolution(16, 16)?;
//! let render = Whitted::default().render(&scene, &strahl::geometry_of(&scene));
//! assert_eq!(render.stats.rays.primary, 256);
//! assert!(render.image().pixels().iter().all(|p| p.is_finite()));
//! # Ok::<(), strahl::scene::SceneError>(())
//! ```
//!
//! **radiosity**: the box's radiosity solved and displayed.
//!
//! ```
//! use strahl::radiosity::{Meshing, Radiosity, display};
//! use strahl::raster::Pipeline;
//!
//! let scene = strahl::scene::presets::cornell_box().with_resolution(16, 16)?;
//! let radiosity = Radiosity { meshing: Meshing::PatchCount(100), ..Radiosity::default() };
//! let solved = strahl::solve_radiosity(&scene, &radiosity)?;
//! assert!(solved.solution.converged && solved.unlit.is_none());
//! let image = display::render(&solved, &scene, &Pipeline::gouraud())?.image;
//! assert_eq!(image.width(), 16);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
