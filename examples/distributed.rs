//! Distributed ray tracing (Cook, Porter and Carpenter 1984): the Cornell box without its
//! blocks, with a glossy mirror sphere (left in the image), a blue sphere moving toward it
//! while the shutter is open (right, in front), soft shadows from the area light, and a thin
//! lens focused on the mirror sphere, so that the back wall and the moving sphere are out of
//! focus. 256 × 256, 64 jittered samples per pixel, 4 light samples, to `out/distributed.png`.
//!
//! `cargo run --release --example distributed -- [SIZE] [OUT.png]`. The same from the command
//! line (on a TOML scene): `strahl render --pipeline distributed --aperture-radius R
//! --focus-distance D --shutter 0,1 --light-samples 4`.

use std::{error::Error, fs, path::PathBuf};

use strahl::glam::Vec3;
use strahl::io::image::{PngOptions, write_png};
use strahl::sampling::Pattern;
use strahl::scene::{Material, ObjectDesc, Scene, presets};
use strahl::trace::{Distributed, Whitted};

/// The box with the two spheres, seen through a thin lens with the shutter open over [0, 1].
fn scene(size: u32) -> Result<Scene, Box<dyn Error>> {
    let cornell = presets::cornell_box();
    // Millimetres, +y up; the camera looks along +z, so image left is world +x.
    let glossy = Vec3::new(380.0, 100.0, 350.0);
    let cam = cornell.camera();
    // Focused on the near side of the mirror sphere, along the view direction.
    let focus = (glossy - cam.position).dot(cam.frame().2) - 100.0;
    let camera = cam
        .with_resolution(size, size)
        .with_thin_lens(20.0, focus)
        .with_shutter(0.0, 1.0);
    let scene = cornell
        .to_builder()
        .camera(camera)
        .retain_objects(|o| !o.name.ends_with("_block"))
        .material(
            "glossy",
            Material::default()
                .with_mirror(Vec3::splat(0.8))
                .with_gloss(200.0),
        )
        .material("blue", Material::diffuse(Vec3::new(0.15, 0.25, 0.7)))
        .object(ObjectDesc::sphere("glossy", glossy, 100.0, "glossy"))
        .object(
            ObjectDesc::sphere("moving", Vec3::new(150.0, 70.0, 120.0), 70.0, "blue")
                .moving(Vec3::new(60.0, 0.0, 0.0)),
        )
        .build()?;
    Ok(scene)
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let out = PathBuf::from(args.next().unwrap_or_else(|| "out/distributed.png".into()));
    let scene = scene(size)?;
    let tracer = Distributed {
        base: Whitted {
            samples_per_pixel: 64,
            pattern: Pattern::Jittered,
            ..Whitted::default()
        },
        light_samples: 4,
        stratified: true,
        ..Distributed::default()
    };
    let render = tracer.render(&scene, &strahl::geometry_of(&scene));
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir)?;
    }
    write_png(&out, &render.film.to_image(), &PngOptions::default())?;
    println!(
        "wrote {} ({size}×{size}, 64 jittered spp, 4 light samples); stats: {}",
        out.display(),
        render.stats.to_json()
    );
    Ok(())
}
