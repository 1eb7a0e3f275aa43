//! What the fuzz targets share: a working folder per target and process, holding the files
//! that inputs may name (meshes, MTL files, textures, buffers), and the OBJ/MTL split.

use std::io::Cursor;
use std::path::{Path, PathBuf};

/// The repository's root (this crate is `fuzz/` in it).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fuzz/ has a parent")
        .to_path_buf()
}

/// The folders whose OBJ and MTL files are copied into every working folder, so that a TOML
/// scene's `mesh` key and an OBJ file's `mtllib` can name the repository's test meshes and
/// material libraries (as the seeds do).
const MESH_DIRS: &[&str] = &[
    "crates/io/tests/data",
    "crates/io/tests/data/bad",
    "tests/scenes/cornell-box",
    "tests/scenes/furnace",
];

/// The separator between the OBJ part and the MTL part of an `obj_mtl` input (a comment line
/// in OBJ, so that an input without it is one OBJ file).
pub const MTL_SEPARATOR: &[u8] = b"\n#--mtl--\n";

/// The working folder of fuzz target `target` in this process, created on first use:
/// `strahl-fuzz-TARGET-PID` in the system's temporary folder, holding copies of the
/// repository's test meshes and MTL files, the textures `tex.png` (2 × 2 RGBA), `grey.png`
/// (16-bit grey), `tex.jpg` (4 × 4), `bad.png` (not an image) and `sky.exr`, and the files
/// of [`gltf_files`].
pub fn workdir(target: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("strahl-fuzz-{target}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("create the working folder");
    let repo = repo();
    for d in MESH_DIRS {
        let Ok(entries) = std::fs::read_dir(repo.join(d)) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            let ext = p.extension().and_then(|x| x.to_str()).unwrap_or("");
            if matches!(ext, "obj" | "mtl") {
                let to = dir.join(e.file_name());
                if !to.exists() {
                    std::fs::copy(&p, &to).expect("copy a mesh");
                }
            }
        }
    }
    for (name, bytes) in textures() {
        std::fs::write(dir.join(name), bytes).expect("write a texture");
    }
    for (name, bytes) in gltf_files() {
        std::fs::write(dir.join(name), bytes).expect("write a glTF file");
    }
    dir
}

/// The external files the glTF seeds (the fixtures of `crates/io/tests/gltf*.rs`) name:
/// the reference buffer of `crates/io/tests/gltf_fixtures` (a triangle, its `u16` indices, two
/// triangles: 116 bytes) as `the data.bin` and `buf.bin`, and images under their names.
pub fn gltf_files() -> Vec<(&'static str, Vec<u8>)> {
    let floats =
        |v: &[[f32; 3]]| -> Vec<u8> { v.iter().flatten().flat_map(|f| f.to_le_bytes()).collect() };
    let mut buffer = floats(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    for i in [0u16, 1, 2] {
        buffer.extend(i.to_le_bytes());
    }
    buffer.extend([0, 0]);
    buffer.extend(floats(&[
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ]));
    let t = textures();
    let png = t[0].1.clone();
    let jpg = t[2].1.clone();
    vec![
        ("the data.bin", buffer.clone()),
        ("buf.bin", buffer),
        ("base.png", png.clone()),
        ("mr.png", png),
        ("glow.jpg", jpg),
    ]
}

/// The fixture textures of [`workdir`]: `tex.png`, `grey.png`, `tex.jpg`, `bad.png`, and the
/// environment map `sky.exr` (4 × 2, RGB f32).
pub fn textures() -> Vec<(&'static str, Vec<u8>)> {
    use image::{DynamicImage, ImageBuffer, ImageFormat, Luma, Rgb, Rgba};
    let encode = |image: DynamicImage, format: ImageFormat| {
        let mut bytes = Vec::new();
        image
            .write_to(&mut Cursor::new(&mut bytes), format)
            .expect("encode a texture");
        bytes
    };
    let rgba = ImageBuffer::from_fn(2, 2, |x, y| {
        Rgba([(x * 255) as u8, (y * 255) as u8, 64, 200])
    });
    let grey = ImageBuffer::from_fn(3, 1, |x, _| Luma([(x * 30000) as u16]));
    let rgb = ImageBuffer::from_fn(4, 4, |x, y| Rgb([(x * 60) as u8, (y * 60) as u8, 128]));
    vec![
        (
            "tex.png",
            encode(DynamicImage::ImageRgba8(rgba), ImageFormat::Png),
        ),
        (
            "grey.png",
            encode(DynamicImage::ImageLuma16(grey), ImageFormat::Png),
        ),
        (
            "tex.jpg",
            encode(DynamicImage::ImageRgb8(rgb), ImageFormat::Jpeg),
        ),
        ("bad.png", b"\x89PNG\r\n\x1a\n not really".to_vec()),
        ("sky.exr", sky()),
    ]
}

/// A 4 × 2 EXR environment map, written by strahl.
fn sky() -> Vec<u8> {
    let pixels = (0..8)
        .map(|i| glam::Vec3::new(0.25 * i as f32, 0.5, 1.0))
        .collect();
    let image = strahl_scene::Image::from_pixels(4, 2, pixels);
    let path = std::env::temp_dir().join(format!("strahl-fuzz-sky-{}.exr", std::process::id()));
    strahl_io::image::write_exr(&path, &image).expect("write sky.exr");
    let bytes = std::fs::read(&path).expect("read sky.exr");
    let _ = std::fs::remove_file(&path);
    bytes
}

/// Splits `data` at the first [`MTL_SEPARATOR`]: (OBJ part, MTL part); without one, all of it
/// is the OBJ part and the MTL part is empty.
pub fn split_obj_mtl(data: &[u8]) -> (&[u8], &[u8]) {
    match data
        .windows(MTL_SEPARATOR.len())
        .position(|w| w == MTL_SEPARATOR)
    {
        Some(at) => (&data[..at], &data[at + MTL_SEPARATOR.len()..]),
        None => (data, &[]),
    }
}

/// Writes `bytes` to `path`, which the target owns (a failure is the fuzzer's environment,
/// not a finding of the loader: it panics with the reason).
pub fn write(path: &Path, bytes: &[u8]) {
    std::fs::write(path, bytes).unwrap_or_else(|e| panic!("write {}: {e}", path.display()));
}
