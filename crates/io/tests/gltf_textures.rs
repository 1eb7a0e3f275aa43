//! The glTF loader's vertex attributes and textures against files written here: a textured
//! quad with `NORMAL`, `TEXCOORD_0` and `COLOR_0` in float and normalized integer forms, and
//! PNG and JPEG images embedded as data URIs, as files next to the `.gltf`, and in a GLB's
//! BIN chunk. The loaded meshes and textures must equal what was written.

mod gltf_fixtures;

use std::io::Cursor;
use std::path::Path;

use glam::{Vec2, Vec3, Vec4};
use gltf_fixtures::{base64, dir, glb};
use image::{DynamicImage, ImageFormat, RgbaImage};
use strahl_io::gltf::{GltfReport, load_gltf_with_report};
use strahl_io::texture::load_texture;
use strahl_scene::{Filter, Mesh, Scene, Shape, Texture, Wrap};

const POSITIONS: [[f32; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
];
const NORMALS: [[f32; 3]; 4] = [
    [0.0, 0.0, 1.0],
    [0.6, 0.0, 0.8],
    [0.0, 0.6, 0.8],
    [0.0, 0.0, 1.0],
];
const UVS: [[f32; 2]; 4] = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
/// `TEXCOORD_0` of the second primitive, as normalized unsigned shorts.
const UVS16: [[u16; 2]; 4] = [[0, 65535], [65535, 65535], [65535, 0], [32768, 1]];
/// `COLOR_0` of the first primitive, as normalized unsigned bytes (RGBA).
const COLORS8: [[u8; 4]; 4] = [
    [255, 0, 0, 255],
    [0, 255, 0, 128],
    [0, 0, 255, 0],
    [51, 102, 153, 204],
];
/// `COLOR_0` of the second primitive, as float RGB.
const COLORS3: [[f32; 3]; 4] = [
    [1.0, 0.5, 0.25],
    [0.0, 0.0, 0.0],
    [2.0, 1.0, 0.5],
    [0.1, 0.2, 0.3],
];
const INDICES: [u16; 6] = [0, 1, 2, 0, 2, 3];

/// The base colour image: 2 × 2 sRGB bytes.
fn base_png() -> (Vec<u8>, Vec<u8>) {
    let rgba = vec![
        255, 0, 0, 255, 0, 255, 0, 255, //
        0, 0, 255, 255, 128, 128, 128, 64,
    ];
    (encode(&rgba, 2, 2, ImageFormat::Png), rgba)
}

/// The metallic-roughness image: G (roughness) 1, 0, 1, 0 (mean ½), B (metallic) 0.
fn mr_png() -> Vec<u8> {
    let rgba = vec![9, 255, 0, 255, 9, 0, 0, 255, 9, 255, 0, 255, 9, 0, 0, 255];
    encode(&rgba, 2, 2, ImageFormat::Png)
}

/// The emissive image: a 4 × 4 JPEG.
fn glow_jpg() -> Vec<u8> {
    let rgba: Vec<u8> = (0..16u8)
        .flat_map(|i| [16 * i, 255 - 16 * i, 128, 255])
        .collect();
    encode(&rgba, 4, 4, ImageFormat::Jpeg)
}

fn encode(rgba: &[u8], w: u32, h: u32, format: ImageFormat) -> Vec<u8> {
    let image = RgbaImage::from_raw(w, h, rgba.to_vec()).unwrap();
    let image = if format == ImageFormat::Jpeg {
        DynamicImage::ImageRgb8(DynamicImage::ImageRgba8(image).to_rgb8())
    } else {
        DynamicImage::ImageRgba8(image)
    };
    let mut out = Vec::new();
    image.write_to(&mut Cursor::new(&mut out), format).unwrap();
    out
}

/// A buffer under construction: 4-byte aligned views.
#[derive(Default)]
struct Bin {
    bytes: Vec<u8>,
    views: Vec<String>,
}

impl Bin {
    /// Appends `data` as a buffer view; returns its index.
    fn view(&mut self, data: &[u8]) -> usize {
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
        self.views.push(format!(
            r#"{{"buffer": 0, "byteOffset": {}, "byteLength": {}}}"#,
            self.bytes.len(),
            data.len()
        ));
        self.bytes.extend(data);
        self.views.len() - 1
    }
}

fn le<T: Copy, const N: usize>(v: &[[T; N]], f: impl Fn(T) -> Vec<u8>) -> Vec<u8> {
    v.iter().flatten().flat_map(|&x| f(x)).collect()
}

/// How the images are stored.
#[derive(Clone, Copy, PartialEq)]
enum Images {
    DataUri,
    Files,
    Glb,
}

/// Writes the textured scene to `dir` and returns the file.
fn write_scene(dir: &Path, images: Images) -> std::path::PathBuf {
    let mut bin = Bin::default();
    let f32s = |x: f32| x.to_le_bytes().to_vec();
    let p = bin.view(&le(&POSITIONS, f32s));
    let n = bin.view(&le(&NORMALS, f32s));
    let uv = bin.view(&le(&UVS, f32s));
    let uv16 = bin.view(&le(&UVS16, |x: u16| x.to_le_bytes().to_vec()));
    let c8 = bin.view(&le(&COLORS8, |x: u8| vec![x]));
    let c3 = bin.view(&le(&COLORS3, f32s));
    let i = bin.view(
        &INDICES
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect::<Vec<_>>(),
    );
    let files = [
        ("base.png", "image/png", base_png().0),
        ("glow.jpg", "image/jpeg", glow_jpg()),
        ("mr.png", "image/png", mr_png()),
    ];
    let image_json: Vec<String> = files
        .iter()
        .map(|(file, mime, bytes)| match images {
            Images::DataUri => format!(r#"{{"uri": "data:{mime};base64,{}"}}"#, base64(bytes)),
            Images::Files => {
                std::fs::write(dir.join(file), bytes).unwrap();
                format!(r#"{{"uri": "{file}"}}"#)
            }
            Images::Glb => format!(
                r#"{{"bufferView": {}, "mimeType": "{mime}"}}"#,
                bin.view(bytes)
            ),
        })
        .collect();
    let accessor = |view: usize, ty: &str, component: u32, normalized: bool| {
        format!(
            r#"{{"bufferView": {view}, "componentType": {component}, "count": {}, "type": "{ty}"{}{}}}"#,
            if ty == "SCALAR" { 6 } else { 4 },
            if normalized {
                r#", "normalized": true"#
            } else {
                ""
            },
            if view == p {
                r#", "min": [0, 0, 0], "max": [1, 1, 0]"#
            } else {
                ""
            },
        )
    };
    let accessors = [
        accessor(p, "VEC3", 5126, false),
        accessor(n, "VEC3", 5126, false),
        accessor(uv, "VEC2", 5126, false),
        accessor(uv16, "VEC2", 5123, true),
        accessor(c8, "VEC4", 5121, true),
        accessor(c3, "VEC3", 5126, false),
        accessor(i, "SCALAR", 5123, false),
    ];
    let buffer = match images {
        Images::Glb => format!(r#"{{"byteLength": {}}}"#, bin.bytes.len()),
        _ => format!(
            r#"{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{}"}}"#,
            bin.bytes.len(),
            base64(&bin.bytes)
        ),
    };
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "nodes": [{{"name": "n", "mesh": 0}}],
  "meshes": [{{"name": "quad", "primitives": [
    {{"attributes": {{"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "COLOR_0": 4}}, "indices": 6, "material": 0}},
    {{"attributes": {{"POSITION": 0, "TEXCOORD_0": 3, "COLOR_0": 5}}, "indices": 6, "material": 1}},
    {{"attributes": {{"POSITION": 0, "TEXCOORD_0": 2}}, "indices": 6, "material": 2}}
  ]}}],
  "materials": [
    {{"name": "painted", "pbrMetallicRoughness": {{"baseColorFactor": [0.5, 0.5, 0.5, 1],
      "baseColorTexture": {{"index": 0}}, "metallicRoughnessTexture": {{"index": 2}}}}}},
    {{"name": "glow", "emissiveFactor": [1, 0.5, 0.25], "emissiveTexture": {{"index": 1}},
      "pbrMetallicRoughness": {{"metallicFactor": 0}}}},
    {{"name": "shared", "pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}, "metallicFactor": 0}}}}
  ],
  "textures": [{{"source": 0, "sampler": 0}}, {{"source": 1, "sampler": 1}}, {{"source": 2}}],
  "samplers": [
    {{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}},
    {{"minFilter": 9729, "wrapS": 33648, "wrapT": 10497}}
  ],
  "images": [{}],
  "buffers": [{buffer}],
  "bufferViews": [{}],
  "accessors": [{}]
}}"#,
        image_json.join(", "),
        bin.views.join(", "),
        accessors.join(", ")
    );
    let (name, bytes) = match images {
        Images::Glb => ("scene.glb", glb(&json, Some(&bin.bytes))),
        _ => ("scene.gltf", json.into_bytes()),
    };
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

fn mesh<'a>(scene: &'a Scene, name: &str) -> &'a Mesh {
    match &scene
        .object(name)
        .unwrap_or_else(|| panic!("no {name}"))
        .shape
    {
        Shape::Mesh(m) => m,
        Shape::Sphere(_) => panic!("{name} is a sphere"),
    }
}

fn material<'a>(scene: &'a Scene, name: &str) -> &'a strahl_scene::Material {
    &scene.materials().iter().find(|(n, _)| n == name).unwrap().1
}

/// Checks the loaded scene against what [`write_scene`] wrote.
fn check(scene: &Scene, report: &GltfReport) {
    let quad = mesh(scene, "n/quad/0");
    assert_eq!(quad.positions, POSITIONS.map(Vec3::from));
    assert_eq!(quad.indices, vec![[0, 1, 2], [0, 2, 3]]);
    for (a, b) in quad.normals.iter().zip(NORMALS) {
        assert!((*a - Vec3::from(b)).length() < 1e-6, "{a} vs {b:?}");
    }
    assert_eq!(quad.uvs, UVS.map(Vec2::from));
    let c8: Vec<Vec4> = COLORS8
        .iter()
        .map(|c| Vec4::from_array(c.map(|x| f32::from(x) / 255.0)))
        .collect();
    assert_eq!(quad.colors, c8);

    let second = mesh(scene, "n/quad/1");
    assert!(second.normals.is_empty());
    let uv16: Vec<Vec2> = UVS16
        .iter()
        .map(|c| Vec2::from_array(c.map(|x| f32::from(x) / 65535.0)))
        .collect();
    assert_eq!(second.uvs, uv16);
    let c3: Vec<Vec4> = COLORS3.iter().map(|c| Vec3::from(*c).extend(1.0)).collect();
    assert_eq!(second.colors, c3);
    assert!(mesh(scene, "n/quad/2").colors.is_empty());

    // Two scene textures: base (shared by two materials) and glow; the metallic-roughness
    // texture only sets the factors.
    assert_eq!(
        scene.textures().len(),
        2,
        "{:?}",
        scene.textures().iter().map(|t| &t.0).collect::<Vec<_>>()
    );
    let painted = material(scene, "painted");
    let shared = material(scene, "shared");
    let glow = material(scene, "glow");
    let base = painted.maps.diffuse.unwrap();
    assert_eq!(shared.maps.diffuse, Some(base));
    assert_eq!(painted.maps.emission, None);
    let emission = glow.maps.emission.unwrap();
    assert_ne!(emission, base);

    let (w, h) = (2, 2);
    let expected = Texture::from_srgb8(w, h, &base_png().1)
        .unwrap()
        .with_wrap(Wrap::Clamp)
        .with_filter(Filter::Nearest);
    assert_eq!(scene.texture(base), &expected);
    let jpeg = image::load_from_memory(&glow_jpg()).unwrap().to_rgba8();
    let expected = Texture::from_srgb8(4, 4, jpeg.as_raw())
        .unwrap()
        .with_wrap(Wrap::Mirror)
        .with_filter(Filter::Bilinear);
    assert_eq!(scene.texture(emission), &expected);

    // Roughness 1 × mean(G) = ½ gives the exponent 2/α² − 2 = 30; metallic 1 × mean(B) = 0.
    assert!(
        (painted.shininess - 30.0).abs() < 1e-4,
        "{}",
        painted.shininess
    );
    assert_eq!(painted.mirror, Vec3::ZERO);
    assert!(
        (painted.diffuse - Vec3::splat(0.96 * 0.5))
            .abs()
            .max_element()
            < 1e-6
    );
    assert_eq!(glow.emission, Vec3::new(1.0, 0.5, 0.25));
    // The emitter lights the scene: no environment is added.
    assert!(scene.environment().is_none());
    assert!(report.notes.is_empty(), "{report:?}");
    assert!(report.skipped.is_empty(), "{report:?}");
    assert_eq!(report.ignored.len(), 2, "{report:?}");
    assert!(
        report.ignored[0].contains("metallicRoughnessTexture"),
        "{report:?}"
    );
    assert!(report.ignored[1].contains("wrapT"), "{report:?}");
}

#[test]
fn attributes_and_textures_from_data_uris() {
    let d = dir("textures_data_uri");
    let (scene, report) = load_gltf_with_report(write_scene(&d, Images::DataUri)).unwrap();
    check(&scene, &report);
    assert_eq!(scene.textures()[0].0, "#0");
}

#[test]
fn attributes_and_textures_from_files() {
    let d = dir("textures_files");
    let path = write_scene(&d, Images::Files);
    let (scene, report) = load_gltf_with_report(&path).unwrap();
    check(&scene, &report);
    assert_eq!(scene.textures()[0].0, "base.png");
    // The texture is the file's, as the texture loader reads it.
    let direct = load_texture(d.join("base.png"), true).unwrap();
    assert_eq!(
        scene.textures()[0].1,
        direct.with_wrap(Wrap::Clamp).with_filter(Filter::Nearest)
    );
    // A missing image file: an Io error naming it.
    std::fs::remove_file(d.join("glow.jpg")).unwrap();
    let e = load_gltf_with_report(&path).unwrap_err();
    assert!(matches!(e, strahl_io::LoadError::Io { .. }), "{e}");
    assert_eq!(e.path(), d.join("glow.jpg"));
}

#[test]
fn attributes_and_textures_from_glb() {
    let d = dir("textures_glb");
    let (scene, report) = load_gltf_with_report(write_scene(&d, Images::Glb)).unwrap();
    check(&scene, &report);
    let other = dir("textures_glb_vs_uri");
    let (uri, _) = load_gltf_with_report(write_scene(&other, Images::DataUri)).unwrap();
    assert_eq!(scene, uri);
}

#[test]
fn a_file_without_light_gets_a_white_environment() {
    let d = dir("no_light");
    let path = d.join("dark.gltf");
    let buffer = gltf_fixtures::embedded(&gltf_fixtures::floats(&gltf_fixtures::TRI));
    std::fs::write(&path, gltf_fixtures::one_triangle("", "", &buffer)).unwrap();
    let (scene, report) = load_gltf_with_report(&path).unwrap();
    let env = scene.environment().expect("an environment");
    assert_eq!(env, &strahl_scene::Environment::uniform(Vec3::ONE));
    assert_eq!(report.notes.len(), 1, "{report:?}");
    assert!(report.notes[0].contains("no light"), "{report:?}");
}
