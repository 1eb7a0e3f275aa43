//! Ray tracing for strahl.
//!
//! - [`Whitted`]: recursive ray tracing (Whitted 1980): shadow rays, the Phong local model,
//!   ideal reflection and refraction (Snell, total internal reflection, optional Fresnel
//!   weighting), the ray tree with maximum depth and adaptive depth control (Hall and Greenberg
//!   1983), supersampling with grid, random, jittered and Poisson-disk patterns, and adaptive
//!   supersampling;
//! - [`Distributed`]: distributed ray tracing (Cook, Porter and Carpenter 1984): glossy
//!   reflection and refraction, soft shadows from area lights, depth of field, motion blur;
//! - [`PathTracer`]: path tracing (Kajiya 1986) from the distributed tracer's parts: the direct light
//!   at every vertex by the same estimator, one bounce per vertex sampled from the surface's
//!   lobes and combined with the light samples by multiple importance sampling, Russian
//!   roulette ([`Roulette`]) in place of a depth cap: indirect light on every surface;
//! - [`Sppm`]: stochastic progressive photon mapping (Hachisuka and Jensen 2009): camera
//!   paths through mirrors and glass to visible points, photons from every light, radii that
//!   shrink pass by pass: caustics, and every other light, consistently;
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
//!
//! **Paths.** This crate is also `strahl::trace` in the facade crate `strahl`, and its
//! examples' `strahl_trace::…`, `strahl_scene::…` and `glam::…` are `strahl::trace::…`,
//! `strahl::scene::…` and `strahl::glam::…` there: a crate that depends on `strahl` alone
//! writes those (the facade's [`paths` page](https://docs.rs/strahl/latest/strahl/paths/)
//! has an example per crate).

pub mod ambient;
mod bounce;
mod cutout;
pub mod distributed;
mod light;
pub mod optics;
pub mod path;
pub mod photon;
mod recursion;
mod render;
mod sampler;
mod stats;
mod tree;
mod view;
pub mod whitted;

#[doc(inline)]
pub use ambient::Ambient;
#[doc(inline)]
pub use distributed::Distributed;
pub use light::{DirectLight, EmitterSampling, LightSelection, Strategy};
#[doc(inline)]
pub use path::{PathTracer, Roulette};
#[doc(inline)]
pub use photon::{Pass, Sppm, SppmRender};
pub use render::{Cancelled, Control, Progress, Render};
pub use stats::{
    LightMethods, PATH_LENGTH_BINS, PhotonCounts, RayCounts, RenderStats, SampleCounts, StopCounts,
};
pub use tree::{RayKind, RayNode, RayTree, Stop};
#[doc(inline)]
pub use whitted::{Adaptive, Whitted};
