//! The lecture's second pipeline, Phong shading with a z-buffer: normals interpolated across each
//! triangle during rasterization and Phong's local model evaluated per pixel, hidden
//! surfaces removed by the z-buffer.
//!
//! ```text
//! scene database → modeling transform → trivial accept/reject → lighting (per pixel)
//!   → viewing transform → clipping → rasterization + z-buffer → Phong shading → display
//! ```
//!
//! `cargo run --release --example phong_zbuffer -- [SIZE] [OUT.png]`: the Cornell box. Its area
//! light lights it as a point at the light's centroid with the light's radiant intensity
//! `I(ω) = L_e A max(0, n · ω)` (the lecture's approximation, as for Whitted; no shadows).

use std::{error::Error, path::PathBuf};

use strahl::io::image::{PngOptions, write_png};
use strahl::raster::{Pipeline, Shading};
use strahl::scene::presets;

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let out = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "out/phong_zbuffer.png".into()),
    );
    let scene = presets::cornell_box().with_resolution(size, size)?;
    let render = Pipeline {
        shading: Shading::Phong,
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
