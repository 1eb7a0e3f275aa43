//! A ray-cast preview of the Cornell box: primary rays only, eye-light shading
//! (reflectance × |cos θ| toward the eye), the light's own radiance where it is seen.
//!
//! `cargo run --release --example preview -- [WIDTH] [OUT.png]` (default 256, `out/preview.png`).
//! It exercises the geometry (watertight triangles, brute-force `Intersect`) and sampling
//! (jittered pixel samples) crates until the Whitted tracer renders the box for real.

use std::{error::Error, fs, path::PathBuf};

use strahl::geometry::{Intersect, Primitive, PrimitiveList, Ray, Triangle};
use strahl::glam::{UVec2, Vec3};
use strahl::sampling::{Pattern, PixelPattern};

const BOX: &str = "tests/scenes/cornell-box";
/// (OBJ file, diffuse reflectance, emitted radiance), as in the box's `scene.toml`.
const OBJECTS: [(&str, [f32; 3], [f32; 3]); 8] = [
    ("floor", [0.725, 0.71, 0.68], [0.0; 3]),
    ("ceiling", [0.725, 0.71, 0.68], [0.0; 3]),
    ("back_wall", [0.725, 0.71, 0.68], [0.0; 3]),
    ("left_wall", [0.63, 0.065, 0.05], [0.0; 3]),
    ("right_wall", [0.14, 0.45, 0.091], [0.0; 3]),
    ("short_block", [0.725, 0.71, 0.68], [0.0; 3]),
    ("tall_block", [0.725, 0.71, 0.68], [0.0; 3]),
    ("light", [0.0; 3], [17.0, 12.0, 4.0]),
];

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let out = PathBuf::from(args.next().unwrap_or_else(|| "out/preview.png".into()));
    // Each triangle of these OBJ files has its own three `v` lines, in order.
    let (mut prims, mut shade) = (Vec::new(), Vec::new());
    for (name, rho, emit) in OBJECTS {
        let path = format!("{}/{BOX}/{name}.obj", env!("CARGO_MANIFEST_DIR"));
        let v: Vec<Vec3> = fs::read_to_string(&path)?
            .lines()
            .filter_map(|l| l.strip_prefix("v "))
            .map(|l| {
                l.split_whitespace()
                    .map(str::parse)
                    .collect::<Result<Vec<f32>, _>>()
            })
            .map(|c| c.map(|c| Vec3::new(c[0], c[1], c[2])))
            .collect::<Result<_, _>>()?;
        for t in v.chunks_exact(3) {
            prims.push(Primitive::Triangle(Triangle::new(t[0], t[1], t[2])));
            shade.push((Vec3::from(rho), Vec3::from(emit)));
        }
    }
    let scene = PrimitiveList::new(prims);
    // The box's pinhole camera: eye (278, 273, −800) looking along +z, 39.3077° vertical FOV.
    let (eye, tan) = (
        Vec3::new(278.0, 273.0, -800.0),
        (39.307_648_f32.to_radians() / 2.0).tan(),
    );
    let pattern = PixelPattern::new(Pattern::Jittered, 4, 0);
    let mut offsets = vec![Default::default(); 4];
    let mut img = image::RgbImage::new(size, size);
    for (i, j, px) in img.enumerate_pixels_mut() {
        pattern.fill(UVec2::new(i, j), &mut offsets);
        let mut sum = Vec3::ZERO;
        for o in &offsets {
            let sx = (2.0 * (i as f32 + o.x) / size as f32 - 1.0) * tan;
            let sy = (1.0 - 2.0 * (j as f32 + o.y) / size as f32) * tan;
            let dir = (Vec3::Z + sx * Vec3::NEG_X + sy * Vec3::Y).normalize();
            let ray = Ray::new(eye, dir);
            if let Some(hit) = scene.intersect(&ray) {
                let (rho, emit) = shade[hit.primitive as usize];
                let n = scene.primitives()[hit.primitive as usize].normal(Vec3::ZERO);
                sum += emit + rho * n.dot(dir).abs();
            }
        }
        // Display: clamp to [0, 1] (the light, radiance 17, saturates) and a 2.2 gamma.
        let c = (sum / 4.0).min(Vec3::ONE).powf(1.0 / 2.2) * 255.0;
        *px = image::Rgb([c.x as u8, c.y as u8, c.z as u8]);
    }
    if let Some(dir) = out.parent() {
        fs::create_dir_all(dir)?;
    }
    img.save(&out)?;
    println!(
        "wrote {} ({size}×{size}, 4 jittered samples per pixel)",
        out.display()
    );
    Ok(())
}
