//! The shared Cornell box loads exactly as its README describes, and equals the built-in
//! preset that was made from the same numbers (which has no shading normals: the files' `vn`
//! are the faces' own normals, read as flat shading normals).

use glam::Vec3;
use strahl_io::load_toml;
use strahl_scene::{ObjectDesc, Scene, Shape, presets};

/// `scene` without its shading normals, after checking that each is its face's normal (the
/// files' flat shading).
fn flat(scene: Scene) -> Scene {
    let mut b = Scene::builder().camera(*scene.camera());
    for (name, m) in scene.materials() {
        b = b.material(name.clone(), *m);
    }
    for o in scene.objects() {
        let Shape::Mesh(m) = &o.shape else {
            panic!("{} is not a mesh", o.name)
        };
        assert_eq!(m.normals.len(), m.positions.len(), "{}", o.name);
        for (f, face) in m.indices.iter().enumerate() {
            let n = m.triangle(f).normal().unwrap();
            for &v in face {
                let d = (m.normals[v as usize] - n).abs().max_element();
                assert!(
                    d < 1e-6,
                    "{}: face {f}: {} vs {n}",
                    o.name,
                    m.normals[v as usize]
                );
            }
        }
        let mut mesh = m.clone();
        mesh.normals.clear();
        let material = scene.materials()[o.material].0.clone();
        b = b.object(ObjectDesc::mesh(o.name.clone(), mesh, material).moving(o.motion));
    }
    for l in scene.lights() {
        b = b.light(*l);
    }
    b.background(scene.background())
        .ambient(scene.ambient())
        .build()
        .unwrap()
}

const SCENE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/scenes/cornell-box/scene.toml"
);
const SCENE_DOF: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/scenes/cornell-box/scene-dof.toml"
);

/// (object, triangles, area in mm²) from the README and the comments of scene.toml.
const OBJECTS: [(&str, usize, f64); 8] = [
    ("floor", 2, 308_231.04),
    ("ceiling", 8, 297_265.20),
    ("back_wall", 2, 303_376.64),
    ("left_wall", 2, 306_904.51),
    ("right_wall", 2, 306_888.96),
    ("short_block", 10, 137_348.91),
    ("tall_block", 10, 247_030.44),
    ("light", 2, 13_650.00),
];

#[test]
fn counts_areas_and_light_match_the_readme() {
    let scene = load_toml(SCENE).unwrap();
    assert_eq!(scene.objects().len(), 8);
    assert_eq!(scene.primitive_count(), 38);
    assert_eq!(scene.dropped_triangles(), 0);
    for (o, (name, triangles, area)) in scene.objects().iter().zip(OBJECTS) {
        assert_eq!(o.name, name);
        assert!(matches!(o.shape, Shape::Mesh(_)));
        assert_eq!(o.primitive_count(), triangles, "{name}");
        // The README's areas are rounded to 0.01 mm² (relative ≤ 4e-8 here); the f32
        // triangle areas carry a relative error of a few ulp (≈ 1e-7): 1e-6 bounds both.
        let got = f64::from(o.area());
        assert!(
            ((got - area) / area).abs() < 1e-6,
            "{name}: area {got} vs {area}"
        );
    }
    let lights = scene.area_lights();
    assert_eq!(lights.len(), 1);
    let light = &scene.objects()[lights[0]];
    assert_eq!(light.name, "light");
    let m = scene.material(light.material);
    assert_eq!(m.emission, Vec3::new(17.0, 12.0, 4.0));
    assert_eq!(m.diffuse, Vec3::ZERO);
    let white = scene
        .materials()
        .iter()
        .find(|(n, _)| n == "white")
        .unwrap();
    assert_eq!(white.1.diffuse, Vec3::new(0.725, 0.71, 0.68));
}

#[test]
fn camera_as_given() {
    let scene = load_toml(SCENE).unwrap();
    let c = scene.camera();
    assert_eq!(c.position, Vec3::new(278.0, 273.0, -800.0));
    assert_eq!(c.look_at, Vec3::new(278.0, 273.0, 0.0));
    assert_eq!(c.up, Vec3::Y);
    assert_eq!(c.vertical_fov_degrees, 39.307_648);
    assert_eq!(c.resolution, [256, 256]);
    assert_eq!(c.aperture_radius, 0.0);
    assert_eq!(c.shutter, [0.0, 0.0]);
    assert!(!c.is_thin_lens());
    assert_eq!(scene.background(), Vec3::ZERO);
    assert_eq!(scene.ambient(), Vec3::ZERO);
}

#[test]
fn equals_the_preset() {
    let scene = load_toml(SCENE).unwrap();
    assert_eq!(flat(scene), presets::cornell_box());
}

#[test]
fn thin_lens_variant() {
    let scene = load_toml(SCENE_DOF).unwrap();
    let c = scene.camera();
    assert_eq!(c.aperture_radius, 20.0);
    assert_eq!(c.focus_distance, 1000.0);
    assert!(scene.features().aperture);
    // Everything else is the pinhole scene's.
    let pinhole = presets::cornell_box();
    assert_eq!(flat(scene.with_camera(*pinhole.camera()).unwrap()), pinhole);
}

#[test]
fn load_scene_dispatches_by_extension() {
    assert_eq!(
        strahl_io::load_scene(SCENE).unwrap(),
        load_toml(SCENE).unwrap()
    );
    // A glTF goes to the glTF loader (here: the file is missing).
    let e = strahl_io::load_scene("model.GLTF").unwrap_err();
    assert!(matches!(e, strahl_io::LoadError::Io { .. }), "{e}");
    let e = strahl_io::load_scene("scene.txt").unwrap_err();
    assert!(matches!(e, strahl_io::LoadError::Unsupported { .. }), "{e}");
    // A directory is named as one, whatever its name ends in.
    let dir = std::env::temp_dir().join(format!("strahl-dir-{}.toml", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let e = strahl_io::load_scene(&dir).unwrap_err();
    std::fs::remove_dir(&dir).unwrap();
    assert!(matches!(e, strahl_io::LoadError::Io { .. }), "{e}");
    assert!(
        e.to_string().contains("a directory, not a scene file"),
        "{e}"
    );
}
