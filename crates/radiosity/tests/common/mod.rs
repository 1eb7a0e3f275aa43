//! Scenes of the radiosity tests, built from closed-form configurations.
#![allow(dead_code)]

use glam::Vec3;
use strahl_scene::{Camera, Material, Mesh, ObjectDesc, Scene, SceneBuilder};

/// The quad `(a, b, c, d)` as the triangles `(a, b, c)`, `(a, c, d)`: it faces
/// `(b − a) × (c − a)`.
pub(crate) fn quad(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Mesh {
    Mesh::new(vec![a, b, c, d], vec![[0, 1, 2], [0, 2, 3]])
}

/// A regular `n`-gon of area πr² (radius scaled by √(2π / (n sin(2π/n)))) in the plane z =
/// `z`, as a fan, facing +z when `up`, else −z.
pub(crate) fn disk(r: f32, z: f32, n: u32, up: bool) -> Mesh {
    let n_f = n as f32;
    let scale =
        (2.0 * std::f32::consts::PI / (n_f * (2.0 * std::f32::consts::PI / n_f).sin())).sqrt();
    let mut positions = vec![Vec3::new(0.0, 0.0, z)];
    for k in 0..n {
        let a = 2.0 * std::f32::consts::PI * k as f32 / n_f;
        positions.push(Vec3::new(r * scale * a.cos(), r * scale * a.sin(), z));
    }
    let indices = (0..n)
        .map(|k| {
            let (b, c) = (1 + k, 1 + (k + 1) % n);
            if up { [0, b, c] } else { [0, c, b] }
        })
        .collect();
    Mesh::new(positions, indices)
}

pub(crate) fn builder() -> SceneBuilder {
    Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.5, 0.5, 5.0),
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::Y,
            40.0,
            16,
            16,
        ))
        .material("grey", Material::diffuse(Vec3::splat(0.5)))
}

/// Two objects "a" and "b".
pub(crate) fn pair(a: Mesh, b: Mesh) -> Scene {
    builder()
        .object(ObjectDesc::mesh("a", a, "grey"))
        .object(ObjectDesc::mesh("b", b, "grey"))
        .build()
        .expect("valid")
}

/// Parallel unit squares at distance 1 facing each other (Howell C-11).
pub(crate) fn parallel_squares() -> Scene {
    let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    pair(
        quad(v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)),
        quad(v(0., 0., 1.), v(0., 1., 1.), v(1., 1., 1.), v(1., 0., 1.)),
    )
}

/// A unit floor (+z) and a unit wall (+y) sharing the edge along x (Howell C-14).
pub(crate) fn perpendicular_squares() -> Scene {
    let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    pair(
        quad(v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)),
        quad(v(0., 0., 0.), v(0., 0., 1.), v(1., 0., 1.), v(1., 0., 0.)),
    )
}

/// The inside of the unit cube: six faces facing inward, with `material` ("grey" or another
/// registered by the caller's builder).
pub(crate) fn cube(b: SceneBuilder, material: &str) -> Scene {
    let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    let faces = [
        (
            "bottom",
            quad(v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)),
        ),
        (
            "top",
            quad(v(0., 0., 1.), v(0., 1., 1.), v(1., 1., 1.), v(1., 0., 1.)),
        ),
        (
            "front",
            quad(v(0., 0., 0.), v(0., 0., 1.), v(1., 0., 1.), v(1., 0., 0.)),
        ),
        (
            "back",
            quad(v(0., 1., 0.), v(1., 1., 0.), v(1., 1., 1.), v(0., 1., 1.)),
        ),
        (
            "left",
            quad(v(0., 0., 0.), v(0., 1., 0.), v(0., 1., 1.), v(0., 0., 1.)),
        ),
        (
            "right",
            quad(v(1., 0., 0.), v(1., 0., 1.), v(1., 1., 1.), v(1., 1., 0.)),
        ),
    ];
    let mut b = b;
    for (name, m) in faces {
        b = b.object(ObjectDesc::mesh(name, m, material));
    }
    b.build().expect("valid cube")
}
