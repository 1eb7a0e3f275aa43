//! Ray tracing for strahl.
//!
//! - [`Whitted`]: recursive ray tracing (Whitted 1980): shadow rays, the Phong local model,
//!   ideal reflection and refraction (Snell, total internal reflection, optional Fresnel
//!   weighting), the ray tree with maximum depth and adaptive depth control (Hall and Greenberg
//!   1983), supersampling with grid, random, jittered and Poisson-disk patterns, and adaptive
//!   supersampling;
//! - [`Distributed`]: distributed ray tracing (Cook, Porter and Carpenter 1984): glossy
//!   reflection and refraction, soft shadows from area lights, depth of field, motion blur;
//! - [`DirectLight`]: how it estimates the direct light of area lights — light samples
//!   through a light tree and uniform in solid angle (spherical triangles and rectangles,
//!   cosine-warped), BRDF samples, multiple importance sampling ([`Strategy`],
//!   [`LightSelection`], [`EmitterSampling`]);
//! - [`Render`], [`RenderStats`]: the film and what it took (rays by kind, stop reasons,
//!   samples drawn by kind and method ([`SampleCounts`], [`LightMethods`]), time);
//! - [`RayTree`]: every ray of one pixel sample, as JSON or OBJ lines;
//! - [`Control`]: progress callback and cancellation; the library never prints;
//! - [`optics`]: reflection, refraction and the Fresnel equations.
//!
//! Renders are bit-identical for any number of threads: every pixel's samples depend on the
//! pixel alone. Geometry comes through [`strahl_geometry::Intersect`], built over
//! [`strahl_scene::Scene::primitives`] in order (the facade and the CLI use
//! `strahl_bvh::Accelerator`).

mod ambient;
mod distributed;
mod light;
pub mod optics;
mod recursion;
mod render;
mod sampler;
mod stats;
mod tree;
mod view;
mod whitted;

pub use ambient::Ambient;
pub use distributed::Distributed;
pub use light::{DirectLight, EmitterSampling, LightSelection, Strategy};
pub use render::{Cancelled, Control, Progress, Render};
pub use stats::{LightMethods, RayCounts, RenderStats, SampleCounts, StopCounts};
pub use tree::{RayKind, RayNode, RayTree, Stop};
pub use whitted::{Adaptive, Whitted};
