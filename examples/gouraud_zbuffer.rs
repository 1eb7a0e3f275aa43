//! The lecture's first pipeline, Gouraud shading with a z-buffer: lighting (Phong's local model)
//! at the vertices before rasterization, colours interpolated across each triangle, hidden
//! surfaces removed by the z-buffer.
//!
//! ```text
//! scene database → modeling transform → trivial accept/reject → lighting (per vertex)
//!   → viewing transform → clipping → rasterization + z-buffer → Gouraud shading → display
//! ```
//!
//! `cargo run --release --example gouraud_zbuffer -- [SIZE] [OUT.png]`: the Cornell box with a
//! point light where its area light is, of the light's on-axis radiant intensity L_e·A (point
//! lights only: the rasterizer has no area lights and no shadows).

use std::{error::Error, path::PathBuf};

use strahl::glam::Vec3;
use strahl::io::image::{PngOptions, write_png};
use strahl::raster::{Pipeline, Shading};
use strahl::scene::{Light, presets};

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let out = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "out/gouraud_zbuffer.png".into()),
    );
    let cornell = presets::cornell_box();
    let scene = cornell
        .to_builder()
        .camera(cornell.camera().with_resolution(size, size))
        .light(Light::point(
            Vec3::new(278.0, 540.0, 279.5),
            Vec3::new(17.0, 12.0, 4.0) * 13650.0,
        ))
        .build()?;
    let render = Pipeline {
        shading: Shading::Gouraud,
        ..Pipeline::default()
    }
    .render(&scene)?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    write_png(&out, &render.image, &PngOptions::default())?;
    println!(
        "wrote {} ({size}×{size}); stages: {:?}",
        out.display(),
        render.stats
    );
    Ok(())
}
