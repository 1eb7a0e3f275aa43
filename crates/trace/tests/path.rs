//! The path tracer: bit-identical images at any thread count and tile size, a glass sphere
//! that vanishes in a uniform environment, Howell's closed form where nothing bounces, light
//! that reaches the Cornell box's ceiling only by bounces, and a scene without light.

mod common;

use common::{busy_box, geometry, glass_ball, pool, quad};
use glam::Vec3;
use strahl_sampling::Pattern;
use strahl_scene::{Camera, Environment, Material, ObjectDesc, Scene, Unlit};
use strahl_trace::{DirectLight, Distributed, PathTracer, Strategy, Whitted};

fn cornell(size: u32) -> Scene {
    let scene = strahl_scene::presets::cornell_box();
    let camera = scene.camera().with_resolution(size, size);
    scene.with_camera(camera).unwrap()
}

/// The path tracer at `spp` samples per pixel with `pattern`, its other settings the
/// defaults.
fn path(spp: u32, pattern: Pattern) -> PathTracer {
    let p = PathTracer::default();
    PathTracer {
        base: Distributed {
            base: Whitted {
                samples_per_pixel: spp,
                pattern,
                ..p.base.base
            },
            ..p.base
        },
        ..p
    }
}

/// The film and the counters agree bit for bit on 1 and 2 threads and tiles of 1, 5 and 16
/// pixels, for the Sobol' sampler and the stratified independent one.
#[test]
fn same_image_for_any_thread_count_and_tile_size() {
    let scene = busy_box(20);
    let geo = geometry(&scene);
    for pattern in [Pattern::Sobol, Pattern::Jittered] {
        let mut base = path(4, pattern);
        base.base.base.fresnel = true;
        base.base.base.seed = 7;
        let reference = pool(1).install(|| base.render(&scene, &geo));
        let s = reference.stats;
        assert!(s.rays.indirect > 0 && s.rays.refraction > 0 && s.rays.reflection > 0);
        assert!(s.drawn.lens > 0 && s.drawn.time > 0 && s.drawn.gloss > 0);
        assert!(s.stops.roulette > 0 && s.drawn.dropped == 0);
        assert_eq!(s.paths(), s.samples);
        for threads in [1, 2] {
            for tile_size in [1, 5, 16] {
                let mut t = base;
                t.base.base.tile_size = tile_size;
                let r = pool(threads).install(|| t.render(&scene, &geo));
                assert!(
                    r.film == reference.film,
                    "{pattern:?}: {threads} threads, tiles of {tile_size}"
                );
                assert_eq!(r.stats.rays, s.rays);
                assert_eq!(r.stats.stops, s.stops);
                assert_eq!(r.stats.drawn, s.drawn);
                assert_eq!(r.stats.path_lengths, s.path_lengths);
            }
        }
    }
}

/// A smooth glass sphere that absorbs nothing, in a uniform environment L: every path that
/// enters it leaves it again (reflected with probability F, refracted with 1 − F, weights
/// F/F and (1 − F)/(1 − F)), so every pixel is L, and the sphere vanishes. 256 spp, every
/// pixel within 1 %. The only noise is the roulette's on paths longer than its depth (a
/// path's estimate is L times 1/q or 0); the image's mean is also within 4 standard errors
/// of L.
#[test]
fn glass_sphere_vanishes_in_a_uniform_environment() {
    let l = Vec3::new(1.0, 0.5, 0.25);
    let scene = glass_ball(l, 32);
    let mut p = path(256, Pattern::Sobol);
    p.base.base.fresnel = true;
    let render = p.render(&scene, &geometry(&scene));
    let s = render.stats;
    assert!(s.rays.refraction > 0 && s.rays.reflection > 0, "{s:?}");
    // Paths that only hit glass end by escaping, the roulette, or not at all.
    assert_eq!(s.stops.absorbed, 0);
    let film = &render.film;
    let (mut worst, mut sum, mut var) = (0.0f64, 0.0f64, 0.0f64);
    for y in 0..32 {
        for x in 0..32 {
            let rel = (film.mean(x, y) / l - Vec3::ONE).abs().max_element();
            worst = worst.max(f64::from(rel));
            sum += f64::from(film.mean(x, y).x / l.x) - 1.0;
            var += f64::from(film.variance_of_mean(x, y).x / (l.x * l.x));
        }
    }
    let (mean, se) = (sum / 1024.0, var.sqrt() / 1024.0);
    eprintln!(
        "glass sphere: worst pixel {:.3} %, mean {:+.4} % (standard error {:.4} %)",
        100.0 * worst,
        100.0 * mean,
        100.0 * se
    );
    assert!(worst <= 0.01, "worst pixel {worst}");
    assert!(
        mean.abs() <= 4.0 * se.max(1e-7),
        "mean {mean}, standard error {se}"
    );
}

/// Howell's C-14 (a unit square at a right angle to a unit square emitter, sharing an edge,
/// F = 0.200044; see `direct_closed_forms.rs`): the emitter reflects nothing and nothing
/// else is there, so the path tracer's image is the direct light ρ L_e F. By default the
/// light samples carry it (the receiver is diffuse under a light of a fifth of its
/// hemisphere); with BRDF sampling alone only the paths' continuations find the emitter.
#[test]
fn howell_c14_where_nothing_bounces() {
    let (rho, le, f) = (0.5f32, 10.0f32, 0.200_044f64);
    let scene = Scene::builder()
        .camera(Camera::new(
            Vec3::splat(0.5),
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::Y,
            90.0,
            32,
            32,
        ))
        .material("receiver", Material::diffuse(Vec3::splat(rho)))
        .material("lamp", Material::emissive(Vec3::splat(le)))
        .object(ObjectDesc::mesh(
            "receiver",
            quad(Vec3::ZERO, Vec3::X, Vec3::Y),
            "receiver",
        ))
        .object(ObjectDesc::mesh(
            "lamp",
            quad(Vec3::new(0.0, 1.0, 0.0), Vec3::X, Vec3::Z),
            "lamp",
        ))
        .build()
        .unwrap();
    let truth = f64::from(rho * le) * f;
    for (name, strategy, tolerance) in [
        ("mis", Strategy::Mis, 0.003),
        ("brdf", Strategy::Brdf, 0.01),
    ] {
        let mut p = path(256, Pattern::Sobol);
        p.base.direct = DirectLight {
            strategy,
            ..DirectLight::default()
        };
        let film = p.render(&scene, &geometry(&scene)).film;
        let (mut sum, mut var) = (0.0, 0.0);
        for y in 0..32 {
            for x in 0..32 {
                sum += f64::from(film.mean(x, y).x);
                var += f64::from(film.variance_of_mean(x, y).x);
            }
        }
        let (e, se) = (sum / 1024.0 / truth - 1.0, var.sqrt() / 1024.0 / truth);
        eprintln!(
            "C-14, path tracer, {name}: mean off by {:+.3} % (standard error {:.3} %)",
            100.0 * e,
            100.0 * se
        );
        assert!(e.abs() <= tolerance, "{name}: {e}");
        assert!(e.abs() <= 4.0 * se, "{name}: {e} (standard error {se})");
    }
}

/// In the Cornell box the ceiling sees the light only edge-on (the light hangs below it,
/// facing down): the distributed tracer leaves it black, the path tracer lights it by
/// bounces.
#[test]
fn the_ceiling_is_lit_by_bounces() {
    let scene = cornell(32);
    let geo = geometry(&scene);
    // A pixel on the ceiling, beside the light: row 1, column 4.
    let (x, y) = (4, 1);
    let d = Distributed::default().render(&scene, &geo).film.mean(x, y);
    assert_eq!(d, Vec3::ZERO);
    let p = path(16, Pattern::Sobol).render(&scene, &geo);
    assert!(
        p.film.mean(x, y).min_element() > 0.0,
        "{}",
        p.film.mean(x, y)
    );
    assert!(p.stats.mean_path_length() > 1.0);
}

/// A scene without light renders black and says why, as the other tracers do.
#[test]
fn a_scene_without_light_says_so() {
    let c = cornell(8);
    let scene = c
        .to_builder()
        .retain_objects(|o| o.name != "light")
        .build()
        .unwrap();
    let render = path(2, Pattern::Sobol).render(&scene, &geometry(&scene));
    assert_eq!(render.stats.unlit, Some(Unlit::NoLight));
    assert_eq!(render.film.to_image().mean(), Vec3::ZERO);
}

/// The per-channel image means of `film` and their standard errors.
fn means(film: &strahl_scene::Film) -> (Vec3, Vec3) {
    let (w, h) = (film.width(), film.height());
    let (mut sum, mut var) = (Vec3::ZERO.as_dvec3(), Vec3::ZERO.as_dvec3());
    for y in 0..h {
        for x in 0..w {
            sum += film.mean(x, y).as_dvec3();
            var += film.variance_of_mean(x, y).as_dvec3();
        }
    }
    let n = f64::from(w * h);
    ((sum / n).as_vec3(), (var.map(f64::sqrt) / n).as_vec3())
}

/// Where light reaches a surface straight from the lights and nothing else is there to
/// bounce it, the path tracer's image is the direct light, which the distributed tracer
/// estimates independently (its own BRDF samples, not the paths' continuations): a Phong
/// floor (n = 200, so the continuation is weighted against the light samples) under a small
/// and a large light, and a diffuse floor under an image environment (the continuation
/// weighted against the environment's light samples). Both at 256 spp; every channel's mean
/// within 4 combined standard errors.
#[test]
fn where_nothing_bounces_the_path_tracer_is_the_direct_light() {
    let floor = quad(
        Vec3::new(-2.0, 0.0, -2.0),
        Vec3::new(0.0, 0.0, 4.0),
        Vec3::new(4.0, 0.0, 0.0),
    );
    let camera = Camera::new(
        Vec3::new(0.0, 1.5, -2.5),
        Vec3::new(0.0, 0.0, 0.3),
        Vec3::Y,
        50.0,
        24,
        24,
    );
    let plastic = Material::diffuse(Vec3::splat(0.3)).with_specular(Vec3::splat(0.6), 200.0);
    let lamp = |size: f32| {
        Scene::builder()
            .camera(camera)
            .material("floor", plastic)
            .material("lamp", Material::emissive(Vec3::new(8.0, 6.0, 4.0)))
            .object(ObjectDesc::mesh("floor", floor.clone(), "floor"))
            .object(ObjectDesc::mesh(
                "lamp",
                quad(
                    Vec3::new(-size / 2.0, 1.2, 1.0 - size / 2.0),
                    Vec3::new(size, 0.0, 0.0),
                    Vec3::new(0.0, 0.0, size),
                ),
                "lamp",
            ))
            .build()
            .unwrap()
    };
    // A sky: bright towards +x, dimmer elsewhere, as an 8 × 4 equirectangular image.
    let texels: Vec<glam::Vec4> = (0..32)
        .map(|i| {
            let (u, v) = (i % 8, i / 8);
            let l = if v < 2 {
                0.5 + f32::from(u8::try_from(u).unwrap())
            } else {
                0.1
            };
            glam::Vec4::new(l, 0.8 * l, 0.6 * l, 1.0)
        })
        .collect();
    let sky = Environment::map(strahl_scene::Texture::new(8, 4, texels).unwrap(), Vec3::ONE);
    let skylit = Scene::builder()
        .camera(camera)
        .environment(sky)
        .material("floor", Material::diffuse(Vec3::splat(0.5)))
        .object(ObjectDesc::mesh("floor", floor.clone(), "floor"))
        .build()
        .unwrap();
    for (name, scene) in [
        ("small light", lamp(0.3)),
        ("large light", lamp(3.0)),
        ("environment", skylit),
    ] {
        let geo = geometry(&scene);
        let p = path(256, Pattern::Sobol).render(&scene, &geo);
        let mut d = Distributed::default();
        d.base.samples_per_pixel = 256;
        let d = d.render(&scene, &geo);
        let ((mp, sp), (md, sd)) = (means(&p.film), means(&d.film));
        let z = (mp - md).abs() / (sp * sp + sd * sd).powf(0.5);
        eprintln!("{name}: path {mp} ± {sp}, distributed {md} ± {sd}, z {z}");
        assert!(z.max_element() <= 4.0, "{name}: z {z}");
        assert!(
            p.stats.drawn.mis_weighted > 0 || name == "small light",
            "{name}"
        );
    }
}
