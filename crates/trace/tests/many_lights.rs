//! Many lights: a diffuse floor under 128 small emitting squares of different sizes,
//! heights, orientations and colours, with an occluding slab (`presets::many_lights`).
//! Choosing one emitter per light sample (through the light tree, or by power) keeps the
//! shadow rays per shading point at
//! `light_samples`, where sampling every emitter costs 128 of them, and both are unbiased
//! against sampling every emitter (independent seeds and film positions, so the films'
//! variances of the mean are valid). The tree passes the per-pixel z-test (α = 0.01 over all
//! pixels, Bonferroni). Choosing by power alone ignores where the point is: the light next to
//! it is picked about once in 128 samples, so its pixels' estimates are too skewed even at
//! 512 spp for a per-pixel test (|z| up to 6 from underestimated variances), and it is tested
//! on the image mean, per channel within 4 standard errors (a sum over 192 independent
//! pixels). (At 128 spp the tree's estimates are still skewed enough for one |z| of 4.8; at
//! 512 its largest is 2.9, at 1024 3.3.)

mod common;

use common::independent;
use strahl_bvh::Accelerator;
use strahl_scene::{Scene, z_test};
use strahl_trace::{DirectLight, LightSelection};

const LIGHTS: usize = 128;

/// The preset's 128 lights, at 16 × 12.
fn scene() -> Scene {
    let s = strahl_scene::presets::many_lights(LIGHTS);
    let camera = s.camera().with_resolution(16, 12);
    s.with_camera(camera).unwrap()
}

fn tracer(selection: LightSelection, seed: u64) -> strahl_trace::Distributed {
    independent(
        512,
        seed,
        DirectLight {
            selection,
            ..DirectLight::default()
        },
    )
}

#[test]
fn one_emitter_per_sample_costs_one_shadow_ray_and_is_unbiased() {
    let scene = scene();
    assert_eq!(scene.area_lights().len(), LIGHTS);
    let (primitives, _, motion) = scene.primitives();
    let geometry = Accelerator::with_motion(primitives, &motion);
    let all = tracer(LightSelection::All, 1).render(&scene, &geometry);
    let (all_img, all_var) = (all.film.to_image(), all.film.to_variance_of_mean_image());
    eprintln!(
        "all: {} shadow rays for {} pixel samples ({:.1} s)",
        all.stats.rays.shadow, all.stats.samples, all.stats.wall_seconds
    );
    assert!(
        all.stats.rays.shadow > 20 * all.stats.samples,
        "every emitter that can light a point is sampled"
    );
    for (selection, seed) in [(LightSelection::Tree, 2), (LightSelection::Power, 3)] {
        let r = tracer(selection, seed).render(&scene, &geometry);
        let s = r.stats;
        eprintln!(
            "{selection:?}: {} shadow rays for {} pixel samples ({} found no light; {:.2} s)",
            s.rays.shadow, s.samples, s.drawn.no_light, s.wall_seconds
        );
        // One light sample per eye-ray hit on a diffuse surface (no BRDF samples), at most
        // one shadow ray each.
        assert!(
            s.rays.shadow <= s.drawn.light && s.drawn.light <= s.samples,
            "{selection:?}"
        );
        assert_eq!(s.drawn.brdf, 0);
        let (img, var) = (r.film.to_image(), r.film.to_variance_of_mean_image());
        let mean = |i: &strahl_scene::Image| {
            i.pixels().iter().map(|p| p.as_dvec3()).sum::<glam::DVec3>() / i.pixels().len() as f64
        };
        let n = img.pixels().len() as f64;
        let z_mean =
            (mean(&img) - mean(&all_img)) / ((mean(&var) + mean(&all_var)) / n).map(f64::sqrt);
        let z = z_test(&img, &var, &all_img, Some(&all_var), 0.01).unwrap();
        eprintln!(
            "{selection:?} against all: image mean z {z_mean:.2}; per pixel max |z| {:.2} (threshold {:.2})",
            z.max_abs_z, z.threshold
        );
        assert!(z_mean.abs().max_element() < 4.0, "{selection:?}: {z_mean}");
        if selection == LightSelection::Tree {
            assert!(z.passed(), "{selection:?}: {z:?}");
        }
    }
}
