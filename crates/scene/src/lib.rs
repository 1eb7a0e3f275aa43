//! The scene model of strahl: what every renderer reads.
//!
//! - [`Camera`]: pinhole or thin lens, shutter interval; right-handed, pixel (0, 0) top-left,
//!   a pixel's value the box-filtered mean radiance over its square;
//! - [`Material`]: Lambertian ρ (BRDF ρ/π), normalised Phong kₛ and n, mirror k_r,
//!   transmission k_t with η, gloss, emitted radiance;
//! - [`Light`]: point lights; emissive surfaces are the area lights;
//! - [`Mesh`] (with optional shading normals, texture coordinates and colours), [`Shape`],
//!   [`Object`], [`ObjectDesc`]: triangle meshes and analytic spheres, with transforms and
//!   linear motion;
//! - [`Scene`] and its [`SceneBuilder`], which validates everything once ([`SceneError`]), and
//!   [`Scene::features`], what a scene needs from a renderer;
//! - [`presets::cornell_box`], the built-in default scene;
//! - [`Film`] (f64 accumulators of radiance, its square and counts per pixel, tiles that merge
//!   exactly) and [`Image`];
//! - error metrics against a reference ([`Comparison`]: MSE, RMSE, relative MSE, MAE, PSNR,
//!   masks) and a per-pixel [`z_test()`] against a reference mean and variance.
//!
//! Radiometric units: lengths are in the scene's own unit; emission, intensities and pixel
//! values share one linear radiance unit, so images are comparable with other renderers'.
//!
//! **Paths.** This crate is also `strahl::scene` in the facade crate `strahl`, and its
//! examples' `strahl_scene::…`, `strahl_scene::…` and `glam::…` are `strahl::scene::…`,
//! `strahl::scene::…` and `strahl::glam::…` there: a crate that depends on `strahl` alone
//! writes those (the facade's [`paths` page](https://docs.rs/strahl/latest/strahl/paths/)
//! has an example per crate).

mod builder;
pub mod camera;
pub mod environment;
mod error;
pub mod film;
pub mod image;
mod light;
pub mod material;
pub mod mesh;
pub mod metrics;
mod object;
pub mod presets;
mod scene;
pub mod texture;
pub mod z_test;

pub use builder::SceneBuilder;
#[doc(inline)]
pub use camera::{Camera, CameraRays, MAX_RESOLUTION};
#[doc(inline)]
pub use environment::Environment;
pub use error::SceneError;
#[doc(inline)]
pub use film::{Film, FilmTile, Part, PartError, PixelSums, SAMPLE_LIMIT, Split, TileRect, Tiles};
#[doc(inline)]
pub use image::{Image, MAX_PIXELS, SizeError};
pub use light::{Light, LightUse, PointSource, Unlit};
#[doc(inline)]
pub use material::{Maps, Material, TextureId};
#[doc(inline)]
pub use mesh::Mesh;
#[doc(inline)]
pub use metrics::{
    Comparison, MetricsError, RELATIVE_MSE_EPSILON, mae, mse, psnr, relative_mse, rmse,
};
pub use object::{Attributes, Object, ObjectDesc, Shape};
pub use scene::{Features, MAX_PRIMITIVES, Scene};
#[doc(inline)]
pub use texture::{Filter, MAX_TEXELS, Texture, Wrap, srgb_to_linear};
#[doc(inline)]
pub use z_test::{ZTest, inverse_normal_cdf, z_test};
