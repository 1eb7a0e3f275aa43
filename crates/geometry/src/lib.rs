//! Rays, shapes and their intersection: the geometric core of strahl.
//!
//! - [`Ray`] (origin, direction, open interval `(t_min, t_max)`, time) and [`Hit`] (t, primitive
//!   index, surface parameters);
//! - shapes: [`Triangle`], [`Sphere`], [`Quad`] (parallelogram), [`Disk`], their bounding
//!   [`Aabb`], and the closed set of them, [`Primitive`];
//! - one file per ray–shape test: [`WatertightRay`] (Woop, Benthin and Wald 2013: no ray through
//!   a shared edge or vertex of a closed mesh misses both triangles), the stable ray–sphere
//!   quadratic (Haines et al. 2019), parallelogram, disk, and the conservative slab test;
//! - [`SurfacePoint`] and [`offset_ray_origin`]: secondary rays that do not hit the surface
//!   they leave (after Wächter and Binder 2019), the one place this is decided;
//! - [`Frame`]: orthonormal frames (Duff et al. 2017);
//! - [`Intersect`]: the one object-safe trait renderers trace rays through, implemented here by
//!   the brute-force [`PrimitiveList`] and in `strahl-bvh` by the accelerators, with
//!   [`TraversalStats`] counters and the shared leaf loop [`ClosestHit`].
//!
//! Conventions: right-handed coordinates, `f32` throughout, hits strictly inside the ray's
//! interval, all tests two-sided (which side is lit is the renderer's business).
//!
//! ```
//! use strahl_geometry::{Intersect, PrimitiveList, Quad, Ray, Sphere};
//! use glam::Vec3;
//!
//! // A unit sphere standing on a floor, and a shadow ray from the floor to a light above.
//! let scene = PrimitiveList::new(vec![
//!     Quad::new(Vec3::new(-5.0, 0.0, 5.0), Vec3::new(10.0, 0.0, 0.0), Vec3::new(0.0, 0.0, -10.0)).into(),
//!     Sphere::new(Vec3::new(0.0, 1.0, 0.0), 1.0).into(),
//! ]);
//! let eye = Ray::new(Vec3::new(3.0, 0.5, -3.0), Vec3::new(0.0, -0.5, 3.0));
//! let hit = scene.intersect(&eye).expect("the floor");
//! assert_eq!(hit.primitive, 0);
//! let at = scene.primitives()[0].surface(&eye, &hit);
//! let shadow = at.spawn_to(Vec3::new(0.0, 10.0, 0.0));
//! assert!(!scene.occluded(&shadow));
//! // A light straight behind the sphere as seen from the hit point (3, 0, 0).
//! let blocked = at.spawn_to(Vec3::new(-27.0, 10.0, 0.0));
//! assert!(scene.occluded(&blocked));
//! ```
//!
//! **Paths.** This crate is also `strahl::geometry` in the facade crate `strahl`, and its
//! examples' `strahl_geometry::…`, `strahl_scene::…` and `glam::…` are `strahl::geometry::…`,
//! `strahl::scene::…` and `strahl::glam::…` there: a crate that depends on `strahl` alone
//! writes those (the facade's [`paths` page](https://docs.rs/strahl/latest/strahl/paths/)
//! has an example per crate).

mod aabb;
mod closest;
mod disk;
mod frame;
mod hit;
mod intersect;
mod primitive;
mod quad;
mod ray;
pub mod ray_aabb;
pub mod ray_disk;
pub mod ray_quad;
pub mod ray_sphere;
pub mod ray_triangle;
pub mod spawn;
mod sphere;
mod stats;
mod triangle;

pub use aabb::Aabb;
pub use closest::ClosestHit;
pub use disk::Disk;
pub use frame::Frame;
pub use hit::Hit;
pub use intersect::Intersect;
pub use primitive::{Primitive, PrimitiveList};
pub use quad::Quad;
pub use ray::Ray;
#[doc(inline)]
pub use ray_aabb::gamma;
#[doc(inline)]
pub use ray_triangle::WatertightRay;
#[doc(inline)]
pub use spawn::{SHADOW_EPSILON, SurfacePoint, offset_ray_origin};
pub use sphere::Sphere;
pub use stats::TraversalStats;
pub use triangle::Triangle;
