//! A real asset: a glTF model with vertex normals, texture coordinates and base-colour
//! textures (`examples/assets/textured_sphere.gltf`, written by
//! `tools/assets/make_textured_sphere.py`), smooth-shaded and textured. The file brings no
//! light, so the loader lights it by a uniform white environment, as glTF viewers do (its
//! report says so); the distributed tracer samples that environment with shadow rays, so the
//! sphere casts a soft contact shadow on the floor. 256 × 256, the default 16 Sobol' spp, to
//! `out/textured_model.png`.
//!
//! `cargo run --release --example textured_model -- [SIZE] [OUT.png]`. The same from the
//! command line: `strahl render examples/assets/textured_sphere.gltf --pipeline distributed`
//! (`strahl info` on the file lists its textures and which meshes have normals and uvs).

use std::{error::Error, fs, path::PathBuf};

use strahl::io::image::{PngOptions, write_png};
use strahl::io::load_gltf_with_report;
use strahl::trace::Distributed;

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().map_or(Ok(256), |s| s.parse())?;
    let out = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "out/textured_model.png".into()),
    );
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/assets/textured_sphere.gltf"
    );
    let (scene, report) = load_gltf_with_report(file)?;
    for note in &report.notes {
        println!("note: {note}");
    }
    let camera = scene.camera().with_resolution(size, size);
    let scene = scene.with_camera(camera)?;
    let render = Distributed::default().render(&scene, &strahl::geometry_of(&scene));
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir)?;
    }
    write_png(&out, &render.image(), &PngOptions::default())?;
    println!(
        "wrote {} ({size}×{size}, the default distributed settings); stats: {}",
        out.display(),
        render.stats.to_json()
    );
    Ok(())
}
