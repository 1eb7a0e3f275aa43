//! The lecture's third pipeline, radiosity with Gouraud shading and a z-buffer: the diffuse
//! interreflection solved once for the whole scene (view-independent), the vertex radiosities
//! a "new database" that the rasterizer interpolates.
//!
//! ```text
//! scene database → meshing → form factors → solve Bᵢ = Eᵢ + ρᵢ Σⱼ Fᵢⱼ Bⱼ → vertex radiosities
//!   → (new database) → viewing transform → clipping → rasterization + z-buffer
//!   → Gouraud shading → display
//! ```
//!
//! `cargo run --release --example radiosity_gouraud -- [SIZE] [OUT.png] [PATCHES]`: the built-in
//! Cornell box lit by its area light, about PATCHES patches (default 2000), ray-cast form
//! factors, Gauss–Seidel.

use std::{error::Error, path::PathBuf};

use strahl::io::image::{PngOptions, write_png};
use strahl::radiosity::{Meshing, Radiosity, display};
use strahl::raster::Pipeline;
use strahl::scene::presets;

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let out = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "out/radiosity_gouraud.png".into()),
    );
    let patches: u32 = args.next().map_or(Ok(2000), |s| s.parse())?;
    let cornell = presets::cornell_box();
    let scene = cornell
        .to_builder()
        .camera(cornell.camera().with_resolution(size, size))
        .build()?;
    let radiosity = Radiosity {
        meshing: Meshing::PatchCount(patches),
        ..Radiosity::default()
    };
    let solved = strahl::solve_radiosity(&scene, &radiosity)?;
    let render = display::render(&solved, &scene, &Pipeline::gouraud())?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    write_png(&out, &render.image, &PngOptions::default())?;
    let last = solved.solution.history.last().map_or(0.0, |i| i.residual);
    println!(
        "wrote {} ({size}×{size}); {} patches, form factors {:.2} s, solve {:.3} s, {} \
         iterations to residual {last:.1e}",
        out.display(),
        solved.mesh.len(),
        solved.form_factor_seconds,
        solved.solve_seconds,
        solved.solution.history.len() - 1,
    );
    Ok(())
}
