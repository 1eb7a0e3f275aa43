//! Photon mapping (Hachisuka and Jensen 2009, stochastic progressive photon mapping): the
//! Cornell box with a glass sphere on the floor, whose caustic — the light the sphere focuses
//! onto the floor at its foot — the path tracer finds only by chance. 256 passes of camera
//! paths and photons at 256 × 256 to `out/photon_mapping.png`.
//!
//! `cargo run --release --example photon_mapping -- [SIZE] [OUT.png] [PASSES]`. Each pass
//! traces one camera path per pixel to its first diffuse surface, shoots a photon per pixel
//! from the light, and shrinks each pixel's gather radius; the caustic sharpens pass by pass.
//! The same from the command line: `strahl render tests/scenes/cornell-box/scene-caustic.toml
//! --pipeline photon --spp 256 --fresnel`.

use std::{error::Error, fs, path::PathBuf};

use strahl::io::image::{PngOptions, write_png};
use strahl::scene::presets;
use strahl::trace::Sppm;

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let out = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "out/photon_mapping.png".into()),
    );
    let passes: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let scene = presets::caustic_box().with_resolution(size, size)?;
    let mut sppm = Sppm::default().with_passes(passes);
    sppm.base.base.base.fresnel = true;
    let out_render = sppm.render(&scene, &strahl::geometry_of(&scene));
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir)?;
    }
    write_png(&out, &out_render.render.image(), &PngOptions::default())?;
    let (s, last) = (out_render.render.stats, out_render.passes.last());
    println!(
        "wrote {} ({size}×{size}, {passes} passes) in {:.2} s: {} photons shot, {} stored, \
         mean radius {:.2} after the last pass",
        out.display(),
        s.wall_seconds,
        s.photons.emitted,
        s.photons.stored,
        last.map_or(0.0, |p| p.mean_radius)
    );
    Ok(())
}
