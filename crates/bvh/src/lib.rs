//! Acceleration structures for strahl: why ray tracing is slow, and what makes it fast.
//!
//! A ray tracer that tests every ray against every object costs O(rays × objects). This crate
//! has the lecture's answers behind the one trait renderers use,
//! [`Intersect`](strahl_geometry::Intersect), and the same [`TraversalStats`] counters, so
//! that a user can see and measure the difference:
//!
//! - [`Bvh`]: a bounding volume hierarchy built by obvhs (PLOC) and traversed front to back,
//!   with moving primitives bounded by swept boxes;
//! - [`Accelerator`]: the scene-level choice between brute force and a BVH, by a measured
//!   primitive count;
//! - [`Octree`]: the lecture's example of a spatial hierarchy, for comparison;
//! - [`LightBuffer`] (Haines and Greenberg 1986): per point light, a direction cube whose
//!   cells list the primitives that can block a shadow ray in that direction.
//!
//! Brute force itself is [`PrimitiveList`](strahl_geometry::PrimitiveList) in
//! `strahl-geometry`. obvhs types never appear in this crate's API.

mod auto;
mod build;
mod bvh;
mod counter;
mod light_buffer;
mod octree;

pub use auto::{Accelerator, BRUTE_FORCE_MAX_PRIMITIVES};
pub use bvh::{Bvh, Layout, Quality};
pub use light_buffer::LightBuffer;
pub use octree::{Octree, OctreeParams};
pub use strahl_geometry::TraversalStats;
