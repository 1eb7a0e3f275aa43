//! Many lights: a diffuse floor under 128 small emitting squares of different sizes,
//! heights, orientations and colours, with an occluding slab. Choosing one emitter per light
//! sample (through the light tree, or by power) keeps the shadow rays per shading point at
//! `light_samples`, where sampling every emitter costs 128 of them, and both are unbiased
//! against sampling every emitter (independent seeds and film positions, so the films'
//! variances of the mean are valid). The tree passes the per-pixel z-test (α = 0.01 over all
//! pixels, Bonferroni). Choosing by power alone ignores where the point is: the light next to
//! it is picked about once in 128 samples, so its pixels' estimates are too skewed at 128 spp
//! for a per-pixel test (|z| up to 12 from underestimated variances), and it is tested on the
//! image mean, per channel within 4 standard errors (a sum over 192 independent pixels).

mod common;

use common::quad;
use glam::Vec3;
use strahl_bvh::Accelerator;
use strahl_sampling::{Pattern, Pcg32};
use strahl_scene::{Camera, Material, ObjectDesc, Scene, z_test};
use strahl_trace::{DirectLight, Distributed, LightSelection, Whitted};

const LIGHTS: usize = 128;

fn scene() -> Scene {
    let mut rng = Pcg32::new(17, 1);
    let mut r = || rng.next_f32();
    let mut b = Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 6.0, -7.0),
            Vec3::new(0.0, 0.0, 0.5),
            Vec3::Y,
            60.0,
            [16, 12],
        ))
        .material("floor", Material::diffuse(Vec3::new(0.6, 0.5, 0.4)))
        .material("slab", Material::diffuse(Vec3::splat(0.2)))
        .object(ObjectDesc::mesh(
            "floor",
            quad(
                Vec3::new(-6.0, 0.0, -6.0),
                Vec3::new(0.0, 0.0, 12.0),
                Vec3::new(12.0, 0.0, 0.0),
            ),
            "floor",
        ))
        // A slab 0.6 above the floor, facing both ways (its two sides), shadowing a band.
        .object(ObjectDesc::mesh(
            "slab_top",
            quad(
                Vec3::new(-1.0, 0.6, -3.0),
                Vec3::new(0.0, 0.0, 6.0),
                Vec3::new(2.0, 0.0, 0.0),
            ),
            "slab",
        ))
        .object(ObjectDesc::mesh(
            "slab_bottom",
            quad(
                Vec3::new(-1.0, 0.6, -3.0),
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(0.0, 0.0, 6.0),
            ),
            "slab",
        ));
    for i in 0..LIGHTS {
        let c = Vec3::new(10.0 * r() - 5.0, 1.0 + 2.0 * r(), 10.0 * r() - 5.0);
        let size = 0.1 + 0.4 * r();
        // Facing mostly down, tilted up to about 45°.
        let tilt = Vec3::new(r() - 0.5, 0.0, r() - 0.5);
        let e0 = (Vec3::X + tilt.y * Vec3::Y).normalize() * size;
        let down = (-Vec3::Y + tilt).normalize();
        let e1 = down.cross(e0).normalize() * size;
        let name = format!("lamp{i}");
        b = b
            .material(
                name.clone(),
                Material::emissive(Vec3::new(0.5 + 4.0 * r(), 0.5 + 4.0 * r(), 0.5 + 4.0 * r())),
            )
            .object(ObjectDesc::mesh(name.clone(), quad(c, e0, e1), name));
    }
    b.build().unwrap()
}

fn tracer(selection: LightSelection, seed: u64) -> Distributed {
    Distributed {
        base: Whitted {
            samples_per_pixel: 128,
            pattern: Pattern::Random,
            seed,
            ..Whitted::default()
        },
        light_samples: 1,
        stratified: false,
        direct: DirectLight {
            selection,
            ..DirectLight::default()
        },
    }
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
