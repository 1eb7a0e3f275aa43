//! Shading normals: a UV sphere with the exact vertex normals, rendered by Whitted, the
//! distributed tracer and the Phong raster, against the analytic sphere traced by Whitted.
//!
//! The bound, derived from the tessellation. For a sphere of radius R about c, a mesh point
//! `p = Σ bᵢ vᵢ` with `vᵢ = c + R nᵢ` has `p − c = R Σ bᵢ nᵢ`: the interpolated normal is exactly
//! the radial direction through the mesh point. Along a pixel's ray the mesh lies inside the
//! sphere by at most the sagitta `s ≤ R (1 − cos Δ)` (Δ = π/rings bounds a cell's angular
//! circumradius), so the two hits are `δ ≤ s / cos θ_v` apart (θ_v the view angle), the normal
//! turns by at most `δ/R`, the light direction by `δ/r` and `1/r²` by `2δ/r³`. With
//! `k = ρ I/(π r_min²)` the Lambertian radiance `k cos θ_l r_min²/r²` then differs by at most
//!
//! ```text
//! B = k (1 − cos Δ) / cos θ_v · (1 + 3R / r_min)
//! ```
//!
//! a second-order bound (in Δ), checked where `cos θ_v ≥ ½` and the light's cosine is at least
//! 2Δ. Closer to the terminator the geometric face may turn from the light while the shading
//! normal does not: no light passes the geometric surface there, an error of first order
//! (≤ k sin 2Δ, reported in the table). The faceted mesh's error is of first order everywhere
//! for the tracers; the raster, as before, smooths a mesh without normals by area-weighted
//! vertex normals (its "faceted" column is that).
//!
//! Measured (`cargo test --test shading_normals -- --nocapture`): the interior error falls 4×
//! per doubling of the rings (second order) and stays below B by 8× or more.

use std::f32::consts::PI;

use strahl::glam::{Vec2, Vec3};
use strahl::raster::{Pipeline, Shading};
use strahl::sampling::Pattern;
use strahl::scene::{Camera, Image, Light, Material, Mesh, ObjectDesc, Scene};
use strahl::trace::{Distributed, Whitted};

const RHO: f32 = 0.5;
const INTENSITY: f32 = 20.0;
const LIGHT: Vec3 = Vec3::new(2.0, 3.0, -3.0);
const EYE: Vec3 = Vec3::new(0.0, 0.0, -4.0);

/// A UV sphere of radius 1 about the origin: `rings` rings of `2 · rings` segments, with the
/// exact normals (or none).
fn uv_sphere(rings: u32, normals: bool) -> Mesh {
    let segments = 2 * rings;
    let (mut p, mut n, mut idx) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..=rings {
        let theta = PI * j as f32 / rings as f32;
        for i in 0..=segments {
            let phi = 2.0 * PI * i as f32 / segments as f32;
            let d = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            );
            p.push(d);
            n.push(d);
        }
    }
    let at = |i: u32, j: u32| j * (segments + 1) + i;
    for j in 0..rings {
        for i in 0..segments {
            let (a, b, c, d) = (at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
            idx.push([a, d, b]);
            idx.push([b, d, c]);
        }
    }
    let m = Mesh::new(p, idx);
    if normals { m.with_normals(n) } else { m }
}

fn scene(object: ObjectDesc) -> Scene {
    Scene::builder()
        .camera(Camera::new(EYE, Vec3::ZERO, Vec3::Y, 34.0, 96, 96))
        .material("grey", Material::diffuse(Vec3::splat(RHO)))
        .object(object)
        .light(Light::point(LIGHT, Vec3::splat(INTENSITY)))
        .build()
        .unwrap()
}

/// The analytic sphere's hit of the ray through pixel `(x, y)`'s centre: `(cos θ_v, cos θ_l)`.
fn analytic(camera: &Camera, x: u32, y: u32) -> Option<(f32, f32)> {
    let ray = camera.ray(
        Vec2::new(x as f32 + 0.5, y as f32 + 0.5),
        Vec2::splat(0.5),
        0.0,
    );
    let d = ray.direction.normalize();
    let b = ray.origin.dot(d);
    let disc = b * b - (ray.origin.length_squared() - 1.0);
    if disc <= 0.0 {
        return None;
    }
    let p = ray.origin + (-b - disc.sqrt()) * d;
    Some((-p.dot(d), p.dot((LIGHT - p).normalize())))
}

struct Row {
    worst_interior: f32,
    mean_interior: f32,
    worst_terminator: f32,
    bound: f32,
}

/// The differences of `image` from the analytic `reference`, in units of k.
fn compare(image: &Image, reference: &Image, camera: &Camera, rings: u32) -> Row {
    let delta = PI / rings as f32;
    let r_min = LIGHT.length() - 1.0;
    let k = RHO * INTENSITY / (PI * r_min * r_min);
    let (mut worst, mut sum, mut count, mut terminator) = (0.0f32, 0.0f64, 0u32, 0.0f32);
    let mut bound = 0.0f32;
    for y in 0..camera.height() {
        for x in 0..camera.width() {
            let Some((cos_v, cos_l)) = analytic(camera, x, y) else {
                continue;
            };
            if cos_v < 0.5 {
                continue;
            }
            let diff = (image.get(x, y) - reference.get(x, y)).abs().max_element() / k;
            if cos_l >= 2.0 * delta {
                let b = (1.0 - delta.cos()) / cos_v * (1.0 + 3.0 / r_min);
                bound = bound.max(b);
                worst = worst.max(diff);
                assert!(
                    diff <= b,
                    "rings {rings}, pixel ({x}, {y}): {diff} > bound {b}"
                );
                sum += f64::from(diff);
                count += 1;
            } else {
                terminator = terminator.max(diff);
                let b = (2.0 * delta).sin() + (1.0 - delta.cos()) / cos_v * (1.0 + 3.0 / r_min);
                assert!(
                    diff <= b,
                    "rings {rings}, pixel ({x}, {y}) near the terminator: {diff} > {b}"
                );
            }
        }
    }
    Row {
        worst_interior: worst,
        mean_interior: (sum / f64::from(count)) as f32,
        worst_terminator: terminator,
        bound,
    }
}

#[test]
fn smooth_spheres_match_the_analytic_sphere_within_the_tessellation_bound() {
    let sphere = scene(ObjectDesc::sphere("ball", Vec3::ZERO, 1.0, "grey"));
    let camera = *sphere.camera();
    let whitted = Whitted {
        max_depth: 0,
        ..Whitted::default()
    };
    // One sample at each pixel's centre, as the reference's.
    let dist = Distributed {
        base: Whitted {
            samples_per_pixel: 1,
            pattern: Pattern::Grid,
            ..whitted
        },
        ..Distributed::default()
    };
    let raster = Pipeline {
        shading: Shading::Phong,
        ..Pipeline::default()
    };
    let render = |name: &str, s: &Scene| match name {
        "Whitted" => whitted.render(s, &strahl::geometry_of(s)).image(),
        "distributed" => dist.render(s, &strahl::geometry_of(s)).image(),
        _ => raster.render(s).unwrap().image,
    };
    let reference = render("Whitted", &sphere);
    eprintln!(
        "| rings | renderer | worst / k (interior) | mean / k | bound B / k | worst / k near the terminator | faceted worst / k |"
    );
    eprintln!("| ---: | --- | ---: | ---: | ---: | ---: | ---: |");
    for rings in [16, 32, 64, 128] {
        let smooth = scene(ObjectDesc::mesh("ball", uv_sphere(rings, true), "grey"));
        let faceted = scene(ObjectDesc::mesh("ball", uv_sphere(rings, false), "grey"));
        for name in ["Whitted", "distributed", "Phong raster"] {
            let row = compare(&render(name, &smooth), &reference, &camera, rings);
            let flat = facet_worst(&render(name, &faceted), &reference, &camera);
            eprintln!(
                "| {rings} | {name} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.2e} |",
                row.worst_interior, row.mean_interior, row.bound, row.worst_terminator, flat
            );
            // Faceted stays faceted: first order, far above the smooth mesh's error.
            if name != "Phong raster" {
                assert!(flat > 4.0 * row.worst_interior, "{name}, rings {rings}");
            }
        }
    }
}

/// The faceted mesh's worst difference (units of k) over the same interior pixels.
fn facet_worst(image: &Image, reference: &Image, camera: &Camera) -> f32 {
    let r_min = LIGHT.length() - 1.0;
    let k = RHO * INTENSITY / (PI * r_min * r_min);
    let mut worst = 0.0f32;
    for y in 0..camera.height() {
        for x in 0..camera.width() {
            if let Some((cos_v, cos_l)) = analytic(camera, x, y) {
                if cos_v >= 0.5 && cos_l >= 0.4 {
                    worst =
                        worst.max((image.get(x, y) - reference.get(x, y)).abs().max_element() / k);
                }
            }
        }
    }
    worst
}
