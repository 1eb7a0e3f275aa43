//! Acceleration structures for strahl: why ray tracing is slow, and what makes it fast.
//!
//! A ray tracer that tests every ray against every object costs O(rays × objects). This crate
//! has the lecture's answers behind the one trait renderers use,
//! [`Intersect`](strahl_geometry::Intersect), and the same [`TraversalStats`] counters, so
//! that a user can see and measure the difference:
//!
//! - [`Bvh`]: a bounding volume hierarchy built by obvhs (PLOC), converted into 8-wide nodes
//!   and traversed front to back with SIMD node and leaf tests picked for the CPU at run time
//!   ([`Isa`]), with moving primitives bounded by swept boxes;
//! - [`Accelerator`]: the scene-level choice between brute force and a BVH, by a measured
//!   primitive count;
//! - [`Octree`]: the lecture's example of a spatial hierarchy, for comparison;
//! - [`LightBuffer`] (Haines and Greenberg 1986): per point light, a direction cube whose
//!   cells list the primitives that can block a shadow ray in that direction.
//!
//! Brute force itself is [`PrimitiveList`](strahl_geometry::PrimitiveList) in
//! `strahl-geometry`. obvhs types never appear in this crate's API.
//!
//! **Paths.** This crate is also `strahl::bvh` in the facade crate `strahl`, and its
//! examples' `strahl_bvh::…`, `strahl_scene::…` and `glam::…` are `strahl::bvh::…`,
//! `strahl::scene::…` and `strahl::glam::…` there: a crate that depends on `strahl` alone
//! writes those (the facade's [`paths` page](https://docs.rs/strahl/latest/strahl/paths/)
//! has an example per crate).

mod auto;
mod build;
pub mod bvh;
mod counter;
mod isa;
pub mod light_buffer;
pub mod octree;
mod simd;
mod traverse;
mod visit;
mod wide;

pub use auto::{Accelerator, BRUTE_FORCE_MAX_PRIMITIVES};
#[doc(inline)]
pub use bvh::{Bvh, Layout, Quality};
pub use isa::Isa;
#[doc(inline)]
pub use light_buffer::LightBuffer;
#[doc(inline)]
pub use octree::{Octree, OctreeParams};
pub use strahl_geometry::TraversalStats;
