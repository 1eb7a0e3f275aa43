//! The benchmark's scenes: the built-in Cornell box, the furnace (loaded from
//! `tests/scenes/furnace/`), a glossy floor under a large light, and a floor under 128 small
//! lights.

use std::path::Path;

use strahl::glam::Vec3;
use strahl::sampling::Pcg32;
use strahl::scene::{Camera, Material, Mesh, ObjectDesc, Scene};

/// The parallelogram `p0, p0 + e0, p0 + e0 + e1, p0 + e1`, normal `e0 × e1`.
pub(crate) fn quad(p0: Vec3, e0: Vec3, e1: Vec3) -> Mesh {
    Mesh::new(
        vec![p0, p0 + e0, p0 + e0 + e1, p0 + e1],
        vec![[0, 1, 2], [0, 2, 3]],
    )
}

pub(crate) fn with_size(scene: &Scene, width: u32, height: u32) -> Scene {
    let camera = scene.camera().with_resolution(width, height);
    scene.clone().with_camera(camera).expect("a valid camera")
}

/// The furnace of `tests/scenes/furnace/scene.toml` (64 × 64).
pub(crate) fn furnace() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/furnace/scene.toml");
    strahl::io::load_scene(&path).expect("the furnace scene")
}

/// A floor with a Phong lobe of exponent `n` (kₛ = 0.7, ρ = 0.05) under a 2 × 2 light 1.5
/// above it, seen at a slant so that the light's reflection crosses the image (96 × 64).
pub(crate) fn glossy(n: f32) -> Scene {
    Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 1.0, -2.5),
            Vec3::new(0.0, 0.0, 0.5),
            Vec3::Y,
            50.0,
            [96, 64],
        ))
        .material(
            "floor",
            Material::diffuse(Vec3::splat(0.05)).with_specular(Vec3::splat(0.7), n),
        )
        .material("lamp", Material::emissive(Vec3::new(3.0, 2.5, 2.0)))
        .object(ObjectDesc::mesh(
            "floor",
            quad(
                Vec3::new(-3.0, 0.0, -3.0),
                Vec3::new(0.0, 0.0, 6.0),
                Vec3::new(6.0, 0.0, 0.0),
            ),
            "floor",
        ))
        .object(ObjectDesc::mesh(
            "lamp",
            quad(
                Vec3::new(-1.0, 1.5, 0.0),
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(0.0, 0.0, 2.0),
            ),
            "lamp",
        ))
        .build()
        .expect("a valid scene")
}

/// A diffuse floor and an occluding slab under `count` small lights facing mostly down, of
/// random sizes, heights, tilts and colours (fixed seed; 128 × 96).
pub(crate) fn many_lights(count: usize) -> Scene {
    let mut rng = Pcg32::new(23, 7);
    let mut r = || rng.next_f32();
    let mut b = Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 6.0, -7.0),
            Vec3::new(0.0, 0.0, 0.5),
            Vec3::Y,
            60.0,
            [128, 96],
        ))
        .material("floor", Material::diffuse(Vec3::new(0.6, 0.5, 0.4)))
        .material("slab", Material::diffuse(Vec3::splat(0.2)))
        .object(ObjectDesc::mesh(
            "floor",
            quad(
                Vec3::new(-6.0, 0.0, -6.0),
                Vec3::new(0.0, 0.0, 12.0),
                Vec3::new(12.0, 0.0, 0.0),
            ),
            "floor",
        ))
        .object(ObjectDesc::mesh(
            "slab",
            quad(
                Vec3::new(-1.0, 0.6, -3.0),
                Vec3::new(0.0, 0.0, 6.0),
                Vec3::new(2.0, 0.0, 0.0),
            ),
            "slab",
        ));
    for i in 0..count {
        let c = Vec3::new(10.0 * r() - 5.0, 1.0 + 2.0 * r(), 10.0 * r() - 5.0);
        let size = 0.1 + 0.4 * r();
        let down = (-Vec3::Y + Vec3::new(r() - 0.5, 0.0, r() - 0.5)).normalize();
        let e0 = down.cross(Vec3::Z).normalize() * size;
        let e1 = e0.cross(down).normalize() * size;
        let name = format!("lamp{i}");
        let le = Vec3::new(0.5 + 4.0 * r(), 0.5 + 4.0 * r(), 0.5 + 4.0 * r());
        b = b
            .material(name.clone(), Material::emissive(le))
            .object(ObjectDesc::mesh(name.clone(), quad(c, e1, e0), name));
    }
    b.build().expect("a valid scene")
}
