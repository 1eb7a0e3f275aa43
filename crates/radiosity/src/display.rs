//! Display and export of a solution.
//!
//! The lecture's third pipeline, "radiosity + Gouraud + z-buffer": radiosity computes vertex
//! intensities once, view-independently (a "new database": [`PatchMesh::to_scene`]), and the
//! rasterizer's baked shading interpolates them ([`render`]). A vertex's radiance is the
//! area-weighted mean of its patches' `Lₚ = Bₚ/π` ([`PatchMesh::vertex_values`]), or for
//! hierarchical radiosity the final gather at the vertex ([`Solved::vertex_radiance`]).
//!
//! **Textures.** The solution is computed with each patch's *mean* reflectance and emission
//! over its area ([the mesh docs](crate::mesh#textured-surfaces-and-vertex-colours)), and the
//! display shows those radiosities as they are, interpolated between vertices: texture detail
//! smaller than a patch is lost (the image shows the texture blurred to the patch size), but
//! the energy is right, each patch reflecting exactly the power `ρ̄ₚ Hₚ Aₚ` that the textured
//! surface reflects under the patch's (uniform) irradiance `Hₚ`. The alternative, modulating
//! per pixel (the interpolated reflected radiosity divided by `ρ̄ₚ`, times `ρ(uv)` at the
//! pixel), needs the rasterizer's baked shading to look up a texture per pixel, which
//! [`strahl_raster::Shading::Baked`] cannot (it interpolates given colours only): it would take
//! a change to `strahl-raster`, not made here. The facade's radiosity + ray tracing pipeline
//! (`strahl::combined`) keeps the detail: it hands the indirect *irradiance* to the tracer,
//! which multiplies it by the textured `ρ(uv)` at each hit.
//!
//! [`write_ply`] writes the solved mesh as ASCII PLY with vertex colours, which any mesh
//! viewer shows: 8-bit sRGB colours (radiance × `exposure`, clamped) and the linear radiance
//! as float properties `radiance_r`, `radiance_g`, `radiance_b`.

use std::io::{self, Write};

use glam::Vec3;
use strahl_raster::{Pipeline, Render, Shading};
use strahl_scene::Scene;

use crate::{PatchMesh, RadiosityError, Solved};

/// The per-vertex radiances of `solved`, one list per object of [`PatchMesh::to_scene`].
#[must_use]
pub fn vertex_radiance(solved: &Solved) -> Vec<Vec<Vec3>> {
    solved.mesh.per_object(&solved.vertex_radiance())
}

/// Renders `solved` through `scene`'s camera with `pipeline`'s settings (supersampling, tiles)
/// and baked shading of the vertex radiances.
///
/// # Errors
/// [`RadiosityError::Display`] if the meshed scene or its colours are rejected.
pub fn render(
    solved: &Solved,
    scene: &Scene,
    pipeline: &Pipeline,
) -> Result<Render, RadiosityError> {
    let meshed = solved.mesh.to_scene(scene)?;
    let pipeline = Pipeline {
        shading: Shading::Baked(vertex_radiance(solved)),
        ..pipeline.clone()
    };
    pipeline
        .render(&meshed)
        .map_err(|e| RadiosityError::Display(e.to_string()))
}

fn srgb8(v: f32) -> u8 {
    let v = v.clamp(0.0, 1.0);
    let s = if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}

/// Writes `mesh` with per-vertex `radiance` (one per vertex) as ASCII PLY: triangles (two per
/// quad patch), sRGB colours of `radiance × exposure`, and the linear radiance.
///
/// # Errors
/// I/O errors of `out`.
///
/// # Panics
/// If `radiance.len()` is not the number of vertices.
pub fn write_ply(
    mesh: &PatchMesh,
    radiance: &[Vec3],
    exposure: f32,
    out: &mut impl Write,
) -> io::Result<()> {
    assert_eq!(
        radiance.len(),
        mesh.positions.len(),
        "one radiance per vertex"
    );
    let (tris, _) = mesh.triangles();
    writeln!(
        out,
        "ply\nformat ascii 1.0\ncomment strahl radiosity solution"
    )?;
    writeln!(out, "element vertex {}", mesh.positions.len())?;
    for p in ["x", "y", "z"] {
        writeln!(out, "property float {p}")?;
    }
    for p in ["red", "green", "blue"] {
        writeln!(out, "property uchar {p}")?;
    }
    for p in ["radiance_r", "radiance_g", "radiance_b"] {
        writeln!(out, "property float {p}")?;
    }
    writeln!(out, "element face {}", tris.len())?;
    writeln!(out, "property list uchar int vertex_indices\nend_header")?;
    for (p, l) in mesh.positions.iter().zip(radiance) {
        let c = *l * exposure;
        writeln!(
            out,
            "{} {} {} {} {} {} {} {} {}",
            p.x,
            p.y,
            p.z,
            srgb8(c.x),
            srgb8(c.y),
            srgb8(c.z),
            l.x,
            l.y,
            l.z
        )?;
    }
    for t in tris {
        writeln!(out, "3 {} {} {}", t[0], t[1], t[2])?;
    }
    Ok(())
}
