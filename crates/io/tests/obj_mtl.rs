//! OBJ/MTL fixtures load with the documented mapping (see the `obj` module docs and
//! `docs/scene-format.md`, "OBJ/MTL mapping").

use std::path::PathBuf;

use glam::Vec3;
use strahl_io::{DEFAULT_MATERIAL, OBJ_RESOLUTION, load_obj, load_scene, parse_toml};
use strahl_scene::{Material, Mesh, Scene, Shape};

fn data(file: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data")).join(file)
}

fn material<'a>(scene: &'a Scene, object: &str) -> (&'a str, &'a Material) {
    let o = scene
        .object(object)
        .unwrap_or_else(|| panic!("no object {object}"));
    let (name, m) = &scene.materials()[o.material];
    (name, m)
}

fn mesh<'a>(scene: &'a Scene, object: &str) -> &'a Mesh {
    match &scene.object(object).unwrap().shape {
        Shape::Mesh(m) => m,
        Shape::Sphere(_) => panic!("{object} is a sphere"),
    }
}

#[test]
fn every_mtl_key_and_illum_model_maps_as_documented() {
    let scene = load_obj(data("materials.obj")).unwrap();
    let v = Vec3::new;
    let s = Vec3::splat;
    let expect = [
        // illum 2: Kd, Ks with Ns
        (
            "plastic",
            Material::diffuse(v(0.5, 0.4, 0.3)).with_specular(v(0.2, 0.25, 0.3), 50.0),
        ),
        // illum 1: Ks and Ns ignored
        ("lambert", Material::diffuse(s(0.6))),
        // illum 3: Ks becomes the mirror coefficient, no highlight
        (
            "mirror",
            Material::diffuse(s(0.05)).with_mirror(v(0.9, 0.85, 0.8)),
        ),
        // illum 4: mirror Ks, transmission 1 − d, ior Ni
        (
            "glass",
            Material::default()
                .with_mirror(s(0.1))
                .with_transmission(s(1.0 - 0.2_f32), 1.5),
        ),
        // illum 7: Tf wins over d
        (
            "filter",
            Material::diffuse(s(0.1)).with_transmission(v(0.1, 0.2, 0.3), 1.33),
        ),
        // Tr without d: transmission Tr
        (
            "tinted",
            Material::diffuse(s(0.3)).with_transmission(s(0.25), 1.0),
        ),
        // illum 0, Ke: emission
        ("lamp", Material::emissive(v(10.0, 8.0, 6.0))),
        // no illum: as 2; Ka and the maps strahl does not read ignored
        (
            "plain",
            Material::diffuse(v(0.2, 0.3, 0.4)).with_specular(s(0.1), 5.0),
        ),
    ];
    for (object, want) in expect {
        let (name, got) = material(&scene, object);
        assert_eq!(name, object);
        assert_eq!(*got, want, "{object}");
    }
    // Before any `usemtl`: the default grey, added after the MTL's materials.
    let (name, got) = material(&scene, "bare");
    assert_eq!((name, *got), DEFAULT_MATERIAL);
    assert_eq!(got.diffuse, Vec3::splat(0.5));
    let names: Vec<&str> = scene.materials().iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "plastic", "lambert", "mirror", "glass", "filter", "tinted", "lamp", "plain", "default"
        ]
    );
    // One object per OBJ object or group; a repeated group name gets "~2".
    let objects: Vec<&str> = scene.objects().iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        objects,
        [
            "bare", "plastic", "lambert", "mirror", "glass", "filter", "tinted", "lamp", "plain",
            "side", "side~2"
        ]
    );
    // The group keeps the material in effect (OBJ's `usemtl` is a state).
    assert_eq!(material(&scene, "side~2").0, "plain");
    assert_eq!(scene.area_lights(), vec![7]);
}

#[test]
fn polygons_are_fan_triangulated() {
    let scene = load_obj(data("polygons.obj")).unwrap();
    let quad = mesh(&scene, "quad");
    let pentagon = mesh(&scene, "pentagon");
    assert_eq!((quad.len(), pentagon.len()), (2, 3));
    // Areas from the shoelace formula: 1 and 2.5, whatever the triangulation.
    assert_eq!(quad.area(), 1.0);
    assert_eq!(pentagon.area(), 2.5);
    // The fans (v0, v_i, v_i+1), in the positions of the file.
    let p = [
        Vec3::new(3.0, 0.0, 0.0),
        Vec3::new(4.0, 0.0, 0.0),
        Vec3::new(4.5, 1.0, 0.0),
        Vec3::new(3.5, 2.0, 0.0),
        Vec3::new(2.5, 1.0, 0.0),
    ];
    for k in 0..3 {
        let t = pentagon.triangle(k);
        assert_eq!([t.v0, t.v1, t.v2], [p[0], p[k + 1], p[k + 2]]);
    }
    // All faces face +z (counter-clockwise seen from +z), as in the file.
    for m in [quad, pentagon] {
        for f in 0..m.len() {
            assert!(m.triangle(f).normal().unwrap().z > 0.0);
        }
    }
}

#[test]
fn a_toml_mesh_keeps_the_file_layout() {
    let text = r#"
        [camera]
        position = [0, 0, 5]
        look_at = [0, 0, 0]
        up = [0, 1, 0]
        vertical_fov_degrees = 40
        resolution = [32, 32]
        [material.grey]
        diffuse = [0.5, 0.5, 0.5]
        [[object]]
        name = "both"
        mesh = "polygons.obj"
        material = "grey"
    "#;
    let scene = parse_toml(text, data("inline.toml")).unwrap();
    let m = mesh(&scene, "both");
    assert_eq!(m.positions.len(), 9);
    assert_eq!(m.positions[6], Vec3::new(4.5, 1.0, 0.0));
    assert_eq!(
        m.indices,
        vec![[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7], [4, 7, 8]]
    );
}

#[test]
fn zero_area_triangles_are_dropped_and_counted() {
    let text = std::fs::read_to_string(data("bad/base.toml"))
        .unwrap()
        .replace("quad.obj", "../with_degenerate.obj");
    let scene = parse_toml(&text, data("bad/base.toml")).unwrap();
    assert_eq!(scene.dropped_triangles(), 1);
    assert_eq!(mesh(&scene, "floor").len(), 1);
    assert_eq!(mesh(&scene, "floor").area(), 0.5);
}

#[test]
fn the_framing_camera_sees_the_whole_bounding_box() {
    for file in ["materials.obj", "polygons.obj"] {
        let scene = load_scene(data(file)).unwrap();
        let c = scene.camera();
        assert_eq!(c.resolution, OBJ_RESOLUTION);
        let (right, up, view) = c.frame();
        let tan = (c.vertical_fov_degrees.to_radians() * 0.5).tan();
        let aspect = c.width() as f32 / c.height() as f32;
        let b = scene.bounds();
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 { b.min.x } else { b.max.x },
                if i & 2 == 0 { b.min.y } else { b.max.y },
                if i & 4 == 0 { b.min.z } else { b.max.z },
            );
            let d = corner - c.position;
            let depth = d.dot(view);
            assert!(depth > 0.0, "{file}: corner {corner} behind the camera");
            let (sx, sy) = (d.dot(right) / depth, d.dot(up) / depth);
            assert!(
                sx.abs() <= tan * aspect,
                "{file}: corner {corner} outside (x {sx})"
            );
            assert!(sy.abs() <= tan, "{file}: corner {corner} outside (y {sy})");
        }
    }
}
