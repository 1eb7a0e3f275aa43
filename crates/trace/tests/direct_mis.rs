//! Glossy direct light by light samples, BRDF samples and their combination by multiple
//! importance sampling (power heuristic), against a closed form and against each other.
//!
//! Closed form: a Phong floor (ρ = 0, kₛ, exponent n) at the bottom of a box whose five other
//! walls emit L_e = 1 and nothing else: the floor sees emission from every direction, so its
//! radiance toward the eye is L_e times the directional albedo of the normalised lobe,
//!
//! ```text
//! kₛ (n + 2)/(2π) ∫ cosⁿα cos θ dω = kₛ cos τ,
//! ```
//!
//! with τ the angle between the view direction's mirror r and the normal: writing
//! cos θ = cos α cos τ + sin α sin τ cos φ around r, the φ term integrates to 0 and
//! ∫ cosⁿ⁺¹α dω = 2π/(n + 2). (Exact while the lobe stays above the horizon: for τ ≤ 1° the
//! lobe's mass beyond it is below 10⁻¹⁹ for every n here.)

mod common;

use common::{geometry, independent, quad};
use glam::{DVec3, Vec3};
use strahl_scene::{Camera, Material, ObjectDesc, Scene, z_test};
use strahl_trace::{DirectLight, Strategy};

const KS: f32 = 0.5;

/// The unit box with a Phong floor (y = 0) and five emitting walls, seen from (½, 0.9, ½)
/// straight down through a 2° field of view.
fn glossy_box(n: f32) -> Scene {
    let walls = [
        (Vec3::new(0.0, 1.0, 0.0), Vec3::X, Vec3::Z), // ceiling, facing −y
        (Vec3::ZERO, Vec3::Y, Vec3::Z),               // x = 0, facing +x
        (Vec3::X, Vec3::Z, Vec3::Y),                  // x = 1, facing −x
        (Vec3::ZERO, Vec3::X, Vec3::Y),               // z = 0, facing +z
        (Vec3::Z, Vec3::Y, Vec3::X),                  // z = 1, facing −z
    ];
    let mut b = Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.5, 0.9, 0.5),
            Vec3::new(0.5, 0.0, 0.5),
            Vec3::Z,
            2.0,
            8,
            8,
        ))
        .material(
            "floor",
            Material::default().with_specular(Vec3::splat(KS), n),
        )
        .material("lamp", Material::emissive(Vec3::ONE))
        .object(ObjectDesc::mesh(
            "floor",
            quad(Vec3::ZERO, Vec3::Z, Vec3::X),
            "floor",
        ));
    for (i, (p, e0, e1)) in walls.into_iter().enumerate() {
        b = b.object(ObjectDesc::mesh(
            format!("wall{i}"),
            quad(p, e0, e1),
            "lamp",
        ));
    }
    b.build().unwrap()
}

fn tracer(strategy: Strategy, spp: u32, seed: u64) -> strahl_trace::Distributed {
    independent(
        spp,
        seed,
        DirectLight {
            strategy,
            ..DirectLight::default()
        },
    )
}

#[test]
fn glossy_floor_under_a_closed_emitting_box_is_ks_cos_tau() {
    for n in [10.0f32, 100.0, 1000.0] {
        let scene = glossy_box(n);
        let cam = *scene.camera();
        // kₛ cos τ at each pixel centre: the eye ray's angle with the normal (f64).
        let mut truth = 0.0;
        for y in 0..8 {
            for x in 0..8 {
                let r = cam.ray(
                    glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5),
                    glam::Vec2::ZERO,
                    0.0,
                );
                truth += f64::from(KS) * (-r.direction.as_dvec3().normalize()).dot(DVec3::Y) / 64.0;
            }
        }
        for strategy in [Strategy::Light, Strategy::Brdf, Strategy::Mis] {
            let render = tracer(strategy, 256, 3).render(&scene, &geometry(&scene));
            let film = &render.film;
            let (mut mean, mut var) = (0.0, 0.0);
            for y in 0..8 {
                for x in 0..8 {
                    mean += f64::from(film.mean(x, y).x) / 64.0;
                    var += f64::from(film.variance_of_mean(x, y).x) / 4096.0;
                }
            }
            let se = var.sqrt();
            eprintln!(
                "n = {n}, {strategy:?}: {mean:.5} ± {se:.5} vs {truth:.5}; BRDF samples {}, MIS-weighted {}",
                render.stats.drawn.brdf, render.stats.drawn.mis_weighted
            );
            assert_eq!(render.stats.drawn.dropped, 0);
            assert!(
                (mean - truth).abs() <= 4.0 * se + 1e-5,
                "n = {n}, {strategy:?}"
            );
            if strategy == Strategy::Mis && n >= 100.0 {
                // The lobe is narrow against the walls (n Ω ≥ 8π): one light and one BRDF
                // sample per pixel sample, and weights in use.
                assert_eq!(render.stats.drawn.brdf, 64 * 256);
                assert!(render.stats.drawn.mis_weighted > 0);
            }
        }
    }
}

/// A Phong-and-diffuse floor under a large square light (`presets::glossy_floor`, 24 × 16),
/// partly covered: the three strategies are independent estimators of the same image
/// (independent seeds and film positions, so each film's variance of the mean is valid), at
/// 1024 spp (4096 for n = 300). Light samples and MIS pass each other's per-pixel z-test
/// (α = 0.01 over all pixels, Bonferroni). The light samples of the n = 300 lobe are skewed
/// (rare large values where the lobe meets the light), so the z statistic's tails are
/// heavier than the normal's at low counts: one |z| of 4.8 at 256 spp with the first sample
/// streams, and 4.88 at 1024 with the counter-hash streams of 2026-12; at 4096 the
/// central limit theorem holds well enough for the test's α. BRDF samples alone find this light rarely from the far floor (many
/// zeros and a few large values, and their per-pixel variance estimate is unreliable; at
/// 32768 spp they agree with the others to 1–3 % per pixel), so for them the image means are
/// compared, per channel, within 4 standard errors (a sum over 384 independent pixels).
#[test]
fn strategies_agree_under_a_large_light() {
    for (n, spp) in [(10.0f32, 1024), (300.0, 4096)] {
        let scene = {
            let s = strahl_scene::presets::glossy_floor(n);
            let camera = s.camera().with_resolution(24, 16);
            s.with_camera(camera).unwrap()
        };
        let geo = geometry(&scene);
        let render = |s, seed| {
            let f = tracer(s, spp, seed).render(&scene, &geo).film;
            (f.to_image(), f.to_variance_of_mean_image())
        };
        let mean = |img: &strahl_scene::Image| {
            img.pixels().iter().map(|p| p.as_dvec3()).sum::<DVec3>() / img.pixels().len() as f64
        };
        let (mis, mis_var) = render(Strategy::Mis, 10);
        for (strategy, seed) in [(Strategy::Light, 11), (Strategy::Brdf, 12)] {
            let (img, var) = render(strategy, seed);
            let pixels = img.pixels().len() as f64;
            let se = ((mean(&var) + mean(&mis_var)) / pixels).map(f64::sqrt);
            let z = (mean(&img) - mean(&mis)) / se;
            eprintln!("n = {n}: {strategy:?} against Mis: image mean z {z:.2}");
            assert!(z.abs().max_element() < 4.0, "n = {n}, {strategy:?}: z {z}");
            if strategy == Strategy::Light {
                let t = z_test(&img, &var, &mis, Some(&mis_var), 0.01).unwrap();
                eprintln!(
                    "  per pixel: max |z| {:.2} (threshold {:.2})",
                    t.max_abs_z, t.threshold
                );
                assert!(t.passed(), "n = {n}: {t:?}");
            }
        }
    }
}
