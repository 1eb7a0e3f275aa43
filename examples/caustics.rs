//! The caustic scene (the Cornell box with a glass sphere on the floor) in every tracing
//! pipeline, side by side at about the same cost, to `out/caustics.png`: Whitted (no caustic:
//! the sphere's shadow is black), distributed (soft shadow, still no caustic), path tracing
//! (the caustic, noisy: found only by paths that reach the light through the glass), photon
//! mapping (the caustic, sharp and smooth), radiosity + ray tracing with its photon pass (the
//! caustic from a photon map).
//!
//! `cargo run --release --example caustics -- [SIZE] [OUT.png] [SPP]` (SPP: samples or
//! passes of the three last; the image is five SIZE × SIZE panels wide).

use std::{error::Error, fs, path::PathBuf};

use strahl::combined::RadiosityTrace;
use strahl::io::image::{PngOptions, write_png};
use strahl::scene::{Image, presets};
use strahl::trace::{Distributed, PathTracer, Sppm, Whitted};

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().map_or(Ok(160), |s| s.parse())?;
    let out = PathBuf::from(args.next().unwrap_or_else(|| "out/caustics.png".into()));
    let spp: u32 = args.next().map_or(Ok(64), |s| s.parse())?;
    let scene = presets::caustic_box().with_resolution(size, size)?;
    let geometry = strahl::geometry_of(&scene);
    let whitted = Whitted {
        fresnel: true,
        ..Whitted::default()
    };
    let mut distributed = Distributed::default();
    distributed.base.fresnel = true;
    distributed.base.samples_per_pixel = spp;
    let mut path = PathTracer::default();
    path.base.base = distributed.base;
    let mut photon = Sppm::default().with_passes(spp);
    photon.base.base.base.fresnel = true;
    let combined = RadiosityTrace {
        tracer: distributed,
        ..RadiosityTrace::default()
    };
    let panels = [
        whitted.render(&scene, &geometry).image(),
        distributed.render(&scene, &geometry).image(),
        path.render(&scene, &geometry).image(),
        photon.render(&scene, &geometry).render.image(),
        combined.render(&scene)?.render.image(),
    ];
    let mut row = Image::new(size * panels.len() as u32, size);
    for (k, panel) in panels.iter().enumerate() {
        for y in 0..size {
            for x in 0..size {
                row.set(k as u32 * size + x, y, panel.get(x, y));
            }
        }
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir)?;
    }
    write_png(&out, &row, &PngOptions::default())?;
    println!(
        "wrote {}: whitted, distributed, path, photon, radiosity-trace at {size}×{size}",
        out.display()
    );
    Ok(())
}
