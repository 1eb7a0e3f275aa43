//! Glossy reflection against the cosⁿ lobe's closed form. A glossy mirror (k_r, gloss n)
//! reflects one ray per hit into the lobe of density (n + 1)/(2π) cosⁿθ around the ideal
//! reflection; an emissive sphere centred on the ideal direction subtends a cone of half-angle
//! θ₀ (sin θ₀ = r / distance), which holds the lobe's share
//!
//! ```text
//! ∫₀^θ₀ (n + 1) cosⁿθ sin θ dθ = 1 − cos^{n+1} θ₀
//! ```
//!
//! so the mirror's expected radiance is k_r L_e (1 − cos^{n+1} θ₀), and each sample is k_r L_e
//! times a Bernoulli variable with that mean. Several (n, θ₀) pin down the lobe's radial
//! distribution (its spread); the cone being centred on the ideal direction checks its mean.

mod common;

use common::{geometry, quad};
use glam::Vec3;
use strahl_sampling::Pattern;
use strahl_scene::{Camera, Material, ObjectDesc, Scene};
use strahl_trace::{Distributed, Whitted};

const KR: [f32; 3] = [0.9, 0.6, 0.3];
const LE: f32 = 2.0;

/// The mirror y = 0 seen at 45° from (0, 2, −2) through a very narrow field of view (so every
/// pixel sees the origin to within 0.003 units, and the cone's axis stays within 10⁻³ rad of
/// the ideal direction: a second-order change of the share, < 10⁻⁴), and the emissive sphere
/// on the ideal reflection at distance 3√2 with half-angle `theta0`.
fn scene(gloss: f32, theta0: f64) -> Scene {
    let dist = 3.0 * std::f64::consts::SQRT_2;
    let radius = (dist * theta0.sin()) as f32;
    Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 2.0, -2.0),
            Vec3::ZERO,
            Vec3::Y,
            0.05,
            4,
            4,
        ))
        .material(
            "mirror",
            Material::default()
                .with_mirror(Vec3::from(KR))
                .with_gloss(gloss),
        )
        .material("lamp", Material::emissive(Vec3::splat(LE)))
        .object(ObjectDesc::mesh(
            "mirror",
            quad(
                Vec3::new(-10.0, 0.0, -10.0),
                Vec3::new(0.0, 0.0, 20.0),
                Vec3::new(20.0, 0.0, 0.0),
            ),
            "mirror",
        ))
        .object(ObjectDesc::sphere(
            "lamp",
            Vec3::new(0.0, 3.0, 3.0),
            radius,
            "lamp",
        ))
        .build()
        .unwrap()
}

#[test]
fn glossy_mirror_reflects_the_lobe_share_of_a_cone() {
    let spp = 2048u32;
    // (n, lobe share inside the cone): θ₀ = acos((1 − share)^{1/(n+1)}).
    for (n, share) in [(10.0f64, 0.5f64), (20.0, 0.9), (20.0, 0.25), (200.0, 0.5)] {
        let theta0 = (1.0 - share).powf(1.0 / (n + 1.0)).acos();
        assert!(
            theta0 < 40f64.to_radians(),
            "the cone stays above the mirror"
        );
        let scene = scene(n as f32, theta0);
        let d = Distributed {
            base: Whitted {
                samples_per_pixel: spp,
                pattern: Pattern::Jittered,
                seed: 31,
                ..Whitted::default()
            },
            light_samples: 1,
            stratified: false,
            ..Distributed::default()
        };
        let r = d.render(&scene, &geometry(&scene));
        let samples = 16 * u64::from(spp);
        // One lobe direction per eye ray (the sphere reflects nothing); no light sampling (the
        // mirror has no local model), no lens, no time.
        assert_eq!(r.stats.drawn.gloss, samples);
        assert_eq!(
            (r.stats.drawn.light, r.stats.drawn.lens, r.stats.drawn.time),
            (0, 0, 0)
        );
        let mean = r.film.to_image().mean().as_dvec3();
        for c in 0..3 {
            let scale = f64::from(KR[c] * LE);
            let expected = scale * share;
            // The exact variance of the mean of `samples` Bernoulli draws.
            let se = scale * (share * (1.0 - share) / samples as f64).sqrt();
            let z = (mean[c] - expected) / se;
            eprintln!(
                "gloss n = {n}, θ₀ = {:.2}°, channel {c}: {:.5} vs k_r L_e (1 − cos^(n+1) θ₀) = {expected:.5} (z = {z:.2})",
                theta0.to_degrees(),
                mean[c]
            );
            assert!(z.abs() < 4.0, "n = {n}, share {share}: z = {z}");
        }
    }
}

#[test]
fn ideal_mirror_draws_no_lobe_directions() {
    // gloss = 0: the ideal reflection, which lies on the sphere's axis: k_r L_e exactly.
    let scene = scene(0.0, 0.1);
    let d = Distributed {
        base: Whitted {
            samples_per_pixel: 4,
            pattern: Pattern::Jittered,
            ..Whitted::default()
        },
        light_samples: 1,
        stratified: false,
        ..Distributed::default()
    };
    let r = d.render(&scene, &geometry(&scene));
    assert_eq!(r.stats.drawn.gloss, 0);
    let expected = Vec3::from(KR) * LE;
    for y in 0..4 {
        for x in 0..4 {
            assert!((r.film.mean(x, y) - expected).abs().max_element() < 1e-5);
        }
    }
}
