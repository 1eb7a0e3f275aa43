//! The glTF loader against hand-made fixtures: transforms, camera, light and materials by the
//! documented mapping (expected values computed here in f64, independently of glam), the GLB
//! container, the framing camera, and bad input.

mod gltf_fixtures;
use gltf_fixtures as common;

use std::path::Path;

use common::*;
use glam::Vec3;
use strahl_io::LoadError;
use strahl_io::gltf::{DEFAULT_MATERIAL, load_gltf, load_gltf_with_report};
use strahl_scene::{Light, Material, Scene, SceneError, Shape};

type V = [f64; 3];

fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Rotates `v` by the unit quaternion `q` = (x, y, z, w): `v + 2w (q×v) + 2 q×(q×v)`.
fn rotate(q: [f32; 4], v: V) -> V {
    let n = q.iter().map(|c| f64::from(*c).powi(2)).sum::<f64>().sqrt();
    let (u, w) = (
        [
            f64::from(q[0]) / n,
            f64::from(q[1]) / n,
            f64::from(q[2]) / n,
        ],
        f64::from(q[3]) / n,
    );
    let t = cross(u, v);
    let tt = cross(u, t);
    [0, 1, 2].map(|i| v[i] + 2.0 * w * t[i] + 2.0 * tt[i])
}

/// `translation + rotation(scale ⊙ v)`.
fn trs(t: V, q: [f32; 4], s: V, v: V) -> V {
    let r = rotate(q, [0, 1, 2].map(|i| s[i] * v[i]));
    [0, 1, 2].map(|i| t[i] + r[i])
}

fn parent(v: V) -> V {
    trs([1.0, 2.0, 3.0], parent_rotation(), [2.0; 3], v)
}

fn child(v: V) -> V {
    parent(trs(
        [0.0, 0.0, 1.0],
        [0.0, 0.0, 0.0, 1.0],
        [1.0, 3.0, 1.0],
        v,
    ))
}

fn v64(v: [f32; 3]) -> V {
    v.map(f64::from)
}

/// `a` and `b` agree to f32 rounding of a few products of magnitude `scale`.
fn close(a: Vec3, b: V, scale: f64) {
    for i in 0..3 {
        let d = (f64::from(a[i]) - b[i]).abs();
        assert!(d <= 4e-7 * scale, "{a} vs {b:?}");
    }
}

fn close_v(a: Vec3, b: V) {
    close(a, b, 1.0);
}

fn mesh(scene: &Scene, name: &str) -> (Vec<Vec3>, Vec<[u32; 3]>, String) {
    let o = scene
        .object(name)
        .unwrap_or_else(|| panic!("no object {name}"));
    let Shape::Mesh(m) = &o.shape else {
        panic!("not a mesh")
    };
    (
        m.positions.clone(),
        m.indices.clone(),
        scene.materials()[o.material].0.clone(),
    )
}

fn material<'a>(scene: &'a Scene, name: &str) -> &'a Material {
    &scene.materials().iter().find(|(n, _)| n == name).unwrap().1
}

fn write_reference(test: &str) -> std::path::PathBuf {
    let d = dir(test);
    let path = d.join("scene.gltf");
    std::fs::write(&path, scene_json(&embedded(&buffer()))).unwrap();
    path
}

#[test]
fn reference_scene_transforms() {
    let (scene, report) = load_gltf_with_report(write_reference("transforms")).unwrap();
    assert!(
        report.skipped.is_empty() && report.ignored.is_empty(),
        "{report:?}"
    );
    assert_eq!(scene.objects().len(), 4);

    let (p, f, m) = mesh(&scene, "parent/tri/0");
    assert_eq!(f, vec![[0, 1, 2]]);
    assert_eq!(m, "plastic");
    for (a, b) in p.iter().zip(TRI) {
        close(*a, parent(v64(b)), 10.0);
    }
    // Without indices: vertices 0, 1, 2, … make the triangles.
    let (p, f, m) = mesh(&scene, "parent/tri/1");
    assert_eq!(f, vec![[0, 1, 2], [3, 4, 5]]);
    assert_eq!(m, "gold");
    for (a, b) in p.iter().zip(QUAD) {
        close(*a, parent(v64(b)), 10.0);
    }
    // The child's world transform is the parent's times its own.
    let (p, _, m) = mesh(&scene, "child/quad/0");
    assert_eq!(m, "glass");
    for (a, b) in p.iter().zip(QUAD) {
        close(*a, child(v64(b)), 10.0);
    }
    let (_, _, m) = mesh(&scene, "child/quad/1");
    assert_eq!(m, DEFAULT_MATERIAL);
    // A spot check without the helpers: parent rotation maps +x to −z.
    close(mesh(&scene, "parent/tri/0").0[1], [1.0, 2.0, 1.0], 10.0);
}

#[test]
fn reference_scene_camera_and_light() {
    let scene = load_gltf(write_reference("camera")).unwrap();
    let cam = scene.camera();
    close_v(cam.position, [0.0, 1.0, 5.0]);
    let q = camera_rotation();
    let view = (cam.look_at - cam.position).normalize();
    close_v(view, rotate(q, [0.0, 0.0, -1.0]));
    close_v(cam.up.normalize(), rotate(q, [0.0, 1.0, 0.0]));
    assert!((f64::from(cam.vertical_fov_degrees) - 0.8f64.to_degrees()).abs() < 1e-4);
    assert_eq!(cam.resolution, [768, 512]);

    assert_eq!(scene.lights().len(), 1);
    let Light::Point {
        position,
        intensity,
    } = scene.lights()[0];
    close(position, parent([0.0, 5.0, 0.0]), 10.0);
    close(position, [1.0, 12.0, 3.0], 10.0);
    assert_eq!(intensity, Vec3::new(100.0, 50.0, 25.0));
}

/// Each mapped field against the module docs' table, computed in f64.
#[test]
fn reference_scene_materials() {
    let scene = load_gltf(write_reference("materials")).unwrap();
    let close1 = |a: f32, b: f64| assert!((f64::from(a) - b).abs() < 1e-6, "{a} vs {b}");
    let close3 = |a: Vec3, b: V| (0..3).for_each(|i| close1(a[i], b[i]));
    let f0 = |ior: f64| ((ior - 1.0) / (ior + 1.0)).powi(2);
    let n = |r: f64| 2.0 / r.powi(4) - 2.0;

    // Dielectric: ρ = (1 − F₀) c, kₛ = F₀ = 0.04, n = 2/α² − 2 = 30 at r = 0.5, glossy.
    let m = material(&scene, "plastic");
    close3(m.diffuse, [0.8, 0.2, 0.1].map(|c| (1.0 - f0(1.5)) * c));
    close3(m.specular, [0.04; 3]);
    close1(m.shininess, n(0.5));
    close1(m.gloss, 30.0);
    assert_eq!(m.mirror, Vec3::ZERO);
    assert_eq!(m.transmission, Vec3::ZERO);
    assert_eq!(m.emission, Vec3::ZERO);

    // Metal, r = 0: no diffuse, kₛ = k_r = c, ideal mirror (gloss 0), n at its 10⁴ cap.
    let m = material(&scene, "gold");
    assert_eq!(m.diffuse, Vec3::ZERO);
    close3(m.specular, [1.0, 0.8, 0.3]);
    close3(m.mirror, [1.0, 0.8, 0.3]);
    assert_eq!(m.gloss, 0.0);
    assert_eq!(m.shininess, 1.0e4);

    // Transmission 0.9, η = 1.33: ρ = (1 − F₀)(1 − t), k_t = (1 − F₀) t, kₛ = F₀.
    let m = material(&scene, "glass");
    let f = f0(f64::from(1.33f32));
    close3(m.diffuse, [(1.0 - f) * (1.0 - f64::from(0.9f32)); 3]);
    close3(m.transmission, [(1.0 - f) * f64::from(0.9f32); 3]);
    close3(m.specular, [f; 3]);
    close1(m.ior, 1.33);
    assert_eq!(m.gloss, 0.0);
    assert!(scene.features().transparency);

    // Emission = emissiveFactor × emissiveStrength; r = 1 gives the widest lobe, n = 1.
    let m = material(&scene, "lamp");
    assert_eq!(m.emission, Vec3::new(20.0, 10.0, 5.0));
    close3(m.diffuse, [0.96 * 0.5; 3]);
    assert_eq!((m.shininess, m.gloss), (1.0, 1.0));

    // η = 1 and white: ρ would be 1, clamped to 0.999.
    let m = material(&scene, "white");
    assert_eq!(m.diffuse, Vec3::splat(0.999));
    assert_eq!(m.specular, Vec3::ZERO);

    // glTF's default material: white, metallic 1, roughness 1.
    let m = material(&scene, DEFAULT_MATERIAL);
    assert_eq!(m.diffuse, Vec3::ZERO);
    assert_eq!(m.mirror, Vec3::ONE);
    assert_eq!(m.specular, Vec3::ONE);
    assert_eq!(m.gloss, 1.0);
}

#[test]
fn glb_equals_gltf() {
    let d = dir("glb");
    let gltf = d.join("scene.gltf");
    std::fs::write(&gltf, scene_json(&embedded(&buffer()))).unwrap();
    let glb = d.join("scene.glb");
    std::fs::write(
        &glb,
        common::glb(&scene_json(r#"{"byteLength": 116}"#), Some(&buffer())),
    )
    .unwrap();
    let a = load_gltf(&gltf).unwrap();
    let b = load_gltf(&glb).unwrap();
    assert_eq!(a, b);
    // An external .bin next to the .gltf, with a percent-encoded name.
    std::fs::write(d.join("the data.bin"), buffer()).unwrap();
    let ext = d.join("external.gltf");
    std::fs::write(
        &ext,
        scene_json(r#"{"byteLength": 116, "uri": "the%20data.bin"}"#),
    )
    .unwrap();
    assert_eq!(load_gltf(&ext).unwrap(), a);
}

#[test]
fn framing_camera_sees_the_bounds() {
    let d = dir("framing");
    let path = d.join("nocam.gltf");
    let json = scene_json(&embedded(&buffer())).replace(r#", "camera": 0"#, "");
    std::fs::write(&path, json).unwrap();
    let scene = load_gltf(&path).unwrap();
    let cam = scene.camera();
    assert_eq!(cam.resolution, [512, 512]);
    let b = scene.bounds();
    let (r, u, w) = cam.frame();
    let tan = (cam.vertical_fov_degrees.to_radians() * 0.5).tan();
    let aspect = cam.width() as f32 / cam.height() as f32;
    for k in 0..8 {
        let corner = Vec3::new(
            if k & 1 == 0 { b.min.x } else { b.max.x },
            if k & 2 == 0 { b.min.y } else { b.max.y },
            if k & 4 == 0 { b.min.z } else { b.max.z },
        );
        let d = corner - cam.position;
        let z = d.dot(w);
        assert!(z > 0.0, "corner {corner} behind the camera");
        assert!(
            (d.dot(r) / z).abs() <= tan * aspect,
            "corner {corner} outside horizontally"
        );
        assert!(
            (d.dot(u) / z).abs() <= tan,
            "corner {corner} outside vertically"
        );
    }
}

// ----- bad input: each gives its documented error, naming the file -----

fn load_err(test: &str, name: &str, bytes: &[u8]) -> (LoadError, std::path::PathBuf) {
    let path = dir(test).join(name);
    std::fs::write(&path, bytes).unwrap();
    let e = load_gltf(&path).expect_err("must fail");
    (e, path)
}

fn tri_buffer() -> String {
    embedded(&floats(&TRI))
}

#[test]
fn not_json() {
    let (e, path) = load_err("not_json", "a.gltf", b"this is { not json");
    assert!(matches!(e, LoadError::Syntax { .. }), "{e}");
    assert_eq!(e.path(), path);
    assert!(e.to_string().contains("line 1"), "{e}");
}

#[test]
fn truncated_glb() {
    let full = common::glb(&scene_json(r#"{"byteLength": 116}"#), Some(&buffer()));
    for cut in [3, 8, 12, 19, 40, full.len() / 2, full.len() - 1] {
        let (e, path) = load_err("truncated_glb", "a.glb", &full[..cut]);
        assert!(matches!(e, LoadError::Syntax { .. }), "cut {cut}: {e}");
        assert_eq!(e.path(), path);
    }
    // A header length below the header's own 12 bytes.
    let mut bad = full.clone();
    bad[8..12].copy_from_slice(&4u32.to_le_bytes());
    let (e, _) = load_err("truncated_glb", "b.glb", &bad);
    assert!(matches!(e, LoadError::Syntax { .. }), "{e}");
    // A BIN chunk that is missing: the buffer has no data.
    let no_bin = common::glb(&scene_json(r#"{"byteLength": 116}"#), None);
    let (e, _) = load_err("truncated_glb", "c.glb", &no_bin);
    assert!(
        matches!(e, LoadError::Invalid { ref key, .. } if key == "uri"),
        "{e}"
    );
}

#[test]
fn missing_external_bin() {
    let json = one_triangle("", "", r#"{"byteLength": 36, "uri": "missing.bin"}"#);
    let (e, path) = load_err("missing_bin", "a.gltf", json.as_bytes());
    let LoadError::Io { path: p, source } = &e else {
        panic!("{e}")
    };
    assert_eq!(*p, path.parent().unwrap().join("missing.bin"));
    assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
    // Invalid percent-encoding (gltf's own importer would panic on it).
    let json = one_triangle("", "", r#"{"byteLength": 36, "uri": "%FF.bin"}"#);
    let (e, _) = load_err("missing_bin", "b.gltf", json.as_bytes());
    assert!(matches!(e, LoadError::Invalid { .. }), "{e}");
    // A buffer shorter than its byteLength.
    let json = one_triangle(
        "",
        "",
        &format!(
            r#"{{"byteLength": 400, "uri": "{}"}}"#,
            data_uri(&floats(&TRI))
        ),
    );
    let (e, _) = load_err("missing_bin", "c.gltf", json.as_bytes());
    assert!(
        matches!(e, LoadError::Invalid { ref key, .. } if key == "byteLength"),
        "{e}"
    );
}

#[test]
fn accessor_out_of_bounds() {
    let json = one_triangle("", "", &tri_buffer()).replace(r#""count": 3"#, r#""count": 1000"#);
    let (e, path) = load_err("accessor_oob", "a.gltf", json.as_bytes());
    let LoadError::Invalid { table, key, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(e.path(), path);
    assert!(
        table.contains("POSITION") && table.contains("\"#0/m/0\""),
        "{e}"
    );
    assert_eq!(key, "count");
    // A byte stride below the element size (gltf's reader would assert).
    let json = one_triangle("", "", &tri_buffer()).replace(
        r#""byteLength": 36}"#,
        r#""byteLength": 36, "byteStride": 4}"#,
    );
    let (e, _) = load_err("accessor_oob", "b.gltf", json.as_bytes());
    assert!(
        matches!(e, LoadError::Invalid { ref key, .. } if key == "byteStride"),
        "{e}"
    );
    // A view beyond its buffer.
    let json = one_triangle("", "", &tri_buffer()).replace(
        r#""byteLength": 36}"#,
        r#""byteOffset": 8, "byteLength": 36}"#,
    );
    let (e, _) = load_err("accessor_oob", "c.gltf", json.as_bytes());
    assert!(
        matches!(e, LoadError::Invalid { ref table, .. } if table == "bufferViews[0]"),
        "{e}"
    );
    // POSITION naming an accessor that does not exist (gltf's validation would panic).
    let json = one_triangle("", "", &tri_buffer()).replace(r#""POSITION": 0"#, r#""POSITION": 7"#);
    let (e, _) = load_err("accessor_oob", "d.gltf", json.as_bytes());
    assert!(
        matches!(e, LoadError::Invalid { ref key, .. } if key == "POSITION"),
        "{e}"
    );
    // An index beyond the vertices: the scene builder names the object.
    let json = scene_json(&embedded(&buffer())).replace(
        r#""count": 3, "type": "VEC3""#,
        r#""count": 2, "type": "VEC3""#,
    );
    let (e, _) = load_err("accessor_oob", "e.gltf", json.as_bytes());
    assert!(
        matches!(e, LoadError::Scene { source: SceneError::BadIndex { ref object, .. }, .. } if object == "parent/tri/0"),
        "{e}"
    );
}

#[test]
fn nan_vertex() {
    let mut v = TRI;
    v[1][2] = f32::NAN;
    let json = one_triangle("", "", &embedded(&floats(&v)));
    let (e, path) = load_err("nan", "a.gltf", json.as_bytes());
    assert_eq!(e.path(), path);
    assert!(
        matches!(e, LoadError::Scene { source: SceneError::NonFinite { ref what, .. }, .. } if what.contains("`#0/m/0`")),
        "{e}"
    );
}

#[test]
fn points_and_lines_are_skipped() {
    // A points primitive next to a triangle: skipped and reported.
    let json = one_triangle("", "", &tri_buffer()).replace(
        r#"{"attributes": {"POSITION": 0} }"#,
        r#"{"attributes": {"POSITION": 0}}, {"attributes": {"POSITION": 0}, "mode": 0}, {"attributes": {"POSITION": 0}, "mode": 3}"#,
    );
    let path = dir("points").join("a.gltf");
    std::fs::write(&path, &json).unwrap();
    let (scene, report) = load_gltf_with_report(&path).unwrap();
    assert_eq!(scene.objects().len(), 1);
    assert_eq!(report.skipped.len(), 2, "{report:?}");
    assert!(report.skipped[0].contains("#0/m/1") && report.skipped[0].contains("Points"));
    // Only points: nothing to render.
    let (e, _) = load_err(
        "points",
        "b.gltf",
        one_triangle(r#", "mode": 0"#, "", &tri_buffer()).as_bytes(),
    );
    assert!(
        matches!(
            e,
            LoadError::Scene {
                source: SceneError::Empty,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn other_bad_input() {
    let t = || one_triangle("", "", &tri_buffer());
    type Check = fn(&LoadError) -> bool;
    let cases: Vec<(&str, String, Check)> = vec![
        // Two parents, and a scene listing a node and its child.
        (
            "two_parents",
            t().replace(r#""nodes": [{"mesh": 0}]"#, r#""nodes": [{"mesh": 0}, {"children": [0]}, {"children": [0]}]"#),
            |e| matches!(e, LoadError::Invalid { table, key, .. } if table == "node \"#0\"" && key == "children"),
        ),
        (
            "scene_twice",
            t().replace(r#""nodes": [{"mesh": 0}]"#, r#""scenes": [{"nodes": [1, 0]}], "nodes": [{"mesh": 0}, {"children": [0]}]"#),
            |e| matches!(e, LoadError::Invalid { table, key, .. } if table == "node \"#0\"" && key == "children"),
        ),
        // A projective matrix.
        (
            "projective",
            t().replace(r#"{"mesh": 0}"#, r#"{"mesh": 0, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,1, 0,0,0,1]}"#),
            |e| matches!(e, LoadError::Unsupported { .. }),
        ),
        // Indices that do not make whole triangles.
        (
            "indices",
            t().replace(r#""POSITION": 0}"#, r#""POSITION": 0}, "indices": 1"#)
                .replace(r#""byteLength": 36}]"#, r#""byteLength": 36}, {"buffer": 0, "byteLength": 4}]"#)
                .replace(r#""max": [1, 1, 0]}]"#, r#""max": [1, 1, 0]}, {"bufferView": 1, "componentType": 5121, "count": 4, "type": "SCALAR"}]"#),
            |e| matches!(e, LoadError::Invalid { key, .. } if key == "indices"),
        ),
        // A node that is its own child.
        ("cycle", t().replace(r#"{"mesh": 0}"#, r#"{"mesh": 0, "children": [0]}"#), |e| {
            matches!(e, LoadError::Invalid { key, .. } if key == "children")
        }),
        // A NaN in a transform (JSON has no NaN literal; an overflowing number is infinite).
        ("inf", t().replace(r#"{"mesh": 0}"#, r#"{"mesh": 0, "translation": [1e39, 0, 0]}"#), |e| {
            matches!(e, LoadError::Invalid { .. } | LoadError::Syntax { .. })
        }),
        // A required extension strahl does not know.
        ("required", t().replace(r#""asset""#, r#""extensionsRequired": ["KHR_draco_mesh_compression"], "asset""#), |e| {
            matches!(e, LoadError::Unsupported { .. })
        }),
        // A factor out of range names the material.
        (
            "metallic",
            t().replace(r#""POSITION": 0}"#, r#""POSITION": 0}, "material": 0"#)
                .replace(r#""asset""#, r#""materials": [{"name": "bad", "pbrMetallicRoughness": {"metallicFactor": 2}}], "asset""#),
            |e| matches!(e, LoadError::Invalid { table, key, .. } if table == "material \"bad\"" && key == "metallicFactor"),
        ),
        // An index out of range in the JSON (gltf's validation).
        ("index", t().replace(r#"{"mesh": 0}"#, r#"{"mesh": 5}"#), |e| matches!(e, LoadError::Invalid { .. })),
        // A camera of type orthographic without its parameters does not panic.
        (
            "ortho",
            t().replace(r#"{"mesh": 0}"#, r#"{"mesh": 0, "camera": 0}"#)
                .replace(r#""asset""#, r#""cameras": [{"type": "orthographic", "perspective": {"yfov": 1, "znear": 1}}], "asset""#),
            |_| false,
        ),
        // A yfov of 4 rad names the camera.
        (
            "yfov",
            t().replace(r#"{"mesh": 0}"#, r#"{"mesh": 0, "camera": 0}"#)
                .replace(r#""asset""#, r#""cameras": [{"type": "perspective", "perspective": {"yfov": 4, "znear": 1}}], "asset""#),
            |e| matches!(e, LoadError::Invalid { key, .. } if key == "yfov"),
        ),
        // A sparse accessor.
        (
            "sparse",
            t().replace(r#""type": "VEC3","#, r#""type": "VEC3", "sparse": {"count": 1, "indices": {"bufferView": 0, "componentType": 5121}, "values": {"bufferView": 0}},"#),
            |e| matches!(e, LoadError::Unsupported { .. }),
        ),
    ];
    for (name, json, ok) in cases {
        let path = dir("other").join(format!("{name}.gltf"));
        std::fs::write(&path, &json).unwrap();
        match load_gltf_with_report(&path) {
            Err(e) => {
                eprintln!("{name}: {e}");
                assert!(ok(&e), "{name}: {e}");
                assert_eq!(e.path(), path, "{name}");
            }
            Ok((_, report)) => assert_eq!(name, "ortho", "{name} loaded: {report:?}"),
        }
    }
}

#[test]
fn missing_file_and_directory() {
    let e = load_gltf(Path::new("/nonexistent/x.gltf")).unwrap_err();
    assert!(matches!(e, LoadError::Io { .. }));
    let d = dir("directory");
    assert!(matches!(load_gltf(&d), Err(LoadError::Io { .. })));
}
