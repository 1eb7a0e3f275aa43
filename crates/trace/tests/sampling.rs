//! Supersampling patterns compared on an edge-heavy scene against its exact pixel coverage.
//!
//! Sixteen thin emissive bars (L_e = 1, widths 0.5 to 1.5 pixels, sixteen angles) on the plane
//! z = 0 before a black background, seen by a pinhole camera, traced with max depth 0. The
//! image of a planar polygon under the pinhole projection is a polygon in film coordinates, so
//! the box-filtered pixel value — the covered fraction of the pixel — is computed exactly: the
//! bars' corners are projected in f64 and each is clipped against each pixel square
//! (Sutherland–Hodgman), the areas summed (the bars are disjoint).

mod common;

use common::{geometry, quad};
use glam::{DVec2, Vec3};
use strahl_sampling::Pattern;
use strahl_scene::{Camera, Comparison, Image, Material, ObjectDesc, Scene};
use strahl_trace::{Adaptive, Whitted};

const SIZE: u32 = 48;

/// The bars' corners in the world (on z = 0, each facing −z, the camera).
fn bars() -> Vec<[Vec3; 4]> {
    let mut out = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            let k = (4 * i + j) as f32;
            let c = Vec3::new(-1.95 + 1.3 * j as f32, -1.95 + 1.3 * i as f32, 0.0);
            let a = (7.0 + 11.3 * k).to_radians();
            let (u, v) = (
                Vec3::new(a.cos(), a.sin(), 0.0),
                Vec3::new(-a.sin(), a.cos(), 0.0),
            );
            // Pixels are 2 tan 15° · 10 / 48 = 0.112 wide at z = 0.
            let (len, width) = (1.1, 0.056 + 0.0075 * k);
            let p0 = c - u * (len / 2.0) - v * (width / 2.0);
            out.push([p0, p0 + v * width, p0 + v * width + u * len, p0 + u * len]);
        }
    }
    out
}

/// A checkerboard of squares of side 0.3 (2.7 pixels) turned by 17°: its white cells.
fn checker() -> Vec<[Vec3; 4]> {
    let a = 17f32.to_radians();
    let (u, v) = (
        Vec3::new(a.cos(), a.sin(), 0.0) * 0.3,
        Vec3::new(-a.sin(), a.cos(), 0.0) * 0.3,
    );
    let mut out = Vec::new();
    for i in -13i32..13 {
        for j in -13i32..13 {
            if (i + j).rem_euclid(2) == 0 {
                let p0 = u * i as f32 + v * j as f32;
                // Corners in the order p0, p0 + v, p0 + u + v, p0 + u: facing −z.
                out.push([p0, p0 + v, p0 + u + v, p0 + u]);
            }
        }
    }
    out
}

fn scene() -> Scene {
    scene_of(&bars())
}

fn scene_of(polygons: &[[Vec3; 4]]) -> Scene {
    let mut b = Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 0.0, -10.0),
            Vec3::ZERO,
            Vec3::Y,
            30.0,
            SIZE,
            SIZE,
        ))
        .material("lamp", Material::emissive(Vec3::ONE));
    for (i, c) in polygons.iter().enumerate() {
        let m = quad(c[0], c[1] - c[0], c[3] - c[0]);
        let n = m.triangle(0).normal().unwrap();
        assert!(n.z < -0.99, "bar {i} faces the camera");
        b = b.object(ObjectDesc::mesh(format!("bar{i}"), m, "lamp"));
    }
    b.build().unwrap()
}

/// The film position (pixel units) of world point `p`, in f64: the inverse of
/// `Camera::ray`'s map `d = w + sx r + sy u`.
fn project(cam: &Camera, p: Vec3) -> DVec2 {
    let (r, u, w) = cam.frame();
    let q = (p - cam.position).as_dvec3();
    let (r, u, w) = (r.as_dvec3(), u.as_dvec3(), w.as_dvec3());
    let (sx, sy) = (q.dot(r) / q.dot(w), q.dot(u) / q.dot(w));
    let tan = (f64::from(cam.vertical_fov_degrees).to_radians() * 0.5).tan();
    let (wd, ht) = (f64::from(cam.width()), f64::from(cam.height()));
    DVec2::new(
        (sx / (tan * wd / ht) + 1.0) * wd / 2.0,
        (1.0 - sy / tan) * ht / 2.0,
    )
}

/// `poly` clipped to the half-plane where `inside` holds (`cut` gives the crossing point).
fn clip(
    poly: &[DVec2],
    inside: impl Fn(DVec2) -> bool,
    cut: impl Fn(DVec2, DVec2) -> DVec2,
) -> Vec<DVec2> {
    let mut out = Vec::new();
    for (k, &a) in poly.iter().enumerate() {
        let b = poly[(k + 1) % poly.len()];
        match (inside(a), inside(b)) {
            (true, true) => out.push(b),
            (true, false) => out.push(cut(a, b)),
            (false, true) => {
                out.push(cut(a, b));
                out.push(b);
            }
            (false, false) => {}
        }
    }
    out
}

fn area(poly: &[DVec2]) -> f64 {
    let mut s = 0.0;
    for (k, a) in poly.iter().enumerate() {
        let b = poly[(k + 1) % poly.len()];
        s += a.x * b.y - a.y * b.x;
    }
    0.5 * s.abs()
}

/// The exact coverage image.
fn reference(scene: &Scene) -> Image {
    reference_of(scene, &bars())
}

fn reference_of(scene: &Scene, polygons: &[[Vec3; 4]]) -> Image {
    let cam = scene.camera();
    let mut cover = vec![0.0f64; (SIZE * SIZE) as usize];
    for bar in polygons {
        let poly: Vec<DVec2> = bar.iter().map(|&p| project(cam, p)).collect();
        let lo = poly
            .iter()
            .fold(DVec2::INFINITY, |m, p| m.min(*p))
            .floor()
            .max(DVec2::ZERO);
        let hi = poly
            .iter()
            .fold(DVec2::NEG_INFINITY, |m, p| m.max(*p))
            .ceil()
            .min(DVec2::splat(f64::from(SIZE)));
        for y in lo.y as u32..hi.y as u32 {
            for x in lo.x as u32..hi.x as u32 {
                let (x0, y0) = (f64::from(x), f64::from(y));
                let (x1, y1) = (x0 + 1.0, y0 + 1.0);
                let lerp_x =
                    |x: f64| move |a: DVec2, b: DVec2| a + (b - a) * ((x - a.x) / (b.x - a.x));
                let lerp_y =
                    |y: f64| move |a: DVec2, b: DVec2| a + (b - a) * ((y - a.y) / (b.y - a.y));
                let mut p = clip(&poly, |q| q.x >= x0, lerp_x(x0));
                p = clip(&p, |q| q.x <= x1, lerp_x(x1));
                p = clip(&p, |q| q.y >= y0, lerp_y(y0));
                p = clip(&p, |q| q.y <= y1, lerp_y(y1));
                if p.len() >= 3 {
                    cover[(y * SIZE + x) as usize] += area(&p);
                }
            }
        }
    }
    assert!(
        cover.iter().all(|&c| (0.0..=1.0 + 1e-9).contains(&c)),
        "the bars overlap"
    );
    Image::from_pixels(
        SIZE,
        SIZE,
        cover.iter().map(|&c| Vec3::splat(c as f32)).collect(),
    )
}

fn render(scene: &Scene, w: Whitted) -> (Image, u64) {
    let r = w.render(scene, &geometry(scene));
    (r.film.to_image(), r.stats.rays.primary)
}

fn rmse(a: &Image, b: &Image) -> f64 {
    Comparison::new(a, b).unwrap().rmse()
}

fn eye_only(pattern: Pattern, spp: u32, seed: u64) -> Whitted {
    Whitted {
        max_depth: 0,
        samples_per_pixel: spp,
        pattern,
        seed,
        ..Whitted::default()
    }
}

#[test]
fn exact_coverage_reference_agrees_with_random_sampling_variance() {
    let scene = scene();
    let reference = reference(&scene);
    let covered: f64 = reference.pixels().iter().map(|p| f64::from(p.x)).sum();
    // The bars' total projected area, from their world areas (the plane z = 0 is fronto-
    // parallel: film area = world area · (48 / (2 · 10 · tan 15°))²).
    let scale = f64::from(SIZE) / (20.0 * 15f64.to_radians().tan());
    let world: f64 = (0..16).map(|k| 1.1 * (0.056 + 0.0075 * f64::from(k))).sum();
    assert!(
        (covered / (world * scale * scale) - 1.0).abs() < 1e-5,
        "{covered}"
    );
    // With n independent uniform samples, a pixel of coverage c (values 0 or 1) has error
    // variance c (1 − c) / n: E[MSE] = mean c (1 − c) / n, known exactly from the reference.
    let n = 16;
    let expected: f64 = reference
        .pixels()
        .iter()
        .map(|p| f64::from(p.x) * (1.0 - f64::from(p.x)))
        .sum::<f64>()
        / f64::from(SIZE * SIZE)
        / f64::from(n);
    for seed in 0..4 {
        let (img, _) = render(&scene, eye_only(Pattern::Random, n, seed));
        let mse = Comparison::new(&img, &reference).unwrap().mse();
        eprintln!("random, seed {seed}: MSE {mse:.3e}, expected {expected:.3e}");
        // ≈ 400 edge pixels: the MSE's relative standard deviation is about √(2/400) ≈ 7 %,
        // so ±25 % is beyond 3σ.
        assert!(
            (mse / expected - 1.0).abs() < 0.25,
            "seed {seed}: {mse} vs {expected}"
        );
    }
}

/// Jittered and Poisson-disk sampling beat independent random sampling at equal spp.
///
/// Measured (seed 7, RMSE against the exact coverage): bars at 16 spp: random 0.0391, jitter
/// 0.0185, Poisson 0.0201, grid 0.0132; at 64 spp: 0.0193, 0.0075, 0.0078, 0.0042. Checker at
/// 16 spp: 0.0824, 0.0433, 0.0489, 0.0231; at 64 spp: 0.0398, 0.0159, 0.0171, 0.0069. The ratios
/// to random are 0.39–0.59; the RMSE of one render fluctuates by about 4 % (half the MSE's
/// √(2/edge pixels) ≈ 7 %, checked by the test above), so the bound 0.7 holds by > 5σ.
#[test]
fn jitter_and_poisson_beat_random() {
    for (name, polys) in [("bars", bars()), ("checker", checker())] {
        let scene = scene_of(&polys);
        let reference = reference_of(&scene, &polys);
        for spp in [16, 64] {
            let e = |p| rmse(&render(&scene, eye_only(p, spp, 7)).0, &reference);
            let (random, jitter, poisson) = (
                e(Pattern::Random),
                e(Pattern::Jittered),
                e(Pattern::PoissonDisk),
            );
            eprintln!(
                "{name}, {spp} spp: random {random:.4}, jitter {jitter:.4}, poisson {poisson:.4}"
            );
            assert!(
                jitter < 0.7 * random,
                "{name} {spp}: jitter {jitter} vs random {random}"
            );
            assert!(
                poisson < 0.7 * random,
                "{name} {spp}: poisson {poisson} vs random {random}"
            );
        }
    }
}

/// Adaptive supersampling (threshold 0.1, 3 levels) on the checkerboard reaches the error of
/// 64-sample regular supersampling with about half the primary rays. Deterministic (no random
/// numbers in either); measured: adaptive 33.3 rays per pixel, RMSE 6.73·10⁻³; grid 64 spp
/// 6.93·10⁻³; jittered 64 spp 1.59·10⁻². On the thin bars it does not: features narrower than
/// a pixel can fall between the four corners and are never refined (RMSE 0.0200 at 10.3 rays
/// per pixel, 0.0194 at 5 levels and 32.5 rays, against 0.0132 for grid 16 spp).
#[test]
fn adaptive_reaches_uniform_error_with_fewer_rays() {
    let polys = checker();
    let scene = scene_of(&polys);
    let reference = reference_of(&scene, &polys);
    let pixels = u64::from(SIZE * SIZE);
    let (grid, grid_rays) = render(&scene, eye_only(Pattern::Grid, 64, 7));
    let (jitter, _) = render(&scene, eye_only(Pattern::Jittered, 64, 7));
    let w = Whitted {
        adaptive: Some(Adaptive {
            threshold: 0.1,
            max_level: 3,
        }),
        ..eye_only(Pattern::Grid, 1, 7)
    };
    let (adaptive, rays) = render(&scene, w);
    assert_eq!(grid_rays, 64 * pixels);
    let (eg, ej, ea) = (
        rmse(&grid, &reference),
        rmse(&jitter, &reference),
        rmse(&adaptive, &reference),
    );
    let ratio = rays as f64 / grid_rays as f64;
    eprintln!(
        "adaptive: {ea:.3e} with {ratio:.3} of the rays of grid 64 spp ({eg:.3e}); jitter 64 spp {ej:.3e}"
    );
    assert!(ea <= eg, "adaptive {ea} vs grid {eg}");
    assert!(ea <= 0.5 * ej, "adaptive {ea} vs jitter {ej}");
    assert!(ratio < 0.55, "{rays} primary rays");
    // Flat pixels cost exactly their four corners.
    assert!(rays >= 4 * pixels);
}
