//! The composable rasterization pipeline of strahl.
//!
//! The lecture's stages, each a public step with a plain data type between stages:
//! scene traversal → modeling transform → trivial accept/reject → lighting → viewing
//! transform ([`view`]) → clipping ([`clip`]) → rasterization with a z-buffer ([`raster`]) →
//! shading → display ([`pipeline`]), with lighting in [`shade`].
//!
//! ```
//! use glam::Vec3;
//! use strahl_raster::{Pipeline, Shading};
//! use strahl_scene::{Camera, Light, Material, ObjectDesc, Scene};
//!
//! let scene = Scene::builder()
//!     .camera(Camera::new(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y, 40.0, [32, 24]))
//!     .material("grey", Material::diffuse(Vec3::splat(0.5)))
//!     .object(ObjectDesc::sphere("ball", Vec3::ZERO, 0.5, "grey"))
//!     .light(Light::point(Vec3::new(1.0, 1.0, 3.0), Vec3::splat(10.0)))
//!     .build()?;
//! let pipeline = Pipeline { shading: Shading::Phong, cull_back_faces: true, ..Pipeline::default() };
//! let render = pipeline.render(&scene)?;
//! assert!(render.image.get(16, 12).x > 0.0);
//! assert_eq!(render.items.get(16, 12), 0); // the sphere is primitive 0
//! assert!(render.stats.triangles_culled > 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod clip;
pub mod pipeline;
pub mod raster;
pub mod shade;
pub mod view;

pub use clip::{ATTRS, ClipOutcome, Vertex, clip_triangle};
pub use pipeline::{Pipeline, PipelineError, Render, Stats};
pub use raster::{DepthBuffer, Fragment, ItemBuffer, ScreenVertex, rasterize};
pub use shade::{Shading, local_model};
pub use view::View;
