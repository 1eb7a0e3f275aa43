//! Built-in scenes.

use glam::Vec3;
use strahl_geometry::Triangle;

use crate::{Camera, Material, Mesh, ObjectDesc, Scene};

#[path = "presets/cornell_box_data.rs"]
mod cornell_box_data;

/// The Cornell box: the geometry and camera published by the Cornell University Program of
/// Computer Graphics, with the RGB reflectances and light radiance of Tungsten's example
/// scene, exactly as in `tests/scenes/cornell-box/` (millimetres, +y up, 38 triangles, a
/// 130 mm × 105 mm light of radiance (17, 12, 4) facing down; see that folder's README).
///
/// The default scene of the examples and the command-line tool, at 256 × 256 pixels.
///
/// ```
/// let scene = strahl_scene::presets::cornell_box();
/// assert_eq!(scene.primitive_count(), 38);
/// assert_eq!(scene.area_lights().len(), 1);
/// ```
#[must_use]
pub fn cornell_box() -> Scene {
    let camera = Camera::new(
        Vec3::new(278.0, 273.0, -800.0),
        Vec3::new(278.0, 273.0, 0.0),
        Vec3::Y,
        39.307_648,
        256,
        256,
    );
    let mut b = Scene::builder()
        .camera(camera)
        .material("white", Material::diffuse(Vec3::new(0.725, 0.71, 0.68)))
        .material("red", Material::diffuse(Vec3::new(0.63, 0.065, 0.05)))
        .material("green", Material::diffuse(Vec3::new(0.14, 0.45, 0.091)))
        .material("light", Material::emissive(Vec3::new(17.0, 12.0, 4.0)));
    for (name, material, tris) in cornell_box_data::OBJECTS {
        let tris: Vec<Triangle> = tris
            .iter()
            .map(|t| Triangle::new(t[0].into(), t[1].into(), t[2].into()))
            .collect();
        b = b.object(ObjectDesc::mesh(
            name,
            Mesh::from_triangles(&tris),
            material,
        ));
    }
    b.build().expect("the built-in Cornell box is valid")
}

/// The Cornell box with its blocks replaced by two spheres of radius 90 mm on the floor: a
/// mirror (reflectance 0.9) at (380, 90, 300), on the image's left, and a glass ball
/// (transmission 0.95, η = 1.5) at (170, 90, 170), on the right — the scene of Whitted's
/// effects and of the combined radiosity + ray tracing pipeline.
///
/// ```
/// let scene = strahl_scene::presets::cornell_box_spheres();
/// assert!(scene.object("mirror").is_some() && scene.object("glass").is_some());
/// assert!(scene.object("tall_block").is_none());
/// ```
#[must_use]
pub fn cornell_box_spheres() -> Scene {
    let ball =
        |name: &str, x: f32, z: f32| ObjectDesc::sphere(name, Vec3::new(x, 90.0, z), 90.0, name);
    cornell_box()
        .to_builder()
        .retain_objects(|o| !o.name.ends_with("_block"))
        .material("mirror", Material::default().with_mirror(Vec3::splat(0.9)))
        .material(
            "glass",
            Material::default().with_transmission(Vec3::splat(0.95), 1.5),
        )
        .object(ball("mirror", 380.0, 300.0))
        .object(ball("glass", 170.0, 170.0))
        .build()
        .expect("the preset is valid")
}

/// The caustic scene: the Cornell box without its blocks and a clear glass sphere (no
/// absorption, η = 1.5; render with Fresnel weighting) of radius 100 resting on the floor at
/// (278, 100, 240), under the light, at 128 × 128. Light through the sphere focuses on the
/// floor around its foot: a caustic. The same as `tests/scenes/cornell-box/scene-caustic.toml`.
///
/// ```
/// let scene = strahl_scene::presets::caustic_box();
/// assert!(scene.object("glass").is_some() && scene.object("short_block").is_none());
/// assert_eq!(scene.camera().width(), 128);
/// ```
#[must_use]
pub fn caustic_box() -> Scene {
    let c = cornell_box();
    let camera = c.camera().with_resolution(128, 128);
    c.to_builder()
        .camera(camera)
        .retain_objects(|o| !o.name.ends_with("_block"))
        .material(
            "glass",
            Material::default().with_transmission(Vec3::ONE, 1.5),
        )
        .object(ObjectDesc::sphere(
            "glass",
            Vec3::new(278.0, 100.0, 240.0),
            100.0,
            "glass",
        ))
        .build()
        .expect("the preset is valid")
}

/// The parallelogram `p0, p0 + e0, p0 + e0 + e1, p0 + e1` as two triangles, normal `e0 × e1`.
fn quad(p0: Vec3, e0: Vec3, e1: Vec3) -> Mesh {
    Mesh::new(
        vec![p0, p0 + e0, p0 + e0 + e1, p0 + e1],
        vec![[0, 1, 2], [0, 2, 3]],
    )
}

/// A floor whose Phong lobe has the exponent `n` (kₛ = 0.7, ρ = 0.05) under a 2 × 2 square
/// light of radiance (3, 2.5, 2) 1.5 above it, seen at a slant so that the light's
/// reflection crosses the image (96 × 64): the scene where light samples, BRDF samples and
/// their combination by multiple importance sampling trade places as n grows.
///
/// ```
/// let scene = strahl_scene::presets::glossy_floor(100.0);
/// assert_eq!(scene.area_lights().len(), 1);
/// assert_eq!(scene.material(scene.object("floor").unwrap().material).shininess, 100.0);
/// ```
#[must_use]
pub fn glossy_floor(n: f32) -> Scene {
    Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 1.0, -2.5),
            Vec3::new(0.0, 0.0, 0.5),
            Vec3::Y,
            50.0,
            96,
            64,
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
        .expect("the preset is valid")
}

/// A diffuse floor (12 × 12) and a slab 0.6 above it (grey on both sides) under `count`
/// small square lights 1 to 3 above the floor: sides 0.1 to 0.5, facing down and tilted up to
/// about 35°, radiances 0.5 to 4.5 per channel, all drawn from a fixed PCG32 stream (128 ×
/// 96). The scene of the many-lights tests and benchmark.
///
/// ```
/// let scene = strahl_scene::presets::many_lights(100);
/// assert_eq!(scene.area_lights().len(), 100);
/// ```
#[must_use]
pub fn many_lights(count: usize) -> Scene {
    let mut rng = strahl_sampling::Pcg32::new(23, 7);
    let mut r = || rng.next_f32();
    let slab = (
        Vec3::new(-1.0, 0.6, -3.0),
        Vec3::new(0.0, 0.0, 6.0),
        Vec3::new(2.0, 0.0, 0.0),
    );
    let mut b = Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 6.0, -7.0),
            Vec3::new(0.0, 0.0, 0.5),
            Vec3::Y,
            60.0,
            128,
            96,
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
            "slab_top",
            quad(slab.0, slab.1, slab.2),
            "slab",
        ))
        .object(ObjectDesc::mesh(
            "slab_bottom",
            quad(slab.0, slab.2, slab.1),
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
        // e1 × e0 = down: the light faces the floor.
        b = b
            .material(name.clone(), Material::emissive(le))
            .object(ObjectDesc::mesh(name.clone(), quad(c, e1, e0), name));
    }
    b.build().expect("the preset is valid")
}
