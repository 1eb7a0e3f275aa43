//! Shared helpers of the Whitted tests: meshes, scenes, and an f64 model of the camera.
#![allow(dead_code)]

use glam::{DVec3, Vec2, Vec3};
use strahl_geometry::PrimitiveList;
use strahl_scene::{Camera, Material, Mesh, ObjectDesc, Scene};

/// The parallelogram `p0, p0 + e0, p0 + e0 + e1, p0 + e1` as two triangles whose geometric
/// normal is `e0 × e1`.
pub(crate) fn quad(p0: Vec3, e0: Vec3, e1: Vec3) -> Mesh {
    Mesh::new(
        vec![p0, p0 + e0, p0 + e0 + e1, p0 + e1],
        vec![[0, 1, 2], [0, 2, 3]],
    )
}

/// The brute-force geometry of `scene`, in the order the tracer expects.
pub(crate) fn geometry(scene: &Scene) -> PrimitiveList {
    PrimitiveList::new(scene.primitives().0)
}

/// The camera ray through film position `film`, cast by the camera itself (f32), as f64.
pub(crate) fn camera_ray(camera: &Camera, film: Vec2) -> (DVec3, DVec3) {
    let r = camera.ray(film, Vec2::ZERO, 0.0);
    (r.origin.as_dvec3(), r.direction.as_dvec3())
}

/// Where the ray `o + t d` meets the plane `n · x = c` (f64), if in front.
pub(crate) fn hit_plane(o: DVec3, d: DVec3, n: DVec3, c: f64) -> Option<DVec3> {
    let t = (c - n.dot(o)) / n.dot(d);
    (t > 0.0).then(|| o + t * d)
}

/// The diffuse radiance ρ/π · I cos θ / r² at `p` (normal `n`, facing the light) from a point
/// light at `light` of intensity `i`, in f64.
pub(crate) fn lambert(rho: DVec3, i: DVec3, light: DVec3, p: DVec3, n: DVec3) -> DVec3 {
    let to = light - p;
    let r2 = to.length_squared();
    let cos = n.dot(to) / r2.sqrt();
    rho / std::f64::consts::PI * i * cos.max(0.0) / r2
}

/// The largest relative difference per channel, |a − b| / |b| (b ≠ 0).
pub(crate) fn rel_err(a: Vec3, b: DVec3) -> f64 {
    let a = a.as_dvec3();
    (a - b).abs().max_element() / b.abs().max_element()
}

/// The irradiance at `p` (unit normal `n`) from a uniformly emitting planar polygon of
/// radiance `le` with vertices `v` (either winding), fully above the tangent plane of `p`, by
/// Lambert's formula (f64): `E = (L/2) |Σᵢ βᵢ n · (uᵢ × uᵢ₊₁)/|uᵢ × uᵢ₊₁||` with uᵢ the unit
/// vectors from `p` to the vertices and βᵢ = acos(uᵢ · uᵢ₊₁) the angle each edge subtends.
pub(crate) fn polygon_irradiance(le: f64, p: DVec3, n: DVec3, v: &[DVec3]) -> f64 {
    let u: Vec<DVec3> = v.iter().map(|&q| (q - p).normalize()).collect();
    let mut sum = 0.0;
    for i in 0..u.len() {
        let (a, b) = (u[i], u[(i + 1) % u.len()]);
        let c = a.cross(b);
        let len = c.length();
        if len == 0.0 {
            continue;
        }
        sum += a.dot(b).clamp(-1.0, 1.0).acos() * n.dot(c) / len;
    }
    0.5 * le * sum.abs()
}

/// The irradiance at `p` (normal `n`) from an axis-aligned emitting rectangle
/// `[x0, x1] × [z0, z1]` in the plane y = `h` (empty rectangles give 0).
pub(crate) fn rect_irradiance(le: f64, p: DVec3, n: DVec3, r: [f64; 4], h: f64) -> f64 {
    let [x0, x1, z0, z1] = r;
    if x1 <= x0 || z1 <= z0 {
        return 0.0;
    }
    let v = [
        DVec3::new(x0, h, z0),
        DVec3::new(x1, h, z0),
        DVec3::new(x1, h, z1),
        DVec3::new(x0, h, z1),
    ];
    polygon_irradiance(le, p, n, &v)
}

/// The distributed tracer with `spp` random film positions and independent light samples
/// (one per shading point; no stratification across the pixel), `direct` and `seed`: every
/// pixel sample independent, so a film's variance of the mean is valid for z-tests.
pub(crate) fn independent(
    spp: u32,
    seed: u64,
    direct: strahl_trace::DirectLight,
) -> strahl_trace::Distributed {
    strahl_trace::Distributed {
        base: strahl_trace::Whitted {
            samples_per_pixel: spp,
            pattern: strahl_sampling::Pattern::Random,
            seed,
            ..strahl_trace::Whitted::default()
        },
        light_samples: 1,
        stratified: false,
        direct,
    }
}

/// Every material and dimension at once: the box with a glass sphere (Fresnel), a glossy
/// mirror sphere and a Phong block, seen through a thin lens with a moving sphere.
pub(crate) fn busy_box(size: u32) -> Scene {
    let c = strahl_scene::presets::cornell_box();
    let camera = c
        .camera()
        .with_resolution(size, size)
        .with_thin_lens(15.0, 900.0)
        .with_shutter(0.0, 1.0);
    c.to_builder()
        .camera(camera)
        .material(
            "glass",
            Material::default().with_transmission(Vec3::ONE, 1.5),
        )
        .material(
            "glossy",
            Material::default()
                .with_mirror(Vec3::splat(0.8))
                .with_gloss(100.0),
        )
        .material(
            "plastic",
            Material::diffuse(Vec3::new(0.2, 0.3, 0.6)).with_specular(Vec3::splat(0.3), 40.0),
        )
        .object(ObjectDesc::sphere(
            "glass",
            Vec3::new(400.0, 80.0, 150.0),
            80.0,
            "glass",
        ))
        .object(ObjectDesc::sphere(
            "glossy",
            Vec3::new(150.0, 330.0, 300.0),
            60.0,
            "glossy",
        ))
        .object(
            ObjectDesc::sphere("moving", Vec3::new(200.0, 60.0, 100.0), 50.0, "plastic")
                .moving(Vec3::new(40.0, 0.0, 0.0)),
        )
        .build()
        .unwrap()
}

/// A clear glass sphere (η = 1.5, no absorption) of radius 1 at the origin in a uniform
/// environment `l`, seen from 3 units away at `size` × `size`.
pub(crate) fn glass_ball(l: Vec3, size: u32) -> Scene {
    Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 0.0, -3.0),
            Vec3::ZERO,
            Vec3::Y,
            45.0,
            size,
            size,
        ))
        .environment(strahl_scene::Environment::uniform(l))
        .material(
            "glass",
            Material::default().with_transmission(Vec3::ONE, 1.5),
        )
        .object(ObjectDesc::sphere("ball", Vec3::ZERO, 1.0, "glass"))
        .build()
        .unwrap()
}

/// A rayon pool of `n` threads.
pub(crate) fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap()
}
