//! The lecture's last pipeline, radiosity + ray tracing: radiosity solves the diffuse
//! interreflection first (view-independent), then the ray tracer renders the view — mirror
//! reflection and refraction by tracing, direct light by shadow rays (soft, from the area
//! light), and the indirect diffuse light read from the radiosity solution at each hit.
//!
//! ```text
//! pass 1: scene → meshing → form factors → solve Bᵢ = Eᵢ + ρᵢ Σⱼ Fᵢⱼ Bⱼ → indirect Σⱼ Fᵢⱼ (Bⱼ − Eⱼ)
//! pass 2: eye rays → hit → emission + direct light (shadow rays) + ρ/π · indirect (pass 1)
//!                        + reflection / refraction rays (recursively)
//! ```
//!
//! `cargo run --release --example radiosity_raytrace -- [SIZE] [OUT.png] [PATCHES]`: the Cornell box with
//! a mirror and a glass sphere; the mirror shows the radiosity-lit room, the walls bleed their
//! colour onto the floor and the spheres, the area light casts soft shadows.

use std::{error::Error, path::PathBuf};

use strahl::combined::RadiosityTrace;
use strahl::io::image::{PngOptions, write_png};
use strahl::radiosity::{Meshing, Radiosity};
use strahl::sampling::Pattern;
use strahl::scene::presets;
use strahl::trace::{Distributed, Whitted};

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let out = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "out/radiosity_raytrace.png".into()),
    );
    let patches: u32 = args.next().map_or(Ok(2000), |s| s.parse())?;
    let scene = presets::cornell_box_spheres().with_resolution(size, size)?;
    let pipeline = RadiosityTrace {
        radiosity: Radiosity {
            meshing: Meshing::PatchCount(patches),
            ..Radiosity::default()
        },
        tracer: Distributed {
            base: Whitted {
                samples_per_pixel: 16,
                pattern: Pattern::Jittered,
                fresnel: true,
                ..Whitted::default()
            },
            light_samples: 2,
            stratified: true,
            ..Distributed::default()
        },
        ..RadiosityTrace::default()
    };
    let result = pipeline.render(&scene)?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    write_png(&out, &result.render.film.to_image(), &PngOptions::default())?;
    println!(
        "wrote {} ({size}×{size}): radiosity {} patches in {:.2} s, tracing {:.2} s ({} rays)",
        out.display(),
        result.solved.mesh.len(),
        result.radiosity_seconds,
        result.render.stats.wall_seconds,
        result.render.stats.total_rays(),
    );
    Ok(())
}
