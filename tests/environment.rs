//! The environment light: a furnace (a diffuse sphere under a uniform environment is L·ρ
//! everywhere) and a sphere under an environment image against an independent quadrature of
//! the image against the cosine, per pixel within 4 σ.

use std::f64::consts::PI;

use strahl::glam::{DVec3, Vec2, Vec3, Vec4};
use strahl::raster::{Pipeline, Shading};
use strahl::sampling::Pattern;
use strahl::scene::{Camera, Environment, Filter, Material, ObjectDesc, Scene, Texture};
use strahl::trace::{Distributed, Whitted};

const RHO: f32 = 0.5;

fn sphere_under(env: Environment, size: u32) -> Scene {
    Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 0.0, -4.0),
            Vec3::ZERO,
            Vec3::Y,
            34.0,
            size,
            size,
        ))
        .material("grey", Material::diffuse(Vec3::splat(RHO)))
        .object(ObjectDesc::sphere("ball", Vec3::ZERO, 1.0, "grey"))
        .environment(env)
        .build()
        .unwrap()
}

/// The unit normal where the ray through film point `film` meets the unit sphere.
fn normal(camera: &Camera, film: Vec2) -> Option<DVec3> {
    let ray = camera.ray(film, Vec2::splat(0.5), 0.0);
    let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3().normalize());
    let b = o.dot(d);
    let disc = b * b - (o.length_squared() - 1.0);
    (disc > 0.0).then(|| o + (-b - disc.sqrt()) * d)
}

/// Every pixel of the sphere is ρ L and every other one L, for the distributed tracer (BRDF
/// samples of the cosine lobe are exact for an unoccluded Lambertian point: f L cos / p = ρ L),
/// and Whitted and the raster (whose E(n)/π is exact for a uniform environment).
#[test]
fn furnace_a_diffuse_sphere_under_a_uniform_environment_is_l_rho() {
    let l = Vec3::new(1.0, 0.5, 0.25);
    let scene = sphere_under(Environment::uniform(l), 48);
    let geometry = strahl::geometry_of(&scene);
    let images = [
        (
            "distributed",
            Distributed::default().render(&scene, &geometry).image(),
        ),
        (
            "Whitted",
            Whitted::default().render(&scene, &geometry).image(),
        ),
        (
            "Phong raster",
            Pipeline {
                shading: Shading::Phong,
                ..Pipeline::default()
            }
            .render(&scene)
            .unwrap()
            .image,
        ),
    ];
    for (name, image) in images {
        for y in 0..48 {
            for x in 0..48 {
                let v = image.get(x, y);
                // Pixels wholly on or off the sphere (the distributed tracer spreads samples
                // over the pixel, so an edge pixel mixes the two).
                let corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)].map(|(a, b)| {
                    normal(scene.camera(), Vec2::new(x as f32 + a, y as f32 + b)).is_some()
                });
                let expected = match corners {
                    [true, true, true, true] => l * RHO,
                    [false, false, false, false] => l,
                    _ => continue,
                };
                let err = ((v - expected) / expected).abs().max_element();
                assert!(
                    err < 2e-5,
                    "{name}, pixel ({x}, {y}): {v} against {expected}"
                );
            }
        }
    }
}

/// A 16 × 8 environment: a smooth sky gradient and a bright 2 × 2 "sun".
fn sky() -> Texture {
    let texels = (0..16 * 8)
        .map(|k| {
            let (i, j) = (k % 16, k / 16);
            let sun = if (5..7).contains(&i) && (2..4).contains(&j) {
                6.0
            } else {
                0.0
            };
            let t = j as f32 / 8.0;
            Vec4::new(
                0.3 + sun + 0.2 * t,
                0.5 + sun,
                1.0 - 0.8 * t + sun * 0.8,
                1.0,
            )
        })
        .collect();
    Texture::new(16, 8, texels)
        .unwrap()
        .with_filter(Filter::Nearest)
}

/// E(n) of the nearest-filtered image, by quadrature independent of the renderer's sampling:
/// each texel's `∫ max(0, n · ω) dω` over 8 × 8 sub-cells (midpoint rule in u and in cos θ,
/// exact in solid angle per sub-cell).
fn irradiance(tex: &Texture, n: DVec3) -> DVec3 {
    let (w, h) = (16, 8);
    let mut e = DVec3::ZERO;
    for j in 0..h {
        for i in 0..w {
            let l = tex.texel(0, i, j).truncate().as_dvec3();
            let mut c = 0.0;
            for b in 0..8 {
                let (v0, v1) = (
                    (j as f64 + b as f64 / 8.0) / h as f64,
                    (j as f64 + (b + 1) as f64 / 8.0) / h as f64,
                );
                let (z0, z1) = ((PI * v0).cos(), (PI * v1).cos());
                let cos_theta = 0.5 * (z0 + z1);
                let sin_theta = (1.0 - cos_theta * cos_theta).sqrt();
                for a in 0..8 {
                    let u = (i as f64 + (a as f64 + 0.5) / 8.0) / w as f64;
                    let phi = 2.0 * PI * u;
                    let d = DVec3::new(sin_theta * phi.sin(), cos_theta, -sin_theta * phi.cos());
                    c += n.dot(d).max(0.0) * (2.0 * PI / (w as f64 * 8.0)) * (z0 - z1);
                }
            }
            e += l * c;
        }
    }
    e
}

#[test]
fn a_sphere_under_an_environment_image_matches_the_quadrature_within_4_sigma() {
    let size = 24;
    let scene = sphere_under(Environment::map(sky(), Vec3::ONE), size);
    let camera = *scene.camera();
    // Independent samples (no stratification across the pixel), at the 8 × 8 grid positions
    // of each pixel, so the expectation is the mean over those positions and the film's
    // variance of the mean is the estimator's.
    let dist = Distributed {
        base: Whitted {
            samples_per_pixel: 64,
            pattern: Pattern::Grid,
            max_depth: 0,
            ..Whitted::default()
        },
        stratified: false,
        ..Distributed::default()
    };
    let render = dist.render(&scene, &strahl::geometry_of(&scene));
    let tex = sky();
    let (mut worst, mut sum_z, mut count) = (0.0f64, 0.0f64, 0);
    for y in 0..size {
        for x in 0..size {
            let films: Vec<Vec2> = (0..64)
                .map(|k| {
                    Vec2::new(
                        x as f32 + ((k % 8) as f32 + 0.5) / 8.0,
                        y as f32 + ((k / 8) as f32 + 0.5) / 8.0,
                    )
                })
                .collect();
            let normals: Vec<DVec3> = films.iter().filter_map(|&f| normal(&camera, f)).collect();
            if normals.len() < 64 {
                continue;
            }
            let expected = normals.iter().map(|&n| irradiance(&tex, n)).sum::<DVec3>() / 64.0
                * (f64::from(RHO) / PI);
            let mean = render.film.mean(x, y).as_dvec3();
            let sigma = render
                .film
                .variance_of_mean(x, y)
                .as_dvec3()
                .max(DVec3::splat(1e-30))
                .powf(0.5);
            let z = ((mean - expected) / sigma).abs();
            worst = worst.max(z.max_element());
            sum_z += z.x + z.y + z.z;
            count += 3;
        }
    }
    eprintln!(
        "environment image: {} pixel channels, mean |z| {:.3}, worst |z| {worst:.2}",
        count,
        sum_z / f64::from(count)
    );
    assert!(count > 600, "{count}");
    assert!(worst < 4.0, "worst |z| = {worst}");
    // The z values are those of a real estimate (mean |z| of a normal variable is 0.80).
    assert!(
        (0.4..1.2).contains(&(sum_z / f64::from(count))),
        "mean |z| {}",
        sum_z / f64::from(count)
    );
}
