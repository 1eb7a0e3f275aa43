//! A ray-cast preview of the built-in Cornell box: primary rays only, eye-light shading
//! (reflectance × |cos θ| toward the eye), the light's own radiance where it is seen.
//!
//! `cargo run --release --example preview -- [WIDTH] [OUT.png]` (default 256, `out/preview.png`).
//! It exercises the scene model, the accelerator and the sampling patterns until the Whitted
//! tracer renders the box for real.

use std::{error::Error, fs, path::PathBuf};

use strahl::bvh::Accelerator;
use strahl::geometry::Intersect;
use strahl::glam::{UVec2, Vec2, Vec3};
use strahl::sampling::{Pattern, PixelPattern};
use strahl::scene::presets;

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let out = PathBuf::from(args.next().unwrap_or_else(|| "out/preview.png".into()));
    let scene = presets::cornell_box();
    let camera = scene.camera().with_resolution(size, size);
    let (prims, owner, _) = scene.primitives();
    let geometry = Accelerator::new(prims.clone());
    let spp = 4;
    let pattern = PixelPattern::new(Pattern::Jittered, spp, 0);
    let mut offsets = vec![Vec2::ZERO; spp as usize];
    let mut img = image::RgbImage::new(size, size);
    for (i, j, px) in img.enumerate_pixels_mut() {
        pattern.fill(UVec2::new(i, j), &mut offsets);
        let mut sum = Vec3::ZERO;
        for o in &offsets {
            let ray = camera.ray(Vec2::new(i as f32, j as f32) + *o, Vec2::ZERO, 0.0);
            if let Some(hit) = geometry.intersect(&ray) {
                let material = scene
                    .material(scene.objects()[owner[hit.primitive as usize] as usize].material);
                let n = prims[hit.primitive as usize].normal(Vec3::ZERO);
                sum += material.emission + material.diffuse * n.dot(ray.direction).abs();
            }
        }
        // Display: clamp to [0, 1] (the light, radiance 17, saturates) and a 2.2 gamma.
        let c = (sum / spp as f32).min(Vec3::ONE).powf(1.0 / 2.2) * 255.0;
        *px = image::Rgb([c.x as u8, c.y as u8, c.z as u8]);
    }
    if let Some(dir) = out.parent() {
        fs::create_dir_all(dir)?;
    }
    img.save(&out)?;
    println!(
        "wrote {} ({size}×{size}, {spp} jittered samples per pixel)",
        out.display()
    );
    Ok(())
}
