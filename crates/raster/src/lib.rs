//! The composable rasterization pipeline of strahl.
//!
//! The lecture's stages, each a public step with a plain data type between stages:
//!
//! | stage | where | data out |
//! |---|---|---|
//! | scene traversal, modeling transform | [`front::traverse`] | [`Batch`] per object |
//! | trivial accept/reject | [`front::classify_box`] | [`front::BoxClass`] |
//! | back-face culling, lighting | [`front::front_end`], [`Shader::vertex`] | [`Vertex`] |
//! | viewing transform | [`View`] | clip-space [`Vertex`] |
//! | clipping | [`clip::clip_triangle`] | [`ScreenTriangle`]s in a [`Geometry`] |
//! | rasterization, z-buffer | [`back::back_end`], [`raster::rasterize`] | [`Fragment`]s, [`DepthBuffer`], [`ItemBuffer`] |
//! | shading | [`Shader::fragment`] ([`SceneShader`] for [`Shading`]) | colours |
//! | display | [`back::back_end`] (supersampling resolve) | [`Render`] |
//!
//! [`Pipeline`] composes them, with presets for the lecture's three variants
//! ([`Pipeline::gouraud`], [`Pipeline::phong`], [`Pipeline::baked`]). A user replaces a stage
//! by calling the public steps (e.g. editing the batches between [`front::traverse`] and
//! [`Pipeline::draw`]) or by passing their own [`Shader`] to [`Pipeline::render_with`]. The
//! back end rasterizes tiles in parallel (feature `parallel`, on by default) with output
//! identical for any thread count.
//!
//! ```
//! use glam::Vec3;
//! use strahl_raster::{Pipeline, Shading};
//! use strahl_scene::{Camera, Light, Material, ObjectDesc, Scene};
//!
//! let scene = Scene::builder()
//!     .camera(Camera::new(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y, 40.0, 32, 24))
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
//!
//! **Paths.** This crate is also `strahl::raster` in the facade crate `strahl`, and its
//! examples' `strahl_raster::…`, `strahl_scene::…` and `glam::…` are `strahl::raster::…`,
//! `strahl::scene::…` and `strahl::glam::…` there: a crate that depends on `strahl` alone
//! writes those (the facade's [`paths` page](https://docs.rs/strahl/latest/strahl/paths/)
//! has an example per crate).

pub mod back;
pub mod clip;
pub mod front;
mod par;
pub mod pipeline;
pub mod raster;
pub mod shade;
pub mod shader;
pub mod view;

#[doc(inline)]
pub use clip::{ATTRS, ClipOutcome, Vertex, clip_triangle};
#[doc(inline)]
pub use front::{Batch, Geometry, ScreenTriangle, ShadedMesh};
#[doc(inline)]
pub use pipeline::{Pipeline, PipelineError, Render, Stats};
#[doc(inline)]
pub use raster::{DepthBuffer, Fragment, ItemBuffer, PixelRect, ScreenVertex, rasterize};
#[doc(inline)]
pub use shade::{SceneShader, Shading, local_model};
#[doc(inline)]
pub use shader::{ShadeInput, Shader};
#[doc(inline)]
pub use view::View;
