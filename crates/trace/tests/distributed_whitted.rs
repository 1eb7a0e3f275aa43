//! Nothing is drawn that a scene does not need: on a scene without area lights, gloss,
//! aperture or motion, the distributed tracer is the Whitted tracer, bit for bit, with no
//! random samples drawn.

mod common;

use common::geometry;
use glam::Vec3;
use strahl_sampling::Pattern;
use strahl_scene::{Light, Material, ObjectDesc, Scene};
use strahl_trace::{Adaptive, Distributed, SampleCounts, Whitted};

/// The Cornell box with its area light replaced by a point light below the ceiling, and an
/// ideal mirror ball, an ideal glass ball (reflection and refraction rays, no gloss) and a
/// diffuse ball with gloss exponent `matte_gloss` (which has nothing to spread).
fn point_lit_cornell(size: u32, matte_gloss: f32) -> Scene {
    let scene = strahl_scene::presets::cornell_box();
    let camera = scene.camera().with_resolution(size, size);
    scene
        .to_builder()
        .camera(camera)
        .retain_objects(|o| o.name != "light")
        .light(Light::point(
            Vec3::new(278.0, 540.0, 280.0),
            Vec3::new(3.0e5, 2.5e5, 2.0e5),
        ))
        .material("mirror", Material::default().with_mirror(Vec3::splat(0.8)))
        .material(
            "glass",
            Material::default().with_transmission(Vec3::splat(0.9), 1.5),
        )
        .object(ObjectDesc::sphere(
            "mirror_ball",
            Vec3::new(380.0, 250.0, 150.0),
            70.0,
            "mirror",
        ))
        .object(ObjectDesc::sphere(
            "glass_ball",
            Vec3::new(180.0, 250.0, 150.0),
            70.0,
            "glass",
        ))
        .material(
            "matte",
            Material::diffuse(Vec3::splat(0.5)).with_gloss(matte_gloss),
        )
        .object(ObjectDesc::sphere(
            "matte_ball",
            Vec3::new(280.0, 80.0, 350.0),
            60.0,
            "matte",
        ))
        .build()
        .unwrap()
}

#[test]
fn without_distributed_features_distributed_is_whitted_bit_for_bit() {
    let scene = point_lit_cornell(48, 0.0);
    let f = scene.features();
    assert!(!f.area_lights && !f.gloss && !f.aperture && !f.motion && f.transparency);
    let geo = geometry(&scene);
    for (pattern, adaptive, fresnel) in [
        (Pattern::Jittered, None, false),
        (Pattern::PoissonDisk, None, true),
        (Pattern::Grid, Some(Adaptive::default()), false),
    ] {
        let w = Whitted {
            samples_per_pixel: 4,
            pattern,
            adaptive,
            fresnel,
            seed: 17,
            ..Whitted::default()
        };
        let a = w.render(&scene, &geo);
        for light_samples in [1, 4] {
            let b = Distributed {
                base: w,
                light_samples,
                stratified: false,
                ..Distributed::default()
            }
            .render(&scene, &geo);
            assert_eq!(
                b.film, a.film,
                "{pattern:?} {adaptive:?} K = {light_samples}"
            );
            assert_eq!(b.stats.rays, a.stats.rays);
            assert_eq!(b.stats.stops, a.stats.stops);
            assert_eq!(b.stats.samples, a.stats.samples);
            assert_eq!(b.stats.drawn, SampleCounts::default());
        }
        assert!(a.stats.rays.reflection > 0 && a.stats.rays.refraction > 0);
    }
}

#[test]
fn gloss_without_a_mirror_or_glass_draws_nothing() {
    // A gloss exponent on a purely diffuse material spreads nothing: still Whitted.
    let scene = point_lit_cornell(24, 50.0);
    assert!(!scene.features().gloss);
    let geo = geometry(&scene);
    let w = Whitted::default();
    let a = w.render(&scene, &geo);
    let b = Distributed {
        base: w,
        light_samples: 2,
        stratified: false,
        ..Distributed::default()
    }
    .render(&scene, &geo);
    assert_eq!(b.film, a.film);
    assert_eq!(b.stats.drawn, SampleCounts::default());
}
