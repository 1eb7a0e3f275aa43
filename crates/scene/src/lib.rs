//! The scene model of strahl: what every renderer reads.
//!
//! - [`Camera`]: pinhole or thin lens, shutter interval; right-handed, pixel (0, 0) top-left,
//!   a pixel's value the box-filtered mean radiance over its square;
//! - [`Material`]: Lambertian ρ (BRDF ρ/π), normalised Phong kₛ and n, mirror k_r,
//!   transmission k_t with η, gloss, emitted radiance;
//! - [`Light`]: point lights; emissive surfaces are the area lights;
//! - [`Mesh`], [`Shape`], [`Object`], [`ObjectDesc`]: triangle meshes and analytic spheres,
//!   with transforms and linear motion;
//! - [`Scene`] and its [`SceneBuilder`], which validates everything once ([`SceneError`]), and
//!   [`Scene::features`], what a scene needs from a renderer;
//! - [`presets::cornell_box`], the built-in default scene.
//!
//! Radiometric units: lengths are in the scene's own unit; emission, intensities and pixel
//! values share one linear radiance unit, so images are comparable with other renderers'.

mod camera;
mod error;
mod light;
mod material;
mod object;
pub mod presets;
mod scene;

pub use camera::{Camera, MAX_PIXELS, MAX_RESOLUTION};
pub use error::SceneError;
pub use light::Light;
pub use material::Material;
pub use object::{Mesh, Object, ObjectDesc, Shape};
pub use scene::{Features, MAX_PRIMITIVES, Scene, SceneBuilder};
