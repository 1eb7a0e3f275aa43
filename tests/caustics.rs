//! The photon pass of radiosity + ray tracing against independent computations: on the
//! caustic scene, the caustic under the glass sphere as photon mapping renders it; under an
//! environment, the indirect light the radiosity pass now takes from it, as the path tracer
//! renders it.

use std::path::Path;

use strahl::combined::{Caustics, RadiosityTrace};
use strahl::glam::Vec3;
use strahl::radiosity::{Meshing, Radiosity};
use strahl::scene::{Camera, Environment, Image, Material, Mesh, ObjectDesc, Scene};
use strahl::trace::{PathTracer, Sppm};

fn caustic_scene(size: u32) -> Scene {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/cornell-box/scene-caustic.toml");
    let scene = strahl::io::load_scene(&path).expect("the caustic scene loads");
    scene.with_resolution(size, size).unwrap()
}

/// The mean of the pixels of rows `rows` and columns `cols` (all channels).
fn mean(image: &Image, rows: std::ops::Range<u32>, cols: std::ops::Range<u32>) -> f64 {
    mean_where(image, rows, cols, |_, _| true)
}

/// [`mean`] over the pixels (x, y) where `keep` holds.
fn mean_where(
    image: &Image,
    rows: std::ops::Range<u32>,
    cols: std::ops::Range<u32>,
    keep: impl Fn(u32, u32) -> bool,
) -> f64 {
    let (mut s, mut n) = (0.0f64, 0u32);
    for y in rows {
        for x in cols.clone() {
            if keep(x, y) {
                let p = image.get(x, y);
                s += f64::from(p.x + p.y + p.z) / 3.0;
                n += 1;
            }
        }
    }
    s / f64::from(n)
}

/// The caustic scene at 64²: over the floor around the sphere's foot (rows 52–59, columns
/// 24–40), where the caustic and the sphere's shadow are, radiosity + ray tracing's mean
/// lies within 5 % of photon mapping's (256 passes; its own noise there is below 1 %); with
/// `--no-caustics` it is 40 % or more below (the light through the glass is missing). The
/// ceiling around the light likewise (below).
#[test]
fn the_caustic_matches_photon_mapping() {
    let scene = caustic_scene(64);
    let geometry = strahl::geometry_of(&scene);
    let mut sppm = Sppm::default().with_passes(256);
    sppm.base.base.base.fresnel = true;
    let reference = sppm.render(&scene, &geometry).render.image();
    let mut rt = RadiosityTrace::default();
    rt.tracer.base.fresnel = true;
    rt.tracer.base.samples_per_pixel = 64;
    let with = rt.render(&scene).unwrap();
    assert!(with.photons.0 > 0);
    rt.caustics = None;
    let without = rt.render(&scene).unwrap().render.image();
    // The ceiling around the light sees the caustic through the sphere (its form-factor
    // rays refract through the glass): within 3 % of photon mapping; with the glass a black
    // occluder (no photon pass) 10 % or more below.
    // (The light's own pixels, radiance 4 and more, left out.)
    let (cr, cc) = (4..14, 20..44);
    let off_light = |x, y| reference.get(x, y).max_element() < 2.0;
    let (ceiling, ceiling_with, ceiling_without) = (
        mean_where(&reference, cr.clone(), cc.clone(), off_light),
        mean_where(&with.render.image(), cr.clone(), cc.clone(), off_light),
        mean_where(&without, cr, cc, off_light),
    );
    eprintln!(
        "ceiling: photon mapping {ceiling:.4}, radiosity-trace {ceiling_with:.4} ({:+.2} %), \
         without the photon pass {ceiling_without:.4} ({:+.2} %)",
        100.0 * (ceiling_with / ceiling - 1.0),
        100.0 * (ceiling_without / ceiling - 1.0)
    );
    assert!((ceiling_with / ceiling - 1.0).abs() <= 0.03);
    assert!(ceiling_without / ceiling <= 0.9);
    let (r, c) = (52..60, 24..40);
    let (truth, a, b) = (
        mean(&reference, r.clone(), c.clone()),
        mean(&with.render.image(), r.clone(), c.clone()),
        mean(&without, r, c),
    );
    eprintln!(
        "caustic region: photon mapping {truth:.4}, radiosity-trace {a:.4} ({:+.2} %), without \
         the photon pass {b:.4} ({:+.2} %)",
        100.0 * (a / truth - 1.0),
        100.0 * (b / truth - 1.0)
    );
    assert!((a / truth - 1.0).abs() <= 0.05, "{a} against {truth}");
    assert!(b / truth <= 0.6, "{b} against {truth}");
}

/// A diffuse floor and a wall meeting it under a uniform environment: the floor near the wall
/// receives light the wall reflects, which radiosity carries once the environment's photons
/// light its patches. The mean over the image agrees with the path tracer's (256 spp)
/// within 2 %; without the photon pass (the radiosity pass sees no light at all) it is
/// lower by the wall's and floor's interreflection.
#[test]
fn the_environment_lights_the_radiosity_pass() {
    let quad = |p0: Vec3, e0: Vec3, e1: Vec3| {
        Mesh::new(
            vec![p0, p0 + e0, p0 + e0 + e1, p0 + e1],
            vec![[0, 1, 2], [0, 2, 3]],
        )
    };
    let scene = Scene::builder()
        .camera(Camera::new(
            Vec3::new(0.0, 1.2, -3.0),
            Vec3::new(0.0, 0.4, 0.5),
            Vec3::Y,
            50.0,
            32,
            32,
        ))
        .environment(Environment::uniform(Vec3::splat(1.0)))
        .material("white", Material::diffuse(Vec3::splat(0.8)))
        .object(ObjectDesc::mesh(
            "floor",
            quad(
                Vec3::new(-1.0, 0.0, -1.0),
                Vec3::new(0.0, 0.0, 2.0),
                Vec3::new(2.0, 0.0, 0.0),
            ),
            "white",
        ))
        .object(ObjectDesc::mesh(
            "wall",
            quad(
                Vec3::new(-1.0, 0.0, 1.0),
                Vec3::new(0.0, 2.0, 0.0),
                Vec3::new(2.0, 0.0, 0.0),
            ),
            "white",
        ))
        .build()
        .unwrap();
    assert!(Caustics::needed(&scene));
    let geometry = strahl::geometry_of(&scene);
    let mut p = PathTracer::default();
    p.base.base.samples_per_pixel = 256;
    let truth = p.render(&scene, &geometry).image().mean();
    let mut rt = RadiosityTrace {
        radiosity: Radiosity {
            meshing: Meshing::PatchCount(400),
            ..Radiosity::default()
        },
        ..RadiosityTrace::default()
    };
    rt.tracer.base.samples_per_pixel = 64;
    let with = rt.render(&scene).unwrap().render.image().mean();
    rt.caustics = None;
    let without = rt.render(&scene).unwrap().render.image().mean();
    let rel = |m: Vec3| f64::from(m.x / truth.x) - 1.0;
    eprintln!(
        "environment: path {:.4}, radiosity-trace {:.4} ({:+.2} %), without photons {:.4} ({:+.2} %)",
        truth.x,
        with.x,
        100.0 * rel(with),
        without.x,
        100.0 * rel(without)
    );
    assert!(rel(with).abs() <= 0.02, "{with} against {truth}");
    assert!(rel(without) < -0.05, "{without} against {truth}");
}
