//! The built-in Cornell box against the data files it was copied from and the numbers in
//! their README.

use glam::Vec3;
use strahl_scene::{Shape, presets};

/// The `v` lines of `tests/scenes/cornell-box/NAME.obj`, three per triangle.
fn obj_vertices(name: &str) -> Vec<Vec3> {
    let path = format!(
        "{}/../../tests/scenes/cornell-box/{name}.obj",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let c: Vec<f32> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            Vec3::new(c[0], c[1], c[2])
        })
        .collect()
}

#[test]
fn preset_matches_the_obj_files_bit_for_bit() {
    let scene = presets::cornell_box();
    assert_eq!(scene.objects().len(), 8);
    for object in scene.objects() {
        let Shape::Mesh(mesh) = &object.shape else {
            panic!("{} is not a mesh", object.name)
        };
        let want = obj_vertices(&object.name);
        let got: Vec<Vec3> = (0..mesh.len())
            .flat_map(|f| {
                let t = mesh.triangle(f);
                [t.v0, t.v1, t.v2]
            })
            .collect();
        assert_eq!(got, want, "{}", object.name);
    }
}

/// Triangle counts, areas and materials as the box's README and scene.toml state them. Areas
/// are sums of f32 triangle areas (|cross| / 2, relative error ~ 1e-7 each) against the
/// README's numbers rounded to 0.01 mm²: a relative tolerance of 1e-6 covers both.
#[test]
fn preset_has_the_readme_numbers() {
    let scene = presets::cornell_box();
    let table = [
        ("floor", 2, 308231.04, "white"),
        ("ceiling", 8, 297265.20, "white"),
        ("back_wall", 2, 303376.64, "white"),
        ("left_wall", 2, 306904.51, "red"),
        ("right_wall", 2, 306888.96, "green"),
        ("short_block", 10, 137348.91, "white"),
        ("tall_block", 10, 247030.44, "white"),
        ("light", 2, 13650.00, "light"),
    ];
    for (name, triangles, area, material) in table {
        let o = scene.object(name).unwrap();
        assert_eq!(o.primitive_count(), triangles, "{name}");
        assert!(
            (f64::from(o.area()) - area).abs() <= 1e-6 * area,
            "{name}: {} vs {area}",
            o.area()
        );
        assert_eq!(scene.materials()[o.material].0, material, "{name}");
    }
    assert_eq!(scene.primitive_count(), 38);
    assert_eq!(scene.dropped_triangles(), 0);
    let light = scene.object("light").unwrap();
    assert_eq!(
        scene.material(light.material).emission,
        Vec3::new(17.0, 12.0, 4.0)
    );
    assert_eq!(scene.area_lights(), vec![7]);
    let white = scene.material(scene.object("floor").unwrap().material);
    assert_eq!(white.diffuse, Vec3::new(0.725, 0.71, 0.68));
    let cam = scene.camera();
    assert_eq!(
        (cam.position, cam.look_at, cam.up),
        (
            Vec3::new(278.0, 273.0, -800.0),
            Vec3::new(278.0, 273.0, 0.0),
            Vec3::Y
        )
    );
    assert_eq!(
        (
            cam.vertical_fov_degrees,
            cam.resolution,
            cam.aperture_radius
        ),
        (39.307_648, [256, 256], 0.0)
    );
    let f = scene.features();
    assert!(f.area_lights && !f.transparency && !f.gloss && !f.aperture && !f.motion);
    // The light faces down (its normal points into the room) and the floor up.
    let normal = |name: &str| match &scene.object(name).unwrap().shape {
        Shape::Mesh(m) => m.triangle(0).normal().unwrap(),
        Shape::Sphere(_) => unreachable!(),
    };
    assert!(normal("light").y < -0.999 && normal("floor").y > 0.999);
}
