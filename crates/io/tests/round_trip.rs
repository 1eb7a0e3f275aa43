//! A scene built in code, written as TOML (with its OBJ meshes) and read back, is equal.

use std::path::PathBuf;

use glam::{Affine3A, Quat, Vec2, Vec3};
use strahl_io::{load_toml, parse_toml, write_toml};
use strahl_scene::{Camera, Light, Material, Mesh, ObjectDesc, Scene, Shape};

/// A fresh directory under the system's temporary one, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("strahl-io-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A unit cube of 8 shared vertices and 12 faces.
fn cube() -> Mesh {
    let p = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    let positions = vec![
        p(0.0, 0.0, 0.0),
        p(1.0, 0.0, 0.0),
        p(1.0, 1.0, 0.0),
        p(0.0, 1.0, 0.0),
        p(0.0, 0.0, 1.0),
        p(1.0, 0.0, 1.0),
        p(1.0, 1.0, 1.0),
        p(0.0, 1.0, 1.0),
    ];
    let indices = vec![
        [0, 2, 1],
        [0, 3, 2],
        [4, 5, 6],
        [4, 6, 7],
        [0, 1, 5],
        [0, 5, 4],
        [3, 7, 6],
        [3, 6, 2],
        [0, 4, 7],
        [0, 7, 3],
        [1, 2, 6],
        [1, 6, 5],
    ];
    Mesh::new(positions, indices)
}

/// The cube smoothed everywhere (normals along the diagonals), with texture coordinates that
/// tile beyond [0, 1].
fn textured_cube() -> Mesh {
    let m = cube().smoothed(180.0);
    let uvs = (0..m.positions.len())
        .map(|i| Vec2::new(i as f32 / 3.0 - 0.7, 2.5 - i as f32 * 0.37))
        .collect();
    m.with_uvs(uvs)
}

fn scene() -> Scene {
    let camera = Camera::new(
        Vec3::new(0.1, 2.0, -7.5),
        Vec3::new(0.0, 0.5, 0.3),
        Vec3::new(0.0, 1.0, 0.1),
        37.25,
        320,
        200,
    )
    .with_thin_lens(0.05, 7.3)
    .with_shutter(0.25, 0.75);
    let everything = Material {
        diffuse: Vec3::new(0.1, 0.2, 0.3),
        specular: Vec3::new(0.4, 0.5, 0.6),
        shininess: 42.5,
        mirror: Vec3::new(0.07, 0.08, 0.09),
        transmission: Vec3::new(0.11, 0.12, 0.13),
        ior: 1.33,
        gloss: 120.0,
        emission: Vec3::new(0.0, 0.5, 1e-7),
        ..Material::default()
    };
    Scene::builder()
        .camera(camera)
        .material("everything", everything)
        .material(
            "glass pane",
            Material::default().with_transmission(Vec3::ONE, 1.5),
        )
        .material("lamp", Material::emissive(Vec3::new(17.0, 12.0, 4.0)))
        .material("black", Material::default())
        .object(ObjectDesc::mesh("cube", cube(), "everything"))
        .object(ObjectDesc::mesh(
            "flat cube",
            cube().smoothed(30.0),
            "black",
        ))
        .object(
            ObjectDesc::mesh("moved \"cube\"", textured_cube(), "glass pane")
                .transformed(Affine3A::from_scale_rotation_translation(
                    Vec3::new(0.3, 2.0, -1.0),
                    Quat::from_rotation_y(0.7),
                    Vec3::new(1.0 / 3.0, -2.0, 5.0),
                ))
                .moving(Vec3::new(0.5, 0.0, -0.25)),
        )
        .object(ObjectDesc::sphere(
            "ball",
            Vec3::new(0.1, 0.7, -0.2),
            0.3,
            "lamp",
        ))
        .object(
            ObjectDesc::sphere("moving ball", Vec3::ZERO, 1.0, "black")
                .transformed(Affine3A::from_scale_rotation_translation(
                    Vec3::splat(0.123),
                    Quat::IDENTITY,
                    Vec3::new(-1.0, 0.2, 3.0),
                ))
                .moving(Vec3::new(0.0, 1.0, 0.0)),
        )
        .light(Light::point(Vec3::new(0.0, 5.0, 0.0), Vec3::splat(100.0)))
        .light(Light::point(
            Vec3::new(-3.0, 2.0, 1.0),
            Vec3::new(1.0, 0.0, 2.5),
        ))
        .background(Vec3::new(0.01, 0.02, 0.03))
        .ambient(Vec3::new(0.1, 0.1, 0.2))
        .build()
        .unwrap()
}

#[test]
fn written_and_read_back_is_equal() {
    let dir = TempDir::new("round-trip");
    let scene = scene();
    assert!(scene.features().motion && scene.features().aperture);
    let file = write_toml(&scene, &dir.0, "scene").unwrap();
    assert_eq!(file, dir.0.join("scene.toml"));
    let back = load_toml(&file).unwrap();
    // Shading normals come back to within an ulp (the scene normalises them again when it is
    // built); everything else bit for bit.
    assert_eq!(without_normals(&back), without_normals(&scene));
    for (a, b) in back.objects().iter().zip(scene.objects()) {
        if let (Shape::Mesh(a), Shape::Mesh(b)) = (&a.shape, &b.shape) {
            assert_eq!(a.normals.len(), b.normals.len());
            for (n, m) in a.normals.iter().zip(&b.normals) {
                assert!(
                    (*n - *m).abs().max_element() <= 2.0 * f32::EPSILON,
                    "{n} vs {m}"
                );
            }
        }
    }
    assert!(back.objects().iter().any(|o| match &o.shape {
        Shape::Mesh(m) => m.has_uvs() && m.has_normals(),
        Shape::Sphere(_) => false,
    }));
    // And once more: writing what was read gives the same files.
    let dir2 = TempDir::new("round-trip-2");
    let file2 = write_toml(&back, &dir2.0, "scene").unwrap();
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        std::fs::read_to_string(&file2).unwrap()
    );
}

/// `scene` with its meshes' shading normals removed.
fn without_normals(scene: &Scene) -> Scene {
    let mut b = Scene::builder().camera(*scene.camera());
    for (name, m) in scene.materials() {
        b = b.material(name.clone(), *m);
    }
    for o in scene.objects() {
        let shape = match &o.shape {
            Shape::Mesh(m) => Shape::Mesh(Mesh {
                normals: Vec::new(),
                ..m.clone()
            }),
            s => s.clone(),
        };
        let material = scene.materials()[o.material].0.clone();
        b = b.object(ObjectDesc {
            name: o.name.clone(),
            shape,
            material,
            transform: Affine3A::IDENTITY,
            motion: o.motion,
        });
    }
    for l in scene.lights() {
        b = b.light(*l);
    }
    b.background(scene.background())
        .ambient(scene.ambient())
        .build()
        .unwrap()
}

#[test]
fn what_the_format_cannot_hold_is_refused() {
    let dir = TempDir::new("round-trip-refused");
    let mut b = strahl_scene::presets::cornell_box().to_builder();
    let t = b.add_texture("red", strahl_scene::Texture::constant(glam::Vec4::ONE));
    let scene = b
        .material(
            "painted",
            Material::diffuse(Vec3::splat(0.5)).with_diffuse_map(t),
        )
        .build()
        .unwrap();
    let e = write_toml(&scene, &dir.0, "scene").unwrap_err();
    assert!(matches!(e, strahl_io::LoadError::Unsupported { .. }), "{e}");
    assert!(e.to_string().contains("\"painted\" has textures"), "{e}");
    assert!(!dir.0.join("scene.toml").exists());
    let colours = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 2]])
        .with_colors(vec![glam::Vec4::ONE; 3]);
    let scene = strahl_scene::presets::cornell_box()
        .to_builder()
        .object(ObjectDesc::mesh("tinted", colours, "white"))
        .build()
        .unwrap();
    let e = write_toml(&scene, &dir.0, "scene").unwrap_err();
    assert!(
        e.to_string().contains("\"tinted\" has vertex colours"),
        "{e}"
    );
}

#[test]
fn the_cornell_box_round_trips() {
    let dir = TempDir::new("round-trip-box");
    let scene = strahl_scene::presets::cornell_box();
    let file = write_toml(&scene, &dir.0, "box").unwrap();
    assert_eq!(load_toml(&file).unwrap(), scene);
}

#[test]
fn unused_vertices_and_any_vertex_order_survive() {
    let dir = TempDir::new("round-trip-order");
    // Vertex 3 is unused, and the faces use 2 before 1.
    let mesh = Mesh::new(
        vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::splat(9.0), Vec3::ONE],
        vec![[0, 2, 1], [1, 2, 4]],
    );
    let scene = Scene::builder()
        .camera(Camera::new(Vec3::Z * 5.0, Vec3::ZERO, Vec3::Y, 40.0, 8, 8))
        .material("grey", Material::diffuse(Vec3::splat(0.5)))
        .object(ObjectDesc::mesh("tris", mesh.clone(), "grey"))
        .build()
        .unwrap();
    let back = load_toml(write_toml(&scene, &dir.0, "s").unwrap()).unwrap();
    assert_eq!(back, scene);
    assert_eq!(back.objects()[0].shape, Shape::Mesh(mesh));
}

#[test]
fn scale_then_translate() {
    let dir = TempDir::new("transform");
    std::fs::write(
        dir.0.join("tri.obj"),
        "v 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n",
    )
    .unwrap();
    let text = r#"
        [camera]
        position = [0, 0, -5]
        look_at = [0, 0, 0]
        up = [0, 1, 0]
        vertical_fov_degrees = 40
        resolution = [16, 16]
        [material.grey]
        diffuse = [0.5, 0.5, 0.5]
        [[object]]
        name = "tri"
        mesh = "tri.obj"
        material = "grey"
        scale = [2, 3, 4]
        translate = [10, 20, 30]
        motion = [1, 2, 3]
        [[object]]
        name = "ball"
        sphere = { center = [1, 1, 1], radius = 0.5 }
        material = "grey"
        scale = 2
        translate = [1, 0, 0]
    "#;
    let scene = parse_toml(text, dir.0.join("inline.toml")).unwrap();
    let Shape::Mesh(m) = &scene.objects()[0].shape else {
        panic!("not a mesh")
    };
    assert_eq!(
        m.positions,
        vec![
            Vec3::new(12.0, 20.0, 30.0),
            Vec3::new(10.0, 23.0, 30.0),
            Vec3::new(10.0, 20.0, 34.0)
        ]
    );
    assert_eq!(scene.objects()[0].motion, Vec3::new(1.0, 2.0, 3.0));
    let Shape::Sphere(s) = &scene.objects()[1].shape else {
        panic!("not a sphere")
    };
    assert_eq!((s.center, s.radius), (Vec3::new(3.0, 2.0, 2.0), 1.0));
}
