//! Path tracing (Kajiya 1986): the Cornell box with a mirror sphere (left in the image) and a
//! glass sphere (right), every bounce of light traced, at 256 × 256 with 256 Sobol' samples
//! per pixel to `out/path_tracing.png`.
//!
//! `cargo run --release --example path_tracing -- [SIZE] [OUT.png] [SPP]`. What the Whitted
//! and distributed tracers leave black is lit: the ceiling and the shadowed sides by light
//! bounced off the walls, the white walls near the red and green ones by colour bleeding, the
//! spheres' undersides by the floor; the mirror shows the whole lit room, and the glass casts
//! a caustic onto the floor (found only by paths that hit the light through it: noisy, the
//! photon map's job). The same from the command line: `strahl render --pipeline path --spp
//! 256 --fresnel`.

use std::{error::Error, fs, path::PathBuf};

use strahl::io::image::{PngOptions, write_png};
use strahl::scene::presets;
use strahl::trace::PathTracer;

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let out = PathBuf::from(args.next().unwrap_or_else(|| "out/path_tracing.png".into()));
    let spp: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let scene = presets::cornell_box_spheres().with_resolution(size, size)?;
    let mut tracer = PathTracer::default();
    tracer.base.base.samples_per_pixel = spp;
    tracer.base.base.fresnel = true;
    let render = tracer.render(&scene, &strahl::geometry_of(&scene));
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir)?;
    }
    write_png(&out, &render.film.to_image(), &PngOptions::default())?;
    let s = render.stats;
    println!(
        "wrote {} ({size}×{size}, {spp} spp) in {:.2} s: {} paths, {:.2} bounces on average, \
         {} ended by the roulette",
        out.display(),
        s.wall_seconds,
        s.paths(),
        s.mean_path_length(),
        s.stops.roulette
    );
    Ok(())
}
