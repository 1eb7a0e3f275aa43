//! Photon mapping against closed forms and independent computations: the photon tracer's
//! flux in a closed box (Φ / (1 − ρ)), from a point light and from the environment; SPPM's
//! furnace, its vanishing glass sphere, its agreement with the path tracer; determinism
//! across threads and parts.

mod common;

use common::{busy_box, geometry, glass_ball, pool, quad};
use glam::Vec3;
use strahl_scene::{
    Camera, Environment, Film, Light, Material, ObjectDesc, Part, Scene, Split, Unlit,
};
use strahl_trace::photon::{PhotonMap, Photons};
use strahl_trace::{PathTracer, Sppm};

/// The unit cube's six walls, facing in, with material `m`; the camera inside, near one wall.
fn cube(m: Material, lights: &[Light], size: u32) -> Scene {
    let (o, x, y, z) = (Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z);
    let walls = [
        quad(o, z, x),
        quad(y, x, z),
        quad(o, y, z),
        quad(x, z, y),
        quad(o, x, y),
        quad(z, y, x),
    ];
    let mut b = Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.5, 0.5, 0.02),
            Vec3::new(0.5, 0.5, 1.0),
            Vec3::Y,
            90.0,
            size,
            size,
        ))
        .material("wall", m);
    for (i, w) in walls.into_iter().enumerate() {
        b = b.object(ObjectDesc::mesh(format!("wall{i}"), w, "wall"));
    }
    for l in lights {
        b = b.light(*l);
    }
    b.build().unwrap()
}

/// The total flux Σ Φ_p / N the photons of `which` carry (mean channel), over `runs`
/// independent maps of `count` photons (seeds 0, 1, …): its mean and standard error.
fn flux(scene: &Scene, which: Photons, count: u32, runs: u64) -> (f64, f64) {
    let geo = geometry(scene);
    let totals: Vec<f64> = (0..runs)
        .map(|seed| {
            let mut p = PathTracer::default();
            p.base.base.seed = seed;
            let map = PhotonMap::shoot(scene, &geo, &p, which, count, 0.1);
            let sum: f64 = map
                .photons()
                .iter()
                .map(|q| f64::from(q.flux.x + q.flux.y + q.flux.z) / 3.0)
                .sum();
            sum / map.shot() as f64
        })
        .collect();
    let n = totals.len() as f64;
    let mean = totals.iter().sum::<f64>() / n;
    let var = totals.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

fn check(what: &str, (mean, se): (f64, f64), exact: f64, max_se: f64) {
    eprintln!(
        "{what}: {mean:.5} against {exact:.5} ({:+.3} %, standard error {:.3} %)",
        100.0 * (mean / exact - 1.0),
        100.0 * se / exact
    );
    assert!(se / exact <= max_se, "{what}: standard error {se}");
    assert!(
        (mean - exact).abs() <= 4.0 * se,
        "{what}: {mean} against {exact}"
    );
}

/// A closed box whose walls all reflect ρ = 0.5 and emit L_e = 1 (Φ = π L_e A = 6π): a
/// photon reaches a wall, is reflected with probability ρ, reaches another, …, so the
/// photons stored at every wall they reach carry Φ (1 + ρ + ρ² + …) = Φ / (1 − ρ) = 12π, and
/// those after their first bounce ρ Φ / (1 − ρ) = 6π. None is a caustic. Russian roulette
/// keeps the sums unbiased: within 4 standard errors of 8 runs, each of 20 000 photons
/// (standard error at most 0.5 %).
#[test]
fn photons_in_a_closed_box_carry_phi_over_one_minus_rho() {
    let wall = Material::diffuse(Vec3::splat(0.5)).with_emission(Vec3::ONE);
    let scene = cube(wall, &[], 4);
    let phi = 6.0 * std::f64::consts::PI;
    check(
        "all",
        flux(&scene, Photons::All, 20_000, 8),
        phi / 0.5,
        0.005,
    );
    check(
        "indirect",
        flux(&scene, Photons::Indirect, 20_000, 8),
        phi,
        0.005,
    );
    let geo = geometry(&scene);
    let map = PhotonMap::shoot(
        &scene,
        &geo,
        &PathTracer::default(),
        Photons::Caustic,
        5000,
        0.1,
    );
    assert!(map.photons().is_empty());
}

/// A point light of intensity I inside the same box without emission: Φ = 4π I, and the
/// walls receive Φ / (1 − ρ) in all.
#[test]
fn a_point_light_in_a_closed_box() {
    let i = 2.0;
    let light = Light::point(Vec3::new(0.3, 0.6, 0.4), Vec3::splat(i));
    let scene = cube(Material::diffuse(Vec3::splat(0.5)), &[light], 4);
    let phi = 4.0 * std::f64::consts::PI * f64::from(i);
    check(
        "point light",
        flux(&scene, Photons::All, 20_000, 8),
        phi / 0.5,
        0.005,
    );
}

/// A uniform environment L around a sphere of radius a: photons come through a disk of the
/// scene's bounding sphere, and those that hit the (convex) sphere carry its irradiance π L
/// over its area 4π a², 4π² a² L in all (bounced ones leave it).
#[test]
fn a_uniform_environment_sends_its_irradiance() {
    let (l, a) = (0.7f32, 1.0f32);
    let scene = Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 0.0, -4.0),
            Vec3::ZERO,
            Vec3::Y,
            40.0,
            8,
            8,
        ))
        .environment(Environment::uniform(Vec3::splat(l)))
        .material("ball", Material::diffuse(Vec3::splat(0.5)))
        .object(ObjectDesc::sphere("ball", Vec3::ZERO, a, "ball"))
        .build()
        .unwrap();
    let pi = std::f64::consts::PI;
    let exact = 4.0 * pi * pi * f64::from(a * a * l);
    check(
        "environment",
        flux(&scene, Photons::All, 40_000, 8),
        exact,
        0.01,
    );
}

/// SPPM with its defaults at `passes` passes and `photons` per pass.
fn sppm(passes: u32, photons: u32) -> Sppm {
    Sppm {
        photons: Some(photons),
        ..Sppm::default()
    }
    .with_passes(passes)
}

/// The furnace (every wall ρ = 0.5, L_e = 1: L = L_e / (1 − ρ) = 2 everywhere), 64 passes:
/// the image's mean within 1 % (the goal; the worst pixel is printed, not tested:
/// SPPM gives no per-pixel variance to derive a bound from).
#[test]
fn furnace_at_64_passes() {
    let wall = Material::diffuse(Vec3::splat(0.5)).with_emission(Vec3::ONE);
    let scene = cube(wall, &[], 16);
    let out = sppm(64, 20_000).render(&scene, &geometry(&scene));
    let image = out.render.image();
    let mean = f64::from(image.mean().x);
    let worst = image
        .pixels()
        .iter()
        .map(|p| (p.x / 2.0 - 1.0).abs())
        .fold(0.0f32, f32::max);
    eprintln!(
        "furnace: mean {:+.3} %, worst pixel {:.2} %",
        100.0 * (mean / 2.0 - 1.0),
        100.0 * worst
    );
    assert!((mean / 2.0 - 1.0).abs() <= 0.01, "mean {mean}");
    assert_eq!(out.passes.len(), 64);
    // Radii shrink pass by pass.
    assert!(out.passes[63].mean_radius < out.passes[0].mean_radius);
}

/// A glass sphere that absorbs nothing in a uniform environment L vanishes: every pixel L
/// within 1 % at 256 passes (the camera paths alone: nothing has a local model).
#[test]
fn glass_sphere_vanishes_in_a_uniform_environment() {
    let l = Vec3::new(1.0, 0.5, 0.25);
    let scene = glass_ball(l, 16);
    let mut s = sppm(256, 1000);
    s.base.base.base.fresnel = true;
    let out = s.render(&scene, &geometry(&scene));
    assert_eq!(out.render.stats.photons.stored, 0);
    let worst = out
        .render
        .image()
        .pixels()
        .iter()
        .map(|p| (*p / l - Vec3::ONE).abs().max_element())
        .fold(0.0f32, f32::max);
    eprintln!("glass sphere: worst pixel {:.3} %", 100.0 * worst);
    assert!(worst <= 0.01, "worst pixel {worst}");
}

/// Films and counters bit-identical on 1 and 2 threads; three parts split by samples (whole
/// pixels) and by tiles add up to the whole render bit for bit.
#[test]
fn same_image_for_any_thread_count_and_split() {
    let scene = busy_box(20);
    let geo = geometry(&scene);
    let mut base = sppm(4, 3000);
    base.base.base.base.fresnel = true;
    base.base.base.base.seed = 3;
    let reference = pool(1).install(|| base.render(&scene, &geo));
    let s = reference.render.stats;
    assert!(s.photons.stored > 0 && s.photons.gathered > 0 && s.rays.refraction > 0);
    let two = pool(2).install(|| base.render(&scene, &geo));
    assert!(two.render.film == reference.render.film);
    assert_eq!(two.render.stats.rays, s.rays);
    assert_eq!(two.render.stats.photons, s.photons);
    assert_eq!(two.passes.len(), reference.passes.len());
    for split in [Split::Samples, Split::Tiles] {
        let mut sum = Film::new(20, 20);
        for k in 0..3 {
            let mut p = base;
            p.base.base.base.part = Part::new(k, 3, split).unwrap();
            p.base.base.base.tile_size = 7;
            sum.add(&p.render(&scene, &geo).render.film);
        }
        assert!(sum == reference.render.film, "{split:?}");
    }
}

/// SPPM and the path tracer estimate the same image: on the Cornell box (32², all diffuse)
/// their channel means agree within 1 % (SPPM's blur moves light near edges and corners,
/// and conserves it).
#[test]
fn agrees_with_the_path_tracer_on_the_cornell_box() {
    let c = strahl_scene::presets::cornell_box();
    let camera = c.camera().with_resolution(32, 32);
    let scene = c.with_camera(camera).unwrap();
    let geo = geometry(&scene);
    let sppm_mean = sppm(64, 20_000).render(&scene, &geo).render.image().mean();
    let mut p = PathTracer::default();
    p.base.base.samples_per_pixel = 256;
    let path_mean = p.render(&scene, &geo).image().mean();
    let rel = (sppm_mean / path_mean - Vec3::ONE).abs().max_element();
    eprintln!(
        "Cornell box: SPPM {sppm_mean}, path {path_mean}: {:.3} %",
        100.0 * rel
    );
    assert!(rel <= 0.01, "{sppm_mean} against {path_mean}");
}

/// Caustic photons: a glass sphere over a floor under a light stores photons on the floor
/// only after the glass; without the glass there are none.
#[test]
fn caustic_photons_come_through_the_glass() {
    let floor = quad(
        Vec3::new(-2.0, 0.0, -2.0),
        Vec3::new(0.0, 0.0, 4.0),
        Vec3::new(4.0, 0.0, 0.0),
    );
    // Facing down: (0.6, 0, 0) × (0, 0, 0.6) points along −y.
    let lamp = quad(
        Vec3::new(-0.3, 3.0, -0.3),
        Vec3::new(0.6, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.6),
    );
    let build = |glass: bool| {
        let mut b = Scene::builder()
            .camera(Camera::new(
                Vec3::new(0.0, 2.0, -4.0),
                Vec3::ZERO,
                Vec3::Y,
                45.0,
                8,
                8,
            ))
            .material("floor", Material::diffuse(Vec3::splat(0.5)))
            .material("lamp", Material::emissive(Vec3::splat(10.0)))
            .material(
                "glass",
                Material::default().with_transmission(Vec3::ONE, 1.5),
            )
            .object(ObjectDesc::mesh("floor", floor.clone(), "floor"))
            .object(ObjectDesc::mesh("lamp", lamp.clone(), "lamp"));
        if glass {
            b = b.object(ObjectDesc::sphere(
                "ball",
                Vec3::new(0.0, 1.0, 0.0),
                0.5,
                "glass",
            ));
        }
        b.build().unwrap()
    };
    for glass in [false, true] {
        let scene = build(glass);
        let geo = geometry(&scene);
        let map = PhotonMap::shoot(
            &scene,
            &geo,
            &PathTracer::default(),
            Photons::Caustic,
            20_000,
            0.05,
        );
        assert_eq!(map.photons().is_empty(), !glass, "glass {glass}");
    }
}

/// A scene without light renders black and says why.
#[test]
fn a_scene_without_light_says_so() {
    let scene = cube(Material::diffuse(Vec3::splat(0.5)), &[], 4);
    let out = sppm(2, 100).render(&scene, &geometry(&scene));
    assert_eq!(out.render.stats.unlit, Some(Unlit::NoLight));
    assert_eq!(out.render.image().mean(), Vec3::ZERO);
    assert_eq!(out.render.stats.photons.emitted, 0);
}
