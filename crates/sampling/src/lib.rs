//! Sampling for strahl: counter-based random numbers, pixel sample patterns, and warps from
//! the unit square to the domains a renderer integrates over, each paired with its density.
//!
//! - [`rng`]: [`Pcg32`], O'Neill's PCG32 with O(log k) jump-ahead.
//! - [`hash`]: [`mix64`](hash::mix64) and [`hash4`](hash::hash4), to derive streams from
//!   pixel coordinates and seeds.
//! - [`sampler`]: [`PixelSampler`] and [`sample_1d`], independent uniform samples addressed
//!   by (pixel, sample index, dimension).
//! - [`sobol`]: Owen-scrambled Sobol' points, padded per dimension, addressed by (pixel,
//!   sample index, dimension).
//! - [`pattern`]: [`Pattern`] (grid, random, jittered, Poisson-disk, Sobol') and [`PixelPattern`],
//!   the n film offsets of each pixel; [`strata`] for the stratum grid.
//! - [`poisson`]: [`PoissonDisk`], toroidal Poisson-disk sets by dart throwing.
//! - [`warp`]: uniform disk (concentric), cosine and uniform hemisphere, Phong lobe, uniform
//!   cone, uniform sphere, triangle, parallelogram and the solid angle of a sphere, with their
//!   densities (e.g. p(ω) = cos θ / π).
//!
//! # Determinism
//!
//! Every random value is a pure function of its coordinates: the value of dimension d of
//! sample i of pixel p is a hash of (p, i, d, seed), O(1) to compute ([`sampler`]); the film
//! offsets of a pixel depend only on (p, seed) and the [`PixelPattern`]. Nothing depends on the order in which pixels are visited, so an
//! image is bit-identical whatever the thread count and tile order.
//!
//! # Example
//!
//! One sample of a pixel: a film offset from a jittered pattern, then a cosine-weighted
//! direction and its density for a diffuse bounce.
//!
//! ```
//! use glam::{UVec2, Vec2};
//! use strahl_sampling::{Pattern, PixelPattern, PixelSampler, sample_1d, warp};
//!
//! let pixel = UVec2::new(12, 34);
//! let seed = 7;
//!
//! // Built once per render; 4 samples per pixel in a 2 × 2 jittered grid.
//! let pattern = PixelPattern::new(Pattern::Jittered, 4, seed);
//! let mut offsets = [Vec2::ZERO; 4];
//! pattern.fill(pixel, &mut offsets);
//!
//! for (index, offset) in offsets.iter().enumerate() {
//!     let film = pixel.as_vec2() + *offset;
//!     assert!(film.x >= 12.0 && film.x < 13.0);
//!
//!     let mut sampler = PixelSampler::new(pixel, index as u32, seed);
//!     let u = sampler.next_2d(); // dimensions 0 and 1
//!     let w = warp::square_to_cosine_hemisphere(u);
//!     let pdf = warp::cosine_hemisphere_pdf(w);
//!     assert!((w.length() - 1.0).abs() < 1e-5 && w.z >= 0.0);
//!     assert!((pdf - w.z / std::f32::consts::PI).abs() < 1e-6);
//!
//!     // The same value, addressed directly, in any order and on any thread.
//!     assert_eq!(sampler.dimension(), 2);
//!     assert_eq!(u.y, sample_1d(pixel, index as u32, 1, seed));
//! }
//! ```
//!
//! **Paths.** This crate is also `strahl::sampling` in the facade crate `strahl`, and its
//! examples' `strahl_sampling::…`, `strahl_scene::…` and `glam::…` are `strahl::sampling::…`,
//! `strahl::scene::…` and `strahl::glam::…` there: a crate that depends on `strahl` alone
//! writes those (the facade's [`paths` page](https://docs.rs/strahl/latest/strahl/paths/)
//! has an example per crate).

pub mod hash;
pub mod pattern;
pub mod poisson;
pub mod rng;
pub mod sampler;
pub mod sobol;
pub mod warp;

#[doc(inline)]
pub use pattern::{ParsePatternError, Pattern, PixelPattern, strata};
#[doc(inline)]
pub use poisson::PoissonDisk;
#[doc(inline)]
pub use rng::Pcg32;
#[doc(inline)]
pub use sampler::{PixelSampler, sample_1d};
