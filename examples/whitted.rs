//! Whitted ray tracing (pure ray tracing, the lecture's fourth pipeline): the Cornell box with
//! its two blocks replaced by a mirror sphere (left in the image) and a glass sphere (right),
//! rendered at 256 × 256 with 4 jittered samples per pixel to `out/whitted.png`.
//!
//! `cargo run --release --example whitted -- [SIZE] [OUT.png]`. The mirror shows the room
//! (and the glass sphere); the glass sphere shows the floor and the back wall refracted,
//! upside down, with Fresnel reflections at its rim. The command-line tool renders any scene:
//! `cargo run --release -p strahl-cli -- render --help`.

use std::{error::Error, fs, path::PathBuf};

use strahl::io::image::{PngOptions, write_png};
use strahl::sampling::Pattern;
use strahl::scene::{Scene, presets};
use strahl::trace::Whitted;

/// The built-in box without its blocks, plus the two spheres, at `size` × `size` pixels.
fn scene(size: u32) -> Result<Scene, Box<dyn Error>> {
    Ok(presets::cornell_box_spheres().with_resolution(size, size)?)
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let out = PathBuf::from(args.next().unwrap_or_else(|| "out/whitted.png".into()));
    let scene = scene(size)?;
    let tracer = Whitted {
        samples_per_pixel: 4,
        pattern: Pattern::Jittered,
        fresnel: true,
        ..Whitted::default()
    };
    let render = tracer.render(&scene, &strahl::geometry_of(&scene));
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir)?;
    }
    write_png(&out, &render.film.to_image(), &PngOptions::default())?;
    let s = render.stats;
    println!(
        "wrote {} ({size}×{size}, 4 jittered spp) in {:.2} s; rays: {:?}",
        out.display(),
        s.wall_seconds,
        s.rays
    );
    Ok(())
}
