//! Bad texture images and vertex attributes: each gives the documented `LoadError` naming the
//! file (the image's own, or the scene file and the image), and nothing panics or allocates
//! what a header claims.

mod gltf_fixtures;

use std::io::Cursor;
use std::path::{Path, PathBuf};

use gltf_fixtures::{base64, dir, floats};
use image::{ImageFormat, RgbaImage};
use strahl_io::gltf::load_gltf_with_report;
use strahl_io::texture::{decode_texture, load_texture};
use strahl_io::{LoadError, load_gltf, parse_toml};
use strahl_scene::{MAX_TEXELS, SceneError};

/// CRC-32 (ISO 3309, as PNG uses it), bit by bit.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

fn png(w: u32, h: u32) -> Vec<u8> {
    let mut out = Vec::new();
    RgbaImage::from_pixel(w, h, image::Rgba([10, 20, 30, 255]))
        .write_to(&mut Cursor::new(&mut out), ImageFormat::Png)
        .unwrap();
    out
}

/// A 1 × 1 PNG whose IHDR claims `w × h` (with a correct CRC): a few dozen bytes.
fn absurd_png(w: u32, h: u32) -> Vec<u8> {
    let mut b = png(1, 1);
    assert_eq!(&b[12..16], b"IHDR");
    b[16..20].copy_from_slice(&w.to_be_bytes());
    b[20..24].copy_from_slice(&h.to_be_bytes());
    let crc = crc32(&b[12..29]);
    b[29..33].copy_from_slice(&crc.to_be_bytes());
    b
}

fn kind(e: &LoadError) -> &'static str {
    match e {
        LoadError::Io { .. } => "Io",
        LoadError::Syntax { .. } => "Syntax",
        LoadError::Invalid { .. } => "Invalid",
        LoadError::Scene { .. } => "Scene",
        LoadError::Unsupported { .. } => "Unsupported",
        LoadError::Limits { .. } => "Limits",
        _ => "other",
    }
}

#[test]
fn the_crc_is_pngs() {
    // The unpatched 1 × 1 PNG's IHDR CRC is what the encoder wrote.
    let b = png(1, 1);
    assert_eq!(crc32(&b[12..29]).to_be_bytes(), b[29..33]);
    assert_eq!(crc32(b"IEND"), 0xAE42_6082);
}

#[test]
fn missing_undecodable_and_absurd_image_files() {
    let d = dir("bad_images");
    let missing = d.join("missing.png");
    let e = load_texture(&missing, true).unwrap_err();
    assert_eq!((kind(&e), e.path()), ("Io", missing.as_path()), "{e}");

    let garbage = d.join("garbage.png");
    std::fs::write(&garbage, b"this is not an image at all").unwrap();
    let e = load_texture(&garbage, true).unwrap_err();
    assert_eq!((kind(&e), e.path()), ("Syntax", garbage.as_path()), "{e}");
    assert!(e.to_string().contains("not a PNG or JPEG"), "{e}");

    let absurd = d.join("absurd.png");
    std::fs::write(&absurd, absurd_png(100_000, 100_000)).unwrap();
    let e = load_texture(&absurd, true).unwrap_err();
    assert_eq!((kind(&e), e.path()), ("Limits", absurd.as_path()), "{e}");
    assert!(
        e.to_string().contains("100000×100000") && e.to_string().contains("10000000000"),
        "{e}"
    );
    // Just above the limit, and the widest sides the header allows.
    let side = (MAX_TEXELS as f64).sqrt() as u32 + 1;
    for (w, h) in [(side, side), (u32::MAX >> 1, 1), (1, u32::MAX >> 1)] {
        let e = decode_texture(&absurd_png(w, h), "header", true).unwrap_err();
        assert!(matches!(kind(&e), "Limits" | "Syntax"), "{w}×{h}: {e}");
    }

    // A GIF: recognised, not supported.
    let e = decode_texture(b"GIF89a\x01\x00\x01\x00", "x.gif", true).unwrap_err();
    assert_eq!(kind(&e), "Unsupported", "{e}");
}

#[test]
fn every_prefix_of_a_png_is_an_error_not_a_panic() {
    let b = png(3, 2);
    // The pixels end where the 12-byte IEND chunk starts; a file cut after them (without its
    // IEND) still decodes, as `png` allows.
    let iend = b.len() - 12;
    assert_eq!(&b[iend + 4..iend + 8], b"IEND");
    for n in 0..b.len() {
        let r = decode_texture(&b[..n], "prefix", true);
        assert!(r.is_err() || n >= iend, "prefix {n} decoded");
    }
    assert!(decode_texture(&b, "whole", true).is_ok());
}

/// An attribute of [`triangle`]: (semantic, type, componentType, normalized, bytes, count).
type Attribute<'a> = (&'a str, &'a str, u32, bool, Vec<u8>, usize);

/// A one-triangle glTF with extra attributes `(semantic, type, componentType, normalized,
/// bytes, count)` and top-level members `extra` (with a leading comma).
fn triangle(attributes: &[Attribute<'_>], extra: &str) -> String {
    let mut bin = floats(&gltf_fixtures::TRI);
    let mut views = vec![r#"{"buffer": 0, "byteOffset": 0, "byteLength": 36}"#.to_string()];
    let mut accessors = vec![
        r#"{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}"#
            .to_string(),
    ];
    let mut attrs = vec![r#""POSITION": 0"#.to_string()];
    for (k, (semantic, ty, component, normalized, bytes, count)) in attributes.iter().enumerate() {
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        views.push(format!(
            r#"{{"buffer": 0, "byteOffset": {}, "byteLength": {}}}"#,
            bin.len(),
            bytes.len()
        ));
        bin.extend(bytes);
        accessors.push(format!(
            r#"{{"bufferView": {}, "componentType": {component}, "count": {count}, "type": "{ty}", "normalized": {normalized}}}"#,
            k + 1
        ));
        attrs.push(format!(r#""{semantic}": {}"#, k + 1));
    }
    format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "nodes": [{{"mesh": 0}}],
  "meshes": [{{"name": "m", "primitives": [{{"attributes": {{{}}}, "material": 0}}]}}],
  "materials": [{{"name": "mat"}}],
  "buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{}"}}],
  "bufferViews": [{}],
  "accessors": [{}]
  {extra}
}}"#,
        attrs.join(", "),
        bin.len(),
        base64(&bin),
        views.join(", "),
        accessors.join(", ")
    )
}

fn write(d: &Path, name: &str, json: &str) -> PathBuf {
    let p = d.join(name);
    std::fs::write(&p, json).unwrap();
    p
}

fn f32s(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

#[test]
fn nan_and_zero_normals_are_repaired_and_counted() {
    let d = dir("bad_normals");
    let normals = f32s(&[f32::NAN, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0]);
    let p = write(
        &d,
        "nan_normals.gltf",
        &triangle(&[("NORMAL", "VEC3", 5126, false, normals, 3)], ""),
    );
    let scene = load_gltf(&p).unwrap();
    assert_eq!(scene.repaired_normals(), 2);
    let strahl_scene::Shape::Mesh(m) = &scene.objects()[0].shape else {
        panic!()
    };
    assert_eq!(m.normals[2], glam::Vec3::Z);
}

#[test]
fn nan_texture_coordinates_are_an_error_naming_the_object() {
    let d = dir("bad_uvs");
    let uvs = f32s(&[0.0, 0.0, f32::NAN, 1.0, 0.0, 1.0]);
    let p = write(
        &d,
        "nan_uvs.gltf",
        &triangle(&[("TEXCOORD_0", "VEC2", 5126, false, uvs, 3)], ""),
    );
    let e = load_gltf(&p).unwrap_err();
    let LoadError::Scene { source, .. } = &e else {
        panic!("{e}")
    };
    assert!(matches!(source, SceneError::NonFinite { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("object `#0/m/0`: texture coordinate 1"),
        "{e}"
    );
}

#[test]
fn bad_attributes() {
    let d = dir("bad_attributes");
    let color4 = |n: usize| f32s(&vec![0.5; 4 * n]);
    let cases: Vec<(&str, String, &str, &[&str])> = vec![
        (
            "color_count",
            triangle(&[("COLOR_0", "VEC4", 5126, false, color4(2), 2)], ""),
            "Invalid",
            &["primitive \"#0/m/0\"] COLOR_0", "2 values for 3 vertices"],
        ),
        (
            "normal_count",
            triangle(&[("NORMAL", "VEC3", 5126, false, f32s(&[0.0; 12]), 4)], ""),
            "Invalid",
            &["NORMAL", "4 values for 3 vertices"],
        ),
        (
            "uv_not_normalized",
            triangle(&[("TEXCOORD_0", "VEC2", 5121, false, vec![0; 6], 3)], ""),
            "Unsupported",
            &["TEXCOORD_0", "U8 components"],
        ),
        (
            "color_scalar",
            triangle(
                &[("COLOR_0", "SCALAR", 5126, false, f32s(&[1.0; 3]), 3)],
                "",
            ),
            "Invalid",
            &["COLOR_0", "Scalar"],
        ),
        (
            "normal_u8",
            triangle(&[("NORMAL", "VEC3", 5121, true, vec![0; 9], 3)], ""),
            "Unsupported",
            &["NORMAL", "only VEC3 of FLOAT"],
        ),
        (
            "negative_color",
            triangle(&[("COLOR_0", "VEC3", 5126, false, f32s(&[-1.0; 9]), 3)], ""),
            "Scene",
            &["object `#0/m/0`: colour 0"],
        ),
        (
            "uv_short",
            triangle(
                &[("TEXCOORD_0", "VEC2", 5126, false, f32s(&[0.0; 4]), 3)],
                "",
            ),
            "Invalid",
            &["TEXCOORD_0", "do not fit"],
        ),
    ];
    for (name, json, want, needles) in cases {
        let p = write(&d, &format!("{name}.gltf"), &json);
        let e = load_gltf(&p).unwrap_err();
        assert_eq!(kind(&e), want, "{name}: {e}");
        for n in needles {
            assert!(e.to_string().contains(n), "{name}: {e} lacks {n}");
        }
    }
    // An attribute naming an accessor that does not exist: a validation error, no panic.
    let json = triangle(&[], "").replace(r#""POSITION": 0"#, r#""POSITION": 0, "NORMAL": 7"#);
    let e = load_gltf(write(&d, "normal_index.gltf", &json)).unwrap_err();
    assert_eq!(kind(&e), "Invalid", "{e}");
}

/// The triangle with TEXCOORD_0 and the material's base colour texture an image of `image`
/// (the JSON of the image object).
fn textured(image: &str, texture: &str) -> String {
    let uvs = f32s(&[0.0; 6]);
    let extra = format!(r#", "textures": [{texture}], "images": [{image}]"#);
    triangle(&[("TEXCOORD_0", "VEC2", 5126, false, uvs, 3)], &extra).replace(
        r#"{"name": "mat"}"#,
        r#"{"name": "mat", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}"#,
    )
}

#[test]
fn bad_gltf_images() {
    let d = dir("bad_gltf_images");
    let uri = |bytes: &[u8]| format!(r#"{{"uri": "data:image/png;base64,{}"}}"#, base64(bytes));
    let tex = r#"{"source": 0}"#;
    let cases: Vec<(&str, String, &str, Vec<String>)> = vec![
        (
            "garbage",
            textured(&uri(b"garbage bytes"), tex),
            "Syntax",
            vec!["images[0]: not a PNG or JPEG".into()],
        ),
        (
            "absurd",
            textured(&uri(&absurd_png(100_000, 100_000)), tex),
            "Limits",
            vec!["images[0]: texels of the 100000×100000 image".into()],
        ),
        (
            "missing_file",
            textured(r#"{"uri": "nowhere.png"}"#, tex),
            "Io",
            vec!["nowhere.png".into()],
        ),
        (
            "no_source",
            textured(r#"{"name": "empty"}"#, tex),
            "Invalid",
            vec!["[images[0]] uri: missing".into()],
        ),
        (
            "bad_data_uri",
            textured(r#"{"uri": "data:image/png;base64,%%%"}"#, tex),
            "Invalid",
            vec!["[images[0]] uri: bad data URI".into()],
        ),
        (
            "scheme",
            textured(r#"{"uri": "http://example.com/a.png"}"#, tex),
            "Unsupported",
            vec!["URI scheme".into()],
        ),
    ];
    for (name, json, want, needles) in cases {
        let p = write(&d, &format!("{name}.gltf"), &json);
        let e = load_gltf(&p).unwrap_err();
        assert_eq!(kind(&e), want, "{name}: {e}");
        for n in &needles {
            assert!(e.to_string().contains(n.as_str()), "{name}: {e} lacks {n}");
        }
        if name == "missing_file" {
            assert_eq!(e.path(), d.join("nowhere.png"));
        } else {
            assert_eq!(e.path(), p, "{name}");
        }
    }
    // A buffer-view image without a mimeType (gltf's own reader would panic): read by content.
    let json = textured(r#"{"bufferView": 0}"#, tex);
    let e = load_gltf(write(&d, "view_no_mime.gltf", &json)).unwrap_err();
    // View 0 holds the positions, not an image: a syntax error naming the image, no panic.
    assert_eq!(kind(&e), "Syntax", "{e}");
    assert!(e.to_string().contains("images[0]"), "{e}");

    // A texture reference with texCoord 1: not read, listed.
    let json = textured(&uri(&png(1, 1)), tex).replace(
        r#""baseColorTexture": {"index": 0}"#,
        r#""baseColorTexture": {"index": 0, "texCoord": 1}"#,
    );
    let (scene, report) = load_gltf_with_report(write(&d, "texcoord1.gltf", &json)).unwrap();
    assert!(scene.textures().is_empty());
    assert!(
        report.ignored.iter().any(|s| s.contains("TEXCOORD_1")),
        "{report:?}"
    );
    // normalTexture (read as linear data: a second texture of the same image), alphaMode
    // MASK (a cut-out at the default cutoff 0.5) are read; occlusionTexture is listed.
    let json = textured(&uri(&png(1, 1)), tex).replace(
        r#""name": "mat","#,
        r#""name": "mat", "alphaMode": "MASK", "normalTexture": {"index": 0, "scale": 0.5}, "occlusionTexture": {"index": 0},"#,
    );
    let (scene, report) = load_gltf_with_report(write(&d, "normal_map.gltf", &json)).unwrap();
    assert_eq!(scene.textures().len(), 2);
    let m = scene
        .materials()
        .iter()
        .find(|(n, _)| n == "mat")
        .unwrap()
        .1;
    assert!(m.maps.normal.is_some() && m.normal_scale == 0.5);
    assert!(m.is_cut_out() && m.alpha_cutoff == 0.5 && m.maps.alpha == m.maps.diffuse);
    assert!(
        report
            .ignored
            .iter()
            .any(|s| s.contains("occlusionTexture")),
        "{report:?}"
    );
    assert!(
        !report
            .ignored
            .iter()
            .any(|s| s.contains("normalTexture") || s.contains("Mask")),
        "{report:?}"
    );
}

#[test]
fn bad_toml_textures() {
    let d = dir("bad_toml_textures");
    std::fs::write(d.join("absurd.png"), absurd_png(100_000, 100_000)).unwrap();
    std::fs::write(d.join("garbage.png"), b"nope").unwrap();
    let camera = "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nup = [0, 1, 0]\n\
                  vertical_fov_degrees = 40\nresolution = [8, 8]\n";
    for (file, want) in [
        ("absurd.png", "Limits"),
        ("garbage.png", "Syntax"),
        ("missing.png", "Io"),
    ] {
        let text = format!("{camera}[material.m]\ndiffuse_texture = \"{file}\"\n");
        let e = parse_toml(&text, d.join("scene.toml")).unwrap_err();
        assert_eq!(kind(&e), want, "{file}: {e}");
        assert_eq!(e.path(), d.join(file), "{e}");
        assert!(e.to_string().contains("[material.m]"), "{e}");
    }
}
