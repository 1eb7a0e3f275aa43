//! Writes the seed corpora of the fuzz targets to `fuzz/seeds/TARGET/` (see README.md):
//!
//! - `toml_scene`: the repository's TOML scenes (`tests/scenes/**`, `crates/io/tests/data/**`,
//!   and those the tests wrote to `target/tmp/`), and a few that use every key;
//! - `obj_mtl`: each test OBJ file with the MTL file it names (split by the separator of
//!   `strahl_io_fuzz::MTL_SEPARATOR`), each test MTL file after a quad that uses its first
//!   material, and a textured quad;
//! - `gltf`: `examples/assets/*.gltf` and the glTF files the tests wrote to `target/tmp/gltf/`;
//! - `glb`: the GLB files the tests wrote, and every `gltf` seed wrapped in a GLB container;
//! - `texture_png_jpeg`: PNG and JPEG files of every colour type, and those the tests wrote;
//! - `exr`: EXR files of every compression, sample type and block layout the `exr` crate
//!   writes, and those the tests wrote (and the small ones of `target/peers/`).
//!
//! Run `cargo test -p strahl-io` first for the fixtures in `target/tmp/` (they are optional).
//! Usage: `cargo run --manifest-path fuzz/Cargo.toml --example make_seeds`.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use exr::prelude::{self as x, WritableImage as _};
use image::{DynamicImage, ImageBuffer, ImageFormat, Luma, LumaA, Rgb, Rgba};
use strahl_io_fuzz::{MTL_SEPARATOR, repo};

/// Seeds larger than this are left out (they slow the fuzzer down).
const MAX_SEED: u64 = 256 << 10;

fn main() {
    let repo = repo();
    let out = repo.join("fuzz/seeds");
    let _ = std::fs::remove_dir_all(&out);
    let mut seeds = Seeds { out, count: 0 };
    let tmp = repo.join("target/tmp");

    // TOML scenes.
    let mut tomls = files(&repo.join("tests/scenes"), &["toml"]);
    tomls.extend(files(&repo.join("crates/io/tests/data"), &["toml"]));
    tomls.extend(files(&tmp, &["toml"]));
    for f in &tomls {
        seeds.copy("toml_scene", f);
    }
    seeds.add("toml_scene", "every_key.toml", EVERY_KEY.as_bytes());

    // OBJ + MTL.
    let mut objs = files(&repo.join("crates/io/tests/data"), &["obj"]);
    objs.extend(files(&repo.join("tests/scenes"), &["obj"]));
    objs.extend(files(&tmp.join("textures"), &["obj"]));
    for f in &objs {
        let obj = std::fs::read(f).unwrap();
        let mut mtl = Vec::new();
        for line in String::from_utf8_lossy(&obj).lines() {
            if let Some(name) = line.strip_prefix("mtllib ") {
                if let Ok(bytes) = std::fs::read(f.parent().unwrap().join(name.trim())) {
                    mtl = bytes;
                }
            }
        }
        seeds.add("obj_mtl", &name_of(f), &join(&obj, &mtl));
    }
    let mut mtls = files(&repo.join("crates/io/tests/data"), &["mtl"]);
    mtls.extend(files(&tmp.join("textures"), &["mtl"]));
    for f in &mtls {
        let mtl = std::fs::read(f).unwrap();
        let first = String::from_utf8_lossy(&mtl)
            .lines()
            .find_map(|l| l.strip_prefix("newmtl ").map(|n| n.trim().to_string()))
            .unwrap_or_else(|| "m".into());
        let obj = format!("{QUAD_OBJ}usemtl {first}\nf 1/1/1 2/2/1 3/3/1 4/4/1\n");
        seeds.add("obj_mtl", &name_of(f), &join(obj.as_bytes(), &mtl));
    }
    let textured = format!("{QUAD_OBJ}usemtl t\nf 1/1/1 2/2/1 3/3/1 4/4/1\n");
    seeds.add(
        "obj_mtl",
        "textured.obj",
        &join(textured.as_bytes(), TEXTURED_MTL.as_bytes()),
    );

    // glTF and GLB.
    let mut gltfs = files(&repo.join("examples/assets"), &["gltf"]);
    gltfs.extend(files(&tmp.join("gltf"), &["gltf"]));
    for f in &gltfs {
        seeds.copy("gltf", f);
        let json = std::fs::read(f).unwrap();
        seeds.add("glb", &format!("{}.glb", name_of(f)), &glb(&json, None));
    }
    for f in files(&tmp.join("gltf"), &["glb"]) {
        seeds.copy("glb", &f);
    }

    // PNG and JPEG.
    for f in files(&tmp, &["png", "jpg", "jpeg"]) {
        seeds.copy("texture_png_jpeg", &f);
    }
    for (name, bytes) in images() {
        seeds.add("texture_png_jpeg", name, &bytes);
    }

    // EXR.
    for f in files(&tmp, &["exr"]) {
        seeds.copy("exr", &f);
    }
    for f in files(&repo.join("target/peers"), &["exr"]) {
        seeds.copy("exr", &f);
    }
    for (name, bytes) in exrs() {
        seeds.add("exr", &name, &bytes);
    }
    println!("{} seeds in {}", seeds.count, seeds.out.display());
}

/// The seed folders being written.
struct Seeds {
    out: PathBuf,
    count: usize,
}

impl Seeds {
    fn add(&mut self, target: &str, name: &str, bytes: &[u8]) {
        if bytes.len() as u64 > MAX_SEED {
            return;
        }
        let dir = self.out.join(target);
        std::fs::create_dir_all(&dir).unwrap();
        // Names from different folders may collide: number them.
        let path = dir.join(format!("{:04}-{name}", self.count));
        std::fs::write(path, bytes).unwrap();
        self.count += 1;
    }

    fn copy(&mut self, target: &str, file: &Path) {
        let bytes = std::fs::read(file).unwrap();
        self.add(target, &name_of(file), &bytes);
    }
}

/// The file name of `path`, with its parent folder's name (`cornell-box_scene.toml`).
fn name_of(path: &Path) -> String {
    let parent = path
        .parent()
        .and_then(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = path
        .file_name()
        .unwrap()
        .to_string_lossy()
        .replace(' ', "_");
    format!("{parent}_{name}")
}

/// Every file below `dir` (recursively) with one of the extensions, sorted; none if `dir`
/// does not exist.
fn files(dir: &Path, extensions: &[&str]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return out;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(files(&p, extensions));
        } else if p
            .extension()
            .and_then(|x| x.to_str())
            .is_some_and(|x| extensions.contains(&x.to_ascii_lowercase().as_str()))
            && p.metadata().is_ok_and(|m| m.len() <= MAX_SEED)
        {
            out.push(p);
        }
    }
    out.sort();
    out
}

/// An `obj_mtl` input: the OBJ part, the separator, the MTL part.
fn join(obj: &[u8], mtl: &[u8]) -> Vec<u8> {
    let mut v = obj.to_vec();
    v.extend_from_slice(MTL_SEPARATOR);
    v.extend_from_slice(mtl);
    v
}

/// A GLB container of `json` (padded with spaces) and `bin` (padded with zeros).
fn glb(json: &[u8], bin: Option<&[u8]>) -> Vec<u8> {
    let mut j = json.to_vec();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let mut body = Vec::new();
    body.extend((j.len() as u32).to_le_bytes());
    body.extend(b"JSON");
    body.extend(&j);
    if let Some(bin) = bin {
        let mut b = bin.to_vec();
        while b.len() % 4 != 0 {
            b.push(0);
        }
        body.extend((b.len() as u32).to_le_bytes());
        body.extend(b"BIN\0");
        body.extend(&b);
    }
    let mut out = b"glTF".to_vec();
    out.extend(2u32.to_le_bytes());
    out.extend((12 + body.len() as u32).to_le_bytes());
    out.extend(body);
    out
}

/// A unit quad with texture coordinates and a normal (no face: the seeds add theirs).
const QUAD_OBJ: &str =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n";

/// A material with every texture map strahl reads (the files are in the working folder).
const TEXTURED_MTL: &str = "newmtl t\nKd 0.5 0.5 0.5\nKs 0.2 0.2 0.2\nNs 10\nKe 0 0 0\n\
illum 2\nNi 1.5\nd 1\nmap_Kd -clamp on -s 1 1 1 tex.png\nmap_Ks -o 0 0 grey.png\n\
map_Ke -bm 1 tex.jpg\nmap_Bump -bm 0.5 grey.png\nnorm tex.png\nmap_d -imfchan m grey.png\n";

/// A TOML scene with every key of the format.
const EVERY_KEY: &str = r#"
[camera]
position = [0, 1, 5]
look_at = [0, 0.5, 0]
up = [0, 1, 0]
vertical_fov_degrees = 40
resolution = [16, 12]
aperture_radius = 0.05
focus_distance = 5.0
shutter = [0.0, 1.0]

[material.white]
diffuse = [0.7, 0.7, 0.7]
specular = [0.1, 0.1, 0.1]
shininess = 20
mirror = [0.1, 0.1, 0.1]
transmission = [0.0, 0.0, 0.0]
ior = 1.5
gloss = 100
emission = [0, 0, 0]
diffuse_texture = "tex.png"
specular_texture = "grey.png"

[material.lamp]
emission = [5, 5, 5]
emission_texture = "tex.jpg"

[[object]]
name = "floor"
mesh = "quad.obj"
material = "white"
translate = [0, -1, 0]
scale = [2, 1, 2]
normals = "smooth"
crease_angle = 45

[[object]]
name = "ball"
sphere = { center = [0, 0, 0], radius = 0.5 }
material = "white"
scale = 2
motion = [0.1, 0, 0]

[[object]]
name = "light"
mesh = "light.obj"
material = "lamp"
normals = "flat"

[[light]]
type = "point"
position = [0, 3, 0]
intensity = [10, 10, 10]

[render]
background = [0.1, 0.1, 0.1]
ambient = [0.05, 0.05, 0.05]

[environment]
image = "sky.exr"
scale = [1, 0.5, 2]
"#;

/// PNGs of every colour type the encoder writes and JPEGs (colour and grey).
fn images() -> Vec<(&'static str, Vec<u8>)> {
    let encode = |image: DynamicImage, format: ImageFormat| {
        let mut bytes = Vec::new();
        image
            .write_to(&mut Cursor::new(&mut bytes), format)
            .unwrap();
        bytes
    };
    let (w, h) = (5, 3);
    let v8 = |x: u32, y: u32, c: u32| ((x * 50 + y * 80 + c * 30) % 256) as u8;
    let v16 = |x: u32, y: u32, c: u32| ((x * 13000 + y * 20000 + c * 7000) % 65536) as u16;
    let png = ImageFormat::Png;
    let jpg = ImageFormat::Jpeg;
    vec![
        (
            "l8.png",
            encode(
                DynamicImage::ImageLuma8(ImageBuffer::from_fn(w, h, |x, y| Luma([v8(x, y, 0)]))),
                png,
            ),
        ),
        (
            "la8.png",
            encode(
                DynamicImage::ImageLumaA8(ImageBuffer::from_fn(w, h, |x, y| {
                    LumaA([v8(x, y, 0), v8(x, y, 1)])
                })),
                png,
            ),
        ),
        (
            "rgb8.png",
            encode(
                DynamicImage::ImageRgb8(ImageBuffer::from_fn(w, h, |x, y| {
                    Rgb([v8(x, y, 0), v8(x, y, 1), v8(x, y, 2)])
                })),
                png,
            ),
        ),
        (
            "rgba8.png",
            encode(
                DynamicImage::ImageRgba8(ImageBuffer::from_fn(w, h, |x, y| {
                    Rgba([v8(x, y, 0), v8(x, y, 1), v8(x, y, 2), v8(x, y, 3)])
                })),
                png,
            ),
        ),
        (
            "l16.png",
            encode(
                DynamicImage::ImageLuma16(ImageBuffer::from_fn(w, h, |x, y| Luma([v16(x, y, 0)]))),
                png,
            ),
        ),
        (
            "la16.png",
            encode(
                DynamicImage::ImageLumaA16(ImageBuffer::from_fn(w, h, |x, y| {
                    LumaA([v16(x, y, 0), v16(x, y, 1)])
                })),
                png,
            ),
        ),
        (
            "rgb16.png",
            encode(
                DynamicImage::ImageRgb16(ImageBuffer::from_fn(w, h, |x, y| {
                    Rgb([v16(x, y, 0), v16(x, y, 1), v16(x, y, 2)])
                })),
                png,
            ),
        ),
        (
            "rgba16.png",
            encode(
                DynamicImage::ImageRgba16(ImageBuffer::from_fn(w, h, |x, y| {
                    Rgba([v16(x, y, 0), v16(x, y, 1), v16(x, y, 2), v16(x, y, 3)])
                })),
                png,
            ),
        ),
        (
            "rgb.jpg",
            encode(
                DynamicImage::ImageRgb8(ImageBuffer::from_fn(17, 9, |x, y| {
                    Rgb([v8(x, y, 0), v8(x, y, 1), v8(x, y, 2)])
                })),
                jpg,
            ),
        ),
        (
            "grey.jpg",
            encode(
                DynamicImage::ImageLuma8(ImageBuffer::from_fn(9, 17, |x, y| Luma([v8(x, y, 0)]))),
                jpg,
            ),
        ),
    ]
}

/// EXR files: every compression × f16/f32 × scan lines/tiles for R, G, B; RGBA; one with
/// other channels; two layers; a subsampling-free u32 channel.
fn exrs() -> Vec<(String, Vec<u8>)> {
    let (w, h) = (9usize, 7usize);
    let value = |i: usize, c: usize| (i * 7 + c * 3) as f32 * 0.125 - 1.0;
    let f32s = |c: usize| x::FlatSamples::F32((0..w * h).map(|i| value(i, c)).collect());
    let f16s =
        |c: usize| x::FlatSamples::F16((0..w * h).map(|i| x::f16::from_f32(value(i, c))).collect());
    let channels = |names: &[&str], half: bool| {
        x::AnyChannels::sort(
            names
                .iter()
                .enumerate()
                .map(|(c, n)| x::AnyChannel::new(*n, if half { f16s(c) } else { f32s(c) }))
                .collect(),
        )
    };
    let write = |image: &dyn Fn(&mut Cursor<&mut Vec<u8>>) -> exr::error::UnitResult| {
        let mut bytes = Vec::new();
        image(&mut Cursor::new(&mut bytes)).map(|_| bytes)
    };
    let compressions = [
        ("none", x::Compression::Uncompressed),
        ("rle", x::Compression::RLE),
        ("zips", x::Compression::ZIP1),
        ("zip", x::Compression::ZIP16),
        ("piz", x::Compression::PIZ),
        ("pxr24", x::Compression::PXR24),
        ("b44", x::Compression::B44),
        ("b44a", x::Compression::B44A),
    ];
    let mut out = Vec::new();
    for (cname, compression) in compressions {
        for half in [false, true] {
            for tiles in [false, true] {
                let blocks = if tiles {
                    x::Blocks::Tiles(x::Vec2(4, 4))
                } else {
                    x::Blocks::ScanLines
                };
                let encoding = x::Encoding {
                    compression,
                    blocks,
                    line_order: x::LineOrder::Increasing,
                };
                let layer = x::Layer::new(
                    (w, h),
                    x::LayerAttributes::default(),
                    encoding,
                    channels(&["R", "G", "B"], half),
                );
                let image = x::Image::from_layer(layer);
                let name = format!(
                    "rgb-{cname}-{}-{}.exr",
                    if half { "f16" } else { "f32" },
                    if tiles { "tiles" } else { "lines" }
                );
                match write(&|c| image.write().to_buffered(c)) {
                    Ok(bytes) => out.push((name, bytes)),
                    Err(e) => eprintln!("{name}: {e}"),
                }
            }
        }
    }
    let simple = |names: &[&str]| {
        let image = x::Image::from_channels((w, h), channels(names, true));
        write(&|c| image.write().to_buffered(c)).unwrap()
    };
    out.push(("rgba.exr".into(), simple(&["R", "G", "B", "A"])));
    out.push(("y.exr".into(), simple(&["Y"])));
    out.push(("rgbz.exr".into(), simple(&["R", "G", "B", "Z"])));
    let u32s = x::AnyChannels::sort(
        ["R", "G", "B"]
            .iter()
            .map(|n| x::AnyChannel::new(*n, x::FlatSamples::U32(vec![7; w * h])))
            .collect(),
    );
    let image = x::Image::from_channels((w, h), u32s);
    out.push((
        "rgb-u32.exr".into(),
        write(&|c| image.write().to_buffered(c)).unwrap(),
    ));
    let layer = |name: &str| {
        x::Layer::new(
            (w, h),
            x::LayerAttributes::named(name),
            x::Encoding::FAST_LOSSLESS,
            channels(&["R", "G", "B"], false),
        )
    };
    let image = x::Image::from_layers(
        x::ImageAttributes::new(x::IntegerBounds::from_dimensions((w, h))),
        vec![layer("a"), layer("b")],
    );
    out.push((
        "two-layers.exr".into(),
        write(&|c| image.write().to_buffered(c)).unwrap(),
    ));
    // strahl's own writer.
    let pixels = (0..w * h)
        .map(|i| glam::Vec3::new(value(i, 0), value(i, 1), value(i, 2)))
        .collect();
    let image = strahl_scene::Image::from_pixels(w as u32, h as u32, pixels);
    let path = std::env::temp_dir().join(format!("strahl-seed-{}.exr", std::process::id()));
    strahl_io::image::write_exr(&path, &image).unwrap();
    out.push(("strahl.exr".into(), std::fs::read(&path).unwrap()));
    std::fs::remove_file(&path).unwrap();
    out
}
