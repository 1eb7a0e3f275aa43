//! Texture images and vertex attributes in the OBJ/MTL and TOML loaders: PNG and JPEG files
//! written here, `vt`/`vn` read with v flipped, `map_Kd`/`map_Ks`/`map_Ke` onto the material's
//! maps, the TOML format's texture keys and `normals` modes.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3, Vec4};
use image::{DynamicImage, ImageFormat, RgbaImage};
use strahl_io::texture::{decode_texture, load_texture};
use strahl_io::{LoadError, load_obj, parse_toml};
use strahl_scene::{Filter, Mesh, Scene, Shape, Texture, Wrap};

/// A fresh directory for one test's files.
fn dir(test: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("textures")
        .join(test);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// 2 × 2 RGBA bytes.
const RGBA: [u8; 16] = [
    255, 0, 0, 255, 0, 255, 0, 255, //
    0, 0, 255, 255, 200, 100, 50, 25,
];

fn encode(rgba: &[u8], w: u32, h: u32, format: ImageFormat) -> Vec<u8> {
    let image = DynamicImage::ImageRgba8(RgbaImage::from_raw(w, h, rgba.to_vec()).unwrap());
    let image = if format == ImageFormat::Jpeg {
        DynamicImage::ImageRgb8(image.to_rgb8())
    } else {
        image
    };
    let mut out = Vec::new();
    image.write_to(&mut Cursor::new(&mut out), format).unwrap();
    out
}

fn write_png(path: &Path) {
    std::fs::write(path, encode(&RGBA, 2, 2, ImageFormat::Png)).unwrap();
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

#[test]
fn png_and_jpeg_decode_to_the_documented_texels() {
    let d = dir("decode");
    let png = d.join("t.png");
    write_png(&png);
    assert_eq!(
        load_texture(&png, true).unwrap(),
        Texture::from_srgb8(2, 2, &RGBA).unwrap()
    );
    assert_eq!(
        load_texture(&png, false).unwrap(),
        Texture::from_linear8(2, 2, &RGBA).unwrap()
    );
    // A JPEG, even under a .png name: the content decides.
    let jpeg = encode(&RGBA, 2, 2, ImageFormat::Jpeg);
    let named_png = d.join("really_a_jpeg.png");
    std::fs::write(&named_png, &jpeg).unwrap();
    let decoded = image::load_from_memory(&jpeg).unwrap().to_rgba8();
    let expected = Texture::from_srgb8(2, 2, decoded.as_raw()).unwrap();
    assert_eq!(load_texture(&named_png, true).unwrap(), expected);
    assert_eq!(decode_texture(&jpeg, "memory", true).unwrap(), expected);
}

/// An OBJ quad with `vt` and `vn`, two materials sharing one `map_Kd`, and one with `map_Ks`
/// and a clamped `map_Ke`.
fn write_obj(d: &Path) -> PathBuf {
    write_png(&d.join("wood.png"));
    // A grey coverage map (0 and 255, opaque alpha) and a height ramp 0, 64, 128, 192.
    let grey = |v: &[u8]| v.iter().flat_map(|&g| [g, g, g, 255]).collect::<Vec<u8>>();
    std::fs::write(
        d.join("alpha.png"),
        encode(&grey(&[0, 255]), 2, 1, ImageFormat::Png),
    )
    .unwrap();
    std::fs::write(
        d.join("bump.png"),
        encode(&grey(&[0, 64, 128, 192]), 4, 1, ImageFormat::Png),
    )
    .unwrap();
    std::fs::create_dir_all(d.join("maps")).unwrap();
    write_png(&d.join("maps").join("glow.png"));
    std::fs::write(
        d.join("quad.mtl"),
        "newmtl wood\nKd 0.5 0.25 0.125\nmap_Kd wood.png\n\n\
         newmtl wood_only\nmap_Kd -s 1 1 1 -bm 1 wood.png\n\n\
         newmtl glow\nKd 0.1 0.1 0.1\nKs 0.5 0.5 0.5\nNs 10\nmap_Ks wood.png\n\
         map_Ke -clamp on maps/glow.png\nmap_d alpha.png\nmap_Bump bump.png\n",
    )
    .unwrap();
    let obj = d.join("quad.obj");
    std::fs::write(
        &obj,
        "mtllib quad.mtl\n\
         v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
         vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.25 0.75\n\
         vn 0 0 1\nvn 0 0.6 0.8\n\
         o a\nusemtl wood\nf 1/1/1 2/2/1 3/3/2 4/4/2\n\
         o b\nusemtl wood_only\nf 1/5/1 2/2/1 3/3/1\n\
         o c\nusemtl glow\nf 1/1 2/2 3/3\n\
         o d\nusemtl glow\nf 1//1 2//1 3//1\n",
    )
    .unwrap();
    obj
}

#[test]
fn obj_reads_uvs_normals_and_mtl_maps() {
    let d = dir("obj");
    let scene = load_obj(write_obj(&d)).unwrap();
    let a = mesh(&scene, "a");
    // OBJ's v runs up, strahl's down: 1 − v is stored.
    assert_eq!(
        a.uvs,
        vec![Vec2::new(0.0, 1.0), Vec2::ONE, Vec2::X, Vec2::ZERO]
    );
    assert_eq!(a.normals[..2], [Vec3::Z, Vec3::Z]);
    assert!((a.normals[2] - Vec3::new(0.0, 0.6, 0.8)).length() < 1e-6);
    assert_eq!(mesh(&scene, "b").uvs[0], Vec2::new(0.25, 0.25));
    assert!(mesh(&scene, "c").normals.is_empty() && mesh(&scene, "c").has_uvs());
    assert!(mesh(&scene, "d").uvs.is_empty() && mesh(&scene, "d").has_normals());

    // wood.png once (map_Kd of two materials and map_Ks), glow.png clamped, the coverage of
    // alpha.png and the normals of bump.png.
    assert_eq!(scene.textures().len(), 4);
    let wood = material(&scene, "wood");
    let tex = wood.maps.diffuse.unwrap();
    assert_eq!(scene.textures()[tex.0 as usize].0, "wood.png");
    let expected = Texture::from_srgb8(2, 2, &RGBA)
        .unwrap()
        .with_filter(Filter::Trilinear);
    assert_eq!(scene.texture(tex), &expected);
    // ρ = Kd × texture: the factor stays Kd.
    assert_eq!(wood.diffuse, Vec3::new(0.5, 0.25, 0.125));
    // map_Kd without Kd: Kd defaults to (nearly) one.
    let only = material(&scene, "wood_only");
    assert_eq!(only.maps.diffuse, Some(tex));
    assert_eq!(only.diffuse, Vec3::splat(0.999));
    let glow = material(&scene, "glow");
    assert_eq!(glow.maps.specular, Some(tex));
    assert_eq!(glow.maps.diffuse, None);
    let e = glow.maps.emission.unwrap();
    assert_eq!(scene.texture(e), &expected.clone().with_wrap(Wrap::Clamp));
    assert_eq!(glow.emission, Vec3::ONE);
    assert_eq!(glow.specular, Vec3::splat(0.5));
    // map_d: a grey map's first channel is the coverage, cut at one half.
    let alpha = scene.texture(glow.maps.alpha.unwrap());
    assert_eq!((alpha.texel(0, 0, 0).w, alpha.texel(0, 1, 0).w), (0.0, 1.0));
    assert!(glow.is_cut_out() && glow.alpha_cutoff == 0.5);
    // map_Bump: heights h = 0, 64, 128, 192 (/255, linear), repeat wrap; at x = 1 the central
    // difference is (128 − 0)/255/2, so n ∝ (−0.25098…, 0, 1), stored as n/2 + ½.
    let bump = scene.texture(glow.maps.normal.unwrap());
    let dx = 128.0 / 255.0 / 2.0;
    let n = Vec3::new(-dx, 0.0, 1.0).normalize();
    let t = bump.texel(0, 1, 0).truncate();
    assert!((t - (n * 0.5 + Vec3::splat(0.5))).length() < 1e-6, "{t}");
}

#[test]
fn obj_texture_errors_name_the_image_and_the_entry() {
    let d = dir("obj_errors");
    let obj = write_obj(&d);
    std::fs::remove_file(d.join("maps").join("glow.png")).unwrap();
    let e = load_obj(&obj).unwrap_err();
    assert!(matches!(e, LoadError::Io { .. }), "{e}");
    assert_eq!(e.path(), d.join("maps").join("glow.png"));
    assert!(e.to_string().contains("map_Ke of newmtl glow"), "{e}");
    // Garbage under a .png name: a syntax error naming the image.
    std::fs::write(d.join("maps").join("glow.png"), b"\x89PNG but not really").unwrap();
    let e = load_obj(&obj).unwrap_err();
    assert!(matches!(e, LoadError::Syntax { .. }), "{e}");
    assert_eq!(e.path(), d.join("maps").join("glow.png"));
    // An unknown texture option.
    std::fs::write(d.join("opt.mtl"), "newmtl wood\nmap_Kd -zoom 2 wood.png\n").unwrap();
    let obj = d.join("opt.obj");
    std::fs::write(
        &obj,
        "mtllib opt.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl wood\nf 1 2 3\n",
    )
    .unwrap();
    let e = load_obj(&obj).unwrap_err();
    assert!(matches!(e, LoadError::Invalid { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("[newmtl wood] map_Kd: unknown texture option `-zoom`"),
        "{e}"
    );
}

const CAMERA: &str = r#"
[camera]
position = [0, 0, 5]
look_at = [0, 0, 0]
up = [0, 1, 0]
vertical_fov_degrees = 40
resolution = [32, 32]
"#;

#[test]
fn toml_textures_and_normal_modes() {
    let d = dir("toml");
    write_obj(&d);
    let text = format!(
        r#"{CAMERA}
[material.painted]
diffuse = [0.5, 0.5, 0.5]
diffuse_texture = "wood.png"
emission_texture = "maps/glow.png"

[material.plain]
diffuse_texture = "wood.png"

[[object]]
name = "file"
mesh = "quad.obj"
material = "painted"

[[object]]
name = "flat"
mesh = "quad.obj"
material = "plain"
normals = "flat"

[[object]]
name = "smooth"
mesh = "quad.obj"
material = "plain"
normals = "smooth"
crease_angle = 10
"#
    );
    let scene = parse_toml(&text, d.join("scene.toml")).unwrap();
    assert_eq!(scene.textures().len(), 2);
    let painted = material(&scene, "painted");
    assert_eq!(painted.diffuse, Vec3::splat(0.5));
    assert_eq!(painted.emission, Vec3::ONE);
    let plain = material(&scene, "plain");
    assert_eq!(plain.maps.diffuse, painted.maps.diffuse);
    assert_eq!(plain.diffuse, Vec3::splat(0.999));
    let expected = Texture::from_srgb8(2, 2, &RGBA)
        .unwrap()
        .with_filter(Filter::Trilinear);
    assert_eq!(scene.texture(painted.maps.diffuse.unwrap()), &expected);

    // Object c of the file lacks normals, d texture coordinates: both are dropped, and the
    // mesh keeps the file's layout.
    let file = mesh(&scene, "file");
    assert_eq!(file.positions.len(), 4);
    assert!(file.uvs.is_empty() && file.normals.is_empty());
    let flat = mesh(&scene, "flat");
    assert!(flat.normals.is_empty());
    let smooth = mesh(&scene, "smooth");
    assert_eq!(smooth.normals.len(), smooth.positions.len());
    assert!(smooth.normals.iter().all(|n| *n == Vec3::Z));
}

#[test]
fn toml_mesh_with_complete_attributes() {
    let d = dir("toml_complete");
    std::fs::write(
        d.join("quad.obj"),
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 9 9 9\n\
         vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n\
         vn 0 0 1\nvn 0 0 1\nvn 0 0.6 0.8\nvn 0 0 1\nvn 1 0 0\n\
         f 1/1/1 2/2/2 3/3/3 4/4/4\n",
    )
    .unwrap();
    let text = format!(
        "{CAMERA}\n[material.grey]\ndiffuse = [0.5, 0.5, 0.5]\n\
         [[object]]\nname = \"q\"\nmesh = \"quad.obj\"\nmaterial = \"grey\"\n"
    );
    let scene = parse_toml(&text, d.join("scene.toml")).unwrap();
    // Each corner's vt and vn have its v's index: the file's layout, unused vertex included.
    let q = mesh(&scene, "q");
    assert_eq!(q.positions.len(), 5);
    assert_eq!(q.indices, vec![[0, 1, 2], [0, 2, 3]]);
    assert_eq!(q.uvs[0], Vec2::new(0.0, 1.0));
    assert_eq!(q.uvs[4], Vec2::new(0.5, 0.5));
    assert_eq!(q.normals[4], Vec3::X);
    assert!(scene.features().shading_normals);
}

#[test]
fn toml_texture_and_normal_errors() {
    let d = dir("toml_errors");
    write_obj(&d);
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "[material.m]\ndiffuse_texture = \"missing.png\"\n",
            "Io",
            &["missing.png", "diffuse_texture of [material.m]"],
        ),
        (
            "[material.m]\nspecular_texture = \"\"\n",
            "Invalid",
            &["[material.m] specular_texture: the path is empty"],
        ),
        (
            "[material.m]\nemission_texture = 3\n",
            "Invalid",
            &["[material.m] emission_texture", "string"],
        ),
        (
            "[material.m]\n[[object]]\nname = \"o\"\nmesh = \"quad.obj\"\nmaterial = \"m\"\nnormals = \"bumpy\"\n",
            "Invalid",
            &["[object \"o\"] normals", "\"bumpy\""],
        ),
        (
            "[material.m]\n[[object]]\nname = \"o\"\nmesh = \"quad.obj\"\nmaterial = \"m\"\ncrease_angle = 20\n",
            "Invalid",
            &[
                "[object \"o\"] crease_angle",
                "only with normals = \"smooth\"",
            ],
        ),
        (
            "[material.m]\n[[object]]\nname = \"o\"\nmesh = \"quad.obj\"\nmaterial = \"m\"\nnormals = \"smooth\"\ncrease_angle = 200\n",
            "Invalid",
            &["[object \"o\"] crease_angle", "outside [0, 180]"],
        ),
        (
            "[material.m]\n[[object]]\nname = \"o\"\nsphere = { center = [0, 0, 0], radius = 1 }\nmaterial = \"m\"\nnormals = \"flat\"\n",
            "Invalid",
            &["[object \"o\"] normals", "only for a mesh"],
        ),
    ];
    for (body, kind, needles) in cases {
        let text = format!("{CAMERA}\n{body}");
        let e = parse_toml(&text, d.join("scene.toml")).unwrap_err();
        let got = match e {
            LoadError::Io { .. } => "Io",
            LoadError::Invalid { .. } => "Invalid",
            _ => "other",
        };
        assert_eq!(got, *kind, "{body}: {e}");
        for n in *needles {
            assert!(e.to_string().contains(n), "{body}: {e} lacks {n}");
        }
    }
}

#[test]
fn old_toml_files_load_unchanged() {
    // A mesh without vt/vn and a material without textures: as before.
    let text = format!(
        "{CAMERA}\n[material.grey]\ndiffuse = [0.5, 0.5, 0.5]\n\
         [[object]]\nname = \"q\"\nmesh = \"polygons.obj\"\nmaterial = \"grey\"\n"
    );
    let data = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data"));
    let scene = parse_toml(&text, data.join("inline.toml")).unwrap();
    assert!(scene.textures().is_empty());
    let q = mesh(&scene, "q");
    assert!(!q.has_normals() && !q.has_uvs() && !q.has_colors());
    assert_eq!(q.positions.len(), 9);
}

#[test]
fn toml_mesh_with_seams_splits_vertices() {
    // A quad whose two triangles give vertex 1 and 3 different texture coordinates.
    let d = dir("toml_seams");
    std::fs::write(
        d.join("seam.obj"),
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n\
         f 1/1 2/2 3/3\nf 1/5 3/3 4/4\n",
    )
    .unwrap();
    let text = format!(
        "{CAMERA}\n[material.grey]\n[[object]]\nname = \"s\"\nmesh = \"seam.obj\"\nmaterial = \"grey\"\n"
    );
    let scene = parse_toml(&text, d.join("scene.toml")).unwrap();
    let s = mesh(&scene, "s");
    assert_eq!(s.indices, vec![[0, 1, 2], [3, 2, 4]]);
    assert_eq!(s.positions[3], Vec3::ZERO);
    assert_eq!(
        s.uvs,
        vec![
            Vec2::new(0.0, 1.0),
            Vec2::ONE,
            Vec2::X,
            Vec2::splat(0.5),
            Vec2::ZERO
        ]
    );
    let _ = Vec4::ZERO;
}

/// `[environment]`: a uniform radiance, an EXR image (linear) with a scale, and the errors.
#[test]
fn toml_environment_uniform_and_image() {
    let d = dir("environment");
    write_obj(&d);
    let scene = |env: &str| {
        let text = format!(
            "{CAMERA}\n[material.m]\ndiffuse = [0.5, 0.5, 0.5]\n\n[[object]]\nname = \"q\"\nmesh = \"quad.obj\"\nmaterial = \"m\"\n\n[environment]\n{env}\n"
        );
        parse_toml(&text, d.join("scene.toml"))
    };
    let uniform = scene("radiance = [0.5, 1.0, 2.0]").unwrap();
    let e = uniform.environment().expect("an environment");
    assert!(e.texture().is_none());
    assert_eq!(e.radiance(Vec3::Y), Vec3::new(0.5, 1.0, 2.0));
    // A 4 × 2 EXR: every texel read back exactly, times the scale.
    let mut image = strahl_scene::Image::new(4, 2);
    for (k, p) in image.pixels_mut().iter_mut().enumerate() {
        *p = Vec3::new(k as f32, 0.25, 8.0 - k as f32);
    }
    strahl_io::image::write_exr(d.join("sky.exr"), &image).unwrap();
    let mapped = scene("image = \"sky.exr\"\nscale = [2.0, 2.0, 2.0]").unwrap();
    let e = mapped.environment().unwrap();
    let t = e.texture().expect("an image");
    assert_eq!(t.resolution(), [4, 2]);
    for (k, p) in image.pixels().iter().enumerate() {
        let texel = t.texel(0, (k % 4) as i64, (k / 4) as i64);
        assert_eq!(texel, p.extend(1.0));
    }
    assert_eq!(e.scale(), Vec3::splat(2.0));
    // Errors: both, neither, a missing file named, scale without an image.
    let both = scene("radiance = [1.0, 1.0, 1.0]\nimage = \"sky.exr\"").unwrap_err();
    assert!(both.to_string().contains("either"), "{both}");
    let neither = scene("").unwrap_err();
    assert!(neither.to_string().contains("radiance"), "{neither}");
    let missing = scene("image = \"nowhere.exr\"").unwrap_err();
    assert!(
        matches!(missing, LoadError::Io { .. }) && missing.to_string().contains("nowhere.exr"),
        "{missing}"
    );
    let stray = scene("radiance = [1.0, 1.0, 1.0]\nscale = [1.0, 1.0, 1.0]").unwrap_err();
    assert!(stray.to_string().contains("scale"), "{stray}");
}
