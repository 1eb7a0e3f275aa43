//! Radiosity for strahl: light as energy balance in a scene of diffuse patches (Goral,
//! Torrance, Greenberg and Battaile 1984; Cohen, Chen, Wallace and Greenberg 1988).
//!
//! Each patch `i` of area `Aᵢ`, diffuse reflectance `ρᵢ` and emitted exitance `Eᵢ` has the
//! radiosity (leaving power per area, W/m²)
//!
//! ```text
//! Bᵢ = Eᵢ + ρᵢ Σⱼ Fᵢⱼ Bⱼ,         per RGB channel,
//! ```
//!
//! with `Fᵢⱼ` the form factor from `i` to `j`. Its radiance is `Bᵢ / π` in every direction.
//! The crate builds the system and solves it:
//!
//! 1. [`mesh`]: the scene's surfaces cut into [`Patch`]es ([`PatchMesh`], [`Meshing`]);
//! 2. [`form_factor`]: `Fᵢⱼ` with visibility by one of three [`FormFactorMethod`]s —
//!    [`analytic`] (contour integral), [`hemicube`] (z-buffer renders with `strahl-raster`'s
//!    item buffer) or [`raycast`] — into a sparse matrix, reciprocity checked or enforced;
//! 3. [`solve`]: Jacobi, Gauss–Seidel (gathering) or progressive refinement (shooting, with
//!    rows on demand and the ambient term), each with a residual history;
//! 4. or, in place of 1–3, [`hierarchy`]: hierarchical radiosity ([`Hierarchical`]), links
//!    between the elements of each face's quadtree at the level an error estimate accepts,
//!    faces cut along contact lines;
//! 5. [`display`]: vertex radiosities for Gouraud display through the rasterizer's baked
//!    shading (the lecture's "radiosity + Gouraud + z-buffer"), and PLY export.
//!
//! [`Radiosity`] is the configuration that runs them.
//!
//! ```
//! use strahl_geometry::PrimitiveList;
//! use strahl_radiosity::{FormFactorMethod, Meshing, Radiosity};
//! use strahl_scene::presets;
//!
//! let scene = presets::cornell_box();
//! let radiosity = Radiosity {
//!     meshing: Meshing::PatchCount(60),
//!     form_factors: FormFactorMethod::RayCast { rays: 256, exact_emitters: true },
//!     ..Radiosity::default()
//! };
//! let mesh = radiosity.mesh(&scene)?;
//! let geometry = PrimitiveList::new(mesh.primitives());
//! let solved = radiosity.solve(mesh, &geometry)?;
//! assert!(solved.solution.converged);
//! // Light reaches the floor.
//! assert!(solved.solution.radiosity.iter().any(|b| b.y > 0.0));
//! # Ok::<(), strahl_radiosity::RadiosityError>(())
//! ```
//!
//! **Paths.** This crate is also `strahl::radiosity` in the facade crate `strahl`, and its
//! examples' `strahl_radiosity::…`, `strahl_scene::…` and `glam::…` are `strahl::radiosity::…`,
//! `strahl::scene::…` and `strahl::glam::…` there: a crate that depends on `strahl` alone
//! writes those (the facade's [`paths` page](https://docs.rs/strahl/latest/strahl/paths/)
//! has an example per crate).

pub mod analytic;
pub mod closed_form;
pub mod display;
pub mod form_factor;
pub mod hemicube;
pub mod hierarchy;
pub mod mesh;
mod radiosity;
pub mod raycast;
pub mod solve;

#[doc(inline)]
pub use form_factor::{
    FormFactorMethod, FormFactors, enforce_reciprocity, reciprocity_error, row_sums,
};
#[doc(inline)]
pub use hierarchy::{Gathered, Hierarchical};
#[doc(inline)]
pub use mesh::{Meshing, Patch, PatchMesh};
pub use radiosity::{Radiosity, Solved};
#[doc(inline)]
pub use solve::{Iteration, Settings, Solution, SolveError, Solver};

use glam::Vec3;

/// Bad input to the radiosity method.
#[derive(Debug, thiserror::Error)]
pub enum RadiosityError {
    /// A diffuse reflectance outside [0, 1): with ρ ≥ 1 the system is singular or diverges.
    #[error(
        "object {object}: diffuse reflectance {value} in channel {channel} must be in [0, 1) for radiosity to converge"
    )]
    Reflectance {
        /// The object.
        object: String,
        /// The channel (0 red, 1 green, 2 blue).
        channel: usize,
        /// The value.
        value: f32,
    },
    /// A negative or non-finite emission.
    #[error("object {object}: emission {value} must be finite and non-negative")]
    Emission {
        /// The object.
        object: String,
        /// The value.
        value: Vec3,
    },
    /// Meshing settings that cannot work.
    #[error("meshing: {0}")]
    Meshing(String),
    /// The solver rejected the system.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// A setting of [`Hierarchical`] out of range.
    #[error("hierarchical radiosity: {field} = {value} is out of range (see Hierarchical's docs)")]
    Hierarchical {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f32,
    },
    /// The display pipeline failed.
    #[error("display: {0}")]
    Display(String),
}
