//! The Whitted tracer against closed-form radiance: a Lambertian plane under a point light, a
//! mirror (k_r times what it reflects), and a glass slab at normal incidence (Fresnel).

mod common;

use common::{camera_ray, geometry, hit_plane, lambert, quad, rel_err};
use glam::{DVec3, Vec2, Vec3};
use strahl_scene::{Camera, Light, Material, ObjectDesc, Scene};
use strahl_trace::Whitted;

/// f32 rounding bound for the shading of a computed hit point. The tracer's hit point carries
/// a few ulps of the coordinates (≤ 10 here, so ~10⁻⁶ absolute at r ≥ 1), and the
/// radiance ρ/π · I cos θ / r² = ρ I h / (π r³) multiplies that relative error by 3, plus some
/// ten roundings of 2⁻²⁴ each: a few 10⁻⁶ in all. The measured worst case is printed.
const F32_SHADING: f64 = 1e-5;

fn floor_scene(light: Vec3, intensity: Vec3, rho: Vec3) -> Scene {
    Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 3.0, -5.0),
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::Y,
            40.0,
            64,
            48,
        ))
        .material("floor", Material::diffuse(rho))
        .object(ObjectDesc::mesh(
            "floor",
            quad(
                Vec3::new(-10.0, 0.0, -10.0),
                Vec3::new(0.0, 0.0, 20.0),
                Vec3::new(20.0, 0.0, 0.0),
            ),
            "floor",
        ))
        .light(Light::point(light, intensity))
        .build()
        .unwrap()
}

#[test]
fn diffuse_plane_under_a_point_light_matches_lambert() {
    let (light, intensity, rho) = (
        Vec3::new(1.0, 2.5, 0.5),
        Vec3::new(12.0, 8.0, 5.0),
        Vec3::new(0.6, 0.4, 0.2),
    );
    let scene = floor_scene(light, intensity, rho);
    let geo = geometry(&scene);
    let w = Whitted::default();
    let cam = *scene.camera();
    let (mut checked, mut worst) = (0, 0.0f64);
    for y in (0..cam.height()).step_by(3) {
        for x in (0..cam.width()).step_by(3) {
            // Off-centre positions too: the analytic value holds at any film point.
            let film = Vec2::new(x as f32 + 0.25, y as f32 + 0.75);
            let (o, d) = camera_ray(&cam, film);
            let Some(p) = hit_plane(o, d, DVec3::Y, 0.0) else {
                continue;
            };
            if p.x.abs() > 9.5 || p.z.abs() > 9.5 {
                continue;
            }
            let expected = lambert(
                rho.as_dvec3(),
                intensity.as_dvec3(),
                light.as_dvec3(),
                p,
                DVec3::Y,
            );
            let got = w.radiance(&scene, &geo, film);
            let e = rel_err(got, expected);
            worst = worst.max(e);
            assert!(
                e < F32_SHADING,
                "pixel {film}: {got} vs {expected} (relative error {e:e})"
            );
            checked += 1;
        }
    }
    eprintln!("lambert: {checked} film points, worst relative error {worst:e}");
    assert!(checked > 200, "only {checked} film points hit the plane");
}

#[test]
fn mirror_facing_an_emitter_shows_kr_times_its_radiance() {
    let (le, kr) = (Vec3::new(3.0, 2.0, 1.0), Vec3::new(0.8, 0.5, 0.25));
    let scene = Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 0.0, -4.0),
            Vec3::ZERO,
            Vec3::Y,
            40.0,
            16,
            16,
        ))
        .material("mirror", Material::default().with_mirror(kr))
        .material("lamp", Material::emissive(le))
        // Facing −z, toward the camera.
        .object(ObjectDesc::mesh(
            "mirror",
            quad(
                Vec3::new(-5.0, -5.0, 0.0),
                Vec3::new(0.0, 10.0, 0.0),
                Vec3::new(10.0, 0.0, 0.0),
            ),
            "mirror",
        ))
        // Behind the camera, facing +z, toward the mirror.
        .object(ObjectDesc::mesh(
            "lamp",
            quad(
                Vec3::new(-20.0, -20.0, -8.0),
                Vec3::new(40.0, 0.0, 0.0),
                Vec3::new(0.0, 40.0, 0.0),
            ),
            "lamp",
        ))
        .build()
        .unwrap();
    let render = Whitted::default().render(&scene, &geometry(&scene));
    // The mirror has no local term (ρ = kₛ = 0, no ambient, no emission), the emitter returns
    // L_e alone: L = 0 + k_r · L_e, one f32 product, so equality is exact.
    for y in 0..16 {
        for x in 0..16 {
            assert_eq!(render.film.mean(x, y), kr * le, "pixel ({x}, {y})");
        }
    }
    assert_eq!(render.stats.rays.reflection, 256);
    assert_eq!(render.stats.rays.shadow, 0);
}

#[test]
fn mirror_shows_kr_times_the_lit_plane_it_reflects() {
    let (light, intensity, rho, kr) = (
        Vec3::new(-1.0, 3.0, 0.0),
        Vec3::new(10.0, 10.0, 10.0),
        Vec3::new(0.5, 0.5, 0.5),
        Vec3::new(0.9, 0.6, 0.3),
    );
    let scene = Scene::builder()
        .camera(Camera::new(
            Vec3::new(-3.0, 2.0, -4.0),
            Vec3::new(2.0, 0.5, 0.0),
            Vec3::Y,
            50.0,
            48,
            48,
        ))
        .material("floor", Material::diffuse(rho))
        .material("mirror", Material::default().with_mirror(kr))
        .object(ObjectDesc::mesh(
            "floor",
            quad(
                Vec3::new(-10.0, 0.0, -10.0),
                Vec3::new(0.0, 0.0, 20.0),
                Vec3::new(12.0, 0.0, 0.0),
            ),
            "floor",
        ))
        // The plane x = 2, facing −x.
        .object(ObjectDesc::mesh(
            "mirror",
            quad(
                Vec3::new(2.0, 0.0, -10.0),
                Vec3::new(0.0, 0.0, 20.0),
                Vec3::new(0.0, 5.0, 0.0),
            ),
            "mirror",
        ))
        .light(Light::point(light, intensity))
        .build()
        .unwrap();
    let geo = geometry(&scene);
    let w = Whitted::default();
    let cam = *scene.camera();
    let (mut checked, mut worst) = (0, 0.0f64);
    for y in 0..cam.height() {
        for x in 0..cam.width() {
            let film = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let (o, d) = camera_ray(&cam, film);
            // The eye ray must reach the mirror (inside it, away from its edges) first.
            let Some(m) = hit_plane(o, d, DVec3::X, 2.0) else {
                continue;
            };
            let floor_first =
                hit_plane(o, d, DVec3::Y, 0.0).is_some_and(|f| (f - o).length() < (m - o).length());
            if floor_first || !(0.2..4.8).contains(&m.y) || m.z.abs() > 9.5 {
                continue;
            }
            // The reflected ray leaves the mirror from the origin the tracer documents
            // (`strahl_geometry::offset_ray_origin`: 2⁻¹⁵ of the largest coordinate of the
            // point or the triangle, 10 here, toward the side it goes to), so the model
            // reproduces it; ignoring the offset (3·10⁻⁴) gives relative errors up to
            // 7·10⁻⁵ (measured), above the rounding bound.
            let mag = m.abs().max_element().max(10.0);
            let start = m - DVec3::X * (mag / 32768.0);
            let r = DVec3::new(-d.x, d.y, d.z);
            let Some(p) = hit_plane(start, r, DVec3::Y, 0.0) else {
                continue;
            };
            if p.x < -9.5 || p.x > 1.9 || p.z.abs() > 9.5 {
                continue;
            }
            let expected = kr.as_dvec3()
                * lambert(
                    rho.as_dvec3(),
                    intensity.as_dvec3(),
                    light.as_dvec3(),
                    p,
                    DVec3::Y,
                );
            let got = w.radiance(&scene, &geo, film);
            let e = rel_err(got, expected);
            worst = worst.max(e);
            assert!(
                e < F32_SHADING,
                "pixel ({x}, {y}): {got} vs {expected} (relative error {e:e})"
            );
            checked += 1;
        }
    }
    eprintln!("mirror: {checked} pixels via the mirror, worst relative error {worst:e}");
    assert!(
        checked > 100,
        "only {checked} pixels see the floor in the mirror"
    );
}

/// An emitter of radiance `le` behind a slab of index `ior` (faces z = 0 and z = ½, normals
/// outward), seen head-on by a 1 × 1 camera whose only ray is exactly +z.
fn slab_scene(le: Vec3, ior: f32) -> Scene {
    let glass = Material::default().with_transmission(Vec3::ONE, ior);
    let mut slab = quad(
        Vec3::new(-5.0, -5.0, 0.0),
        Vec3::new(0.0, 10.0, 0.0),
        Vec3::new(10.0, 0.0, 0.0),
    );
    let back = quad(
        Vec3::new(-5.0, -5.0, 0.5),
        Vec3::new(10.0, 0.0, 0.0),
        Vec3::new(0.0, 10.0, 0.0),
    );
    slab.positions.extend(back.positions);
    slab.indices.extend([[4, 5, 6], [4, 6, 7]]);
    Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 0.0, -5.0),
            Vec3::ZERO,
            Vec3::Y,
            30.0,
            1,
            1,
        ))
        .material("glass", glass)
        .material("lamp", Material::emissive(le))
        .object(ObjectDesc::mesh("slab", slab, "glass"))
        .object(ObjectDesc::mesh(
            "lamp",
            quad(
                Vec3::new(-5.0, -5.0, 3.0),
                Vec3::new(0.0, 10.0, 0.0),
                Vec3::new(10.0, 0.0, 0.0),
            ),
            "lamp",
        ))
        .build()
        .unwrap()
}

/// What the tracer computes through the slab: the path with 2k internal reflections ends in a
/// refraction ray at depth 2 + 2k of weight (1 − F)² F²ᵏ; it is traced when 2 + 2k ≤ max_depth
/// and its weight is ≥ min_weight (its ancestors weigh more: (1 − F) Fʲ, j ≤ 2k). Reflections
/// that leave the slab toward the camera see the black background.
fn slab_expected(le: Vec3, ior: f64, max_depth: u32, min_weight: f64) -> DVec3 {
    let f = ((ior - 1.0) / (ior + 1.0)).powi(2);
    let mut sum = 0.0;
    for k in 0..32 {
        let w = (1.0 - f).powi(2) * f.powi(2 * k as i32);
        if 2 + 2 * k <= max_depth && w >= min_weight {
            sum += w;
        }
    }
    le.as_dvec3() * sum
}

#[test]
fn glass_slab_at_normal_incidence_transmits_the_fresnel_fraction() {
    let le = Vec3::new(2.0, 1.0, 0.5);
    for ior in [1.5f32, 2.4] {
        let scene = slab_scene(le, ior);
        let geo = geometry(&scene);
        let centre = Vec2::new(0.5, 0.5);
        let f = ((f64::from(ior) - 1.0) / (f64::from(ior) + 1.0)).powi(2);
        // The default config (max depth 5, min weight 1/255): for η = 1.5, F = 0.04 and the
        // first internal echo weighs (1 − F)² F² = 1.5·10⁻³ < 1/255, so L = L_e (1 − F)².
        let default = Whitted {
            fresnel: true,
            ..Whitted::default()
        };
        let got = default.radiance(&scene, &geo, centre);
        if ior == 1.5 {
            let simple = le.as_dvec3() * (1.0 - f).powi(2);
            assert!(
                rel_err(got, simple) < 1e-6,
                "{got} vs L_e (1 − F)² = {simple}"
            );
        }
        // Every combination of depth and weight, against the series it truncates. Successive
        // terms differ by F² ≥ 1.6·10⁻³ relative, far above the f32 rounding (≤ 10⁻⁶: F and
        // the products are a few roundings of 2⁻²⁴).
        for max_depth in 0..=8 {
            for min_weight in [0.0f32, 1.0 / 255.0, 0.5, 0.95] {
                let w = Whitted {
                    fresnel: true,
                    max_depth,
                    min_weight,
                    ..Whitted::default()
                };
                let got = w.radiance(&scene, &geo, centre);
                let expected = slab_expected(le, f64::from(ior), max_depth, f64::from(min_weight));
                if expected == DVec3::ZERO {
                    assert_eq!(
                        got,
                        Vec3::ZERO,
                        "η {ior}, depth {max_depth}, w {min_weight}"
                    );
                } else {
                    assert!(
                        rel_err(got, expected) < 1e-6,
                        "η {ior}, depth {max_depth}, w {min_weight}: {got} vs {expected}"
                    );
                }
            }
        }
    }
    // Without Fresnel, k_t = 1 passes everything: L = 1 · (1 · L_e), exactly.
    let scene = slab_scene(le, 1.5);
    let got = Whitted::default().radiance(&scene, &geometry(&scene), Vec2::new(0.5, 0.5));
    assert_eq!(got, le);
}
